// The pair loop's contact kernel: the contact law evaluated over a batch of contacts in SIMD lanes.
//
// The force sweep (step/forces.cpp) walks the neighbour list, tests each listed pair and copies each contact's
// geometry and state into a ContactBatch (structure of arrays); when the batch is full it calls
// evaluate_batch, whose loops (the law's three stages, evaluate_contacts) the compiler vectorises (plain
// doubles, no aliasing: #pragma GCC ivdep; the law's selects as blends), and then adds the results to the
// particles in the pair loop's own order. The wall contacts go through the same kernel in a batch of their
// own. In a settled packing contacts and open pairs alternate unpredictably along a row, so a loop over the
// listed pairs could not be vectorised; the batch holds contacts only.
//
// One source, three compilations: baseline x86-64 (SSE2, two lanes), AVX2 (four) and AVX-512 (eight), picked
// once at run time by what the CPU supports (simd_level). Square root and division are correctly rounded in
// every instruction set and nothing is fused into an FMA (-ffp-contract=off), so every lane gives the bits
// the scalar law gives: the choice changes the speed, never the results (ContactBatch tests check it).
#pragma once

#include <cmath>
#include <cstdint>

#include "law/contact_law.hpp"

namespace dem {

enum class SimdLevel { Baseline = 0, Avx2 = 1, Avx512 = 2 };
// The best level this CPU supports.
// The levels are Google Highway's targets AVX2 (AVX2, FMA, BMI2, F16C) and AVX3 (AVX-512 F, VL, DQ, BW), as
// detected by Highway, since the lane kernels (step/simd_kernels.hpp) are compiled for those.
SimdLevel best_simd_level();
// The level in use: the best, unless lowered by set_simd_level or the environment variable DEM_SIMD
// (baseline, avx2 or avx512; a level the CPU lacks is refused with an error naming it).
SimdLevel simd_level();
void set_simd_level(SimdLevel level);  // throws std::invalid_argument above best_simd_level()
const char* simd_level_name(SimdLevel level);

struct ContactBatch {
  // 26 KB in all (51 arrays of 64 doubles and the indices), 23 KB of it used by a law of one history slot:
  // the batch stays in a core's L1 data cache (32 KB or more) between its passes (static_assert below).
  static constexpr int kCapacity = 64;
  int count = 0;
  // In: per contact, from the pair loop.
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity];  // r_j - r_i (minimum image), m
  alignas(64) double dist_sq[kCapacity];                           // |r_j - r_i|^2 < reach^2
  alignas(64) double reach[kCapacity];                             // R_i + R_j
  alignas(64) double radius_i[kCapacity], radius_j[kCapacity];
  alignas(64) double vx[kCapacity], vy[kCapacity], vz[kCapacity];  // v_i - v_j
  alignas(64) double wix[kCapacity], wiy[kCapacity], wiz[kCapacity];
  alignas(64) double wjx[kCapacity], wjy[kCapacity], wjz[kCapacity];
  // The history, in and out: the law's slots (law/history.hpp), x, y and z of slot s in history[3 s + 0..2].
  // Only the law's slots are read and written; the others stay untouched (and out of the cache).
  alignas(64) double history[3 * kMaxHistoryVectors][kCapacity];
  alignas(64) double radius_eff[kCapacity], sqrt_radius_eff[kCapacity], mass_eff[kCapacity];
  // Out: force on i, torques on j and on i, the tangential force and |F_n| (for observers), sliding.
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  alignas(64) double tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  alignas(64) double tix[kCapacity], tiy[kCapacity], tiz[kCapacity];
  alignas(64) double ftx[kCapacity], fty[kCapacity], ftz[kCapacity];
  alignas(64) double normal_N[kCapacity];
  alignas(64) double sliding[kCapacity];  // 1 or 0 (a double: a byte store would halve the SIMD width)
  // Model A laws only (Law::per_particle_rolling): mu_r F_cn, the contact's share of each particle's rolling
  // resistance bound (docs/physics.md §2.5); their rolling torque is not in tix/tjx.
  alignas(64) double rolling_resistance[kCapacity];
  // The overlap. In a batch of wall contacts (evaluate_batch<Law, true>) given by the wall, d above holding
  // the unit normal towards the wall, and the j side is the wall (no radius, spin or finite inertia); in a
  // batch of pair contacts written by the kernel's first pass (see evaluate_contacts).
  alignas(64) double overlap[kCapacity];
  // Written by the kernel's first pass for its others (see evaluate_contacts): the unit normal, the overlap
  // rate u . n and the tangential slip velocity u_t.
  alignas(64) double nx[kCapacity], ny[kCapacity], nz[kCapacity];
  alignas(64) double overlap_rate[kCapacity];
  alignas(64) double slip_tx[kCapacity], slip_ty[kCapacity], slip_tz[kCapacity];
  // Where each contact came from: its pair index (or, for a wall contact, the wall) and particle i.
  std::uint32_t pair[kCapacity], particle[kCapacity];

  // Equal spheres: every contact has the same reach, radii, effective radius and mass, so they are
  // written into all lanes once (fill_equal_spheres) instead of per contact; `equal_filled` says whether the
  // lanes hold them (a batch filled per contact no longer does).
  struct EqualSpheres {
    double radius = 0, reach = 0, radius_eff = 0, sqrt_radius_eff = 0, mass_eff = 0;
    bool operator==(const EqualSpheres&) const = default;
  };
  bool equal_filled = false;
  EqualSpheres equal;
  void fill_equal_spheres(const EqualSpheres& e) {
    if (equal_filled && equal == e) return;
    for (int l = 0; l < kCapacity; ++l) {
      reach[l] = e.reach;
      radius_i[l] = radius_j[l] = e.radius;
      radius_eff[l] = e.radius_eff;
      sqrt_radius_eff[l] = e.sqrt_radius_eff;
      mass_eff[l] = e.mass_eff;
    }
    equal = e;
    equal_filled = true;
  }
};
static_assert(sizeof(ContactBatch) <= 32 * 1024, "the batch no longer fits a 32 KB L1 data cache (see kCapacity)");

// Lane l of the batch: the geometry (distance, normal, overlap, slip velocity) and the law, exactly as the
// scalar pair loop and wall contact wrote it before the batches (same expressions, same order), in three
// passes over the lanes (below).
// Details = false: without the outputs only observers read (ftx/fty/ftz, normal_N, sliding), which the force
// sweep needs only on the evaluations that record them (ForcePass::record_details); the others are the same.
// TorquePass: the force pass stores the normal and tangential forces and the rolling torques as the law
// gives them, and a fourth pass adds them up into the force on i and the torques (the same expressions, so
// the same bits): the force pass then ends at its last division instead of waiting on it with the cross
// products and sums still to do (see evaluate_batch_avx2).
template <class Law, bool Wall, bool Details = true, bool TorquePass = false>
DEM_LAW_INLINE void evaluate_contacts(const Law& law_in, const PairCoefficients& c_in, double dt_s, ContactBatch& b) {
  const Law law = law_in;  // local copies: provably not aliased by the batch's arrays
  const PairCoefficients c = c_in;
  const int count = b.count;
  // The law's history slots: a constant for a compiled law, the registered law's for the generic one.
  const int history_vectors = law.history_vectors();
  // Three passes over the contacts, the law's three stages (ContactLaw::evaluate): the geometry and the slip,
  // the history's advance, the forces. Apart, each loop body is shorter, so that the core overlaps the square
  // roots and divisions of several contacts (each stage's chain waits on them) and the vectors fit the
  // registers better (bench/BENCHMARKS.md, tenth session). The same expressions in the same order: the
  // same bits as one pass.
  const auto input = [&](int l) {
    LawInput in;
    in.overlap_m = b.overlap[l];
    in.normal = PlainVec3(b.nx[l], b.ny[l], b.nz[l]);
    in.omega_i = PlainVec3(b.wix[l], b.wiy[l], b.wiz[l]);
    if constexpr (Wall) in.omega_j = PlainVec3{};
    else in.omega_j = PlainVec3(b.wjx[l], b.wjy[l], b.wjz[l]);
    in.radius_eff_m = b.radius_eff[l];
    in.sqrt_radius_eff = b.sqrt_radius_eff[l];
    in.mass_eff_kg = b.mass_eff[l];
    in.dt_s = dt_s;
    return in;  // without slip_velocity: the later stages read its parts
  };
#pragma GCC ivdep
  for (int l = 0; l < count; ++l) {
    LawInput in;
    const double ri = b.radius_i[l];
    in.omega_i = PlainVec3(b.wix[l], b.wiy[l], b.wiz[l]);
    if constexpr (Wall) {
      in.overlap_m = b.overlap[l];
      in.normal = PlainVec3(b.dx[l], b.dy[l], b.dz[l]);
      in.slip_velocity = PlainVec3(b.vx[l], b.vy[l], b.vz[l]) + cross(ri * in.omega_i, in.normal);
    } else {
      const double rj = b.radius_j[l];
      const double dist = std::sqrt(b.dist_sq[l]);
      in.overlap_m = b.reach[l] - dist;
      in.normal = PlainVec3(b.dx[l] / dist, b.dy[l] / dist, b.dz[l] / dist);
      in.omega_j = PlainVec3(b.wjx[l], b.wjy[l], b.wjz[l]);
      in.slip_velocity =
          PlainVec3(b.vx[l], b.vy[l], b.vz[l]) + cross(ri * in.omega_i + rj * in.omega_j, in.normal);
    }
    const typename Law::SlipParts slip = Law::slip_parts(in);
    b.overlap[l] = in.overlap_m;
    b.nx[l] = in.normal.x, b.ny[l] = in.normal.y, b.nz[l] = in.normal.z;
    b.overlap_rate[l] = slip.overlap_rate;
    b.slip_tx[l] = slip.tangential.x, b.slip_ty[l] = slip.tangential.y, b.slip_tz[l] = slip.tangential.z;
  }
#pragma GCC ivdep
  for (int l = 0; l < count; ++l) {
    const LawInput in = input(l);
    const PlainVec3 slip_t(b.slip_tx[l], b.slip_ty[l], b.slip_tz[l]);
    PlainVec3 h[Law::kHistoryVectors];
    for (int s = 0; s < history_vectors; ++s)
      h[s] = PlainVec3(b.history[3 * s][l], b.history[3 * s + 1][l], b.history[3 * s + 2][l]);
    law.advance_history(in, slip_t, h);
    for (int s = 0; s < history_vectors; ++s)
      b.history[3 * s][l] = h[s].x, b.history[3 * s + 1][l] = h[s].y, b.history[3 * s + 2][l] = h[s].z;
  }
#pragma GCC ivdep
  for (int l = 0; l < count; ++l) {
    const LawInput in = input(l);
    const double ri = b.radius_i[l], rj = b.radius_j[l];
    const typename Law::SlipParts slip{b.overlap_rate[l], PlainVec3(b.slip_tx[l], b.slip_ty[l], b.slip_tz[l])};
    PlainVec3 h[Law::kHistoryVectors];
    for (int s = 0; s < history_vectors; ++s)
      h[s] = PlainVec3(b.history[3 * s][l], b.history[3 * s + 1][l], b.history[3 * s + 2][l]);
    const LawOutput o = law.evaluate_advanced(c, in, slip, h);
    if constexpr (TorquePass) {  // the parts, in the outputs' slots; summed below
      for (int s = 0; s < history_vectors; ++s)
        b.history[3 * s][l] = h[s].x, b.history[3 * s + 1][l] = h[s].y, b.history[3 * s + 2][l] = h[s].z;
      b.ftx[l] = o.tangential_force.x, b.fty[l] = o.tangential_force.y, b.ftz[l] = o.tangential_force.z;
      b.fx[l] = o.normal_force.x, b.fy[l] = o.normal_force.y, b.fz[l] = o.normal_force.z;
      b.tjx[l] = o.rolling_torque_j.x, b.tjy[l] = o.rolling_torque_j.y, b.tjz[l] = o.rolling_torque_j.z;
      b.tix[l] = o.rolling_torque_i.x, b.tiy[l] = o.rolling_torque_i.y, b.tiz[l] = o.rolling_torque_i.z;
      if constexpr (Details) {
        b.normal_N[l] = o.normal.total_N;
        b.sliding[l] = o.sliding ? 1.0 : 0.0;
      }
      if constexpr (Law::per_particle_rolling) b.rolling_resistance[l] = o.rolling_resistance_Nm;
      continue;
    }
    const PlainVec3 arm_cross_ft = cross(in.normal, o.tangential_force);  // n x F_t
    const PlainVec3 force_on_i = o.normal_force + o.tangential_force;
    const PlainVec3 torque_on_j = rj * arm_cross_ft + o.rolling_torque_j;
    const PlainVec3 torque_on_i = ri * arm_cross_ft + o.rolling_torque_i;
    for (int s = 0; s < history_vectors; ++s)
      b.history[3 * s][l] = h[s].x, b.history[3 * s + 1][l] = h[s].y, b.history[3 * s + 2][l] = h[s].z;
    b.fx[l] = force_on_i.x, b.fy[l] = force_on_i.y, b.fz[l] = force_on_i.z;
    b.tjx[l] = torque_on_j.x, b.tjy[l] = torque_on_j.y, b.tjz[l] = torque_on_j.z;
    b.tix[l] = torque_on_i.x, b.tiy[l] = torque_on_i.y, b.tiz[l] = torque_on_i.z;
    if constexpr (Details) {
      b.ftx[l] = o.tangential_force.x, b.fty[l] = o.tangential_force.y, b.ftz[l] = o.tangential_force.z;
      b.normal_N[l] = o.normal.total_N;
      b.sliding[l] = o.sliding ? 1.0 : 0.0;
    }
    if constexpr (Law::per_particle_rolling) b.rolling_resistance[l] = o.rolling_resistance_Nm;
  }
  if constexpr (TorquePass) {
#pragma GCC ivdep
    for (int l = 0; l < count; ++l) {
      const double ri = b.radius_i[l], rj = b.radius_j[l];
      const PlainVec3 normal(b.nx[l], b.ny[l], b.nz[l]);
      const PlainVec3 tangential_force(b.ftx[l], b.fty[l], b.ftz[l]);
      const PlainVec3 arm_cross_ft = cross(normal, tangential_force);  // n x F_t
      const PlainVec3 force_on_i = PlainVec3(b.fx[l], b.fy[l], b.fz[l]) + tangential_force;
      const PlainVec3 torque_on_j = rj * arm_cross_ft + PlainVec3(b.tjx[l], b.tjy[l], b.tjz[l]);
      const PlainVec3 torque_on_i = ri * arm_cross_ft + PlainVec3(b.tix[l], b.tiy[l], b.tiz[l]);
      b.fx[l] = force_on_i.x, b.fy[l] = force_on_i.y, b.fz[l] = force_on_i.z;
      b.tjx[l] = torque_on_j.x, b.tjy[l] = torque_on_j.y, b.tjz[l] = torque_on_j.z;
      b.tix[l] = torque_on_i.x, b.tiy[l] = torque_on_i.y, b.tiz[l] = torque_on_i.z;
    }
  }
}

// The three compilations of the kernel (the attribute widens the instruction set; the law inlined into it
// is compiled with it). Wall: the batch holds wall contacts (see ContactBatch::overlap).
template <class Law, bool Wall, bool Details>
void evaluate_batch_baseline(const Law& law, const PairCoefficients& c, double dt_s, ContactBatch& b) {
  evaluate_contacts<Law, Wall, Details>(law, c, dt_s, b);
}
#if defined(__x86_64__) && defined(__GNUC__)
#define DEM_HAVE_X86_SIMD_LEVELS 1
// AVX2 with GCC's instruction scheduling before register allocation, pressure-aware (-fschedule-insns
// -fsched-pressure; off by default on x86-64): with 4 lanes a vector the kernel waits on its chain of square
// roots and divisions, and with 16 ymm registers it spills, so ordering independent work into the waits pays;
// scheduling reorders instructions, never the arithmetic (the same bits). Paired one-thread A/B on a Zen 5's
// AVX2 lanes: 1.028x (matched law), 1.041x (Table 1); at AVX-512 (32 registers, twice the lanes) 1.006x, so
// not there (bench/BENCHMARKS.md, ninth session). The seventh session's unroll-loops + schedule-insns without
// the pressure model gave 0.98x on a Zen 3.
// With a torque per pair (LIGGGHTS' relative rolling) the sums in a pass of their own (TorquePass): the
// contact kernel alone 1.07x faster (bench_contact_kernel), the step 1.00-1.03x (paired one-thread A/Bs of
// the settled base packing on a Zen 5's AVX2 lanes, noisy); without (Table 1's law, model A) 0.95x and
// 0.97x, and at AVX-512 0.97x, so not there (bench/BENCHMARKS.md, eleventh session).
template <class Law, bool Wall, bool Details>
[[gnu::target("avx2"), gnu::optimize("schedule-insns", "sched-pressure")]] void evaluate_batch_avx2(const Law& law, const PairCoefficients& c, double dt_s,
                                                  ContactBatch& b) {
  constexpr bool kTorquePass = decltype(Law::rolling)::pair_torque && !decltype(Law::rolling)::per_particle;
  evaluate_contacts<Law, Wall, Details, kTorquePass>(law, c, dt_s, b);
}
template <class Law, bool Wall, bool Details>
[[gnu::target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")]] void evaluate_batch_avx512(
    const Law& law, const PairCoefficients& c, double dt_s, ContactBatch& b) {
  evaluate_contacts<Law, Wall, Details>(law, c, dt_s, b);
}
#endif

template <class Law, bool Wall, bool Details>
void evaluate_batch_with(const Law& law, const PairCoefficients& c, double dt_s, ContactBatch& b, SimdLevel level) {
#if defined(DEM_HAVE_X86_SIMD_LEVELS)
  if (level == SimdLevel::Avx512) return evaluate_batch_avx512<Law, Wall, Details>(law, c, dt_s, b);
  if (level == SimdLevel::Avx2) return evaluate_batch_avx2<Law, Wall, Details>(law, c, dt_s, b);
#endif
  (void)level;
  evaluate_batch_baseline<Law, Wall, Details>(law, c, dt_s, b);
}
// details = false leaves normal_N and sliding unwritten, and ftx/fty/ftz unwritten or holding the tangential
// force as the kernel's scratch (TorquePass); observers read them only after an evaluation with details.
template <class Law, bool Wall = false>
void evaluate_batch(const Law& law, const PairCoefficients& c, double dt_s, ContactBatch& b, SimdLevel level,
                    bool details = true) {
  if (details) return evaluate_batch_with<Law, Wall, true>(law, c, dt_s, b, level);
  evaluate_batch_with<Law, Wall, false>(law, c, dt_s, b, level);
}

}  // namespace dem
