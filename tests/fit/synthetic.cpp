#include "synthetic.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include <gsl/gsl_randist.h>

#include "h5file.hpp"

namespace synthetic {

double janssen(double z, double gamma, double lambda) { return gamma * lambda * (1.0 - std::exp(-z / lambda)); }

double modified_hydrostatic(double z, double gamma, double l, double lambda) {
  return z <= l ? gamma * z : gamma * (lambda + (l - lambda) * std::exp(-(z - l) / lambda));
}

double modified_slope(double z, double gamma, double l, double lambda) {
  return z <= l ? gamma * z : gamma * (l + lambda * (1.0 - std::exp(-(z - l) / lambda)));
}

double stress_ratio(double s, double k_inf, double k_0, double ell) { return k_inf + (k_0 - k_inf) * std::exp(-s / ell); }

std::vector<double> depths(std::size_t n, double max_depth) {
  std::vector<double> z;
  for (std::size_t i = 1; i <= n; ++i) z.push_back(max_depth * static_cast<double>(i) / static_cast<double>(n));
  return z;
}

Rng::Rng(unsigned long seed) : r_(gsl_rng_alloc(gsl_rng_mt19937)) { gsl_rng_set(r_, seed); }
Rng::~Rng() { gsl_rng_free(r_); }
double Rng::gaussian(double sd) { return gsl_ran_gaussian(r_, sd); }

namespace {

void dataset(h5::Group& g, const std::string& name, const std::vector<double>& v, const std::string& unit, bool with_units) {
  g.write(name, v);
  if (with_units) g.set_dataset_attribute(name, "unit", unit);
}
void dataset(h5::Group& g, const std::string& name, const std::vector<std::int64_t>& v, const std::string& unit,
             bool with_units) {
  g.write(name, v);
  if (with_units) g.set_dataset_attribute(name, "unit", unit);
}

void write_root(h5::Group& root, const RunFileSpec& s) {
  root.set_attribute("schema_version", s.schema_version);
  if (!s.kind.empty()) root.set_attribute("kind", s.kind);
  root.set_attribute("program", s.program);
  if (s.program == "dem profile") root.set_attribute("source_run", "runs/seed1.h5");
  root.set_attribute("program_version", "0.1.0+synthetic");
  root.set_attribute("status", s.status);
  if (s.status == "failed") root.set_attribute("failure", "synthetic failure");
  std::ostringstream spread;
  spread.precision(17);
  spread << s.silo.diameter_spread;
  root.set_attribute("scene_yaml", "# synthetic run written by tests/fit\nseed: " + std::to_string(s.seed) + "\n" +
                                       (s.scene_yaml_spread ? "particles:\n  diameter_spread: " + spread.str() + "\n" : ""));
  root.set_attribute("seed", static_cast<std::int64_t>(s.seed));
  root.set_attribute("threads", std::int64_t{1});
  root.set_attribute("wall_time_s", 1.0);
  root.set_attribute("steps", std::int64_t{1000});
}

void write_container_and_material(h5::Group& root, const RunFileSpec& s) {
  const Silo& silo = s.silo;
  h5::Group c = root.create_group("container");
  c.set_attribute("side", "cylinder");
  c.set_attribute("floor", std::int64_t{1});
  c.set_attribute("diameter_m", silo.diameter_m);
  c.set_attribute("cross_section_m2", std::numbers::pi * silo.diameter_m * silo.diameter_m / 4.0);
  h5::Group m = root.create_group("material");
  m.set_attribute("particle_density_kg_m3", silo.particle_density_kg_m3);
  m.set_attribute("particle_diameter_m", silo.particle_diameter_m);
  if (s.spread_attribute) m.set_attribute("particle_diameter_spread", silo.diameter_spread);
  m.set_attribute("particle_sliding_friction", silo.wall_friction);
  m.set_attribute("wall_sliding_friction", silo.wall_friction);
  m.set_attribute("particle_rolling_friction_m", 3e-6);
  m.set_attribute("wall_rolling_friction_m", 3e-6);
  m.set_attribute("gravity_m_s2", silo.gravity_m_s2);
}

void write_batches(h5::Group& root, const RunFileSpec& s, Rng& rng) {
  const Silo& silo = s.silo;
  const double area = std::numbers::pi * silo.diameter_m * silo.diameter_m / 4.0;
  const double particle_mass = silo.particle_density_kg_m3 * std::numbers::pi * std::pow(silo.particle_diameter_m, 3) / 6.0;
  std::vector<std::int64_t> index, n_particles, settled;
  std::vector<double> time, mass, fill, top, force, stress, wall_z, wall_n, energy, settle_time;
  for (std::size_t b = 0; b < s.n_batches; ++b) {
    const double h =
        s.max_fill_m * (s.one_fill_height ? 1.0 : static_cast<double>(b + 1) / static_cast<double>(s.n_batches));
    const double m = silo.packing_fraction * silo.particle_density_kg_m3 * area * h;
    double sigma = modified_hydrostatic(h, silo.gamma(), s.hydrostatic_depth_m, silo.lambda()) + rng.gaussian(s.noise_Pa);
    if (static_cast<int>(b) == s.overshoot_batch) sigma = s.overshoot_ratio * m * silo.gravity_m_s2 / area;
    if (static_cast<int>(b) == s.negative_stress_batch) sigma = -sigma;
    if (s.zero_bottom_stress) sigma = 0.0;
    index.push_back(static_cast<std::int64_t>(b));
    n_particles.push_back(static_cast<std::int64_t>(m / particle_mass));
    settled.push_back(1);
    time.push_back(0.5 * static_cast<double>(b + 1));
    mass.push_back(m);
    fill.push_back(h);
    top.push_back(h + silo.particle_diameter_m);
    force.push_back(sigma * area);
    stress.push_back(sigma);
    wall_z.push_back(m * silo.gravity_m_s2 - sigma * area);
    wall_n.push_back((m * silo.gravity_m_s2 - sigma * area) / silo.wall_friction);
    energy.push_back(1e-9);
    settle_time.push_back(0.4);
  }
  h5::Group g = root.create_group("batches");
  const bool u = s.with_units;
  dataset(g, "index", index, "1", u);
  dataset(g, "time_s", time, "s", u);
  dataset(g, "n_particles", n_particles, "1", u);
  dataset(g, "mass_kg", mass, "kg", u);
  dataset(g, "fill_height_m", fill, "m", u);
  dataset(g, "max_top_m", top, "m", u);
  dataset(g, "bottom_force_z_N", force, "N", u);
  dataset(g, "bottom_stress_Pa", stress, "Pa", u);
  dataset(g, "wall_force_z_N", wall_z, "N", u);
  dataset(g, "wall_force_normal_N", wall_n, "N", u);
  dataset(g, "kinetic_energy_J", energy, "J", u);
  dataset(g, "settled", settled, "1", u);
  dataset(g, "settle_time_s", settle_time, "s", u);
}

// One slab profile; `offset` separates the two assignments a little, as in a real run.
void write_profile(h5::Group& profiles, const std::string& assignment, const RunFileSpec& s, double offset, Rng& rng) {
  const Silo& silo = s.silo;
  const double slab = s.max_fill_m / static_cast<double>(s.n_slabs);
  h5::Group p = profiles.create_group(assignment);
  p.set_attribute("slab_height_m", slab);
  const double surface = s.max_fill_m + s.surface_offset_m;
  p.set_attribute("surface_height_m", surface);
  p.set_attribute("bulk_packing_fraction", silo.packing_fraction);
  std::map<std::string, std::vector<double>> c;
  std::vector<std::int64_t> n_particles;
  for (std::size_t i = 0; i < s.n_slabs; ++i) {
    const double zb = slab * static_cast<double>(i), zt = zb + slab, zc = 0.5 * (zb + zt);
    const double depth = surface - zc;
    const double szz = s.profile_scale * modified_hydrostatic(depth, silo.gamma(), s.hydrostatic_depth_m, silo.lambda()) +
                       offset + rng.gaussian(s.noise_Pa);
    // d sigma/ds of the law (docs/physics.md §5.2): gamma above l, gamma (lambda - l)/lambda e^{-(s-l)/lambda} below.
    const double l = s.hydrostatic_depth_m, lambda = silo.lambda();
    const double gradient = depth <= l ? silo.gamma() : silo.gamma() * (lambda - l) / lambda * std::exp(-(depth - l) / lambda);
    const double floor = i == 0 ? s.floor_slab_ratio_scale : 1.0;
    const double kw_law = stress_ratio(depth, k_wall_inf, k_wall_0, k_wall_decay_m) + rng.gaussian(s.k_noise);
    const double km = floor * (kw_law + 0.05 + rng.gaussian(s.k_noise)), krr = floor * (kw_law + 0.02 + rng.gaussian(s.k_noise));
    const double kw = floor * kw_law;
    const double sh = km * szz;
    c["z_bottom_m"].push_back(zb);
    c["z_top_m"].push_back(zt);
    c["z_centre_m"].push_back(zc);
    c["depth_m"].push_back(depth);
    c["sigma_zz_Pa"].push_back(szz);
    c["sigma_rr_Pa"].push_back(krr * szz);
    c["sigma_tt_Pa"].push_back(2.0 * sh - krr * szz);
    c["sigma_rz_Pa"].push_back(0.0);
    c["sigma_xx_Pa"].push_back(sh);
    c["sigma_yy_Pa"].push_back(sh);
    c["sigma_xy_Pa"].push_back(0.0);
    c["sigma_xz_Pa"].push_back(0.0);
    c["sigma_yz_Pa"].push_back(0.0);
    c["sigma_h_Pa"].push_back(sh);
    c["antisymmetric_norm_Pa"].push_back(0.0);
    c["packing_fraction"].push_back(silo.packing_fraction);
    c["coordination"].push_back(5.5);
    c["wall_pressure_Pa"].push_back(kw * szz);
    c["wall_shear_Pa"].push_back(s.balanced_wall_shear ? s.shear_scale * silo.diameter_m / 4.0 * (silo.gamma() - gradient)
                                                       : silo.wall_friction * kw * szz);
    c["k_mean"].push_back(km);
    c["k_rr"].push_back(krr);
    c["k_wall"].push_back(kw);
    c["mobilisation"].push_back(1.0);
    n_particles.push_back(1000);
    if (assignment == "centre" && static_cast<int>(i) == s.empty_centre_slab) {
      for (const char* name : {"sigma_zz_Pa", "sigma_rr_Pa", "sigma_tt_Pa", "sigma_rz_Pa", "sigma_xx_Pa", "sigma_yy_Pa",
                               "sigma_xy_Pa", "sigma_xz_Pa", "sigma_yz_Pa", "sigma_h_Pa", "antisymmetric_norm_Pa"})
        c[name].back() = 0.0;
      for (const char* name : {"k_mean", "k_rr", "k_wall"}) c[name].back() = std::numeric_limits<double>::quiet_NaN();
      n_particles.back() = 0;
    }
  }
  for (const auto& [name, values] : c) {
    const bool pascal = name.find("_Pa") != std::string::npos, metre = name.size() > 2 && name.ends_with("_m");
    dataset(p, name, values, pascal ? "Pa" : metre ? "m" : "1", s.with_units);
  }
  dataset(p, "n_particles", n_particles, "1", s.with_units);
}

}  // namespace

void write_run_file(const std::string& path, const RunFileSpec& s) {
  Rng rng(s.seed);
  h5::File file(path, h5::Mode::Truncate);
  h5::Group root = file.root();
  write_root(root, s);
  write_container_and_material(root, s);
  if (s.with_batches) write_batches(root, s, rng);
  if (s.with_profile) {
    h5::Group profiles = root.create_group("profile");
    write_profile(profiles, "branch", s, 0.0, rng);
    write_profile(profiles, "centre", s, 1.0, rng);
  }
  if (s.with_contacts) {
    // Only what the fitter reads of /contacts: the partner (-2 = cylinder wall, -1 = floor, else a particle)
    // and the Coulomb flag. Particle and floor contacts are written too, some sliding, to be left out.
    std::vector<std::int64_t> j, sliding;
    for (std::int64_t k = 0; k < s.wall_contacts; ++k) {
      j.push_back(-2);
      sliding.push_back(k < s.sliding_contacts ? 1 : 0);
    }
    for (std::int64_t k = 0; k < 300; ++k) {
      j.push_back(k % 3 == 0 ? -1 : k + 1);
      sliding.push_back(k % 2);
    }
    h5::Group c = root.create_group("contacts");
    dataset(c, "j", j, "1", s.with_units);
    dataset(c, "sliding", sliding, "1", s.with_units);
  }
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

ProgramResult run_program(const std::vector<std::string>& args) {
  const std::string dir = temporary_directory("program-output");
  std::string command = shell_quote(JANSSEN_FIT_EXE);
  for (const std::string& a : args) command.append(" ").append(shell_quote(a));
  command.append(" >").append(shell_quote(dir + "/stdout")).append(" 2>").append(shell_quote(dir + "/stderr"));
  const int status = std::system(command.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return {code, slurp(dir + "/stdout"), slurp(dir + "/stderr")};
}

namespace {
// Removes the test's temporary directories when the test program ends, unless JANSSEN_FIT_KEEP_TEST_FILES
// is set (to inspect the files a failing test wrote).
struct TemporaryDirectories {
  std::vector<std::filesystem::path> paths;
  ~TemporaryDirectories() {
    if (std::getenv("JANSSEN_FIT_KEEP_TEST_FILES")) return;
    std::error_code ignored;
    for (const auto& p : paths) std::filesystem::remove_all(p, ignored);
  }
};
TemporaryDirectories& temporary_directories() {
  static TemporaryDirectories dirs;
  return dirs;
}
}  // namespace

std::string temporary_directory(const std::string& label) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("janssen-fit-test-" + std::to_string(::getpid()) + "-" + label + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  temporary_directories().paths.push_back(dir);
  return dir.string();
}

janssen::fit::StressFitSettings settings_for(const Silo& silo, janssen::fit::DensityMode density) {
  janssen::fit::StressFitSettings s;
  s.density = density;
  s.fixed_weight_density_Pa_m = silo.gamma();
  s.gravity_m_s2 = silo.gravity_m_s2;
  s.diameter_m = silo.diameter_m;
  s.wall_friction = silo.wall_friction;
  return s;
}

}  // namespace synthetic
