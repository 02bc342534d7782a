// The force sweep's lane kernels: the pair test, the flush's gather, the velocity-Verlet kicks and drift and
// model A's rolling torque, in SIMD lanes; and the neighbour rebuild's candidate test.
//
// One source (step/simd_kernels.cpp), written with Google Highway's portable vector operations and compiled by
// Highway once per instruction set: AVX2 (four doubles a vector) and AVX-512 (eight). The SIMD level in use
// (simd_level(), step/contact_batch.hpp: the best the CPU has, or lowered by DEM_SIMD) picks the compilation at
// run time; at the baseline level (SSE2) the force sweep runs its scalar loops instead (step/forces.cpp). Every
// lane computes the scalar code's operations in its order (no FMA: -ffp-contract=off, and no fused Highway
// operation is used), so every level gives the same bits; the tests compare each compiled level with the
// scalar code lane by lane (tests/test_contact_batch.cpp, tests/test_kick_lanes.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "step/contact_batch.hpp"

namespace dem {

// Whether `level` has lane kernels (AVX2 and AVX-512 do; the baseline runs the scalar loops).
bool has_lane_kernels(SimdLevel level);
// The most pairs one group of the pair test writes into a batch, over every level: the sweep flushes its
// batch when fewer lanes than this are free.
inline constexpr int kMaxLaneWidth = 8;

// The force sweep's pair test (step/forces.cpp) over listed pairs k .. k_end of a neighbour list, a vector of
// pairs at a time: the same arithmetic as the scalar test, so the same contacts. For each pair it sets
// in_contact[k] (0 or 1) and, where a contact has just opened, clears its history; each contact goes to the
// batch (pair, particle, separation, squared distance and, for unequal spheres, reach), in the order of k.
struct PairSweep {
  const double* position = nullptr;         // x, y, z of each particle, consecutive (Vec3's layout), m
  std::uint32_t particles = 0;              // how many
  std::uint32_t prefetch_ahead = 0;         // positions are fetched this many particles ahead of a row
  const double* radius = nullptr;           // per particle; nullptr: equal spheres, every pair of reach `reach`
  double reach = 0;                         // m
  const std::uint32_t* partner = nullptr;   // NeighborList::partner
  const std::uint32_t* pair_row = nullptr;  // NeighborList::pair_row
  std::uint8_t* in_contact = nullptr;       // PairForces::in_contact
  double* history = nullptr;                // NeighborList::history.data()
  std::uint32_t history_doubles = 0;        // per pair: the law's history slots (law/history.hpp) times 3
  bool periodic = false;                    // minimum image with period and 1/period, as fast_minimum_image
  double period[3] = {0, 0, 0}, inverse_period[3] = {0, 0, 0};
};
// Tests pairs from k on until k_end, or until the batch has fewer than kMaxLaneWidth free lanes, and returns
// the next k; the caller flushes the batch when it is that full. Needs has_lane_kernels(level) (and
// 3 * particles < 2^31).
std::uint32_t sweep_pairs(SimdLevel level, const PairSweep& in, std::uint32_t k, std::uint32_t k_end,
                          ContactBatch& b);

// The flush's gather (step/forces.cpp): for the contacts 0 .. b.count - 1 of a batch, whose pair and particle
// i the sweep wrote, the rest of the law's per-contact inputs: v_i - v_j, w_i, w_j and the pair's history,
// a vector of contacts at a time (each contact's three components by one load and a transposition, as the
// pair test's positions). The one arithmetic operation, v_i - v_j, is the scalar code's, so the same bits.
// Lanes from b.count to the end of the last vector are written too (with the last contact's values), never
// read. The particles' state is fetched prefetch_ahead places ahead of each contact's particle i.
struct ContactGather {
  const std::uint32_t* partner = nullptr;   // NeighborList::partner
  const double* velocity = nullptr;         // m/s, 3 per particle
  const double* angular_velocity = nullptr; // rad/s, 3 per particle
  const double* history = nullptr;          // NeighborList::history.data()
  std::uint32_t history_doubles = 0;        // per pair: the law's history slots (law/history.hpp) times 3
  std::uint32_t prefetch_ahead = 0;         // particles
  std::uint32_t last = 0;                   // the last particle's index: no fetch beyond it
};
// Needs has_lane_kernels(level); history_doubles must be a multiple of 3 up to 3 kMaxHistoryVectors (else
// std::logic_error).
void gather_contacts(SimdLevel level, const ContactGather& in, ContactBatch& b);

// The neighbour rebuild's candidate test (search/neighbor_list.cpp NeighborList::build): particle i against
// runs of consecutive candidates of the cell-ordered arrays, a vector of candidates at a time, with the
// scalar test's arithmetic (d = x_k - x_i, minimum image with every axis's period as fast_minimum_image,
// |d|^2 = (x^2 + y^2) + z^2 < ((r_i + r_k) + skin)^2, and j > i), so the same pairs in the same order.
struct CandidateTest {
  const double* position = nullptr;         // cell-ordered positions, x, y, z consecutive, m
  const double* radius = nullptr;           // cell-ordered radii, m
  const std::uint32_t* particle = nullptr;  // cell-ordered particle indices
  // The three arrays are read up to kMaxLaneWidth entries past a run's end (never used): they must hold
  // that many more (padding) after the last candidate.
  double position_i[3] = {0, 0, 0};
  double radius_i = 0, skin = 0;  // m
  std::uint32_t i = 0;
  bool periodic = false;  // the minimum image with period and 1/period (0 for an axis without)
  double period[3] = {0, 0, 0}, inverse_period[3] = {0, 0, 0};
};
// Tests the candidates of the runs [runs[2 r], runs[2 r + 1]) for r < run_count, in order, and writes the
// particles that pass to out (in order); returns how many. out must have room for every candidate plus
// kMaxLaneWidth. Needs has_lane_kernels(level) and particle indices below 2^31.
std::uint32_t collect_candidates(SimdLevel level, const CandidateTest& in, const std::uint32_t* runs, int run_count,
                                 std::uint32_t* out);

// The kicks and drift of consecutive particles (the force sweep's finishing pass, step/forces.cpp
// complete_particles). The particle arrays are Vec3 arrays (x, y, z consecutive), so a vector of particles
// is three vectors of their components; each particle's factors (dt/2m, dt/2I) are spread over its three
// lanes. Every value is computed with the scalar code's operations in its order (System::half_kick,
// System::drift_particle, NeighborList::moved_past_half_skin).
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
// Particles begin..end-1: v += (dt/2m) F and w += (dt/2I) T; with drift, once more, then x += dt v, and the
// displacement check. Returns whether a finished particle moved past half the skin (or is not finite).
// Needs has_lane_kernels(level).
bool kick_drift(SimdLevel level, const KickLanes& in, std::size_t begin, std::size_t end);

// Model A's rolling torque of consecutive particles whose sums are complete (docs/physics.md §2.5; the force
// sweep's add_rolling_torque): T += rolling_torque_on_particle(resistance, w, T, I, dt) where the particle's
// resistance bound is not zero, with the scalar function's operations in its order.
struct RollingLanes {
  double* torque = nullptr;                  // N m, 3 per particle: in, and out with the rolling torque
  const double* angular_velocity = nullptr;  // rad/s, 3 per particle
  const double* inertia = nullptr;           // kg m^2, 1 per particle
  const double* resistance = nullptr;        // N m, 1 per particle: the sum of mu_r F_cn of its contacts
  double dt_s = 0;
};
// Particles begin..end-1. Needs has_lane_kernels(level).
void rolling_torque(SimdLevel level, const RollingLanes& in, std::size_t begin, std::size_t end);

}  // namespace dem
