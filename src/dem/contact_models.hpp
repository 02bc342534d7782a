// The scene's choice of contact sub-models, as plain data (what the scene file says).
// forces.cpp turns it into one compiled ContactLaw<Normal, Tangential, Rolling> combination.
#pragma once

namespace dem {

enum class NormalModel { Viscoelastic, Restitution };
enum class TangentialModel { MindlinDeresiewicz, LinearSpring };
enum class RollingModel { None, OwnOmega, RelativeOmega };

struct ContactModelSettings {
  NormalModel normal = NormalModel::Viscoelastic;
  double dissipation_time_s = 2e-5;  // A, viscoelastic only
  double damping_prefactor = 1.5;    // 3/2 (Brilliantov) or 1 (Poeschel & Schwager), viscoelastic only
  double restitution = 0.7;          // e, restitution model only
  TangentialModel tangential = TangentialModel::MindlinDeresiewicz;
  double tangential_damping_ratio = 0;  // gamma_t
  RollingModel rolling = RollingModel::OwnOmega;
};

}  // namespace dem
