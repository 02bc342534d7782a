// Physics validation of normal contacts through System (docs/physics.md §4):
//   V1 elastic head-on collision: contact time and energy
//   V2 viscoelastic collision: restitution eps(v) against Mueller & Poeschel, contact time
//   V3 particle-wall impact
//   V4 static overlap of a sphere resting on the floor
//   the neighbour list's rebuild rule: a contact seen from its first overlap, a NaN position stopped by prepare()
// The contact time is checked against hertz_collision_time (Beta function, law/scales.hpp) AND against a direct
// RK4 integration of the two-body ODE done here, so that the test is not circular.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"
#include "law/scales.hpp"
#include "scene/scene.hpp"
#include "step/contact_batch.hpp"

namespace dem {
namespace {

using test::kRadius;
using test::sphere_mass;

using test::integrate_contact_ode;
using test::OdeResult;

struct Collision {
  double contact_time_s = 0;
  double restitution = 0;            // relative normal speed after / before
  double max_energy_error = 0;       // max |E_kin + E_el - E_0| / E_0 during the run
  double final_energy_ratio = 0;     // E_kin after / before
};

// Steps a system whose first particle approaches something (particle 1 or a wall) until contact ended.
// `gap` returns the surface separation, `normal_speed` the approach speed (> 0 approaching).
Collision run_collision(System& sys, const std::function<double()>& gap, const std::function<double()>& normal_speed,
                        double expected_duration_s) {
  Collision c;
  sys.prepare();
  const double e0 = sys.kinetic_energy_J();
  const double v0 = normal_speed();
  const double dt = sys.settings().dt_s;
  double g_prev = gap(), t_start = -1, t_end = -1;
  const auto max_steps = static_cast<long>(5 * expected_duration_s / dt) + 100;
  for (long s = 0; s < max_steps && t_end < 0; ++s) {
    const double t_prev = sys.time_s();
    sys.step();
    const double g = gap();
    if (t_start < 0 && g_prev > 0 && g <= 0) t_start = t_prev + dt * g_prev / (g_prev - g);
    if (t_start >= 0 && g_prev <= 0 && g > 0) t_end = t_prev + dt * (-g_prev) / (g - g_prev);
    c.max_energy_error =
        std::max(c.max_energy_error, std::abs(sys.kinetic_energy_J() + sys.elastic_energy_J() - e0) / e0);
    g_prev = g;
  }
  EXPECT_GE(t_start, 0) << "no contact";
  EXPECT_GE(t_end, 0) << "contact did not end";
  c.contact_time_s = t_end - t_start;
  c.restitution = -normal_speed() / v0;
  c.final_energy_ratio = sys.kinetic_energy_J() / e0;
  return c;
}

// Two equal spheres approaching head-on along x at relative speed v, no gravity, no walls.
// dt = t_c / steps_per_contact; the spheres start a few steps apart.
Collision pair_collision(SystemSettings s, double v, double steps_per_contact) {
  const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  const double tc = hertz_collision_time(sphere_mass() / 2, k, v);
  s.dt_s = tc / steps_per_contact;
  System sys(s);
  const double gap0 = 5 * v * s.dt_s;
  sys.add_particle(Vec3(-kRadius - gap0 / 2, 0, 0), Vec3(v / 2, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
  sys.add_particle(Vec3(kRadius + gap0 / 2, 0, 0), Vec3(-v / 2, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
  const Particles& p = sys.particles();
  return run_collision(
      sys, [&] { return (p.position[1] - p.position[0]).norm() - 2 * kRadius; },
      [&] { return p.velocity[0].x() - p.velocity[1].x(); }, tc);
}

// Sphere falling onto the floor at speed v, gravity off so the impact speed is exactly v.
Collision wall_collision(SystemSettings s, double v, double steps_per_contact) {
  const double k = hertz_constant(mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  const double tc = hertz_collision_time(sphere_mass(), k, v);
  s.dt_s = tc / steps_per_contact;
  s.container.floor = true;
  System sys(s);
  const double gap0 = 5 * v * s.dt_s;
  sys.add_particle(Vec3(0, 0, kRadius + gap0), Vec3(0, 0, -v), Vec3::Zero(), kRadius, test::kDensity);
  const Particles& p = sys.particles();
  return run_collision(
      sys, [&] { return p.position[0].z() - kRadius; }, [&] { return -p.velocity[0].z(); }, tc);
}

// V1. docs/physics.md asks t_c +-2% and eps = 1 +- 1e-3. With dt = t_c/200 velocity Verlet's phase error is
// ~(pi/200)^2/24 ~ 1e-5 and the interpolated entry/exit times are exact to O(dt^2) (the force vanishes
// there), so the contact time is held to 1e-3 of both references. The Beta-function t_c and the ODE must
// agree to 1e-6 (RK4 error). Verlet is symplectic: the energy error oscillates at O((omega dt)^2) ~ 2e-4
// during the contact and returns after it; eps = 1 to 1e-4.
TEST(V1_ElasticCollision, ContactTimeAndEnergy) {
  const SystemSettings s = test::free_space_settings();
  const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  for (double v : {0.1, 1.0}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    const double tc_beta = hertz_collision_time(sphere_mass() / 2, k, v);
    const OdeResult ode = integrate_contact_ode(sphere_mass() / 2, k, 0, 1.5, v);
    EXPECT_NEAR(ode.contact_time_s / tc_beta, 1.0, 1e-6);
    EXPECT_NEAR(ode.restitution, 1.0, 1e-6);
    const Collision c = pair_collision(s, v, 200);
    EXPECT_NEAR(c.contact_time_s / tc_beta, 1.0, 1e-3);
    EXPECT_NEAR(c.contact_time_s / ode.contact_time_s, 1.0, 1e-3);
    EXPECT_NEAR(c.restitution, 1.0, 1e-4);
    EXPECT_NEAR(c.final_energy_ratio, 1.0, 2e-4);
    EXPECT_LT(c.max_energy_error, 1e-3);
  }
}

// V2. eps(v) of the viscoelastic law (A = 2e-5 s, prefactor 3/2) against the Mueller-Poeschel Pade formula
// computed from beta = (3/2) A (k_H/m*)^{2/5}: the tolerance 1%, which also covers the quoted
// accuracy of the Pade fit (4 decimals). dt = t_c/100: with the damping evaluated at the half-step velocity
// the scheme is first order, not second (IntegrationOrder.DampedHertzContactIsFirstOrder measures it); at
// t_c/100 eps is off by 2e-5 (0.1 m/s) to 2.6e-4 (1 m/s), where the first-order term and a positive
// higher-order one nearly cancel, and the contact time by -1.8e-3 to -2.7e-3. The contact time is compared
// with the ODE (same law, RK4) at 0.5%, and the ODE's eps with the Pade formula at 1e-3.
TEST(V2_ViscoelasticCollision, RestitutionFollowsMuellerPoeschel) {
  SystemSettings s = test::free_space_settings();
  s.contact.dissipation_time_s = 2e-5;
  s.contact.damping_prefactor = 1.5;
  const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  const double m = sphere_mass() / 2;
  for (double v : {0.05, 0.1, 0.5, 1.0, 3.0}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    const double expected = test::mueller_poeschel_restitution(v, 2e-5, 1.5, k, m);
    const OdeResult ode = integrate_contact_ode(m, k, 2e-5, 1.5, v);
    EXPECT_NEAR(ode.restitution / expected, 1.0, 1e-3);
    const Collision c = pair_collision(s, v, 100);
    EXPECT_NEAR(c.restitution / expected, 1.0, 0.01);
    EXPECT_NEAR(c.contact_time_s / ode.contact_time_s, 1.0, 5e-3);
    EXPECT_NEAR(c.final_energy_ratio, c.restitution * c.restitution, 1e-9);  // head-on, equal masses
  }
  // docs/physics.md §3: damping lengthens the 1 m/s contact to 2.18e-4 s, and (§4, V2) the 0.1 m/s one to
  // 3.37e-4 s (3 digits: tolerance 1%).
  EXPECT_NEAR(integrate_contact_ode(m, k, 2e-5, 1.5, 1.0).contact_time_s / 2.18e-4, 1.0, 0.01);
  EXPECT_NEAR(integrate_contact_ode(m, k, 2e-5, 1.5, 0.1).contact_time_s / 3.37e-4, 1.0, 0.01);
  // §3: over the elastic Hertz time the lengthening grows with the speed, from 3.4 % at 0.05 m/s to 8.7 % at
  // 3 m/s, the ends of §2.3's table (the doc quotes "3-9 %": tolerance 0.5 % on each end; it said 7-10 % once).
  EXPECT_NEAR(integrate_contact_ode(m, k, 2e-5, 1.5, 0.05).contact_time_s / hertz_collision_time(m, k, 0.05), 1.034, 0.005);
  EXPECT_NEAR(integrate_contact_ode(m, k, 2e-5, 1.5, 3.0).contact_time_s / hertz_collision_time(m, k, 3.0), 1.087, 0.005);
}

// The Poeschel-Schwager convention (prefactor 1) dissipates less: eps from the same formula with p = 1.
TEST(V2_ViscoelasticCollision, PrefactorOneVariant) {
  SystemSettings s = test::free_space_settings();
  s.contact.dissipation_time_s = 2e-5;
  s.contact.damping_prefactor = 1.0;
  const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  const double expected = test::mueller_poeschel_restitution(0.5, 2e-5, 1.0, k, sphere_mass() / 2);
  EXPECT_NEAR(pair_collision(s, 0.5, 100).restitution / expected, 1.0, 0.01);
}

// The Tsuji-type normal law (`normal: restitution`, LIGGGHTS hertz, docs/physics.md §2.8), written here from
// the spec: f_n = k_H delta^{3/2} + gamma_n d(delta)/dt, not clamped, gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*),
// S_n = 2 E* sqrt(R* delta), beta = |ln e| / sqrt(ln^2 e + pi^2), with E* = E/(2(1-nu^2)) (like materials).
double tsuji_damping(double e, double e_star, double radius_eff, double mass_eff, double delta) {
  const double beta = -std::log(e) / std::sqrt(std::log(e) * std::log(e) + M_PI * M_PI);
  return 2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * e_star * std::sqrt(radius_eff * delta) * mass_eff);
}

// Head-on pair collision and floor impact with the Tsuji-type law: its restitution is the scene's e at every
// speed (docs/physics.md §2.8, "coefficientRestitution e"; velocity-independent since gamma_n ~ delta^{1/4}
// makes the law scale-free). The analytic answer is checked two ways:
//   * RK4 integration of the spec's law (above, 2e5 steps per contact) gives e to 1e-6 (its error with the
//     delta^{1/4} onset was measured at 1e-7 or less, shrinking with h; nothing else is approximated);
//   * the engine's collision at dt = t_c/200 (elastic t_c) at 0.1 and 1 m/s, pair (R* = R/2, m* = m/2) and
//     floor (R* = R, m* = m), for e = 0.3, 0.6, 0.9.
// Tolerance of the engine's value: velocity Verlet is second order only for a smooth force; this damping
// switches on and off with a non-smooth delta^{1/4} and is not clamped (it pulls at the exit), and the step
// in which the contact starts or ends is resolved only to within dt. The error is therefore first order: at
// most about the impulse of one step of the damping force at entry (delta <= v dt, speed v) and at exit
// (delta <= e v dt, speed e v), relative to the speeds, i.e. [gamma_n(v dt) + gamma_n(e v dt)] dt / m*
// relative on e, computed below (8.0e-3 at e = 0.3, 3.9e-3 at 0.6, 8.5e-4 at 0.9; the same for pair and
// floor and at any speed, the law being scale-free). Scans of 90 to 440 steps per contact stayed at least 3
// times below it, with its first-order trend (e = 0.3: up to 4e-3, 1.7e-3, 1.0e-3 at about 100, 200, 400
// steps). A damping without the sqrt(5/6) gives e 13%, 4.9% and 1.0% low (RK4), more than 10 times the bound.
TEST(RestitutionLaw, HeadOnRestitutionIsTheScenesAtAnySpeed) {
  const double steps_per_contact = 200;
  for (double e : {0.3, 0.6, 0.9}) {
    SystemSettings s = test::free_space_settings();
    s.contact.normal = "restitution";
    s.contact.restitution = e;
    const double E = s.particle_material.youngs_modulus_Pa, nu = s.particle_material.poisson_ratio;
    const double e_star = E / (2 * (1 - nu * nu));
    for (bool wall : {false, true}) {
      const double radius_eff = wall ? kRadius : kRadius / 2, mass_eff = wall ? sphere_mass() : sphere_mass() / 2;
      const double k = 4.0 / 3.0 * e_star * std::sqrt(radius_eff);
      for (double v : {0.1, 1.0}) {
        SCOPED_TRACE("e = " + std::to_string(e) + (wall ? ", floor" : ", pair") + ", v = " + std::to_string(v));
        const OdeResult ode = integrate_contact_ode(mass_eff, k, v, [&](double d, double rate) {
          return k * d * std::sqrt(d) + tsuji_damping(e, e_star, radius_eff, mass_eff, d) * rate;
        });
        EXPECT_NEAR(ode.restitution / e, 1.0, 1e-6);
        const double dt = hertz_collision_time(mass_eff, k, v) / steps_per_contact;
        const double bound = (tsuji_damping(e, e_star, radius_eff, mass_eff, v * dt) +
                              tsuji_damping(e, e_star, radius_eff, mass_eff, e * v * dt)) * dt / mass_eff;
        const Collision c = wall ? wall_collision(s, v, steps_per_contact) : pair_collision(s, v, steps_per_contact);
        EXPECT_NEAR(c.restitution / e, 1.0, bound);
      }
    }
  }
}

// The restitution law (the one normal law whose force uses m*: gamma_n ~ sqrt(S_n m*)) between unequal spheres
// (radii R and 2 R, one density): the pair's R* = 2R/3 and m* = 8m/9 must enter it, so that the restitution is
// still the scene's e. Same bound as HeadOnRestitutionIsTheScenesAtAnySpeed (the damping impulse of one step at
// entry and exit, 3.9e-3 at e = 0.6), with R* and m* written out. A damping built with the smaller sphere's
// half mass m/2 instead (exact for equal spheres) is sqrt(9/16) of the needed one: e = 0.68, 14% high
// (measured with that edit, not committed).
TEST(RestitutionLaw, UnequalSpheresUseThePairsReducedMass) {
  const double e = 0.6, v = 1.0, steps_per_contact = 200;
  const double r1 = kRadius, r2 = 2 * kRadius;
  const double m1 = sphere_mass(r1), m2 = sphere_mass(r2);
  const double radius_eff = 2.0 * kRadius / 3.0, mass_eff = 8.0 / 9.0 * m1;
  SystemSettings s = test::free_space_settings();
  s.contact.normal = "restitution";
  s.contact.restitution = e;
  const double E = s.particle_material.youngs_modulus_Pa, nu = s.particle_material.poisson_ratio;
  const double e_star = E / (2 * (1 - nu * nu));
  const double k = 4.0 / 3.0 * e_star * std::sqrt(radius_eff);
  s.dt_s = hertz_collision_time(mass_eff, k, v) / steps_per_contact;
  const double bound = (tsuji_damping(e, e_star, radius_eff, mass_eff, v * s.dt_s) +
                        tsuji_damping(e, e_star, radius_eff, mass_eff, e * v * s.dt_s)) * s.dt_s / mass_eff;
  System sys(s);
  const double gap0 = 5 * v * s.dt_s;
  const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);  // centre-of-mass frame
  sys.add_particle(Vec3(-r1 - gap0 / 2, 0, 0), Vec3(v1, 0, 0), Vec3::Zero(), r1, test::kDensity);
  sys.add_particle(Vec3(r2 + gap0 / 2, 0, 0), Vec3(v2, 0, 0), Vec3::Zero(), r2, test::kDensity);
  const Particles& p = sys.particles();
  const Collision c = run_collision(
      sys, [&] { return (p.position[1] - p.position[0]).norm() - r1 - r2; },
      [&] { return p.velocity[0].x() - p.velocity[1].x(); }, hertz_collision_time(mass_eff, k, v));
  EXPECT_NEAR(c.restitution / e, 1.0, bound);
  EXPECT_LT(bound, 0.01);
}

// V3. Particle-wall impact (wall of the same material: R* = R, m* = m), eps against Mueller-Poeschel with
// the wall's k_H; same tolerances and reasons as V2. Plus the elastic wall contact time (as V1).
TEST(V3_WallImpact, RestitutionAndContactTime) {
  SystemSettings s = test::free_space_settings();
  s.contact.dissipation_time_s = 2e-5;
  const double k = hertz_constant(mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  for (double v : {0.1, 1.0, 2.0}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    const double expected = test::mueller_poeschel_restitution(v, 2e-5, 1.5, k, sphere_mass());
    const Collision c = wall_collision(s, v, 100);
    EXPECT_NEAR(c.restitution / expected, 1.0, 0.01);
    EXPECT_NEAR(c.contact_time_s / integrate_contact_ode(sphere_mass(), k, 2e-5, 1.5, v).contact_time_s, 1.0, 5e-3);
  }
  SystemSettings elastic = test::free_space_settings();
  const Collision c = wall_collision(elastic, 1.0, 200);
  EXPECT_NEAR(c.contact_time_s / hertz_collision_time(sphere_mass(), k, 1.0), 1.0, 1e-3);
  EXPECT_NEAR(c.restitution, 1.0, 1e-4);
}

// Unequal spheres (radii R and 2 R, one density): a head-on collision takes the pair's own R* = R_1 R_2 /
// (R_1 + R_2) = 2R/3 and m* = m_1 m_2 / (m_1 + m_2) = 8m/9 (m = m_1, m_2 = 8 m), here written out, in the
// Hertz constant, the contact time and the damping. Elastic: the contact time is the two-body ODE's with
// those (tolerance 1e-3 as V1: dt = t_c/200), and the velocities after are the elastic collision's,
// u_1 = ((m_1 - m_2) v_1 + 2 m_2 v_2)/(m_1 + m_2) and likewise u_2 (1e-4 of the relative speed: V1's
// restitution bound); momentum is conserved to round-off (Newton's third law in the pair force). With the
// paper's damping (A = 2e-5 s, prefactor 3/2) the restitution is Mueller-Poeschel's for that m* and k_H
// (1%, V2's tolerance). Equal spheres of radius R (R/2, m/2) have a t_c 16% shorter: 1/((16/9)^0.4 (4/3)^-0.2).
TEST(V1_ElasticCollision, UnequalSpheresUseThePairsReducedRadiusAndMass) {
  const double r1 = kRadius, r2 = 2 * kRadius;
  const double m1 = sphere_mass(r1), m2 = sphere_mass(r2);
  const double radius_eff = 2.0 * kRadius / 3.0, mass_eff = 8.0 / 9.0 * m1;
  for (const double damping : {0.0, 2e-5}) {
    SystemSettings s = test::free_space_settings();
    s.contact.dissipation_time_s = damping;
    const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), radius_eff);
    const double v = 1.0;  // relative approach speed
    const OdeResult ode = integrate_contact_ode(mass_eff, k, damping, 1.5, v);
    s.dt_s = ode.contact_time_s / 200;
    System sys(s);
    const double gap0 = 5 * v * s.dt_s;
    // Centre-of-mass frame: v_1 m_1 + v_2 m_2 = 0, v_1 - v_2 = v.
    const double v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
    sys.add_particle(Vec3(-r1 - gap0 / 2, 0, 0), Vec3(v1, 0, 0), Vec3::Zero(), r1, test::kDensity);
    sys.add_particle(Vec3(r2 + gap0 / 2, 0, 0), Vec3(v2, 0, 0), Vec3::Zero(), r2, test::kDensity);
    const Particles& p = sys.particles();
    ASSERT_NEAR(p.mass[1] / p.mass[0], 8.0, 1e-12);
    const Collision c = run_collision(
        sys, [&] { return (p.position[1] - p.position[0]).norm() - r1 - r2; },
        [&] { return p.velocity[0].x() - p.velocity[1].x(); }, ode.contact_time_s);
    SCOPED_TRACE("dissipation_time = " + std::to_string(damping));
    const double momentum = m1 * p.velocity[0].x() + m2 * p.velocity[1].x();
    EXPECT_NEAR(momentum / (m1 * v1), 0.0, 1e-12);
    EXPECT_NEAR(c.contact_time_s / ode.contact_time_s, 1.0, damping > 0 ? 5e-3 : 1e-3);
    if (damping == 0) {
      EXPECT_NEAR(c.contact_time_s / hertz_collision_time(mass_eff, k, v), 1.0, 1e-3);
      EXPECT_NEAR((p.velocity[0].x() - ((m1 - m2) * v1 + 2 * m2 * v2) / (m1 + m2)) / v, 0.0, 1e-4);
      EXPECT_NEAR((p.velocity[1].x() - ((m2 - m1) * v2 + 2 * m1 * v1) / (m1 + m2)) / v, 0.0, 1e-4);
    } else {
      EXPECT_NEAR(c.restitution / test::mueller_poeschel_restitution(v, damping, 1.5, k, mass_eff), 1.0, 0.01);
    }
  }
}

// V4. A sphere put on the floor (touching, at rest) settles, with damping, at delta = (m g / k_H,wall)^{2/3}
// and the floor carries m g. Velocity Verlet's fixed point is the exact force balance, and after 0.3 s the
// initial oscillation (damping time ~4 ms) has decayed by far more than e^-50, so the tolerance is 1e-6
// relative. The rigid-wall value is checked against docs/physics.md's 3.68e-7 m (3 digits: 1%).
TEST(V4_StaticOverlap, SphereRestingOnTheFloor) {
  for (bool rigid : {false, true}) {
    SCOPED_TRACE(rigid ? "rigid wall" : "same-material wall");
    SystemSettings s;  // paper defaults: gravity, damping A = 2e-5 s, friction, rolling friction
    s.container.floor = true;
    if (rigid) s.wall_material.youngs_modulus_Pa = 1e16;  // E*/E = 1/(1-nu^2) to 1e-9
    System sys(s);
    sys.add_particle(Vec3(0, 0, kRadius), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.prepare();
    sys.run_for(0.3);
    const double m = sphere_mass();
    const double k = hertz_constant(sys.particle_wall(), kRadius);
    const double expected = std::pow(m * test::kGravity / k, 2.0 / 3.0);
    const double delta = kRadius - sys.particles().position[0].z();
    EXPECT_NEAR(delta / expected, 1.0, 1e-6);
    EXPECT_NEAR(sys.wall_contacts().normal_N[WallContacts::Floor][0] / (m * test::kGravity), 1.0, 1e-6);
    EXPECT_LT(sys.particles().velocity[0].norm(), 1e-9);
    EXPECT_NEAR(delta / (rigid ? 3.68e-7 : 5.84e-7), 1.0, 0.01);  // docs/physics.md §3/§4 (3 digits)
  }
  // The derived scale that `dem check` prints is the same formula.
  const Scene scene = parse_scene(YAML::Load("{}"));
  const double k = hertz_constant(mix(scene.system.particle_material, scene.system.wall_material,
                                      scene.system.wall_material), kRadius);
  EXPECT_NEAR(derived_scales(scene).static_floor_overlap_m / std::pow(sphere_mass() * 9.81 / k, 2.0 / 3.0), 1.0,
              1e-12);
}


// The neighbour list's skin (search/neighbor_list.hpp): a pair farther apart than R_i + R_j + skin at a build is not in
// the list, so the list must be rebuilt before the two can close that gap. Each sphere moving at most skin/2
// between builds guarantees it (two approach by at most the skin). Here two spheres start 1.5 skins apart and
// close at 0.1 m/s, each moving 0.75 skin before they touch: the list must have been rebuilt in between, and
// from the first step with an overlap the pair force must be the Hertz force k_H delta^{3/2} of that overlap
// (frictionless, undamped: nothing else; relative 1e-9, as only the round-off of delta^{3/2} and of the
// distance separates the two). A rebuild only after a sphere moved a whole skin would first see the pair at
// an overlap of 0.5 skin (1e-4 m, a force never built up): the force would be zero while the spheres overlap.
// The rule (NeighborList::moved_past_half_skin) is applied in three places, each run here: System::drift
// (step(), one step a call), the force evaluation's second pass in advance() (seven steps a call, the state
// seen after each call), there in scalar code at the baseline level and in lanes (KickDrift) at the best one.
TEST(V1_ElasticCollision, AContactIsSeenFromItsFirstOverlapAcrossTheSkin) {
  const SimdLevel saved = simd_level();
  std::vector<SimdLevel> levels{SimdLevel::Baseline};
  if (best_simd_level() != SimdLevel::Baseline) levels.push_back(best_simd_level());
  for (SimdLevel level : levels)
    for (int steps_per_call : {1, 7}) {
      SCOPED_TRACE(std::string(simd_level_name(level)) + ", " + std::to_string(steps_per_call) + " steps a call");
      set_simd_level(level);
      SystemSettings s = test::free_space_settings();
      const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
      const double v = 0.1, gap0 = 1.5 * s.skin_m;
      s.dt_s = 1e-3 * s.skin_m / v;  // a thousandth of the skin per step: the first overlap is at most 2e-7 m
      System sys(s);
      sys.add_particle(Vec3(-kRadius - gap0 / 2, 0, 0), Vec3(v / 2, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
      sys.add_particle(Vec3(kRadius + gap0 / 2, 0, 0), Vec3(-v / 2, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
      sys.prepare();
      ASSERT_EQ(sys.neighbors().pair_count(), 0u) << "the pair must start outside the list";
      const Particles& p = sys.particles();
      int overlapping_calls = 0;
      double first_overlap = -1;
      for (int call = 0; call < 100000; ++call) {
        if (steps_per_call == 1) sys.step();
        else sys.advance(steps_per_call);
        const double overlap = 2 * kRadius - (p.position[1] - p.position[0]).norm();
        if (overlap <= 0) {
          EXPECT_EQ(p.force[0], Vec3::Zero()) << "call " << call;
          if (overlapping_calls > 0) break;  // the contact has ended
          continue;
        }
        if (first_overlap < 0) first_overlap = overlap;
        ++overlapping_calls;
        const double expected = k * overlap * std::sqrt(overlap);
        EXPECT_NEAR(-p.force[0].x() / expected, 1.0, 1e-9) << "call " << call << ", overlap " << overlap << " m";
        EXPECT_NEAR(p.force[1].x() / expected, 1.0, 1e-9) << "call " << call;
      }
      EXPECT_GT(overlapping_calls, 10);
      EXPECT_GT(first_overlap, 0);
      EXPECT_LE(first_overlap, 1.01 * steps_per_call * v * s.dt_s);  // the overlap of one call's steps
      EXPECT_GE(sys.neighbors().builds(), 2u);
    }
  set_simd_level(saved);
}

// The rebuild rule also stops a state that is no longer finite: a NaN position counts as moved past half the
// skin, so the list is rebuilt, and the check at a rebuild (System::check_state) names the particle. prepare()
// (System::compute_forces, through NeighborList::needs_rebuild) once compared d^2 > (skin/2)^2, false for a NaN,
// and went on with the NaN into the forces without a rebuild, while the drift's check counted it as moved.
TEST(RebuildRule, PrepareStopsAtANonFinitePosition) {
  System sys(test::free_space_settings());
  sys.add_particle(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  sys.add_particle(Vec3(3 * kRadius, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  const std::size_t builds = sys.neighbors().builds();
  sys.prepare();
  EXPECT_EQ(sys.neighbors().builds(), builds) << "a state that did not move must not rebuild the list";
  sys.particles().position[1].y() = std::numeric_limits<double>::quiet_NaN();
  try {
    sys.prepare();
    ADD_FAILURE() << "prepare() went on with a NaN position";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 1 has a non-finite position"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dem
