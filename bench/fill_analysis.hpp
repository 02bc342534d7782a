// What the settling criterion costs, from the checks of one batch as settle() reported them
// (FeedingObserver::settle_check): when the batch was first at rest by the criterion's own thresholds, how
// many steps and rebuilds came before and after, and when a criterion with other settings would have
// accepted it. Used by bench/fill_profile; tested in tests/bench/test_fill_analysis.cpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "protocol/feeding_observer.hpp"
#include "protocol/settling.hpp"
#include "scene/scene.hpp"

namespace fill_profile {

struct BatchChecks {
  std::uint64_t start_step = 0;      // System::step_count() when the batch's settling began
  std::uint64_t start_rebuilds = 0;  // NeighborList::builds() then
  std::vector<dem::SettleCheck> checks;
};

// "At rest" at check k (k >= 1) by the criterion's thresholds without its window and minimum time: the mean
// kinetic energy per particle below kinetic_energy_per_mgd, the floor force changed by at most
// force_tolerance of the mean of the two checks since the previous check (the force balance seen over one
// check interval, the shortest window the criterion can have), and floor and wall carrying at least half the
// weight, and the contacts at least half the batch's (SettleCriterion::kSupportedWeightFraction). Returns the index of
// the first such check.
inline std::optional<std::size_t> first_rest(const BatchChecks& b, const dem::SettleSettings& s) {
  for (std::size_t k = 1; k < b.checks.size(); ++k) {
    const dem::SettleCheck& now = b.checks[k];
    const double before = b.checks[k - 1].floor_force_N;
    const double mean = 0.5 * (now.floor_force_N + before);
    if (now.energy_per_mgd < s.kinetic_energy_per_mgd &&
        std::abs(now.floor_force_N - before) <= s.force_tolerance * std::abs(mean) &&
        now.supported_force_N >= dem::SettleCriterion::kSupportedWeightFraction * now.weight_N &&
        now.batch_supported_N >= dem::SettleCriterion::kSupportedWeightFraction * now.batch_weight_N)
      return k;
  }
  return std::nullopt;
}

// The first check at which dem::SettleCriterion with `settings` accepts the recorded checks. A replay is
// exact for any settings that accept no later than the run did (the state up to that check is the same);
// it returns nullopt when they would have needed checks after the last recorded one.
inline std::optional<std::size_t> replay_acceptance(const BatchChecks& b, const dem::SettleSettings& settings,
                                                    double dt_s) {
  dem::SettleCriterion criterion(settings, dt_s);
  for (std::size_t k = 0; k < b.checks.size(); ++k) {
    const dem::SettleCheck& c = b.checks[k];
    if (criterion.accepts(c.time_s, c.elapsed_s, c.energy_per_mgd, c.floor_force_N, c.supported_force_N, c.weight_N,
                          c.batch_supported_N, c.batch_weight_N))
      return k;
  }
  return std::nullopt;
}

// Steps and neighbour rebuilds of a batch split at check `split` (its steps count to the first part).
struct Split {
  std::uint64_t steps_before = 0, steps_after = 0;
  std::uint64_t rebuilds_before = 0, rebuilds_after = 0;
};

inline Split split_at(const BatchChecks& b, std::size_t split) {
  Split s;
  const dem::SettleCheck& at = b.checks.at(split);
  const dem::SettleCheck& last = b.checks.back();
  s.steps_before = at.step - b.start_step;
  s.steps_after = last.step - at.step;
  s.rebuilds_before = at.rebuilds - b.start_rebuilds;
  s.rebuilds_after = last.rebuilds - at.rebuilds;
  return s;
}

}  // namespace fill_profile
