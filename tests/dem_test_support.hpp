// Shared helpers of the engine tests: the paper's material (docs/physics.md §1), settings for small systems and
// the analytic formulas the tests compare against. Formulas are computed here, never copied from tables.
#pragma once

#include <cmath>

#include "law/material.hpp"
#include "step/system.hpp"

namespace dem::test {

constexpr double kRadius = 1e-3;      // m (d = 2 mm)
constexpr double kDensity = 2500;     // kg/m^3
constexpr double kGravity = 9.81;     // m/s^2

inline double sphere_mass(double r = kRadius) { return kDensity * 4.0 / 3.0 * M_PI * r * r * r; }

// Settings of an isolated system: no gravity, no container, elastic frictionless contacts unless changed.
inline SystemSettings free_space_settings() {
  SystemSettings s;
  s.gravity_m_s2 = Vec3::Zero();
  s.container = Container{};
  s.contact.dissipation_time_s = 0;
  s.contact.rolling = "none";
  s.particle_material.sliding_friction = 0;
  s.particle_material.rolling_friction_m = 0;
  s.wall_material = s.particle_material;
  return s;
}

// Mueller & Poeschel 2011 (PRE 84, 021302) Pade approximant of the restitution coefficient of the clamped
// viscoelastic Hertz law, docs/physics.md §2.3: v* = sqrt(beta) v^{1/10}, beta = p A (k_H/m*)^{2/5} (p = 3/2).
inline double mueller_poeschel_restitution(double speed, double dissipation_time_s, double prefactor,
                                           double hertz_constant, double mass_eff) {
  const double beta = prefactor * dissipation_time_s * std::pow(hertz_constant / mass_eff, 0.4);
  const double x = std::sqrt(beta) * std::pow(speed, 0.1);
  const double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x, x6 = x5 * x;
  return (1 + 1.07232 * x + 0.574198 * x2 + 0.141552 * x3) /
         (1 + 1.07232 * x + 1.72765 * x2 + 1.37842 * x3 + 1.19449 * x4 + 0.467273 * x5 + 0.235585 * x6);
}

}  // namespace dem::test
