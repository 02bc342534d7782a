// A tangential law for the tests only, with two history vectors: it shows that a law with more history
// than one vector is one file (this one) and one registry line (its last line), and lets the tests check
// that the engine keeps, rotates, swaps and checkpoints every slot a law declares (tests/test_law_state.cpp).
//
// Two springs in parallel, each of the linear law's stiffness k_t = 8 G* sqrt(R* delta_n)
// (MindlinLinearSpring):
//   slot 0, delta_1: an elastic spring, rotated into the new tangent plane keeping its length (as
//           MindlinDeresiewicz), then incremented:          delta_1 <- R(delta_1) + u_t dt;
//   slot 1, delta_2: a Maxwell element (a spring in series with a dashpot of relaxation time tau), projected
//           on the new tangent plane without rescaling (as MindlinLinearSpring), then relaxed and incremented:
//                                                            delta_2 <- (1 - dt/tau) P(delta_2) + u_t dt;
//   F_t = -k_t (delta_1 + delta_2), capped at mu |F_n| (the force only; the histories are not capped).
// Under a constant slip u_t on a fixed plane, after N steps from zero: delta_1 = N u_t dt and
// delta_2 = u_t dt sum_{k<N} (1 - dt/tau)^k = u_t tau (1 - (1 - dt/tau)^N), the closed forms the tests use.
// Not a law for the study: it exists to exercise the machinery.
#pragma once

#include "law/contact_law.hpp"
#include "law/registry.hpp"

namespace dem::test {

struct TwoSpringLaw {
  static constexpr const char* kName = "test_two_springs";
  static constexpr HistorySlot kHistorySlots[] = {{"spring_displacement", OnSwap::Negate},
                                                  {"maxwell_displacement", OnSwap::Negate}};
  static constexpr double kRelaxationTime_s = 2e-4;  // tau: a few steps of 1e-5 s, so that (1 - dt/tau)^N shows
  static TwoSpringLaw from_settings(const ContactModelSettings&) { return {}; }
  // The tangential mode: a slip loads both springs, 2 k_t in all; no damping.
  static double mode_stiffness(const PairCoefficients& c, double radius_eff_m, double overlap_m) {
    return 2.0 * 8.0 * c.effective_shear_modulus_Pa * std::sqrt(radius_eff_m * overlap_m);
  }
  double mode_damping_ratio() const { return 0.0; }

  DEM_LAW_INLINE PlainVec3 operator()(const PairCoefficients& c, const LawInput& in, const NormalForce& fn,
                                      const PlainVec3& slip_t, PlainVec3* history, bool& sliding) const {
    const double stiffness = 8.0 * c.effective_shear_modulus_Pa * std::sqrt(in.radius_eff_m * in.overlap_m);
    history[0] = history_rotated_into_plane(history[0], in.normal) + slip_t * in.dt_s;
    history[1] = (1.0 - in.dt_s / kRelaxationTime_s) * history_projected_on_plane(history[1], in.normal) +
                 slip_t * in.dt_s;
    const PlainVec3 force = -stiffness * (history[0] + history[1]);
    const double limit_N = c.sliding_friction * std::abs(fn.total_N);
    const double magnitude = norm(force);
    sliding = magnitude > limit_N;
    return select(sliding, force * (limit_N / magnitude), force);
  }
};

// The registry line.
inline const bool kTwoSpringLawRegistered = register_tangential_law<TwoSpringLaw>();

}  // namespace dem::test
