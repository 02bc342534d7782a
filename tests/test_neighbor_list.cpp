// Unit tests of the neighbour search: the cell-grid Verlet list equals brute force (minimum image) on random
// configurations, open and periodic, and contact histories survive rebuilds keyed by the particle pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "search/neighbor_list.hpp"
#include "step/contact_batch.hpp"
#include "step/simd_kernels.hpp"

namespace dem {
namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet list_pairs(const NeighborList& nl) {
  PairSet out;
  for (std::uint32_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      EXPECT_GT(nl.partner[k], i);
      out.emplace(i, nl.partner[k]);
    }
  return out;
}

// Random polydisperse spheres in a box [lo, hi]^3 (overlaps allowed: the list does not care).
Particles random_particles(std::mt19937_64& rng, std::size_t n, const Vec3& lo, const Vec3& hi, double r_min,
                           double r_max) {
  Particles p;
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x;
    for (int a = 0; a < 3; ++a) x[a] = lo[a] + (hi[a] - lo[a]) * u(rng);
    p.add(x, Vec3::Zero(), Vec3::Zero(), r_min + (r_max - r_min) * u(rng), 2500);
  }
  return p;
}

// pair_row names the row of every pair (the force sweep's AVX-512 pair test runs over pairs, not rows).
void expect_pair_rows(const NeighborList& nl) {
  ASSERT_EQ(nl.pair_row.size(), nl.pair_count());
  for (std::uint32_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) EXPECT_EQ(nl.pair_row[k], i) << "pair " << k;
}

void expect_matches_brute_force(const Particles& p, const Container& c, double skin) {
  NeighborList nl;
  nl.build(p, c, skin);
  const auto brute = brute_force_pairs(p, c, skin);
  const PairSet expected(brute.begin(), brute.end());
  const PairSet got = list_pairs(nl);
  EXPECT_EQ(got.size(), nl.pair_count()) << "duplicate pairs in the list";
  EXPECT_EQ(got, expected);
  // Reverse index: every pair appears once under its partner, in ascending pair order.
  std::size_t reverse_total = 0;
  for (std::size_t j = 0; j + 1 < nl.reverse_start.size(); ++j)
    for (std::uint32_t r = nl.reverse_start[j]; r < nl.reverse_start[j + 1]; ++r) {
      EXPECT_EQ(nl.partner[nl.reverse_pair[r]], j);
      if (r > nl.reverse_start[j]) {
        EXPECT_LT(nl.reverse_pair[r - 1], nl.reverse_pair[r]);
      }
      ++reverse_total;
    }
  EXPECT_EQ(reverse_total, nl.pair_count());
  expect_pair_rows(nl);
}

// The rows of the pairs follow a restore (a checkpoint) and a renumbering of the particles.
TEST(NeighborList, PairRowsFollowARestoreAndARenumbering) {
  std::mt19937_64 rng(99);
  const Particles p = random_particles(rng, 300, Vec3(-0.006, -0.006, 0), Vec3(0.006, 0.006, 0.012), 0.8e-3, 1.2e-3);
  NeighborList built;
  built.build(p, Container{}, 2e-4);
  ASSERT_GT(built.pair_count(), 600u);  // a dense cloud: rows of several pairs
  expect_pair_rows(built);
  NeighborList restored;
  restored.restore(built.row_start, built.partner, built.history, built.reference_positions(), 2e-4);
  expect_pair_rows(restored);
  EXPECT_EQ(restored.pair_row, built.pair_row);
  std::vector<std::uint32_t> new_index(p.size());
  for (std::uint32_t q = 0; q < new_index.size(); ++q) new_index[q] = q;
  std::shuffle(new_index.begin(), new_index.end(), rng);
  built.renumber(new_index);
  expect_pair_rows(built);
  EXPECT_NE(restored.pair_row, built.pair_row);  // the renumbering moved the pairs to other rows
}

// A restore that is refused leaves the list as it was: the checks come before anything is taken (the rows and
// partners were moved in before the histories' slots were checked, so a refused checkpoint left the list
// with another list's rows and its own histories), and arrays that would index past the particles (a
// partner out of range, rows that go down) are refused, not taken.
TEST(NeighborList, ARefusedRestoreLeavesTheListAsItWas) {
  std::mt19937_64 rng(7);
  const Particles p = random_particles(rng, 300, Vec3(-0.006, -0.006, 0), Vec3(0.006, 0.006, 0.012), 0.8e-3, 1.2e-3);
  NeighborList nl;
  nl.set_history_layout(HistoryLayout{{{"only", OnSwap::Negate}}});
  nl.build(p, Container{}, 2e-4);
  ASSERT_GT(nl.pair_count(), 100u);
  const NeighborList before = nl;
  auto expect_unchanged = [&](const char* what) {
    EXPECT_EQ(nl.row_start, before.row_start) << what;
    EXPECT_EQ(nl.partner, before.partner) << what;
    EXPECT_EQ(nl.pair_row, before.pair_row) << what;
    EXPECT_EQ(nl.reverse_start, before.reverse_start) << what;
    EXPECT_EQ(nl.reverse_pair, before.reverse_pair) << what;
    EXPECT_EQ(nl.history.size(), before.history.size()) << what;
    EXPECT_TRUE(nl.history.layout() == before.history.layout()) << what;
    EXPECT_EQ(nl.reference_positions(), before.reference_positions()) << what;
    EXPECT_EQ(nl.skin_m(), before.skin_m()) << what;
    EXPECT_EQ(nl.version(), before.version()) << what;
  };
  // Another list's arrays, of another law's slots.
  const Particles q = random_particles(rng, 200, Vec3(-0.005, -0.005, 0), Vec3(0.005, 0.005, 0.01), 0.8e-3, 1.2e-3);
  NeighborList other;
  other.set_history_layout(HistoryLayout{{{"first", OnSwap::Negate}, {"second", OnSwap::Keep}}});
  other.build(q, Container{}, 3e-4);
  ASSERT_NE(other.row_start, nl.row_start);
  EXPECT_THROW(nl.restore(other.row_start, other.partner, other.history, other.reference_positions(), 3e-4),
               std::invalid_argument);
  expect_unchanged("histories of other slots");
  // A partner past the last particle, and one below its row.
  for (const std::uint32_t bad : {static_cast<std::uint32_t>(p.size()), 0u}) {
    std::vector<std::uint32_t> partners = nl.partner;
    partners.back() = bad;
    EXPECT_THROW(nl.restore(nl.row_start, partners, nl.history, nl.reference_positions(), 2e-4), std::invalid_argument)
        << "partner " << bad;
    expect_unchanged("a partner out of range");
  }
  // Rows that go down (their sizes still add up).
  std::vector<std::uint32_t> rows = nl.row_start;
  rows[1] = rows[2] + 1;  // row 1 starts past where row 2 starts
  EXPECT_THROW(nl.restore(rows, nl.partner, nl.history, nl.reference_positions(), 2e-4), std::invalid_argument);
  expect_unchanged("rows that go down");
  // And the same arrays are taken (the checks refuse only what is wrong).
  nl.restore(before.row_start, before.partner, before.history, before.reference_positions(), 2e-4);
  EXPECT_EQ(nl.pair_row, before.pair_row);
}

TEST(NeighborList, OpenRandomConfigurationsEqualBruteForce) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 5; ++trial) {
    const Particles p = random_particles(rng, 400, Vec3(-0.01, -0.01, 0), Vec3(0.01, 0.01, 0.03), 0.8e-3, 1.2e-3);
    expect_matches_brute_force(p, Container{}, 2e-4);
  }
  // A sparse cloud with a far outlier (exercises the cell enlargement) and a flat layer (one cell in z).
  Particles sparse = random_particles(rng, 50, Vec3(-0.005, -0.005, 0), Vec3(0.005, 0.005, 0.005), 1e-3, 1e-3);
  sparse.add(Vec3(10, -10, 5), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500);
  expect_matches_brute_force(sparse, Container{}, 2e-4);
  const Particles flat = random_particles(rng, 300, Vec3(-0.02, -0.02, 0.001), Vec3(0.02, 0.02, 0.001), 1e-3, 1e-3);
  expect_matches_brute_force(flat, Container{}, 2e-4);
}

TEST(NeighborList, PeriodicRandomConfigurationsEqualBruteForce) {
  std::mt19937_64 rng(777);
  // Periodic x/y (the validation column). Cells are >= d_max + skin = 2.4 mm wide, so the sides give 2
  // cells (6 mm: a neighbour cell would be visited twice without de-duplication), 3, 8 and 16 cells.
  // Positions spill past the box by up to L/4 to check that the list wraps them itself (System wraps
  // only at rebuilds). All sides exceed 2 (d_max + skin), where minimum image is unambiguous.
  for (double side : {0.006, 0.008, 0.02, 0.04}) {
    Container c;
    c.side = SideWall::Periodic;
    c.floor = true;
    c.set_period(Vec3(side, side, 0));
    for (int trial = 0; trial < 3; ++trial) {
      const Particles p = random_particles(rng, 300, Vec3(-0.75 * side, -0.75 * side, 0),
                                           Vec3(0.75 * side, 0.75 * side, 0.02), 0.9e-3, 1.1e-3);
      expect_matches_brute_force(p, c, 2e-4);
    }
  }
  // Fully periodic (x, y and z), e.g. the cloud of the conservation tests.
  Container c;
  c.side = SideWall::Periodic;
  c.set_period(Vec3(0.015, 0.02, 0.0125));
  const Particles p = random_particles(rng, 250, Vec3(-0.0075, -0.01, -0.00625), Vec3(0.0075, 0.01, 0.00625),
                                       1e-3, 1e-3);
  expect_matches_brute_force(p, c, 2e-4);
}

// Boxes below what a scene accepts (container.box > 2 (d_max + skin), docs/scene.md): sides under twice the
// reach, under one cell (d_max + skin: the grid has a single cell along that side, so every particle is a
// candidate of every other), and under one diameter. The list still holds each pair once, exactly the pairs
// within reach by the minimum image (brute force), and never a particle paired with itself: the search is
// not what the scene's bound protects (that is the physics: below 2 d a pair can touch through two images).
TEST(NeighborList, BoxesSmallerThanTheSceneAllowsStillGiveTheMinimumImagePairs) {
  std::mt19937_64 rng(91);
  const double r_min = 0.8e-3, r_max = 1.2e-3, skin = 2e-4;
  const double reach = 2 * r_max + skin;  // the cell size
  for (const double f : {1.9, 1.01, 0.99, 0.7, 0.4}) {
    for (const bool periodic_z : {false, true}) {
      const double L = f * reach;
      Container c;
      c.side = SideWall::Periodic;
      c.set_period(Vec3(L, 1.3 * L, periodic_z ? 0.8 * L : 0.0));
      for (const std::size_t n : {2u, 7u, 40u}) {
        const Particles p =
            random_particles(rng, n, Vec3(-L, -L, 0), Vec3(L, L, periodic_z ? L : 0.01), r_min, r_max);
        SCOPED_TRACE("side " + std::to_string(f) + " x reach, " + std::to_string(n) + " particles" +
                     (periodic_z ? ", periodic z" : ""));
        expect_matches_brute_force(p, c, skin);
      }
    }
  }
}

// The candidate test in lanes (collect_candidates, at AVX2 and AVX-512) gives the scalar test's list: the same
// rows and partners, element by element, at every SIMD level this CPU has (and brute force's pairs). The
// configurations give runs of every length (one to several cells), runs that end at the last cell (the
// arrays' padding), cells of 2 and 3 along a periodic side (x-neighbours that wrap round: one run per cell),
// and spheres of several sizes (the reach per candidate).
TEST(NeighborList, LaneCandidateTestGivesTheScalarListAtEverySimdLevel) {
  struct Case {
    const char* name;
    Container container;
    Vec3 lo, hi;
    std::size_t n;
    double r_min, r_max;
    std::size_t min_pairs;  // so that the comparison is not of near-empty lists
  };
  std::vector<Case> cases;
  cases.push_back({"open, dense", Container{}, Vec3(-0.008, -0.008, 0), Vec3(0.008, 0.008, 0.016), 600, 0.8e-3, 1.2e-3,
                   1200});
  cases.push_back({"open, sparse", Container{}, Vec3(-0.02, -0.02, 0), Vec3(0.02, 0.02, 0.02), 300, 1e-3, 1e-3, 30});
  for (double side : {0.006, 0.008, 0.02}) {
    Container c;
    c.side = SideWall::Periodic;
    c.floor = true;
    c.set_period(Vec3(side, side, 0));
    cases.push_back({"periodic x, y", c, Vec3(-0.75 * side, -0.75 * side, 0), Vec3(0.75 * side, 0.75 * side, 0.02), 400,
                     0.9e-3, 1.1e-3, 400});
  }
  Container all_periodic;
  all_periodic.side = SideWall::Periodic;
  all_periodic.set_period(Vec3(0.015, 0.02, 0.0125));
  cases.push_back({"periodic x, y, z", all_periodic, Vec3(-0.0075, -0.01, -0.00625), Vec3(0.0075, 0.01, 0.00625), 250,
                   1e-3, 1e-3, 250});
  const SimdLevel saved = simd_level();
  std::mt19937_64 rng(20261223);
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const Particles p = random_particles(rng, k.n, k.lo, k.hi, k.r_min, k.r_max);
    set_simd_level(SimdLevel::Baseline);
    NeighborList scalar;
    scalar.build(p, k.container, 2e-4);
    ASSERT_GE(scalar.pair_count(), k.min_pairs);
    for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
      if (level > best_simd_level()) {
        std::printf("[   NOTE   ] SIMD level %s: not on this CPU, not tested here\n", simd_level_name(level));
        continue;
      }
      SCOPED_TRACE(simd_level_name(level));
      ASSERT_TRUE(has_lane_kernels(level));
      set_simd_level(level);
      NeighborList lanes;
      lanes.build(p, k.container, 2e-4);
      EXPECT_EQ(lanes.row_start, scalar.row_start);
      EXPECT_EQ(lanes.partner, scalar.partner);
      expect_matches_brute_force(p, k.container, 2e-4);  // built again at this level
    }
  }
  set_simd_level(saved);
}

// Rebuild after every particle moved: surviving pairs keep their history, new pairs start at zero,
// whatever the pair's position in the list (other pairs appear and vanish around it).
TEST(NeighborList, HistoriesSurviveRebuilds) {
  std::mt19937_64 rng(99);
  Container c;
  c.side = SideWall::Periodic;
  c.set_period(Vec3(0.02, 0.02, 0));
  Particles p = random_particles(rng, 300, Vec3(-0.01, -0.01, 0), Vec3(0.01, 0.01, 0.02), 1e-3, 1e-3);
  NeighborList nl;
  // Histories of two slots (a law of two history vectors): both must be carried over.
  nl.set_history_layout(HistoryLayout{{{"first", OnSwap::Negate}, {"second", OnSwap::Keep}}});
  const double skin = 3e-4;
  nl.build(p, c, skin);
  EXPECT_FALSE(nl.needs_rebuild(p));
  // Tag every pair's history with its particle indices (and the slot).
  auto tag = [](std::uint32_t i, std::uint32_t j, int slot = 0) { return Vec3(i, j, 1 + slot); };
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
      for (int slot = 0; slot < 2; ++slot) nl.history.vec(k, slot) = tag(i, nl.partner[k], slot);
  const PairSet before = list_pairs(nl);
  std::normal_distribution<double> jitter(0, 2e-4);
  for (auto& x : p.position) x += Vec3(jitter(rng), jitter(rng), jitter(rng));
  EXPECT_TRUE(nl.needs_rebuild(p));
  nl.build(p, c, skin);
  const PairSet after = list_pairs(nl);
  std::size_t survived = 0, fresh = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      if (before.count({i, j})) {
        EXPECT_EQ(nl.history.vec(k, 0), tag(i, j));
        EXPECT_EQ(nl.history.vec(k, 1), tag(i, j, 1));
        ++survived;
      } else {
        EXPECT_EQ(nl.history.vec(k, 0), Vec3::Zero());
        EXPECT_EQ(nl.history.vec(k, 1), Vec3::Zero());
        ++fresh;
      }
    }
  EXPECT_GT(survived, 100u);
  EXPECT_GT(fresh, 0u);
  EXPECT_LT(survived, before.size());  // some pairs left the list, so the merge had gaps to skip
}

// Container::wrap maps into the half-open box [-L/2, L/2) (System wraps at each rebuild; docs/scene.md), also
// within an ulp of an edge, where the rounding of x/L + 1/2 missed by one period: at the study's L = 0.04 m,
// x = 0.02 m - 1 ulp (inside) went to -0.02 m - 1 ulp (outside), and a position just below -L/2 was left
// there. Exact checks: a position inside the box comes back bit for bit; one outside comes back inside, moved
// by a whole number of periods (to 1e-15 L: the shift by k L rounds, |x| <= 3 L here).
TEST(Container, WrapMapsIntoTheHalfOpenBoxAtItsEdges) {
  for (const double L : {0.04, 0.006, 0.0172, 0.01, 0.025, 0.015}) {
    Container c;
    c.side = SideWall::Periodic;
    c.set_period(Vec3(L, L, 0));
    std::vector<double> xs;
    for (const double edge : {0.5 * L, -0.5 * L, 1.5 * L, -1.5 * L, 2.5 * L, -2.5 * L})
      for (const double toward : {-1.0, 1.0}) {
        double x = edge;
        for (int k = 0; k < 64; ++k, x = std::nextafter(x, toward * 1.0)) xs.push_back(x);
      }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-3 * L, 3 * L);
    for (int k = 0; k < 1000; ++k) xs.push_back(u(rng));
    for (const double x : xs) {
      const Vec3 w = c.wrap(Vec3(x, -x, 0.25));
      for (int a = 0; a < 2; ++a) {
        const double in = a == 0 ? x : -x;
        ASSERT_GE(w[a], -0.5 * L) << "L = " << L << ", x = " << in;
        ASSERT_LT(w[a], 0.5 * L) << "L = " << L << ", x = " << in;
        if (in >= -0.5 * L && in < 0.5 * L) {
          EXPECT_EQ(w[a], in) << "L = " << L << ": a position inside the box was moved";
        } else {
          const double periods = (in - w[a]) / L;
          EXPECT_NEAR(periods, std::round(periods), 1e-15 * 4) << "L = " << L << ", x = " << in;
          EXPECT_NE(std::round(periods), 0.0);
        }
      }
      EXPECT_EQ(w.z(), 0.25);  // not periodic in z
      EXPECT_EQ(c.wrap(w), w);
    }
  }
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {
// make_room (types.hpp), which the per-pair buffers grow through: a buffer that must grow gets an eighth more
// than asked (so a list a few pairs longer at the next rebuild keeps the buffer in place, no copy), and at
// least twice its old capacity (geometric growth, as std::vector's own, so a filling silo reallocates
// O(log N) times); one that has the room is left alone.
TEST(MakeRoom, GrowsByAnEighthAtLeastAndDoublesAtLeast) {
  std::vector<double> v;
  make_room(v, 800);
  EXPECT_GE(v.capacity(), 900u);
  v.resize(800);
  const double* before = v.data();
  make_room(v, 850);  // a few more pairs at the next rebuild: within the room
  v.resize(850);
  EXPECT_EQ(v.data(), before);
  const std::size_t capacity = v.capacity();
  make_room(v, capacity + 1);
  EXPECT_GE(v.capacity(), 2 * capacity);
  EXPECT_GE(v.capacity(), capacity + 1 + (capacity + 1) / 8);
}

// The rebuild rule, the one function that needs_rebuild, System's drift and the force evaluation's second pass
// share (NeighborList::moved_past_half_skin with half_skin_sq): a particle that has moved exactly half the skin
// keeps the list, one that has moved the next double farther does not, along each axis and a diagonal, and a
// non-finite position counts as moved. The skin is 2^-11 m (0.49 mm) and the reference position's components
// multiples of it, so that every displacement and (skin/2)^2 = 2^-24 m^2 are exact: the boundary tested is the
// rule's, not a rounding's. needs_rebuild gives the same answers for a list built at the reference.
TEST(NeighborList, RebuildsPastHalfTheSkinAndAtANonFinitePosition) {
  const double skin = std::ldexp(1.0, -11), half = skin / 2;
  EXPECT_EQ(NeighborList::half_skin_sq(skin), std::ldexp(1.0, -24));
  const Vec3 reference(0.5, -0.25, 1.0);
  Particles p;
  p.add(reference, Vec3::Zero(), Vec3::Zero(), 1e-3, 2500);
  NeighborList nl;
  nl.build(p, Container{}, skin);
  EXPECT_EQ(nl.half_skin_sq(), NeighborList::half_skin_sq(skin));
  auto moved = [&](const Vec3& x) {
    const bool by_rule = NeighborList::moved_past_half_skin(x, reference, nl.half_skin_sq());
    p.position[0] = x;
    EXPECT_EQ(nl.needs_rebuild(p), by_rule) << "at " << x.transpose();
    return by_rule;
  };
  EXPECT_FALSE(moved(reference));
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      SCOPED_TRACE("axis " + std::to_string(axis) + (sign > 0 ? ", +" : ", -"));
      Vec3 at_half = reference;
      at_half[axis] += sign * half;
      EXPECT_FALSE(moved(at_half));
      Vec3 past = at_half;
      past[axis] = std::nextafter(past[axis], sign * std::numeric_limits<double>::infinity());
      EXPECT_TRUE(moved(past));
    }
  // (3, 4, 0)/5 of half the skin: 0.6 and 0.8 of 2^-12 are not exact, so a displacement just inside and one a
  // hundredth outside (far beyond their rounding, 1e-16 relative).
  EXPECT_FALSE(moved(reference + 0.999 * half * Vec3(0.6, 0.8, 0)));
  EXPECT_TRUE(moved(reference + 1.01 * half * Vec3(0.6, 0.8, 0)));
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 nan = reference;
    nan[axis] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(moved(nan)) << "NaN in axis " << axis;
    Vec3 inf = reference;
    inf[axis] = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(moved(inf)) << "infinity in axis " << axis;
  }
}
}  // namespace
}  // namespace dem
