// Physics validation of friction and walls through System (docs/physics.md §4):
//   V7 slide-to-roll transition on a flat floor
//   V8 rolling-friction deceleration (Zhou model A, own omega)
//   V9 sphere on an incline (gravity tilted over the floor): rolling, held, sliding
//   particle impact on the cylinder wall (same law as the floor, curved normal)
// Each sphere starts at the static overlap of its load, so the normal force is m g cos(theta) from step one.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"

namespace dem {
namespace {

using test::kGravity;
using test::kRadius;
using test::slope;
using test::sphere_mass;

// Paper material and time step, floor at z = 0, gravity tilted by theta about y (down-slope = +x).
SystemSettings floor_settings(double theta_rad, const std::string& rolling, double rolling_friction_m) {
  SystemSettings s;
  s.gravity_m_s2 = kGravity * Vec3(std::sin(theta_rad), 0, -std::cos(theta_rad));
  s.container.floor = true;
  s.contact.rolling = rolling;
  s.particle_material.rolling_friction_m = rolling_friction_m;
  s.wall_material = s.particle_material;  // mu_w = mu_s = 0.3
  return s;
}

// A sphere resting on the floor at the static overlap of its normal load m g cos(theta).
System sphere_on_floor(const SystemSettings& s, const Vec3& v, const Vec3& w) {
  System sys(s);
  const double k = hertz_constant(mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  const double load = sphere_mass() * std::abs(s.gravity_m_s2.z());
  const double delta = std::pow(load / k, 2.0 / 3.0);
  sys.add_particle(Vec3(0, 0, kRadius - delta), v, w, kRadius, test::kDensity);
  sys.prepare();
  return sys;
}

// Slip velocity of the contact point along x: v_x + (w x R n)_x with n = -e_z, i.e. v_x - R w_y.
double slip_x(const System& sys) {
  const Particles& p = sys.particles();
  return p.velocity[0].x() - kRadius * p.angular_velocity[0].y();
}

// V7. Launched sliding (v0 = 0.1 m/s, w0 = 0, mu_w the wall's friction, mu_r = 0): Coulomb friction mu_w m g
// decelerates the centre and spins the sphere up until the slip vanishes at t* = 2 v0/(7 mu_w g), after
// v0 t* - mu_w g t*^2/2 = (12/49) v0^2/(mu_w g); then it rolls at (5/7) v0. The slip decreases linearly and its
// zero crossing is interpolated between steps, so t* and the distance are exact up to the one step
// (1.7e-5 s of 9.7e-3 s at mu_w = 0.3) in which the Mindlin spring turns from sliding to sticking: tolerance
// 0.5% (docs/physics.md: 1%). After t* the undamped tangential spring (gamma_t = 0) rings with an amplitude of
// ~3e-4 m/s about the rolling speed; averaged over 10 ms (~14 periods) the mean is held to 0.2%.
// Returns t* (s) and the distance slid (m) as measured.
std::pair<double, double> check_slide_to_roll(const SystemSettings& s, double v0) {
  const double mu = s.wall_material.sliding_friction;  // a particle-wall contact: the wall's friction (§2.6)
  System sys = sphere_on_floor(s, Vec3(v0, 0, 0), Vec3::Zero());
  const double t_star = 2 * v0 / (7 * mu * kGravity);
  const double distance = 12.0 / 49.0 * v0 * v0 / (mu * kGravity);
  double t_cross = -1, x_cross = 0;
  double u_prev = slip_x(sys), x_prev = sys.particles().position[0].x(), t_prev = 0;
  double sum_v = 0, sum_rw = 0;
  int count = 0;
  // The rolling speed is averaged from 1.9 t* over at least 10 ms (as at mu_w = 0.3: 1.9 t* to 3 t*).
  const double averaged_from = 1.9 * t_star, end = averaged_from + std::max(1.1 * t_star, 10e-3);
  while (sys.time_s() < end) {
    sys.step();
    const double u = slip_x(sys), x = sys.particles().position[0].x(), t = sys.time_s();
    if (t_cross < 0) {
      EXPECT_NEAR(sys.particles().velocity[0].x(), v0 - mu * kGravity * t, 1e-3 * v0) << "t = " << t;
      if (u <= 0) {
        const double f = u_prev / (u_prev - u);
        t_cross = t_prev + f * (t - t_prev);
        x_cross = x_prev + f * (x - x_prev);
      }
    }
    if (t > averaged_from) {
      sum_v += sys.particles().velocity[0].x();
      sum_rw += kRadius * sys.particles().angular_velocity[0].y();
      ++count;
    }
    u_prev = u, x_prev = x, t_prev = t;
  }
  EXPECT_GT(t_cross, 0);
  EXPECT_NEAR(t_cross / t_star, 1.0, 5e-3);
  EXPECT_NEAR(x_cross / distance, 1.0, 5e-3);
  EXPECT_NEAR(sum_v / count / (5.0 / 7.0 * v0), 1.0, 2e-3);
  EXPECT_NEAR(sum_rw / count / (5.0 / 7.0 * v0), 1.0, 2e-3);  // rolls without slip
  return {t_star, distance};
}

TEST(V7_SlideToRoll, TransitionTimeAndRollingSpeed) {
  const auto [t_star, distance] = check_slide_to_roll(floor_settings(0, "none", 0), 0.1);
  // The expected numbers of docs/physics.md §4 (3 digits).
  EXPECT_NEAR(t_star / 9.71e-3, 1.0, 1e-3);
  EXPECT_NEAR(distance / 8.32e-4, 1.0, 1e-3);
}

// The same slide on a floor whose friction differs from the particles' (mu_w = 0.5, mu_p = 0.1): a sphere
// touches only the floor, so it must decelerate at mu_w g and stop slipping at t* = 2 v0/(7 mu_w g); taking the
// particle friction for the wall's would give a five times smaller deceleration and a five times later t*
// (far outside the 0.1% of v0 and 0.5% tolerances of check_slide_to_roll, which hold at either mu: the sliding
// step is 1.7e-5 s of t* = 5.8e-3 s here). The other way round (mu_w = 0.1, mu_p = 0.5) as well, with its longer
// slide (29 ms).
TEST(V7_SlideToRoll, TheFloorsFrictionNotTheParticlesDecidesTheSlide) {
  for (const auto& [mu_p, mu_w] : {std::pair{0.1, 0.5}, std::pair{0.5, 0.1}}) {
    SCOPED_TRACE("mu_p = " + std::to_string(mu_p) + ", mu_w = " + std::to_string(mu_w));
    SystemSettings s = floor_settings(0, "none", 0);
    s.particle_material.sliding_friction = mu_p;
    s.wall_material.sliding_friction = mu_w;
    check_slide_to_roll(s, 0.1);
  }
}

// V8. Rolling without slip at v0 with model A (mu_r = 3 um on particle and wall): the torque mu_r m g
// against w decelerates the sphere at (5/7)(mu_r/R) g = 2.10e-2 m/s^2. The slope of v(t) over 0.4 s is
// fitted; the only error is the ringing of the undamped tangential spring (relative ~1e-3 of a), so the
// tolerance is 1% (docs/physics.md: 2%).
TEST(V8_RollingFriction, ConstantDeceleration) {
  const double v0 = 0.1, mu_r = 3e-6;
  System sys = sphere_on_floor(floor_settings(0, "own_omega", mu_r), Vec3(v0, 0, 0),
                               Vec3(0, v0 / kRadius, 0));
  const double a = 5.0 / 7.0 * mu_r / kRadius * kGravity;
  std::vector<double> t, v;
  for (int s = 1; sys.time_s() < 0.4; ++s) {
    sys.step();
    if (s % 50 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].x());
  }
  EXPECT_NEAR(-slope(t, v) / a, 1.0, 0.01);
  EXPECT_NEAR(a / 2.10e-2, 1.0, 2e-3);  // docs/physics.md's number (3 digits)
  EXPECT_NEAR(slip_x(sys), 0.0, 1e-3 * v0);
}

// V8 with a floor whose rolling friction is not the particles' (mu_r,w = 3 um, mu_r,p = 0 and the other way
// round, 6 um): a sphere rolling on the floor touches only the floor, so it decelerates at (5/7)(mu_r,w/R) g,
// 2.10e-2 m/s^2 and 0 (tolerance as V8: 1% of the first; the second must stay below 1% of it, the ringing of
// the undamped tangential spring averaging out of the fitted slope). The particles' mu_r taken for the
// wall's would give 0 and 4.2e-2 m/s^2.
TEST(V8_RollingFriction, TheFloorsRollingFrictionNotTheParticlesDecelerates) {
  const double v0 = 0.1;
  for (const auto& [mu_r_p, mu_r_w] : {std::pair{0.0, 3e-6}, std::pair{6e-6, 0.0}}) {
    SCOPED_TRACE("mu_r,p = " + std::to_string(mu_r_p) + ", mu_r,w = " + std::to_string(mu_r_w));
    SystemSettings settings = floor_settings(0, "own_omega", mu_r_p);
    settings.wall_material.rolling_friction_m = mu_r_w;
    System sys = sphere_on_floor(settings, Vec3(v0, 0, 0), Vec3(0, v0 / kRadius, 0));
    const double a = 5.0 / 7.0 * mu_r_w / kRadius * kGravity, a_ref = 5.0 / 7.0 * 3e-6 / kRadius * kGravity;
    std::vector<double> t, v;
    for (int s = 1; sys.time_s() < 0.4; ++s) {
      sys.step();
      if (s % 50 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].x());
    }
    EXPECT_NEAR(-slope(t, v), a, 0.01 * a_ref);
  }
}

// V8 continued: a slow roller (v0 = 2 mm/s) stops after v0^2/(2a) and stays stopped: the rolling
// resistance holds the rotation (docs/physics.md §2.5), with no chatter and no creep. Distance to 2% (the
// deceleration law holds to 1%, the last step of the stop adds little). What remains at rest is the ringing
// of the undamped tangential spring (gamma_t = 0): at the stop it carries the friction force that
// decelerated the centre, f = m a, and, the rotation being held, it rings with the centre at velocity
// amplitude f / sqrt(k_t m) (k_t = 8 G* sqrt(R delta), the floor contact's Mindlin stiffness, §2.4) and
// displacement amplitude f / k_t about a fixed point. Bounds: 1.5 times those amplitudes (the spring cannot
// hold much more energy than at the stop; nothing feeds it), and the mean position over the last 0.2 s
// (many periods of 2 pi sqrt(m / k_t) ~ 1.2 ms) moves by less than one displacement amplitude between
// its two halves: no creep. And the rotation: R |w| below the same velocity bound.
TEST(V8_RollingFriction, StopsAndStaysStopped) {
  const double v0 = 2e-3, mu_r = 3e-6;
  System sys = sphere_on_floor(floor_settings(0, "own_omega", mu_r), Vec3(v0, 0, 0),
                               Vec3(0, v0 / kRadius, 0));
  const double a = 5.0 / 7.0 * mu_r / kRadius * kGravity;
  sys.run_for(1.5 * v0 / a);
  const Particles& p = sys.particles();
  EXPECT_NEAR(p.position[0].x() / (v0 * v0 / (2 * a)), 1.0, 0.02);
  const double m = sphere_mass();
  const double overlap = sys.wall_contacts().overlap_m[WallContacts::Floor][0];
  const double k_t = 8 * sys.particle_wall().effective_shear_modulus_Pa * std::sqrt(kRadius * overlap);
  const double f = m * a;
  const double v_amplitude = f / std::sqrt(k_t * m), x_amplitude = f / k_t;
  double largest_v = 0, largest_rw = 0, first_half = 0, second_half = 0;
  const int steps = static_cast<int>(0.2 / sys.settings().dt_s);
  for (int s = 0; s < steps; ++s) {
    sys.step();
    largest_v = std::max(largest_v, p.velocity[0].norm());
    largest_rw = std::max(largest_rw, kRadius * p.angular_velocity[0].norm());
    (s < steps / 2 ? first_half : second_half) += p.position[0].x();
  }
  EXPECT_LT(largest_v, 1.5 * v_amplitude);
  EXPECT_LT(largest_rw, 1.5 * v_amplitude);
  EXPECT_LT(std::abs(second_half - first_half) / (steps / 2), x_amplitude);
}

// V9. Incline, released at rest.
//  * theta = 10 deg: tan(theta) = 0.18 < (7/2) mu = 1.05, so it rolls without slip at
//    a = (5/7) g (sin(theta) - (mu_r/R) cos(theta)); slope of v(t) over 0.1 s, 1% (docs/physics.md) — the
//    error is the spring ringing as in V8.
//  * theta = 0.1 deg < theta_c = atan(mu_r/R) = 0.172 deg: rolling friction holds it (see that test).
//  * theta = 50 deg: tan(theta) = 1.19 > 1.05, so it slides: the centre accelerates at
//    g (sin(theta) - mu cos(theta)) exactly (Coulomb force mu m g cos(theta)); 1%.
TEST(V9_Incline, RollsAtTheAnalyticAcceleration) {
  const double theta = 10 * M_PI / 180, mu_r = 3e-6;
  System sys = sphere_on_floor(floor_settings(theta, "own_omega", mu_r), Vec3::Zero(), Vec3::Zero());
  const double a = 5.0 / 7.0 * kGravity * (std::sin(theta) - mu_r / kRadius * std::cos(theta));
  std::vector<double> t, v;
  for (int s = 1; sys.time_s() < 0.1; ++s) {
    sys.step();
    if (s % 20 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].x());
  }
  EXPECT_NEAR(slope(t, v) / a, 1.0, 0.01);
  // No slip: the contact point stays put up to the ringing of the undamped tangential spring, which is
  // loaded to F_t = (2/7) m g sin(theta) = 5e-6 N at release and oscillates with slip amplitude
  // F_t / sqrt(k_t (2/7) m) ~ 2e-4 m/s (k_t ~ 218 N/m); the bound is 1.5 times that, 0.25% of v.
  EXPECT_LT(std::abs(slip_x(sys)), 3e-4);
  EXPECT_EQ(sys.wall_contacts().sliding[WallContacts::Floor][0], 0);
}

// V9 held: below theta_c the rolling resistance must hold the sphere still (w = 0), not let it creep.
// Released at rest, the undamped tangential spring (gamma_t = 0) takes up the down-slope load
// F = m g sin(theta) by ringing about its equilibrium; while the ringing's peak torque R F_t exceeds the
// bound C = mu_r m g cos(theta) the sphere turns and the resistance dissipates, until the peak is below C
// (measured: within 0.1 s). So it settles for 0.3 s first. Then, with the rotation held, the centre rings on
// the floor contact's Mindlin spring k_t = 8 G* sqrt(R delta) (§2.4) at amplitude at most
// x_a = (C/R - F)/k_t (5.9e-10 m; a larger one would exceed C and be dissipated) about a fixed point.
// Criteria over the next 0.2 s (~145 periods 2 pi sqrt(m/k_t) = 1.4 ms):
//   * mean |w| below 1e-9 rad/s (measured: round-off, ~1e-20);
//   * the range of x below 3 x_a (the ringing spans 2 x_a), and the mean of x moves by less than x_a
//     between the window's halves (the ringing averages out; measured ~1e-11 m).
// A limiter that is viscous below its cap (M = -I w / dt, docs/physics.md §2.5) balances the spring's torque
// R F only with w = R F dt / I, i.e. it creeps at R w = (5/2) g sin(theta) dt = 7.2e-7 m/s: mean |w| = 7e-4
// rad/s, the halves' means 7e-8 m apart and a range of 1.4e-7 m, each over 80 times its bound (measured so
// with the limiter made viscous on purpose, not committed). The 1% of a free roll, 2.4e-6 m, that this test
// used to allow would have passed it.
TEST(V9_Incline, HeldBelowTheRollingFrictionAngle) {
  const double theta = 0.1 * M_PI / 180, mu_r = 3e-6;
  ASSERT_LT(std::tan(theta), mu_r / kRadius);
  System sys = sphere_on_floor(floor_settings(theta, "own_omega", mu_r), Vec3::Zero(), Vec3::Zero());
  sys.run_for(0.3);
  const double m = sphere_mass(), dt = sys.settings().dt_s;
  const double load = m * kGravity * std::sin(theta), bound = mu_r * m * kGravity * std::cos(theta);
  const double overlap = sys.wall_contacts().overlap_m[WallContacts::Floor][0];
  ASSERT_GT(overlap, 0);
  const double k_t = 8 * sys.particle_wall().effective_shear_modulus_Pa * std::sqrt(kRadius * overlap);
  const double x_amplitude = (bound / kRadius - load) / k_t;
  const double creep_speed = kRadius * (kRadius * load * dt / sys.particles().inertia[0]);
  const Particles& p = sys.particles();
  const int steps = static_cast<int>(0.2 / dt);
  double sum_w = 0, first_half = 0, second_half = 0;
  double x_min = p.position[0].x(), x_max = x_min;
  for (int s = 0; s < steps; ++s) {
    sys.step();
    sum_w += p.angular_velocity[0].norm();
    (s < steps / 2 ? first_half : second_half) += p.position[0].x();
    x_min = std::min(x_min, p.position[0].x());
    x_max = std::max(x_max, p.position[0].x());
  }
  EXPECT_LT(sum_w / steps, 1e-9) << "the sphere turns below the rolling friction angle";
  EXPECT_LT(x_max - x_min, 3 * x_amplitude);
  EXPECT_LT(std::abs(second_half - first_half) / (steps / 2), x_amplitude) << "the sphere creeps";
  // The bounds separate held from creeping by a wide margin: the creep's shift of the halves' means is
  // over 100 times x_a.
  EXPECT_GT(creep_speed * 0.1, 100 * x_amplitude);
}

TEST(V9_Incline, SlidesAboveTheFrictionLimit) {
  const double theta = 50 * M_PI / 180, mu = 0.3, mu_r = 3e-6;
  ASSERT_GT(std::tan(theta), 3.5 * mu);
  System sys = sphere_on_floor(floor_settings(theta, "own_omega", mu_r), Vec3::Zero(), Vec3::Zero());
  const double a = kGravity * (std::sin(theta) - mu * std::cos(theta));
  std::vector<double> t, v;
  for (int s = 1; sys.time_s() < 0.05; ++s) {
    sys.step();
    if (s % 20 == 0) t.push_back(sys.time_s()), v.push_back(sys.particles().velocity[0].x());
  }
  EXPECT_NEAR(slope(t, v) / a, 1.0, 0.01);
  EXPECT_EQ(sys.wall_contacts().sliding[WallContacts::Floor][0], 1);
}

// Impact on the cylinder wall: the same law as the floor with the normal e_r, so eps equals the
// Mueller-Poeschel value for the wall's k_H (1%, as V3), the sphere comes back along the incoming line
// (no tangential force on a normal impact: 1e-9 relative), and no floor or gravity acts.
TEST(CylinderWall, ObliqueRadialImpact) {
  SystemSettings s = test::free_space_settings();
  s.contact.dissipation_time_s = 2e-5;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 0.02;
  s.dt_s = 2e-6;  // t_c ~ 2.4e-4 s at 1 m/s: 120 steps per contact, as the collision tests
  const double v = 1.0;
  const Vec3 dir(std::cos(0.5), std::sin(0.5), 0);
  System sys(s);
  sys.add_particle(0.017 * dir, v * dir, Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  sys.run_for(0.01);  // 2 mm to the wall and back inside
  const Particles& p = sys.particles();
  const double k = hertz_constant(sys.particle_wall(), kRadius);
  const double expected = test::mueller_poeschel_restitution(v, 2e-5, 1.5, k, sphere_mass());
  EXPECT_NEAR(-p.velocity[0].dot(dir) / (v * expected), 1.0, 0.01);
  EXPECT_NEAR(p.velocity[0].cross(dir).norm(), 0.0, 1e-9 * v);
  EXPECT_LT(p.position[0].norm(), 0.019);
}

}  // namespace
}  // namespace dem
