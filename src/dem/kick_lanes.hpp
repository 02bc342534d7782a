// The velocity-Verlet kicks and drift of consecutive particles in AVX-512 lanes (the force sweep's
// finishing pass, forces.cpp complete_particles).
//
// The particle arrays are Vec3 arrays (x, y, z consecutive), so eight particles are three vectors of eight
// doubles; each particle's factors (dt/2m, dt/2I) are spread over its three lanes. Every value is computed
// with the scalar code's operations in its order (System::half_kick, System::drift_particle,
// System::past_half_skin), so the results are the same bits; only the number of particles per instruction
// differs. The kick tests compare both, lane by lane.
#pragma once

#include <cstddef>

namespace dem {

struct KickLanes {
  double* velocity = nullptr;          // m/s, 3 per particle
  double* angular_velocity = nullptr;  // rad/s, 3 per particle
  double* position = nullptr;          // m, 3 per particle
  const double* force = nullptr;       // N
  const double* torque = nullptr;      // N m
  const double* mass = nullptr;        // kg, 1 per particle
  const double* inertia = nullptr;     // kg m^2
  const double* reference = nullptr;   // positions at the last neighbour build (3 per particle), or nullptr
  double half_dt_s = 0, dt_s = 0;
  bool drift = false;                  // after the half kick: the next first half kick and the drift
  double half_skin_sq = 0;             // (skin/2)^2, m^2: the displacement check against `reference`
};

#if defined(__x86_64__) && defined(__GNUC__)
// Particles begin..end-1: v += (dt/2m) F and w += (dt/2I) T; with drift, once more, then x += dt v, and the
// displacement check. Returns whether a finished particle moved past half the skin (or is not finite).
// Needs AVX-512 (SimdLevel::Avx512).
bool kick_drift_avx512(const KickLanes& in, std::size_t begin, std::size_t end);
#endif

}  // namespace dem
