// Laws own their state, and one registry (law/history.hpp, law/registry.hpp), shown with the test-only law of
// two history vectors (tests/two_spring_law.hpp, registered by its last line): the engine keeps both of its
// slots across steps, the law rotates each by its own rule, a renumbering that swaps a pair's sides treats
// each slot as the law declares, and a checkpoint round trip restores them. The registry: an unknown name
// is refused with the key, the value and the registered names; a combination off the whitelist runs the
// generic kernel, which agrees bitwise with the compiled one and with the reference stepper.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <unistd.h>
#include <string>

#include "dem_test_support.hpp"
#include "h5file.hpp"
#include "io/checkpoint.hpp"
#include "law/scales.hpp"
#include "step/contact_batch.hpp"
#include "step/reference_step.hpp"
#include "two_spring_law.hpp"

namespace dem {
namespace {

using test::kRadius;
using test::TwoSpringLaw;

// ---------------------------------------------------------------- kept across steps
// A sphere pressed 10 um into the floor slides along x at a constant u = 1e-4 m/s, without gravity: the
// floor's normal is fixed, so neither slot is rotated, and the closed forms of two_spring_law.hpp hold.
// The sphere is made so heavy (density 2.5e15 kg/m^3, m ~ 1e7 kg) that its velocity stays constant: the
// tangential force (k_t ~ 2e3 N/m times ~1e-7 m) changes u by F N dt / m ~ 1e-14 m/s, 1e-10 of u, and the
// normal force moves it by less than 1e-15 m; so 1e-9 relative covers that and the round-off of N sums.
TEST(LawState, BothSlotsOfTheTwoSpringLawAreKeptAcrossSteps) {
  SystemSettings s = test::free_space_settings();
  s.container.floor = true;
  s.dt_s = 1e-5;
  s.particle_material.sliding_friction = 0.5;
  s.wall_material = s.particle_material;
  s.contact.tangential = TwoSpringLaw::kName;
  System sys(s);
  EXPECT_EQ(sys.force_kernel(), ForceKernel::Generic);  // not on the whitelist
  const double u = 1e-4;
  sys.add_particle(Vec3(0, 0, kRadius - 1e-5), Vec3(u, 0, 0), Vec3::Zero(), kRadius, 2.5e15);
  sys.prepare();
  const int steps = 60;
  for (int k = 0; k < steps; ++k) sys.step();
  const HistoryStore& h = sys.wall_contacts().history[WallContacts::Floor];
  ASSERT_EQ(h.layout().vectors(), 2);
  ASSERT_FALSE(sys.wall_contacts().sliding[WallContacts::Floor][0]);  // the closed forms are for sticking
  const double dt = s.dt_s, tau = TwoSpringLaw::kRelaxationTime_s;
  const double spring = steps * u * dt;
  const double maxwell = u * tau * (1 - std::pow(1 - dt / tau, steps));
  ASSERT_GT(std::abs(spring - maxwell), 0.1 * spring);  // the two slots are told apart
  EXPECT_NEAR(h.vec(0, 0).x(), spring, 1e-9 * spring);
  EXPECT_NEAR(h.vec(0, 1).x(), maxwell, 1e-9 * maxwell);
  EXPECT_EQ(h.vec(0, 0).z(), 0.0);
  EXPECT_EQ(h.vec(0, 1).z(), 0.0);
}

// ---------------------------------------------------------------- rotated, each slot by its rule
// Both slots hold (3, 0, 4) x 1e-7 m in the old frame; the new normal is e_z and nothing moves (dt = 0).
// Slot 0 keeps its length, |(3, 0, 4)| = 5, along the projection e_x; slot 1 is projected: (3, 0, 0).
// Tolerance: a few ulps of 5e-7 m (ulp = 1e-22 m): one square root and one division.
TEST(LawState, EachSlotIsRotatedByItsOwnRule) {
  const ContactLaw<HertzViscoelastic, TwoSpringLaw, NoRolling> law{{0, 1.5}, {}, {}};
  Material m;
  m.sliding_friction = 0.5;
  const PairCoefficients c = mix(m, m, m);
  ContactInput in;
  in.overlap_m = 1e-6;
  in.normal = Vec3(0, 0, 1);
  in.radius_eff_m = 0.5 * kRadius;
  in.sqrt_radius_eff = std::sqrt(in.radius_eff_m);
  in.mass_eff_kg = 0.5 * test::sphere_mass();
  in.dt_s = 0;
  ContactHistory h;
  h.slot[0] = h.slot[1] = Vec3(3e-7, 0, 4e-7);
  law(c, in, h);
  EXPECT_NEAR(h.slot[0].x(), 5e-7, 4e-22);
  EXPECT_EQ(h.slot[0].z(), 0.0);
  EXPECT_NEAR(h.slot[1].x(), 3e-7, 4e-22);
  EXPECT_EQ(h.slot[1].z(), 0.0);
}

// ---------------------------------------------------------------- swapped on renumbering
// The rule of each slot, on a store of a Negate and a Keep slot: swap_sides negates one and keeps the other.
TEST(LawState, SwapSidesFollowsEachSlotsRule) {
  HistoryStore store(HistoryLayout{{{"relative", OnSwap::Negate}, {"symmetric", OnSwap::Keep}}});
  store.resize(2);
  store.vec(1, 0) = Vec3(1, -2, 3);
  store.vec(1, 1) = Vec3(4, 5, -6);
  store.swap_sides(1);
  EXPECT_EQ(Vec3(store.vec(1, 0)), Vec3(-1, 2, -3));
  EXPECT_EQ(Vec3(store.vec(1, 1)), Vec3(4, 5, -6));
  EXPECT_EQ(Vec3(store.vec(0, 0)), Vec3::Zero());  // the other contact untouched
}

// Four spheres in a row, every pair listed; the renumbering reverses them, so every pair (i, j) becomes
// (n-1-j, n-1-i) and is stored from the other side: each of the two-spring law's slots (both relative
// displacements, OnSwap::Negate) must come back negated, on the pair it belongs to.
TEST(LawState, RenumberingSwapsBothSlotsOfEachPair) {
  Particles p;
  for (int i = 0; i < 4; ++i) p.add(Vec3(1.5 * kRadius * i, 0, 0), Vec3::Zero(), Vec3::Zero(), kRadius, 2500);
  NeighborList nl;
  nl.set_history_layout(history_layout_of<TwoSpringLaw>());
  nl.build(p, Container{}, 10 * kRadius);
  ASSERT_EQ(nl.pair_count(), 6u);
  // A tag per pair and slot: (i, j, slot + 1).
  auto tag = [](std::uint32_t i, std::uint32_t j, int slot) { return Vec3(i, j, slot + 1); };
  for (std::uint32_t i = 0; i < 4; ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
      for (int s = 0; s < 2; ++s) nl.history.vec(k, s) = tag(i, nl.partner[k], s);
  nl.renumber({3, 2, 1, 0});
  for (std::uint32_t a = 0; a < 4; ++a)
    for (std::uint32_t k = nl.row_start[a]; k < nl.row_start[a + 1]; ++k) {
      const std::uint32_t b = nl.partner[k];
      // New pair (a, b), a < b, was old (3-b, 3-a).
      for (int s = 0; s < 2; ++s) EXPECT_EQ(Vec3(nl.history.vec(k, s)), -tag(3 - b, 3 - a, s));
    }
}

// ---------------------------------------------------------------- a checkpoint round trip
// A random packing in a cylinder on the floor with the two-spring law; after 80 steps its state is written
// (write_system_state, the checkpoint's System part) and read into a fresh System of the same settings:
// every history double comes back, and both systems then step to the same bits.
System packing(const SystemSettings& s, unsigned seed) {
  System sys(s);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double a = 2 * kRadius - 2e-6;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x)
      {
        const Vec3 jitter(unit(rng), unit(rng), unit(rng));
        const Vec3 velocity = 0.01 * Vec3(unit(rng), unit(rng), unit(rng));
        const Vec3 spin = 10.0 * Vec3(unit(rng), unit(rng), unit(rng));
        sys.add_particle(Vec3((x - 1) * a, (y - 1) * a, kRadius - 1e-6 + z * a) + 0.5e-6 * jitter, velocity, spin,
                         kRadius, test::kDensity);
      }
  sys.prepare();
  return sys;
}

SystemSettings cylinder_settings(const std::string& tangential) {
  SystemSettings s;
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = std::sqrt(2.0) * (2 * kRadius - 2e-6) + kRadius - 1e-6;
  s.contact.tangential = tangential;
  s.wall_material = s.particle_material;
  return s;
}

bool any_nonzero_slot(const HistoryStore& h, int slot) {
  for (std::size_t k = 0; k < h.size(); ++k)
    if (h.vec(k, slot).norm() > 0) return true;
  return false;
}

TEST(LawState, BothSlotsSurviveACheckpointRoundTrip) {
  const SystemSettings s = cylinder_settings(TwoSpringLaw::kName);
  System a = packing(s, 5);
  for (int k = 0; k < 80; ++k) a.step();
  ASSERT_TRUE(any_nonzero_slot(a.neighbors().history, 1));
  ASSERT_TRUE(any_nonzero_slot(a.wall_contacts().history[WallContacts::Floor], 1));
  ASSERT_TRUE(any_nonzero_slot(a.wall_contacts().history[WallContacts::Cylinder], 1));
  const std::string path = (std::filesystem::temp_directory_path() / "test_law_state_checkpoint.h5").string();
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group root = f.root();
    write_system_state(root, a);
  }
  System b(s);
  {
    h5::File f(path, h5::Mode::Read);
    read_system_state(f.root(), b);
  }
  EXPECT_EQ(b.neighbors().history.values(), a.neighbors().history.values());
  for (int w = 0; w < WallContacts::Count; ++w)
    EXPECT_EQ(b.wall_contacts().history[w].values(), a.wall_contacts().history[w].values());
  for (int k = 0; k < 40; ++k) a.step(), b.step();
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_EQ(a.particles().position[i], b.particles().position[i]);
    EXPECT_EQ(a.particles().angular_velocity[i], b.particles().angular_velocity[i]);
  }
  EXPECT_EQ(b.neighbors().history.values(), a.neighbors().history.values());

  // The same checkpoint read by a scene whose law has one slot: refused, naming the slots.
  System c(cylinder_settings("mindlin_deresiewicz"));
  try {
    h5::File f(path, h5::Mode::Read);
    read_system_state(f.root(), c);
    ADD_FAILURE() << "a checkpoint of two history slots was read by a law of one";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("tangential_displacement"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// The same round trip in a periodic box, taken while the state straddles a wrap: System wraps the positions
// only at a rebuild, so the checkpoint is written between two rebuilds at a step where a particle has drifted
// past x = L/2 (its stored position lies outside the box) and contacts act through the boundary (their
// minimum image is not the raw difference). The resumed System must rebuild at the same steps, wrap the same
// positions and so step to the same bits as the uninterrupted one (what `dem run --resume` relies on, tested
// end to end only for the cylinder). The paper's law (Mindlin friction, rolling friction) with histories.
TEST(Checkpoint, APeriodicRoundTripAcrossAWrapStepsToTheSameBits) {
  SystemSettings s;
  s.gravity_m_s2 = Vec3::Zero();
  s.container.floor = false;
  s.container.side = SideWall::Periodic;
  const double a = 2 * kRadius - 2e-6;  // lattice spacing: every neighbour pressed 2 um
  const int per_side = 4;
  s.container.set_period(Vec3(per_side * a, per_side * a, 0));
  const double L = per_side * a;
  System sys(s);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < per_side; ++y)
      for (int x = 0; x < per_side; ++x) {
        const Vec3 velocity = Vec3(0.05, 0.02, 0) + 0.01 * Vec3(unit(rng), unit(rng), unit(rng));
        sys.add_particle(Vec3((x + 0.5) * a - 0.5 * L, (y + 0.5) * a - 0.5 * L, z * a) +
                             0.5e-6 * Vec3(unit(rng), unit(rng), unit(rng)),
                         velocity, 10.0 * Vec3(unit(rng), unit(rng), unit(rng)), kRadius, test::kDensity);
      }
  sys.prepare();
  // The first particle outside the box in x or y, or -1.
  auto outside = [&](const System& q) {
    for (std::size_t i = 0; i < q.particles().size(); ++i) {
      const Vec3& x = q.particles().position[i];
      if (x.x() >= 0.5 * L || x.y() >= 0.5 * L) return static_cast<long>(i);
    }
    return -1L;
  };
  auto contacts_through_the_boundary = [&](const System& q) {
    const NeighborList& nl = q.neighbors();
    std::size_t n = 0;
    for (std::uint32_t i = 0; i + 1 < nl.row_start.size(); ++i)
      for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
        const Vec3 raw = q.particles().position[nl.partner[k]] - q.particles().position[i];
        n += q.pair_forces().in_contact[k] && (raw - q.container().minimum_image(raw)).norm() > 0.5 * L;
      }
    return n;
  };
  // Step until a particle has left the box since the last rebuild.
  int steps = 0;
  while (outside(sys) < 0 && steps < 4000) sys.step(), ++steps;
  const long crossed = outside(sys);
  ASSERT_GE(crossed, 0) << "no particle drifted past the edge";
  const double crossed_at = sys.particles().position[static_cast<std::size_t>(crossed)].x();
  ASSERT_GT(contacts_through_the_boundary(sys), 10u);
  ASSERT_TRUE(any_nonzero_slot(sys.neighbors().history, 0));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("test_periodic_checkpoint-" + std::to_string(::getpid()) + ".h5")).string();
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group root = f.root();
    write_system_state(root, sys);
  }
  System resumed(s);
  {
    h5::File f(path, h5::Mode::Read);
    read_system_state(f.root(), resumed);
  }
  std::filesystem::remove(path);
  resumed.set_clock(sys.time_s(), sys.step_count());
  const std::size_t builds = sys.neighbors().builds(), resumed_builds = resumed.neighbors().builds();
  for (int k = 0; k < 400; ++k) sys.step(), resumed.step();
  EXPECT_GT(sys.neighbors().builds(), builds + 1);  // rebuilt after the checkpoint, more than once
  // and wrapped there: the particle that had crossed x = L/2 or y = L/2 lies inside again
  const Vec3& now = sys.particles().position[static_cast<std::size_t>(crossed)];
  EXPECT_TRUE(now.x() < 0.5 * L && now.y() < 0.5 * L) << now.transpose() << " (was at x = " << crossed_at << ")";
  EXPECT_EQ(resumed.neighbors().builds() - resumed_builds, sys.neighbors().builds() - builds);
  for (std::size_t i = 0; i < sys.particles().size(); ++i) {
    EXPECT_EQ(sys.particles().position[i], resumed.particles().position[i]) << "particle " << i;
    EXPECT_EQ(sys.particles().velocity[i], resumed.particles().velocity[i]) << "particle " << i;
    EXPECT_EQ(sys.particles().angular_velocity[i], resumed.particles().angular_velocity[i]) << "particle " << i;
  }
  EXPECT_EQ(sys.neighbors().partner, resumed.neighbors().partner);
  EXPECT_EQ(sys.neighbors().history.values(), resumed.neighbors().history.values());
}

// ---------------------------------------------------------------- the registry
// A checkpoint whose datasets do not fit its own particles (one edited, or not written by this program) is
// refused with the dataset, its length and the length expected, not read past the ends of its arrays: the
// System state of the round trip above, with one dataset at a time overwritten by a wrong one.
TEST(Checkpoint, ADatasetThatDoesNotFitTheParticlesIsRefusedNamingIt) {
  const SystemSettings s = cylinder_settings("mindlin_deresiewicz");
  System a = packing(s, 5);
  for (int k = 0; k < 20; ++k) a.step();
  const std::size_t n = a.particles().size();
  ASSERT_GT(a.neighbors().pair_count(), 0u);
  const std::string path = (std::filesystem::temp_directory_path() / "test_checkpoint_sizes.h5").string();
  // Writes a's state, lets `spoil` overwrite datasets, reads it into a fresh System: the error, or "".
  auto read_spoilt = [&](const std::function<void(h5::Group& root)>& spoil) {
    {
      h5::File f(path, h5::Mode::Truncate);
      h5::Group root = f.root();
      write_system_state(root, a);
      spoil(root);
    }
    System b(s);
    try {
      h5::File f(path, h5::Mode::Read);
      read_system_state(f.root(), b);
    } catch (const SimulationError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto contains = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  EXPECT_EQ(read_spoilt([](h5::Group&) {}), "");  // unspoilt: read as written
  // One particle's velocity short.
  std::string e = read_spoilt([&](h5::Group& root) {
    root.open_group("particles").write("velocity", std::vector<double>(3 * (n - 1), 0.0), n - 1, 3);
  });
  EXPECT_TRUE(contains(e, "'/particles/velocity' has " + std::to_string(3 * (n - 1)) + " values, expected " +
                              std::to_string(3 * n)))
      << e;
  // The masses of one particle more.
  e = read_spoilt([&](h5::Group& root) { root.open_group("particles").write("mass", std::vector<double>(n + 1, 1.0)); });
  EXPECT_TRUE(contains(e, "'/particles/mass' has " + std::to_string(n + 1) + " values, expected " + std::to_string(n)))
      << e;
  // A partner that is no particle.
  e = read_spoilt([&](h5::Group& root) {
    std::vector<std::int64_t> partners(a.neighbors().partner.begin(), a.neighbors().partner.end());
    partners.back() = static_cast<std::int64_t>(n) + 5;
    root.open_group("neighbors").write("partner", partners);
  });
  EXPECT_TRUE(contains(e, "/neighbors/partner[" + std::to_string(a.neighbors().pair_count() - 1) + "] = " +
                              std::to_string(n + 5)))
      << e;
  // A particle paired with itself (its own index in its row: the rows list each pair once, at its lower index,
  // so a partner is above the row's particle). The mutation audit (docs/physics.md §13) found this bound untested:
  // a check of j < i in place of j <= i let the self-pair through.
  {
    const std::size_t k = a.neighbors().pair_count() - 1;
    std::size_t row = 0;
    while (a.neighbors().row_start[row + 1] <= k) ++row;
    e = read_spoilt([&](h5::Group& root) {
      std::vector<std::int64_t> partners(a.neighbors().partner.begin(), a.neighbors().partner.end());
      partners[k] = static_cast<std::int64_t>(row);
      root.open_group("neighbors").write("partner", partners);
    });
    EXPECT_TRUE(contains(e, "/neighbors/partner[" + std::to_string(k) + "] = " + std::to_string(row) +
                                " in the row of particle " + std::to_string(row) + ", expected a particle index in (" +
                                std::to_string(row) + ", " + std::to_string(n) + ")"))
        << e;
  }
  // Rows for one particle fewer.
  e = read_spoilt([&](h5::Group& root) {
    std::vector<std::int64_t> rows(a.neighbors().row_start.begin(), a.neighbors().row_start.end() - 1);
    root.open_group("neighbors").write("row_start", rows);
  });
  EXPECT_TRUE(contains(e, "/neighbors/row_start has " + std::to_string(n) + " entries, expected " +
                              std::to_string(n + 1)))
      << e;
  std::filesystem::remove(path);
}

// A normal law registered from outside the engine: Hertz with a dashpot of a fixed damping ratio,
// F = k_H delta^{3/2} + 2 zeta sqrt(k_n m*) d(delta)/dt with k_n = (3/2) k_H sqrt(delta). The time-step bound
// must take its damping from it, as from the built-in laws.
struct FixedRatioHertz {
  static constexpr const char* kName = "test_fixed_ratio_hertz";
  static constexpr double kRatio = 0.5;
  static FixedRatioHertz from_settings(const ContactModelSettings&) { return {}; }
  double damping_ratio(double /*normal_omega_rad_s*/) const { return kRatio; }
  NormalForce operator()(const PairCoefficients& c, const LawInput& in, double overlap_rate) const {
    const double k = hertz_constant_from_sqrt(c, in.sqrt_radius_eff);
    const double stiffness = 1.5 * k * std::sqrt(in.overlap_m);
    NormalForce f;
    f.elastic_N = k * in.overlap_m * std::sqrt(in.overlap_m);
    f.total_N = f.elastic_N + 2 * kRatio * std::sqrt(stiffness * in.mass_eff_kg) * overlap_rate;
    return f;
  }
};
const bool kFixedRatioHertzRegistered = register_normal_law<FixedRatioHertz>();

// The damping ratio the time-step bound uses (contact_mode_bound, law/scales.hpp) is each normal law's own,
// c / (2 sqrt(k_n m*)), with k_n = dF/d(delta) and c = dF/d(rate) taken from the law's force by finite
// differences: for every registered law, the test's included (which the bound once replaced by the
// viscoelastic law's p A omega_n / 3, as it did for any law but the restitution one).
TEST(LawRegistry, TheStepBoundTakesEachNormalLawsOwnDampingRatio) {
  ASSERT_TRUE(kFixedRatioHertzRegistered);
  const PairCoefficients c = mix(Material{}, Material{}, Material{});
  const double reff = 0.5 * kRadius, meff = 0.5 * test::sphere_mass();
  const double overlap = 1e-6;  // m, a resting contact's order (docs/physics.md §3)
  bool saw_test_law = false;
  for (const NormalLawEntry& entry : normal_laws()) {
    ContactModelSettings s;  // the defaults: A = 2e-5 s, p = 3/2, e = 0.7
    s.normal = entry.name;
    const auto law = entry.make(s);
    auto force = [&](double delta, double rate) {
      LawInput in;
      in.overlap_m = delta;
      in.radius_eff_m = reff;
      in.sqrt_radius_eff = std::sqrt(reff);
      in.mass_eff_kg = meff;
      return law->force(c, in, rate).total_N;
    };
    // Central differences; h = 1e-4 delta: the relative error of the stiffness is ~h^2/delta^2 = 1e-8 for
    // delta^{3/2} and delta^{1/2} terms, and the force is linear in the rate (a rate of 1 mm/s keeps every
    // law's force positive, so none is clamped).
    const double h = 1e-4 * overlap, rate = 1e-3;
    const double stiffness = (force(overlap + h, 0) - force(overlap - h, 0)) / (2 * h);
    const double dashpot = (force(overlap, rate) - force(overlap, -rate)) / (2 * rate);
    const double expected = dashpot / (2 * std::sqrt(stiffness * meff));
    const ContactModeBound bound = contact_mode_bound(c, reff, meff, overlap, s);
    // 1e-6: the finite differences' error (above) with room for round-off in differences of ~1e-4 N forces.
    EXPECT_NEAR(bound.normal_damping_ratio / expected, 1.0, 1e-6) << entry.name;
    saw_test_law = saw_test_law || entry.name == FixedRatioHertz::kName;
  }
  EXPECT_TRUE(saw_test_law);
}

// The tangential mode the step bound uses (contact_mode_bound) is each tangential law's own, k_t = dF_t/d(delta_t)
// and its dashpot c, on the sticking mode's mass m*/3.5 (the slip turns the spheres too, law/scales.hpp):
// omega_t = sqrt(3.5 k_t/m*) and zeta_t = c / (2 sqrt(k_t m*/3.5)), taken from the law's force for a slip u from
// an empty history: one
// evaluation moves the history by u dt, so F_t = -(k_t u dt + c u), and two steps dt tell k_t from c. For
// every registered law, the test's two-spring law included (two springs in parallel, 2 k_t, undamped: the
// bound once took 8 G* sqrt(R* delta) and the scene's gamma_t for any law).
TEST(LawRegistry, TheStepBoundTakesEachTangentialLawsOwnStiffnessAndDamping) {
  ASSERT_TRUE(test::kTwoSpringLawRegistered);
  Material m;
  m.sliding_friction = 0.5;
  const PairCoefficients c = mix(m, m, m);
  const double reff = 0.5 * kRadius, meff = 0.5 * test::sphere_mass();
  const double overlap = 1e-6;  // m, a resting contact's order (docs/physics.md §3)
  const double k_hertz = hertz_constant(c, reff);
  NormalForce fn;
  fn.elastic_N = fn.total_N = k_hertz * overlap * std::sqrt(overlap);
  bool saw_test_law = false;
  for (const TangentialLawEntry& entry : tangential_laws()) {
    for (const double gamma_t : {0.0, 0.3}) {
      ContactModelSettings s;
      s.tangential = entry.name;
      s.tangential_damping_ratio = gamma_t;
      const auto law = entry.make(s);
      const double u = 1e-8;  // m/s along x, in the tangent plane of the normal z
      auto force = [&](double dt) {
        LawInput in;
        in.overlap_m = overlap;
        in.radius_eff_m = reff;
        in.sqrt_radius_eff = std::sqrt(reff);
        in.mass_eff_kg = meff;
        in.dt_s = dt;
        const PlainVec3 slip(u, 0, 0);
        PlainVec3 history[kMaxHistoryVectors]{};
        bool sliding = false;
        law->advance(in, slip, history);
        const PlainVec3 f = law->force(c, in, fn, slip, history, sliding);
        EXPECT_FALSE(sliding) << entry.name;  // the difference is of the sticking force
        return f.x;
      };
      // u dt = 1e-13 and 2e-13 m, ~1e-6 of the Mindlin-Deresiewicz law's delta_t,max (~1e-7 m here): its
      // force 1 - (1 - x)^{3/2} departs from the initial slope by ~x/4 ~ 3e-7 relative, and its dashpot,
      // which goes with the tangent stiffness as x^{1/4}, by c u x/4 between the two steps, c u/(4 k_t
      // delta_t,max) ~ 1e-6 of the spring's difference at this small u; the linear laws are exact. 1e-5 covers
      // both with the round-off of the differences.
      const double dt = 1e-5;
      const double f1 = force(dt), f2 = force(2 * dt);
      const double stiffness = -(f2 - f1) / (u * dt);
      const double dashpot = -f1 / u - stiffness * dt;
      const double zeta = dashpot / (2 * std::sqrt(stiffness * meff / 3.5));
      const ContactModeBound bound = contact_mode_bound(c, reff, meff, overlap, s);
      EXPECT_NEAR(bound.tangential_stiffness_N_m / stiffness, 1.0, 1e-5) << entry.name << ", gamma_t " << gamma_t;
      EXPECT_NEAR(bound.tangential_omega_rad_s / std::sqrt(3.5 * stiffness / meff), 1.0, 1e-5)
          << entry.name << ", gamma_t " << gamma_t;
      EXPECT_NEAR(bound.tangential_damping_ratio, zeta, 1e-5) << entry.name << ", gamma_t " << gamma_t;
    }
    saw_test_law = saw_test_law || entry.name == TwoSpringLaw::kName;
  }
  EXPECT_TRUE(saw_test_law);
}

TEST(LawRegistry, AMisspeltLawNamesTheKeyTheValueAndTheRegisteredNames) {
  SystemSettings s;
  s.contact.tangential = "mindlin_deresiewitz";
  try {
    System sys(s);
    ADD_FAILURE() << "a misspelt law was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("contact.tangential.model"), std::string::npos) << what;
    EXPECT_NE(what.find("'mindlin_deresiewitz'"), std::string::npos) << what;
    for (const std::string& name : tangential_law_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
  // And a correct name is accepted (the check above is not an error for every name).
  s.contact.tangential = "linear_spring";
  EXPECT_NO_THROW(System{s});
}

TEST(LawRegistry, TheTestLawIsRegisteredBesideTheBuiltInOnes) {
  const std::vector<std::string> names = tangential_law_names();
  EXPECT_NE(std::find(names.begin(), names.end(), TwoSpringLaw::kName), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "mindlin_deresiewicz"), names.end());
  EXPECT_THROW(register_tangential_law<TwoSpringLaw>(), std::logic_error);  // a name is registered once
}

// The whitelist: the study's combination is compiled, one off the list is generic.
TEST(LawRegistry, WhitelistedCombinationsAreCompiledOthersGeneric) {
  SystemSettings s;  // viscoelastic + mindlin_deresiewicz + own_omega: the study's
  EXPECT_EQ(System(s).force_kernel(), ForceKernel::Compiled);
  s.contact.normal = "restitution";
  EXPECT_EQ(System(s).force_kernel(), ForceKernel::Generic);
  s.contact.generic_kernel = true;
  s.contact.normal = "viscoelastic";
  EXPECT_EQ(System(s).force_kernel(), ForceKernel::Generic);
}

// The generic kernel against the compiled one on a whitelisted combination (forced generic): the same
// arithmetic in the same order, so the same bits over a run with sliding, rolling and wall contacts, for
// the study's law and the LIGGGHTS-compatible one.
void expect_generic_is_compiled(SystemSettings s) {
  System compiled = packing(s, 9);
  s.contact.generic_kernel = true;
  System generic = packing(s, 9);
  ASSERT_EQ(compiled.force_kernel(), ForceKernel::Compiled);
  ASSERT_EQ(generic.force_kernel(), ForceKernel::Generic);
  long sliding = 0;
  for (int k = 0; k < 200; ++k) {
    compiled.step(), generic.step();
    for (std::size_t q = 0; q < compiled.pair_forces().in_contact.size(); ++q)
      sliding += compiled.pair_forces().in_contact[q] && compiled.pair_forces().sliding[q];
  }
  EXPECT_GT(sliding, 0);
  for (std::size_t i = 0; i < compiled.particles().size(); ++i) {
    SCOPED_TRACE("particle " + std::to_string(i));
    EXPECT_EQ(compiled.particles().position[i], generic.particles().position[i]);
    EXPECT_EQ(compiled.particles().velocity[i], generic.particles().velocity[i]);
    EXPECT_EQ(compiled.particles().angular_velocity[i], generic.particles().angular_velocity[i]);
  }
  EXPECT_EQ(compiled.neighbors().history.values(), generic.neighbors().history.values());
}

// The study's law runs two compilations: without tangential damping (gamma_t = 0, the study's scenes: the
// undamped kernel, law/contact_law.hpp MindlinDeresiewiczModel<false>) and with it. Both against the generic
// kernel, which evaluates the registered (damped) law, at every SIMD level this CPU has: the undamped kernel
// must give the general law's bits at gamma_t = 0 over a whole run, walls and rolling included.
TEST(LawRegistry, GenericKernelIsBitwiseTheCompiledOneForTheStudysLaw) {
  const SimdLevel best = best_simd_level();
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (level > best) {
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, not tested here\n", simd_level_name(level));
      continue;
    }
    set_simd_level(level);
    for (double damping : {0.0, 0.3}) {
      SCOPED_TRACE(std::string(simd_level_name(level)) + ", damping " + std::to_string(damping));
      SystemSettings s = cylinder_settings("mindlin_deresiewicz");
      s.contact.tangential_damping_ratio = damping;
      s.particle_material.rolling_friction_m = 1e-5;
      s.wall_material = s.particle_material;
      expect_generic_is_compiled(s);
    }
  }
  set_simd_level(best);
}
TEST(LawRegistry, GenericKernelIsBitwiseTheCompiledOneForTheLiggghtsLaw) {
  SystemSettings s = cylinder_settings("linear_spring");
  s.contact.normal = "restitution";
  s.contact.restitution = 0.6;
  s.contact.tangential_damping_ratio = 0.2;
  s.contact.rolling = "relative_omega";
  s.particle_material.rolling_friction_m = 1e-5;
  s.wall_material = s.particle_material;
  expect_generic_is_compiled(s);
}

// The kernel follows the three model names, never a friction value (docs/scene.md, under container): without
// sliding friction on particles and walls, a scene naming linear_spring runs the generic kernel and one naming
// mindlin_deresiewicz the compiled one, though neither has a tangential force. That is only speed: the tangential
// force (and its history) is computed and selected to 0 where the friction is 0 (law/contact_law.hpp
// evaluate_advanced), so the two give the same bits, rolling resistance and walls included. A friction sweep through
// 0 thus keeps its law and kernel, and the name a scene states is the law it runs.
TEST(LawRegistry, WithoutSlidingFrictionTheTangentialModelPicksTheKernelButNoBit) {
  SystemSettings md = cylinder_settings("mindlin_deresiewicz");
  md.particle_material.sliding_friction = 0.0;
  md.particle_material.rolling_friction_m = 1e-5;
  md.wall_material = md.particle_material;
  SystemSettings ls = md;
  ls.contact.tangential = "linear_spring";
  System compiled = packing(md, 5), generic = packing(ls, 5);
  ASSERT_EQ(compiled.force_kernel(), ForceKernel::Compiled);
  ASSERT_EQ(generic.force_kernel(), ForceKernel::Generic);
  EXPECT_NE(compiled.force_model_name(), generic.force_model_name());  // the names say which law the scene named
  long contacts = 0;
  for (int k = 0; k < 200; ++k) {
    compiled.step(), generic.step();
    for (std::size_t q = 0; q < compiled.pair_forces().in_contact.size(); ++q) contacts += compiled.pair_forces().in_contact[q];
  }
  EXPECT_GT(contacts, 0);
  for (std::size_t i = 0; i < compiled.particles().size(); ++i) {
    SCOPED_TRACE("particle " + std::to_string(i));
    EXPECT_EQ(compiled.particles().position[i], generic.particles().position[i]);
    EXPECT_EQ(compiled.particles().velocity[i], generic.particles().velocity[i]);
    EXPECT_EQ(compiled.particles().angular_velocity[i], generic.particles().angular_velocity[i]);
  }
  // With friction the two tangential laws differ: the same comparison tells them apart (the test can fail).
  md.particle_material.sliding_friction = ls.particle_material.sliding_friction = 0.5;
  md.wall_material = md.particle_material;
  ls.wall_material = ls.particle_material;
  System a = packing(md, 5), b = packing(ls, 5);
  for (int k = 0; k < 200; ++k) a.step(), b.step();
  bool differ = false;
  for (std::size_t i = 0; i < a.particles().size(); ++i) differ |= a.particles().velocity[i] != b.particles().velocity[i];
  EXPECT_TRUE(differ);
}

// Combinations off the whitelist (the generic kernel) against the reference stepper: one sweep block (27
// particles), so the same operations in the same order: bitwise over 200 steps, neighbour rebuilds included.
void expect_generic_is_reference(const SystemSettings& s) {
  System fast = packing(s, 3);
  ASSERT_EQ(fast.force_kernel(), ForceKernel::Generic);
  ReferenceState reference = reference_state_of(fast);
  for (int k = 0; k < 200; ++k) {
    fast.step();
    reference_step(reference, fast.settings());
  }
  for (std::size_t i = 0; i < fast.particles().size(); ++i) {
    SCOPED_TRACE("particle " + std::to_string(i));
    EXPECT_EQ(fast.particles().position[i], reference.particles.position[i]);
    EXPECT_EQ(fast.particles().velocity[i], reference.particles.velocity[i]);
    EXPECT_EQ(fast.particles().angular_velocity[i], reference.particles.angular_velocity[i]);
  }
  // The reference's histories of the floor contacts, slot by slot.
  const HistoryStore& floor = fast.wall_contacts().history[WallContacts::Floor];
  for (std::size_t i = 0; i < floor.size(); ++i)
    for (int slot = 0; slot < floor.layout().vectors(); ++slot)
      EXPECT_EQ(Vec3(floor.vec(i, slot)), reference.floor_history[i].slot[slot]);
}

TEST(LawRegistry, AnUnlistedCombinationIsBitwiseTheReferenceStepper) {
  SystemSettings s = cylinder_settings("linear_spring");  // viscoelastic + linear_spring + own_omega
  s.particle_material.rolling_friction_m = 1e-5;
  s.wall_material = s.particle_material;
  expect_generic_is_reference(s);
}
TEST(LawRegistry, TheTwoSpringLawIsBitwiseTheReferenceStepper) {
  expect_generic_is_reference(cylinder_settings(TwoSpringLaw::kName));
}

}  // namespace
}  // namespace dem
