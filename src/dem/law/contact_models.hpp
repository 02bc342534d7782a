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
  // Tests and measurements only (no scene key): the generic kernel even for a whitelisted combination.
  bool generic_kernel = false;
};

}  // namespace dem
