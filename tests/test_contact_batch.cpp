// The pair loop's SIMD contact kernel (step/contact_batch.hpp) against the scalar law, bit for bit.
//
// The kernel must give exactly what the pair loop computed one contact at a time with Eigen before the
// batches: the same square roots, divisions and products in the same order, no FMA. The reference below is
// that scalar form, written with Eigen vectors (not with the kernel's PlainVec3), and every output of every
// lane is compared bitwise (signed zeros included), at every SIMD level this CPU supports. The random
// contacts cover sticking and sliding, zero histories (some with negative zeros), spins of zero (the relative
// rolling torque's zero-spin select), unequal spheres and a batch length that leaves a remainder to the vector loop;
// wall contacts likewise.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "search/neighbor_list.hpp"
#include "step/contact_batch.hpp"
#include "step/simd_kernels.hpp"

namespace dem {
namespace {

using test::kRadius;
using test::sphere_mass;

struct Contact {
  Vec3 d, v, wi, wj, h;
  double ri, rj, mi, mj;
};

std::vector<Contact> random_contacts(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.0, 1.0);
  std::vector<Contact> out;
  for (int l = 0; l < count; ++l) {
    Contact c;
    c.ri = kRadius * (l % 3 == 0 ? 1.0 : 0.8 + 0.4 * positive(rng));
    c.rj = kRadius * (l % 3 == 0 ? 1.0 : 0.8 + 0.4 * positive(rng));
    c.mi = sphere_mass() * c.ri * c.ri * c.ri / (kRadius * kRadius * kRadius);
    c.mj = sphere_mass() * c.rj * c.rj * c.rj / (kRadius * kRadius * kRadius);
    // Overlaps from 1e-7 to 1e-2 of the radius, in a random direction.
    const double overlap = kRadius * std::pow(10.0, -7.0 + 5.0 * positive(rng));
    const Vec3 n = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    c.d = (c.ri + c.rj - overlap) * n;
    c.v = std::pow(10.0, -6.0 + 5.0 * positive(rng)) * Vec3(unit(rng), unit(rng), unit(rng));  // 1 um/s to 0.1 m/s
    c.wi = l % 5 == 0 ? Vec3(Vec3::Zero()) : Vec3(20.0 * Vec3(unit(rng), unit(rng), unit(rng)));
    c.wj = l % 7 == 0 ? Vec3(Vec3::Zero()) : Vec3(20.0 * Vec3(unit(rng), unit(rng), unit(rng)));
    // Histories: none, a negative-zero one, small (sticking) and large (sliding) ones.
    const int kind = l % 4;
    const Vec3 direction(unit(rng), unit(rng), unit(rng));
    c.h = kind == 0 ? Vec3(Vec3::Zero())
        : kind == 1 ? Vec3(-0.0, 0.0, -0.0)
        : kind == 2 ? Vec3(1e-3 * overlap * direction)
                    : Vec3(3.0 * overlap * direction);
    out.push_back(c);
  }
  return out;
}

void fill(ContactBatch& b, const std::vector<Contact>& contacts) {
  b.count = static_cast<int>(contacts.size());
  for (int l = 0; l < b.count; ++l) {
    const Contact& c = contacts[l];
    b.dx[l] = c.d.x(), b.dy[l] = c.d.y(), b.dz[l] = c.d.z();
    b.dist_sq[l] = c.d.squaredNorm();
    b.reach[l] = c.ri + c.rj;
    b.radius_i[l] = c.ri, b.radius_j[l] = c.rj;
    b.vx[l] = c.v.x(), b.vy[l] = c.v.y(), b.vz[l] = c.v.z();
    b.wix[l] = c.wi.x(), b.wiy[l] = c.wi.y(), b.wiz[l] = c.wi.z();
    b.wjx[l] = c.wj.x(), b.wjy[l] = c.wj.y(), b.wjz[l] = c.wj.z();
    b.history[0][l] = c.h.x(), b.history[1][l] = c.h.y(), b.history[2][l] = c.h.z();
    b.radius_eff[l] = c.ri * c.rj / (c.ri + c.rj);
    b.sqrt_radius_eff[l] = std::sqrt(b.radius_eff[l]);
    b.mass_eff[l] = reduced(c.mi, c.mj);
  }
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

#define EXPECT_SAME_BITS(a, b) EXPECT_EQ(bits(a), bits(b)) << #a << " = " << (a) << ", " << #b << " = " << (b)

// Returns how many of the contacts slide, so that the caller can check that both regimes were covered.
// `reference` is the scalar law the lanes are compared with: by default the batch's own.
template <class Law, class Reference = Law>
int expect_batch_gives_the_scalar_bits(const Law& law, const PairCoefficients& coeffs,
                                       const Reference& reference) {
  const double dt = 2e-6;
  const std::vector<Contact> contacts = random_contacts(61, 20261215);  // 61 = 7 x 8 + 5: a remainder
  int sliding = 0;
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (level > best_simd_level()) {
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, not tested here\n", simd_level_name(level));
      continue;
    }
    SCOPED_TRACE(simd_level_name(level));
    ContactBatch b;
    fill(b, contacts);
    evaluate_batch(law, coeffs, dt, b, level);
    sliding = 0;
    for (int l = 0; l < b.count; ++l) {
      SCOPED_TRACE("contact " + std::to_string(l));
      const Contact& c = contacts[l];
      // The pair loop's scalar form (Eigen), as step/forces.cpp wrote it before the batches.
      const double dist = std::sqrt(c.d.squaredNorm());
      ContactInput in;
      in.overlap_m = (c.ri + c.rj) - dist;
      in.normal = c.d / dist;
      in.omega_i = c.wi;
      in.omega_j = c.wj;
      in.slip_velocity = c.v + (c.ri * c.wi + c.rj * c.wj).cross(in.normal);
      in.radius_eff_m = b.radius_eff[l];
      in.sqrt_radius_eff = b.sqrt_radius_eff[l];
      in.mass_eff_kg = b.mass_eff[l];
      in.dt_s = dt;
      ContactHistory h;
      h.slot[0] = c.h;
      const ContactOutput o = reference(coeffs, in, h);
      const Vec3 arm = in.normal.cross(o.tangential_force);
      const Vec3 f = o.normal_force + o.tangential_force;
      const Vec3 tj = c.rj * arm + o.rolling_torque_j;
      const Vec3 ti = c.ri * arm + o.rolling_torque_i;
      for (int a = 0; a < 3; ++a) {
        const double* force[3] = {b.fx, b.fy, b.fz};
        const double* torque_j[3] = {b.tjx, b.tjy, b.tjz};
        const double* torque_i[3] = {b.tix, b.tiy, b.tiz};
        const double* tangential[3] = {b.ftx, b.fty, b.ftz};
        const double* history[3] = {b.history[0], b.history[1], b.history[2]};
        EXPECT_SAME_BITS(force[a][l], f[a]);
        EXPECT_SAME_BITS(torque_j[a][l], tj[a]);
        EXPECT_SAME_BITS(torque_i[a][l], ti[a]);
        EXPECT_SAME_BITS(tangential[a][l], o.tangential_force[a]);
        EXPECT_SAME_BITS(history[a][l], h.slot[0][a]);
      }
      EXPECT_SAME_BITS(b.normal_N[l], o.normal.total_N);
      EXPECT_EQ(b.sliding[l] != 0, o.sliding);
      if constexpr (Law::per_particle_rolling) {
        EXPECT_SAME_BITS(b.rolling_resistance[l], o.rolling_resistance_Nm);
      }
      sliding += o.sliding;
    }
  }
  return sliding;
}
template <class Law>
int expect_batch_gives_the_scalar_bits(const Law& law, const PairCoefficients& coeffs) {
  return expect_batch_gives_the_scalar_bits(law, coeffs, law);
}

// The same for wall contacts (evaluate_batch<Law, true>): the wall is the j side, its normal and overlap
// given, against the scalar form of the sweep's wall contact before the batches.
template <class Law, class Reference = Law>
void expect_wall_batch_gives_the_scalar_bits(const Law& law, const PairCoefficients& coeffs,
                                             const Reference& reference) {
  const double dt = 2e-6;
  const std::vector<Contact> contacts = random_contacts(37, 7);  // 37 = 4 x 8 + 5
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (level > best_simd_level()) {
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, not tested here\n", simd_level_name(level));
      continue;
    }
    SCOPED_TRACE(simd_level_name(level));
    ContactBatch b;
    b.count = static_cast<int>(contacts.size());
    std::vector<Vec3> normals;
    for (int l = 0; l < b.count; ++l) {
      const Contact& c = contacts[l];
      const Vec3 n = c.d.normalized();
      normals.push_back(n);
      b.overlap[l] = (c.ri + c.rj) - c.d.norm();
      b.dx[l] = n.x(), b.dy[l] = n.y(), b.dz[l] = n.z();
      b.radius_i[l] = c.ri, b.radius_j[l] = 0;
      b.vx[l] = c.v.x(), b.vy[l] = c.v.y(), b.vz[l] = c.v.z();
      b.wix[l] = c.wi.x(), b.wiy[l] = c.wi.y(), b.wiz[l] = c.wi.z();
      b.history[0][l] = c.h.x(), b.history[1][l] = c.h.y(), b.history[2][l] = c.h.z();
      b.radius_eff[l] = c.ri;
      b.sqrt_radius_eff[l] = std::sqrt(c.ri);
      b.mass_eff[l] = c.mi;
    }
    evaluate_batch<Law, true>(law, coeffs, dt, b, level);
    for (int l = 0; l < b.count; ++l) {
      SCOPED_TRACE("contact " + std::to_string(l));
      const Contact& c = contacts[l];
      const Vec3& n = normals[l];
      ContactInput in;
      in.overlap_m = b.overlap[l];
      in.normal = n;
      in.omega_i = c.wi;
      in.omega_j = Vec3::Zero();
      in.slip_velocity = c.v + (c.ri * c.wi).cross(n);
      in.radius_eff_m = c.ri;
      in.sqrt_radius_eff = std::sqrt(c.ri);
      in.mass_eff_kg = c.mi;
      in.dt_s = dt;
      ContactHistory h;
      h.slot[0] = c.h;
      const ContactOutput o = reference(coeffs, in, h);
      const Vec3 f = o.normal_force + o.tangential_force;
      const Vec3 t = c.ri * n.cross(o.tangential_force) + o.rolling_torque_i;
      const double* force[3] = {b.fx, b.fy, b.fz};
      const double* torque[3] = {b.tix, b.tiy, b.tiz};
      const double* tangential[3] = {b.ftx, b.fty, b.ftz};
      const double* history[3] = {b.history[0], b.history[1], b.history[2]};
      for (int a = 0; a < 3; ++a) {
        EXPECT_SAME_BITS(force[a][l], f[a]);
        EXPECT_SAME_BITS(torque[a][l], t[a]);
        EXPECT_SAME_BITS(tangential[a][l], o.tangential_force[a]);
        EXPECT_SAME_BITS(history[a][l], h.slot[0][a]);
      }
      EXPECT_SAME_BITS(b.normal_N[l], o.normal.total_N);
      EXPECT_EQ(b.sliding[l] != 0, o.sliding);
      if constexpr (Law::per_particle_rolling) {
        EXPECT_SAME_BITS(b.rolling_resistance[l], o.rolling_resistance_Nm);
      }
    }
  }
}

template <class Law>
void expect_wall_batch_gives_the_scalar_bits(const Law& law, const PairCoefficients& coeffs) {
  expect_wall_batch_gives_the_scalar_bits(law, coeffs, law);
}

PairCoefficients glass_pair() {
  const Material m{};
  return mix(m, m, m);
}

// LIGGGHTS' law (the benchmark's): the linear spring's cap and the relative rolling torque.
TEST(ContactBatch, LiggghtsLawGivesTheScalarBitsAtEverySimdLevel) {
  const ContactLaw<HertzRestitution, MindlinLinearSpring, RollingRelativeOmega> law{
      {HertzRestitution::beta_from_restitution(0.7)}, {0.3}, {}};
  const int sliding = expect_batch_gives_the_scalar_bits(law, glass_pair());
  EXPECT_GT(sliding, 5);   // both regimes compared (31 of the 61 slide with this seed)
  EXPECT_LT(sliding, 55);
}

// Table 1's law, with and without tangential damping (the damping's Coulomb cap is a select of its own).
TEST(ContactBatch, MindlinDeresiewiczLawGivesTheScalarBitsAtEverySimdLevel) {
  for (double damping : {0.0, 0.4}) {
    SCOPED_TRACE("damping " + std::to_string(damping));
    const ContactLaw<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega> law{{2e-5, 1.5}, {damping}, {}};
    const int sliding = expect_batch_gives_the_scalar_bits(law, glass_pair());
    EXPECT_GE(sliding, 3);  // both regimes compared (40 and 57 of the 61 slide with this seed)
    EXPECT_LE(sliding, 58);
  }
}

// The study's kernel without tangential damping (the undamped compilation, step/forces.cpp's whitelist) gives
// the bits of the registered law at gamma_t = 0, in pair and wall contacts, at every level. Both regimes are
// covered: sliding (the capped history) and sticking (the force from xi^{3/2}).
TEST(ContactBatch, UndampedMindlinDeresiewiczGivesTheGeneralLawsBitsAtZeroDamping) {
  const ContactLaw<HertzViscoelastic, MindlinDeresiewiczUndamped, RollingOwnOmega> undamped{{2e-5, 1.5}, {}, {}};
  const ContactLaw<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega> general{{2e-5, 1.5}, {0.0}, {}};
  const int sliding = expect_batch_gives_the_scalar_bits(undamped, glass_pair(), general);
  EXPECT_GE(sliding, 3);
  EXPECT_LE(sliding, 58);
  const Material m{};
  expect_wall_batch_gives_the_scalar_bits(undamped, mix(m, m, Material{1e7, 0.29, 0.5, 2e-6}), general);
}

// And it is a different law where gamma_t > 0: this comparison can fail (the test above is not vacuous).
TEST(ContactBatch, UndampedMindlinDeresiewiczDiffersFromTheDampedLaw) {
  const ContactLaw<HertzViscoelastic, MindlinDeresiewiczUndamped, RollingOwnOmega> undamped{{2e-5, 1.5}, {}, {}};
  const ContactLaw<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega> damped{{2e-5, 1.5}, {0.4}, {}};
  ContactBatch a, b;
  const std::vector<Contact> contacts = random_contacts(61, 20261215);
  fill(a, contacts);
  fill(b, contacts);
  evaluate_batch(undamped, glass_pair(), 2e-6, a, SimdLevel::Baseline);
  evaluate_batch(damped, glass_pair(), 2e-6, b, SimdLevel::Baseline);
  int differ = 0;
  for (int l = 0; l < a.count; ++l) differ += bits(a.ftx[l]) != bits(b.ftx[l]);
  EXPECT_GT(differ, 0);
}

// Without the observers' details (evaluate_batch(..., details = false), the force sweep's steps that record
// nothing): the same forces, torques, histories and rolling resistances, bit for bit, at every level the CPU
// has, and the details' arrays untouched (left as the sentinel written before).
TEST(ContactBatch, WithoutDetailsTheSameForcesAndTheDetailsUntouched) {
  const ContactLaw<HertzViscoelastic, MindlinDeresiewiczUndamped, RollingOwnOmega> law{{2e-5, 1.5}, {}, {}};
  const std::vector<Contact> contacts = random_contacts(61, 20261215);
  constexpr double kSentinel = -12345.0;
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (level > best_simd_level()) {
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, not tested here\n", simd_level_name(level));
      continue;
    }
    SCOPED_TRACE(simd_level_name(level));
    ContactBatch with, without;
    fill(with, contacts);
    fill(without, contacts);
    for (double* a : {without.ftx, without.fty, without.ftz, without.normal_N, without.sliding})
      std::fill_n(a, ContactBatch::kCapacity, kSentinel);
    evaluate_batch(law, glass_pair(), 2e-6, with, level, true);
    evaluate_batch(law, glass_pair(), 2e-6, without, level, false);
    for (int l = 0; l < with.count; ++l) {
      SCOPED_TRACE("contact " + std::to_string(l));
      for (const auto member : {&ContactBatch::fx, &ContactBatch::fy, &ContactBatch::fz, &ContactBatch::tix,
                                &ContactBatch::tiy, &ContactBatch::tiz, &ContactBatch::tjx, &ContactBatch::tjy,
                                &ContactBatch::tjz, &ContactBatch::rolling_resistance})
        EXPECT_SAME_BITS((with.*member)[l], (without.*member)[l]);
      for (int d = 0; d < 3; ++d) EXPECT_SAME_BITS(with.history[d][l], without.history[d][l]);
      EXPECT_EQ(without.ftx[l], kSentinel);
      EXPECT_EQ(without.normal_N[l], kSentinel);
      EXPECT_EQ(without.sliding[l], kSentinel);
      EXPECT_NE(with.normal_N[l], kSentinel);
    }
  }
}

// The undamped compilation refuses a damped scene's settings (the whitelist must not pick it there).
TEST(ContactBatch, UndampedMindlinDeresiewiczRefusesDamping) {
  ContactModelSettings s;
  s.tangential_damping_ratio = 0.4;
  EXPECT_THROW(MindlinDeresiewiczUndamped::from_settings(s), std::logic_error);
  s.tangential_damping_ratio = 0;
  EXPECT_EQ(MindlinDeresiewiczUndamped::from_settings(s).damping_ratio, 0.0);
}

TEST(ContactBatch, WallContactsGiveTheScalarBitsAtEverySimdLevel) {
  const Material m{};
  const PairCoefficients wall = mix(m, m, Material{1e7, 0.29, 0.5, 2e-6});  // the wall's own friction
  expect_wall_batch_gives_the_scalar_bits(
      ContactLaw<HertzRestitution, MindlinLinearSpring, RollingRelativeOmega>{
          {HertzRestitution::beta_from_restitution(0.7)}, {0.3}, {}},
      wall);
  expect_wall_batch_gives_the_scalar_bits(
      ContactLaw<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega>{{2e-5, 1.5}, {0.2}, {}}, wall);
}

// Frictionless contacts: no tangential force, the history forgotten.
TEST(ContactBatch, FrictionlessLawGivesTheScalarBitsAtEverySimdLevel) {
  PairCoefficients c = glass_pair();
  c.sliding_friction = 0;
  c.sliding_displacement_per_overlap = 0;
  const ContactLaw<HertzViscoelastic, MindlinDeresiewicz, NoRolling> law{{2e-5, 1.5}, {0}, {}};
  EXPECT_EQ(expect_batch_gives_the_scalar_bits(law, c), 0);
}

// The level in use can be lowered (the tests of System below do) and never raised above the CPU's.
TEST(ContactBatch, SimdLevelCanBeLoweredButNotRaisedAboveTheCpus) {
  const SimdLevel saved = simd_level();
  set_simd_level(SimdLevel::Baseline);
  EXPECT_EQ(simd_level(), SimdLevel::Baseline);
  if (best_simd_level() < SimdLevel::Avx512) {
    EXPECT_THROW(set_simd_level(SimdLevel::Avx512), std::invalid_argument);
    EXPECT_EQ(simd_level(), SimdLevel::Baseline);
  }
  set_simd_level(saved);
  EXPECT_EQ(simd_level(), saved);
}

// The pair test in lanes (step/simd_kernels.hpp sweep_pairs) against the force sweep's scalar test, written here with
// Eigen and fast_minimum_image: the same flags, the same histories cleared (only where a contact just opened), and the
// same contacts, bit for bit and in the same order. A random cloud, dense enough that about half of the listed pairs
// touch, with random old flags; pairs at exactly their reach (not a contact: the test is d^2 < reach^2) and at a hair
// less; periodic or not, equal or unequal spheres.
void expect_pair_sweep_gives_the_scalar_results(SimdLevel level, bool periodic, bool equal) {
  std::mt19937_64 rng(periodic * 2 + equal + 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 300;
  const double box = 14 * kRadius;
  std::vector<Vec3> x(n);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    x[i] = box * Vec3(unit(rng), unit(rng), unit(rng)) - 0.5 * box * Vec3::Ones();
    r[i] = equal ? kRadius : kRadius * (0.7 + 0.6 * unit(rng));
  }
  // Two pairs at exactly their reach along x and one just inside it. Anchors at 0 and -2^-8 m keep the
  // sums and differences exact (checked below).
  x[0] = Vec3(0, 0, 0);
  x[2] = Vec3(-0.00390625, 0, 0);
  x[4] = Vec3(0, -0.00390625, 0);
  x[1] = x[0] + Vec3(r[0] + r[1], 0, 0);
  x[3] = x[2] + Vec3(r[2] + r[3], 0, 0);
  x[5] = x[4] + Vec3(std::nextafter(r[4] + r[5], 0.0), 0, 0);
  for (int i : {0, 2}) ASSERT_EQ((x[i + 1] - x[i]).squaredNorm(), (r[i] + r[i + 1]) * (r[i] + r[i + 1]));
  ASSERT_LT((x[5] - x[4]).squaredNorm(), (r[4] + r[5]) * (r[4] + r[5]));
  Container c;
  if (periodic) c.set_period(Vec3(box, box, box));
  // Every pair within reach + skin, row by row (the neighbour list's CSR order).
  std::vector<std::uint32_t> partner, pair_row;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec3 d = fast_minimum_image(c, Vec3(x[j] - x[i]));
      if (d.norm() < r[i] + r[j] + 0.5 * kRadius) partner.push_back(j), pair_row.push_back(i);
    }
  const std::size_t pairs = partner.size();
  std::vector<std::uint8_t> flags(pairs);
  // Histories of two slots per pair (a law of two history vectors, as tests/two_spring_law.hpp's): an
  // opened contact must have all six of its doubles cleared, and no other pair's.
  constexpr std::uint32_t kHistoryDoubles = 6;
  std::vector<double> histories(kHistoryDoubles * pairs);
  for (std::size_t k = 0; k < pairs; ++k) {
    flags[k] = unit(rng) < 0.5;
    for (std::uint32_t d = 0; d < kHistoryDoubles; ++d) histories[kHistoryDoubles * k + d] = unit(rng) - 0.5;
  }
  // The scalar test.
  struct Found {
    std::uint32_t pair, particle;
    double dx, dy, dz, dist_sq, reach;
  };
  std::vector<std::uint8_t> expected_flags = flags;
  std::vector<double> expected_histories = histories;
  std::vector<Found> expected;
  int opened = 0;
  for (std::size_t k = 0; k < pairs; ++k) {
    const std::uint32_t i = pair_row[k], j = partner[k];
    Vec3 d = x[j] - x[i];
    if (periodic) d = fast_minimum_image(c, d);
    const double reach = r[i] + r[j];
    const std::uint8_t touching = d.squaredNorm() < reach * reach;
    if (expected_flags[k] > touching) {
      std::fill_n(expected_histories.begin() + kHistoryDoubles * k, kHistoryDoubles, 0.0);
      ++opened;
    }
    expected_flags[k] = touching;
    if (touching) expected.push_back({static_cast<std::uint32_t>(k), i, d.x(), d.y(), d.z(), d.squaredNorm(), reach});
  }
  ASSERT_GT(expected.size(), pairs / 4);  // both outcomes well represented
  ASSERT_LT(expected.size(), 3 * pairs / 4);
  ASSERT_GT(opened, 10);
  // The lanes, flushing the batch (here: collecting it) whenever it has fewer than eight free lanes.
  PairSweep in;
  in.position = x[0].data();
  in.particles = n;
  in.prefetch_ahead = 16;
  in.radius = equal ? nullptr : r.data();
  in.reach = 2 * kRadius;
  in.partner = partner.data();
  in.pair_row = pair_row.data();
  in.in_contact = flags.data();
  in.history = histories.data();
  in.history_doubles = kHistoryDoubles;
  in.periodic = periodic;
  for (int a = 0; a < 3; ++a) in.period[a] = c.period_m[a], in.inverse_period[a] = c.inverse_period[a];
  std::vector<Found> found;
  ContactBatch b;
  auto collect = [&] {
    for (int l = 0; l < b.count; ++l)
      found.push_back({b.pair[l], b.particle[l], b.dx[l], b.dy[l], b.dz[l], b.dist_sq[l],
                       equal ? 2 * kRadius : b.reach[l]});
    b.count = 0;
  };
  int flushes = 0;
  for (std::uint32_t k = 0; k < pairs;) {
    k = sweep_pairs(level, in, k, static_cast<std::uint32_t>(pairs), b);
    if (b.count > ContactBatch::kCapacity - kMaxLaneWidth) collect(), ++flushes;
  }
  collect();
  EXPECT_GT(flushes, 3);
  EXPECT_EQ(flags, expected_flags);
  EXPECT_EQ(std::memcmp(histories.data(), expected_histories.data(), histories.size() * sizeof(double)), 0);
  ASSERT_EQ(found.size(), expected.size());
  for (std::size_t l = 0; l < found.size(); ++l) {
    SCOPED_TRACE("contact " + std::to_string(l));
    EXPECT_EQ(found[l].pair, expected[l].pair);
    EXPECT_EQ(found[l].particle, expected[l].particle);
    EXPECT_SAME_BITS(found[l].dx, expected[l].dx);
    EXPECT_SAME_BITS(found[l].dy, expected[l].dy);
    EXPECT_SAME_BITS(found[l].dz, expected[l].dz);
    EXPECT_SAME_BITS(found[l].dist_sq, expected[l].dist_sq);
    EXPECT_SAME_BITS(found[l].reach, expected[l].reach);
  }
  // The pairs at exactly their reach are open; the one a hair inside is a contact.
  int at_reach = 0;
  for (std::size_t k = 0; k < pairs; ++k) {
    if (pair_row[k] == 0 && partner[k] == 1) {
      ++at_reach;
      EXPECT_EQ(flags[k], 0);
    }
    if (pair_row[k] == 2 && partner[k] == 3) {
      ++at_reach;
      EXPECT_EQ(flags[k], 0);
    }
    if (pair_row[k] == 4 && partner[k] == 5) {
      ++at_reach;
      EXPECT_EQ(flags[k], 1);
    }
  }
  EXPECT_EQ(at_reach, 3);
}

// Every level with lane kernels that this CPU has; the others are named in the output, not passed over.
TEST(PairSweep, LanesGiveTheScalarTestsResultsAtEverySimdLevel) {
  int tested = 0;
  for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
    ASSERT_TRUE(has_lane_kernels(level));
    if (level > best_simd_level()) {
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, its pair test is not tested here\n",
                  simd_level_name(level));
      continue;
    }
    for (bool periodic : {false, true})
      for (bool equal : {true, false}) {
        SCOPED_TRACE(std::string(simd_level_name(level)) + (periodic ? ", periodic" : ", open") +
                     (equal ? ", equal spheres" : ", unequal spheres"));
        expect_pair_sweep_gives_the_scalar_results(level, periodic, equal);
      }
    ++tested;
  }
  if (tested == 0) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: no lane kernels to compare";
}

}  // namespace
}  // namespace dem

// The lane tests above skip the levels this CPU lacks, by best_simd_level(): if detection broke and reported
// a lower level, they would skip instead of fail. So the detected level is checked against the CPU's own flags
// (GCC's __builtin_cpu_supports, independent of Highway): AVX3 needs AVX-512 F, VL, DQ and BW, AVX2 needs AVX2
// and FMA (Highway's targets, step/contact_batch.hpp). On a machine with none of them the baseline is right.
#if defined(DEM_HAVE_X86_SIMD_LEVELS)
TEST(SimdDetection, TheBestLevelIsWhatTheCpuFlagsSay) {
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  using dem::SimdLevel;
  const SimdLevel expected = avx512 && avx2 ? SimdLevel::Avx512 : avx2 ? SimdLevel::Avx2 : SimdLevel::Baseline;
  EXPECT_EQ(dem::simd_level_name(dem::best_simd_level()), std::string(dem::simd_level_name(expected)));
}
#endif
