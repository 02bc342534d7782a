#include "protocol/settling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "observe/measure.hpp"

namespace dem {

SettleResult settle(System& system, const Scene& scene, const std::function<void()>& after_each_interval) {
  const SettleSettings& c = scene.feeding.settle;
  const double dt = scene.system.dt_s;
  const double d = scene.particle_diameter_m;
  const double g = scene.system.gravity_m_s2.norm();
  const double unit_energy = scene.particle_density_kg_m3 * M_PI / 6.0 * d * d * d * g * d;  // m g d
  const auto steps_per_check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.check_interval_s / dt)));
  const double t0 = system.time_s();
  std::vector<std::pair<double, double>> window;  // (time, floor force)
  for (;;) {
    system.advance(steps_per_check);
    after_each_interval();
    const double elapsed = system.time_s() - t0;
    const double force = boundary_forces(system).floor_force_z_N;
    window.emplace_back(system.time_s(), force);
    // Keep the samples of the last `window` seconds plus the newest one at or before its start.
    const double window_start = system.time_s() - c.window_s + 0.5 * dt;
    while (window.size() > 1 && window[1].first <= window_start) window.erase(window.begin());
    const double energy = system.kinetic_energy_J() / static_cast<double>(system.particles().size()) / unit_energy;
    bool steady = window.front().first <= window_start;
    if (steady) {
      double lo = window.front().second, hi = lo, sum = 0;
      for (const auto& [t, f] : window) {
        lo = std::min(lo, f);
        hi = std::max(hi, f);
        sum += f;
      }
      const double mean = sum / static_cast<double>(window.size());
      steady = hi - lo <= c.force_tolerance * std::abs(mean);
    }
    if (elapsed >= c.min_time_s && energy < c.kinetic_energy_per_mgd && steady) return {true, elapsed};
    if (elapsed >= c.max_time_s) return {false, elapsed};
  }
}

}  // namespace dem
