// The scene's choice of contact sub-models, as plain data (what the scene file says): the names of the
// registered laws (law/registry.hpp) and their parameters. make_force_model (step/forces.cpp) turns it into a
// force kernel: a compiled one for a whitelisted combination, the generic one otherwise.
#pragma once

#include <string>

namespace dem {

struct ContactModelSettings {
  std::string normal = "viscoelastic";  // a registered normal law (law/registry.cpp)
  double dissipation_time_s = 2e-5;     // A, viscoelastic only
  double damping_prefactor = 1.5;       // 3/2 (Brilliantov) or 1 (Poeschel & Schwager), viscoelastic only
  double restitution = 0.7;             // e, restitution model only
  std::string tangential = "mindlin_deresiewicz";  // a registered tangential law
  double tangential_damping_ratio = 0;             // gamma_t
  std::string rolling = "own_omega";               // a registered rolling law
  // The lever arm from a centre to the contact point, in the rotational part of the slip velocity and in the
  // torque of the tangential force (docs/physics.md §2.4): "radius", R_i and R_j (the default, as LAMMPS'
  // pair gran/*), or "radius_minus_half_overlap", R_i - delta_n/2 and R_j - delta_n/2 on a pair and
  // R_i - delta/2 on a wall (as LIGGGHTS' surface_model_default.h: the middle of the overlap, so that a
  // touching pair rotating rigidly does not slip).
  std::string lever_arm = "radius";
  // Tests and measurements only (no scene key): the generic kernel even for a whitelisted combination.
  bool generic_kernel = false;
};

// The values of contact.tangential.lever_arm, the default first.
inline constexpr const char* kLeverArmRadius = "radius";
inline constexpr const char* kLeverArmHalfOverlap = "radius_minus_half_overlap";
// Whether the contact's lever arm is R - delta/2 (else R). Throws std::invalid_argument for another value.
bool half_overlap_lever_arm(const ContactModelSettings& s);

}  // namespace dem
