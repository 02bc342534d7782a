// The side wall's vertical force through each batch of a feeding fill, check by check (docs/physics.md §5.8:
// why the wall pulls the grains down in narrow cylinders). Runs the scene through the engine's own run loop
// (dem::run_feeding, the code behind `dem run`) with a FeedingObserver that only reads: the run file it writes
// is bit for bit that of `dem run` (feeding_observer.hpp). At every settling check (`feeding.settle.check_interval`)
// it writes one CSV row, the particles split into the packing that was there before the batch ("old") and
// the batch itself ("new"):
//   batch, elapsed_s, energy_per_mgd, accepted     the batch (from 1), time since its insertion, the settling
//                                                  criterion's kinetic energy (m g d per particle) and verdict
//   weight_N, floor_N                              the weight of all particles, the floor's force (z)
//   wall_N, wall_old_N, wall_new_N                 the side wall's force on the particles (z, upward positive):
//                                                  all, on the old packing, on the batch
//   wall_old_up_N, wall_old_down_N                 the old packing's wall contacts pulling up, and down
//   n_wall_old, n_wall_new, sliding_old            wall contacts (old, new) and old ones at the Coulomb cap
//   vz_old_wall, slip_z_old_wall                   mean over the old particles touching the wall: v_z, and the
//                                                  z velocity of the contact point, v_z + (w x R n)_z (n the
//                                                  outward radial unit vector), the slip the friction opposes
//   dz_old_wall, dz_old                            mean z displacement since the batch's insertion: of the old
//                                                  particles touching the wall now, and of all old particles
//   slip_z_new_wall                                the same contact-point velocity, over the batch's wall contacts
//   mobilised_old                                  mean over the old wall contacts of F_t,z / (mu_w F_n): the
//                                                  signed fraction of the wall friction mobilised (+1 up, -1 down)
// Within a batch's settling the particle indices do not change (the packing is renumbered after it), so the
// displacements are per particle.
//
//   wall_trace SCENE [--set key=value ...] [--out RUN.h5] --csv TRACE.csv
#include <CLI/CLI.hpp>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "protocol/feeding.hpp"
#include "scene/scene_reader.hpp"
#include "step/system.hpp"

namespace {

struct Row {
  std::int64_t batch = 0;
  double elapsed_s = 0, energy = 0, weight = 0, floor = 0;
  double wall = 0, wall_old = 0, wall_new = 0, wall_old_up = 0, wall_old_down = 0;
  int n_wall_old = 0, n_wall_new = 0, sliding_old = 0;
  double vz_old_wall = 0, slip_old_wall = 0, slip_new_wall = 0, dz_old_wall = 0, dz_old = 0, mobilised_old = 0;
  bool accepted = false;
};

class WallTracer final : public dem::FeedingObserver {
 public:
  explicit WallTracer(const dem::Scene& scene) : scene_(scene) {}

  void settling_begins(std::int64_t batch, const dem::System& system) override {
    system_ = &system;
    batch_ = batch + 1;
    const auto n = system.particles().size();
    old_ = n - static_cast<std::size_t>(scene_.feeding.batch_particles(batch));
    z0_.assign(system.particles().position.begin(), system.particles().position.begin() + static_cast<long>(old_));
  }

  void settle_check(const dem::SettleCheck& c) override {
    const dem::System& s = *system_;
    const dem::Particles& p = s.particles();
    const dem::WallContacts& w = s.wall_contacts();
    const auto cyl = dem::WallContacts::Cylinder;
    const double mu_w = s.settings().wall_material.sliding_friction;
    Row r;
    r.batch = batch_;
    r.elapsed_s = c.elapsed_s;
    r.energy = c.energy_per_mgd;
    r.accepted = c.accepted;
    r.weight = c.weight_N;
    r.floor = c.floor_force_N;
    double dz_all = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool old = i < old_;
      if (old) dz_all += p.position[i].z() - z0_[i].z();
      if (!(w.overlap_m[cyl][i] > 0)) continue;  // no side-wall contact
      const double fz = w.force[cyl][i].z();
      r.wall += fz;
      const dem::Vec3& x = p.position[i];
      const double rho = std::hypot(x.x(), x.y());
      const dem::Vec3 n{x.x() / rho, x.y() / rho, 0.0};
      const dem::Vec3& om = p.angular_velocity[i];
      const double slip_z = p.velocity[i].z() + p.radius[i] * (om.x() * n.y() - om.y() * n.x());
      if (!old) {
        r.wall_new += fz;
        ++r.n_wall_new;
        r.slip_new_wall += slip_z;
        continue;
      }
      r.wall_old += fz;
      (fz >= 0 ? r.wall_old_up : r.wall_old_down) += fz;
      ++r.n_wall_old;
      r.sliding_old += w.sliding[cyl][i] != 0 ? 1 : 0;
      r.vz_old_wall += p.velocity[i].z();
      r.slip_old_wall += slip_z;
      r.dz_old_wall += x.z() - z0_[i].z();
      const double fn = w.normal_N[cyl][i];
      if (mu_w > 0 && fn > 0) r.mobilised_old += w.tangential[cyl][i].z() / (mu_w * fn);
    }
    if (r.n_wall_old > 0) {
      r.vz_old_wall /= r.n_wall_old;
      r.slip_old_wall /= r.n_wall_old;
      r.dz_old_wall /= r.n_wall_old;
      r.mobilised_old /= r.n_wall_old;
    }
    if (r.n_wall_new > 0) r.slip_new_wall /= r.n_wall_new;
    if (old_ > 0) r.dz_old = dz_all / static_cast<double>(old_);
    rows.push_back(r);
  }

  std::vector<Row> rows;

 private:
  const dem::Scene& scene_;
  const dem::System* system_ = nullptr;
  std::int64_t batch_ = 0;
  std::size_t old_ = 0;
  std::vector<dem::Vec3> z0_;
};

[[noreturn]] void refuse(const std::string& why) {
  std::cerr << "wall_trace: " << why << "\n";
  std::exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path, out_path = "wall-trace.h5", csv_path;
  std::vector<std::string> overrides;
  CLI::App app{"wall_trace: one fill of a cylinder scene, the side wall's force on the packing in place and on "
               "each new batch at every settling check (docs/physics.md, section 5.8)"};
  app.add_option("scene", scene_path, "the scene (YAML, docs/scene.md): a cylinder with a feeding protocol")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "key=value override of the scene (repeatable)")->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--out", out_path, "the run file to write")->capture_default_str();
  app.add_option("--csv", csv_path, "the trace to write, one row per settling check")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  }
  try {
    const dem::Scene scene = dem::load_scene(scene_path, overrides);
    if (!scene.feeding.enabled) refuse(scene_path + ": the scene has no feeding protocol (key feeding); nothing to trace");
    if (!scene.system.container.cylinder()) refuse(scene_path + ": container.side is not cylinder; no side wall to trace");
    omp_set_num_threads(1);
    std::filesystem::remove(out_path);
    WallTracer tracer(scene);
    const int code = dem::run_feeding(scene, out_path, 1, /*quiet=*/true, dem::ResumeMode::Start, &tracer);
    if (code != 0) return code;
    std::ofstream csv(csv_path);
    csv << "batch,elapsed_s,energy_per_mgd,accepted,weight_N,floor_N,wall_N,wall_old_N,wall_new_N,wall_old_up_N,"
           "wall_old_down_N,n_wall_old,n_wall_new,sliding_old,vz_old_wall,slip_z_old_wall,dz_old_wall,dz_old,"
           "slip_z_new_wall,mobilised_old\n";
    csv.precision(10);
    for (const Row& r : tracer.rows)
      csv << r.batch << ',' << r.elapsed_s << ',' << r.energy << ',' << (r.accepted ? 1 : 0) << ',' << r.weight << ','
          << r.floor << ',' << r.wall << ',' << r.wall_old << ',' << r.wall_new << ',' << r.wall_old_up << ','
          << r.wall_old_down << ',' << r.n_wall_old << ',' << r.n_wall_new << ',' << r.sliding_old << ','
          << r.vz_old_wall << ',' << r.slip_old_wall << ',' << r.dz_old_wall << ',' << r.dz_old << ','
          << r.slip_new_wall << ',' << r.mobilised_old << '\n';
    if (!csv) {
      std::cerr << "wall_trace: could not write --csv " << csv_path << "\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "wall_trace: " << e.what() << "\n";
    return 1;
  }
}
