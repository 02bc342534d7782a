// The kicks and drift in lanes (step/simd_kernels.hpp kick_drift), at every SIMD level with lane kernels that this
// CPU has, against the scalar velocity-Verlet updates that
// System uses (half_kick: v += (dt/2m) F, w += (dt/2I) T; drift: x += dt v; the displacement check, the rebuild
// rule's NeighborList::moved_past_half_skin), written here with Eigen: every value bit for bit, the particles outside
// the range untouched, and the check's answer. Ranges that start inside a group of eight and leave a
// partial last group; random masses (so that each lane's factor is its own), a particle past half the skin
// and a NaN. Also model A's rolling torque in lanes and the flush's gather (gather_contacts).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "law/contact_law.hpp"
#include "particles.hpp"
#include "search/neighbor_list.hpp"
#include "step/contact_batch.hpp"
#include "step/simd_kernels.hpp"

namespace dem {
namespace {

struct State {
  std::vector<Vec3> x, v, w, f, t, ref;
  std::vector<double> m, inertia;
};

State random_state(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), positive(0.5, 2);
  auto vec = [&](double scale) { return Vec3(scale * u(rng), scale * u(rng), scale * u(rng)); };
  State s;
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(vec(0.01));
    s.ref.push_back(s.x.back() + vec(1e-5));
    s.v.push_back(vec(0.1));
    s.w.push_back(vec(30));
    s.f.push_back(vec(1e-3));
    s.t.push_back(vec(1e-6));
    s.m.push_back(1e-5 * positive(rng));
    s.inertia.push_back(4e-12 * positive(rng));
  }
  return s;
}

// The levels with lane kernels that this CPU has; the others are named in the output.
std::vector<SimdLevel> lane_levels_here() {
  std::vector<SimdLevel> here;
  for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (level <= best_simd_level()) here.push_back(level);
    else
      std::printf("[   NOTE   ] SIMD level %s: not on this CPU, its kicks are not tested here\n",
                  simd_level_name(level));
  }
  return here;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(bits(a[i][c]), bits(b[i][c])) << what << " of particle " << i << ", component " << c;
}

// Returns the scalar check's answer; `s` is updated as System does it.
bool scalar_kick_drift(State& s, std::size_t begin, std::size_t end, double half_dt, double dt, bool drift,
                       bool reference, double half_skin_sq) {
  bool moved = false;
  for (std::size_t i = begin; i < end; ++i) {
    s.v[i] += (half_dt / s.m[i]) * s.f[i];
    s.w[i] += (half_dt / s.inertia[i]) * s.t[i];
    if (!drift) continue;
    s.v[i] += (half_dt / s.m[i]) * s.f[i];
    s.w[i] += (half_dt / s.inertia[i]) * s.t[i];
    s.x[i] += dt * s.v[i];
    if (reference && NeighborList::moved_past_half_skin(s.x[i], s.ref[i], half_skin_sq)) moved = true;
  }
  return moved;
}

bool lane_kick_drift(SimdLevel level, State& s, std::size_t begin, std::size_t end, double half_dt, double dt,
                     bool drift, bool reference, double half_skin_sq) {
  KickLanes in;
  in.velocity = s.v.data()->data();
  in.angular_velocity = s.w.data()->data();
  in.position = s.x.data()->data();
  in.force = s.f.data()->data();
  in.torque = s.t.data()->data();
  in.mass = s.m.data();
  in.inertia = s.inertia.data();
  in.reference = reference ? s.ref.data()->data() : nullptr;
  in.half_dt_s = half_dt;
  in.dt_s = dt;
  in.drift = drift;
  in.half_skin_sq = half_skin_sq;
  return kick_drift(level, in, begin, end);
}

TEST(KickLanes, LanesGiveTheScalarUpdatesBitsAtEverySimdLevel) {
  const std::vector<SimdLevel> levels = lane_levels_here();
  if (levels.empty()) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: no lane kernels to compare";
  const double dt = 2e-6, half_dt = 0.5 * dt;
  const double half_skin_sq = 1e-10;  // (10 um)^2: the random 1e-5 offsets straddle it
  int moved_cases = 0, still_cases = 0;
  for (SimdLevel level : levels)
    for (std::size_t n : {std::size_t{8}, std::size_t{37}, std::size_t{64}})
      for (std::size_t begin : {std::size_t{0}, std::size_t{3}})
        for (bool drift : {false, true})
          for (bool reference : {false, true}) {
            SCOPED_TRACE(std::string(simd_level_name(level)) + ", n " + std::to_string(n) + ", from " +
                         std::to_string(begin) + (drift ? ", drift" : "") + (reference ? ", reference" : ""));
            State scalar = random_state(n, n * 10 + begin);
            // Only one particle past half the skin in most cases, so that a lane that missed it would show.
            for (std::size_t i = 0; i < n; ++i) scalar.ref[i] = scalar.x[i];
            if (n == 37) scalar.ref[begin + 20] = scalar.x[begin + 20] + Vec3(2e-5, 0, 0);
            State lanes = scalar;
            const std::size_t end = n - begin / 3;  // 0 or 1 short of the end: the range's own last group
            const bool expected = scalar_kick_drift(scalar, begin, end, half_dt, dt, drift, reference, half_skin_sq);
            const bool got = lane_kick_drift(level, lanes, begin, end, half_dt, dt, drift, reference, half_skin_sq);
            EXPECT_EQ(got, expected);
            (expected ? moved_cases : still_cases) += 1;
            expect_same_bits(lanes.v, scalar.v, "velocity");
            expect_same_bits(lanes.w, scalar.w, "spin");
            expect_same_bits(lanes.x, scalar.x, "position");
          }
  EXPECT_GT(moved_cases, 0);
  EXPECT_GT(still_cases, 0);
}

// A particle whose position is not finite counts as moved (System's rule: it forces a rebuild and the
// state check), in any lane.
TEST(KickLanes, ANonFinitePositionCountsAsMoved) {
  const std::vector<SimdLevel> levels = lane_levels_here();
  if (levels.empty()) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: no lane kernels to test";
  for (SimdLevel level : levels)
    for (std::size_t lane = 0; lane < 8; ++lane) {
      State s = random_state(16, 5);
      for (std::size_t i = 0; i < 16; ++i) s.ref[i] = s.x[i];
      s.x[8 + lane].y() = std::numeric_limits<double>::quiet_NaN();
      EXPECT_TRUE(lane_kick_drift(level, s, 0, 16, 1e-6, 2e-6, true, true, 1e-10))
          << simd_level_name(level) << ", lane " << lane;
      // A finite state that moved nowhere counts as still, so the answer above is the NaN's.
      State still = random_state(16, 5);
      for (std::size_t i = 0; i < 16; ++i) still.ref[i] = still.x[i];
      EXPECT_FALSE(lane_kick_drift(level, still, 0, 16, 0, 0, true, true, 1e-10)) << simd_level_name(level);
    }
}

// Model A's rolling torque in lanes (rolling_torque) against the scalar function the force sweep used before
// (rolling_torque_on_particle, added to the torque; nothing where the resistance is zero): every torque
// bit for bit, particles outside the range untouched. The resistances are drawn so that every group mixes
// the three cases: no resistance, a bound that holds the particle (|needed| <= bound: the torque that stops
// its spin) and one that caps it (|needed| > bound), and one group has no resistance at all (skipped).
TEST(RollingLanes, LanesGiveTheScalarRollingTorqueBitsAtEverySimdLevel) {
  const std::vector<SimdLevel> levels = lane_levels_here();
  if (levels.empty()) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: no lane kernels to compare";
  const double dt = 2e-6;
  int held = 0, capped = 0, none = 0;
  for (SimdLevel level : levels)
    for (std::size_t n : {std::size_t{8}, std::size_t{37}, std::size_t{64}})
      for (std::size_t begin : {std::size_t{0}, std::size_t{3}}) {
        SCOPED_TRACE(std::string(simd_level_name(level)) + ", n " + std::to_string(n) + ", from " +
                     std::to_string(begin));
        State s = random_state(n, 7 * n + begin);
        std::vector<double> resistance(n);
        std::mt19937_64 rng(n + 100 * begin);
        for (std::size_t i = 0; i < n; ++i) {
          // |needed| ~ (I/dt) |w| ~ 4e-12/2e-6 * 30 = 6e-5 N m: bounds around it hold or cap.
          switch (rng() % 3) {
            case 0: resistance[i] = 0; break;
            case 1: resistance[i] = 1.0; break;     // far above |needed|: holds
            default: resistance[i] = 1e-6; break;   // far below: caps
          }
        }
        if (n == 64) std::fill(resistance.begin() + 16, resistance.begin() + 32, 0.0);  // a group without any
        const std::size_t end = n - begin / 3;
        std::vector<Vec3> expected = s.t;
        for (std::size_t i = begin; i < end; ++i) {
          if (resistance[i] == 0) { ++none; continue; }
          const PlainVec3 torque(expected[i]);
          const PlainVec3 omega(s.w[i]);
          const PlainVec3 needed = -((s.inertia[i] / dt) * omega) - torque;
          (norm(needed) <= resistance[i] ? held : capped) += 1;
          expected[i] = (torque + rolling_torque_on_particle(resistance[i], omega, torque, s.inertia[i], dt)).eigen();
        }
        RollingLanes in;
        in.torque = s.t.data()->data();
        in.angular_velocity = s.w.data()->data();
        in.inertia = s.inertia.data();
        in.resistance = resistance.data();
        in.dt_s = dt;
        rolling_torque(level, in, begin, end);
        expect_same_bits(s.t, expected, "torque");
      }
  EXPECT_GT(held, 0);
  EXPECT_GT(capped, 0);
  EXPECT_GT(none, 0);
}

// The flush's gather in lanes (gather_contacts) against its definition: for every contact l of the batch,
// v_i - v_j (the scalar Vec3 subtraction, so bit for bit), w_i, w_j and the pair's history slots copied, for
// laws of no, one and three history vectors and batch sizes that end inside a vector; the sweep's own
// lanes (separation, pair, particle) and a history slot beyond the law's untouched. The partners are random
// (not neighbours) and a contact's particle is sometimes the array's last, whose three doubles end it.
TEST(GatherLanes, LanesCopyTheContactsStateAtEverySimdLevel) {
  const std::vector<SimdLevel> levels = lane_levels_here();
  if (levels.empty()) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: no lane kernels to compare";
  const std::size_t n = 50, pairs = 300;
  int cases = 0;
  for (SimdLevel level : levels)
    for (int history_vectors : {0, 1, 3})
      for (int count : {1, 5, 37, ContactBatch::kCapacity}) {
        SCOPED_TRACE(std::string(simd_level_name(level)) + ", " + std::to_string(history_vectors) +
                     " history vectors, " + std::to_string(count) + " contacts");
        const State s = random_state(n, 31 * count + history_vectors);
        std::mt19937_64 rng(count + 7 * history_vectors);
        const std::size_t stride = 3 * static_cast<std::size_t>(history_vectors);
        std::vector<std::uint32_t> partner(pairs);
        for (auto& j : partner) j = static_cast<std::uint32_t>(rng() % n);
        std::vector<double> history(pairs * stride);
        for (double& h : history) h = std::uniform_real_distribution<double>(-1e-4, 1e-4)(rng);
        ContactBatch b;
        b.count = count;
        const double untouched = -12345.0;
        for (int l = 0; l < ContactBatch::kCapacity; ++l) {
          b.pair[l] = static_cast<std::uint32_t>(rng() % pairs);
          b.particle[l] = l % 9 == 4 ? static_cast<std::uint32_t>(n - 1) : static_cast<std::uint32_t>(rng() % n);
          b.dx[l] = l + 0.5;
          for (int d = 0; d < 3 * kMaxHistoryVectors; ++d) b.history[d][l] = untouched;
        }
        ContactGather in;
        in.partner = partner.data();
        in.velocity = s.v.data()->data();
        in.angular_velocity = s.w.data()->data();
        in.history = history.data();
        in.history_doubles = static_cast<std::uint32_t>(stride);
        in.prefetch_ahead = 16;
        in.last = static_cast<std::uint32_t>(n - 1);
        gather_contacts(level, in, b);
        for (int l = 0; l < count; ++l) {
          const std::uint32_t i = b.particle[l], k = b.pair[l], j = partner[k];
          const Vec3 v = s.v[i] - s.v[j];
          const double expected[] = {v.x(), v.y(), v.z(), s.w[i].x(), s.w[i].y(), s.w[i].z(),
                                     s.w[j].x(), s.w[j].y(), s.w[j].z()};
          const double got[] = {b.vx[l], b.vy[l], b.vz[l], b.wix[l], b.wiy[l], b.wiz[l], b.wjx[l], b.wjy[l], b.wjz[l]};
          for (int c = 0; c < 9; ++c) EXPECT_EQ(bits(got[c]), bits(expected[c])) << "lane " << l << ", value " << c;
          for (std::size_t d = 0; d < stride; ++d)
            EXPECT_EQ(bits(b.history[d][l]), bits(history[k * stride + d])) << "lane " << l << ", history " << d;
          for (std::size_t d = stride; d < 3 * kMaxHistoryVectors; ++d)
            EXPECT_EQ(b.history[d][l], untouched) << "lane " << l << ", history slot " << d << " is not the law's";
          EXPECT_EQ(b.dx[l], l + 0.5) << "lane " << l << ": the sweep's separation was overwritten";
        }
        ++cases;
      }
  EXPECT_EQ(cases, static_cast<int>(levels.size()) * 12);
}

// A history that is not whole vectors (a programming error) is refused, not read past.
TEST(GatherLanes, RefusesAHistoryThatIsNotWholeVectors) {
  const std::vector<SimdLevel> levels = lane_levels_here();
  if (levels.empty()) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: no lane kernels to test";
  ContactBatch b;
  ContactGather in;
  in.history_doubles = 4;
  EXPECT_THROW(gather_contacts(levels.front(), in, b), std::logic_error);
  in.history_doubles = 3 * kMaxHistoryVectors + 3;
  EXPECT_THROW(gather_contacts(levels.front(), in, b), std::logic_error);
}

}  // namespace
}  // namespace dem
