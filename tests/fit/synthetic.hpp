// Synthetic data for the fitter's tests. The model formulas are written out again here from docs/physics.md §5
// (not taken from src/fit/models.hpp), so a wrong formula in the fitter cannot pass by generating its own data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <gsl/gsl_rng.h>

#include "fit.hpp"

namespace synthetic {

// docs/physics.md §5.1: sigma = gamma lambda (1 - e^{-z/lambda}).
double janssen(double z, double gamma, double lambda);
// docs/physics.md §5.2: gamma z above l; gamma [lambda + (l - lambda) e^{-(z-l)/lambda}] below.
double modified_hydrostatic(double z, double gamma, double l, double lambda);
// docs/physics.md §5.2 (continuous slope): gamma z above l; gamma [l + lambda (1 - e^{-(z-l)/lambda})] below.
double modified_slope(double z, double gamma, double l, double lambda);
// k(s) = k_inf + (k_0 - k_inf) e^{-s/ell}.
double stress_ratio(double s, double k_inf, double k_0, double ell);

// n depths evenly spaced in (0, max_depth].
std::vector<double> depths(std::size_t n, double max_depth);

// Owns a seeded gsl_rng_mt19937.
class Rng {
 public:
  explicit Rng(unsigned long seed);
  ~Rng();
  Rng(const Rng&) = delete;
  Rng& operator=(const Rng&) = delete;
  double gaussian(double sd);

 private:
  gsl_rng* r_;
};

// Curve with y = f(depth) + N(0, noise_sd).
template <class F>
janssen::fit::Curve curve(const std::vector<double>& z, F f, double noise_sd, Rng& rng) {
  janssen::fit::Curve c;
  for (double x : z) {
    c.depth_m.push_back(x);
    c.value.push_back(f(x) + (noise_sd > 0.0 ? rng.gaussian(noise_sd) : 0.0));
  }
  return c;
}

// Physical set-up of the synthetic silo: docs/physics.md §1 and §5.7 (D = 20 d, mu_w = 0.3, phi = 0.6, k = 0.5).
struct Silo {
  double particle_diameter_m = 2e-3;
  double diameter_m = 40e-3;
  double particle_density_kg_m3 = 2500.0;
  double packing_fraction = 0.6;
  double wall_friction = 0.3;
  double gravity_m_s2 = 9.81;
  double janssen_k = 0.5;
  double diameter_spread = 0.0;  // particles.diameter_spread: d(1 +- spread)
  double gamma() const { return particle_density_kg_m3 * packing_fraction * gravity_m_s2; }
  double lambda() const { return diameter_m / (4.0 * wall_friction * janssen_k); }
};

// A run file following docs/run-file.md (schema version 1). The defaults write a complete, finished run
// whose bottom curve and slab profile follow the modified (hydrostatic-top) Janssen law with the given
// noise; the switches break one thing each, for the bad-input tests.
struct RunFileSpec {
  Silo silo;
  double hydrostatic_depth_m = 0.0;
  std::size_t n_batches = 20;
  std::size_t n_slabs = 40;
  double max_fill_m = 0.25;
  double noise_Pa = 2.0;
  double k_noise = 0.005;
  unsigned long seed = 1;
  std::int64_t schema_version = 1;
  std::string status = "finished";
  // Root attributes kind (empty: none, as in run files written before it existed) and program.
  std::string kind;
  std::string program = "dem";
  // /material's particle_diameter_spread written (false: a file of before the attribute, with the spread only
  // in its scene_yaml, as dem writes it: particles: {diameter_spread: ...}; scene_yaml_spread false: not there
  // either).
  bool spread_attribute = true;
  bool scene_yaml_spread = true;
  bool with_batches = true;
  bool with_profile = true;
  bool with_units = true;
  // For the analyses' tests (docs/fit.md "Analyses"):
  double surface_offset_m = 0.0;  // the profile's free surface above max_fill_m (repeats' surfaces differ)
  double profile_scale = 1.0;     // internal sigma_zz = profile_scale x the law (1: agrees with the bottom)
  // The floor slab's k_mean, k_rr and k_wall (and so its horizontal stresses and wall stresses) times this: the
  // engine's floor layer, where only the floor's vertical branches cross a plane, dilutes them by ~1 - (d/2)/h.
  double floor_slab_ratio_scale = 1.0;
  // This slab of the centre profile holds no centre: the engine writes sigma = 0, n_particles = 0, and NaN
  // ratios (0/0) there. -1: none.
  int empty_centre_slab = -1;
  // Wall shear: false = mu_w k_wall sigma_zz (full mobilisation of the synthetic k_wall); true = the shear that
  // closes the slab force balance of the law exactly, tau_w = (D/4) (gamma - d sigma/ds), times shear_scale.
  bool balanced_wall_shear = false;
  double shear_scale = 1.0;
  int overshoot_batch = -1;       // this batch's bottom stress is set to overshoot_ratio x its weight / area
  double overshoot_ratio = 1.15;
  int negative_stress_batch = -1;  // this batch's bottom stress is written with its sign flipped (bad input)
  bool one_fill_height = false;    // every batch at max_fill_m, with its stress there (bad input)
  bool zero_bottom_stress = false; // a floor that carries nothing (bad input)
  bool with_contacts = false;     // /contacts with wall_contacts side-wall contacts, sliding_contacts of them sliding
  std::int64_t wall_contacts = 400, sliding_contacts = 100;
};
void write_run_file(const std::string& path, const RunFileSpec& spec);

// True k(s) of the synthetic profiles (k_wall; k_mean and k_rr are offset from it).
inline constexpr double k_wall_inf = 0.5, k_wall_0 = 0.9, k_wall_decay_m = 0.02;

struct ProgramResult {
  int exit_code;
  std::string standard_output;
  std::string standard_error;
};
// Runs the built janssen-fit with the arguments (each shell-quoted).
ProgramResult run_program(const std::vector<std::string>& args);

// A fresh empty directory under the system temporary directory.
std::string temporary_directory(const std::string& label);

// Fit settings for a synthetic silo: its geometry, and the fixed weight density set to the true gamma.
janssen::fit::StressFitSettings settings_for(const Silo& silo,
                                             janssen::fit::DensityMode density = janssen::fit::DensityMode::Fixed);

}  // namespace synthetic
