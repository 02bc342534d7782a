#include "observe/batch_record.hpp"

#include "observe/measure.hpp"
#include "observe/snapshot.hpp"

namespace dem {

BatchRecord record_batch(const System& system, const Scene& scene, bool settled, double settle_time_s) {
  BatchRecord r;
  const Particles& p = system.particles();
  r.time_s = system.time_s();
  r.n_particles = static_cast<std::int64_t>(p.size());
  for (double m : p.mass) r.mass_kg += m;
  r.fill_height_m = free_surface(take_snapshot(system), scene.particle_diameter_m).height_m;
  r.max_top_m = max_particle_top(system);
  const BoundaryForces b = boundary_forces(system);
  r.bottom_force_z_N = b.floor_force_z_N;
  r.bottom_stress_Pa = b.floor_force_z_N / system.container().cross_section_m2();
  r.wall_force_z_N = b.wall_force_z_N;
  r.wall_force_normal_N = b.wall_force_normal_N;
  r.kinetic_energy_J = system.kinetic_energy_J();
  r.settled = settled ? 1 : 0;
  r.settle_time_s = settle_time_s;
  return r;
}

}  // namespace dem
