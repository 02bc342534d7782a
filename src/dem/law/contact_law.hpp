// The contact law: pure functions of the contact geometry, the relative motion and the contact's history.
//
// A law is composed at compile time of three independent pieces (the LIGGGHTS/LAMMPS sub-model idea):
//   Normal     : HertzViscoelastic (Kuwabara-Kono/Brilliantov) | HertzRestitution (Tsuji-type, LIGGGHTS "hertz")
//   Tangential : MindlinDeresiewicz (simplified, Yu group)      | MindlinLinearSpring (LIGGGHTS "tangential history")
//   Rolling    : NoRolling | RollingOwnOmega (Zhou model A)     | RollingRelativeOmega (LIGGGHTS "cdt")
// Each piece names itself (kName, the scene's name for it, listed in the registry law/registry.cpp) and
// reads its parameters from the scene (from_settings); a tangential law declares the history it keeps per
// contact (kHistorySlots, law/history.hpp) and rotates, increments and caps it itself. The whitelisted
// combinations are compiled as ContactLaw<N, T, R> (step/forces.cpp); the others run ContactLaw on the
// type-erased pieces of the registry (GenericLaw, law/registry.hpp), the same code through virtual calls.
// Particle-particle and particle-wall contacts use the same code: a wall is the j side with infinite radius,
// mass and inertia and zero velocity (docs/physics.md §2.6; LAMMPS granular_model.h ContactType PAIR/WALL).
//
// Conventions (docs/physics.md §2.1; friction opposes u, i's slip relative to j):
//   n               unit normal from i towards j (towards the wall)
//   overlap         delta_n = R_i + R_j - |r_j - r_i| > 0
//   slip velocity   u = (v_i + w_i x R_i n) - (v_j - w_j x R_j n): velocity of i's surface relative to j's
//   overlap rate    d(delta_n)/dt = u . n  (positive while approaching)
//   all outputs are the force/torques on i from j; j receives the opposite force.
//
// Why plain doubles and no branches: the pair loop evaluates the law over a batch of contacts at a time in a
// loop that the compiler turns into SIMD lanes (step/contact_batch.hpp). That needs arithmetic it can see through
// (PlainVec3, not Eigen's expression templates and SSE intrinsics) and selects instead of branches (every
// lane computes both sides; the unselected one may hold an inf or a NaN, which no one reads). The scalar
// calls (walls, tests) run the very same code, so both give the same bits. Each select keeps the value the
// branchy form gave, signed zeros included. Conditions combine with & and |, not && and ||: an ordered
// comparison may raise an FP exception, so the compiler keeps a short circuit over it as a branch.
#pragma once

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "law/contact_models.hpp"
#include "law/history.hpp"
#include "law/material.hpp"
#include "types.hpp"

namespace dem {

// The pieces below are small and called once per contact from the pair loop: inlining them all keeps the
// contact's values in registers (an out-of-line call spills every vector register on x86-64).
#if defined(__GNUC__)
#define DEM_LAW_INLINE [[gnu::always_inline]] inline
#else
#define DEM_LAW_INLINE inline
#endif

// ---------------------------------------------------------------- plain 3-vectors
// The law's own vector type: three doubles and the few operations the law needs, each written as Eigen
// evaluates it for a Vector3d (component by component; dot and squared norm summed x, y, then z; Eigen's
// cross-product formula), so that a law written with it gives the bits the Eigen form gave.
struct PlainVec3 {
  double x = 0, y = 0, z = 0;
  PlainVec3() = default;
  constexpr PlainVec3(double a, double b, double c) : x(a), y(b), z(c) {}
  explicit PlainVec3(const Vec3& v) : x(v.x()), y(v.y()), z(v.z()) {}
  Vec3 eigen() const { return Vec3(x, y, z); }
};
DEM_LAW_INLINE PlainVec3 operator+(const PlainVec3& a, const PlainVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
DEM_LAW_INLINE PlainVec3 operator-(const PlainVec3& a, const PlainVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
DEM_LAW_INLINE PlainVec3 operator-(const PlainVec3& a) { return {-a.x, -a.y, -a.z}; }
DEM_LAW_INLINE PlainVec3 operator*(double s, const PlainVec3& a) { return {s * a.x, s * a.y, s * a.z}; }
DEM_LAW_INLINE PlainVec3 operator*(const PlainVec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
DEM_LAW_INLINE double dot(const PlainVec3& a, const PlainVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
DEM_LAW_INLINE double squared_norm(const PlainVec3& a) { return dot(a, a); }
DEM_LAW_INLINE double norm(const PlainVec3& a) { return std::sqrt(squared_norm(a)); }
DEM_LAW_INLINE PlainVec3 cross(const PlainVec3& a, const PlainVec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// cond ? a : b on both sides computed: a select, not a branch, in a SIMD lane.
DEM_LAW_INLINE double select(bool cond, double a, double b) { return cond ? a : b; }
DEM_LAW_INLINE PlainVec3 select(bool cond, const PlainVec3& a, const PlainVec3& b) {
  return {cond ? a.x : b.x, cond ? a.y : b.y, cond ? a.z : b.z};
}

// ---------------------------------------------------------------- inputs and outputs
// What the law sees of one contact, in plain doubles (LawInput) or, for callers that work with Eigen
// vectors, as ContactInput (converted on entry; the same values). No inertia: no law reads one (model A's
// rolling stop takes each particle's own, rolling_torque_on_particle, once its torques are summed).
struct LawInput {
  double overlap_m = 0;       // delta_n > 0
  PlainVec3 normal{0, 0, 1};  // unit, from i towards j
  PlainVec3 slip_velocity;    // u (m/s), see above
  PlainVec3 omega_i;          // rad/s
  PlainVec3 omega_j;          // rad/s (zero for a wall)
  double radius_eff_m = 0;    // R* = R_i R_j/(R_i+R_j), R_i for a wall
  double sqrt_radius_eff = 0; // sqrt(R*) (m^1/2), given with R*: the pair loop takes it once for equal spheres
  double mass_eff_kg = 0;     // m* likewise
  double dt_s = 0;            // the history increment's time step (0: evaluate without advancing it)
};

struct ContactInput {
  double overlap_m = 0;      // delta_n > 0
  Vec3 normal{0, 0, 1};      // unit, from i towards j
  Vec3 slip_velocity{0, 0, 0};  // u (m/s), see above
  Vec3 omega_i{0, 0, 0};     // rad/s
  Vec3 omega_j{0, 0, 0};     // rad/s (zero for a wall)
  double radius_eff_m = 0;   // R* = R_i R_j/(R_i+R_j), R_i for a wall
  double sqrt_radius_eff = 0;  // sqrt(R*) (m^1/2)
  double mass_eff_kg = 0;    // m*
  double dt_s = 0;           // time step

  LawInput plain() const {
    return {overlap_m,    PlainVec3(normal), PlainVec3(slip_velocity), PlainVec3(omega_i), PlainVec3(omega_j),
            radius_eff_m, sqrt_radius_eff,   mass_eff_kg,              dt_s};
  }
};

struct NormalForce {
  double elastic_N = 0;  // Hertz part k_H delta^{3/2}
  double total_N = 0;    // elastic + damping (clamped at 0 where the law says so)
};

struct LawOutput {
  PlainVec3 normal_force;      // on i: -f_n n
  PlainVec3 tangential_force;  // on i
  PlainVec3 rolling_torque_i;
  PlainVec3 rolling_torque_j;
  // Model A (per_particle rolling): mu_r F_cn, this contact's share of each of its particles' rolling
  // resistance bound; the torque itself is set per particle (rolling_torque_on_particle, docs/physics.md §2.5).
  double rolling_resistance_Nm = 0;
  NormalForce normal;
  bool sliding = false;
};

struct ContactOutput {
  Vec3 normal_force{0, 0, 0};      // on i: -f_n n
  Vec3 tangential_force{0, 0, 0};  // on i
  Vec3 rolling_torque_i{0, 0, 0};
  Vec3 rolling_torque_j{0, 0, 0};
  double rolling_resistance_Nm = 0;  // see LawOutput
  NormalForce normal;
  bool sliding = false;

  static ContactOutput from(const LawOutput& o) {
    return {o.normal_force.eigen(),     o.tangential_force.eigen(), o.rolling_torque_i.eigen(),
            o.rolling_torque_j.eigen(), o.rolling_resistance_Nm,    o.normal,
            o.sliding};
  }
};

// ---------------------------------------------------------------- normal models
// Hertz stiffness k_H = (4/3) E* sqrt(R*), F = k_H delta^{3/2} (docs/physics.md §2.2).
DEM_LAW_INLINE double hertz_constant_from_sqrt(const PairCoefficients& c, double sqrt_radius_eff) {
  return 4.0 / 3.0 * c.effective_modulus_Pa * sqrt_radius_eff;
}
inline double hertz_constant(const PairCoefficients& c, double radius_eff_m) {
  return hertz_constant_from_sqrt(c, std::sqrt(radius_eff_m));
}

// Viscoelastic Hertz (Kuwabara & Kono 1987; Brilliantov et al. 1996, PRE 53, 5382), docs/physics.md §2.3:
//   f_n = k_H (delta^{3/2} + p A sqrt(delta) d(delta)/dt),  f_n >= 0,
// with the dissipative constant A in seconds and p = 3/2 (Brilliantov, MercuryDPM, Yade) or 1 (Poeschel &
// Schwager's convention). The force is clamped at zero: no attraction on separation (Mueller & Poeschel 2011).
struct HertzViscoelastic {
  static constexpr const char* kName = "viscoelastic";
  double dissipation_time_s = 2e-5;  // A
  double prefactor = 1.5;            // p
  static HertzViscoelastic from_settings(const ContactModelSettings& s) {
    return {s.dissipation_time_s, s.damping_prefactor};
  }
  // The damping ratio c / (2 sqrt(k_n m*)) of the contact's normal mode, whose stiffness is
  // k_n = dF/d(delta) = (3/2) k_H sqrt(delta) and angular frequency omega_n = sqrt(k_n / m*) (the time-step
  // bound, law/scales.hpp; docs/physics.md §3): the dashpot k_H p A sqrt(delta) is (2/3) p A k_n, so
  // zeta_n = p A omega_n / 3.
  double damping_ratio(double normal_omega_rad_s) const {
    return prefactor * dissipation_time_s * normal_omega_rad_s / 3.0;
  }

  DEM_LAW_INLINE NormalForce operator()(const PairCoefficients& c, const LawInput& in, double overlap_rate) const {
    const double k = hertz_constant_from_sqrt(c, in.sqrt_radius_eff);
    const double sqrt_delta = std::sqrt(in.overlap_m);
    NormalForce f;
    f.elastic_N = k * in.overlap_m * sqrt_delta;
    f.total_N = std::max(0.0, f.elastic_N + k * prefactor * dissipation_time_s * sqrt_delta * overlap_rate);
    return f;
  }
};

// Hertz with a damping that gives a velocity-independent restitution coefficient e (Tsuji et al. 1992 form,
// as LIGGGHTS-PUBLIC src/normal_model_hertz.h; docs/physics.md §2.8):
//   S_n = 2 E* sqrt(R* delta),  gamma_n = 2 sqrt(5/6) |beta| sqrt(S_n m*),  beta = ln e / sqrt(ln^2 e + pi^2),
//   f_n = k_H delta^{3/2} + gamma_n d(delta)/dt.  Not clamped, as LIGGGHTS' default (limitForce off).
struct HertzRestitution {
  static constexpr const char* kName = "restitution";
  double damping_beta = 0;  // |beta|, computed from e when the scene is read
  static HertzRestitution from_settings(const ContactModelSettings& s) {
    return {beta_from_restitution(s.restitution)};
  }
  // The damping ratio of the normal mode (see HertzViscoelastic::damping_ratio): S_n = dF/d(delta) = k_n,
  // so gamma_n = 2 sqrt(5/6) |beta| sqrt(k_n m*) is zeta_n = sqrt(5/6) |beta| at any overlap (§2.8, §3).
  double damping_ratio(double /*normal_omega_rad_s*/) const { return std::sqrt(5.0 / 6.0) * damping_beta; }

  static double beta_from_restitution(double e) {
    const double log_e = std::log(e);
    return std::abs(log_e) / std::sqrt(log_e * log_e + M_PI * M_PI);
  }

  DEM_LAW_INLINE NormalForce operator()(const PairCoefficients& c, const LawInput& in, double overlap_rate) const {
    const double k = hertz_constant_from_sqrt(c, in.sqrt_radius_eff);
    const double sqrt_delta = std::sqrt(in.overlap_m);
    const double stiffness = 2.0 * c.effective_modulus_Pa * in.sqrt_radius_eff * sqrt_delta;  // S_n
    const double gamma = 2.0 * std::sqrt(5.0 / 6.0) * damping_beta * std::sqrt(stiffness * in.mass_eff_kg);
    NormalForce f;
    f.elastic_N = k * in.overlap_m * sqrt_delta;
    f.total_N = f.elastic_N + gamma * overlap_rate;
    return f;
  }
};

// Rotates a tangential history into the current tangent plane keeping its length (LAMMPS pair_granular,
// after Luding 2008), so that a rigid rotation of the pair does not load the spring.
// The scale is sqrt(|d|^2 / |d_projected|^2): one square root instead of two in the chain the force waits on.
// A zero history stays as it is (signed zeros included).
DEM_LAW_INLINE PlainVec3 history_rotated_into_plane(const PlainVec3& d, const PlainVec3& n) {
  const double length_sq = squared_norm(d);
  const PlainVec3 projected = d - dot(d, n) * n;
  const double projected_sq = squared_norm(projected);
  const PlainVec3 rotated = select(projected_sq > 0, projected * std::sqrt(length_sq / projected_sq), PlainVec3{});
  return select(length_sq == 0, d, rotated);
}
// Projects a history on the current tangent plane without rescaling (LIGGGHTS' order, docs/physics.md §2.8).
DEM_LAW_INLINE PlainVec3 history_projected_on_plane(const PlainVec3& d, const PlainVec3& n) {
  return d - dot(d, n) * n;
}

// ---------------------------------------------------------------- tangential models
// Each law declares its history (kHistorySlots: the slots, law/history.hpp) and receives the slots as they
// were stored at the last evaluation (history[0 .. kHistorySlots.size()), in the contact's frame of then):
// it rotates them into the current tangent plane, increments them by u_t dt, applies its cap when sliding,
// and returns the tangential force on i. A contact that opens has its slots reset to zero.
// A law may split off the first two (rotation and increment, which need neither the normal force nor the
// coefficients) as `advance(in, slip_t, history)`, called before operator() on the same slots: the batch
// kernel then runs them in a pass of their own (step/contact_batch.hpp). A law without it does all in
// operator() (tests/two_spring_law.hpp).

// Simplified Mindlin-Deresiewicz (Langston, Tuezuen & Heyes 1994; Yu group), docs/physics.md §2.4:
//   delta_t,max = mu E*/(4 G*) delta_n   [= mu (2-nu)/(2(1-nu)) delta_n for like materials; this general form
//                                         keeps the initial slope equal to Mindlin's 8 G* sqrt(R* delta_n)]
//   |delta_t| < delta_t,max : F = -mu F_cn [1 - (1 - |delta_t|/delta_t,max)^{3/2}] t_hat
//                                 - gamma_t sqrt(6 mu m* F_cn sqrt(1-|delta_t|/delta_t,max)/delta_t,max) u_t
//   otherwise (sliding)     : F = -mu F_cn t_hat, history capped at delta_t,max.
// F_cn is the elastic normal force (Yu's form); gamma_t is a dimensionless damping ratio: the damping
// prefactor equals 2 gamma_t sqrt(m* k_t,tan) with k_t,tan the tangent stiffness.
//
// Damped = false is the same law for gamma_t = 0 (the study's scenes), compiled without the damping term: its
// tangent stiffness, damped force and Coulomb cap (two of the law's seven square roots and two of its ten
// divisions, on the divider the kernel waits on) are not computed. The results are the same bits: with
// gamma_t = 0 the damped force is never selected (`damping_ratio > 0` is false), so the selects return the
// same values (tests/test_contact_batch.cpp, ContactBatch.UndampedMindlinDeresiewiczGivesTheGeneralLawsBits-
// AtZeroDamping, checks it contact by contact; tests/test_law_state.cpp over a whole run). The force sweep
// picks it for a scene without tangential damping (step/forces.cpp, the whitelist); the registry holds the
// general law.
template <bool Damped>
struct MindlinDeresiewiczModel {
  static constexpr const char* kName = "mindlin_deresiewicz";
  // delta_t = the integral of the tangential slip velocity (m), i's relative to j's.
  static constexpr HistorySlot kHistorySlots[] = {{"tangential_displacement", OnSwap::Negate}};
  double damping_ratio = 0;  // gamma_t (0 when !Damped)
  static MindlinDeresiewiczModel from_settings(const ContactModelSettings& s) {
    if (!Damped && s.tangential_damping_ratio != 0)  // a programming error: the whitelist checks it first
      throw std::logic_error("the undamped Mindlin-Deresiewicz kernel needs contact.tangential.damping_ratio = 0");
    return {Damped ? s.tangential_damping_ratio : 0.0};
  }

  // The tangential mode of the contact (the time-step bound, law/scales.hpp; docs/physics.md §3): its stiffness
  // dF_t/d(delta_t) at delta_t = 0, the initial slope 1.5 mu F_cn / delta_t,max = (3/2) k_H sqrt(delta_n)
  // 4 G*/E* = 8 G* sqrt(R* delta_n) (Mindlin's, whatever mu), and its damping ratio: the damping
  // 2 gamma_t sqrt(m* k_t,tan) is zeta_t = gamma_t.
  static double mode_stiffness(const PairCoefficients& c, double radius_eff_m, double overlap_m) {
    return 8.0 * c.effective_shear_modulus_Pa * std::sqrt(radius_eff_m * overlap_m);
  }
  double mode_damping_ratio() const { return damping_ratio; }

  // The history's advance (see ContactLaw::advance_history): rotated keeping |delta_t|, then incremented (§2.4).
  DEM_LAW_INLINE void advance(const LawInput& in, const PlainVec3& slip_t, PlainVec3* history) const {
    history[0] = history_rotated_into_plane(history[0], in.normal) + slip_t * in.dt_s;
  }
  // The force and the cap, from the advanced history.
  DEM_LAW_INLINE PlainVec3 operator()(const PairCoefficients& c, const LawInput& in, const NormalForce& fn,
                                      const PlainVec3& slip_t, PlainVec3* history, bool& sliding) const {
    const double mu = c.sliding_friction;
    const double limit_N = mu * fn.elastic_N;
    const double max_displacement_m = c.sliding_displacement_per_overlap * in.overlap_m;  // mu E*/(4 G*) delta_n
    const PlainVec3 d = history[0];  // advanced
    const double displacement = norm(d);
    // Sliding: the history is capped at delta_t,max and F = -mu F_cn t_hat (nothing to cap at |d| = 0).
    const bool slides = displacement >= max_displacement_m;
    const bool empty = displacement == 0;
    const PlainVec3 capped = d * (max_displacement_m / displacement);
    const PlainVec3 sliding_force = -limit_N / max_displacement_m * capped;
    // Sticking. The reciprocals are taken apart from the chain sqrt -> xi -> sqrt(xi) that the force waits
    // on, so that the divisions overlap with it (perf found the chain the pair loop's longest; bench/BENCHMARKS.md).
    const double xi = 1.0 - displacement * (1.0 / max_displacement_m);
    PlainVec3 force = select(displacement > 0,
                             (-limit_N * (1.0 - xi * std::sqrt(xi)) * (1.0 / displacement)) * d, PlainVec3{});
    // Without damping |F| = mu F_cn (1 - xi^{3/2}) < mu F_cn: only the damping can push it past Coulomb.
    // (In the damped law computed whether or not gamma_t > 0, and selected: a branch would stop the
    // vectoriser. The undamped one does without it.)
    bool damped_past_coulomb = false;
    if constexpr (Damped) {
      const double tangent_stiffness = 1.5 * limit_N * std::sqrt(xi) / max_displacement_m;
      const PlainVec3 damped = force - 2.0 * damping_ratio * std::sqrt(in.mass_eff_kg * tangent_stiffness) * slip_t;
      const double magnitude = norm(damped);
      damped_past_coulomb = (damping_ratio > 0) & (magnitude > limit_N);  // cap it
      force = select(damping_ratio > 0, select(damped_past_coulomb, damped * (limit_N / magnitude), damped), force);
    }
    sliding = slides | damped_past_coulomb;
    history[0] = select(slides & !empty, capped, d);
    return select(slides, select(empty, PlainVec3{}, sliding_force), force);
  }
};
using MindlinDeresiewicz = MindlinDeresiewiczModel<true>;           // the registered law
using MindlinDeresiewiczUndamped = MindlinDeresiewiczModel<false>;  // gamma_t = 0: the compiled kernels

// Linear Mindlin spring with Coulomb cap (LIGGGHTS-PUBLIC src/tangential_model_history.h; docs/physics.md §2.8):
//   k_t = 8 G* sqrt(R* delta_n),  F = -k_t delta_t - 2 gamma_t sqrt(k_t m*) u_t,
//   sliding when k_t |delta_t| > mu |F_n|: history rescaled to mu |F_n| / k_t, F = -mu |F_n| t_hat (no damping).
// LIGGGHTS' default tangential damping corresponds to gamma_t = sqrt(5/6) |beta| (beta from the restitution).
// The history is updated in LIGGGHTS' order: incremented by u_t dt, then projected on the tangent plane
// without rescaling (docs/physics.md §2.8, difference 4).
struct MindlinLinearSpring {
  static constexpr const char* kName = "linear_spring";
  // delta_t = the integral of the tangential slip velocity (m), i's relative to j's.
  static constexpr HistorySlot kHistorySlots[] = {{"tangential_displacement", OnSwap::Negate}};
  double damping_ratio = 0;  // gamma_t
  static MindlinLinearSpring from_settings(const ContactModelSettings& s) { return {s.tangential_damping_ratio}; }
  // The tangential mode (see MindlinDeresiewiczModel::mode_stiffness): the spring k_t, damped by
  // 2 gamma_t sqrt(k_t m*), zeta_t = gamma_t.
  static double mode_stiffness(const PairCoefficients& c, double radius_eff_m, double overlap_m) {
    return 8.0 * c.effective_shear_modulus_Pa * std::sqrt(radius_eff_m * overlap_m);
  }
  double mode_damping_ratio() const { return damping_ratio; }

  // The history's advance (see ContactLaw::advance_history), in LIGGGHTS' order: incremented, then projected
  // without rescaling (§2.8, difference 4).
  DEM_LAW_INLINE void advance(const LawInput& in, const PlainVec3& slip_t, PlainVec3* history) const {
    history[0] = history_projected_on_plane(history[0] + slip_t * in.dt_s, in.normal);
  }
  // The force and the cap, from the advanced history.
  DEM_LAW_INLINE PlainVec3 operator()(const PairCoefficients& c, const LawInput& in, const NormalForce& fn,
                                      const PlainVec3& slip_t, PlainVec3* history, bool& sliding) const {
    const double stiffness = 8.0 * c.effective_shear_modulus_Pa * std::sqrt(in.radius_eff_m * in.overlap_m);
    const double limit_N = c.sliding_friction * std::abs(fn.total_N);
    const PlainVec3 d = history[0];  // advanced
    const double spring_N = stiffness * norm(d);
    sliding = spring_N > limit_N;
    const PlainVec3 capped = d * (limit_N / spring_N);
    history[0] = select(sliding, capped, d);
    return select(sliding, -stiffness * capped,
                  -stiffness * d - 2.0 * damping_ratio * std::sqrt(stiffness * in.mass_eff_kg) * slip_t);
  }
};

// ---------------------------------------------------------------- rolling models
// Model A's rolling resistance for one particle over one step, docs/physics.md §2.5: the implicit
// (backward-Euler) step of I dw/dt = T + M with M in -C d|w| (the subgradient of |w|), where C is the sum of
// mu_r F_cn over the particle's contacts and T every other torque on it. The torque that stops the rotation
// within the step is M_needed = -(I w / dt + T) (an evaluation's torque acts for dt in total: the second half
// kick and the next step's first); it is taken whole while |M_needed| <= C, so the rotation stops and a
// static torque up to C is held, and scaled to magnitude C otherwise (opposing w + dt T / I).
inline PlainVec3 rolling_torque_on_particle(double resistance_Nm, const PlainVec3& omega, const PlainVec3& other_torque,
                                            double inertia, double dt_s) {
  const PlainVec3 needed = -((inertia / dt_s) * omega) - other_torque;
  const double magnitude = norm(needed);
  if (magnitude <= resistance_Nm) return needed;
  return (resistance_Nm / magnitude) * needed;
}

// Each rolling law says which of the two forms it has: per_particle (a resistance bound per contact, the
// torque set per particle, model A) and pair_torque (a torque per contact on i and j).
struct NoRolling {
  static constexpr const char* kName = "none";
  static NoRolling from_settings(const ContactModelSettings&) { return {}; }
  static constexpr bool pair_torque = false;
  static constexpr bool per_particle = false;
  DEM_LAW_INLINE void operator()(const PairCoefficients&, const LawInput&, const NormalForce&, PlainVec3&,
                                 PlainVec3&) const {}
};

// Zhou et al. 1999 "model A": each particle feels -mu_r |F_cn| w_hat of its own angular velocity
// (MFiX calc_force_dem.f), with the elastic normal force, as the Yu-group papers write it. The law gives
// each contact's mu_r F_cn (rolling_resistance_Nm); the force sweep sums them per particle and sets the
// particle's torque with rolling_torque_on_particle once its other torques are summed (docs/physics.md §2.5:
// a cap per contact let Z contacts turn w into (1 - Z) w, and could not hold a static torque).
struct RollingOwnOmega {
  static constexpr const char* kName = "own_omega";
  static RollingOwnOmega from_settings(const ContactModelSettings&) { return {}; }
  static constexpr bool pair_torque = false;
  static constexpr bool per_particle = true;
  DEM_LAW_INLINE double resistance(const PairCoefficients& c, const NormalForce& fn) const {
    return c.rolling_friction_m * fn.elastic_N;
  }
};

// Relative form (LIGGGHTS-PUBLIC src/rolling_model_cdt.h), docs/physics.md §2.8: the torque opposes the
// relative angular velocity w_r = w_i - w_j, equal and opposite on i and j, with LIGGGHTS' magnitude and
// order: mu_r k_n delta_n (the elastic normal force) times w_r / |w_r|, and then the normal (torsion) part
// removed, so |M| = mu_r F_cn |w_r,t| / |w_r|. LIGGGHTS' dimensionless coefficient mu_cdt corresponds to the
// length mu_r = mu_cdt R*. No limiter, as in LIGGGHTS.
struct RollingRelativeOmega {
  static constexpr const char* kName = "relative_omega";
  static RollingRelativeOmega from_settings(const ContactModelSettings&) { return {}; }
  static constexpr bool pair_torque = true;
  static constexpr bool per_particle = false;
  DEM_LAW_INLINE void operator()(const PairCoefficients& c, const LawInput& in, const NormalForce& fn,
                                 PlainVec3& torque_i, PlainVec3& torque_j) const {
    const PlainVec3 relative = in.omega_i - in.omega_j;
    const double w = norm(relative);
    const PlainVec3 scaled = (c.rolling_friction_m * fn.elastic_N / w) * relative;
    const PlainVec3 rolling = scaled - dot(scaled, in.normal) * in.normal;
    torque_i = select(w == 0, PlainVec3{}, -rolling);
    torque_j = -torque_i;
  }
};

// ---------------------------------------------------------------- the composed law

// The history slots a tangential law declares (law/history.hpp).
template <class Tangential>
inline constexpr int history_vectors_of = static_cast<int>(std::size(Tangential::kHistorySlots));
template <class Tangential>
HistoryLayout history_layout_of() {
  return HistoryLayout{
      std::vector<HistorySlot>(std::begin(Tangential::kHistorySlots), std::end(Tangential::kHistorySlots))};
}
// How many slots the batches must carry for it: its own, or, for the generic kernel's type-erased law
// (AnyTangential, law/registry.hpp), the most any law may have.
template <class Tangential>
constexpr int history_capacity_of() {
  if constexpr (requires { Tangential::kHistoryCapacity; }) return Tangential::kHistoryCapacity;
  else return history_vectors_of<Tangential>;
}

template <class Normal, class Tangential, class Rolling>
struct ContactLaw {
  // Model A: the rolling torque is set per particle by the force sweep (see RollingOwnOmega).
  static constexpr bool per_particle_rolling = Rolling::per_particle;
  // The history of one contact: the tangential law's slots (law/history.hpp); the batches hold as many.
  static constexpr int kHistoryVectors = history_capacity_of<Tangential>();
  static_assert(kHistoryVectors <= kMaxHistoryVectors, "raise kMaxHistoryVectors (law/history.hpp)");
  // The slots in use: kHistoryVectors for a compiled law (a constant the compiler sees), the registered
  // law's for the generic one.
  int history_vectors() const {
    if constexpr (requires { tangential.history_vectors(); }) return tangential.history_vectors();
    else return kHistoryVectors;
  }
  HistoryLayout history_layout() const {
    if constexpr (requires { tangential.history_layout(); }) return tangential.history_layout();
    else return history_layout_of<Tangential>();
  }
  Normal normal;
  Tangential tangential;
  Rolling rolling;

  // One evaluation per contact and time step: updates the history (history[0 .. kHistoryVectors): the
  // tangential law rotates, increments and caps it) and returns the force and rolling torques on i. Call
  // only for overlap > 0; reset the history when the contact opens. It is three stages in a row, which the
  // batch kernel runs as passes over its contacts (step/contact_batch.hpp): the normal and tangential parts
  // of the slip velocity, the history's advance, and the forces.
  DEM_LAW_INLINE LawOutput evaluate(const PairCoefficients& c, const LawInput& in, PlainVec3* history) const {
    const SlipParts slip = slip_parts(in);
    advance_history(in, slip.tangential, history);
    return evaluate_advanced(c, in, slip, history);
  }
  // The slip velocity's normal part d(delta_n)/dt = u . n and tangential part u_t = u - (u . n) n.
  struct SlipParts {
    double overlap_rate = 0;
    PlainVec3 tangential;
  };
  DEM_LAW_INLINE static SlipParts slip_parts(const LawInput& in) {
    const double overlap_rate = dot(in.slip_velocity, in.normal);
    return {overlap_rate, in.slip_velocity - overlap_rate * in.normal};
  }
  // The tangential law's advance of the history, where it has one (see the tangential models above).
  static constexpr bool kHasAdvance = requires(const Tangential& t, const LawInput& in, const PlainVec3& u,
                                               PlainVec3* h) { t.advance(in, u, h); };
  // A member named advance that this call does not match would be skipped without a word, and its law
  // would then neither rotate nor increment its history.
  static_assert(kHasAdvance || !requires { &Tangential::advance; },
                "a tangential law's advance must be callable as advance(const LawInput&, const PlainVec3& slip_t, "
                "PlainVec3* history) const");
  DEM_LAW_INLINE void advance_history(const LawInput& in, const PlainVec3& slip_t, PlainVec3* history) const {
    if constexpr (kHasAdvance) tangential.advance(in, slip_t, history);
  }
  // The rest of the evaluation, on the advanced history; in.slip_velocity is not read (slip has its parts).
  DEM_LAW_INLINE LawOutput evaluate_advanced(const PairCoefficients& c, const LawInput& in, const SlipParts& slip,
                                             PlainVec3* history) const {
    LawOutput out;
    const PlainVec3& n = in.normal;
    const double overlap_rate = slip.overlap_rate;
    out.normal = normal(c, in, overlap_rate);
    out.normal_force = -out.normal.total_N * n;

    // With friction (the same for every contact of a kind, pair or wall; computed either way and selected,
    // since a branch would stop the vectoriser). Frictionless: no tangential force, nothing to remember.
    const bool friction = c.sliding_friction > 0;
    const PlainVec3& slip_t = slip.tangential;
    PlainVec3 h[kHistoryVectors];
    for (int s = 0; s < kHistoryVectors; ++s) h[s] = history[s];
    bool sliding = false;
    const PlainVec3 tangential_force = tangential(c, in, out.normal, slip_t, h, sliding);
    out.tangential_force = select(friction, tangential_force, PlainVec3{});
    out.sliding = friction & sliding;
    for (int s = 0; s < kHistoryVectors; ++s) history[s] = select(friction, h[s], PlainVec3{});
    if constexpr (Rolling::per_particle) out.rolling_resistance_Nm = rolling.resistance(c, out.normal);
    if constexpr (Rolling::pair_torque) rolling(c, in, out.normal, out.rolling_torque_i, out.rolling_torque_j);
    return out;
  }

  // The same for callers with Eigen vectors (walls, tests).
  ContactOutput operator()(const PairCoefficients& c, const ContactInput& in, ContactHistory& h) const {
    PlainVec3 history[kHistoryVectors];
    for (int s = 0; s < kHistoryVectors; ++s) history[s] = PlainVec3(h.slot[s]);
    const ContactOutput out = ContactOutput::from(evaluate(c, in.plain(), history));
    for (int s = 0; s < kHistoryVectors; ++s) h.slot[s] = history[s].eigen();
    return out;
  }
};

}  // namespace dem
