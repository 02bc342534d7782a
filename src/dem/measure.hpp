// Observers of a packing: they read the system and never change it (the LAMMPS PR #1631 lesson).
//   boundary forces (bottom stress), fill height from the packing-fraction profile,
//   Love-Weber stress tensors in horizontal slabs (docs/physics.md §6), contact-force statistics (§8).
#pragma once

#include <string>
#include <vector>

#include "h5file.hpp"
#include "snapshot.hpp"
#include "system.hpp"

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
// the bulk value (the mean over bins from 2 d above the floor to 3 d below the highest top; docs/physics.md §6.1).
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
  std::vector<double> packing_fraction, coordination, n_particles;
  std::vector<double> wall_pressure_Pa, wall_shear_Pa;
  std::vector<double> k_mean, k_rr, k_wall, mobilisation;
  std::vector<double> mean_normal_force_N, sliding_fraction, wall_sliding_fraction;
};

// Slabs of height h from the floor (z = 0) up to the highest particle top. `wall_friction` is mu_w (for the
// mobilisation). `surface` gives the depth reference.
SlabProfile stress_profile(const Snapshot& snapshot, double slab_height_m, const Surface& surface,
                           SlabAssignment assignment);

void write_profile(h5::Group& group, const SlabProfile& profile);

// Per-particle Love-Weber stress (Pa, compression positive, symmetric part), over the particle's own volume:
// sigma_i = sym( sum_c f_c (x) (r_i - x_c) ) / (4/3 pi R_i^3), wall contacts included. Summed with the
// volumes as weights it gives the packing's total virial (docs/physics.md §6.1, particle form).
std::vector<Eigen::Matrix3d> particle_stress(const Snapshot& snapshot);

// Normal-force distributions P(f/<f>) on log-spaced bins for interior depth bands, the floor and the side
// wall, each normalised by its own mean; written to /statistics.
void write_contact_statistics(h5::Group& group, const Snapshot& snapshot, const Surface& surface,
                              double particle_diameter_m);

// The final-packing measurements of a run: /profile/centre, /profile/branch and /statistics (replaced if
// present). Used by the run itself and by `dem profile`.
void write_packing_measurements(h5::Group& root, const Snapshot& snapshot, double slab_height_m,
                                double particle_diameter_m);

}  // namespace dem
