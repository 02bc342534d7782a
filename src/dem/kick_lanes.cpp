#include "kick_lanes.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which its -Wmaybe-uninitialized reports at
// every inlined use (GCC bug 105593); nothing here reads an undefined value.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace dem {
namespace {
#define DEM_AVX512 gnu::target("avx512f,avx512dq,avx512vl,avx512bw")

// Lane l of part q (0, 1, 2) of eight particles' Vec3s holds component (8q + l) % 3 of particle (8q + l) / 3.
// spread: a per-particle value into those lanes; lanes: the particle mask as the three parts' lane masks.
[[DEM_AVX512, gnu::always_inline]] inline __m512d spread(__m512d per_particle, int part) {
  static const long long index[3][8] = {{0, 0, 0, 1, 1, 1, 2, 2}, {2, 3, 3, 3, 4, 4, 4, 5}, {5, 5, 6, 6, 6, 7, 7, 7}};
  return _mm512_permutexvar_pd(_mm512_loadu_si512(index[part]), per_particle);
}
inline __mmask8 lanes(unsigned particles, int part) {
  if (particles == 0xffu) return 0xff;  // every group but a range's last
  unsigned bits = 0;  // three bits per particle
  for (int p = 0; p < 8; ++p)
    if (particles >> p & 1u) bits |= 7u << (3 * p);
  return static_cast<__mmask8>(bits >> (8 * part));
}
}  // namespace

[[DEM_AVX512]] bool kick_drift_avx512(const KickLanes& in, std::size_t begin, std::size_t end) {
  const __m512d half_dt = _mm512_set1_pd(in.half_dt_s), dt = _mm512_set1_pd(in.dt_s);
  const __m512d limit = _mm512_set1_pd(in.half_skin_sq);
  // Deinterleaving the squared displacements (x y z per particle over three parts) into x, y and z lanes.
  // First from parts 0 and 1 (the first five or six particles), then the rest from part 2.
  const __m512i from01_x = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0);
  const __m512i from01_y = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0);
  const __m512i from01_z = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0);
  const __m512i with2_x = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i with2_y = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i with2_z = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  bool moved = false;
  for (std::size_t i = begin; i < end; i += 8) {
    const unsigned count = end - i >= 8 ? 8u : static_cast<unsigned>(end - i);
    const __mmask8 finish = static_cast<__mmask8>((1u << count) - 1);  // the last group may be partial
    // System::half_kick: v += (half_dt / m) F, w += (half_dt / I) T.
    const __m512d kv = _mm512_div_pd(half_dt, _mm512_mask_loadu_pd(_mm512_set1_pd(1.0), finish, in.mass + i));
    const __m512d kw = _mm512_div_pd(half_dt, _mm512_mask_loadu_pd(_mm512_set1_pd(1.0), finish, in.inertia + i));
    __m512d d_sq[3] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
    for (int part = 0; part < 3; ++part) {
      const __mmask8 m = lanes(finish, part);
      const std::size_t at = 3 * i + 8 * static_cast<std::size_t>(part);
      const __m512d sv = spread(kv, part), sw = spread(kw, part);
      const __m512d f = _mm512_maskz_loadu_pd(m, in.force + at), t = _mm512_maskz_loadu_pd(m, in.torque + at);
      __m512d v = _mm512_add_pd(_mm512_maskz_loadu_pd(m, in.velocity + at), _mm512_mul_pd(sv, f));
      __m512d w = _mm512_add_pd(_mm512_maskz_loadu_pd(m, in.angular_velocity + at), _mm512_mul_pd(sw, t));
      if (in.drift) {  // System::drift: the next step's half kick, then x += dt v
        v = _mm512_add_pd(v, _mm512_mul_pd(sv, f));
        w = _mm512_add_pd(w, _mm512_mul_pd(sw, t));
        const __m512d x = _mm512_add_pd(_mm512_maskz_loadu_pd(m, in.position + at), _mm512_mul_pd(dt, v));
        _mm512_mask_storeu_pd(in.position + at, m, x);
        if (in.reference) {
          const __m512d d = _mm512_sub_pd(x, _mm512_maskz_loadu_pd(m, in.reference + at));
          d_sq[part] = _mm512_mul_pd(d, d);
        }
      }
      _mm512_mask_storeu_pd(in.velocity + at, m, v);
      _mm512_mask_storeu_pd(in.angular_velocity + at, m, w);
    }
    if (in.drift && in.reference) {  // System::past_half_skin: !((dx^2 + dy^2) + dz^2 <= (skin/2)^2)
      const __m512d x2 = _mm512_permutex2var_pd(_mm512_permutex2var_pd(d_sq[0], from01_x, d_sq[1]), with2_x, d_sq[2]);
      const __m512d y2 = _mm512_permutex2var_pd(_mm512_permutex2var_pd(d_sq[0], from01_y, d_sq[1]), with2_y, d_sq[2]);
      const __m512d z2 = _mm512_permutex2var_pd(_mm512_permutex2var_pd(d_sq[0], from01_z, d_sq[1]), with2_z, d_sq[2]);
      const __m512d r2 = _mm512_add_pd(_mm512_add_pd(x2, y2), z2);
      if (_mm512_mask_cmp_pd_mask(finish, r2, limit, _CMP_NLE_UQ) != 0) moved = true;
    }
  }
  return moved;
}

}  // namespace dem
#endif
