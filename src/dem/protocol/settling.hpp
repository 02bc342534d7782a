// Settling of a batch: the system is advanced in intervals of feeding.settle.check_interval until the
// scene's criterion holds (docs/scene.md, feeding.settle) or its time limit is reached.
#pragma once

#include <functional>

#include "scene/scene.hpp"
#include "step/system.hpp"

namespace dem {

struct SettleResult {
  bool settled = false;  // the criterion held (false: stopped at feeding.settle.max_time)
  double time_s = 0;     // simulated time the batch took
};

// Settled once, at least feeding.settle.min_time after the start: the mean kinetic energy per particle is
// below kinetic_energy_per_mgd (in units of m g d), and the floor force has varied by at most
// force_tolerance of its mean over the last feeding.settle.window. `after_each_interval` runs after every
// check interval's steps: the run loop throws from it to stop on a signal at a point where no file is
// being written.
SettleResult settle(System& system, const Scene& scene, const std::function<void()>& after_each_interval);

}  // namespace dem
