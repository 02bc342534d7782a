// Shared helpers of the engine tests: the paper's material (docs/physics.md §1), settings for small systems and
// the analytic formulas the tests compare against. Formulas are computed here, never copied from tables.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gsl/gsl_fit.h>

#include "law/material.hpp"
#include "law/scales.hpp"
#include "step/system.hpp"

namespace dem::test {

constexpr double kRadius = 1e-3;      // m (d = 2 mm)
constexpr double kDensity = 2500;     // kg/m^3
constexpr double kGravity = 9.81;     // m/s^2

// Least-squares slope of y(t) (GSL's gsl_fit_linear; the wall and floor deceleration tests read rates from it).
inline double slope(const std::vector<double>& t, const std::vector<double>& y) {
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(t.data(), 1, y.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  return c1;
}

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

// Direct integration of m* d2(delta)/dt2 = -f_n(delta, d(delta)/dt) from delta = 0 with d(delta)/dt = v, by
// RK4 with 2e5 steps per (elastic, Hertz constant k) contact time (step error ~ (h/t_c)^4 for a smooth force,
// far below every tolerance used here). Returns the contact duration (delta back to 0, interpolated) and the
// restitution -d(delta)/dt / v at that moment.
struct OdeResult {
  double contact_time_s;
  double restitution;
};
inline OdeResult integrate_contact_ode(double mass_eff, double k, double v, const std::function<double(double, double)>& f_n) {
  const double h = hertz_collision_time(mass_eff, k, v) / 2e5;
  auto accel = [&](double d, double rate) {
    if (d <= 0) return 0.0;
    return -f_n(d, rate) / mass_eff;
  };
  double t = 0, d = 0, r = v;
  for (;;) {
    const double k1d = r, k1r = accel(d, r);
    const double k2d = r + 0.5 * h * k1r, k2r = accel(d + 0.5 * h * k1d, r + 0.5 * h * k1r);
    const double k3d = r + 0.5 * h * k2r, k3r = accel(d + 0.5 * h * k2d, r + 0.5 * h * k2r);
    const double k4d = r + h * k3r, k4r = accel(d + h * k3d, r + h * k3r);
    const double d_new = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double r_new = r + h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    if (t > 0 && d_new <= 0) {
      const double frac = d / (d - d_new);
      return {t + frac * h, -(r + frac * (r_new - r)) / v};
    }
    t += h;
    d = d_new;
    r = r_new;
  }
}
// The viscoelastic law, f_n = k (delta^{3/2} + p A sqrt(delta) d(delta)/dt), f_n >= 0 (docs/physics.md §2.3).
inline OdeResult integrate_contact_ode(double mass_eff, double k, double A, double p, double v) {
  return integrate_contact_ode(mass_eff, k, v, [&](double d, double rate) {
    return std::max(0.0, k * (d * std::sqrt(d) + p * A * std::sqrt(d) * rate));
  });
}

}  // namespace dem::test
