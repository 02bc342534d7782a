// Settling of a batch: the system is advanced in intervals of feeding.settle.check_interval until the
// scene's criterion holds (docs/scene.md, feeding.settle) or its time limit is reached.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "protocol/feeding_observer.hpp"
#include "scene/scene.hpp"
#include "step/system.hpp"

namespace dem {

struct SettleResult {
  bool settled = false;  // the criterion held (false: stopped at feeding.settle.max_time)
  double time_s = 0;     // simulated time the batch took
};

// The settling criterion of one batch, fed one check after another. Settled once, at least
// feeding.settle.min_time after the start: the mean kinetic energy per particle is below
// kinetic_energy_per_mgd (in units of m g d), the floor force has varied by at most force_tolerance of
// its mean over the last feeding.settle.window, the floor and side wall together carry at least half
// the packing's weight (kSupportedWeightFraction; a packing at rest carries all of it, while a sphere at
// the top of a bounce has a floor force steadily 0 and no kinetic energy), and the contacts carry at least
// half the weight of the batch being settled (the same fraction: at rest the contact forces on the batch
// balance its weight exactly, whatever the packing below; a batch of one sphere at the top of a bounce on a
// packing of nine passed the packing's condition, which it carried to 9/10). settle() feeds it the running
// system's values; a replay of
// recorded checks with other settings (bench/fill_profile: what a shorter window would cost) gives the check
// at which the batch would have been accepted, since the trajectory up to that check does not depend on
// the criterion.
class SettleCriterion {
 public:
  // The share of the weight that floor and wall must carry: at rest they carry all of it (docs/physics.md
  // §4, V11, to 0.1%), so half separates a resting packing from one whose particles are in the air.
  static constexpr double kSupportedWeightFraction = 0.5;

  SettleCriterion(const SettleSettings& settings, double dt_s) : settings_(settings), dt_s_(dt_s) {}
  // One check at absolute simulated time `time_s`, `elapsed_s` after the batch's settling began;
  // `supported_force_N` is the floor's plus the side wall's force on the particles (z), `weight_N` their
  // weight; `batch_supported_N` the contact forces' sum on the batch's particles (z: pairs and walls),
  // `batch_weight_N` the batch's weight.
  bool accepts(double time_s, double elapsed_s, double energy_per_mgd, double floor_force_N,
               double supported_force_N, double weight_N, double batch_supported_N, double batch_weight_N);

 private:
  SettleSettings settings_;
  double dt_s_;
  std::vector<std::pair<double, double>> window_;  // (time, floor force)
};

// The mean kinetic energy per particle in units of m g d (m: a sphere of the nominal diameter), as the
// criterion reads it.
double kinetic_energy_per_mgd(const System& system, const Scene& scene);

// Runs the criterion on the system. `after_each_interval` runs after every check interval's steps: the run
// loop throws from it to stop on a signal at a point where no file is being written. `observer` (optional)
// is told the phases (Steps, SettleChecks) and every check's values. The batch being settled is the
// particles from index `batch_begin` on (insert_batch appends them; 0: the whole packing).
SettleResult settle(System& system, const Scene& scene, const std::function<void()>& after_each_interval,
                    FeedingObserver* observer = nullptr, std::size_t batch_begin = 0);

}  // namespace dem
