#include "contact_batch.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <stdexcept>
#include <string>

#if defined(DEM_HAVE_X86_SIMD_LEVELS)
#include <immintrin.h>
#endif

namespace dem {
namespace {
SimdLevel detect() {
#if defined(DEM_HAVE_X86_SIMD_LEVELS)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512bw"))
    return SimdLevel::Avx512;
  if (__builtin_cpu_supports("avx2")) return SimdLevel::Avx2;
#endif
  return SimdLevel::Baseline;
}

SimdLevel initial_level() {
  const char* env = std::getenv("DEM_SIMD");
  if (env == nullptr || *env == '\0') return best_simd_level();
  const std::string name = env;
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (name != simd_level_name(level)) continue;
    if (level > best_simd_level())
      throw std::invalid_argument("DEM_SIMD = '" + name + "': this CPU supports at most '" +
                                  simd_level_name(best_simd_level()) + "'");
    return level;
  }
  throw std::invalid_argument("DEM_SIMD = '" + name + "': expected baseline, avx2 or avx512");
}
}  // namespace

SimdLevel best_simd_level() {
  static const SimdLevel best = detect();
  return best;
}

namespace {
// Read on first use, not at start-up, so that a bad DEM_SIMD is an exception the program reports.
SimdLevel& level_in_use() {
  static SimdLevel level = initial_level();
  return level;
}
}  // namespace

SimdLevel simd_level() { return level_in_use(); }

void set_simd_level(SimdLevel level) {
  if (level > best_simd_level())
    throw std::invalid_argument(std::string("set_simd_level: this CPU supports at most '") +
                                simd_level_name(best_simd_level()) + "', not '" + simd_level_name(level) + "'");
  level_in_use() = level;
}

#if defined(DEM_HAVE_X86_SIMD_LEVELS)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which its -Wmaybe-uninitialized reports at
// every inlined use (GCC bug 105593, fixed in later releases); nothing here reads an undefined value.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace {
// One pair, in scalar arithmetic: the lanes' expressions (and the scalar sweep's: Vec3 subtraction,
// fast_minimum_image, squaredNorm = (x^2 + y^2) + z^2).
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] inline void sweep_one_pair(const PairSweep& in, std::uint32_t k,
                                                                               ContactBatch& b, int& count) {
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
  if (was_touching > touching) in.history[k] = ContactHistory{};
  b.dx[count] = d[0], b.dy[count] = d[1], b.dz[count] = d[2];
  b.dist_sq[count] = dist_sq;
  if (in.radius) b.reach[count] = reach;
  b.pair[count] = k;
  b.particle[count] = i;
  count += touching;
}

// 8 doubles from base[index[l]] (scale 8). The masked form with a zero source: the plain intrinsic starts from
// an undefined register, which GCC 12 warns about.
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw"), gnu::always_inline]] inline __m512d gather(__m256i index,
                                                                                             const double* base) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, index, base, 8);
}

// The positions of eight particles (index[0..7]) as x, y and z lanes: eight loads of three doubles (the
// fourth masked off, so the last particle's does not read past the array) and a transposition. Faster than
// three gathers on this machine's AMD cores, where a gather of eight costs about as much as eight loads and
// their shuffles together (measured: an AVX-512 gather in the flush made the step 8 % slower).
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw"), gnu::always_inline]] inline void load_positions(
    const double* position, const std::uint32_t* index, __m512d& x, __m512d& y, __m512d& z) {
  __m512d two[4];  // particles 2q and 2q + 1: x y z 0 x y z 0
  for (int q = 0; q < 4; ++q) {
    const __m256d first = _mm256_maskz_loadu_pd(0x7, position + 3 * std::size_t{index[2 * q]});
    const __m256d second = _mm256_maskz_loadu_pd(0x7, position + 3 * std::size_t{index[2 * q + 1]});
    two[q] = _mm512_insertf64x4(_mm512_zextpd256_pd512(first), second, 1);
  }
  // a = x0 x2 z0 z2 x1 x3 z1 z3, b = y0 y2 0 0 y1 y3 0 0; c and d likewise for particles 4-7.
  const __m512d a = _mm512_unpacklo_pd(two[0], two[1]), b = _mm512_unpackhi_pd(two[0], two[1]);
  const __m512d c = _mm512_unpacklo_pd(two[2], two[3]), d = _mm512_unpackhi_pd(two[2], two[3]);
  const __m512i first_half = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);
  const __m512i second_half = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  x = _mm512_permutex2var_pd(a, first_half, c);
  y = _mm512_permutex2var_pd(b, first_half, d);
  z = _mm512_permutex2var_pd(a, second_half, c);
}

// fast_minimum_image in lanes: d - L ((d / L + 1.5 2^52) - 1.5 2^52).
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw"), gnu::always_inline]] inline __m512d minimum_image(
    __m512d d, double period, double inverse_period, __m512d round) {
  const __m512d wraps = _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(d, _mm512_set1_pd(inverse_period)), round), round);
  return _mm512_sub_pd(d, _mm512_mul_pd(_mm512_set1_pd(period), wraps));
}
}  // namespace

// Each group of eight: both particles' positions (load_positions), the test as a mask, the flags as bytes,
// and the contacts packed to the front of the lanes (compress, in order) and stored at the batch's end; a
// group may write eight lanes, so it needs eight free. Compress into a register and an ordinary store rather
// than a compressing store to memory, which is slow on AMD's cores.
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] std::uint32_t sweep_pairs_avx512(const PairSweep& in,
                                                                                    std::uint32_t k,
                                                                                    std::uint32_t k_end,
                                                                                    ContactBatch& b) {
  int count = b.count;
  const __m512d reach_equal = _mm512_set1_pd(in.reach);
  const __m512d round = _mm512_set1_pd(6755399441055744.0);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m128i one = _mm_set1_epi8(1);
  for (; k + 8 <= k_end && count <= ContactBatch::kCapacity - 8; k += 8) {
    // The flush reads these pairs' histories soon (those of the contacts, more than half): fetch their
    // lines now. The hardware did not (they were the flush's costliest loads in perf). The eight span 192
    // bytes, so at most four lines: the ones holding bytes 0, 64, 128 and 191.
    const char* h = reinterpret_cast<const char*>(in.history + k);
    for (int offset : {0, 64, 128, 191}) _mm_prefetch(h + offset, _MM_HINT_T0);
    // Likewise the positions of the partners to come: a particle's position is first gathered as the
    // partner of a row up to prefetch_ahead places before it.
    const std::uint32_t ahead = std::min(in.pair_row[k] + in.prefetch_ahead, in.particles - 1);
    _mm_prefetch(reinterpret_cast<const char*>(in.position + 3 * std::size_t{ahead}), _MM_HINT_T0);
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.partner + k));
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.pair_row + k));
    __m512d xj, yj, zj, xi, yi, zi;
    load_positions(in.position, in.partner + k, xj, yj, zj);
    load_positions(in.position, in.pair_row + k, xi, yi, zi);
    __m512d dx = _mm512_sub_pd(xj, xi);
    __m512d dy = _mm512_sub_pd(yj, yi);
    __m512d dz = _mm512_sub_pd(zj, zi);
    if (in.periodic) {
      dx = minimum_image(dx, in.period[0], in.inverse_period[0], round);
      dy = minimum_image(dy, in.period[1], in.inverse_period[1], round);
      dz = minimum_image(dz, in.period[2], in.inverse_period[2], round);
    }
    const __m512d dist_sq =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    __m512d reach = reach_equal;
    if (in.radius)
      reach = _mm512_add_pd(gather(i, in.radius), gather(j, in.radius));
    const __mmask8 touching = _mm512_cmp_pd_mask(dist_sq, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
    // The flags: the old ones say which contacts just opened (rare: a scalar loop clears their histories).
    const __m128i was = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(in.in_contact + k));
    const __mmask8 was_touching = static_cast<__mmask8>(_mm_test_epi8_mask(was, was));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(in.in_contact + k), _mm_maskz_mov_epi8(touching, one));
    for (unsigned opened = was_touching & ~touching & 0xffu; opened != 0; opened &= opened - 1)
      in.history[k + static_cast<std::uint32_t>(std::countr_zero(opened))] = ContactHistory{};
    _mm512_storeu_pd(b.dx + count, _mm512_maskz_compress_pd(touching, dx));
    _mm512_storeu_pd(b.dy + count, _mm512_maskz_compress_pd(touching, dy));
    _mm512_storeu_pd(b.dz + count, _mm512_maskz_compress_pd(touching, dz));
    _mm512_storeu_pd(b.dist_sq + count, _mm512_maskz_compress_pd(touching, dist_sq));
    if (in.radius) _mm512_storeu_pd(b.reach + count, _mm512_maskz_compress_pd(touching, reach));
    const __m256i pair = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lanes);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.pair + count), _mm256_maskz_compress_epi32(touching, pair));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.particle + count), _mm256_maskz_compress_epi32(touching, i));
    count += std::popcount(static_cast<unsigned>(touching));
  }
  // Fewer than eight pairs left (and at least eight lanes free): one at a time.
  if (count <= ContactBatch::kCapacity - 8)
    for (; k < k_end; ++k) sweep_one_pair(in, k, b, count);
  b.count = count;
  return k;
}
#pragma GCC diagnostic pop
#endif

const char* simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::Baseline: return "baseline";
    case SimdLevel::Avx2: return "avx2";
    case SimdLevel::Avx512: return "avx512";
  }
  return "unknown";
}
}  // namespace dem
