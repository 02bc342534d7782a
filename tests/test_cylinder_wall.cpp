// Mechanics of a sphere against the inside of the cylinder wall (radius R_c, axis z), checked against
// closed forms (docs/physics.md §2.6, §4):
//   * sliding around the wall with gravity off: the wall's normal force is the centripetal force
//     m v^2/rho (rho = R_c - r, the centre's orbit), Coulomb friction mu m v^2/rho decelerates the centre,
//     and the slip ends when the sphere rolls at (5/7) v0;
//   * rolling around it with rolling friction (V8 on the curved wall), each rolling model;
//   * V8 on the floor for each rolling model (test_walls_friction.cpp has own_omega's, not relative_omega's);
//   * pressed against the wall by a horizontal gravity: held by static friction iff mu N >= m g when the
//     rotation is held, sliding at g - mu N/m otherwise, rolling down at (5/7)(g - (mu_r/r) N/m) when free;
//     the wall's vertical force is the weight it carries (upward positive, as the study's wall force);
//   * a frictionless elastic oblique bounce: kinetic energy and the angular momentum about the axis conserved;
//   * the size of the dashpot's reading of a curved path at the half-step velocity (a first-order effect).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"
#include "observe/measure.hpp"

namespace dem {
namespace {

using test::kGravity;
using test::kRadius;
using test::slope;
using test::sphere_mass;

constexpr double kCylinderRadius = 0.01;  // m: D = 10 d, between the study's 8 d and 20 d

// Paper material, time step and damping, a cylinder and no floor; gravity as given.
SystemSettings cylinder_settings(const Vec3& gravity, const std::string& rolling, double mu, double mu_r) {
  SystemSettings s;
  s.gravity_m_s2 = gravity;
  s.container = Container{};
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = kCylinderRadius;
  s.contact.rolling = rolling;
  s.particle_material.sliding_friction = mu;
  s.particle_material.rolling_friction_m = mu_r;
  s.wall_material = s.particle_material;
  return s;
}

// The overlap at which the wall contact's elastic force is `load` (flat-wall Hertz, R* = r, §2.6).
double static_overlap(const System& sys, double load) {
  return std::pow(load / hertz_constant(sys.particle_wall(), kRadius), 2.0 / 3.0);
}

// Azimuthal velocity (about +z) and the slip of the contact point along e_phi: v_phi + r w_z
// (u = v + w x r e_rho, e_z x e_rho = e_phi).
double azimuthal_velocity(const Particles& p) {
  const Vec3& x = p.position[0];
  const Vec3& v = p.velocity[0];
  return (x.x() * v.y() - x.y() * v.x()) / std::hypot(x.x(), x.y());
}
double azimuthal_slip(const Particles& p) { return azimuthal_velocity(p) + kRadius * p.angular_velocity[0].z(); }

// A sphere touching the wall at +x, moving along +y at v0 with spin w_z, at the overlap delta0 of the
// centripetal load m v0^2/rho, so that the normal force balances from step one, and with the radial velocity
// -inward_per_overlap delta0 (the rate at which a falling load lets the overlap shrink; 0 for a steady orbit).
System orbiting_sphere(const SystemSettings& s, double v0, double w_z, double inward_per_overlap = 0) {
  System sys(s);
  const double rho = kCylinderRadius - kRadius;
  const double delta = static_overlap(sys, sphere_mass() * v0 * v0 / rho);
  sys.add_particle(Vec3(rho + delta, 0, 0), Vec3(-inward_per_overlap * delta, v0, 0), Vec3(0, 0, w_z), kRadius,
                   test::kDensity);
  sys.prepare();
  return sys;
}

// Polydisperse spheres meet the wall at their own radius (§2.6): the gap is rho + r_i - R_c and the Hertz
// constant that of R* = r_i. Two spheres at rest on opposite sides, r and 2r (so that the pair's radii differ
// and neither sphere is particle 0's size but its own), each centred at rho_i = R_c - r_i + delta: each reads
// the overlap delta and the elastic force k_H(r_i) delta^{3/2} (no velocity, so no damping; no gravity, no
// friction). A wall gap taken with another sphere's radius would read delta -+ r for the second, no contact
// or ten times the force. Same arithmetic as the law's: 1e-9 relative (the overlap is a difference of
// numbers ~1e-2 m, about 1e-16 / 1e-6 = 1e-10 of delta).
TEST(CylinderWallMechanics, EachSphereMeetsTheWallAtItsOwnRadius) {
  System sys(cylinder_settings(Vec3::Zero(), "own_omega", 0.0, 0.0));
  const double delta = 1e-6;
  const double radii[2] = {kRadius, 2 * kRadius};
  sys.add_particle(Vec3(kCylinderRadius - radii[0] + delta, 0, 0), Vec3::Zero(), Vec3::Zero(), radii[0], test::kDensity);
  sys.add_particle(Vec3(-(kCylinderRadius - radii[1] + delta), 0, 0), Vec3::Zero(), Vec3::Zero(), radii[1], test::kDensity);
  sys.prepare();
  const WallContacts& wc = sys.wall_contacts();
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE("sphere " + std::to_string(i) + " of radius " + std::to_string(radii[i]));
    const double force = hertz_constant(sys.particle_wall(), radii[i]) * std::pow(delta, 1.5);
    EXPECT_NEAR(wc.overlap_m[WallContacts::Cylinder][i] / delta, 1.0, 1e-9);
    EXPECT_NEAR(wc.normal_N[WallContacts::Cylinder][i] / force, 1.0, 1e-9);
    // Inward: towards the axis, -x for the first, +x for the second.
    EXPECT_NEAR(sys.particles().force[i].x() / (i == 0 ? -force : force), 1.0, 1e-9);
  }
}

// Sliding around the wall, gravity off, launched at v0 without spin. With N = m v^2/rho the equations
//   m dv/dt = -mu N,  I dw_z/dt = -r mu N  (I = (2/5) m r^2)
// give v(t) = v0/(1 + mu v0 t/rho) and a slip v + r w_z = (7/2) v - (5/2) v0, which vanishes at v = (5/7) v0,
// t* = 2 rho/(5 mu v0); then the sphere rolls on at (5/7) v0 (no rolling friction here).
// The normal load falls as v^2, so the overlap (~ N^{2/3}) shrinks at d(delta)/dt = -(4/3) mu v delta/rho;
// the sphere starts with that radial velocity, so that the ramp does not set the normal spring ringing.
// Run at dt = 2e-6 s: at the paper's step the dashpot's reading of the curved path (the next test) lowers
// the friction by 0.6 %. Tolerances: rho is taken as R_c - r (the overlap, ~1e-6 m, shifts it by 1e-4); the
// normal force follows the load quasi-statically (the contact's period, ~1e-3 s, is short next to
// rho/(mu v0) = 0.06 s) up to the ringing left by the first step's friction onset (measured 5e-3 at most,
// damped within a few ms): 1e-2 on N, 2e-3 on v (its integral). The zero of the slip is interpolated between
// steps; the friction's onset in the first step and the stick at the end each shift it by ~1 step
// (2e-6 s of t* = 2.4e-2 s): 2e-3 on t*.
TEST(CylinderWallMechanics, SlidingAroundTheWallStopsSlippingAtFiveSevenths) {
  const double v0 = 0.5, mu = 0.3;
  SystemSettings s = cylinder_settings(Vec3::Zero(), "none", mu, 0);
  s.dt_s = 2e-6;
  const double rho = kCylinderRadius - kRadius, m = sphere_mass();
  System sys = orbiting_sphere(s, v0, 0, 4.0 / 3.0 * mu * v0 / rho);
  const double t_star = 2 * rho / (5 * mu * v0);
  const Particles& p = sys.particles();
  double previous_slip = azimuthal_slip(p), previous_t = 0, crossing = -1;
  double worst_v = 0, worst_normal = 0, worst_friction = 0, worst_off_plane = 0;
  int sticking_steps = 0;
  while (sys.time_s() < 2 * t_star) {
    sys.step();
    const double t = sys.time_s(), slip = azimuthal_slip(p), v = azimuthal_velocity(p);
    if (crossing < 0 && slip <= 0) crossing = previous_t + (t - previous_t) * previous_slip / (previous_slip - slip);
    if (t < 0.9 * t_star) {  // sliding: the closed forms
      const WallContacts& wc = sys.wall_contacts();
      worst_v = std::max(worst_v, std::abs(v / (v0 / (1 + mu * v0 * t / rho)) - 1));
      const double normal = wc.normal_N[WallContacts::Cylinder][0];
      worst_normal = std::max(worst_normal, std::abs(normal / (m * v * v / rho) - 1));
      // Coulomb: |F_t| = mu N, along -e_phi (the sliding direction), in the tangent plane.
      const Vec3 e_phi = Vec3(-p.position[0].y(), p.position[0].x(), 0).normalized();
      const Vec3& ft = wc.tangential[WallContacts::Cylinder][0];
      worst_friction = std::max(worst_friction, std::abs(-ft.dot(e_phi) / (mu * normal) - 1));
      worst_off_plane = std::max(worst_off_plane, (ft - ft.dot(e_phi) * e_phi).norm() / ft.norm());
      sticking_steps += wc.sliding[WallContacts::Cylinder][0] == 1 ? 0 : 1;
    }
    previous_slip = slip, previous_t = t;
  }
  EXPECT_LT(worst_v, 2e-3);
  EXPECT_LT(worst_normal, 1e-2);
  EXPECT_LT(worst_friction, 2e-3);  // elastic (Coulomb's) and total normal force: damping share < 1e-3
  // Along the sliding direction only: the history is rotated into each new tangent plane (§2.4); a history
  // left in the old plane would put a part along the normal (1e-4 of |F_t| per step here, v dt/rho).
  EXPECT_LT(worst_off_plane, 1e-9);
  EXPECT_EQ(sticking_steps, 0);
  EXPECT_NEAR(crossing / t_star, 1.0, 2e-3);
  // Rolling on after t*: (5/7) v0, with the slip gone up to the undamped spring's ringing. The spring stuck
  // at its cap, holding at most the energy 0.6 mu N delta_t,max (the integral of the Mindlin-Deresiewicz force
  // to the cap), which bounds the slip speed by sqrt(2 x 0.6 mu N delta_t,max / m_t) with the tangential
  // mode's mass m_t = 2m/7 (1/m_t = 1/m + r^2/I); 1.1 times that for the rounding of "at most".
  EXPECT_NEAR(azimuthal_velocity(p) / (5.0 / 7.0 * v0), 1.0, 2e-3);
  const double v_roll = 5.0 / 7.0 * v0, n_roll = m * v_roll * v_roll / rho;
  const double cap = sys.particle_wall().sliding_displacement_per_overlap * static_overlap(sys, n_roll);
  EXPECT_LT(std::abs(azimuthal_slip(p)), 1.1 * std::sqrt(1.2 * mu * n_roll * cap / (2.0 / 7.0 * m)));
  EXPECT_NEAR(p.velocity[0].z(), 0.0, 1e-12);
  EXPECT_LT(std::abs(std::hypot(p.position[0].x(), p.position[0].y()) - rho), 1e-5);
}

// The dashpot sees the half-step velocity (docs/physics.md §3, §12: the force at x_{n+1} is evaluated with
// v_{n+1/2}). On a curved path that velocity, tangent at the step's midpoint, has a component towards the wall
// v^2 dt/(2 rho) at x_{n+1}: a sphere sliding steadily around the wall reads an approach rate that is not
// there, and the viscoelastic law (§2.3) adds k_H p A sqrt(delta) v^2 dt/(2 rho) to the normal force. The
// centripetal balance holds the total force at m v^2/rho, so the elastic part, which sets the Coulomb limit
// (§2.4), is lower by the factor 1/(1 + p A v^2 dt/(2 rho delta)): 0.6 % at 0.5 m/s in this D = 10 d wall at
// the paper's step, first order in dt. A first-order property of the integrator shared with LAMMPS'
// velocity-Verlet (not a defect); this test pins its size, which docs/physics.md §2.6 quotes. Steady orbit
// without friction (the overlap then stays put): checked after 20 ms (the start's ringing damped, zeta ~ 0.06
// at omega ~ 6e3 /s, so e^-7), to 5 % of the effect (the remaining ringing and the second-order terms).
TEST(CylinderWallMechanics, DashpotReadsTheCurvedPathsHalfStepApproachRate) {
  const double v0 = 0.5, A = 2e-5, p_factor = 1.5;
  SystemSettings s = cylinder_settings(Vec3::Zero(), "none", 0, 0);
  s.contact.dissipation_time_s = A;
  s.contact.damping_prefactor = p_factor;
  System sys = orbiting_sphere(s, v0, 0);
  sys.run_for(0.02);
  const double rho = kCylinderRadius - kRadius, dt = s.dt_s;
  const WallContacts& wc = sys.wall_contacts();
  const double delta = wc.overlap_m[WallContacts::Cylinder][0];
  const double total = wc.normal_N[WallContacts::Cylinder][0];
  const double elastic = hertz_constant(sys.particle_wall(), kRadius) * std::pow(delta, 1.5);
  const double v = azimuthal_velocity(sys.particles());
  const double predicted = p_factor * A * v * v * dt / (2 * rho * delta);
  EXPECT_NEAR((total / elastic - 1) / predicted, 1.0, 0.05);
  EXPECT_NEAR(total / (sphere_mass() * v * v / rho), 1.0, 1e-3);  // the centripetal balance
}

// Rolling around the wall (w_z = -v0/r), gravity off, with rolling friction mu_r: the resistance torque
// mu_r N against the rotation, N = m v^2/rho, decelerates the rolling sphere at
//   (7/5) m dv/dt = -mu_r N / r,  i.e.  d(1/v)/dt = (5/7) mu_r/(r rho),
// for model A (own omega) and the relative form alike (the wall does not turn). Without the normal dashpot
// (A = 0): with it the resistance, which takes the elastic force, would be 0.5 % low at the paper's step
// (the half-step approach rate of the next test but one). The overlap shrinks with the load
// (d ln N/dt = 2 dv/dt / v), and the sphere starts with that radial velocity, so the undamped normal spring
// hardly rings. 1/v is fitted over 0.5 s; the only error is the ringing of the undamped tangential spring,
// as in V8 on the floor: 2e-3 (measured 2e-4).
class CylinderWallRolling : public ::testing::TestWithParam<std::string> {};
TEST_P(CylinderWallRolling, DeceleratesAsTheRollingResistanceOfTheCentripetalLoad) {
  const double v0 = 0.5, mu = 0.3, mu_r = 3e-5;  // 10 x the study's mu_r: a 10 % change of 1/v in 0.5 s
  SystemSettings s = cylinder_settings(Vec3::Zero(), GetParam(), mu, mu_r);
  s.contact.dissipation_time_s = 0;
  const double rho = kCylinderRadius - kRadius;
  const double shrink = 2.0 / 3.0 * 2 * (5.0 / 7.0) * mu_r / kRadius * v0 / rho;  // -(d delta/dt)/delta
  System sys = orbiting_sphere(s, v0, -v0 / kRadius, shrink);
  std::vector<double> t, inverse_v;
  for (int k = 1; sys.time_s() < 0.5; ++k) {
    sys.step();
    if (k % 50 == 0) t.push_back(sys.time_s()), inverse_v.push_back(1 / azimuthal_velocity(sys.particles()));
  }
  EXPECT_NEAR(slope(t, inverse_v) / (5.0 / 7.0 * mu_r / (kRadius * rho)), 1.0, 2e-3);
  EXPECT_LT(std::abs(azimuthal_slip(sys.particles())), 1e-3 * v0);
}
INSTANTIATE_TEST_SUITE_P(RollingModels, CylinderWallRolling, ::testing::Values("own_omega", "relative_omega"));

// V8 on the floor for each rolling model: rolling at v0 the sphere decelerates at (5/7)(mu_r/R) g; the slope
// of v(t) over 0.4 s, 1 % (the spring's ringing, as in test_walls_friction.cpp's V8).
class FloorRolling : public ::testing::TestWithParam<std::string> {};
TEST_P(FloorRolling, V8DecelerationForEachRollingModel) {
  const double v0 = 0.1, mu_r = 3e-6;
  SystemSettings s;
  s.gravity_m_s2 = Vec3(0, 0, -kGravity);
  s.container.floor = true;
  s.contact.rolling = GetParam();
  s.particle_material.rolling_friction_m = mu_r;
  s.wall_material = s.particle_material;
  System sys(s);
  const double delta = static_overlap(sys, sphere_mass() * kGravity);
  sys.add_particle(Vec3(0, 0, kRadius - delta), Vec3(v0, 0, 0), Vec3(0, v0 / kRadius, 0), kRadius, test::kDensity);
  sys.prepare();
  std::vector<double> t, v;
  for (int k = 1; sys.time_s() < 0.4; ++k) {
    sys.step();
    if (k % 50 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].x());
  }
  EXPECT_NEAR(-slope(t, v) / (5.0 / 7.0 * mu_r / kRadius * kGravity), 1.0, 0.01);
}
INSTANTIATE_TEST_SUITE_P(RollingModels, FloorRolling, ::testing::Values("own_omega", "relative_omega"));

// Pressed against the wall at +x by a horizontal gravity g_x (normal load N = m g_x) under the vertical
// gravity g_z, no floor. With the rotation held by a large rolling resistance (mu_r = 2 r: the friction's
// torque r F_t <= r mu N stays below mu_r N), the sphere is a block on a vertical wall: held iff
// mu g_x >= g_z, and then the wall carries its weight (the study's wall force, the sum of the wall contacts'
// F_z on the particles, = +m g_z, upward positive; their normal force m g_x); otherwise it slides down at
// g_z - mu g_x.
// Held (mu g_x = 1.2 and 1.05 g_z): released with an empty tangential spring, the sphere first overshoots into
// sliding (the undamped Mindlin spring holds at most 0.6 mu N delta_t,max of energy, less than the load's
// work m g delta_t,max), then sticks and rings about a fixed point for ever (gamma_t = 0, nothing damps it).
// After 0.05 s: no sliding at any step, and over the next 0.05 s (~45 periods 2 pi sqrt(m/k_t) ~ 1.1 ms)
// the mean height of the second half differs from the first's by less than delta_t,max (the spring's whole
// span; a sphere sliding at 0.05 g would shift it 600 times that). The mean wall forces equal the weight and the
// load to 3e-3: the spring's force swings by at most mu N - m g (<= 0.2 m g) about the weight, and a mean over
// ~45 periods, not a whole number of them, is off by at most that amplitude / (pi 45) = 1.4e-3 m g.
// Sliding (mu g_x = 0.95 and 0.8 g_z): the slope of v_z over 0.05 s, 1 % (Coulomb force mu N exactly while sliding).
SystemSettings pressed_settings(double gx, double mu, double mu_r, const std::string& rolling = "own_omega") {
  return cylinder_settings(Vec3(gx, 0, -kGravity), rolling, mu, mu_r);
}
System pressed_sphere(const SystemSettings& s) {
  System sys(s);
  const double delta = static_overlap(sys, sphere_mass() * s.gravity_m_s2.x());
  sys.add_particle(Vec3(kCylinderRadius - kRadius + delta, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  return sys;
}

TEST(CylinderWallMechanics, StaticFrictionHoldsTheWeightIffMuNExceedsIt) {
  const double mu = 0.3, m = sphere_mass();
  for (const double margin : {1.2, 1.05}) {  // held: mu g_x = margin g_z
    SCOPED_TRACE(margin);
    const double gx = margin * kGravity / mu;
    System sys = pressed_sphere(pressed_settings(gx, mu, 2 * kRadius));
    sys.run_for(0.05);
    const int steps = static_cast<int>(0.05 / sys.settings().dt_s);
    double wall_z = 0, wall_n = 0, first_half = 0, second_half = 0;
    int sliding_steps = 0;
    for (int k = 0; k < steps; ++k) {
      sys.step();
      const BoundaryForces b = boundary_forces(sys);
      wall_z += b.wall_force_z_N, wall_n += b.wall_force_normal_N;
      (k < steps / 2 ? first_half : second_half) += sys.particles().position[0].z();
      sliding_steps += sys.wall_contacts().sliding[WallContacts::Cylinder][0];
    }
    EXPECT_EQ(sliding_steps, 0);
    const double delta = sys.wall_contacts().overlap_m[WallContacts::Cylinder][0];
    const double span = sys.particle_wall().sliding_displacement_per_overlap * delta;  // delta_t,max
    EXPECT_LT(std::abs(second_half - first_half) / (steps / 2), span) << "the sphere creeps down the wall";
    EXPECT_NEAR(wall_z / steps / (m * kGravity), 1.0, 3e-3) << "the wall carries the weight, upward positive";
    EXPECT_NEAR(wall_n / steps / (m * gx), 1.0, 3e-3);
    EXPECT_EQ(boundary_forces(sys).floor_force_z_N, 0);
  }
  for (const double margin : {0.95, 0.8}) {  // sliding: mu g_x = margin g_z
    SCOPED_TRACE(margin);
    const double gx = margin * kGravity / mu;
    System sys = pressed_sphere(pressed_settings(gx, mu, 2 * kRadius));
    std::vector<double> t, v;
    for (int k = 1; sys.time_s() < 0.05; ++k) {
      sys.step();
      if (k % 20 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].z());
    }
    EXPECT_NEAR(slope(t, v) / -(kGravity - mu * gx), 1.0, 0.01);
    EXPECT_LT(sys.particles().angular_velocity[0].norm() * kRadius, 1e-9) << "the rotation is held";
    EXPECT_EQ(sys.wall_contacts().sliding[WallContacts::Cylinder][0], 1);
  }
}

// Free to turn, with the study's mu_r (3 um), the same sphere rolls down the wall: tan(theta) = g_z/g_x = 0.5
// < (7/2) mu = 1.05, so without slip, at a = (5/7)(g_z - (mu_r/r) g_x) (V9 on the wall: the wall is an
// incline at 90 - theta, its curvature across the motion). Slope of v_z over 0.05 s, 1 %, as V9.
TEST(CylinderWallMechanics, RollsDownTheWallAtTheInclineAcceleration) {
  const double mu = 0.3, mu_r = 3e-6, gx = 2 * kGravity;
  for (const std::string rolling : {"own_omega", "relative_omega"}) {
    System sys = pressed_sphere(pressed_settings(gx, mu, mu_r, rolling));
    std::vector<double> t, v;
    for (int k = 1; sys.time_s() < 0.05; ++k) {
      sys.step();
      if (k % 20 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].z());
    }
    EXPECT_NEAR(slope(t, v) / -(5.0 / 7.0 * (kGravity - mu_r / kRadius * gx)), 1.0, 0.01) << rolling;
    EXPECT_EQ(sys.wall_contacts().sliding[WallContacts::Cylinder][0], 0) << rolling;
  }
}

// A frictionless elastic bounce (A = 0, mu = 0) at an oblique angle, 45 degrees to the wall's normal in the
// horizontal plane with a vertical component too, gravity off. The wall's force is along e_rho, through the
// axis, so it has no moment about z: L_z = m (x v_y - y v_x) is conserved, and the velocity-Verlet step
// conserves it exactly (the drift adds dt (v_x v_y - v_y v_x) = 0, the kick c (x y - y x) = 0): to round-off,
// 1e-12. v_z is untouched (the normal has no z part) and no torque acts. The kinetic energy is conserved up to
// the integrator's error at 120 steps per contact (dt = 2e-6 s; V1 allows 1e-3 in epsilon): 1e-4 relative.
TEST(CylinderWallMechanics, FrictionlessObliqueBounceConservesEnergyAndAxialMomentum) {
  SystemSettings s = test::free_space_settings();
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = kCylinderRadius;
  s.dt_s = 2e-6;
  const Vec3 v(std::cos(M_PI / 4), std::sin(M_PI / 4), 0.3);  // at (x0, 0, 0): 45 degrees to e_rho = e_x
  System sys(s);
  const double x0 = kCylinderRadius - kRadius - 5e-4;
  sys.add_particle(Vec3(x0, 0, 0), v, Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  const double lz0 = x0 * v.y();
  bool touched = false;
  const Particles& p = sys.particles();
  while (sys.time_s() < 0.004) {
    sys.step();
    touched = touched || sys.wall_contacts().overlap_m[WallContacts::Cylinder][0] > 0;
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(sys.wall_contacts().overlap_m[WallContacts::Cylinder][0], 0) << "still in contact";
  const Vec3& x = p.position[0];
  const Vec3& w = p.velocity[0];
  EXPECT_NEAR((x.x() * w.y() - x.y() * w.x()) / lz0, 1.0, 1e-12);
  EXPECT_EQ(w.z(), v.z());
  EXPECT_NEAR(w.squaredNorm() / v.squaredNorm(), 1.0, 1e-4);
  EXPECT_EQ(p.angular_velocity[0].norm(), 0.0);
  // It came off the wall moving inwards: the radial velocity reversed.
  EXPECT_LT(x.x() * w.x() + x.y() * w.y(), 0);
}

}  // namespace
}  // namespace dem
