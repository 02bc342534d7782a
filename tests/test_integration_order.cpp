// The time integration's order of convergence, measured (docs/physics.md §12: velocity Verlet, the
// velocity-dependent forces read the half-step velocity). Each test runs the engine at dt, dt/2, dt/4 (or
// more) and compares with an answer computed here, never with the engine's own output:
//   free fall             exact for a constant force: positions and velocities to rounding at every dt
//   undamped Hertz pair   contact time second order (the analytic 3.2181 (m*/k_H)^{2/5} v^{-1/5}); the
//                         restitution's excess over e = 1 falls faster still
//   damped Hertz pair     first order (the dashpot reads v(n+1/2), lagging by dt/2): contact time and
//                         restitution against the RK4 integration of the same law
//   spin on the floor     model A's constant rolling torque: the angular velocity exact to rounding
//   tangential spring     a sphere rocking on its sticking Mindlin spring: second order (history by the midpoint rule)
//   its stability limit   that rocking mode, on the effective mass m*/3.5 (rotation counted), is unstable above
//                         2/sqrt(3.5 k_t/m*), the bound `dem check` takes, within 3 %
//   many elastic bounces  the energy after each bounce stays bounded, no secular drift (symplectic)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"
#include "law/scales.hpp"

namespace dem {
namespace {

using test::kRadius;
using test::sphere_mass;

struct PairRun {
  double contact_time_s = 0, restitution = 0;
};

// Two equal spheres approaching head-on along x at relative speed v, no gravity: the contact starts on a step
// (the gap, 5 v dt, closes in exactly 5 steps of free flight), so the runs at dt, dt/2, dt/4 meet the contact
// in the same phase and their errors are a smooth function of dt. The contact's end is interpolated linearly
// between the steps (error O(dt^2) of a smooth gap; the force vanishes there).
PairRun pair_run(SystemSettings s, double v, double dt) {
  s.dt_s = dt;
  System sys(s);
  const double gap0 = 5 * v * dt;
  sys.add_particle(Vec3(-kRadius - gap0 / 2, 0, 0), Vec3(v / 2, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
  sys.add_particle(Vec3(kRadius + gap0 / 2, 0, 0), Vec3(-v / 2, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
  const Particles& p = sys.particles();
  auto gap = [&] { return (p.position[1] - p.position[0]).norm() - 2 * kRadius; };
  sys.prepare();
  double g_prev = gap(), t_start = -1, t_end = -1;
  for (int k = 0; k < 100000 && t_end < 0; ++k) {
    const double t_prev = sys.time_s();
    sys.step();
    const double g = gap();
    if (t_start < 0 && g_prev > 0 && g <= 0) t_start = t_prev + dt * g_prev / (g_prev - g);
    if (t_start >= 0 && g_prev <= 0 && g > 0) t_end = t_prev + dt * (-g_prev) / (g - g_prev);
    g_prev = g;
  }
  EXPECT_GE(t_start, 0) << "no contact";
  EXPECT_GE(t_end, 0) << "the contact did not end";
  return {t_end - t_start, -(p.velocity[0].x() - p.velocity[1].x()) / v};
}

// The measured order between successive errors: log2(error(dt) / error(dt/2)).
std::vector<double> orders(const std::vector<double>& errors) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) out.push_back(std::log2(errors[i] / errors[i + 1]));
  return out;
}

// One sphere falling from x0 with v0 for 0.05 s at each step dt, by step() or by one System::advance; its position and
// velocity against the closed form, to the tolerances argued below.
void expect_exact_free_fall(const std::vector<double>& steps, bool through_advance) {
  SystemSettings s = test::free_space_settings();
  s.gravity_m_s2 = Vec3(0, 0, -test::kGravity);
  const Vec3 x0(0.01, -0.02, 0.03), v0(0.1, 0, 0.5);
  for (const double dt : steps) {
    SCOPED_TRACE("dt = " + std::to_string(dt));
    s.dt_s = dt;
    System sys(s);
    sys.add_particle(x0, v0, Vec3::Zero(), kRadius, test::kDensity);
    sys.prepare();
    const int n = static_cast<int>(std::lround(0.05 / dt));
    if (through_advance)
      sys.advance(static_cast<std::uint64_t>(n));
    else
      for (int i = 0; i < n; ++i) sys.step();
    const double t = n * dt;
    EXPECT_LT((sys.particles().position[0] - (x0 + t * v0 + 0.5 * t * t * s.gravity_m_s2)).norm(), 1e-12);
    EXPECT_LT((sys.particles().velocity[0] - (v0 + t * s.gravity_m_s2)).norm(), 1e-11);
  }
}

// (a) Free fall. Velocity Verlet integrates a constant force exactly: v(n+1/2) = v(n) + (dt/2) g and
// x(n+1) = x(n) + dt v(n) + (dt^2/2) g are Taylor's series, which ends there. So the error is rounding only,
// at any dt: ~N eps (|x| + |v| T) over N steps, 2e4 x 1.1e-16 x 0.1 ~ 2e-13 m and likewise 2e4 x 1.1e-16 x 1 ~ 2e-12
// m/s (|v| <= 1 m/s); tolerances 1e-12 m and 1e-11 m/s. A first-order scheme (the force read at the wrong
// half step, e.g. x += dt v before the kick) would err by g dt T / 2 = 2.5e-6 m at dt = 1e-5 s, T = 0.05 s.
TEST(IntegrationOrder, FreeFallIsExactForAConstantForce) { expect_exact_free_fall({1e-5, 5e-6, 2.5e-6}, false); }

// (a') The same free fall through System::advance, which folds each step's first half kick and drift into the
// previous step's second pass (step/forces.cpp, kick_particles; at avx2 and avx512 in lanes, at DEM_SIMD=baseline in
// the scalar loop): the same exactness, the same tolerances. step() alone never takes that fold.
TEST(IntegrationOrder, FreeFallThroughAdvanceIsExactForAConstantForce) {
  expect_exact_free_fall({1e-5, 5e-6}, true);
}

// (b) Undamped Hertz pair (V1), dt = t_c/50, /100, /200. The contact time against the analytic
// t_c = 3.2181 (m*/k_H)^{2/5} v^{-1/5} (docs/physics.md §3; hertz_collision_time, checked against RK4 to 1e-6
// in V1): velocity Verlet is second order, so the error falls by 4 when dt halves. Measured (the Hertz law is
// scale-free, so the same at 0.1 and 1 m/s): -2.10e-4, -5.20e-5, -1.29e-5, orders 2.01, 2.01; asserted in
// [1.8, 2.2], the band that tells second order from first (1) and third (3) with room for the O(dt) share of
// the higher terms at dt = t_c/50 (the order was 2.17 at t_c/12 -> t_c/25).
// The restitution's excess over 1 (energy gained by the symplectic map across the contact's two ends, where
// the force's delta^{3/2} onset is not smooth) falls faster: measured 3.4e-6, 3.0e-7, 2.6e-8, orders 3.50 and
// 3.50 = 2 + 3/2 (the onset's exponent). Asserted: at least second order (> 1.8, so it can never dominate the
// contact time's error), and below 1e-5 at t_c/50.
TEST(IntegrationOrder, UndampedHertzContactIsSecondOrder) {
  const SystemSettings s = test::free_space_settings();
  const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  for (const double v : {0.1, 1.0}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    const double tc = hertz_collision_time(sphere_mass() / 2, k, v);
    std::vector<double> time_errors, restitution_errors;
    for (const double n : {50.0, 100.0, 200.0}) {
      const PairRun r = pair_run(s, v, tc / n);
      time_errors.push_back(std::abs(r.contact_time_s / tc - 1));
      restitution_errors.push_back(std::abs(r.restitution - 1));
    }
    EXPECT_LT(time_errors[0], 1e-3);
    EXPECT_LT(restitution_errors[0], 1e-5);
    for (const double order : orders(time_errors)) {
      EXPECT_GT(order, 1.8);
      EXPECT_LT(order, 2.2);
    }
    for (const double order : orders(restitution_errors)) EXPECT_GT(order, 1.8);
  }
}

// (c) Damped Hertz pair (V2: A = 2e-5 s, prefactor 3/2). The force at x(n+1) reads v(n+1/2), half a step old:
// the dashpot is off by c a dt/2 at every step, which adds up over the contact to an O(dt) error (for a
// linear dashpot the step's amplitude factor is sqrt(1 - 2 zeta w), w = omega dt, against the exact
// exp(-zeta w): a relative error zeta w in the decay rate, docs/physics.md §3). So the scheme is first order
// here, for the contact time and the restitution. References: the RK4 integration of the same law
// (test::integrate_contact_ode, 2e5 steps per contact), whose e agrees with Mueller & Poeschel's Pade formula
// to 1e-4 (the formula's 4 decimals; checked here).
// * Contact time, dt = t_c/100, /200, /400 (t_c the elastic one): measured -2.7e-3, -1.3e-3, -6.6e-4 at
//   1 m/s (-1.8e-3, -9.0e-4, -4.4e-4 at 0.1 m/s), orders 1.03-1.06; asserted in [0.9, 1.15]. Second order
//   would give 2; reading a velocity predicted to n+1 (v(n+1/2) + (dt/2) F(n)/m) was measured at 1.3-1.7.
// * Restitution, 1 m/s, dt = t_c/800, /1600, /3200: e is low by 7.6e-5, 4.2e-5, 2.2e-5 (n dt-error -> -0.07
//   t_c), orders 0.87 and 0.93, approaching 1 from below as the next term (+, ~dt^{3/2}, the dashpot's
//   sqrt(delta) onset) fades; asserted in [0.75, 1.2]. At coarser steps the two terms cancel: e is +8.9e-3
//   off at t_c/12 (the paper's dt at 1 m/s), +1.5e-3 at t_c/25, -2.6e-4 at t_c/100, whence V2's 1% at t_c/100.
TEST(IntegrationOrder, DampedHertzContactIsFirstOrder) {
  SystemSettings s = test::free_space_settings();
  s.contact.dissipation_time_s = 2e-5;
  s.contact.damping_prefactor = 1.5;
  const double m = sphere_mass() / 2;
  const double k = hertz_constant(mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  for (const double v : {0.1, 1.0}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    const double tc = hertz_collision_time(m, k, v);
    const test::OdeResult ode = test::integrate_contact_ode(m, k, 2e-5, 1.5, v);
    EXPECT_NEAR(ode.restitution / test::mueller_poeschel_restitution(v, 2e-5, 1.5, k, m), 1.0, 1e-4);
    std::vector<double> time_errors;
    for (const double n : {100.0, 200.0, 400.0})
      time_errors.push_back(std::abs(pair_run(s, v, tc / n).contact_time_s / ode.contact_time_s - 1));
    EXPECT_LT(time_errors[0], 5e-3);  // V2's tolerance at t_c/100
    for (const double order : orders(time_errors)) {
      EXPECT_GT(order, 0.9);
      EXPECT_LT(order, 1.15);
    }
    if (v != 1.0) continue;
    std::vector<double> restitution_errors;
    for (const double n : {800.0, 1600.0, 3200.0}) {
      const double error = pair_run(s, v, tc / n).restitution / ode.restitution - 1;
      EXPECT_LT(error, 0) << "the lagging dashpot dissipates too much at fine steps";
      restitution_errors.push_back(std::abs(error));
    }
    for (const double order : orders(restitution_errors)) {
      EXPECT_GT(order, 0.75);
      EXPECT_LT(order, 1.2);
    }
  }
}

// (d) A sphere resting on the floor at its static overlap, spinning about the vertical (the floor's normal):
// the contact point does not slip (omega x R n = 0), so the only torque is model A's -mu_r F_n omega-hat with
// F_n = m g, constant (Zhou et al. 1999; docs/physics.md §2.5, above the implicit limiter's cap), and the exact
// angular velocity is omega_z(t) = omega_0 - (mu_r m g / I) t, I = (2/5) m R^2 (73.6 rad/s^2: it stops at
// t* = 68 ms from 5 rad/s). Velocity Verlet is exact for a constant torque as for a constant force, so the
// error is rounding at every dt (~N eps omega_0 = 1.6e4 x 1.1e-16 x 5 ~ 1e-11 rad/s at most; measured 1.3e-12;
// tolerance 1e-10 rad/s). A torque that is not exactly mu_r m g would show: a relative error r in it reaches
// r omega_0 = r x 5 rad/s by t*, so the test holds the normal force at m g to 2e-11 (the sphere put at its
// static overlap does not ring) as well as the integration.
// (Constant torque cannot tell how the kicks are split between the half steps; the varying ones above can.)
// After t* the limiter stops the spin within the step (M = -I omega / dt) and holds it (|omega| < 1e-9 rad/s).
TEST(IntegrationOrder, ConstantRollingTorqueSpinIsExact) {
  SystemSettings s;  // the paper's law: damping, Mindlin friction, model A rolling friction (mu_r = 3 um)
  s.container.floor = true;
  const double m = sphere_mass(), inertia = 0.4 * m * kRadius * kRadius;
  const double k = hertz_constant(mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  const double delta = std::pow(m * test::kGravity / k, 2.0 / 3.0);
  const double alpha = s.wall_material.rolling_friction_m * m * test::kGravity / inertia;
  const double w0 = 5.0, t_stop = w0 / alpha;
  ASSERT_GT(s.wall_material.rolling_friction_m, 0);
  for (const double dt : {1.69e-5, 1.69e-5 / 2, 1.69e-5 / 4}) {
    SCOPED_TRACE("dt = " + std::to_string(dt));
    s.dt_s = dt;
    System sys(s);
    sys.add_particle(Vec3(0, 0, kRadius - delta), Vec3::Zero(), Vec3(0, 0, w0), kRadius, test::kDensity);
    sys.prepare();
    const Vec3& w = sys.particles().angular_velocity[0];
    double worst = 0;
    const int before_stop = static_cast<int>(std::floor(t_stop / dt)) - 1;
    for (int i = 1; i <= before_stop; ++i) {
      sys.step();
      worst = std::max(worst, std::abs(w.z() - (w0 - alpha * i * dt)));
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_EQ(w.head<2>().norm(), 0.0);
    for (int i = 0; i < 100; ++i) sys.step();
    EXPECT_LT(w.norm(), 1e-9) << "the spin did not stop at t* = " << t_stop << " s";
  }
}

// The tangential spring's history, advanced by u_t(n+1/2) dt (the midpoint rule, as x; docs/physics.md §12):
// a sphere resting on the floor at its static overlap, pushed sideways at 0.5 mm/s, sticks and rocks on its
// Mindlin-Deresiewicz spring (translation and rotation coupled through the contact point, effective mass m/3.5;
// k_t = 8 G* sqrt(R delta_n) = 219 N/m, period ~0.7 ms; amplitude u/omega ~ 6e-8 m, 0.3 of delta_t,max, so it
// never slides: checked at every step). No damping, no rolling resistance: the forces depend on the positions
// and the history only, a smooth law while the contact sticks, so the scheme should be second order. No
// closed form for the nonlinear spring's motion is used: the order is measured from three differences, at
// T = 2 ms with dt = T/120 (~ the paper's 1.69e-5 s), T/240, ..., T/960, as log2((q1 - q2)/(q2 - q3)) of
// v_x(T) and omega_y(T). Measured 2.03, 2.01, 2.00 for both; asserted in [1.8, 2.2]. A history advanced with
// the slip of the wrong half step (u_t(n) or u_t(n+1)) would lag or lead by dt/2: first order, 1.
TEST(IntegrationOrder, TangentialSpringIsSecondOrder) {
  SystemSettings s;  // the paper's law, with the dashpot and the rolling resistance off
  s.container.floor = true;
  s.contact.dissipation_time_s = 0;
  s.contact.rolling = "none";
  s.particle_material.rolling_friction_m = 0;
  s.wall_material.rolling_friction_m = 0;
  ASSERT_GT(s.wall_material.sliding_friction, 0);
  const double m = sphere_mass();
  const double k = hertz_constant(mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  const double delta = std::pow(m * test::kGravity / k, 2.0 / 3.0);
  const double T = 2e-3;
  std::vector<double> v, w;
  for (const int n : {120, 240, 480, 960}) {
    SCOPED_TRACE("dt = T/" + std::to_string(n));
    s.dt_s = T / n;
    System sys(s);
    sys.add_particle(Vec3(0, 0, kRadius - delta), Vec3(5e-4, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
    sys.prepare();
    int sliding = 0;
    for (int i = 0; i < n; ++i) {
      sys.step();
      sliding += sys.wall_contacts().sliding[WallContacts::Floor][0];
    }
    EXPECT_EQ(sliding, 0);
    EXPECT_GT(sys.wall_contacts().normal_N[WallContacts::Floor][0], 0);
    v.push_back(sys.particles().velocity[0].x());
    w.push_back(sys.particles().angular_velocity[0].y());
  }
  for (const std::vector<double>* q : {&v, &w})
    for (std::size_t i = 0; i + 2 < q->size(); ++i) {
      const double order = std::log2(((*q)[i] - (*q)[i + 1]) / ((*q)[i + 1] - (*q)[i + 2]));
      EXPECT_GT(order, 1.8);
      EXPECT_LT(order, 2.2);
    }
}

// The stability limit of a sticking tangential spring counts the rotation (docs/physics.md §3). While a
// contact sticks, its slip s (the contact point's displacement, i's relative to the wall's) obeys
//   ds/dt = u = v + w x R n,   m dv/dt = F_t,   I dw/dt = R n x F_t   =>   d2s/dt2 = F_t (1/m + R^2/I) = 3.5 F_t/m
// for a sphere (I = (2/5) m R^2; the same 3.5/m* for a pair of any radii, R^2/I = 5/(2m) for every sphere):
// a spring k_t on the effective mass m*/3.5, omega_rot = sqrt(3.5 k_t/m*), and velocity Verlet on it (the
// history advances by u_t(n+1/2) dt, as x by v(n+1/2) dt) is stable for omega_rot dt < 2 and grows by the
// factor |lambda| = ((w^2 - 2) + sqrt((w^2 - 2)^2 - 4))/2 a step above (1.63 at w = 2.06). The bound of
// contact_mode_bound (law/scales.hpp; `dem check`) counts the rotation (kStickingSlipMassFactor): for this contact
// (nu = 0.29, gamma_t = 0) it is 2/omega_rot, below the normal mode's damped bound (0.951 of 2/omega_n = 1.62 of
// 2/omega_rot), asserted equal to the 2/omega_rot written out here to rounding. (Before, it took the tangential
// spring on m* alone, sqrt(3.5) = 1.87 times higher, and reported the normal mode's 1.62.) The measured onset
// lies within 3 % of that bound: the steps tried are 0.97 and 1.03 of it. 3 %: the linear mode's boundary is
// sharp at omega dt = 2 (at 1.03 the slip grows 1.63 times a step, past 100 times in 10 steps; at 0.97 it rings
// at a bounded amplitude), and what could move it is well below: the Mindlin-Deresiewicz tangent stiffness at
// this amplitude (2e-3 of delta_t,max) is sqrt(1 - 2e-3) of k_t, omega 5e-4 lower; the lever arm is R exactly
// (contact.tangential.lever_arm's default); the normal mode (1.62 times higher) does not couple.
// A sphere resting on the floor at its static overlap (delta = 5.84e-7 m; k_t = 8 G* sqrt(R delta) = 219 N/m),
// rolling resistance off (so the rotation is free), gamma_t = 0, the paper's normal damping, both tangential
// laws; started in the pure slip mode (angular momentum about the contact point m R v_x + I w_y = 0, so no
// rolling: v_x = u0/3.5, w_y = -(5/2) v_x/R) at u0 = 1e-6 m/s, an amplitude ~5e-10 m, 2e-3 of delta_t,max.
//   * dt = 0.97 x 2/omega_rot: the slip rings for 5000 steps at a constant amplitude (Verlet's ringing near
//     w = 2 is 1/sin(theta) = 4.1 times the continuous k_t u0/omega_rot, sin(theta/2) = w/2; measured 4.1 in the
//     first 200 steps and in the last 1000): asserted 0.5-10 times it, the last 1000 steps' largest force
//     within 0.5-1.5 of the first 200's, and the contact never slides.
//   * dt = 1.03 x 2/omega_rot, 1.03 of contact_mode_bound's bound: within 200 steps the force grows past
//     100 times the continuous amplitude (measured 545 times with Mindlin-Deresiewicz, 1200 with the linear
//     spring, which then slides), or the contact slides, or the energy check stops the run.
// What follows above the limit, measured over 20,000 steps (not asserted here): no blow-up and no alarm. The
// Mindlin-Deresiewicz contact, whose tangent stiffness falls as |delta_t| grows, settles on a limit cycle at
// 0.17 and 0.45 of its Coulomb force (dt = 1.01 and 1.03 of the limit) without sliding, slides in 1050 of the
// steps at 1.1 and at every step from 1.3 on (a random walk on the floor, 0.2-0.3 mm after 20,000 steps); the
// linear spring slides at every step from 1.01. The kinetic
// energy stays at 1e-9 to 3e-7 m g d, below docs/physics.md §4's "at rest" (1e-6 m g d per particle), and the
// energy check (System::check_energy_growth) fires only at 2.0 (5.4 T_R), where the normal mode goes.
// Mutants (measured): an inertia of (1/2) m R^2 (3/m instead of 3.5/m: the onset 8 % later) and a wall contact's
// slip without its w x R n term (1/m: sqrt(3.5) later) both leave 1.03 stable and fail the test. The study
// steps at 0.196 T_R, far below: this contact's 2/omega_rot is 2.7 T_R.
TEST(IntegrationOrder, StickingTangentialSpringsStabilityLimitCountsTheRotation) {
  for (const char* law : {"mindlin_deresiewicz", "linear_spring"}) {
    SCOPED_TRACE(law);
    SystemSettings s;  // the paper's material and damping; rolling resistance off
    s.container.floor = true;
    s.contact.tangential = law;
    s.contact.rolling = "none";
    s.particle_material.rolling_friction_m = 0;
    s.wall_material.rolling_friction_m = 0;
    const double m = sphere_mass();
    const PairCoefficients wall = mix(s.particle_material, s.wall_material, s.wall_material);
    const double k = hertz_constant(wall, kRadius);
    const double delta = std::pow(m * test::kGravity / k, 2.0 / 3.0);
    const double k_t = 8 * wall.effective_shear_modulus_Pa * std::sqrt(kRadius * delta);
    const double rotating_limit = 2.0 / std::sqrt(3.5 * k_t / m);
    // What the bound of `dem check` gives for this contact: the sticking mode's, the rotation counted.
    const ContactModeBound bound = contact_mode_bound(wall, kRadius, m, delta, s.contact);
    EXPECT_NEAR(bound.tangential_stiffness_N_m / k_t, 1.0, 1e-12);
    EXPECT_TRUE(bound.tangential_mode_limits);
    EXPECT_NEAR(bound.critical_dt_s / rotating_limit, 1.0, 1e-12);
    for (const double fraction : {0.97, 1.03}) {
      SCOPED_TRACE("dt = " + std::to_string(fraction) + " x the bound");
      s.dt_s = fraction * bound.critical_dt_s;
      System sys(s);
      const double u0 = 1e-6, vx = u0 / 3.5;
      sys.add_particle(Vec3(0, 0, kRadius - delta), Vec3(vx, 0, 0), Vec3(0, -2.5 * vx / kRadius, 0), kRadius,
                       test::kDensity);
      sys.prepare();
      const double limit_N = wall.sliding_friction * m * test::kGravity;
      // The continuous motion's force amplitude k_t u0/omega_rot (2e-8 N, 1e-5 of the Coulomb limit).
      const double reference_N = u0 * std::sqrt(k_t * m / 3.5);
      double early = 0, late = 0, largest = 0;
      int sliding = 0, steps = 0;
      bool stopped = false;
      try {
        for (; steps < (fraction < 1 ? 5000 : 200); ++steps) {
          sys.step();
          const double ft = sys.wall_contacts().tangential[WallContacts::Floor][0].norm();
          sliding += sys.wall_contacts().sliding[WallContacts::Floor][0];
          largest = std::max(largest, ft);
          if (steps < 200) early = std::max(early, ft);
          if (steps >= 4000) late = std::max(late, ft);
        }
      } catch (const SimulationError&) {
        stopped = true;  // the energy check: the mode grew
      }
      if (fraction < 1) {
        EXPECT_FALSE(stopped);
        EXPECT_EQ(sliding, 0);
        EXPECT_GT(early, 0.5 * reference_N);
        EXPECT_LT(early, 10 * reference_N);
        EXPECT_LE(late, 1.5 * early);
        EXPECT_GT(late, 0.5 * early);
        EXPECT_LT(largest, 1e-2 * limit_N);
      } else {
        EXPECT_TRUE(stopped || sliding > 0 || largest > 100 * reference_N)
            << "steps " << steps << ", largest |F_t| " << largest << " N, " << largest / reference_N
            << " times the continuous amplitude";
      }
    }
  }
}

// Energy over many undamped collisions: a sphere bouncing along a diameter of a frictionless cylinder
// (radius 3 R, no gravity, flat-wall Hertz, §2.6) at 1 m/s, 400 bounces, dt = t_c/20, /40, /80 (t_c of the wall
// contact at 1 m/s). Between bounces the energy is exactly the kinetic energy of free flight, so its value after
// each bounce is the integrator's energy error. Velocity Verlet is symplectic: the error is a bounded
// function of the contact's phase on the step grid, not a sum. Measured (R_c = 3, 3.3 and 5 R): the largest
// error of the 400 bounces is that of the first 50 (ratio 1.00 in all nine runs): 1.2e-3, 2.3e-4, 2.6e-5 here.
// A per-bounce error that added up would grow it 8 times over the 400 bounces if systematic, sqrt(8) = 2.8 times
// as a random walk; asserted: at most 1.5 times. The largest error falls at least tenfold from dt to dt/4
// (second order gives 16; measured 19-44). (At dt = t_c/10, coarser than any step the study uses at 1 m/s
// wall impacts, t_c/14, the error is still bounded but the phase can lock for many bounces: it wandered
// up to 2 % at R_c = 3 R and 11 % at 3.3 R before coming back.)
TEST(IntegrationOrder, UndampedBouncesKeepABoundedEnergy) {
  SystemSettings s = test::free_space_settings();
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 3 * kRadius;
  const double v = 1.0;
  const double k = hertz_constant(mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  const double tc = hertz_collision_time(sphere_mass(), k, v);
  std::vector<double> worst_of;
  for (const double n : {20.0, 40.0, 80.0}) {
    SCOPED_TRACE("dt = t_c/" + std::to_string(n));
    s.dt_s = tc / n;
    System sys(s);
    sys.add_particle(Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero(), kRadius, test::kDensity);
    sys.prepare();
    const double e0 = sys.kinetic_energy_J();
    const Particles& p = sys.particles();
    bool touching = false;
    int done = 0;
    double worst = 0, worst_first_50 = 0;
    while (done < 400) {
      sys.step();
      const bool now = std::abs(p.position[0].x()) > 2 * kRadius;  // the contact zone is |x| > R_c - R
      if (touching && !now) {
        worst = std::max(worst, std::abs(sys.kinetic_energy_J() / e0 - 1));
        if (done < 50) worst_first_50 = worst;
        ++done;
      }
      touching = now;
    }
    EXPECT_EQ(p.position[0].y(), 0.0);  // the bounce stays on the diameter
    EXPECT_LE(worst, 1.5 * worst_first_50);
    worst_of.push_back(worst);
  }
  EXPECT_LT(worst_of[0], 5e-3);
  EXPECT_LT(worst_of[2], worst_of[0] / 10);
}

}  // namespace
}  // namespace dem
