// Contact histories in long-lived contacts (docs/physics.md §2.4, §12): what the single-collision tests
// (test_collisions, test_walls_friction, test_law_state, test_conservation's PairHistory, test_neighbor_list)
// do not cover.
//  * Objectivity of the history's rotation rule: a rigid rotation of a touching pair keeps the
//    Mindlin-Deresiewicz spring's length and turns it with the pair (projection and rescale, §2.4); the
//    LIGGGHTS-style linear spring projects without rescale and shrinks by the known cos^n (§2.8, difference
//    4); a twist about the normal is not followed by either (stated in §2.4). And at the system level, the
//    slip of a rigidly rotating pair: the lever arms R_i (not the contact radius R_i - delta/2) leave a
//    slip delta_n Omega x n, which loads the spring by delta_n per radian of rotation (§2.4); with
//    contact.tangential.lever_arm = radius_minus_half_overlap the slip is 0 and the spring is kept.
//  * A packing stepped with a list rebuilt every step (a skin of 1 nm) and with the default skin: the same
//    trajectory bit for bit, in 4 sweep blocks (the last 100 steps on 2 threads), histories carried over
//    1500 rebuilds.
//  * A pair that separates beyond the skin and touches again, and a sphere that bounces off the floor and
//    lands again, start with fresh springs: the same bits as a System that never saw the first contact.
//  * A sphere sliding along the floor-wall corner on two contacts at once: each spring capped at mu F_cn,
//    and the mechanical energy lost equal to the work of the two friction forces.
// (A checkpoint restart mid-contact is bitwise the uninterrupted run: test_law_state.cpp, Checkpoint.* and
// LawState.BothSlotsSurviveACheckpointRoundTrip; the rolling laws keep no history: law/contact_law.hpp.)
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "dem_test_support.hpp"
#include "step/parallel.hpp"

namespace dem {
namespace {

using test::kRadius;

// ---------------------------------------------------------------- the rotation rule
// A contact of fixed overlap delta_n = 1 um whose normal turns by theta = 1 rad about `axis` in n steps of
// equal angle, with zero slip: a rigid rotation of the pair seen from the law. The history starts at h0 =
// 1e-7 m along x, in the tangent plane of n0 = z and below the cap (delta_t,max = 0.36 um), and is advanced
// by the law's own rule each step (dt > 0, so it is written back).
struct Rotated {
  Vec3 history;
  Vec3 rigid;  // R(theta) h0: where a rigid rotation takes the spring
};
template <class Tangential>
Rotated rotate_contact(const Vec3& axis, int steps, double theta = 1.0) {
  const PairCoefficients c = mix(Material{}, Material{}, Material{});
  const ContactLaw<HertzViscoelastic, Tangential, NoRolling> law{{0, 1.5}, {0}, {}};
  const Vec3 n0(0, 0, 1), h0(1e-7, 0, 0);
  ContactHistory h;
  h.slot[0] = h0;
  for (int k = 1; k <= steps; ++k) {
    ContactInput in;
    in.overlap_m = 1e-6;
    in.normal = Eigen::AngleAxisd(theta * k / steps, axis) * n0;
    in.radius_eff_m = kRadius / 2;
    in.sqrt_radius_eff = std::sqrt(in.radius_eff_m);
    in.mass_eff_kg = test::sphere_mass() / 2;
    in.dt_s = 1e-6;
    const ContactOutput out = law(c, in, h);
    EXPECT_FALSE(out.sliding);
  }
  return {h.slot[0], Eigen::AngleAxisd(theta, axis) * h0};
}

// Mindlin-Deresiewicz (§2.4: projected on the new tangent plane and rescaled to its old length). The length
// is kept to round-off: each step's projection and rescale rounds a few times (<= ~4 ulp), so after 1000
// steps |h| is within 1000 * 4 * 1.1e-16 ~ 5e-13 of |h0|; 1e-12 relative. The direction:
//  - axis perpendicular to h0 and n0 (the spring lies in the plane of the rotation) or along h0 (the spring
//    lies on the axis): the projection's direction is the rotated spring's, exactly; 1e-12 as above.
//  - axis in the tangent plane at 45 degrees to h0: the normal moves on a great circle, along which the
//    rotation is the parallel transport that repeated projection approximates; each step's rescale shifts
//    h's components by at most alpha^2/2 |h| (alpha = theta/n), so n steps by at most theta alpha/2 |h0|,
//    and halving the step must about halve it (first order; measured both ways).
//  - axis along the normal (a twist of the pair about its line of centres): the normal does not move, so the
//    spring is not turned at all, while the pair turned by theta. The rule follows the tangent plane only
//    (as LAMMPS' and LIGGGHTS'); docs/physics.md §2.4 says so. Checked exactly: h stays h0.
TEST(HistoryObjectivity, MindlinDeresiewiczKeepsTheSpringsLengthAndTurnsItWithThePair) {
  const int n = 1000;
  const double h0 = 1e-7;
  for (const Vec3& axis : {Vec3(0, 1, 0), Vec3(1, 0, 0)}) {
    const Rotated r = rotate_contact<MindlinDeresiewicz>(axis, n);
    EXPECT_NEAR(r.history.norm(), h0, 1e-12 * h0) << axis.transpose();
    EXPECT_NEAR((r.history - r.rigid).norm(), 0.0, 1e-12 * h0) << axis.transpose();
  }
  const Vec3 diagonal = Vec3(1, 1, 0).normalized();
  const Rotated coarse = rotate_contact<MindlinDeresiewicz>(diagonal, n);
  const Rotated fine = rotate_contact<MindlinDeresiewicz>(diagonal, 2 * n);
  EXPECT_NEAR(coarse.history.norm(), h0, 1e-12 * h0);
  EXPECT_NEAR(fine.history.norm(), h0, 2e-12 * h0);
  const double coarse_error = (coarse.history - coarse.rigid).norm(), fine_error = (fine.history - fine.rigid).norm();
  EXPECT_LT(coarse_error, 0.5 / n * h0);  // theta alpha/2 |h0| at theta = 1
  EXPECT_NEAR(fine_error / coarse_error, 0.5, 0.05);
  const Rotated twist = rotate_contact<MindlinDeresiewicz>(Vec3(0, 0, 1), n);
  EXPECT_EQ(twist.history, Vec3(h0, 0, 0));
  EXPECT_GT((twist.history - twist.rigid).norm(), 0.9 * h0);  // |R h0 - h0| = 2 sin(1/2) h0 = 0.96 h0
}

// The linear spring (§2.8, LIGGGHTS' order: projected without rescale) loses length with each turn of the
// plane: for the spring in the plane of the rotation, the projection keeps cos(alpha) of it per step, so
// |h| = cos^n(theta/n) |h0| after n steps (1 - 5e-4 at theta = 1, n = 1000), in the rotated direction; for
// the spring along the axis nothing is lost. Tolerances as above (round-off of n steps, 1e-12).
TEST(HistoryObjectivity, TheLinearSpringShrinksByTheCosineOfEachStepsTurn) {
  const int n = 1000;
  const double h0 = 1e-7;
  const Rotated in_plane = rotate_contact<MindlinLinearSpring>(Vec3(0, 1, 0), n);
  const double shrunk = std::pow(std::cos(1.0 / n), n) * h0;
  EXPECT_NEAR(in_plane.history.norm(), shrunk, 1e-12 * h0);
  EXPECT_NEAR((in_plane.history - shrunk / h0 * in_plane.rigid).norm(), 0.0, 1e-12 * h0);
  const Rotated on_axis = rotate_contact<MindlinLinearSpring>(Vec3(1, 0, 0), n);
  EXPECT_NEAR((on_axis.history - on_axis.rigid).norm(), 0.0, 1e-12 * h0);
}


// The rotating pair of the two tests below: two spheres of radius kRadius overlapping by kRotOverlap, their
// spring set to kRotSpring, turned rigidly about z at kRotSpin for kRotSteps steps of 1 us with the given lever
// arm. Returns the spring at the end and the list's rebuild count; the contact stays closed and (asserted)
// never slides.
constexpr double kRotOverlap = 1e-6, kRotSpin = 1000.0;
constexpr int kRotSteps = 200;
const Vec3 kRotSpring(0, 0, 1e-7);

std::pair<Vec3, std::size_t> spring_after_rigid_rotation(const std::string& lever_arm) {
  SystemSettings s = test::free_space_settings();
  s.particle_material.sliding_friction = 0.3;
  s.dt_s = 1e-6;
  s.contact.lever_arm = lever_arm;
  System sys(s);
  const double density = 2.5e15, half = kRadius - kRotOverlap / 2, dt = s.dt_s;
  const Vec3 axis(0, 0, 1);
  const Vec3 x0[2] = {Vec3(-half, 0, 0), Vec3(half, 0, 0)};
  for (const Vec3& x : x0) sys.add_particle(x, Vec3::Zero(), Vec3::Zero(), kRadius, density);
  sys.prepare();
  EXPECT_EQ(sys.neighbors().pair_count(), 1u);
  sys.mutable_neighbors().history.vec(0, 0) = kRotSpring;
  for (int k = 1; k <= kRotSteps; ++k) {
    const Eigen::AngleAxisd turn(kRotSpin * dt * k, axis);
    for (int i = 0; i < 2; ++i) {
      const Vec3 x = turn * x0[i];
      const Vec3 v = kRotSpin * axis.cross(x);
      sys.particles().velocity[i] = v;
      sys.particles().position[i] = x - dt * v;
      sys.particles().angular_velocity[i] = kRotSpin * axis;
    }
    sys.step();
    EXPECT_EQ(sys.pair_forces().in_contact[0], 1) << "step " << k;
    EXPECT_EQ(sys.pair_forces().sliding[0], 0) << "step " << k;
  }
  return {sys.neighbors().history.vec(0, 0), sys.neighbors().builds()};
}

// The same rigid rotation at the system level: two touching spheres (delta_n = 1 um) turned as a whole about
// z at Omega = 1000 rad/s (positions, velocities Omega x r and spins Omega of a rigid rotation, set before
// each step so that the drift lands on the rotated positions), dt = 1 us, 200 steps: theta = 0.2 rad. The
// spheres are made so heavy (density 2.5e15 kg/m^3) that their contact forces (< 1e-3 N) change no
// velocity by more than 1e-16 m/s within a step (the test sets them again before each). The spring starts
// along the axis (h0 = 0.1 um e_z), which a rigid rotation leaves where it is, and a rotation about z turns
// the normal on a great circle. What the engine's slip adds: its lever arms are the radii, not the contact
// radius R - delta_n/2 (docs/physics.md §2.4; §2.8, difference 3), so the two surface points it compares
// are delta_n apart along n, and a rigid rotation slides them past each other at u = delta_n Omega x n. The
// spring then gains delta_n theta = 0.2 um along e_phi, the rotating tangent: h = h0 + delta_n theta
// e_phi(theta) (|h| 0.22 um, below the cap of 0.36 um; past delta_n theta = 0.36 um, theta = 0.36 rad here,
// the pair would slide). Tolerance: the rule's rescale
// keeps |h| but not the ratio of h's components along the axis and along e_phi (second order in the step's
// turn alpha = Omega dt: at most alpha^2/2 |h| per step, so theta alpha/2 |h| = 2.2e-11 m over the run);
// the round-off of the slip (a difference of two ~2 m/s terms that cancel to 1e-3 m/s: ~2e-13 relative per
// step) is far below it. The bound is 1e-4 of the spurious delta_n theta.
TEST(HistoryObjectivity, ARigidlyRotatingPairSlipsByTheOverlapTimesItsSpin) {
  const auto [spring, builds] = spring_after_rigid_rotation(kLeverArmRadius);
  const double theta = kRotSpin * 1e-6 * kRotSteps, alpha = kRotSpin * 1e-6;
  const Vec3 e_phi = Eigen::AngleAxisd(theta, Vec3(0, 0, 1)) * Vec3(0, 1, 0);  // axis x n at theta
  const Vec3 expected = kRotSpring + kRotOverlap * theta * e_phi;
  EXPECT_NEAR((spring - expected).norm(), 0.0, 0.5 * theta * alpha * expected.norm());
  EXPECT_GT(builds, 1u);  // the list was rebuilt on the way (1 um per step, skin 0.2 mm)
}

// The same rotation with contact.tangential.lever_arm = radius_minus_half_overlap (R - delta_n/2, the middle
// of the overlap, as LIGGGHTS): the surfaces' velocities at the contact point are Omega x (+-(R - delta_n/2) n)
// on both sides, equal to v_i - v_j's Omega x (x_i - x_j), so u = 0 and the spring keeps h0 (along the axis,
// which the rotation rule leaves unchanged) instead of gaining delta_n theta = 2e-7 m (the test above).
// Tolerance: the rule's second-order term as above (1e-11 m, 5e-5 of delta_n theta); the slip's round-off
// (~2e-13 relative of 2 m/s over 200 steps of 1 us) is ~1e-16 m.
TEST(HistoryObjectivity, WithTheHalfOverlapLeverArmARigidlyRotatingPairKeepsItsSpring) {
  const Vec3 spring = spring_after_rigid_rotation(kLeverArmHalfOverlap).first;
  const double theta = kRotSpin * 1e-6 * kRotSteps, alpha = kRotSpin * 1e-6;
  EXPECT_NEAR((spring - kRotSpring).norm(), 0.0, 0.5 * theta * alpha * kRotSpring.norm());
  EXPECT_GT(kRotOverlap * theta, 1e3 * 0.5 * theta * alpha * kRotSpring.norm());  // the default's slip is far outside
}

// A bad value is refused, naming the key, the value and the allowed ones.
TEST(HistoryObjectivity, AnUnknownLeverArmIsRefused) {
  SystemSettings s = test::free_space_settings();
  s.contact.lever_arm = "contact_point";
  try {
    System sys(s);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("contact.tangential.lever_arm"), std::string::npos) << what;
    EXPECT_NE(what.find("contact_point"), std::string::npos) << what;
    EXPECT_NE(what.find("radius_minus_half_overlap"), std::string::npos) << what;
  }
}

// ---------------------------------------------------------------- a packing's contacts and the list
// A 6 x 6 x 6 lattice of spheres pressed 2 um into each other, on the floor, in a cylinder that its corner
// columns touch, with random velocities (1 cm/s) and spins (10 rad/s): a packing whose contacts last while
// it rotates, slides and settles.
void add_lattice(System& sys, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double a = 2 * kRadius - 2e-6;
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) {
        const Vec3 jitter(unit(rng), unit(rng), unit(rng));
        const Vec3 velocity = 0.01 * Vec3(unit(rng), unit(rng), unit(rng));
        const Vec3 spin = 10.0 * Vec3(unit(rng), unit(rng), unit(rng));
        sys.add_particle(Vec3((x - 2.5) * a, (y - 2.5) * a, kRadius - 1e-6 + z * a) + 0.5e-6 * jitter, velocity,
                         spin, kRadius, test::kDensity);
      }
}
SystemSettings lattice_settings() {
  SystemSettings s;
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = std::sqrt(2.0) * 2.5 * (2 * kRadius - 2e-6) + kRadius - 1e-6;
  s.wall_material = s.particle_material;
  return s;
}

struct Threaded {  // 4 sweep blocks of 64, every loop parallel (on as many threads as set)
  Threaded() : parallel(min_parallel_particles()), sweep(sweep_block_particles()), threads(omp_get_max_threads()) {
    set_min_parallel_particles(1);
    set_sweep_block_particles(64);
    omp_set_num_threads(1);
  }
  ~Threaded() {
    set_min_parallel_particles(parallel);
    set_sweep_block_particles(sweep);
    omp_set_num_threads(threads);
  }
  std::size_t parallel, sweep;
  int threads;
};

using PairKey = std::pair<std::uint32_t, std::uint32_t>;
std::map<PairKey, Vec3> contact_histories(const System& sys) {
  std::map<PairKey, Vec3> m;
  const NeighborList& nl = sys.neighbors();
  for (std::uint32_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
      if (sys.pair_forces().in_contact[k]) m[{i, nl.partner[k]}] = nl.history.vec(k, 0);
  return m;
}

void expect_same_bits(const Particles& a, const Particles& b, const std::string& where) {
  ASSERT_EQ(a.size(), b.size());
  const std::size_t bytes = a.size() * sizeof(Vec3);
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), bytes), 0) << where;
  EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), bytes), 0) << where;
  EXPECT_EQ(std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), bytes), 0) << where;
  EXPECT_EQ(std::memcmp(a.force.data(), b.force.data(), bytes), 0) << where;
  EXPECT_EQ(std::memcmp(a.torque.data(), b.torque.data(), bytes), 0) << where;
}

// The list only decides which pairs are tested, never what a contact computes or where its sum goes: rows are
// sorted by partner and an open pair adds nothing, so the packing stepped with its list rebuilt at every step
// (a skin of 1 nm, and the rebuild forced) and with the default skin of 0.2 mm (a handful of rebuilds) is the
// same trajectory bit for bit, histories included, though the contacts' pair slots move at every build.
// 1500 steps (25 ms): many contacts last throughout, many slide for a while. In 4 sweep blocks of 64, so that
// contacts move between the blocks' rows and the second pass's reverse pairs; the last 100 steps on 2 threads
// (only those: on a shared 2-core machine OpenMP's spinning threads make every step 40 times slower, and
// the thread count never changes a bit, Determinism.OneAndTwoThreads*). (A build that leaves a new pair's
// slot unzeroed, tried: the bits differ by step 100.)
TEST(PackingHistory, AListRebuiltEveryStepGivesTheSameBitsAsTheDefaultSkin) {
  const Threaded threaded;
  SystemSettings coarse = lattice_settings(), fine = coarse;
  fine.skin_m = 1e-9;
  System a(coarse), b(fine);
  add_lattice(a, 3);
  add_lattice(b, 3);
  a.prepare();
  b.prepare();
  std::map<PairKey, Vec3> lasting = contact_histories(a);
  const std::size_t initial = lasting.size();
  const std::size_t a_builds = a.neighbors().builds(), b_builds = b.neighbors().builds();
  std::size_t sliding_steps = 0, wall_contacts = 0;
  for (int k = 1; k <= 1500; ++k) {
    if (k == 1401) omp_set_num_threads(2);
    b.invalidate_neighbors();
    a.step();
    b.step();
    const std::map<PairKey, Vec3> now = contact_histories(a);
    for (auto it = lasting.begin(); it != lasting.end();) it = now.count(it->first) ? std::next(it) : lasting.erase(it);
    for (auto c : a.pair_forces().sliding) sliding_steps += c;
    if (k % 100 == 0) {
      expect_same_bits(a.particles(), b.particles(), "step " + std::to_string(k));
      EXPECT_EQ(now, contact_histories(b)) << "step " << k;
      for (int w = 0; w < WallContacts::Count; ++w)
        EXPECT_EQ(a.wall_contacts().history[w].values(), b.wall_contacts().history[w].values()) << "step " << k;
      for (double d : a.wall_contacts().overlap_m[WallContacts::Cylinder]) wall_contacts += d > 0;
      if (::testing::Test::HasFailure()) return;
    }
  }
  EXPECT_EQ(b.neighbors().builds() - b_builds, 1500u);
  EXPECT_LT(a.neighbors().builds() - a_builds, 50u);
  EXPECT_GT(initial, 400u);
  EXPECT_GT(lasting.size(), 100u);  // contacts that lasted all 1500 steps (and b's 1500 rebuilds)
  const std::map<PairKey, Vec3> end = contact_histories(a);
  std::size_t loaded = 0;
  for (const auto& entry : lasting) loaded += end.at(entry.first).norm() > 1e-8;
  EXPECT_GT(loaded, lasting.size() / 2);  // with a loaded spring
  EXPECT_GT(sliding_steps, 1000u);        // contact-steps at the Coulomb cap
  EXPECT_GT(wall_contacts, 0u);
}

// ---------------------------------------------------------------- separated beyond the skin, and back
// Sphere A rests on the floor; B falls 1 mm onto it with a spin (20 rad/s about x: a slip of 2 cm/s at the
// contact, so friction loads the spring), bounces off, rises beyond the skin (the rebuild drops the pair)
// and falls back onto A; C, 10 mm away, falls 1 mm onto the floor with the same spin and bounces likewise.
// Once the pair has left the list (and C is in the air), the state is copied into a fresh System with no
// pair at all and C's floor slot empty (A's floor slot, the one wall contact that may be on, keeps its
// history; the forces are copied as a checkpoint restores them): the second impacts must then be the same
// bits as in the original, whose springs from the first impacts must have been forgotten. A spring kept or
// half-cleared would differ by a whole tangential force of the second impact (an open wall slot that keeps
// its history, tried: the bits differ from the second bounce on).
TEST(PackingHistory, APairSeparatedBeyondTheSkinAndASphereOffTheFloorStartFreshSprings) {
  SystemSettings s;
  s.container.floor = true;
  System a(s);
  const Vec3 spin(20, 0, 0);
  a.add_particle(Vec3(0, 0, kRadius), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  a.add_particle(Vec3(0, 0, 3 * kRadius + 1e-3), Vec3::Zero(), spin, kRadius, test::kDensity);
  a.add_particle(Vec3(0.01, 0, kRadius + 1e-3), Vec3::Zero(), spin, kRadius, test::kDensity);
  a.prepare();
  double first_pair = 0, first_floor = 0;
  bool touched = false, c_touched = false;
  int k = 0;
  for (; k < 20000; ++k) {
    a.step();
    if (a.neighbors().pair_count() == 1 && a.pair_forces().in_contact[0]) {
      touched = true;
      first_pair = std::max(first_pair, a.neighbors().history.vec(0, 0).norm());
    }
    if (a.wall_contacts().overlap_m[WallContacts::Floor][2] > 0) {
      c_touched = true;
      first_floor = std::max(first_floor, a.wall_contacts().history[WallContacts::Floor].vec(2, 0).norm());
    }
    if (touched && c_touched && a.neighbors().pair_count() == 0 &&
        a.wall_contacts().overlap_m[WallContacts::Floor][2] == 0)
      break;
  }
  ASSERT_LT(k, 20000) << "B did not leave the skin after its first bounce";
  // Both first impacts loaded their springs (delta_t,max reaches ~5 um: 0.36 of a ~14 um peak overlap).
  EXPECT_GT(first_pair, 1e-7);
  EXPECT_GT(first_floor, 1e-7);
  System b(s);
  const Particles& p = a.particles();
  for (std::size_t i = 0; i < 3; ++i)
    b.add_particle(p.position[i], p.velocity[i], p.angular_velocity[i], p.radius[i], test::kDensity);
  b.particles().force = p.force;
  b.particles().torque = p.torque;
  const HistoryStore& floor_history = a.wall_contacts().history[WallContacts::Floor];
  b.mutable_wall_contacts().history[WallContacts::Floor].vec(0, 0) = floor_history.vec(0, 0);
  bool again = false, c_again = false;
  double second_pair = 0, second_floor = 0;
  for (int m = 0; m < 20000 && !(again && c_again && b.neighbors().pair_count() == 0); ++m) {
    a.step();
    b.step();
    expect_same_bits(a.particles(), b.particles(), "step " + std::to_string(m) + " after the copy");
    if (::testing::Test::HasFailure()) return;
    if (b.neighbors().pair_count() == 1 && b.pair_forces().in_contact[0]) {
      again = true;
      second_pair = std::max(second_pair, b.neighbors().history.vec(0, 0).norm());
    }
    if (b.wall_contacts().overlap_m[WallContacts::Floor][2] > 0) {
      c_again = true;
      second_floor = std::max(second_floor, b.wall_contacts().history[WallContacts::Floor].vec(2, 0).norm());
    }
  }
  EXPECT_TRUE(again);  // B landed on A again
  EXPECT_TRUE(c_again);
  EXPECT_GT(second_pair, 1e-8);
  EXPECT_GT(second_floor, 1e-8);
}


// ---------------------------------------------------------------- several sliding contacts at once
// A sphere in the floor-wall corner, pressed into both walls by a gravity tilted towards the wall (g = (5, 0,
// -9.81) m/s^2 at the sphere's place on x, in a cylinder of 0.5 m radius, nearly flat over the run), set
// down at both static overlaps and pushed along the corner (v = 5 cm/s along e_phi = y, no spin): both
// contacts slide at once, and their friction spins the sphere up until the floor contact sticks (~250
// steps). Without normal damping, rolling friction or tangential damping, the only loss is friction's.
// On every step a contact slides: |F_t| = mu k_H delta^{3/2} (the elastic normal force, §2.4) and
// |delta_t| = delta_t,max = mu (2 - nu)/(2 (1 - nu)) delta (like materials), each to round-off (1e-12: a few
// roundings of the same formulas). Over the steps where both slide (from the first: the slip of 5 cm/s
// loads each spring past its cap within the first step, 0.85 um against 0.21 and 0.13 um), the energy
// balance: the mechanical energy (kinetic, gravitational, the Hertz springs (2/5) k_H delta^{5/2} and the
// tangential springs' U(|delta_t|) = mu F_cn [x + (2/5) M ((1 - x/M)^{5/2} - 1)], M = delta_t,max,
// x = |delta_t|, 0.6 mu F_cn M at the cap) lost is the work of the two friction forces, the trapezoidal
// sum over the steps of their power F_t . u_t (F_t as each step recorded it, u_t the slip of the full-step
// velocities and the lever arm R n).
struct CornerRun {
  double mismatch = 0;         // (E_1 - E_end + W) / |W| over the steps where both slid; W < 0
  double work_J = 0;           // |W|
  int both_sliding_steps = 0;  // from the first step on
};
CornerRun slide_along_the_corner(double dt) {
  SystemSettings s;
  s.dt_s = dt;
  s.gravity_m_s2 = Vec3(5, 0, -9.81);
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 0.5;
  s.contact.dissipation_time_s = 0;
  s.contact.rolling = "none";
  s.particle_material.rolling_friction_m = 0;
  s.wall_material = s.particle_material;
  const Material& mat = s.wall_material;
  const double mu = mat.sliding_friction, nu = mat.poisson_ratio;
  const double e_star = mat.youngs_modulus_Pa / (2 * (1 - nu * nu));
  const double k_h = 4.0 / 3.0 * e_star * std::sqrt(kRadius);
  const double slide_per_overlap = mu * (2 - nu) / (2 * (1 - nu));
  const double m = test::sphere_mass(), inertia = 0.4 * m * kRadius * kRadius;
  const Vec3 g = s.gravity_m_s2;
  const double floor_overlap = std::pow(-m * g.z() / k_h, 2.0 / 3.0);
  const double wall_overlap = std::pow(m * g.x() / k_h, 2.0 / 3.0);
  System sys(s);
  const double rc = s.container.cylinder_radius_m;
  sys.add_particle(Vec3(rc - kRadius + wall_overlap, 0, kRadius - floor_overlap), Vec3(0, 0.05, 0), Vec3::Zero(),
                   kRadius, test::kDensity);
  sys.prepare();
  const Particles& p = sys.particles();
  const WallContacts& wc = sys.wall_contacts();
  auto normal_of = [&](int w) {
    const Vec3& x = p.position[0];
    return w == WallContacts::Floor ? Vec3(0, 0, -1) : Vec3(x.x(), x.y(), 0).normalized();
  };
  auto energy = [&] {
    double e = 0.5 * m * p.velocity[0].squaredNorm() + 0.5 * inertia * p.angular_velocity[0].squaredNorm() -
               m * g.dot(p.position[0]);
    for (int w = 0; w < WallContacts::Count; ++w) {
      const double d = wc.overlap_m[w][0];
      if (!(d > 0)) continue;
      const double fn = k_h * d * std::sqrt(d), max = slide_per_overlap * d;
      const double x = std::min(wc.history[w].vec(0, 0).norm(), max);
      e += 0.4 * fn * d + mu * fn * (x + 0.4 * max * (std::pow(1 - x / max, 2.5) - 1));
    }
    return e;
  };
  auto power = [&] {  // sum F_t . u_t of the two contacts
    double sum = 0;
    for (int w = 0; w < WallContacts::Count; ++w) {
      const Vec3 n = normal_of(w);
      const Vec3 u = p.velocity[0] + p.angular_velocity[0].cross(kRadius * n);
      sum += wc.tangential[w][0].dot(u - u.dot(n) * n);
    }
    return sum;
  };
  CornerRun run;
  double e_start = 0, e_end = 0, work = 0, last_power = 0;
  bool both_so_far = true;
  for (int k = 1; both_so_far || k < 600; ++k) {
    sys.step();
    int sliding = 0;
    for (int w = 0; w < WallContacts::Count; ++w) {
      const double d = wc.overlap_m[w][0];
      EXPECT_GT(d, 0.0) << "wall " << w << " step " << k;  // both contacts last
      if (!wc.sliding[w][0]) continue;
      ++sliding;
      const double fn = k_h * d * std::sqrt(d);
      EXPECT_NEAR(wc.tangential[w][0].norm(), mu * fn, 1e-12 * mu * fn) << "wall " << w << " step " << k;
      EXPECT_NEAR(wc.history[w].vec(0, 0).norm(), slide_per_overlap * d, 1e-12 * slide_per_overlap * d)
          << "wall " << w << " step " << k;
    }
    both_so_far = both_so_far && sliding == 2;
    if (!both_so_far) continue;
    const double now = power();
    if (k == 1) {
      e_start = energy();
    } else {
      work += 0.5 * dt * (last_power + now);
      ++run.both_sliding_steps;
    }
    last_power = now;
    e_end = energy();
  }
  run.mismatch = (e_start - e_end + work) / std::abs(work);
  run.work_J = std::abs(work);
  return run;
}

// While both slide, each friction force has the constant magnitude mu F_cn and turns slowly with the slip
// (the spin grows linearly), so the power is smooth, and the trapezoidal sum and velocity Verlet are both
// second order in dt. Measured: 2e-8 of the work at the study's dt = 1.69e-5 s and the same at dt/2 (a floor
// of ~1e-16 J that does not depend on dt, against 5e-9 J of work; the second-order terms lie below it).
// Tolerance 1e-6 at both steps: it resolves what a defect would leave, e.g. a spring energy not released
// or not accounted for (the two springs at their caps hold 5e-12 J, 1e-3 of the work), a friction force 1e-6
// off its cap, or torques whose lever arm is not the slip's R (R - delta in the torque, tried: 2.6e-4).
TEST(SlidingContacts, ASphereSlidingInTheCornerLosesTheWorkOfBothFrictionForces) {
  const double dt = 1.69e-5;
  for (const double step : {dt, dt / 2}) {
    const CornerRun run = slide_along_the_corner(step);
    EXPECT_GT(run.both_sliding_steps, 150 * dt / step) << "dt = " << step;
    EXPECT_GT(run.work_J, 1e-9) << "dt = " << step;  // a fifth of the kinetic energy (1.3e-8 J)
    EXPECT_LT(std::abs(run.mismatch), 1e-6) << "dt = " << step;
  }
}


// Loaded tangential springs follow their contacts through a rebuild of the neighbour list and through two
// renumberings of the particles (System::reorder, as between the feeding's batches). Three spheres on the floor,
// gravity off, at rest: 0 touches 1 (+x) and 2 (-x), so both pairs lie in particle 0's row, and every sphere
// touches the floor. Each contact is given its own spring displacement d below the Coulomb limit, in its tangent
// plane (pairs: y or z; floor: x or y), as the history of i relative to j (the wall is the j side). At rest the
// slip is zero, so the Mindlin-Deresiewicz force on i is the law's static one, written out here (§2.4):
// F = -mu F_cn [1 - (1 - |d|/d_max)^{3/2}] d/|d| with F_cn = k_H delta^{3/2} and d_max = mu E*/(4 G*) delta,
// and -F on j. Tolerance 1e-9 of |F|: only round-off separates the two. A history given to the pair next to its
// own, negated when the pair's order is kept, or a wall history left at its old particle index would turn or
// move a force by all of its size (no two contacts' displacements agree in both size and direction).
TEST(HistoryCarryOver, LoadedSpringsFollowTheirContactsThroughARebuildAndRenumberings) {
  SystemSettings s = test::free_space_settings();
  s.particle_material.sliding_friction = 0.3;
  s.wall_material.sliding_friction = 0.5;
  s.container.floor = true;
  System sys(s);
  const double r = kRadius, pair_overlap = 2e-6, floor_overlap = 1e-6;
  const double z = r - floor_overlap, x = 2 * r - pair_overlap;
  sys.add_particle(Vec3(0, 0, z), Vec3::Zero(), Vec3::Zero(), r, test::kDensity);
  sys.add_particle(Vec3(x, 0, z), Vec3::Zero(), Vec3::Zero(), r, test::kDensity);
  sys.add_particle(Vec3(-x, 0, z), Vec3::Zero(), Vec3::Zero(), r, test::kDensity);
  sys.prepare();
  const PairCoefficients& pp = sys.particle_particle();
  const PairCoefficients& pw = sys.particle_wall();
  const double pair_max = pp.sliding_displacement_per_overlap * pair_overlap;
  const double floor_max = pw.sliding_displacement_per_overlap * floor_overlap;
  // Particle 0's displacement relative to 1 and to 2; each particle's relative to the floor (original indices).
  const Vec3 d01 = 0.3 * pair_max * Vec3::UnitY(), d02 = 0.6 * pair_max * Vec3::UnitZ();
  const Vec3 floor_d[3] = {0.2 * floor_max * Vec3::UnitX(), 0.5 * floor_max * Vec3::UnitY(),
                           -0.8 * floor_max * Vec3::UnitX()};
  auto static_force = [](const PairCoefficients& c, double radius_eff, double overlap, const Vec3& d) -> Vec3 {
    const double f_cn = hertz_constant(c, radius_eff) * overlap * std::sqrt(overlap);
    const double d_max = c.sliding_displacement_per_overlap * overlap;
    return -c.sliding_friction * f_cn * (1 - std::pow(1 - d.norm() / d_max, 1.5)) * d.normalized();
  };
  auto pair_slot = [&](std::uint32_t a, std::uint32_t b) {
    const NeighborList& nl = sys.neighbors();
    for (std::uint32_t k = nl.row_start[a]; k < nl.row_start[a + 1]; ++k)
      if (nl.partner[k] == b) return k;
    ADD_FAILURE() << "pair (" << a << ", " << b << ") not in the list";
    return std::uint32_t{0};
  };
  // index[q]: the current index of original particle q.
  std::vector<std::uint32_t> index = {0, 1, 2};
  {
    NeighborList& nl = sys.mutable_neighbors();
    nl.history.vec(pair_slot(0, 1), 0) = d01;
    nl.history.vec(pair_slot(0, 2), 0) = d02;
    for (int q = 0; q < 3; ++q) sys.mutable_wall_contacts().history[WallContacts::Floor].vec(q, 0) = floor_d[q];
  }
  auto expect_forces = [&](const std::string& when) {
    SCOPED_TRACE(when);
    sys.prepare();
    for (const auto& [q, d] : {std::pair{1, d01}, std::pair{2, d02}}) {
      const std::uint32_t a = index[0], b = index[q];  // d is a's displacement relative to b
      const Vec3 on_a = static_force(pp, r / 2, pair_overlap, d);
      const Vec3 measured_on_a = a < b ? sys.pair_forces().tangential_on_i[pair_slot(a, b)]
                                       : Vec3(-sys.pair_forces().tangential_on_i[pair_slot(b, a)]);
      EXPECT_LT((measured_on_a - on_a).norm(), 1e-9 * on_a.norm()) << "pair of spheres 0 and " << q << ": "
                                                                    << measured_on_a.transpose() << " N, expected "
                                                                    << on_a.transpose();
    }
    for (int q = 0; q < 3; ++q) {
      const Vec3 expected = static_force(pw, r, floor_overlap, floor_d[q]);
      const Vec3 measured = sys.wall_contacts().tangential[WallContacts::Floor][index[q]];
      EXPECT_LT((measured - expected).norm(), 1e-9 * expected.norm())
          << "floor contact of sphere " << q << ": " << measured.transpose() << " N, expected " << expected.transpose();
    }
  };
  expect_forces("as set");
  const std::size_t builds = sys.neighbors().builds();
  sys.invalidate_neighbors();
  expect_forces("after a rebuild");
  EXPECT_EQ(sys.neighbors().builds(), builds + 1);
  // Spheres 1 and 2 trade indices; every pair keeps its order (0 is still the smaller index).
  sys.reorder({0, 2, 1});
  index = {0, 2, 1};
  expect_forces("after renumbering 1 <-> 2");
  // Sphere 0 becomes the largest index: both pairs are now stored from the other side.
  sys.reorder({2, 1, 0});  // new 0 = current 2 (sphere 1), new 1 = sphere 2, new 2 = sphere 0
  index = {2, 0, 1};
  expect_forces("after renumbering 0 to the end");
}

}  // namespace
}  // namespace dem
