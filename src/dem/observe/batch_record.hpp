// What the feeding protocol records after each batch has settled: one row of /batches (docs/run-file.md).
#pragma once

#include <cstdint>

#include "scene/scene.hpp"
#include "step/system.hpp"

namespace dem {

struct BatchRecord {
  double time_s = 0;
  std::int64_t n_particles = 0;
  double mass_kg = 0, fill_height_m = 0, max_top_m = 0;
  double bottom_force_z_N = 0, bottom_stress_Pa = 0, wall_force_z_N = 0, wall_force_normal_N = 0;
  double kinetic_energy_J = 0, settle_time_s = 0;
  std::int64_t settled = 0;
};

// Observes the system after a batch (reads it, changes nothing): mass, fill height (free surface), highest
// top, floor and wall forces, kinetic energy, with whether and after how long the batch met the settling
// criterion.
BatchRecord record_batch(const System& system, const Scene& scene, bool settled, double settle_time_s);

}  // namespace dem
