// Settling of a batch (dem::settle, protocol/settling.hpp), in process, on the base cylinder:
//   * a sphere dropped onto the floor meets the criterion (feeding.settle) after at least min_time and well
//     before max_time, and is then at rest on the floor: its floor force is its weight;
//   * spheres still in free fall cannot meet it: settle stops at max_time and says so;
//   * nor can a sphere at the top of a bounce (floor force steadily 0): floor and wall must carry half the
//     weight, whatever the batch's own support (each of the two support conditions refuses alone);
//   * a floor force whose range over the window is exactly force_tolerance of its mean is steady ("at most");
//   * the run loop's hook runs after every check interval, and an exception from it (how a SIGTERM stops a
//     run) stops the settling at once, with no further steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "observe/batch_record.hpp"
#include "observe/measure.hpp"
#include "protocol/feeding_observer.hpp"
#include "protocol/insertion.hpp"
#include "protocol/settling.hpp"
#include "protocol_support.hpp"

namespace {

dem::Scene base_cylinder(const std::vector<std::string>& overrides) {
  return dem::load_scene(protocol_test::kSource + "/study/scenes/cylinder.yaml", overrides);
}

// Steps per check interval, as settle() takes them.
std::uint64_t steps_per_check(const dem::Scene& scene) {
  return static_cast<std::uint64_t>(std::llround(scene.feeding.settle.check_interval_s / scene.system.dt_s));
}

TEST(Settling, ADroppedSphereSettlesOnTheFloorUnderItsWeight) {
  const dem::Scene scene = base_cylinder({"feeding.settle.min_time=0.05", "feeding.settle.max_time=2.0"});
  dem::System system = dem::make_system(scene);
  system.prepare();
  const dem::Rng rng = dem::make_rng(3);
  dem::insert_batch(system, scene, rng.get(), 1);
  int intervals = 0;
  const dem::SettleResult r = dem::settle(system, scene, [&] { ++intervals; });
  ASSERT_TRUE(r.settled) << "not settled after " << r.time_s << " s";
  EXPECT_GE(r.time_s, scene.feeding.settle.min_time_s);
  EXPECT_LT(r.time_s, scene.feeding.settle.max_time_s);
  EXPECT_EQ(system.step_count(), static_cast<std::uint64_t>(intervals) * steps_per_check(scene));
  // At rest the floor carries the sphere's weight. The criterion lets the floor force vary by at most
  // force_tolerance (1e-3) of its mean over the window while the kinetic energy is below 1e-4 m g d, so a
  // settled sphere is within that tolerance of m g (this one is within 1.3e-6); a sphere in flight (force 0)
  // or still bouncing is not.
  const double weight = system.particles().mass[0] * scene.system.gravity_m_s2.norm();
  EXPECT_NEAR(dem::boundary_forces(system).floor_force_z_N, weight, scene.feeding.settle.force_tolerance * weight);
}

// The batch record's bottom stress (record_batch, docs/run-file.md /batches): the floor's force over the
// container's cross-section, pi D^2 / 4 for the cylinder (not the square D^2 around it, 4/pi larger, which would
// read 0.785 of the stress and still pass the Janssen tests' bounds). A sphere at rest on the floor, away from
// the wall, puts its weight on the floor: force m g and stress m g / (pi D^2 / 4), each to the criterion's force
// tolerance (as above); the wall carries nothing.
TEST(Settling, TheRecordedBottomStressIsTheFloorForceOverTheCylindersCrossSection) {
  const dem::Scene scene = base_cylinder({"feeding.settle.min_time=0.05", "feeding.settle.max_time=2.0"});
  ASSERT_TRUE(scene.system.container.cylinder());
  dem::System system = dem::make_system(scene);
  system.prepare();
  const dem::Rng rng = dem::make_rng(3);
  dem::insert_batch(system, scene, rng.get(), 1);
  ASSERT_TRUE(dem::settle(system, scene, [] {}).settled);
  const dem::BatchRecord r = dem::record_batch(system, scene, true, 0.0);
  const double weight = system.particles().mass[0] * scene.system.gravity_m_s2.norm();
  const double diameter = 2 * scene.system.container.cylinder_radius_m;
  const double area = M_PI * diameter * diameter / 4;
  const double tol = scene.feeding.settle.force_tolerance;
  EXPECT_NEAR(r.bottom_force_z_N, weight, tol * weight);
  EXPECT_NEAR(r.bottom_stress_Pa, weight / area, tol * weight / area);
  EXPECT_EQ(r.wall_force_z_N, 0.0);
}

// The bottom stress is the floor's force alone: the wall's vertical force is not the floor's (a mutant that
// recorded (floor + wall) / area was seen only by the Janssen tests' poured silo). A sphere rolls down the
// cylinder wall, pressed against it by a tilted gravity (50 m/s^2 towards the wall, 9.81 down), far above the
// floor: rolling without slip on a wall (rolling model none, mu_w = 0.5: mu_w N = 25 m > (2/7) m g) it is held by
// the friction f = (2/7) m g (a = g - f/m and f R = (2/5) m R^2 a/R give a = (5/7) g), which the record's wall
// force is, while the floor carries nothing: bottom force and stress exactly 0. The 2 % tolerance covers the
// tangential spring's start-up oscillation, damped by gamma_t = 0.5 over the 0.03 s.
TEST(Settling, TheRecordedBottomStressLeavesOutTheWallsForce) {
  const dem::Scene scene =
      base_cylinder({"gravity=[50, 0, -9.81]", "walls.material.sliding_friction=0.5", "contact.rolling.model=none",
                     "particles.material.rolling_friction=0", "walls.material.rolling_friction=0",
                     "contact.tangential.damping_ratio=0.5"});
  dem::System system = dem::make_system(scene);
  const double radius = 0.5 * scene.particle_diameter_m;
  const double touching = scene.system.container.cylinder_radius_m - radius;
  system.add_particle(dem::Vec3(touching, 0, 0.05), dem::Vec3::Zero(), dem::Vec3::Zero(), radius,
                      scene.particle_density_kg_m3);
  system.prepare();
  system.advance(static_cast<std::uint64_t>(std::llround(0.03 / scene.system.dt_s)));
  ASSERT_GT(system.particles().position[0].z(), 0.04);  // still far above the floor
  const dem::BatchRecord r = dem::record_batch(system, scene, false, 0.0);
  const double weight = system.particles().mass[0] * 9.81;
  EXPECT_NEAR(r.wall_force_z_N, 2.0 / 7.0 * weight, 0.02 * 2.0 / 7.0 * weight);
  EXPECT_EQ(r.bottom_force_z_N, 0.0);
  EXPECT_EQ(r.bottom_stress_Pa, 0.0);
}

// The batch's support counts the contact forces on the batch's own particles only (settle's batch_begin), not
// the packing's (a mutant summing over every particle was killed only by
// Extremes.BatchesOfOneSphereSettleOnThePacking). A sphere resting on the floor at its static Hertz overlap
// (delta = (m g / k_H)^(2/3), k_H = (4/3) E* sqrt(R), 1/E* = 2 (1 - nu^2)/E for like materials) and a batch of one
// sphere 5 cm above it, in free fall for the 0.01 s of settling (0.5 mm): at every check the batch's support is
// 0 (its force is its weight alone), its weight m g, and the packing's support the resting sphere's weight (to
// the criterion's force tolerance, the sphere starting at rest at its overlap). Never settled: the batch is
// not carried.
TEST(Settling, TheBatchsSupportIsTheForceOnItsOwnParticles) {
  const dem::Scene scene = base_cylinder({"feeding.settle.min_time=0", "feeding.settle.max_time=0.01"});
  dem::System system = dem::make_system(scene);
  const double radius = 0.5 * scene.particle_diameter_m, rho = scene.particle_density_kg_m3;
  const dem::Material& mat = scene.system.particle_material;
  const double e_star = mat.youngs_modulus_Pa / (2 * (1 - mat.poisson_ratio * mat.poisson_ratio));
  const double mass = rho * 4.0 / 3.0 * M_PI * radius * radius * radius, weight = mass * 9.81;
  const double overlap = std::pow(weight / (4.0 / 3.0 * e_star * std::sqrt(radius)), 2.0 / 3.0);
  system.add_particle(dem::Vec3(0, 0, radius - overlap), dem::Vec3::Zero(), dem::Vec3::Zero(), radius, rho);
  system.add_particle(dem::Vec3(0.01, 0, 0.05), dem::Vec3::Zero(), dem::Vec3::Zero(), radius, rho);
  system.prepare();
  struct Checks : dem::FeedingObserver {
    std::vector<dem::SettleCheck> seen;
    void settle_check(const dem::SettleCheck& c) override { seen.push_back(c); }
  } observer;
  EXPECT_FALSE(dem::settle(system, scene, [] {}, &observer, 1).settled);
  ASSERT_GE(observer.seen.size(), 4u);
  for (const dem::SettleCheck& c : observer.seen) {
    SCOPED_TRACE("check at " + std::to_string(c.elapsed_s) + " s");
    EXPECT_NEAR(c.batch_supported_N, 0.0, 1e-12 * weight);
    EXPECT_NEAR(c.batch_weight_N, weight, 1e-12 * weight);
    EXPECT_NEAR(c.weight_N, 2 * weight, 1e-12 * weight);
    EXPECT_NEAR(c.supported_force_N, weight, scene.feeding.settle.force_tolerance * weight);
    EXPECT_FALSE(c.accepted);
  }
}

// One sphere fed into the D = 0.016 cylinder (dem run's first batch: seed 1, one particle) bounces on the
// floor. At the top of a bounce it has almost no kinetic energy and its floor force has been 0, which the
// steadiness test took as steady (0 <= tol * 0): it was recorded as settled at t = 0.052 s in the air. The
// floor must carry at least half its weight (SettleCriterion::kSupportedWeightFraction): settled, it is on
// the floor under its weight, to the criterion's force tolerance, at every seed.
TEST(Settling, ASphereAtTheTopOfABounceIsNotSettled) {
  const dem::Scene scene = base_cylinder({"container.diameter=0.016"});
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    dem::System system = dem::make_system(scene);
    system.prepare();
    const dem::Rng rng = dem::make_rng(seed);
    dem::insert_batch(system, scene, rng.get(), 1);
    const dem::SettleResult r = dem::settle(system, scene, [] {});
    ASSERT_TRUE(r.settled) << "not settled after " << r.time_s << " s";
    const double weight = system.particles().mass[0] * scene.system.gravity_m_s2.norm();
    EXPECT_NEAR(dem::boundary_forces(system).floor_force_z_N, weight, scene.feeding.settle.force_tolerance * weight);
  }
}

// The criterion itself: a steady floor force of 0 with no kinetic energy is not rest while the particles
// weigh something; floor and wall together carrying the weight is, and half of it is the bound.
TEST(Settling, TheCriterionNeedsFloorAndWallToCarryHalfTheWeight) {
  dem::SettleSettings s;
  s.min_time_s = 0;
  s.window_s = 0.01;
  const double dt = 1e-5, weight = 2.0;
  auto after_window = [&](double floor_N, double supported_N) {
    dem::SettleCriterion criterion(s, dt);
    bool accepted = false;
    for (int k = 0; k <= 10; ++k)
      accepted = criterion.accepts(0.002 * k, 0.002 * k, 0.0, floor_N, supported_N, weight, supported_N, weight);
    return accepted;
  };
  EXPECT_FALSE(after_window(0.0, 0.0));                 // in the air
  EXPECT_TRUE(after_window(2.0, 2.0));                  // on the floor
  EXPECT_TRUE(after_window(0.5, 2.0));                  // mostly on the wall (Janssen)
  EXPECT_TRUE(after_window(1.0, 1.0));                  // half: the bound itself
  EXPECT_FALSE(after_window(0.999, 0.999));
  // The batch's own contacts must carry half of its weight too: a batch of one sphere (weight 0.2) in the
  // air above a resting packing of nine, whose floor carries 1.8 of 2.0 (more than half), is not at rest.
  auto batch_after_window = [&](double batch_supported_N) {
    dem::SettleCriterion criterion(s, dt);
    bool accepted = false;
    for (int k = 0; k <= 10; ++k)
      accepted = criterion.accepts(0.002 * k, 0.002 * k, 0.0, 1.8, 1.8, weight, batch_supported_N, 0.2);
    return accepted;
  };
  EXPECT_FALSE(batch_after_window(0.0));   // in the air
  EXPECT_TRUE(batch_after_window(0.2));    // resting on the packing
  EXPECT_TRUE(batch_after_window(0.1));    // half: the bound
  EXPECT_FALSE(batch_after_window(0.0999));
}

// settle() counts the wall's vertical force as support, as a Janssen pile hangs on its wall: one sphere pressed
// against the cylinder by a horizontal gravity of 40 m/s^2 (mu_w g_x = 12 > g_z = 9.81 m/s^2, and a wall rolling
// friction of r holds its spin: mu_r g_x = 0.04 m/s^2 x m > r g_z = 0.0098, per unit mass and metre) and 10 mm
// above the floor comes to rest with the floor carrying nothing and the wall its weight, and is settled. With the
// floor's force alone as support it would fall to the time limit unsettled.
TEST(Settling, ASphereHeldByTheWallsFrictionIsSettled) {
  const dem::Scene scene = base_cylinder({"gravity=[40, 0, -9.81]", "walls.material.rolling_friction=1.0e-3",
                                          "feeding.settle.min_time=0.05", "feeding.settle.max_time=1.0"});
  dem::System system = dem::make_system(scene);
  system.prepare();
  const double r = 0.5 * scene.particle_diameter_m, R = scene.system.container.cylinder_radius_m;
  system.add_particle(dem::Vec3(R - r, 0, 0.01), dem::Vec3::Zero(), dem::Vec3::Zero(), r,
                      scene.particle_density_kg_m3);
  system.prepare();
  const dem::SettleResult result = dem::settle(system, scene, [] {});
  ASSERT_TRUE(result.settled) << "not settled after " << result.time_s << " s";
  const dem::BoundaryForces b = dem::boundary_forces(system);
  const double weight = system.particles().mass[0] * 9.81;
  EXPECT_EQ(b.floor_force_z_N, 0.0);
  // At one instant: the tangential spring is undamped (damping_ratio 0) and still rings, 1.1 % at the check
  // measured; the criterion bounds the floor force's range, not the wall's.
  EXPECT_NEAR(b.wall_force_z_N, weight, 0.05 * weight) << "the wall carries the weight";
  EXPECT_GT(system.particles().position[0].z(), 0.009) << "the sphere slid down the wall";
}

// The two support conditions are independent, and each alone refuses: the test above moves the packing's and
// the batch's support together where the packing's fails (batch = packing), so a criterion without the
// packing's condition passed it (the batch's condition refused those cases by itself; found by the mutation
// audit, docs/physics.md §13). Here the batch's own contacts carry all of its weight (0.2 of the packing's 2.0)
// while floor and wall carry a quarter of the packing's weight: the external forces on the packing then leave
// 3/4 of its weight unbalanced, so its centre of mass accelerates downwards at 3/4 g, which is not rest (at the
// turn of a bounce its kinetic energy may still be below the bound, as fed here). With half carried, it is
// accepted: the bound itself.
TEST(Settling, TheFloorAndWallMustCarryHalfTheWeightWhateverTheBatchsSupport) {
  dem::SettleSettings s;
  s.min_time_s = 0;
  s.window_s = 0.01;
  const double dt = 1e-5, weight = 2.0, batch_weight = 0.2;
  auto after_window = [&](double supported_N) {
    dem::SettleCriterion criterion(s, dt);
    bool accepted = false;
    for (int k = 0; k <= 10; ++k)
      accepted = criterion.accepts(0.002 * k, 0.002 * k, 0.0, supported_N, supported_N, weight, batch_weight,
                                   batch_weight);
    return accepted;
  };
  EXPECT_FALSE(after_window(0.25 * weight));  // the batch supported, the packing not
  EXPECT_TRUE(after_window(0.5 * weight));    // half: the bound
}

// "The floor force has varied by at most force_tolerance of its mean" (protocol/settling.hpp): a range of
// exactly force_tolerance x mean is steady, the bound included (as min_time's, ACheckExactlyAtMinTimeMayAccept).
// Exact in binary: tolerance 1/2, floor forces alternating 3 N and 5 N, so that the window's six samples (the
// checks at 10..20 ms) have mean 4 N and range 2 N = 1/2 x 4 N to the last bit. A criterion testing range <
// tolerance x mean refused it (found by the mutation audit, docs/physics.md §13); 5 N + 1e-9 N is past the
// bound and refused.
TEST(Settling, AFloorForceRangeOfExactlyTheToleranceIsSteady) {
  dem::SettleSettings s;
  s.min_time_s = 0;
  s.window_s = 0.01;
  s.force_tolerance = 0.5;
  const double dt = 1e-5, weight = 4.0;
  auto accepted_with_high = [&](double high_N) {
    dem::SettleCriterion criterion(s, dt);
    bool accepted = false;
    for (int k = 0; k <= 10; ++k) {
      const double floor_N = k % 2 == 0 ? high_N : 3.0;
      accepted = criterion.accepts(0.002 * k, 0.002 * k, 0.0, floor_N, weight, weight, weight, weight);
    }
    return accepted;
  };
  EXPECT_TRUE(accepted_with_high(5.0));
  EXPECT_FALSE(accepted_with_high(5.0 + 1e-9));
}

// The criterion's two other conditions, each alone (the tests above feed no kinetic energy and a constant floor
// force, so dropping either condition went unseen): a packing whose floor force is steady and carries the weight
// but which still moves (a mean kinetic energy above kinetic_energy_per_mgd, e.g. spheres rolling or spinning on
// the floor) is not at rest; nor is one at rest by the energy whose floor force swings by more than
// force_tolerance of its mean over the window. The bounds are the scene's defaults (1e-4 m g d, 1e-3).
TEST(Settling, TheCriterionNeedsLittleKineticEnergyAndASteadyFloorForce) {
  dem::SettleSettings s;
  s.min_time_s = 0;
  s.window_s = 0.01;
  const double dt = 1e-5, weight = 2.0;
  ASSERT_GT(s.kinetic_energy_per_mgd, 0.0);
  ASSERT_GT(s.force_tolerance, 0.0);
  // Checks every 2 ms over 20 ms (twice the window); the floor force at check k is floor(k).
  auto accepted_after = [&](double energy, const std::function<double(int)>& floor) {
    dem::SettleCriterion criterion(s, dt);
    bool accepted = false;
    for (int k = 0; k <= 10; ++k)
      accepted = criterion.accepts(0.002 * k, 0.002 * k, energy, floor(k), weight, weight, weight, weight);
    return accepted;
  };
  const auto constant = [&](int) { return weight; };
  EXPECT_TRUE(accepted_after(0.5 * s.kinetic_energy_per_mgd, constant));
  EXPECT_FALSE(accepted_after(2.0 * s.kinetic_energy_per_mgd, constant));  // still moving
  EXPECT_FALSE(accepted_after(s.kinetic_energy_per_mgd, constant));        // the bound is strict (below)
  // Floor forces alternating weight (1 +- a): the range 2a against tolerance x mean (the mean is the weight to
  // 1e-4 here, as the window holds 6 samples of alternating sign).
  auto swinging = [&](double a) { return [=](int k) { return weight * (1 + (k % 2 == 0 ? a : -a)); }; };
  EXPECT_TRUE(accepted_after(0.0, swinging(0.25 * s.force_tolerance)));
  EXPECT_FALSE(accepted_after(0.0, swinging(s.force_tolerance)));  // range 2 x tolerance: not steady
}

// The kinetic energy the criterion reads (kinetic_energy_per_mgd): the mean over the particles of
// (1/2) m v^2 + (1/2) I w^2 in units of m g d, m the mass of a sphere of the nominal diameter d. A sphere
// spinning in place (on a floor: torsion, or rolling against a wall) is not at rest: with I = m d^2 / 10 its
// share is (1/2)(d^2/10) w^2 / (g d) = d w^2 / (20 g). Two spheres of diameter d, one spinning at w with no
// translation and one moving at v with no spin: (d w^2 / (20 g) + v^2 / (2 g d)) / 2. Exact arithmetic up to
// round-off: 1e-12.
TEST(Settling, TheKineticEnergyPerMgdCountsTheSpin) {
  const dem::Scene scene = base_cylinder({});
  const double d = scene.particle_diameter_m, g = scene.system.gravity_m_s2.norm();
  dem::System system = dem::make_system(scene);
  const double w = 30.0, v = 0.05;
  system.add_particle(dem::Vec3(0, 0, 0.01), dem::Vec3::Zero(), dem::Vec3(0, 0, w), 0.5 * d, scene.particle_density_kg_m3);
  system.add_particle(dem::Vec3(0, 0, 0.02), dem::Vec3(v, 0, 0), dem::Vec3::Zero(), 0.5 * d, scene.particle_density_kg_m3);
  const double expected = 0.5 * (d * w * w / (20 * g) + v * v / (2 * g * d));
  EXPECT_NEAR(dem::kinetic_energy_per_mgd(system, scene) / expected, 1.0, 1e-12);
}

// "At least feeding.settle.min_time after the start" (protocol/settling.hpp, docs/scene.md): a check that lands
// exactly on min_time may accept, as earliest_acceptance_s (the bound dem check reports) assumes. Binary
// fractions make the times exact: dt = 2^-10 s, checks every 32 steps (1/32 s), window 1/16 s, min_time 1/4 s,
// so the 8th check is at elapsed = min_time to the last bit; ideal checks (no kinetic energy, a constant floor
// force carrying the weight) must be refused at the 7th and accepted at the 8th.
TEST(Settling, ACheckExactlyAtMinTimeMayAccept) {
  dem::SettleSettings s;
  s.min_time_s = 0.25;
  s.window_s = 0.0625;
  s.check_interval_s = 0.03125;
  const double dt = 1.0 / 1024, t0 = 2.0, weight = 1.0;
  ASSERT_EQ(s.steps_per_check(dt), 32u);
  EXPECT_EQ(s.earliest_acceptance_s(dt), s.min_time_s);
  dem::SettleCriterion criterion(s, dt);
  for (int k = 1; k <= 8; ++k) {
    const double elapsed = k * s.check_interval_s;
    EXPECT_EQ(criterion.accepts(t0 + elapsed, elapsed, 0.0, weight, weight, weight, weight, weight), k == 8)
        << "check " << k << " at " << elapsed << " s";
  }
}

TEST(Settling, FallingSpheresReachTheTimeLimitUnsettled) {
  // Inserted from rest 20 mm above the floor, the batch needs sqrt(2 h / g) = 0.064 s to land: after 0.02 s
  // it is still falling.
  const dem::Scene scene =
      base_cylinder({"feeding.insertion_gap=0.02", "feeding.settle.min_time=0.0", "feeding.settle.max_time=0.02"});
  dem::System system = dem::make_system(scene);
  system.prepare();
  const dem::Rng rng = dem::make_rng(3);
  dem::insert_batch(system, scene, rng.get(), 50);
  int intervals = 0;
  const dem::SettleResult r = dem::settle(system, scene, [&] { ++intervals; });
  EXPECT_FALSE(r.settled);
  // It stops at the first check at or after max_time.
  const double interval_s = static_cast<double>(steps_per_check(scene)) * scene.system.dt_s;
  EXPECT_GE(r.time_s, scene.feeding.settle.max_time_s);
  EXPECT_LT(r.time_s, scene.feeding.settle.max_time_s + interval_s);
  EXPECT_EQ(system.step_count(), static_cast<std::uint64_t>(intervals) * steps_per_check(scene));
  EXPECT_EQ(dem::boundary_forces(system).floor_force_z_N, 0.0) << "the batch touched the floor: not a falling batch";
}

TEST(Settling, AnExceptionFromTheHookStopsItAtOnce) {
  const dem::Scene scene = base_cylinder({});
  dem::System system = dem::make_system(scene);
  system.prepare();
  const dem::Rng rng = dem::make_rng(3);
  dem::insert_batch(system, scene, rng.get(), 50);
  struct Stop {};
  int intervals = 0;
  EXPECT_THROW(dem::settle(system, scene,
                           [&] {
                             if (++intervals == 3) throw Stop{};
                           }),
               Stop);
  EXPECT_EQ(intervals, 3);
  EXPECT_EQ(system.step_count(), 3 * steps_per_check(scene));
}

}  // namespace

// A window that the checks cannot span before max_time: the criterion can never hold, and dem check and dem run
// warn (scene_warnings) that every batch will run to max_time. The warning against the criterion itself: a
// replay of ideal checks (no kinetic energy, a constant floor force carrying the whole weight) with settle()'s
// stopping rule (the first check at or after max_time is the last) accepts at none of them exactly when the
// scene is warned about, and otherwise first at earliest_acceptance_s. Settings around the bounds (the
// default check interval is 118 steps = 1.99e-3 s, so a window of 0.02 s is spanned at the 12th check,
// 0.0239 s) and a window shorter than one interval; t0 = 1.234 s as after earlier batches.
TEST(Settling, AWindowLongerThanMaxTimeIsWarnedAndNeverAccepted) {
  struct Case {
    std::vector<std::string> settle;
    bool warned;
  };
  const std::vector<Case> cases = {
      {{}, false},
      {{"max_time=0.02", "min_time=0"}, true},
      {{"max_time=0.0219", "min_time=0"}, true},   // its last check is the 11th, 0.0219 s
      {{"max_time=0.022", "min_time=0"}, false},   // its last check is the 12th
      {{"max_time=0.5", "window=0.6"}, true},
      {{"max_time=0.002", "min_time=0", "check_interval=0.001", "window=0.001"}, false},  // tests/test_extremes.cpp
      // check_interval 0.001 s is 59 steps, 9.97e-4 s: the last check is the 3rd (2.99e-3 s), which spans 2 intervals
      {{"max_time=0.002", "min_time=0", "check_interval=0.001", "window=0.0015"}, false},
      {{"max_time=0.002", "min_time=0", "check_interval=0.001", "window=0.0025"}, true},
      {{"max_time=0.01", "min_time=0", "window=1e-4"}, false},
  };
  for (const Case& c : cases) {
    std::vector<std::string> overrides;
    std::string label;
    for (const std::string& s : c.settle) {
      overrides.push_back("feeding.settle." + s);
      label += s + " ";
    }
    SCOPED_TRACE(label);
    const dem::Scene scene = base_cylinder(overrides);
    bool warned = false;
    for (const std::string& w : dem::scene_warnings(scene)) warned = warned || w.find("no batch can meet") != std::string::npos;
    EXPECT_EQ(warned, c.warned);
    const dem::SettleSettings& st = scene.feeding.settle;
    const double dt = scene.system.dt_s;
    const double interval = static_cast<double>(st.steps_per_check(dt)) * dt;
    dem::SettleCriterion criterion(st, dt);
    const double t0 = 1.234, weight = 1.0;
    std::optional<double> accepted;
    for (int k = 1;; ++k) {
      const double t = t0 + k * interval, elapsed = t - t0;
      if (criterion.accepts(t, elapsed, 0.0, weight, weight, weight, weight, weight)) {
        accepted = elapsed;
        break;
      }
      if (elapsed >= st.max_time_s) break;
    }
    EXPECT_EQ(accepted.has_value(), !c.warned);
    if (accepted) {
      EXPECT_NEAR(*accepted, st.earliest_acceptance_s(dt), 0.5 * dt);
    }
  }
}
