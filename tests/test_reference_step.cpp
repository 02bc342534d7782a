// The fast path (step/forces.cpp: sweep blocks, contact batches in SIMD lanes, fused kicks and drifts) against the
// plain reference step (src/dem/step/reference_step.cpp: brute-force pairs, the scalar law, velocity Verlet, the
// walls), on random packings with walls and with periodic sides, sliding and rolling, for Table 1's law and
// for the LIGGGHTS-compatible one (docs/physics.md §12).
//   One sweep block: the two do the same operations in the same order, so they must agree bitwise over a
//     whole run (hundreds of steps, neighbour rebuilds included).
//   Several blocks: the fast path sums a particle's contacts in another order (its block's, then the
//     reverse pairs from earlier blocks), so one step from the same state agrees to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem_test_support.hpp"
#include "step/parallel.hpp"
#include "step/reference_step.hpp"

namespace dem {
namespace {

using test::kRadius;

// Table1HalfOverlapArm: Table 1's law with contact.tangential.lever_arm = radius_minus_half_overlap.
enum class Law { Table1, Liggghts, Table1HalfOverlapArm };
enum class Sides { Cylinder, Periodic };

// The contact law of the settings: Table 1's (the defaults) or the LIGGGHTS-compatible one.
void set_law(SystemSettings& s, Law law) {
  if (law == Law::Table1HalfOverlapArm) s.contact.lever_arm = kLeverArmHalfOverlap;
  if (law != Law::Liggghts) return;
  s.contact.normal = "restitution";
  s.contact.restitution = 0.6;
  s.contact.tangential = "linear_spring";
  s.contact.tangential_damping_ratio = 0.2;
  s.contact.rolling = "relative_omega";
}

// A random packing: spheres on a cubic lattice of spacing a = d - 2 um (so neighbours overlap by ~2 um and
// press each other apart, a few mm/s), jittered by up to 0.5 um, the first layer 1 um into the floor, with
// random velocities up to 1 cm/s and spins up to 10 rad/s (omega R ~ 1 cm/s: sliding and rolling contacts).
// Cylinder: a 3 x 3 lattice in a cylinder that the corner columns touch. Periodic: 4 x 4 columns in a box of
// 4 a, so the outer columns touch across the sides; nobody moves anywhere near a side within the test (the
// fast path wraps positions at a rebuild, which would change the last bits of the separations).
System random_packing(Law law, Sides sides, int layers, unsigned seed) {
  SystemSettings s;
  s.container.floor = true;
  const double a = 2 * kRadius - 2e-6;
  const int columns = sides == Sides::Cylinder ? 3 : 4;
  if (sides == Sides::Cylinder) {
    s.container.side = SideWall::Cylinder;
    s.container.cylinder_radius_m = std::sqrt(2.0) * a + kRadius - 1e-6;
  } else {
    s.container.side = SideWall::Periodic;
    s.container.set_period(Vec3(columns * a, columns * a, 0));
  }
  set_law(s, law);
  s.particle_material.rolling_friction_m = 1e-5;  // larger than Table 1's 3 um: more rolling contacts at the bound
  s.wall_material = s.particle_material;
  System sys(s);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double centre = 0.5 * (columns - 1);
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < columns; ++y)
      for (int x = 0; x < columns; ++x) {
        const Vec3 jitter(unit(rng), unit(rng), unit(rng));
        const Vec3 position = Vec3((x - centre) * a, (y - centre) * a, kRadius - 1e-6 + z * a) + 0.5e-6 * jitter;
        const Vec3 velocity = 0.01 * Vec3(unit(rng), unit(rng), unit(rng));
        const Vec3 spin = 10.0 * Vec3(unit(rng), unit(rng), unit(rng));
        sys.add_particle(position, velocity, spin, kRadius, test::kDensity);
      }
  sys.prepare();
  return sys;
}

// Counts what the run went through, so that the comparison is known to cover it: pair contacts, sliding
// contacts (pairs and walls) and spinning particles, summed over the steps they are counted at.
struct Coverage {
  long contacts = 0, sliding = 0, wall_contacts = 0, spinning = 0;
  void count(const System& sys) {
    const PairForces& pf = sys.pair_forces();
    for (std::size_t k = 0; k < pf.in_contact.size(); ++k) {
      contacts += pf.in_contact[k];
      sliding += pf.in_contact[k] && pf.sliding[k];
    }
    const WallContacts& wc = sys.wall_contacts();
    for (int w = 0; w < WallContacts::Count; ++w)
      for (std::size_t i = 0; i < wc.overlap_m[w].size(); ++i) {
        wall_contacts += wc.overlap_m[w][i] > 0;
        sliding += wc.overlap_m[w][i] > 0 && wc.sliding[w][i];
      }
    for (const Vec3& w : sys.particles().angular_velocity) spinning += w.norm() > 1e-3;
  }
  void expect_sliding_and_rolling() const {
    EXPECT_GT(contacts, 10);
    EXPECT_GT(wall_contacts, 0);
    EXPECT_GT(sliding, 0);
    EXPECT_GT(spinning, 0);
  }
};

void expect_same_bits(const Particles& fast, const Particles& reference) {
  ASSERT_EQ(fast.size(), reference.size());
  for (std::size_t i = 0; i < fast.size(); ++i) {
    SCOPED_TRACE("particle " + std::to_string(i));
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(fast.position[i][a], reference.position[i][a]);
      EXPECT_EQ(fast.velocity[i][a], reference.velocity[i][a]);
      EXPECT_EQ(fast.angular_velocity[i][a], reference.angular_velocity[i][a]);
    }
  }
}

// One block (27 or 48 particles: sweep_block_for(n) >= 256), 300 steps: bitwise, neighbour rebuilds included.
void expect_bitwise_run(Law law, Sides sides) {
  System fast = random_packing(law, sides, 3, 7);
  ASSERT_EQ(sweep_block_for(fast.particles().size()), sweep_block_for(256));
  ReferenceState reference = reference_state_of(fast);
  Coverage coverage;
  for (int step = 0; step < 300; ++step) {
    fast.step();
    reference_step(reference, fast.settings());
    coverage.count(fast);
  }
  expect_same_bits(fast.particles(), reference.particles);
  coverage.expect_sliding_and_rolling();
}

TEST(ReferenceStep, Table1LawInACylinderIsBitwiseTheFastPath) { expect_bitwise_run(Law::Table1, Sides::Cylinder); }
TEST(ReferenceStep, Table1LawWithPeriodicSidesIsBitwiseTheFastPath) {
  expect_bitwise_run(Law::Table1, Sides::Periodic);
}
// The lever arm R - delta/2 (docs/physics.md §2.4): set by the fast path in the batch's lanes after the
// equal spheres' fill (step/forces.cpp, set_half_overlap_arms), by the reference in its scalar expressions.
// The two agree bitwise, and the arm changes the run (the spins first: the difference is delta/(2R) ~ 1e-3
// of the rotational slip, far above round-off), so neither side ignores it.
TEST(ReferenceStep, HalfOverlapLeverArmInACylinderIsBitwiseTheFastPath) {
  expect_bitwise_run(Law::Table1HalfOverlapArm, Sides::Cylinder);
  System with_radius = random_packing(Law::Table1, Sides::Cylinder, 3, 7);
  System with_half = random_packing(Law::Table1HalfOverlapArm, Sides::Cylinder, 3, 7);
  for (int step = 0; step < 300; ++step) with_radius.step(), with_half.step();
  double spin_change = 0;
  for (std::size_t i = 0; i < with_half.particles().size(); ++i)
    spin_change = std::max(spin_change, (with_half.particles().angular_velocity[i] -
                                         with_radius.particles().angular_velocity[i]).norm());
  EXPECT_GT(spin_change, 1e-9);  // rad/s; round-off of spins of ~10 rad/s is ~1e-14
}
TEST(ReferenceStep, LiggghtsLawInACylinderIsBitwiseTheFastPath) { expect_bitwise_run(Law::Liggghts, Sides::Cylinder); }
TEST(ReferenceStep, LiggghtsLawWithPeriodicSidesIsBitwiseTheFastPath) {
  expect_bitwise_run(Law::Liggghts, Sides::Periodic);
}

// The wall candidates (step/forces.cpp, refresh_list_cache): the sweep tests against the walls only the
// particles that were within 0.55 skins of one at the last neighbour build. A loose gas thrown outwards and
// downwards makes wall contacts begin, over many rebuilds, for particles that started farther than that
// (1.5 to 5 skins from the cylinder, 2.5 from the floor), so a candidate set that missed a particle that can
// reach a wall before the next build (a margin below half the skin) would miss its contact and change the bits.
System wall_gas(Law law, unsigned seed) {
  SystemSettings s;
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 8 * kRadius;
  set_law(s, law);
  System sys(s);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double a = 2.5 * kRadius;
  for (int z = 0; z < 4; ++z)
    for (int y = -2; y <= 2; ++y)
      for (int x = -2; x <= 2; ++x) {
        if (x * x + y * y > 5) continue;  // the corners would start 0.6 skins from the wall
        const Vec3 position(x * a, y * a, kRadius + 5e-4 + z * a);
        const Vec3 outwards = Vec3(x, y, 0).normalized() * (x == 0 && y == 0 ? 0.0 : 0.25);
        const Vec3 velocity = outwards + Vec3(0, 0, -0.1) + 0.1 * Vec3(unit(rng), unit(rng), unit(rng));
        sys.add_particle(position, velocity, 20.0 * Vec3(unit(rng), unit(rng), unit(rng)), kRadius, test::kDensity);
      }
  sys.prepare();
  return sys;
}

// The gap of a sphere at x to the nearest wall of the gas's container, m.
double wall_gap(const System& sys, const Vec3& x) {
  const double floor_gap = x.z() - kRadius;
  const double cylinder_gap = sys.settings().container.cylinder_radius_m - kRadius - std::hypot(x.x(), x.y());
  return std::min(floor_gap, cylinder_gap);
}

// Wall contacts that begin (overlap from 0 to > 0) for a particle that started more than `skins` skins from
// every wall, over a run.
struct WallOnsets {
  std::vector<double> start_gap;
  std::vector<std::uint8_t> touching[WallContacts::Count];
  long far_onsets = 0;
  explicit WallOnsets(const System& sys) {
    for (const Vec3& x : sys.particles().position) start_gap.push_back(wall_gap(sys, x));
    for (auto& t : touching) t.assign(start_gap.size(), 0);
  }
  void count(const System& sys, double skins) {
    const WallContacts& wc = sys.wall_contacts();
    for (int w = 0; w < WallContacts::Count; ++w)
      for (std::size_t i = 0; i < start_gap.size(); ++i) {
        const std::uint8_t now = wc.overlap_m[w][i] > 0;
        far_onsets += now && !touching[w][i] && start_gap[i] > skins * sys.settings().skin_m;
        touching[w][i] = now;
      }
  }
};

void expect_wall_gas_bitwise(Law law) {
  System fast = wall_gas(law, 5);
  ASSERT_EQ(fast.particles().size(), 84u);
  ASSERT_EQ(sweep_block_for(fast.particles().size()), sweep_block_for(256));  // one block: the same sums
  ReferenceState reference = reference_state_of(fast);
  WallOnsets onsets(fast);
  const std::size_t builds = fast.neighbors().builds();
  for (int step = 0; step < 600; ++step) {
    fast.step();
    reference_step(reference, fast.settings());
    onsets.count(fast, 1.5);
  }
  expect_same_bits(fast.particles(), reference.particles);
  // The run is what the comparison is meant to cover: many rebuilds, and walls reached from afar.
  EXPECT_GE(fast.neighbors().builds() - builds, 10u);
  EXPECT_GE(onsets.far_onsets, 10);
}

TEST(WallCandidates, Table1LawGasThrownAtTheWallsIsBitwiseTheReferenceStep) { expect_wall_gas_bitwise(Law::Table1); }
TEST(WallCandidates, LiggghtsLawGasThrownAtTheWallsIsBitwiseTheReferenceStep) {
  expect_wall_gas_bitwise(Law::Liggghts);
}

// In several sweep blocks (of 16 particles) the candidates are kept per block. Forcing the test of every
// particle at every step (mutable_wall_contacts(): the next sweep checks every wall slot, as after a
// checkpoint's restore) must give the same bits as testing the candidates only.
TEST(WallCandidates, TestingEveryParticleGivesTheSameBitsInSweepBlocks) {
  const std::size_t largest = sweep_block_particles();
  set_sweep_block_particles(16);
  System candidates = wall_gas(Law::Table1, 9);
  System everyone = wall_gas(Law::Table1, 9);
  WallOnsets onsets(candidates);
  for (int step = 0; step < 600; ++step) {
    candidates.step();
    everyone.mutable_wall_contacts();
    everyone.step();
    onsets.count(candidates, 1.5);
  }
  set_sweep_block_particles(largest);
  expect_same_bits(candidates.particles(), everyone.particles());
  EXPECT_GE(onsets.far_onsets, 10);
}

// Several sweep blocks (of 16 particles; 4 x 4 x 6 = 96 particles, so some pairs reach an earlier block and
// go to the second pass): from the same state after 100 steps, one more step by each. The positions after
// the drift use the same forces, so they are the same bits; forces and torques differ by the order of the
// sums only: each component sums at most ~15 terms of size <= max|F|, so by at most ~15 * 2^-52 max|F|;
// 1e-12 max|F| leaves room and is still far below a lost or doubled contact (~1e-3 max|F|). The velocities
// follow with dt/(2m) times that.
void expect_round_off_step(Law law) {
  const std::size_t largest = sweep_block_particles();
  set_sweep_block_particles(16);
  System fast = random_packing(law, Sides::Periodic, 6, 11);
  Coverage coverage;
  for (int step = 0; step < 100; ++step) {
    fast.step();
    coverage.count(fast);
  }
  ReferenceState reference = reference_state_of(fast);
  fast.step();
  reference_step(reference, fast.settings());
  set_sweep_block_particles(largest);
  const NeighborList& nl = fast.neighbors();
  std::size_t cross = 0;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) cross += nl.partner[k] / 16 != i / 16;
  ASSERT_GT(cross, 20u);
  const Particles& a = fast.particles();
  const Particles& b = reference.particles;
  double scale_f = 0, scale_t = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    scale_f = std::max(scale_f, a.force[i].norm());
    scale_t = std::max(scale_t, a.torque[i].norm());
  }
  ASSERT_GT(scale_t, 0);
  const double dt = fast.settings().dt_s;
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("particle " + std::to_string(i));
    EXPECT_EQ(a.position[i], b.position[i]);
    EXPECT_LE((a.force[i] - b.force[i]).norm(), 1e-12 * scale_f);
    EXPECT_LE((a.torque[i] - b.torque[i]).norm(), 1e-12 * scale_t);
    EXPECT_LE((a.velocity[i] - b.velocity[i]).norm(), 1e-12 * 0.5 * dt / a.mass[i] * scale_f);
    EXPECT_LE((a.angular_velocity[i] - b.angular_velocity[i]).norm(), 1e-12 * 0.5 * dt / a.inertia[i] * scale_t);
  }
  coverage.expect_sliding_and_rolling();
}

// Where advance() checks the energy (System::EnergyCheckAt): every interval counted from the last check, or
// on the last step of the advance (the settling protocol's), then within it only after four intervals
// without one. The step numbers of the checks follow from the rule; a rule that checked on every step, or
// never, or at multiples of 50 regardless of the last check, fails them.
TEST(EnergyCheck, FallsEveryIntervalOrOnTheLastStepOfAnAdvance) {
  constexpr std::uint64_t n = System::energy_check_interval;
  static_assert(n == 50, "the step numbers below are written for 50");
  System sys = random_packing(Law::Table1, Sides::Cylinder, 2, 3);
  EXPECT_EQ(sys.last_energy_check_step(), 0u);
  sys.advance(118);  // checks at 50 and 100
  EXPECT_EQ(sys.last_energy_check_step(), 100u);
  sys.advance(118, System::EnergyCheckAt::LastStep);  // on its last step only: 236
  EXPECT_EQ(sys.last_energy_check_step(), 236u);
  sys.advance(30);  // 30 steps since: none
  EXPECT_EQ(sys.last_energy_check_step(), 236u);
  sys.advance(30);  // 50 after 236
  EXPECT_EQ(sys.last_energy_check_step(), 286u);
  sys.advance(450, System::EnergyCheckAt::LastStep);  // steps 297-746: 200 apart within it (486, 686), then 746
  EXPECT_EQ(sys.last_energy_check_step(), 746u);
  EXPECT_EQ(sys.step_count(), 746u);
}

// Where the check falls changes where the kick and drift are fused, never the state: two runs that check
// at different steps end bitwise equal.
TEST(EnergyCheck, ItsPlaceDoesNotChangeTheState) {
  System interval = random_packing(Law::Table1, Sides::Cylinder, 3, 11);
  System last_step = random_packing(Law::Table1, Sides::Cylinder, 3, 11);
  for (int k = 0; k < 3; ++k) {
    interval.advance(118);
    last_step.advance(118, System::EnergyCheckAt::LastStep);
  }
  ASSERT_NE(interval.last_energy_check_step(), last_step.last_energy_check_step());  // 350 against 354
  expect_same_bits(interval.particles(), last_step.particles());
  EXPECT_EQ(interval.neighbors().history.values(), last_step.neighbors().history.values());
}

TEST(ReferenceStep, Table1LawInSweepBlocksAgreesToRoundOff) { expect_round_off_step(Law::Table1); }
TEST(ReferenceStep, LiggghtsLawInSweepBlocksAgreesToRoundOff) { expect_round_off_step(Law::Liggghts); }

}  // namespace
}  // namespace dem
