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

}  // namespace
}  // namespace dem
