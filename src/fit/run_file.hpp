// Reader for the run files the engine writes (docs/run-file.md, schema version 1). It reads only what the
// fitter needs and checks it strictly: schema version, kind (a run, not a profile file), status, the
// attributes and datasets used, their "unit" attributes, equal lengths and finite values. Every problem
// throws InputError naming the file and the missing or wrong item.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace janssen::fit {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::int64_t supported_schema_version = 1;

// A number for an error message: the shortest text that reads back as the same double ("0.3", "-424.09955").
std::string number_text(double v);

// Whether two input paths name one file: the same text, or std::filesystem::equivalent (a link, "./x", "a/../x"),
// so that a file given twice under two spellings is caught (janssen-fit case and study refuse it).
bool same_file(const std::string& a, const std::string& b);

struct BatchTable {
  std::vector<double> fill_height_m;
  std::vector<double> bottom_stress_Pa;
  std::vector<double> bottom_force_z_N;  // the apparent mass is bottom_force_z_N / g
  std::vector<double> mass_kg;           // the filling mass
  std::vector<double> wall_force_z_N;
  std::vector<std::int64_t> n_particles;
  std::vector<std::int64_t> settled;
};

// /profile/<assignment>; the k ratios may be non-finite where sigma_zz vanishes (top slabs).
struct SlabProfile {
  std::string assignment;
  double slab_height_m = 0.0;
  double surface_height_m = 0.0;
  double bulk_packing_fraction = 0.0;
  std::vector<double> depth_m;
  std::vector<double> sigma_zz_Pa;
  std::vector<double> k_mean;
  std::vector<double> k_rr;
  std::vector<double> k_wall;
  // For the wall mobilisation and the per-slab force balance (docs/fit.md "Analyses"). A slab without wall
  // contacts has p_w = tau_w = 0 and a non-finite mobilisation (0/0); without a cylinder all three are NaN.
  std::vector<double> z_bottom_m;
  std::vector<double> packing_fraction;
  std::vector<double> wall_pressure_Pa;
  std::vector<double> wall_shear_Pa;
  std::vector<double> mobilisation;
  // Particles with their centre in the slab. A centre-assigned slab without any has no stress of its own: the
  // engine writes sigma = 0 there (nothing to sum), a value, not a measurement (slab_has_estimate).
  std::vector<double> n_particles;
};

// Whether slab i measures a stress: every branch slab does; a centre slab only where a centre lies in it
// (thin slabs, h < d/2, hold none below the first layer's centres at d/2, or between layers).
bool slab_has_estimate(const SlabProfile& profile, std::size_t i);

// Whether slab i of the profile reaches into the floor layer: its bottom lies less than one particle diameter
// d above the floor (for slabs of h >= d, the slab on the floor alone). Below the centres of the first layer
// (z < ~d/2) a horizontal plane is crossed only by the floor contacts' branches, which are vertical, so there
// sigma_xx, sigma_rr and the wall pressure are 0 while sigma_zz is not: such a slab's stress ratios are those
// of the grains diluted by about 1 - (d/2)/h, a property of the slab height, not of the packing (the small
// silo of tests/protocol: k_mean of the floor slab 0.41, 0.50, 0.56 at h = 1, 2, 3 d, 0.79 above it at every
// h). Its sigma_zz is not diluted (the vertical load crosses every plane down to the floor).
bool in_floor_layer(const SlabProfile& profile, std::size_t i, double particle_diameter_m);

// Side-wall contacts of the final packing (/contacts with j = -2): how many, and how many at the Coulomb
// limit. A file without /contacts (it is optional for the fitter) leaves has_contacts false.
struct WallContacts {
  bool has_contacts = false;
  std::int64_t count = 0;
  std::int64_t sliding = 0;
};

struct RunData {
  std::string file;
  std::int64_t seed = 0;
  std::string program_version;
  double diameter_m = 0.0;
  double cross_section_m2 = 0.0;
  double particle_density_kg_m3 = 0.0;
  double particle_diameter_m = 0.0;
  // The relative half-width of the diameters, d(1 +- spread): /material's particle_diameter_spread, or, in a
  // file written before that attribute, the scene's particles.diameter_spread (its scene_yaml).
  double particle_diameter_spread = 0.0;
  double particle_friction = 0.0;
  double wall_friction = 0.0;
  double gravity_m_s2 = 0.0;
  BatchTable batches;
  SlabProfile profile;
  WallContacts wall_contacts;
};

// assignment: "branch" or "centre". min_batches: fewest rows of /batches accepted.
RunData read_run_file(const std::string& path, const std::string& assignment, std::size_t min_batches);

}  // namespace janssen::fit
