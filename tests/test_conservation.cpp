// Conservation and determinism through System:
//   total momentum of a colliding cloud (all dissipative laws on) conserved to round-off
//   its angular momentum, with the lever arm R - delta_n/2 and a pair rolling law, conserved to round-off
//   energy of a colliding cloud with damping and friction off conserved to the integrator's accuracy
//   a sticking contact carried across a periodic boundary through many list rebuilds keeps its history
//   1-thread and 2-thread runs bitwise identical
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

#include "dem_test_support.hpp"
#include "observe/snapshot.hpp"
#include "step/contact_batch.hpp"
#include "step/parallel.hpp"

namespace dem {
namespace {

using test::kRadius;

// per_side^3 spheres on a cubic lattice of spacing 2.15 R (jitter +-0.05 R) around `centre`, with random velocities
// of rms `speed` and (optionally) random spins; the mean velocity is removed.
void add_cloud(System& sys, int per_side, const Vec3& centre, double speed, double spin, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> jitter(-0.05 * kRadius, 0.05 * kRadius);
  const double spacing = 2.15 * kRadius;
  std::vector<Vec3> x, v, w;
  for (int a = 0; a < per_side; ++a)
    for (int b = 0; b < per_side; ++b)
      for (int c = 0; c < per_side; ++c) {
        x.push_back(centre + spacing * (Vec3(a, b, c) - Vec3::Constant(0.5 * (per_side - 1))) +
                    Vec3(jitter(rng), jitter(rng), jitter(rng)));
        v.push_back(speed * Vec3(gauss(rng), gauss(rng), gauss(rng)));
        w.push_back(spin * Vec3(gauss(rng), gauss(rng), gauss(rng)));
      }
  Vec3 mean = Vec3::Zero();
  for (const auto& u : v) mean += u;
  mean /= static_cast<double>(v.size());
  for (std::size_t i = 0; i < x.size(); ++i) sys.add_particle(x[i], v[i] - mean, w[i], kRadius, test::kDensity);
}

std::size_t contacts_now(const System& sys) {
  std::size_t n = 0;
  for (auto c : sys.pair_forces().in_contact) n += c;
  return n;
}

// Momentum: every pair force enters i and j as the same number with opposite signs, so the total
// momentum changes only by the rounding of m v + (dt/2) F per particle and step: relative to sum m|v|
// that is ~1e-16 per step, ~1e-13 after 2000 steps of random-walk rounding. Tolerance 1e-12 of sum m|v|.
TEST(Conservation, MomentumOfACollidingCloud) {
  SystemSettings s;  // paper law: viscoelastic damping, Mindlin friction, rolling friction
  s.gravity_m_s2 = Vec3::Zero();
  s.container = Container{};
  s.dt_s = 2e-6;
  System sys(s);
  add_cloud(sys, 6, Vec3::Zero(), 0.5, 200.0, 1);
  sys.prepare();
  double scale = 0;
  for (std::size_t i = 0; i < sys.particles().size(); ++i)
    scale += sys.particles().mass[i] * sys.particles().velocity[i].norm();
  const Vec3 p0 = sys.total_momentum();
  std::size_t max_contacts = 0;
  for (int k = 0; k < 2000; ++k) {
    sys.step();
    max_contacts = std::max(max_contacts, contacts_now(sys));
  }
  EXPECT_GT(max_contacts, 50u) << "the cloud did not collide";
  EXPECT_LT((sys.total_momentum() - p0).norm(), 1e-12 * scale);
}

// The same in a box periodic in x, y and z (no wall: nothing outside the particles exerts a force, so the
// total momentum is a constant of the exact dynamics). The cloud is centred on a corner of the box, so that
// it is cut by all three pairs of sides: the contacts through a boundary take their force from the minimum
// image, which must enter i and j with opposite signs as in open space, and the positions are wrapped at
// the rebuilds (a shift by a period changes no velocity). Tolerance as above.
TEST(Conservation, MomentumOfACollidingCloudInAPeriodicBox) {
  SystemSettings s;  // paper law: viscoelastic damping, Mindlin friction, rolling friction
  s.gravity_m_s2 = Vec3::Zero();
  s.container = Container{};
  s.container.side = SideWall::Periodic;
  const double L = 6 * 2.15 * kRadius;  // the lattice's own period: no gap at the sides
  s.container.set_period(Vec3(L, L, L));
  s.dt_s = 2e-6;
  System sys(s);
  add_cloud(sys, 6, Vec3::Constant(0.5 * L), 0.5, 200.0, 4);
  sys.prepare();
  double scale = 0;
  for (std::size_t i = 0; i < sys.particles().size(); ++i)
    scale += sys.particles().mass[i] * sys.particles().velocity[i].norm();
  const Vec3 p0 = sys.total_momentum();
  const std::size_t builds = sys.neighbors().builds();
  std::size_t max_through = 0;
  for (int k = 0; k < 2000; ++k) {
    sys.step();
    if (k % 100 != 0) continue;
    const NeighborList& nl = sys.neighbors();
    std::size_t through = 0;
    for (std::uint32_t i = 0; i + 1 < nl.row_start.size(); ++i)
      for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
        const Vec3 raw = sys.particles().position[nl.partner[q]] - sys.particles().position[i];
        through += sys.pair_forces().in_contact[q] && (raw - s.container.minimum_image(raw)).norm() > 0.5 * L;
      }
    max_through = std::max(max_through, through);
  }
  EXPECT_GT(max_through, 20u) << "no contacts through the periodic sides";
  EXPECT_GT(sys.neighbors().builds(), builds + 1);
  EXPECT_LT((sys.total_momentum() - p0).norm(), 1e-12 * scale);
}

// Energy with damping, friction and rolling friction off: E_kin + E_Hertz is conserved by the exact
// dynamics. Velocity Verlet does not conserve it exactly while contacts are closed: its error oscillates
// with amplitude ~ (omega dt)^2/8 per contact, with omega ~ pi/t_c. At dt = 2e-6 s and t_c >= 2e-4 s
// (relative speeds <= 1 m/s) that is ~1.2e-5 per contact; a few tens of simultaneous contacts of the
// 216 particles carry a small share of the energy each. Tolerance: 1e-4 relative, at every step.
TEST(Conservation, EnergyWithoutDissipation) {
  SystemSettings s = test::free_space_settings();
  s.dt_s = 2e-6;
  System sys(s);
  add_cloud(sys, 6, Vec3::Zero(), 0.3, 0.0, 2);
  sys.prepare();
  const double e0 = sys.kinetic_energy_J() + sys.elastic_energy_J();
  double worst = 0;
  std::size_t max_contacts = 0;
  for (int k = 0; k < 2000; ++k) {
    sys.step();
    worst = std::max(worst, std::abs(sys.kinetic_energy_J() + sys.elastic_energy_J() - e0) / e0);
    max_contacts = std::max(max_contacts, contacts_now(sys));
  }
  EXPECT_GT(max_contacts, 30u) << "the cloud did not collide";
  EXPECT_LT(worst, 1e-4);
}

// Angular momentum L = sum_i (m_i x_i x v_i + I_i w_i) about the origin, in open space (no wall, no gravity).
// A pair contact puts F on i and -F on j and the torques arm_i n x F_t on i and arm_j n x F_t on j (-F_t on j
// at -arm_j n), plus the rolling torques: the change of L is (x_i - x_j) x F + (arm_i + arm_j) n x F_t
// + (T_roll,i + T_roll,j) = (arm_i + arm_j - |x_j - x_i|) n x F_t + (T_roll,i + T_roll,j). With the lever arm
// R - delta_n/2 (contact.tangential.lever_arm = radius_minus_half_overlap) the arms sum to the distance, and
// the relative rolling law's torques are equal and opposite, so L is a constant of the exact dynamics, whatever
// the tangential force. Velocity Verlet keeps it too: the drift x_{n+1} - x_n = dt v_{n+1/2} is parallel to
// v_{n+1/2}, and each kick adds dt/2 (x x F + T) summed over the contacts, zero at the positions where the
// forces were taken. (The default lever arm R leaves delta_n n x F_t per contact, docs/physics.md §2.8
// difference 3: 8e-6 of the scale below in these runs; and model A's per-particle rolling torque, §2.5, has no
// partner: neither conserves L.) What is left is rounding: ~1e-16 of each m |x||v| and I |w| per particle and
// step, ~1e-13 after 2000 steps of random-walk rounding. Tolerance 1e-11 of L's scale sum (m |x||v| + I |w|)
// (measured: 6e-16 and 2e-15); a tangential torque put on j with the wrong sign changed L by 1e-3 of it, and
// rolling torques on i and j that are not equal and opposite fail too (the mutation check, docs/physics.md §13).
Vec3 total_angular_momentum(const System& sys) {
  const Particles& p = sys.particles();
  Vec3 l = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i)
    l += p.mass[i] * p.position[i].cross(p.velocity[i]) + p.inertia[i] * p.angular_velocity[i];
  return l;
}
double angular_momentum_scale(const System& sys) {
  const Particles& p = sys.particles();
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    scale += p.mass[i] * p.position[i].norm() * p.velocity[i].norm() + p.inertia[i] * p.angular_velocity[i].norm();
  return scale;
}
void expect_angular_momentum_conserved(SystemSettings s, std::uint64_t seed) {
  s.gravity_m_s2 = Vec3::Zero();
  s.container = Container{};
  s.contact.lever_arm = kLeverArmHalfOverlap;
  s.dt_s = 2e-6;
  System sys(s);
  // Off the origin, so that the forces' moments x x F are large next to the contact torques.
  add_cloud(sys, 6, Vec3(0.01, -0.02, 0.015), 0.5, 200.0, seed);
  sys.prepare();
  const double scale = angular_momentum_scale(sys);
  const Vec3 l0 = total_angular_momentum(sys);
  std::size_t max_contacts = 0, max_sliding = 0;
  for (int k = 0; k < 2000; ++k) {
    sys.step();
    max_contacts = std::max(max_contacts, contacts_now(sys));
    std::size_t sliding = 0;
    for (std::size_t q = 0; q < sys.pair_forces().in_contact.size(); ++q)
      sliding += sys.pair_forces().in_contact[q] && sys.pair_forces().sliding[q];
    max_sliding = std::max(max_sliding, sliding);
  }
  EXPECT_GT(max_contacts, 50u) << "the cloud did not collide";
  EXPECT_GT(max_sliding, 5u) << "no sliding contacts: the friction was not tested at its cap";
  EXPECT_LT((total_angular_momentum(sys) - l0).norm(), 1e-11 * scale)
      << "L changed by " << (total_angular_momentum(sys) - l0).transpose() << " of scale " << scale;
}
TEST(Conservation, AngularMomentumOfACollidingCloudWithMindlinDeresiewicz) {
  SystemSettings s;  // viscoelastic damping, Mindlin-Deresiewicz friction; the relative rolling law
  s.contact.rolling = "relative_omega";
  s.particle_material.rolling_friction_m = 1e-5;
  expect_angular_momentum_conserved(s, 5);
}
TEST(Conservation, AngularMomentumOfACollidingCloudWithTheLiggghtsLaw) {
  SystemSettings s;  // restitution damping, the linear spring with its damping, the relative rolling law
  s.contact.normal = "restitution";
  s.contact.restitution = 0.6;
  s.contact.tangential = "linear_spring";
  s.contact.tangential_damping_ratio = 0.2;
  s.contact.rolling = "relative_omega";
  s.particle_material.rolling_friction_m = 1e-5;
  expect_angular_momentum_conserved(s, 6);
}

// A sticking frictional collision whose contact point sits on the periodic boundary x = L/2: both spheres
// drift through the boundary during the contact while the list (skin 20 um) is rebuilt every ~10 um of
// motion, wrapping the positions. The reference is the same collision in open space, away from any
// boundary, with a skin so large that the list is never rebuilt during the contact. The tangential
// history, and through it the outcome, must agree: 1e-9 relative (the runs differ only by the rounding
// of the shifted coordinates, ~1e-16 m on 1e-2 m). A history lost at a rebuild or a wrap would change
// delta_t by 100%.
TEST(PeriodicHistory, StickingContactAcrossTheBoundaryKeepsItsHistory) {
  const double L = 0.01;
  SystemSettings s = test::free_space_settings();
  s.particle_material.sliding_friction = 0.5;
  s.dt_s = 2e-6;
  const double gap = 2e-6;
  const Vec3 drift(0.4, 0, 0);
  const Vec3 v0 = drift + Vec3(0.01, 0.05, 0), v1 = drift + Vec3(-0.01, -0.05, 0);

  SystemSettings periodic = s;
  periodic.container.side = SideWall::Periodic;
  periodic.container.set_period(Vec3(L, L, 0));
  periodic.skin_m = 2e-5;
  System a(periodic);
  const Vec3 start(0.5 * L - 6e-5, 0, 0);  // 60 um before the boundary; the drift carries it ~240 um
  a.add_particle(start + Vec3(0, -kRadius - gap / 2, 0), v0, Vec3::Zero(), kRadius, test::kDensity);
  a.add_particle(start + Vec3(0, kRadius + gap / 2, 0), v1, Vec3::Zero(), kRadius, test::kDensity);

  SystemSettings open = s;
  open.skin_m = 1e-3;
  System b(open);
  b.add_particle(Vec3(0, -kRadius - gap / 2, 0), v0, Vec3::Zero(), kRadius, test::kDensity);
  b.add_particle(Vec3(0, kRadius + gap / 2, 0), v1, Vec3::Zero(), kRadius, test::kDensity);

  a.prepare();
  b.prepare();
  auto history = [](const System& sys) {
    const NeighborList& nl = sys.neighbors();
    return nl.pair_count() == 1 ? nl.history.vec(0, 0) : Vec3(Vec3::Zero());
  };
  double max_history = 0;
  int sticking_steps = 0;
  const std::size_t builds_before = a.neighbors().builds();
  for (int k = 0; k < 300; ++k) {  // 600 us: the whole contact (t_c ~ 3.3e-4 s)
    a.step();
    b.step();
    const Vec3 ha = history(a), hb = history(b);
    max_history = std::max(max_history, hb.norm());
    EXPECT_NEAR((ha - hb).norm(), 0.0, 1e-9 * std::max(max_history, 1e-12)) << "step " << k;
    if (b.pair_forces().in_contact.size() == 1 && b.pair_forces().in_contact[0] && !b.pair_forces().sliding[0])
      ++sticking_steps;
  }
  EXPECT_GT(max_history, 1e-7);      // the spring was really loaded (delta_t,max ~ 0.6 delta_n ~ 6 um at peak)
  EXPECT_GT(sticking_steps, 50);     // and mostly sticking, where the history is the force
  EXPECT_GT(a.neighbors().builds() - builds_before, 5u);
  EXPECT_LT(a.particles().position[0].x(), 0.0);  // wrapped to the other side of the box
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR((a.particles().velocity[i] - b.particles().velocity[i]).norm(), 0.0, 1e-9);
    EXPECT_NEAR((a.particles().angular_velocity[i] - b.particles().angular_velocity[i]).norm(), 0.0,
                1e-9 * b.particles().angular_velocity[i].norm());
  }
  EXPECT_GT(b.particles().angular_velocity[0].norm(), 1.0);  // friction did spin the spheres up
}

// A contact that opens forgets its tangential spring at once, and an open pair keeps a zero history: the
// sweep clears a history only where the pair was a contact at the last evaluation (step/forces.cpp), so a history
// planted on an open pair through mutable_neighbors() must be cleared by the next evaluation too. The
// oblique, frictional collision of the test above in open space, with a skin that never rebuilds the list.
TEST(PairHistory, AContactThatOpensForgetsItsSpringAndAPlantedOneIsCleared) {
  SystemSettings s = test::free_space_settings();
  s.particle_material.sliding_friction = 0.5;
  s.dt_s = 2e-6;
  s.skin_m = 1e-3;
  System sys(s);
  const double gap = 2e-6;
  sys.add_particle(Vec3(0, -kRadius - gap / 2, 0), Vec3(0.01, 0.05, 0), Vec3::Zero(), kRadius, test::kDensity);
  sys.add_particle(Vec3(0, kRadius + gap / 2, 0), Vec3(-0.01, -0.05, 0), Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  ASSERT_EQ(sys.neighbors().pair_count(), 1u);
  const std::size_t builds = sys.neighbors().builds();
  bool touched = false, opened = false;
  double max_history = 0;
  for (int k = 0; k < 600 && !opened; ++k) {
    sys.step();
    const Vec3& h = sys.neighbors().history.vec(0, 0);
    if (sys.pair_forces().in_contact[0]) {
      touched = true;
      max_history = std::max(max_history, h.norm());
    } else if (touched) {
      opened = true;
      EXPECT_EQ(h, Vec3::Zero()) << "step " << k;  // exactly: forgotten, not relaxed
    }
  }
  ASSERT_TRUE(opened);
  EXPECT_GT(max_history, 1e-7);  // the spring had been loaded
  EXPECT_EQ(sys.neighbors().builds(), builds);  // the same list throughout: no rebuild cleared it
  sys.mutable_neighbors().history.vec(0, 0) = Vec3(1e-6, -2e-6, 0);
  sys.step();
  EXPECT_EQ(sys.pair_forces().in_contact[0], 0);
  EXPECT_EQ(sys.neighbors().history.vec(0, 0), Vec3::Zero());
}

// Determinism (DESIGN.md): forces are summed in a fixed order, so 1 and 2 threads must give bitwise
// identical states. The thresholds are lowered so that 512 particles really run threaded: every loop is
// parallel (min_parallel_particles 1, not 4096) and the force sweep has 8 blocks of 64, so that both threads
// sweep blocks and the reverse pairs that reach into an earlier block (the second pass) occur. Walls,
// friction, rolling friction, gravity and list rebuilds all take part.
struct ThreadedThresholds {
  ThreadedThresholds(std::size_t block) : parallel(min_parallel_particles()), sweep(sweep_block_particles()) {
    set_min_parallel_particles(1);
    set_sweep_block_particles(block);
  }
  ~ThreadedThresholds() {
    set_min_parallel_particles(parallel);
    set_sweep_block_particles(sweep);
  }
  std::size_t parallel, sweep;
};

// The elastic energy the energy check uses (System::elastic_energy_J, docs/physics.md: (2/5) k_H delta^{5/2}
// per contact, k_H = (4/3) E* sqrt(R*)), against the formula written out here for contacts of known overlap:
// equal spheres in a row (its fast path), the same across the side of a periodic box (the minimum image),
// and spheres of two sizes (R* per pair). Tolerance 1e-12 relative: the same sums in another order.
TEST(ElasticEnergy, IsTheHertzEnergyOfEveryContact) {
  auto hertz = [](const System& sys, double r_i, double r_j, double overlap) {
    const double r_eff = r_i * r_j / (r_i + r_j);
    const double k = 4.0 / 3.0 * sys.particle_particle().effective_modulus_Pa * std::sqrt(r_eff);
    return 0.4 * k * std::pow(overlap, 2.5);
  };
  const double d1 = 2e-6, d2 = 3e-6;  // overlaps, m
  {  // equal spheres in a row, and one apart
    SystemSettings s;
    System sys(s);
    sys.add_particle(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.add_particle(Vec3(2 * kRadius - d1, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.add_particle(Vec3(4 * kRadius - d1 - d2, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.add_particle(Vec3(0, 5 * kRadius, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.prepare();
    const double expected = hertz(sys, kRadius, kRadius, d1) + hertz(sys, kRadius, kRadius, d2);
    EXPECT_NEAR(sys.elastic_energy_J(), expected, 1e-12 * expected);
  }
  {  // the same two contacts across the side of a periodic box of 10 R
    SystemSettings s;
    s.container.side = SideWall::Periodic;
    s.container.set_period(Vec3(10 * kRadius, 10 * kRadius, 0));
    System sys(s);
    const double edge = 5 * kRadius;
    sys.add_particle(Vec3(edge - 0.5 * kRadius, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.add_particle(Vec3(-edge + 1.5 * kRadius - d1, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.add_particle(Vec3(-edge + 3.5 * kRadius - d1 - d2, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.prepare();
    const double expected = hertz(sys, kRadius, kRadius, d1) + hertz(sys, kRadius, kRadius, d2);
    EXPECT_NEAR(sys.elastic_energy_J(), expected, 1e-12 * expected);
  }
  {  // spheres of two sizes
    SystemSettings s;
    System sys(s);
    const double small = 0.6 * kRadius;
    sys.add_particle(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
    sys.add_particle(Vec3(kRadius + small - d1, 0, 0), Vec3::Zero(), Vec3::Zero(), small, test::kDensity);
    sys.prepare();
    const double expected = hertz(sys, kRadius, small, d1);
    EXPECT_NEAR(sys.elastic_energy_J(), expected, 1e-12 * expected);
  }
}

// Listed pairs whose row lies in an earlier sweep block than their partner (summed in the second pass).
std::size_t cross_block_pairs(const System& sys, std::size_t block) {
  const NeighborList& nl = sys.neighbors();
  std::size_t n = 0;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) n += nl.partner[k] / block != i / block;
  return n;
}

// The first `count` particles of a and b hold bitwise the same state (position, velocities, force, torque).
void expect_same_particle_bits(const Particles& a, const Particles& b, std::size_t count) {
  ASSERT_LE(count, std::min(a.size(), b.size()));
  const std::size_t bytes = count * sizeof(Vec3);
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.force.data(), b.force.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.torque.data(), b.torque.data(), bytes), 0);
}

void expect_thread_independent(const SystemSettings& s, const Vec3& centre) {
  const ThreadedThresholds threaded(64);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    System sys(s);
    add_cloud(sys, 8, centre, 0.5, 100.0, 3);
    sys.prepare();
    for (int k = 0; k < 400; k += 100) sys.advance(100);  // fused steps, plain ones at the energy checks
    EXPECT_GT(sys.neighbors().builds(), 1u);
    EXPECT_GT(cross_block_pairs(sys, 64), 100u);  // the second pass has work (about 1,000 of ~2,400 pairs)
    return sys.particles();
  };
  const int saved = omp_get_max_threads();
  const Particles one = run(1);
  const Particles two = run(2);
  // Three threads share the 8 blocks unevenly (2, 3, 3) and, on a 2-core machine, take over each other's
  // blocks while one waits for a core (step/forces.cpp: shares, then the others' unstarted blocks).
  const Particles three = run(3);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), two.size());
  expect_same_particle_bits(one, two, one.size());
  ASSERT_EQ(one.size(), three.size());
  expect_same_particle_bits(one, three, one.size());
}

// The 8x8x8 cloud of the tests below in a cylinder with a floor (corners at 10.7 mm: the walls get hit),
// stepped `steps` times from its random start; the same call gives the same trajectory bit for bit.
SystemSettings cloud_in_cylinder() {
  SystemSettings s;
  s.dt_s = 5e-6;
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 0.012;
  return s;
}
std::unique_ptr<System> stepped_cloud(const SystemSettings& s, int steps) {
  auto sys = std::make_unique<System>(s);
  add_cloud(*sys, 8, Vec3(0, 0, 0.009), 0.5, 100.0, 3);
  sys->prepare();
  for (int k = 0; k < steps; ++k) sys->step();
  return sys;
}

// The block size only reorders the sums: forces on one state swept in blocks of 64 (8 blocks, about 40 % of
// the reverse pairs in the second pass) and of 256 (2 blocks) agree to round-off. A reverse pair lost or
// counted twice by the two passes would be off by a whole contact force, ~1e-3 of the largest.
// Tolerance: each component is a sum of at most ~15 terms of size <= max|F|, so reordering changes it by
// at most ~15 * 2^-52 max|F| ~ 4e-15 max|F|; 1e-12 max|F| leaves room and is still 1e9 below a lost pair.
TEST(Determinism, SweepBlockSizeOnlyReordersTheSums) {
  const ThreadedThresholds threaded(64);
  // Two systems on the same (bitwise) trajectory with blocks of 64; then one more force evaluation of that
  // state in each, with blocks of 64 and of 256 (sweep_block_for(512) once the largest block is lifted).
  const SystemSettings s = cloud_in_cylinder();
  const auto blocks = stepped_cloud(s, 200);
  const auto single = stepped_cloud(s, 200);
  ASSERT_GT(cross_block_pairs(*blocks, 64), 100u);
  blocks->prepare();
  set_sweep_block_particles(1u << 30);
  ASSERT_EQ(sweep_block_for(512), 256u);
  single->prepare();
  const Particles& a = blocks->particles();
  const Particles& b = single->particles();
  double scale_f = 0, scale_t = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    scale_f = std::max(scale_f, a.force[i].norm());
    scale_t = std::max(scale_t, a.torque[i].norm());
  }
  ASSERT_GT(scale_t, 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LE((a.force[i] - b.force[i]).norm(), 1e-12 * scale_f) << "particle " << i;
    EXPECT_LE((a.torque[i] - b.torque[i]).norm(), 1e-12 * scale_t) << "particle " << i;
  }
}

// Renumbering (System::reorder, sort_spatially) stores the same system in another order. Two systems on the
// same trajectory; one is renumbered by a random permutation, then both evaluate their forces and run on.
// Pair histories are carried (negated where a pair is stored from the other side), so the tangential and
// rolling forces of the renumbered one agree to round-off (1e-12 of the largest, as above: only the order
// of the sums changed); a lost, misplaced or wrong-signed history would be off by a whole friction force.
// After 100 more steps the list has been rebuilt at the same steps, and the positions agree to 1e-12 m:
// the round-off differences (1e-16 relative) grow by at most a few orders over 100 steps of a dilute cloud.
void expect_same_system_reordered(bool spatial) {
  SystemSettings s = cloud_in_cylinder();
  s.particle_material.rolling_friction_m = 1e-5;
  const auto a = stepped_cloud(s, 300);
  const auto b = stepped_cloud(s, 300);
  const std::size_t n = a->particles().size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t q = 0; q < n; ++q) order[q] = static_cast<std::uint32_t>(q);
  if (spatial) {
    b->sort_spatially();
    // recover the permutation from the (distinct) positions
    for (std::size_t q = 0; q < n; ++q)
      for (std::size_t i = 0; i < n; ++i)
        if (b->particles().position[q] == a->particles().position[i]) order[q] = static_cast<std::uint32_t>(i);
    const double cell = 2 * kRadius;
    Vec3 lo = Vec3::Constant(1e9);
    for (const Vec3& x : b->particles().position) lo = lo.cwiseMin(x);
    auto key = [&](const Vec3& x) {
      const Vec3 c = (x - lo) / cell;
      return std::array<double, 3>{std::floor(c.z()), std::floor(c.y()), std::floor(c.x())};
    };
    for (std::size_t q = 1; q < n; ++q)
      EXPECT_LE(key(b->particles().position[q - 1]), key(b->particles().position[q])) << "index " << q;
  } else {
    std::mt19937_64 rng(11);
    std::shuffle(order.begin(), order.end(), rng);
    b->reorder(order);
  }
  std::size_t moved = 0;
  for (std::size_t q = 0; q < n; ++q) moved += order[q] != q;
  ASSERT_GT(moved, n / 2);
  std::size_t sticking_histories = 0;
  for (std::size_t k = 0; k < a->neighbors().history.size(); ++k)
    sticking_histories += a->neighbors().history.vec(k, 0).norm() > 0;
  ASSERT_GT(sticking_histories, 50u);  // the comparison below does depend on the histories
  EXPECT_EQ(b->neighbors().pair_count(), a->neighbors().pair_count());
  a->prepare();
  b->prepare();
  double scale_f = 0, scale_t = 0;
  for (std::size_t i = 0; i < n; ++i) {
    scale_f = std::max(scale_f, a->particles().force[i].norm());
    scale_t = std::max(scale_t, a->particles().torque[i].norm());
  }
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t i = order[q];
    EXPECT_LE((b->particles().force[q] - a->particles().force[i]).norm(), 1e-12 * scale_f) << "particle " << i;
    EXPECT_LE((b->particles().torque[q] - a->particles().torque[i]).norm(), 1e-12 * scale_t) << "particle " << i;
  }
  const std::size_t builds_a = a->neighbors().builds(), builds_b = b->neighbors().builds();
  for (int k = 0; k < 100; ++k) {
    a->step();
    b->step();
  }
  EXPECT_GT(a->neighbors().builds(), builds_a);
  EXPECT_EQ(b->neighbors().builds() - builds_b, a->neighbors().builds() - builds_a);
  for (std::size_t q = 0; q < n; ++q)
    EXPECT_LE((b->particles().position[q] - a->particles().position[order[q]]).norm(), 1e-12) << "particle " << order[q];
}

TEST(Reorder, ARandomRenumberingIsTheSameSystem) { expect_same_system_reordered(false); }
TEST(Reorder, SortSpatiallyOrdersByLayerRowAndColumnAndIsTheSameSystem) { expect_same_system_reordered(true); }

TEST(Reorder, RefusesAnOrderThatIsNotAPermutation) {
  SystemSettings s;
  System sys(s);
  sys.add_particle(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  sys.add_particle(Vec3(0, 0, 0.01), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  EXPECT_THROW(sys.reorder({0, 0}), std::invalid_argument);
  EXPECT_THROW(sys.reorder({0}), std::invalid_argument);
  EXPECT_THROW(sys.reorder({0, 2}), std::invalid_argument);
  EXPECT_NO_THROW(sys.reorder({1, 0}));
  EXPECT_EQ(sys.particles().position[0].z(), 0.01);
  // After a build, adding a particle makes the list stale until the next step: refused, not silently wrong.
  sys.prepare();
  sys.add_particle(Vec3(0, 0, 0.02), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);
  EXPECT_THROW(sys.reorder({2, 1, 0}), std::logic_error);
  sys.prepare();
  EXPECT_NO_THROW(sys.reorder({2, 1, 0}));
  EXPECT_EQ(sys.particles().position[0].z(), 0.02);
}

// System::advance(n) folds each drift into the previous step's last pass and skips the observers' details on
// all but its last step; the state must be bitwise that of n calls to step(). Run threaded (both threads in
// every loop, 8 sweep blocks) with friction, rolling friction, walls and rebuilds, in chunks that cross the
// energy checks (every 50 steps, where advance does not fuse) at different points.
TEST(Advance, IsBitwiseTheSameAsOneStepAtATime) {
  const ThreadedThresholds threaded(64);
  SystemSettings s = cloud_in_cylinder();
  s.particle_material.rolling_friction_m = 1e-5;
  s.contact.tangential_damping_ratio = 0.2;
  const auto stepped = stepped_cloud(s, 0);
  const auto advanced = stepped_cloud(s, 0);
  for (int k = 0; k < 300; ++k) stepped->step();
  for (std::uint64_t chunk : {1u, 137u, 62u, 100u}) {
    advanced->advance(chunk);
    EXPECT_TRUE(advanced->contact_details_current());
  }
  ASSERT_EQ(advanced->step_count(), stepped->step_count());
  EXPECT_EQ(advanced->time_s(), stepped->time_s());
  EXPECT_GT(stepped->neighbors().builds(), 2u);
  EXPECT_EQ(advanced->neighbors().builds(), stepped->neighbors().builds());
  const Particles& a = advanced->particles();
  const Particles& b = stepped->particles();
  ASSERT_EQ(a.size(), b.size());
  expect_same_particle_bits(a, b, a.size());
  // The last step's per-contact results, details included, and every history.
  const NeighborList& nl = stepped->neighbors();
  const PairForces& pa = advanced->pair_forces();
  const PairForces& pb = stepped->pair_forces();
  ASSERT_EQ(advanced->neighbors().pair_count(), nl.pair_count());
  std::size_t contacts = 0, sticking = 0;
  for (std::size_t k = 0; k < nl.pair_count(); ++k) {
    ASSERT_EQ(advanced->neighbors().partner[k], nl.partner[k]);
    EXPECT_EQ(advanced->neighbors().history.vec(k, 0), nl.history.vec(k, 0));
    sticking += nl.history.vec(k, 0).norm() > 0;
    ASSERT_EQ(pa.in_contact[k], pb.in_contact[k]) << "pair " << k;
    if (!pb.in_contact[k]) continue;
    ++contacts;
    EXPECT_EQ(pa.force_on_i[k], pb.force_on_i[k]);
    EXPECT_EQ(pa.tangential_on_i[k], pb.tangential_on_i[k]);
    EXPECT_EQ(pa.torque_on_j[k], pb.torque_on_j[k]);
    EXPECT_EQ(pa.normal_N[k], pb.normal_N[k]);
    EXPECT_EQ(pa.sliding[k], pb.sliding[k]);
  }
  EXPECT_GT(contacts, 20u);
  EXPECT_GT(sticking, 20u);
  const WallContacts& wa = advanced->wall_contacts();
  const WallContacts& wb = stepped->wall_contacts();
  std::size_t wall_contacts = 0;
  for (int w = 0; w < WallContacts::Count; ++w)
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(wa.overlap_m[w][i], wb.overlap_m[w][i]);
      // The wall contacts' details, which advance also writes on its last step only (forces.cpp flush_walls).
      EXPECT_EQ(wa.force[w][i], wb.force[w][i]);
      EXPECT_EQ(wa.tangential[w][i], wb.tangential[w][i]);
      EXPECT_EQ(wa.normal_N[w][i], wb.normal_N[w][i]);
      EXPECT_EQ(wa.sliding[w][i], wb.sliding[w][i]);
      EXPECT_EQ(wa.history[w].vec(i, 0), wb.history[w].vec(i, 0));
      wall_contacts += wb.overlap_m[w][i] > 0;
    }
  EXPECT_GT(wall_contacts, 5u);
}

// A snapshot needs the per-contact results of the current state: after a renumbering they belong to no
// evaluation (every pair reads open), so take_snapshot refuses instead of reporting no contacts.
TEST(Advance, SnapshotRefusesPerContactResultsOfNoEvaluation) {
  const auto sys = stepped_cloud(cloud_in_cylinder(), 300);
  ASSERT_TRUE(sys->contact_details_current());
  const std::size_t contacts = take_snapshot(*sys).contacts.size();
  EXPECT_GT(contacts, 20u);
  sys->sort_spatially();
  EXPECT_FALSE(sys->contact_details_current());
  EXPECT_THROW(take_snapshot(*sys), std::logic_error);
  sys->prepare();
  EXPECT_EQ(take_snapshot(*sys).contacts.size(), contacts);  // the same state: the same contacts
}

// The sweep clears a wall slot only where the last evaluation recorded a contact. A history written through
// mutable_wall_contacts (as a checkpoint restore does) into a slot without a contact must still be cleared
// by the next evaluation, or a later contact there would start from it. And a contact that opens leaves a
// cleared slot (history, force, overlap).
TEST(Advance, WallSlotsOfOpenContactsAreClearedEvenAfterARestore) {
  SystemSettings s;
  s.dt_s = 5e-6;
  s.container.floor = true;
  System sys(s);
  sys.add_particle(Vec3(0, 0, 0.99 * kRadius), Vec3(0.1, 0, 0), Vec3::Zero(), kRadius, test::kDensity);  // on the floor
  sys.add_particle(Vec3(0, 0, 0.01), Vec3::Zero(), Vec3::Zero(), kRadius, test::kDensity);               // above it
  sys.prepare();
  sys.step();  // a step's evaluation loads the sliding contact's history (prepare() only measures)
  const WallContacts& wc = sys.wall_contacts();
  ASSERT_GT(wc.overlap_m[WallContacts::Floor][0], 0);
  ASSERT_GT(wc.history[WallContacts::Floor].vec(0, 0).norm(), 0);
  sys.mutable_wall_contacts().history[WallContacts::Floor].vec(1, 0) = Vec3(1e-6, 0, 0);
  sys.step();
  EXPECT_EQ(wc.history[WallContacts::Floor].vec(1, 0), Vec3::Zero());
  // Lift particle 0 off the floor: its slot is cleared at the next evaluation.
  sys.particles().position[0].z() = 0.005;
  sys.particles().velocity[0].setZero();
  sys.step();
  EXPECT_EQ(wc.overlap_m[WallContacts::Floor][0], 0);
  EXPECT_EQ(wc.force[WallContacts::Floor][0], Vec3::Zero());
  EXPECT_EQ(wc.history[WallContacts::Floor].vec(0, 0), Vec3::Zero());
}

// Equal spheres: the pair loop then takes R_i + R_j, R*, sqrt(R*), m* and I once per neighbour build instead
// of per contact (System::EqualSpheres). It must be a pure shortcut: the same cloud of equal spheres, once
// alone and once with one more sphere of another radius far above it (which switches the shortcut off and
// touches nothing), gives bitwise the same trajectory for the cloud. Blocks of 64 keep the summation order of
// the first 512 particles the same in both.
TEST(Determinism, EqualSpheresShortcutGivesTheSameBits) {
  const ThreadedThresholds threaded(64);
  SystemSettings s = cloud_in_cylinder();
  s.particle_material.rolling_friction_m = 1e-5;
  s.contact.tangential_damping_ratio = 0.2;
  auto run = [&](bool odd_one) {
    auto sys = std::make_unique<System>(s);
    add_cloud(*sys, 8, Vec3(0, 0, 0.009), 0.5, 100.0, 3);
    if (odd_one) sys->add_particle(Vec3(0, 0, 0.05), Vec3::Zero(), Vec3::Zero(), 1.1 * kRadius, test::kDensity);
    sys->prepare();
    sys->advance(300);
    return sys;
  };
  const auto equal = run(false);
  const auto mixed = run(true);
  EXPECT_GT(equal->neighbors().builds(), 2u);
  EXPECT_EQ(mixed->neighbors().builds(), equal->neighbors().builds());
  const Particles& a = equal->particles();
  const Particles& b = mixed->particles();
  ASSERT_EQ(b.size(), a.size() + 1);
  expect_same_particle_bits(a, b, a.size());
  EXPECT_EQ(b.force.back(), b.mass.back() * s.gravity_m_s2);  // the odd one touched nothing
}

// The SIMD level (the contact kernel, step/contact_batch.hpp, and the lane kernels, step/simd_kernels.hpp) changes the
// speed, never the bits: the cloud in the cylinder, 300 steps at the baseline level and at every other level
// this CPU has, threaded, in blocks of 64. A level the CPU lacks is named in the output.
TEST(Determinism, SimdLevelGivesTheSameBits) {
  const ThreadedThresholds threaded(64);
  SystemSettings s = cloud_in_cylinder();
  s.particle_material.rolling_friction_m = 1e-5;
  s.contact.tangential_damping_ratio = 0.2;
  const SimdLevel saved = simd_level();
  auto run = [&](SimdLevel level) {
    set_simd_level(level);
    auto sys = std::make_unique<System>(s);
    add_cloud(*sys, 8, Vec3(0, 0, 0.009), 0.5, 100.0, 3);
    sys->prepare();
    sys->advance(300);
    return sys;
  };
  const auto baseline = run(SimdLevel::Baseline);
  EXPECT_GT(baseline->neighbors().builds(), 2u);
  int compared = 0;
  for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (level > best_simd_level()) {
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, not compared here\n", simd_level_name(level));
      continue;
    }
    SCOPED_TRACE(simd_level_name(level));
    const auto other = run(level);
    expect_same_particle_bits(baseline->particles(), other->particles(), baseline->particles().size());
    const NeighborList& a = baseline->neighbors();
    const NeighborList& b = other->neighbors();
    ASSERT_EQ(a.history.size(), b.history.size());
    ASSERT_EQ(a.history.values().size(), b.history.values().size());
    EXPECT_EQ(std::memcmp(a.history.data(), b.history.data(), a.history.values().size() * sizeof(double)), 0);
    ++compared;
  }
  set_simd_level(saved);
  if (compared == 0) GTEST_SKIP() << "this CPU has only the baseline level: nothing to compare it with";
}

// The block rule: n/8 rounded up, between 256 and the largest block (8192 by default).
TEST(Determinism, SweepBlocksAreAnEighthOfTheSystemBetween256And8192) {
  ASSERT_EQ(sweep_block_particles(), 8192u);
  EXPECT_EQ(sweep_block_for(1000), 256u);
  EXPECT_EQ(sweep_block_for(5000), 625u);
  EXPECT_EQ(sweep_block_for(10001), 1251u);
  EXPECT_EQ(sweep_block_for(45000), 5625u);
  EXPECT_EQ(sweep_block_for(80000), 8192u);
  const ThreadedThresholds threaded(64);
  EXPECT_EQ(sweep_block_for(45000), 64u);
  EXPECT_EQ(sweep_block_for(100), 64u);
}

TEST(Determinism, OneAndTwoThreadsBitwiseIdenticalInACylinder) {
  SystemSettings s;
  s.dt_s = 5e-6;
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 0.012;  // the 8x8 lattice (corners at 10.7 mm) fits inside; walls get hit
  expect_thread_independent(s, Vec3(0, 0, 0.009));
}

TEST(Determinism, OneAndTwoThreadsBitwiseIdenticalInAPeriodicBox) {
  SystemSettings s;
  s.dt_s = 5e-6;
  s.container.floor = true;
  s.container.side = SideWall::Periodic;
  s.container.set_period(Vec3(0.0172, 0.0172, 0));  // = 8 lattice spacings: pairs across the boundary
  expect_thread_independent(s, Vec3(0, 0, 0.009));
}

}  // namespace
}  // namespace dem
