#include "protocol/settling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "observe/measure.hpp"

namespace dem {

bool SettleCriterion::accepts(double time_s, double elapsed_s, double energy_per_mgd, double floor_force_N,
                              double supported_force_N, double weight_N, double batch_supported_N,
                              double batch_weight_N) {
  const SettleSettings& c = settings_;
  window_.emplace_back(time_s, floor_force_N);
  // Keep the samples of the last `window` seconds plus the newest one at or before its start.
  const double window_start = time_s - c.window_s + 0.5 * dt_s_;
  while (window_.size() > 1 && window_[1].first <= window_start) window_.erase(window_.begin());
  bool steady = window_.front().first <= window_start;
  if (steady) {
    double lo = window_.front().second, hi = lo, sum = 0;
    for (const auto& [t, f] : window_) {
      lo = std::min(lo, f);
      hi = std::max(hi, f);
      sum += f;
    }
    const double mean = sum / static_cast<double>(window_.size());
    steady = hi - lo <= c.force_tolerance * std::abs(mean);
  }
  // The floor force's steadiness alone holds for a floor force that stays 0 (hi - lo <= tol |mean| is
  // 0 <= 0): a particle in the air is not at rest.
  // Nor is a small batch in the air above a resting packing, which carries the packing's weight (a sphere
  // fed onto nine at rest: 9/10 of the weight carried): the batch's own contacts must carry half of its.
  const bool supported = supported_force_N >= kSupportedWeightFraction * weight_N &&
                         batch_supported_N >= kSupportedWeightFraction * batch_weight_N;
  return elapsed_s >= c.min_time_s && energy_per_mgd < c.kinetic_energy_per_mgd && steady && supported;
}

double kinetic_energy_per_mgd(const System& system, const Scene& scene) {
  const double d = scene.particle_diameter_m;
  const double g = scene.system.gravity_m_s2.norm();
  const double unit_energy = scene.particle_density_kg_m3 * M_PI / 6.0 * d * d * d * g * d;  // m g d
  return system.kinetic_energy_J() / static_cast<double>(system.particles().size()) / unit_energy;
}

SettleResult settle(System& system, const Scene& scene, const std::function<void()>& after_each_interval,
                    FeedingObserver* observer, std::size_t batch_begin) {
  const SettleSettings& c = scene.feeding.settle;
  const double dt = scene.system.dt_s;
  const std::uint64_t steps_per_check = c.steps_per_check(dt);
  const double t0 = system.time_s();
  SettleCriterion criterion(c, dt);
  // The particles' weight (their masses do not change while they settle); -g_z, as the floor and wall
  // forces are z components.
  const Particles& p = system.particles();
  const double g_z = scene.system.gravity_m_s2.z();
  double mass = 0, batch_mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass[i];
    if (i >= batch_begin) batch_mass += p.mass[i];
  }
  const double weight = -mass * g_z, batch_weight = -batch_mass * g_z;
  // The contact forces on the batch (z): each particle's force of the last step less its weight.
  auto batch_support = [&] {
    double f = 0;
    for (std::size_t i = batch_begin; i < p.size(); ++i) f += p.force[i].z() - p.mass[i] * g_z;
    return f;
  };
  for (;;) {
    {
      const ObservedPhase steps(observer, FeedingPhase::Steps);
      // The energy check on the interval's last step (System::EnergyCheckAt: no pass of its own).
      system.advance(steps_per_check, System::EnergyCheckAt::LastStep);
    }
    const ObservedPhase checks(observer, FeedingPhase::SettleChecks);
    after_each_interval();
    const double elapsed = system.time_s() - t0;
    const BoundaryForces boundary = boundary_forces(system);
    const double force = boundary.floor_force_z_N;
    const double supported = boundary.floor_force_z_N + boundary.wall_force_z_N;
    const double energy = kinetic_energy_per_mgd(system, scene);
    const double batch_supported = batch_support();
    const bool accepted =
        criterion.accepts(system.time_s(), elapsed, energy, force, supported, weight, batch_supported, batch_weight);
    if (observer != nullptr)
      observer->settle_check({system.time_s(), elapsed, energy, force, system.step_count(),
                              system.neighbors().builds(), accepted, supported, weight, batch_supported,
                              batch_weight});
    if (accepted) return {true, elapsed};
    if (elapsed >= c.max_time_s) return {false, elapsed};
  }
}

}  // namespace dem
