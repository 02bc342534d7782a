// The one table of contact laws: name -> law, for the normal, tangential and rolling sub-models.
//
// The scene reader takes the names it accepts from here, the scene writer writes the names it finds here,
// and make_force_model (step/forces.cpp) builds the force kernel from here: a combination on its whitelist of
// compiled combinations (kCompiledCombinations, step/forces.cpp) gets the templated kernel, in which the laws are
// inlined into the SIMD lanes; every other combination gets the generic kernel, which calls the laws
// registered here through their type-erased form (LAMMPS GRANULAR's gran_sub_mod_register table, LIGGGHTS'
// whitelist of styles with a generic fallback). The generic kernel runs the same arithmetic in the same
// order, so it gives the same bits, only slower (tests/test_law_state.cpp).
//
// Adding a law: write its struct (a file under law/, as law/contact_law.hpp's laws: kName, from_settings, its
// history slots, mode_stiffness and mode_damping_ratio for a tangential law, the damping ratio of its normal
// mode for a normal law (these for the time-step bound, law/scales.hpp), the operator()) and add one line to the registry (law/registry.cpp,
// or register_tangential_law<Law>() from the code that needs it, as tests/two_spring_law.hpp does). It then
// runs through the generic kernel; to give it a compiled kernel, add its combination to the whitelist.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "law/contact_law.hpp"
#include "law/contact_models.hpp"
#include "law/history.hpp"

namespace dem {

// ---------------------------------------------------------------- the type-erased laws
struct NormalLawBase {
  virtual ~NormalLawBase() = default;
  virtual NormalForce force(const PairCoefficients& c, const LawInput& in, double overlap_rate) const = 0;
  // The damping ratio of the contact's normal mode at angular frequency omega_n (the law's damping_ratio).
  virtual double damping_ratio(double normal_omega_rad_s) const = 0;
};
struct TangentialLawBase {
  virtual ~TangentialLawBase() = default;
  virtual PlainVec3 force(const PairCoefficients& c, const LawInput& in, const NormalForce& fn,
                          const PlainVec3& slip_t, PlainVec3* history, bool& sliding) const = 0;
  virtual void advance(const LawInput& in, const PlainVec3& slip_t, PlainVec3* history) const = 0;
  virtual HistoryLayout history_layout() const = 0;
  virtual int history_vectors() const = 0;
  // The contact's tangential mode (the time-step bound, law/scales.hpp): its stiffness dF_t/d(delta_t) for a
  // small slip from an empty history at normal overlap delta_n (N/m), and its damping ratio c / (2 sqrt(k m*)).
  virtual double mode_stiffness(const PairCoefficients& c, double radius_eff_m, double overlap_m) const = 0;
  virtual double mode_damping_ratio() const = 0;
};
struct RollingLawBase {
  virtual ~RollingLawBase() = default;
  virtual bool per_particle() const = 0;
  virtual bool pair_torque() const = 0;
  virtual double resistance(const PairCoefficients& c, const NormalForce& fn) const = 0;
  virtual void torque(const PairCoefficients& c, const LawInput& in, const NormalForce& fn, PlainVec3& torque_i,
                      PlainVec3& torque_j) const = 0;
};

template <class Law>
struct NormalLawAdapter final : NormalLawBase {
  Law law;
  explicit NormalLawAdapter(const Law& l) : law(l) {}
  NormalForce force(const PairCoefficients& c, const LawInput& in, double overlap_rate) const override {
    return law(c, in, overlap_rate);
  }
  double damping_ratio(double normal_omega_rad_s) const override { return law.damping_ratio(normal_omega_rad_s); }
};
template <class Law>
struct TangentialLawAdapter final : TangentialLawBase {
  Law law;
  explicit TangentialLawAdapter(const Law& l) : law(l) {}
  PlainVec3 force(const PairCoefficients& c, const LawInput& in, const NormalForce& fn, const PlainVec3& slip_t,
                  PlainVec3* history, bool& sliding) const override {
    return law(c, in, fn, slip_t, history, sliding);
  }
  void advance(const LawInput& in, const PlainVec3& slip_t, PlainVec3* history) const override {
    if constexpr (requires { law.advance(in, slip_t, history); }) law.advance(in, slip_t, history);
  }
  HistoryLayout history_layout() const override { return history_layout_of<Law>(); }
  int history_vectors() const override { return history_vectors_of<Law>; }
  double mode_stiffness(const PairCoefficients& c, double radius_eff_m, double overlap_m) const override {
    return law.mode_stiffness(c, radius_eff_m, overlap_m);
  }
  double mode_damping_ratio() const override { return law.mode_damping_ratio(); }
};
template <class Law>
struct RollingLawAdapter final : RollingLawBase {
  Law law;
  explicit RollingLawAdapter(const Law& l) : law(l) {}
  bool per_particle() const override { return Law::per_particle; }
  bool pair_torque() const override { return Law::pair_torque; }
  double resistance(const PairCoefficients& c, const NormalForce& fn) const override {
    if constexpr (Law::per_particle) return law.resistance(c, fn);
    return 0.0;
  }
  void torque(const PairCoefficients& c, const LawInput& in, const NormalForce& fn, PlainVec3& torque_i,
              PlainVec3& torque_j) const override {
    if constexpr (Law::pair_torque) law(c, in, fn, torque_i, torque_j);
  }
};

// The pieces of ContactLaw for the generic kernel: each calls its registered law through the base class.
// ContactLaw<AnyNormal, AnyTangential, AnyRolling> is then the same composition as a compiled one.
struct AnyNormal {
  std::shared_ptr<const NormalLawBase> law;
  NormalForce operator()(const PairCoefficients& c, const LawInput& in, double overlap_rate) const {
    return law->force(c, in, overlap_rate);
  }
};
struct AnyTangential {
  static constexpr int kHistoryCapacity = kMaxHistoryVectors;  // the batch's; the law uses history_vectors()
  std::shared_ptr<const TangentialLawBase> law;
  PlainVec3 operator()(const PairCoefficients& c, const LawInput& in, const NormalForce& fn, const PlainVec3& slip_t,
                       PlainVec3* history, bool& sliding) const {
    return law->force(c, in, fn, slip_t, history, sliding);
  }
  void advance(const LawInput& in, const PlainVec3& slip_t, PlainVec3* history) const {
    law->advance(in, slip_t, history);
  }
  int history_vectors() const { return law->history_vectors(); }
  HistoryLayout history_layout() const { return law->history_layout(); }
};
// Both forms, the one the law lacks giving nothing: a zero resistance bound leaves the particle's torque as
// it is (rolling_torque_on_particle is not applied), and no pair torque leaves +0 in its place, as in a
// compiled kernel.
struct AnyRolling {
  static constexpr bool per_particle = true;
  static constexpr bool pair_torque = true;
  std::shared_ptr<const RollingLawBase> law;
  double resistance(const PairCoefficients& c, const NormalForce& fn) const { return law->resistance(c, fn); }
  void operator()(const PairCoefficients& c, const LawInput& in, const NormalForce& fn, PlainVec3& torque_i,
                  PlainVec3& torque_j) const {
    law->torque(c, in, fn, torque_i, torque_j);
  }
};
using GenericLaw = ContactLaw<AnyNormal, AnyTangential, AnyRolling>;

// ---------------------------------------------------------------- the registry
struct NormalLawEntry {
  std::string name;
  std::function<std::shared_ptr<const NormalLawBase>(const ContactModelSettings&)> make;
};
struct TangentialLawEntry {
  std::string name;
  HistoryLayout history;
  std::function<std::shared_ptr<const TangentialLawBase>(const ContactModelSettings&)> make;
};
struct RollingLawEntry {
  std::string name;
  std::function<std::shared_ptr<const RollingLawBase>(const ContactModelSettings&)> make;
};

const std::vector<NormalLawEntry>& normal_laws();
const std::vector<TangentialLawEntry>& tangential_laws();
const std::vector<RollingLawEntry>& rolling_laws();
std::vector<std::string> normal_law_names();
std::vector<std::string> tangential_law_names();
std::vector<std::string> rolling_law_names();

// The law named `name`; an unknown name throws std::invalid_argument naming the scene key (contact.normal.model,
// ...), the value and the registered names.
const NormalLawEntry& normal_law(const std::string& name);
const TangentialLawEntry& tangential_law(const std::string& name);
const RollingLawEntry& rolling_law(const std::string& name);

// The law object of each piece for the scene's settings (its parameters), type-erased.
GenericLaw generic_law(const ContactModelSettings& settings);
// The name of the rolling piece in a force model's name ("no_rolling", "rolling_own_omega", ...).
std::string rolling_label(const std::string& rolling_name);

// Registration of one more law (one line: the law's struct gives kName and from_settings). Returns true, so
// that it can initialise a static: `const bool registered = register_tangential_law<MyLaw>();`. A name
// registered twice throws std::logic_error.
void add_normal_law(NormalLawEntry entry);
void add_tangential_law(TangentialLawEntry entry);
void add_rolling_law(RollingLawEntry entry);
// The registry entry of a law struct.
template <class Law>
NormalLawEntry normal_law_entry() {
  return {Law::kName, [](const ContactModelSettings& s) -> std::shared_ptr<const NormalLawBase> {
            return std::make_shared<NormalLawAdapter<Law>>(Law::from_settings(s));
          }};
}
template <class Law>
TangentialLawEntry tangential_law_entry() {
  return {Law::kName, history_layout_of<Law>(),
          [](const ContactModelSettings& s) -> std::shared_ptr<const TangentialLawBase> {
            return std::make_shared<TangentialLawAdapter<Law>>(Law::from_settings(s));
          }};
}
template <class Law>
RollingLawEntry rolling_law_entry() {
  return {Law::kName, [](const ContactModelSettings& s) -> std::shared_ptr<const RollingLawBase> {
            return std::make_shared<RollingLawAdapter<Law>>(Law::from_settings(s));
          }};
}
template <class Law>
bool register_normal_law() {
  add_normal_law(normal_law_entry<Law>());
  return true;
}
template <class Law>
bool register_tangential_law() {
  add_tangential_law(tangential_law_entry<Law>());
  return true;
}
template <class Law>
bool register_rolling_law() {
  add_rolling_law(rolling_law_entry<Law>());
  return true;
}

}  // namespace dem
