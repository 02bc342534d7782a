#include "run_file.hpp"

#include <cstdio>

#include "version.hpp"

namespace dem {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) out[3 * i + a] = v[i][a];
  return out;
}

namespace {
void write_with_unit(h5::Group& g, const std::string& name, const std::vector<double>& v, const std::string& unit) {
  g.write(name, v);
  g.set_dataset_attribute(name, "unit", unit);
}
void write_vectors(h5::Group& g, const std::string& name, const std::vector<Vec3>& v, const std::string& unit) {
  g.write(name, flatten(v), v.size(), 3);
  g.set_dataset_attribute(name, "unit", unit);
}
}  // namespace

void write_particle_arrays(h5::Group& g, const Particles& p) {
  write_vectors(g, "position_m", p.position, "m");
  write_vectors(g, "velocity_m_s", p.velocity, "m/s");
  write_vectors(g, "angular_velocity_rad_s", p.angular_velocity, "rad/s");
  write_with_unit(g, "radius_m", p.radius, "m");
  write_with_unit(g, "mass_kg", p.mass, "kg");
}

void write_contacts(h5::Group& g, const System& s) {
  const Particles& p = s.particles();
  const NeighborList& nl = s.neighbors();
  const PairForces& pf = s.pair_forces();
  const WallContacts& wc = s.wall_contacts();
  std::vector<std::int64_t> ci, cj, sliding;
  std::vector<Vec3> point, normal, force, tangential;
  std::vector<double> fn, overlap;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      if (!pf.in_contact[k]) continue;
      const std::uint32_t j = nl.partner[k];
      const Vec3 d = s.container().minimum_image(p.position[j] - p.position[i]);
      const double dist = d.norm();
      const Vec3 n = d / dist;
      const double delta = p.radius[i] + p.radius[j] - dist;
      ci.push_back(static_cast<std::int64_t>(i));
      cj.push_back(j);
      point.push_back(p.position[i] + (p.radius[i] - 0.5 * delta) * n);
      normal.push_back(n);
      force.push_back(pf.force_on_i[k]);
      tangential.push_back(pf.tangential_on_i[k]);
      fn.push_back(pf.normal_N[k]);
      overlap.push_back(delta);
      sliding.push_back(pf.sliding[k]);
    }
    for (int w = 0; w < WallContacts::Count; ++w) {
      const double delta = wc.overlap_m[w][i];
      if (delta <= 0) continue;
      const Vec3& x = p.position[i];
      Vec3 n = w == WallContacts::Floor ? Vec3(0, 0, -1) : Vec3(x.x(), x.y(), 0).normalized();
      ci.push_back(static_cast<std::int64_t>(i));
      cj.push_back(w == WallContacts::Floor ? -1 : -2);
      point.push_back(x + (p.radius[i] - delta) * n);  // wall contacts: the point on the wall's surface
      normal.push_back(n);
      force.push_back(wc.force[w][i]);
      tangential.push_back(wc.tangential[w][i]);
      fn.push_back(wc.normal_N[w][i]);
      overlap.push_back(delta);
      sliding.push_back(wc.sliding[w][i]);
    }
  }
  g.write("i", ci);
  g.write("j", cj);
  write_vectors(g, "point_m", point, "m");
  write_vectors(g, "normal", normal, "1");
  write_with_unit(g, "normal_force_N", fn, "N");
  write_vectors(g, "force_N", force, "N");
  write_vectors(g, "tangential_force_N", tangential, "N");
  write_with_unit(g, "overlap_m", overlap, "m");
  g.write("sliding", sliding);
}

RunFile::RunFile(const std::string& path, const Scene& scene, int threads) : file_(path, h5::Mode::Truncate) {
  write_header(scene, threads);
}

RunFile::RunFile(const std::string& path, const Scene& scene, int threads, bool)
    : file_(path, h5::Mode::ReadWrite) {
  h5::Group root = file_.root();
  root.set_attribute("status", "running");
  root.set_attribute("threads", static_cast<std::int64_t>(threads));
  (void)scene;
  if (root.has("samples")) samples_ = static_cast<std::size_t>(root.open_group("samples").attribute_int("count"));
}

void RunFile::write_header(const Scene& scene, int threads) {
  h5::Group root = file_.root();
  root.set_attribute("schema_version", static_cast<std::int64_t>(kRunFileSchemaVersion));
  root.set_attribute("program", "dem");
  root.set_attribute("program_version", kProgramVersion);
  root.set_attribute("status", "running");
  root.set_attribute("scene_yaml", scene_to_yaml(scene));
  root.set_attribute("seed", static_cast<std::int64_t>(scene.seed));
  root.set_attribute("threads", static_cast<std::int64_t>(threads));
  const Container& box = scene.system.container;
  h5::Group c = root.create_group("container");
  c.set_attribute("side", box.cylinder() ? "cylinder" : box.periodic() ? "periodic" : "none");
  c.set_attribute("floor", static_cast<std::int64_t>(box.floor ? 1 : 0));
  if (box.cylinder()) c.set_attribute("diameter_m", 2 * box.cylinder_radius_m);
  if (box.periodic()) {
    c.set_attribute("box_x_m", box.period_m.x());
    c.set_attribute("box_y_m", box.period_m.y());
  }
  c.set_attribute("cross_section_m2", box.cross_section_m2());
  h5::Group m = root.create_group("material");
  m.set_attribute("particle_density_kg_m3", scene.particle_density_kg_m3);
  m.set_attribute("particle_diameter_m", scene.particle_diameter_m);
  m.set_attribute("particle_sliding_friction", scene.system.particle_material.sliding_friction);
  m.set_attribute("wall_sliding_friction", scene.system.wall_material.sliding_friction);
  m.set_attribute("particle_rolling_friction_m", scene.system.particle_material.rolling_friction_m);
  m.set_attribute("wall_rolling_friction_m", scene.system.wall_material.rolling_friction_m);
  m.set_attribute("gravity_m_s2", scene.system.gravity_m_s2.norm());
  file_.flush();
}

void RunFile::write_sample(const System& system) {
  h5::Group root = file_.root();
  h5::Group samples = root.require_group("samples");
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", samples_);
  h5::Group g = samples.create_group(name);
  g.set_attribute("time_s", system.time_s());
  write_particle_arrays(g, system.particles());
  ++samples_;
  samples.set_attribute("count", static_cast<std::int64_t>(samples_));
}

void RunFile::write_final_state(const System& system) {
  h5::Group root = file_.root();
  root.remove("particles");
  root.remove("contacts");
  h5::Group p = root.create_group("particles");
  write_particle_arrays(p, system.particles());
  h5::Group c = root.create_group("contacts");
  write_contacts(c, system);
}

void RunFile::finish(const System& system, double wall_time_s) {
  h5::Group root = file_.root();
  root.set_attribute("steps", static_cast<std::int64_t>(system.step_count()));
  root.set_attribute("wall_time_s", wall_time_s);
  root.set_attribute("status", "finished");
  file_.flush();
}

void RunFile::fail(const std::string& message) {
  h5::Group root = file_.root();
  root.set_attribute("status", "failed");
  root.set_attribute("failure", message);
  file_.flush();
}

}  // namespace dem
