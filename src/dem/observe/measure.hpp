// Observers of a packing: pure functions that read the system (or a snapshot of it), never change it (the
// LAMMPS PR #1631 lesson) and return values; io/measurements.hpp writes them to the run file.
//   boundary forces (bottom stress), fill height from the packing-fraction profile,
//   Love-Weber stress tensors in horizontal slabs (docs/physics.md §6), contact-force statistics (§8).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "observe/snapshot.hpp"
#include "step/system.hpp"

namespace dem {

// Volume of the part of a sphere (centre height zc, radius r) between the planes z = a and z = b (a < b):
// the integral of the disc area pi (r^2 - (z - zc)^2) over the overlap of [a, b] and [zc - r, zc + r].
double sphere_slab_volume(double zc, double r, double a, double b);

struct BoundaryForces {
  double floor_force_z_N = 0;     // sum of F_z of floor contacts on the particles (upward positive)
  double wall_force_z_N = 0;      // sum of F_z of side-wall contacts
  double wall_force_normal_N = 0; // sum of |F_n| of side-wall contacts
};
BoundaryForces boundary_forces(const System& system);

double max_particle_top(const System& system);
double max_particle_top(const Snapshot& snapshot);

// Packing fraction in thin horizontal bins of the container's cross-section, from z = 0 to the highest top.
struct PackingProfile {
  double bin_m = 0;
  std::vector<double> z_bottom_m;
  std::vector<double> packing_fraction;
};
PackingProfile packing_profile(const Snapshot& snapshot, double bin_m);

// Free-surface height z_s: the highest height where the packing fraction (in bins of d/4) still reaches half
// the bulk value (docs/physics.md §6.1), the bulk value being the mean over the bins from 2 d above the floor
// to 3 d below the highest top (docs/run-file.md, "`/profile/<assignment>`", bulk_packing_fraction).
struct Surface {
  double height_m = 0;
  double bulk_packing_fraction = 0;
};
Surface free_surface(const Snapshot& snapshot, double particle_diameter_m);

enum class SlabAssignment { Centre, Branch };

struct SlabProfile {
  SlabAssignment assignment = SlabAssignment::Branch;
  double slab_height_m = 0;
  double surface_height_m = 0;
  double bulk_packing_fraction = 0;
  std::vector<double> z_bottom_m, z_top_m, z_centre_m, depth_m;
  std::vector<double> sigma_xx, sigma_yy, sigma_zz, sigma_xy, sigma_xz, sigma_yz;  // Pa, compression positive
  std::vector<double> sigma_rr, sigma_tt, sigma_rz, sigma_h, antisymmetric_norm;
  // coordination: contacts per particle, the floor's and the side wall's included; pair_coordination: contacts
  // with other particles only (the coordination number Z of the granular literature, rattlers included). Both
  // per particle with its centre in the slab.
  std::vector<double> packing_fraction, coordination, pair_coordination, n_particles;
  std::vector<double> wall_pressure_Pa, wall_shear_Pa;
  std::vector<double> k_mean, k_rr, k_wall, mobilisation;
  std::vector<double> mean_normal_force_N, sliding_fraction, wall_sliding_fraction;
};

// Slabs of height h from the floor (z = 0) up to the highest particle top. The mobilisation uses the
// snapshot's wall_friction as mu_w; `surface` gives the depth reference.
SlabProfile stress_profile(const Snapshot& snapshot, double slab_height_m, const Surface& surface,
                           SlabAssignment assignment);

// Per-particle Love-Weber stress (Pa, compression positive, symmetric part), over the particle's own volume:
// sigma_i = sym( sum_c f_c (x) (r_i - x_c) ) / (4/3 pi R_i^3), wall contacts included. Summed with the
// volumes as weights it gives the packing's total virial (docs/physics.md §6.1, particle form).
std::vector<Eigen::Matrix3d> particle_stress(const Snapshot& snapshot);

// Normal-force distribution P(f/<f>) of one set of contacts, on the log-spaced bins of force_pdf_bin_edges(),
// normalised by the set's own mean. Forces outside the bins' range count in `count` and the mean but add no
// density, so the pdf integrates to the fraction inside, (count - underflow - overflow) / count; an empty set
// gives count 0 and a zero pdf.
struct ForcePdf {
  std::vector<double> pdf;  // probability density per unit f/<f>, one value per bin
  std::int64_t count = 0;   // contacts in the set
  std::int64_t underflow = 0;  // of them below the first edge (f/<f> < 1e-3), in no bin
  std::int64_t overflow = 0;   // of them at or above the last edge (f/<f> >= 10), in no bin
  double mean_normal_force_N = 0;
  double fraction_below_mean = 0;
};
std::vector<double> force_pdf_bin_edges();  // 33 edges, 1e-3 to 1e1
ForcePdf force_pdf(const std::vector<double>& normal_forces_N);

struct ForceBand {
  ForcePdf pdf;
  double depth_top_m = 0, depth_bottom_m = 0;  // below the free surface
};

// P(f/<f>) for interior depth bands (equal bands between 2 d above the floor and 2 d below the free surface;
// band 0 is the deepest), for the floor and for the side wall; contacts with zero normal force are left out.
struct ContactStatistics {
  static constexpr int kInteriorBands = 4;
  std::vector<double> bin_edges;
  std::array<ForceBand, kInteriorBands> interior_bands;
  ForcePdf floor, side_wall;
};
ContactStatistics contact_statistics(const Snapshot& snapshot, const Surface& surface, double particle_diameter_m);

// The final-packing measurements of a run: the free surface, the slab profiles with both assignments and the
// contact-force statistics. Used by the run itself and by `dem profile`; io/measurements.hpp writes them as
// /profile/centre, /profile/branch and /statistics.
struct PackingMeasurements {
  Surface surface;
  SlabProfile centre, branch;
  ContactStatistics statistics;
};
PackingMeasurements packing_measurements(const Snapshot& snapshot, double slab_height_m, double particle_diameter_m);

// The warning of a slab taller than the packing (no slab lies wholly below the free surface, so every slab's packing
// fraction and stresses average over empty space too), naming `key` (measure.slab_height or --slab-height); empty
// when the slab height is at most the surface height. dem profile and dem run's final measurement give it.
std::string slab_taller_than_packing_warning(const std::string& key, double slab_height_m, double surface_height_m,
                                             double particle_diameter_m);

}  // namespace dem
