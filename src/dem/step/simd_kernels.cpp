// The lane kernels of step/simd_kernels.hpp in Google Highway's portable operations. Highway's foreach_target
// includes this file once per instruction set it compiles (HWY_TARGET_INCLUDE below), each time inside the
// namespace dem::N_<TARGET>; the kernels are written for the AVX2 and AVX-512 targets (the others are
// disabled: the baseline level runs the scalar loops of step/forces.cpp), and the dispatch at the bottom calls
// the one of the level in use. Only operations that round like their scalar counterparts are used (Add, Sub,
// Mul, Div; no MulAdd), so each lane gives the scalar code's bits.
#include "step/simd_kernels.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>

#include "step/highway_targets.hpp"  // before any Highway header
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "step/simd_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/cache_control.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
constexpr std::size_t kLanes = hn::MaxLanes(D());
static_assert(kLanes == 4 || kLanes == 8, "the kernels are written for AVX2 and AVX-512 vectors");
static_assert(kLanes <= static_cast<std::size_t>(kMaxLaneWidth));

// One pair, in scalar arithmetic: the lanes' expressions (and the scalar sweep's: Vec3 subtraction,
// fast_minimum_image, squaredNorm = (x^2 + y^2) + z^2).
inline void sweep_one_pair(const PairSweep& in, std::uint32_t k, ContactBatch& b, int& count) {
  const std::uint32_t i = in.pair_row[k], j = in.partner[k];
  double d[3];
  for (int a = 0; a < 3; ++a) {
    d[a] = in.position[3 * std::size_t{j} + a] - in.position[3 * std::size_t{i} + a];
    if (in.periodic) {
      constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52, as fast_minimum_image
      d[a] -= in.period[a] * ((d[a] * in.inverse_period[a] + kRound) - kRound);
    }
  }
  const double dist_sq = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
  const double reach = in.radius ? in.radius[i] + in.radius[j] : in.reach;
  const std::uint8_t touching = dist_sq < reach * reach;
  const std::uint8_t was_touching = in.in_contact[k];
  in.in_contact[k] = touching;
  if (was_touching > touching) std::fill_n(in.history + std::size_t{k} * in.history_doubles, in.history_doubles, 0.0);
  b.dx[count] = d[0], b.dy[count] = d[1], b.dz[count] = d[2];
  b.dist_sq[count] = dist_sq;
  if (in.radius) b.reach[count] = reach;
  b.pair[count] = k;
  b.particle[count] = i;
  count += touching;
}

// The three consecutive doubles at base + stride index[q] for q = 0 .. kLanes-1 (a particle's Vec3 at stride 3,
// a pair's history at the law's stride) as x, y and z vectors: one load of three doubles each (the fourth
// lane masked off, so the last one does not read past the array) and a transposition. Faster than three
// gathers on the development machine's AMD cores, where a gather of eight costs about as much as eight
// loads and their shuffles together (bench/BENCHMARKS.md, fifth session).
HWY_INLINE void load_vec3s(const double* base, const std::uint32_t* index, std::size_t stride, V& x, V& y, V& z) {
  const D d;
  if constexpr (kLanes == 4) {
    // p_q = x_q y_q z_q 0; InterleaveLower/Upper work within 128-bit blocks.
    const auto xyz = hn::FirstN(d, 3);
    V p[4];
    for (int q = 0; q < 4; ++q) p[q] = hn::MaskedLoad(xyz, d, base + stride * index[q]);
    const V x01_z01 = hn::InterleaveLower(d, p[0], p[1]), y01_00 = hn::InterleaveUpper(d, p[0], p[1]);
    const V x23_z23 = hn::InterleaveLower(d, p[2], p[3]), y23_00 = hn::InterleaveUpper(d, p[2], p[3]);
    x = hn::ConcatLowerLower(d, x23_z23, x01_z01);
    y = hn::ConcatLowerLower(d, y23_00, y01_00);
    z = hn::ConcatUpperUpper(d, x23_z23, x01_z01);
  } else {
    // Two particles per vector (x y z 0 x y z 0), then even and odd lanes twice over.
    const hn::Half<D> dh;
    const auto xyz = hn::FirstN(dh, 3);
    V two[4];
    for (int q = 0; q < 4; ++q)
      two[q] = hn::Combine(d, hn::MaskedLoad(xyz, dh, base + stride * index[2 * q + 1]),
                           hn::MaskedLoad(xyz, dh, base + stride * index[2 * q]));
    const V xz03 = hn::ConcatEven(d, two[1], two[0]), y03 = hn::ConcatOdd(d, two[1], two[0]);  // y0 0 y1 0 ..
    const V xz47 = hn::ConcatEven(d, two[3], two[2]), y47 = hn::ConcatOdd(d, two[3], two[2]);
    x = hn::ConcatEven(d, xz47, xz03);
    z = hn::ConcatOdd(d, xz47, xz03);
    y = hn::ConcatEven(d, y47, y03);
  }
}

// The positions of kLanes particles (index[0..kLanes-1]).
HWY_INLINE void load_positions(const double* position, const std::uint32_t* index, V& x, V& y, V& z) {
  load_vec3s(position, index, 3, x, y, z);
}

// The contacts' lanes packed to the front in order, as a lane permutation: kCompress.packed[bits] holds, four
// bits per output lane, the input lane each output lane takes (the lanes whose bit is set, ascending; the
// rest of the lanes are left at 0 and never read). Highway 1.0's Compress keeps its table in a local array,
// which GCC 12 copies onto the stack at every call (512 bytes at AVX2; its cost: bench/BENCHMARKS.md,
// issue #19); this static one is read in place.
struct CompressTable {
  std::uint32_t packed[1u << kLanes];
  constexpr CompressTable() : packed{} {
    for (std::uint32_t bits = 0; bits < (1u << kLanes); ++bits) {
      std::uint32_t out = 0;
      for (std::uint32_t l = 0; l < kLanes; ++l)
        if (bits >> l & 1u) packed[bits] |= l << (4 * out++);
    }
  }
};
alignas(64) constexpr CompressTable kCompress{};

// The permutation for the lanes whose bit is set, for vectors of kLanes doubles and of kLanes indices.
using DU32 = hn::Rebind<std::uint32_t, D>;
struct Packing {
  decltype(hn::IndicesFromVec(D(), hn::Zero(hn::RebindToUnsigned<D>()))) doubles;
  decltype(hn::IndicesFromVec(DU32(), hn::Zero(DU32()))) indices;
};
HWY_INLINE Packing packing(unsigned bits) {
  const D d;
  const hn::RebindToUnsigned<D> du64;
  const DU32 du32;
  const std::uint32_t packed = kCompress.packed[bits];
  const auto shifts64 = hn::ShiftLeft<2>(hn::Iota(du64, 0));  // 4 l in lane l
  const auto shifts32 = hn::ShiftLeft<2>(hn::Iota(du32, 0));
  const auto lane64 = hn::And(hn::Set(du64, packed) >> shifts64, hn::Set(du64, 0xf));
  const auto lane32 = hn::And(hn::Set(du32, packed) >> shifts32, hn::Set(du32, 0xfu));
  return {hn::IndicesFromVec(d, lane64), hn::IndicesFromVec(du32, lane32)};
}

// fast_minimum_image in lanes: d - L ((d / L + 1.5 2^52) - 1.5 2^52).
HWY_INLINE V minimum_image(V d, V period, V inverse_period, V round) {
  return hn::Sub(d, hn::Mul(period, hn::Sub(hn::Add(hn::Mul(d, inverse_period), round), round)));
}

// The flags of kLanes pairs (in_contact, bytes of 0 or 1: PairForces) as lane bits and back, in scalar
// arithmetic: byte l's bit lands in bit 56 + l of the product (the multiplier's terms never overlap, so
// nothing carries), and bit l of four lanes in byte l (likewise).
HWY_INLINE unsigned flag_bits(const std::uint8_t* flags) {
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, flags, kLanes);
  return static_cast<unsigned>((bytes * 0x0102040810204080ull) >> 56);
}
HWY_INLINE void store_flags(unsigned bits, std::uint8_t* flags) {
  auto four = [](std::uint64_t b) { return (b * 0x00204081ull) & 0x01010101ull; };
  const std::uint64_t bytes = four(bits & 0xfu) | four(bits >> 4 & 0xfu) << 32;
  std::memcpy(flags, &bytes, kLanes);
}

// Each group of kLanes pairs: both particles' positions (load_positions), the test as a mask, the flags as
// bits, and the contacts packed to the front of the vectors (in order: a lane permutation, see
// CompressTable) and stored at the batch's end; a group may write kLanes lanes, so it needs that many free.
// A permutation in registers and an ordinary store rather than a compressing store to memory, which is slow
// on AMD's cores. One compilation per kind of scene (periodic or not, equal spheres or not), the sweep's
// inputs in locals: a store of the flags (bytes, which may alias anything) would otherwise make the compiler
// reload them from `in` at every group.
template <bool kPeriodic, bool kEqualSpheres>
std::uint32_t sweep_pairs_of(const PairSweep& in, std::uint32_t k, std::uint32_t k_end, ContactBatch& b) {
  const D d;
  const hn::Rebind<std::uint32_t, D> du;  // kLanes indices
  const hn::Rebind<std::int32_t, D> di32;
  const hn::Rebind<std::int64_t, D> di64;
  constexpr int kWidth = static_cast<int>(kLanes);
  const double* const position = in.position;
  const double* const radius = in.radius;
  const std::uint32_t* const partner = in.partner;
  const std::uint32_t* const pair_row = in.pair_row;
  std::uint8_t* const in_contact = in.in_contact;
  double* const history = in.history;
  const std::size_t history_doubles = in.history_doubles;
  const std::uint32_t prefetch_ahead = in.prefetch_ahead, last = in.particles - 1;
  double* const out_dx = b.dx;
  double* const out_dy = b.dy;
  double* const out_dz = b.dz;
  double* const out_dist_sq = b.dist_sq;
  double* const out_reach = b.reach;
  std::uint32_t* const out_pair = b.pair;
  std::uint32_t* const out_particle = b.particle;
  int count = b.count;
  const V reach_equal = hn::Set(d, in.reach);
  const V round = hn::Set(d, 6755399441055744.0);
  V period[3], inverse_period[3];
  for (int a = 0; a < 3; ++a) period[a] = hn::Set(d, in.period[a]), inverse_period[a] = hn::Set(d, in.inverse_period[a]);
  const auto lanes = hn::Iota(du, 0);
  // The flush reads these pairs' histories soon (those of the contacts, more than half): their lines are
  // fetched now. The hardware did not (they were the flush's costliest loads in perf): every line from the
  // group's first byte to its last. (A law without history has nothing to fetch.)
  const std::size_t history_bytes = kLanes * sizeof(double) * history_doubles;
  for (; k + kLanes <= k_end && count <= ContactBatch::kCapacity - kWidth; k += kWidth) {
    const char* h = reinterpret_cast<const char*>(history + std::size_t{k} * history_doubles);
    for (std::size_t offset = 0; offset < history_bytes; offset += 64) hwy::Prefetch(h + offset);
    if (history_bytes > 0) hwy::Prefetch(h + history_bytes - 1);
    // Likewise the positions of the partners to come: a particle's position is first read as the partner
    // of a row up to prefetch_ahead places before it.
    const std::uint32_t ahead = std::min(pair_row[k] + prefetch_ahead, last);
    hwy::Prefetch(position + 3 * std::size_t{ahead});
    const auto j = hn::LoadU(du, partner + k);
    const auto i = hn::LoadU(du, pair_row + k);
    V xj, yj, zj, xi, yi, zi;
    load_positions(position, partner + k, xj, yj, zj);
    load_positions(position, pair_row + k, xi, yi, zi);
    V dx = hn::Sub(xj, xi), dy = hn::Sub(yj, yi), dz = hn::Sub(zj, zi);
    if constexpr (kPeriodic) {
      dx = minimum_image(dx, period[0], inverse_period[0], round);
      dy = minimum_image(dy, period[1], inverse_period[1], round);
      dz = minimum_image(dz, period[2], inverse_period[2], round);
    }
    const V dist_sq = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
    V reach = reach_equal;
    if constexpr (!kEqualSpheres) {
      const V ri = hn::GatherIndex(d, radius, hn::PromoteTo(di64, hn::BitCast(di32, i)));
      const V rj = hn::GatherIndex(d, radius, hn::PromoteTo(di64, hn::BitCast(di32, j)));
      reach = hn::Add(ri, rj);
    }
    std::uint8_t touching_lanes = 0;  // bit l: lane l (kLanes <= 8)
    hn::StoreMaskBits(d, hn::Lt(dist_sq, hn::Mul(reach, reach)), &touching_lanes);
    const unsigned touching = touching_lanes;
    // The old flags say which contacts just opened (rare: a scalar loop clears their histories).
    const unsigned was = flag_bits(in_contact + k);
    store_flags(touching, in_contact + k);
    for (unsigned opened = was & ~touching & 0xffu; opened != 0; opened &= opened - 1)
      std::fill_n(history + std::size_t{k + static_cast<std::uint32_t>(std::countr_zero(opened))} * history_doubles,
                  history_doubles, 0.0);
    const Packing pack = packing(touching);
    hn::StoreU(hn::TableLookupLanes(dx, pack.doubles), d, out_dx + count);
    hn::StoreU(hn::TableLookupLanes(dy, pack.doubles), d, out_dy + count);
    hn::StoreU(hn::TableLookupLanes(dz, pack.doubles), d, out_dz + count);
    hn::StoreU(hn::TableLookupLanes(dist_sq, pack.doubles), d, out_dist_sq + count);
    if constexpr (!kEqualSpheres) hn::StoreU(hn::TableLookupLanes(reach, pack.doubles), d, out_reach + count);
    hn::StoreU(hn::TableLookupLanes(hn::Add(hn::Set(du, k), lanes), pack.indices), du, out_pair + count);
    hn::StoreU(hn::TableLookupLanes(i, pack.indices), du, out_particle + count);
    count += std::popcount(touching);
  }
  // Fewer than kLanes pairs left (and at least kLanes lanes free): one at a time.
  if (count <= ContactBatch::kCapacity - kWidth)
    for (; k < k_end; ++k) sweep_one_pair(in, k, b, count);
  b.count = count;
  return k;
}

std::uint32_t SweepPairs(const PairSweep& in, std::uint32_t k, std::uint32_t k_end, ContactBatch& b) {
  const bool equal = in.radius == nullptr;
  if (in.periodic) return equal ? sweep_pairs_of<true, true>(in, k, k_end, b) : sweep_pairs_of<true, false>(in, k, k_end, b);
  return equal ? sweep_pairs_of<false, true>(in, k, k_end, b) : sweep_pairs_of<false, false>(in, k, k_end, b);
}

// The flush's gather: kLanes contacts at a time. Lanes past b.count repeat the last contact (valid indices;
// the batch's capacity is a multiple of every level's kLanes, so the stores stay inside it). The inputs in
// locals, as the sweep's: a vector store (may alias anything) would otherwise make the compiler reload them
// from `in` (paired A/B at avx2: 1.05x Table 1's law, 1.02x LIGGGHTS'; at AVX-512 1.00x).
void GatherContacts(const ContactGather& in, ContactBatch& b) {
  static_assert(ContactBatch::kCapacity % kLanes == 0);
  const D d;
  const int count = b.count;
  const int history_vectors = static_cast<int>(in.history_doubles / 3);
  const std::uint32_t* const partner = in.partner;
  const double* const velocity = in.velocity;
  const double* const angular_velocity = in.angular_velocity;
  const double* const history = in.history;
  const std::size_t history_doubles = in.history_doubles;
  const std::uint32_t prefetch_ahead = in.prefetch_ahead, last = in.last;
  alignas(64) std::uint32_t i_index[kLanes], j_index[kLanes], k_index[kLanes];
  for (int l = 0; l < count; l += static_cast<int>(kLanes)) {
    for (std::size_t q = 0; q < kLanes; ++q) {
      const int m = std::min(l + static_cast<int>(q), count - 1);
      const std::uint32_t i = b.particle[m], k = b.pair[m];
      i_index[q] = i;
      k_index[q] = k;
      j_index[q] = partner[k];
    }
    // A particle's velocities are first read as the partner of a row up to prefetch_ahead places before
    // it, long after the last step wrote them: fetch them that far ahead (as the scalar gather). The
    // vector's contacts come from two or three consecutive rows (a row has about 2.5 contacts), so the
    // lines ahead of its first and its last particle cover them: 4 prefetches instead of one pair per lane,
    // which took load slots from the gather itself.
    for (const std::uint32_t i : {i_index[0], i_index[kLanes - 1]}) {
      const std::size_t ahead = std::min(i + prefetch_ahead, last);
      hwy::Prefetch(velocity + 3 * ahead);
      hwy::Prefetch(angular_velocity + 3 * ahead);
    }
    V xi, yi, zi, xj, yj, zj;
    load_vec3s(velocity, i_index, 3, xi, yi, zi);
    load_vec3s(velocity, j_index, 3, xj, yj, zj);
    hn::Store(hn::Sub(xi, xj), d, b.vx + l);
    hn::Store(hn::Sub(yi, yj), d, b.vy + l);
    hn::Store(hn::Sub(zi, zj), d, b.vz + l);
    load_vec3s(angular_velocity, i_index, 3, xi, yi, zi);
    hn::Store(xi, d, b.wix + l), hn::Store(yi, d, b.wiy + l), hn::Store(zi, d, b.wiz + l);
    load_vec3s(angular_velocity, j_index, 3, xj, yj, zj);
    hn::Store(xj, d, b.wjx + l), hn::Store(yj, d, b.wjy + l), hn::Store(zj, d, b.wjz + l);
    for (int s = 0; s < history_vectors; ++s) {
      load_vec3s(history + 3 * s, k_index, history_doubles, xi, yi, zi);
      hn::Store(xi, d, b.history[3 * s] + l);
      hn::Store(yi, d, b.history[3 * s + 1] + l);
      hn::Store(zi, d, b.history[3 * s + 2] + l);
    }
  }
}

// The rebuild's candidate test: kLanes consecutive candidates a vector (their Vec3s by LoadInterleaved3),
// the last vector of a run masked to the run; the survivors packed to the front as the pair test's contacts.
// Runs are a few cells long (the x-neighbours of a cell are consecutive), so every run is one or two vectors.
std::uint32_t CollectCandidates(const CandidateTest& in, const std::uint32_t* runs, int run_count,
                                std::uint32_t* out) {
  const D d;
  const DU32 du;
  const hn::Rebind<std::int32_t, D> di32;
  const double* const position = in.position;
  const double* const radius = in.radius;
  const std::uint32_t* const particle = in.particle;
  const V xi = hn::Set(d, in.position_i[0]), yi = hn::Set(d, in.position_i[1]), zi = hn::Set(d, in.position_i[2]);
  const V ri = hn::Set(d, in.radius_i), skin = hn::Set(d, in.skin);
  const V round = hn::Set(d, 6755399441055744.0);
  V period[3], inverse_period[3];
  for (int a = 0; a < 3; ++a) period[a] = hn::Set(d, in.period[a]), inverse_period[a] = hn::Set(d, in.inverse_period[a]);
  // j > i as signed 32-bit lanes: the caller (NeighborList::build) uses the lanes only below 2^31 particles.
  const auto i_lanes = hn::Set(di32, static_cast<std::int32_t>(in.i));
  const bool periodic = in.periodic;
  std::uint32_t kept = 0;
  for (int r = 0; r < run_count; ++r) {
    const std::uint32_t end = runs[2 * r + 1];
    for (std::uint32_t k = runs[2 * r]; k < end; k += static_cast<std::uint32_t>(kLanes)) {
      V x, y, z;
      hn::LoadInterleaved3(d, position + 3 * std::size_t{k}, x, y, z);
      V dx = hn::Sub(x, xi), dy = hn::Sub(y, yi), dz = hn::Sub(z, zi);
      if (periodic) {
        dx = minimum_image(dx, period[0], inverse_period[0], round);
        dy = minimum_image(dy, period[1], inverse_period[1], round);
        dz = minimum_image(dz, period[2], inverse_period[2], round);
      }
      const V dist_sq = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
      const V reach = hn::Add(hn::Add(ri, hn::LoadU(d, radius + k)), skin);
      const auto j = hn::LoadU(du, particle + k);
      std::uint8_t near_lanes = 0, later_lanes = 0;
      hn::StoreMaskBits(d, hn::Lt(dist_sq, hn::Mul(reach, reach)), &near_lanes);
      hn::StoreMaskBits(di32, hn::Gt(hn::BitCast(di32, j), i_lanes), &later_lanes);
      const std::uint32_t valid = end - k >= kLanes ? (1u << kLanes) - 1 : (1u << (end - k)) - 1;
      const unsigned keep = near_lanes & later_lanes & valid;
      hn::StoreU(hn::TableLookupLanes(j, packing(keep).indices), du, out + kept);
      kept += static_cast<std::uint32_t>(std::popcount(keep));
    }
  }
  return kept;
}

// Lane l of part q (0, 1, 2) of kLanes particles' Vec3s holds component (kLanes q + l) % 3 of particle
// (kLanes q + l) / 3: spread_index says which particle, for the table lookups that spread a per-particle
// value over its three lanes.
struct SpreadIndex {
  std::int64_t particle[3][kLanes];
  constexpr SpreadIndex() : particle{} {
    for (std::size_t q = 0; q < 3; ++q)
      for (std::size_t l = 0; l < kLanes; ++l) particle[q][l] = static_cast<std::int64_t>((kLanes * q + l) / 3);
  }
};
alignas(64) constexpr SpreadIndex kSpreadIndex{};

// One group of `count` particles from `first` (count = kLanes except in a range's last group, whose loads
// and stores are masked so that nothing past `end` is read or written).
template <bool kFull>
HWY_INLINE bool kick_drift_group(const KickLanes& in, std::size_t first, std::size_t count) {
  const D d;
  const V half_dt = hn::Set(d, in.half_dt_s), dt = hn::Set(d, in.dt_s);
  const auto particles = hn::FirstN(d, count);
  auto load_per_particle = [&](const double* p) {  // 1 in the lanes of missing particles: no 0 divisor
    if constexpr (kFull) return hn::LoadU(d, p);
    else return hn::IfThenElse(particles, hn::MaskedLoad(particles, d, p), hn::Set(d, 1.0));
  };
  // System::half_kick: v += (half_dt / m) F, w += (half_dt / I) T.
  const V kv = hn::Div(half_dt, load_per_particle(in.mass + first));
  const V kw = hn::Div(half_dt, load_per_particle(in.inertia + first));
  alignas(64) double d_sq[3 * kLanes];  // (x - x_ref)^2 per component, interleaved as the Vec3s
  for (std::size_t part = 0; part < 3; ++part) {
    const std::size_t at = 3 * first + kLanes * part;
    const std::size_t valid = 3 * count > kLanes * part ? std::min(kLanes, 3 * count - kLanes * part) : 0;
    const auto m = hn::FirstN(d, valid);
    auto load = [&](const double* p) {
      if constexpr (kFull) return hn::LoadU(d, p + at);
      else return hn::MaskedLoad(m, d, p + at);
    };
    auto store = [&](V v, double* p) {
      if constexpr (kFull) hn::StoreU(v, d, p + at);
      else hn::BlendedStore(v, m, d, p + at);
    };
    const auto spread = hn::SetTableIndices(d, kSpreadIndex.particle[part]);
    const V sv = hn::TableLookupLanes(kv, spread), sw = hn::TableLookupLanes(kw, spread);
    const V f = load(in.force), t = load(in.torque);
    V v = hn::Add(load(in.velocity), hn::Mul(sv, f));
    V w = hn::Add(load(in.angular_velocity), hn::Mul(sw, t));
    if (in.drift) {  // System::drift: the next step's half kick, then x += dt v
      v = hn::Add(v, hn::Mul(sv, f));
      w = hn::Add(w, hn::Mul(sw, t));
      const V x = hn::Add(load(in.position), hn::Mul(dt, v));
      store(x, in.position);
      if (in.reference) {
        const V dxyz = hn::Sub(x, load(in.reference));
        hn::Store(hn::Mul(dxyz, dxyz), d, d_sq + kLanes * part);
      }
    }
    store(v, in.velocity);
    store(w, in.angular_velocity);
  }
  if (!(in.drift && in.reference)) return false;
  // NeighborList::moved_past_half_skin: !((dx^2 + dy^2) + dz^2 <= (skin/2)^2), so a NaN counts as moved.
  V x2, y2, z2;
  hn::LoadInterleaved3(d, d_sq, x2, y2, z2);
  const V r2 = hn::Add(hn::Add(x2, y2), z2);
  return !hn::AllFalse(d, hn::AndNot(hn::Le(r2, hn::Set(d, in.half_skin_sq)), particles));
}

bool KickDrift(const KickLanes& in, std::size_t begin, std::size_t end) {
  bool moved = false;
  std::size_t i = begin;
  for (; i + kLanes <= end; i += kLanes)
    if (kick_drift_group<true>(in, i, kLanes)) moved = true;
  if (i < end && kick_drift_group<false>(in, i, end - i)) moved = true;
  return moved;
}

// Model A's rolling torque (law/contact_law.hpp rolling_torque_on_particle, added as forces.cpp's
// add_rolling_torque adds it): kLanes particles at a time, their Vec3s split into x, y and z vectors; the
// scalar code's branches become selects (its early return for zero resistance keeps the torque as it is,
// here a select of the unchanged torque). The last particles of the range (fewer than kLanes) go through
// the scalar function itself.
void RollingTorque(const RollingLanes& in, std::size_t begin, std::size_t end) {
  const D d;
  const V dt = hn::Set(d, in.dt_s), zero = hn::Zero(d);
  std::size_t i = begin;
  for (; i + kLanes <= end; i += kLanes) {
    const V resistance = hn::LoadU(d, in.resistance + i);
    if (hn::AllTrue(d, hn::Eq(resistance, zero))) continue;  // no contact with rolling resistance
    V tx, ty, tz, wx, wy, wz;
    hn::LoadInterleaved3(d, in.torque + 3 * i, tx, ty, tz);
    hn::LoadInterleaved3(d, in.angular_velocity + 3 * i, wx, wy, wz);
    // needed = -((I/dt) w) - T; |needed| = sqrt((x^2 + y^2) + z^2)
    const V s = hn::Div(hn::LoadU(d, in.inertia + i), dt);
    const V nx = hn::Sub(hn::Neg(hn::Mul(s, wx)), tx);
    const V ny = hn::Sub(hn::Neg(hn::Mul(s, wy)), ty);
    const V nz = hn::Sub(hn::Neg(hn::Mul(s, wz)), tz);
    const V magnitude = hn::Sqrt(hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz)));
    const auto within = hn::Le(magnitude, resistance);
    const V scale = hn::Div(resistance, magnitude);
    const auto keep = hn::Eq(resistance, zero);
    auto add = [&](V t, V n) { return hn::IfThenElse(keep, t, hn::Add(t, hn::IfThenElse(within, n, hn::Mul(scale, n)))); };
    hn::StoreInterleaved3(add(tx, nx), add(ty, ny), add(tz, nz), d, in.torque + 3 * i);
  }
  for (; i < end; ++i) {
    const double resistance = in.resistance[i];
    if (resistance == 0) continue;
    const PlainVec3 torque(in.torque[3 * i], in.torque[3 * i + 1], in.torque[3 * i + 2]);
    const PlainVec3 omega(in.angular_velocity[3 * i], in.angular_velocity[3 * i + 1], in.angular_velocity[3 * i + 2]);
    const PlainVec3 t = torque + rolling_torque_on_particle(resistance, omega, torque, in.inertia[i], in.dt_s);
    in.torque[3 * i] = t.x, in.torque[3 * i + 1] = t.y, in.torque[3 * i + 2] = t.z;
  }
}
#endif  // HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dem {
// The dispatch: the compilation of the level in use. The levels' CPU requirements are Highway's targets'
// (step/contact_batch.cpp best_simd_level), so a level at or below the best runs on this CPU.
#if !(HWY_TARGETS & HWY_AVX2) || !(HWY_TARGETS & HWY_AVX3)
#error "step/simd_kernels.cpp: Highway did not compile its AVX2 and AVX-512 targets"
#endif

bool has_lane_kernels(SimdLevel level) { return level == SimdLevel::Avx2 || level == SimdLevel::Avx512; }

namespace {
[[noreturn]] void no_lane_kernels(const char* what, SimdLevel level) {
  throw std::logic_error(std::string(what) + ": no lane kernels at SIMD level '" + simd_level_name(level) + "'");
}
}  // namespace

std::uint32_t sweep_pairs(SimdLevel level, const PairSweep& in, std::uint32_t k, std::uint32_t k_end,
                          ContactBatch& b) {
  switch (level) {
    case SimdLevel::Avx2: return N_AVX2::SweepPairs(in, k, k_end, b);
    case SimdLevel::Avx512: return N_AVX3::SweepPairs(in, k, k_end, b);
    case SimdLevel::Baseline: break;
  }
  no_lane_kernels("sweep_pairs", level);
}

void gather_contacts(SimdLevel level, const ContactGather& in, ContactBatch& b) {
  if (in.history_doubles > 3 * kMaxHistoryVectors || in.history_doubles % 3 != 0)
    throw std::logic_error("gather_contacts: " + std::to_string(in.history_doubles) +
                           " history doubles per pair, expected a multiple of 3 up to " +
                           std::to_string(3 * kMaxHistoryVectors));
  switch (level) {
    case SimdLevel::Avx2: return N_AVX2::GatherContacts(in, b);
    case SimdLevel::Avx512: return N_AVX3::GatherContacts(in, b);
    case SimdLevel::Baseline: break;
  }
  no_lane_kernels("gather_contacts", level);
}

std::uint32_t collect_candidates(SimdLevel level, const CandidateTest& in, const std::uint32_t* runs, int run_count,
                                 std::uint32_t* out) {
  switch (level) {
    case SimdLevel::Avx2: return N_AVX2::CollectCandidates(in, runs, run_count, out);
    case SimdLevel::Avx512: return N_AVX3::CollectCandidates(in, runs, run_count, out);
    case SimdLevel::Baseline: break;
  }
  no_lane_kernels("collect_candidates", level);
}

bool kick_drift(SimdLevel level, const KickLanes& in, std::size_t begin, std::size_t end) {
  switch (level) {
    case SimdLevel::Avx2: return N_AVX2::KickDrift(in, begin, end);
    case SimdLevel::Avx512: return N_AVX3::KickDrift(in, begin, end);
    case SimdLevel::Baseline: break;
  }
  no_lane_kernels("kick_drift", level);
}

void rolling_torque(SimdLevel level, const RollingLanes& in, std::size_t begin, std::size_t end) {
  switch (level) {
    case SimdLevel::Avx2: return N_AVX2::RollingTorque(in, begin, end);
    case SimdLevel::Avx512: return N_AVX3::RollingTorque(in, begin, end);
    case SimdLevel::Baseline: break;
  }
  no_lane_kernels("rolling_torque", level);
}
}  // namespace dem
#endif  // HWY_ONCE
