// The rolling-resistance limit of model A acts on a particle's total rolling torque (docs/physics.md §2.5).
// A cap per contact let a particle with Z contacts turn w into (1 - Z) w in one step, and below its cap the
// resistance acted as a viscous torque I |w| / dt that could not hold a static torque. Both failures are
// tested here on the System, through the whole force sweep:
//   a frictionless periodic chain of 4 spheres on the floor (3 contacts each) given a spin comes to rest;
//   a frictional sphere pressed into the floor-wall corner of a cylinder, on a slight incline, does not creep.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"
#include "step/reference_step.hpp"

namespace dem {
namespace {

using test::kGravity;
using test::kRadius;
using test::sphere_mass;

// Paper material and time step (docs/physics.md §1), model A rolling with mu_r = 3 um.
SystemSettings rolling_settings(double sliding_friction) {
  SystemSettings s;
  s.contact.rolling = "own_omega";
  s.particle_material.sliding_friction = sliding_friction;
  s.particle_material.rolling_friction_m = 3e-6;
  s.wall_material = s.particle_material;
  s.container.floor = true;
  return s;
}

// Static overlap of a Hertz contact carrying `load_N` (docs/physics.md §2.2): delta = (F / k_H)^{2/3}.
double static_overlap(const PairCoefficients& c, double radius_eff_m, double load_N) {
  return std::pow(load_N / hertz_constant(c, radius_eff_m), 2.0 / 3.0);
}

// Four equal spheres in a row along x, periodic in x with period 4 (d - delta_pp), so each touches its two
// neighbours (overlap delta_pp) and the floor: three contacts, no friction, so no torque but the rolling
// resistance. Each is given w0 = 1e-3 rad/s about y. The pair overlap (2 um) makes every contact's mu_r F_n
// larger than I w0 / dt, the regime in which a per-contact cap reverses w by (1 - 3) w0 each step (the issue
// measured |w| = 5.9e-4 rad/s for ever with its overlaps, flipping sign every half step).
//
// Expected: the resistance bound C = sum mu_r F_cn exceeds I |w| / dt, so the implicit step of §2.5 takes
// M = -I w / dt and the rotation stops within the step; afterwards nothing spins it up (no friction, normal
// forces through the centres). What remains of w is round-off of the terms I w / dt and their sums, ~1e-16
// relative: the bound 1e-9 w0 leaves a wide margin, while the per-contact cap fails it by 8 orders (it kept
// |w| = 4.6e-4 rad/s here).
TEST(RollingLimiter, FrictionlessChainOnTheFloorComesToRest) {
  SystemSettings s = rolling_settings(0.0);
  const double pair_overlap = 2e-6, diameter = 2 * kRadius;
  const double period = 4 * (diameter - pair_overlap);
  s.container.side = SideWall::Periodic;
  s.container.set_period(Vec3(period, 10 * diameter, 0));
  const PairCoefficients pw = mix(s.particle_material, s.wall_material, s.wall_material);
  const double floor_overlap = static_overlap(pw, kRadius, sphere_mass() * kGravity);
  const double w0 = 1e-3;
  System sys(s);
  for (int q = 0; q < 4; ++q)
    sys.add_particle(Vec3(-0.5 * period + (q + 0.5) * (diameter - pair_overlap), 0, kRadius - floor_overlap),
                     Vec3::Zero(), Vec3(0, w0, 0), kRadius, test::kDensity);
  sys.prepare();
  // The regime of the issue: every contact alone would have reversed w under a per-contact cap.
  const double inertia = sys.particles().inertia[0];
  const PairCoefficients pp = sys.particle_particle();
  const double pair_force = hertz_constant(pp, 0.5 * kRadius) * std::pow(pair_overlap, 1.5);
  ASSERT_GT(s.particle_material.rolling_friction_m * pair_force, inertia * w0 / s.dt_s);
  ASSERT_EQ(sys.neighbors().partner.size(), 4u);  // the ring's 4 pairs, nothing across it
  double largest = 0;
  for (int step = 0; step < 400; ++step) {
    sys.step();
    if (step >= 100)
      for (int q = 0; q < 4; ++q) largest = std::max(largest, sys.particles().angular_velocity[q].norm());
  }
  EXPECT_LT(largest, 1e-9 * w0) << "the chain keeps spinning: the rolling limit is not the particle's";
}

// A sphere in the corner between the floor and the cylinder wall, on a slight incline along the wall:
// gravity is tilted by 20 degrees towards the wall (so it presses on both contacts) and by beta = 0.05
// degrees along it (+y), with friction mu = 0.3 and model A rolling (mu_r = 3 um). The down-slope weight
// m g sin(beta) ~ 9e-8 N is carried by the contacts' static friction, whose torque about the centre,
// ~ R m g sin(beta) ~ 9e-11 N m, the rolling resistance must hold: its bound mu_r (F_floor + F_wall)
// ~ 3.3e-10 N m is larger, so the sphere must stay where it is, with w = 0 (the continuum solution).
// A resistance that is viscous below its cap (M = -I w / dt, the per-contact limiter) balances that torque
// only with w ~ T dt / I != 0: the sphere creeps (measured with that limiter: mean |w| = 1.3e-4 rad/s, the
// centre moving 9e-9 m in 0.1 s while the springs take up the rotation). Criterion: after 0.3 s, over the
// next 0.1 s, the mean |w| is below 1e-9 rad/s and the centre moves less than 1e-9 m (what remains is the
// settling of the springs, which decays, and round-off).
TEST(RollingLimiter, SphereInTheFloorWallCornerDoesNotCreep) {
  SystemSettings s = rolling_settings(0.3);
  const double theta = 20 * M_PI / 180, beta = 0.05 * M_PI / 180;
  s.gravity_m_s2 = kGravity * Vec3(std::sin(theta), std::sin(beta), -std::cos(theta)).normalized();
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 10 * kRadius;
  const PairCoefficients pw = mix(s.particle_material, s.wall_material, s.wall_material);
  const double m = sphere_mass();
  const Vec3 g = s.gravity_m_s2;
  const double floor_overlap = static_overlap(pw, kRadius, m * std::abs(g.z()));
  const double wall_overlap = static_overlap(pw, kRadius, m * g.x());
  ASSERT_LT(kRadius * m * std::abs(g.y()), s.particle_material.rolling_friction_m * m * (std::abs(g.z()) + g.x()));
  System sys(s);
  sys.add_particle(Vec3(s.container.cylinder_radius_m - kRadius + wall_overlap, 0, kRadius - floor_overlap),
                   Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  sys.run_for(0.3);
  ASSERT_GT(sys.wall_contacts().overlap_m[WallContacts::Floor][0], 0);
  ASSERT_GT(sys.wall_contacts().overlap_m[WallContacts::Cylinder][0], 0);
  const Vec3 start = sys.particles().position[0];
  double sum_w = 0;
  int count = 0;
  for (double end = sys.time_s() + 0.1; sys.time_s() < end; ++count) {
    sys.step();
    sum_w += sys.particles().angular_velocity[0].norm();
  }
  EXPECT_LT(sum_w / count, 1e-9) << "the sphere creeps in the corner";
  EXPECT_LT((sys.particles().position[0] - start).norm(), 1e-9);
}

// Unequal spheres: each particle's rolling stop uses its own moment of inertia (docs/physics.md §2.5,
// M_needed = -(I_i w_i / dt + T_i)). A sphere A of radius 2R rests on the floor and a sphere B of radius R
// rests on top of it, centres on the z axis, at their static Hertz overlaps; A spins at w_A0 = -1 rad/s and
// B at w_B0 = +2 rad/s about z (opposite senses), frictionless. Both spins are along both contact normals,
// so no contact slips (w x n = 0) and there is no torque but the rolling resistance. The elastic loads are
// m_B g on the pair and (m_A + m_B) g on the floor, so C_B = mu_r m_B g, C_A = mu_r (m_A + 2 m_B) g, and with
// I = (2/5) m R^2 (m_A = 8 m_B, I_A = 32 I_B) each decelerates at the constant rate C/I while capped:
// C_B/I_B = 2.5 mu_r g/R^2 = 73.6 rad/s^2 and C_A/I_A = 0.78125 mu_r g/R^2 = 23.0 rad/s^2, stopping after
// N = I |w0| / (C dt) steps, N_B = 1608.7 and N_A = 2571.6. Expected, on the System and the reference step:
//  - the spin after k steps is w0 -+ k dt C/I. Each evaluation's torque acts for dt in total (two half kicks);
//    the only offset is the half step of the first kick (prepare's torques), so |dw - k dt C/I| <= dt C/I;
//    the loads hold to ~1e-10 relative (the start is the static balance; rounding excites the springs).
//  - each stops at step ceil(N) or one later (the half-step offset), within +-2 steps, and stays at rest:
//    |w| < 1e-9 |w0| (what remains is round-off of I w / dt, ~1e-16 |w0|).
// Using the other sphere's inertia in the stop (I_A for B: the stopping torque C_B is taken whole past
// w = 0, so B chatters at ~C_B dt / I_B = 1.2e-3 rad/s; I_B for A: only 1/32 of A's spin goes per step,
// A stops ~hundreds of steps late) fails both checks. The pair is the only contact that loads B.
TEST(RollingLimiter, UnequalSpheresStopEachWithItsOwnInertia) {
  SystemSettings s = rolling_settings(0.0);
  const double ra = 2 * kRadius, rb = kRadius;
  const double ma = sphere_mass(ra), mb = sphere_mass(rb);
  const double g = kGravity;
  System sys(s);
  const PairCoefficients pw = mix(s.particle_material, s.wall_material, s.wall_material);
  const PairCoefficients pp = mix(s.particle_material, s.particle_material, s.particle_material);
  const double floor_overlap = static_overlap(pw, ra, (ma + mb) * g);
  const double pair_overlap = static_overlap(pp, ra * rb / (ra + rb), mb * g);
  const double za = ra - floor_overlap, zb = za + ra + rb - pair_overlap;
  const double wa0 = -1.0, wb0 = 2.0;
  sys.add_particle(Vec3(0, 0, za), Vec3::Zero(), Vec3(0, 0, wa0), ra, test::kDensity);
  sys.add_particle(Vec3(0, 0, zb), Vec3::Zero(), Vec3(0, 0, wb0), rb, test::kDensity);
  sys.prepare();
  const double mu_r = s.particle_material.rolling_friction_m, dt = s.dt_s;
  const double ia = 0.4 * ma * ra * ra, ib = 0.4 * mb * rb * rb;
  const double rate_a = mu_r * (ma + 2 * mb) * g / ia, rate_b = mu_r * mb * g / ib;
  ASSERT_NEAR(ia / ib, 32.0, 1e-12);
  const double stop_a = std::abs(wa0) / (rate_a * dt), stop_b = std::abs(wb0) / (rate_b * dt);
  const int steps = static_cast<int>(stop_a) + 400;

  // The spins of A and B (found by radius: the System may reorder particles) after each step.
  auto spins = [&](const Particles& p) {
    const int a = p.radius[0] > p.radius[1] ? 0 : 1;
    return std::make_pair(p.angular_velocity[a].z(), p.angular_velocity[1 - a].z());
  };
  auto check = [&](auto&& step, auto&& particles, const char* path) {
    int stopped_a = -1, stopped_b = -1;
    double rest_a = 0, rest_b = 0;
    for (int k = 1; k <= steps; ++k) {
      step();
      const auto [wa, wb] = spins(particles());
      if (k == 1000) {  // both still capped: the constant decelerations C/I
        EXPECT_NEAR(wa - wa0, k * dt * rate_a, dt * rate_a) << path;
        EXPECT_NEAR(wb0 - wb, k * dt * rate_b, dt * rate_b) << path;
      }
      if (stopped_a < 0 && std::abs(wa) < 1e-9 * std::abs(wa0)) stopped_a = k;
      if (stopped_b < 0 && std::abs(wb) < 1e-9 * std::abs(wb0)) stopped_b = k;
      if (stopped_a > 0) rest_a = std::max(rest_a, std::abs(wa));
      if (stopped_b > 0) rest_b = std::max(rest_b, std::abs(wb));
    }
    EXPECT_NEAR(stopped_b, std::ceil(stop_b), 2) << path << ": B (radius R) stops late or never";
    EXPECT_NEAR(stopped_a, std::ceil(stop_a), 2) << path << ": A (radius 2R) stops late or never";
    EXPECT_LT(rest_a, 1e-9 * std::abs(wa0)) << path;
    EXPECT_LT(rest_b, 1e-9 * std::abs(wb0)) << path;
  };
  ReferenceState reference = reference_state_of(sys);
  check([&] { sys.step(); }, [&]() -> const Particles& { return sys.particles(); }, "System");
  check([&] { reference_step(reference, s); }, [&]() -> const Particles& { return reference.particles; },
        "reference step");
}

}  // namespace
}  // namespace dem
