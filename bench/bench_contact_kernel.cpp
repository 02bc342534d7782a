// The contact kernel alone (step/contact_batch.hpp evaluate_batch) per contact, at every SIMD level this CPU
// offers, for the study's law (Table 1: viscoelastic Hertz, undamped Mindlin-Deresiewicz, model A rolling)
// and LIGGGHTS' (restitution Hertz, linear spring, relative rolling), next to the throughput of this core's
// divider (vector square roots and divisions, which share it) at the same widths. The kernel computes every
// square root and division of its law in every lane (selects, no branches), so
//   floor per contact = (square roots x t_sqrt + divisions x t_div) / lanes
// is what the divider alone needs; the counters print it beside the measured time (bench/BENCHMARKS.md,
// eleventh session). It bounds the kernel's time from below but does not set it: on a Zen 5's AVX2 lanes a
// variant with a third fewer roots and divisions ran only a tenth faster
// (BENCHMARKS.md, thirteenth session). The counts are the laws' (law/contact_law.hpp, and the kernel's first pass: |d| and
// d / |d|), as the compiled kernels hold them (objdump of evaluate_batch_avx2):
//   Table 1:   5 square roots, 7 divisions;  LIGGGHTS': 7 square roots, 5 divisions.
// Contacts as in the settled base packing: equal 2 mm spheres, overlaps 0.1-10 um, slow motion.
// BM_DividerAloneAvx2: the same roots and divisions with nothing else, and their latencies.
//
// Usage: bench_contact_kernel [--benchmark_filter=...]   (pin it: taskset -c 0)
#include <benchmark/benchmark.h>

#include <immintrin.h>

#include <chrono>
#include <cmath>
#include <random>

#include "law/material.hpp"
#include "step/contact_batch.hpp"

namespace dem {
namespace {

constexpr double kRadius = 1e-3, kDensity = 2500, kDt = 1.69e-5;

ContactBatch settled_contacts() {
  ContactBatch b;
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.0, 1.0);
  const double mass = kDensity * 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius;
  b.count = ContactBatch::kCapacity;
  for (int l = 0; l < b.count; ++l) {
    const double overlap = 1e-7 * std::pow(100.0, positive(rng));
    double n[3] = {unit(rng), unit(rng), unit(rng)};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double dist = 2 * kRadius - overlap;
    b.dx[l] = dist * n[0] / length, b.dy[l] = dist * n[1] / length, b.dz[l] = dist * n[2] / length;
    b.dist_sq[l] = b.dx[l] * b.dx[l] + b.dy[l] * b.dy[l] + b.dz[l] * b.dz[l];
    b.reach[l] = 2 * kRadius;
    b.radius_i[l] = b.radius_j[l] = kRadius;
    b.vx[l] = 1e-4 * unit(rng), b.vy[l] = 1e-4 * unit(rng), b.vz[l] = 1e-4 * unit(rng);
    b.wix[l] = 0.1 * unit(rng), b.wiy[l] = 0.1 * unit(rng), b.wiz[l] = 0.1 * unit(rng);
    b.wjx[l] = 0.1 * unit(rng), b.wjy[l] = 0.1 * unit(rng), b.wjz[l] = 0.1 * unit(rng);
    b.history[0][l] = 1e-2 * overlap * unit(rng), b.history[1][l] = 1e-2 * overlap * unit(rng);
    b.history[2][l] = 1e-2 * overlap * unit(rng);
    b.radius_eff[l] = kRadius / 2, b.sqrt_radius_eff[l] = std::sqrt(kRadius / 2);
    b.mass_eff[l] = mass / 2;
  }
  return b;
}

PairCoefficients packing_pair() {
  const Material m{};  // the base case's glass-like beads: E = 1e7 Pa, nu = 0.29, mu = 0.3, mu_r = 3 um
  return mix(m, m, m);
}

using Table1Law = ContactLaw<HertzViscoelastic, MindlinDeresiewiczUndamped, RollingOwnOmega>;
using LiggghtsLaw = ContactLaw<HertzRestitution, MindlinLinearSpring, RollingRelativeOmega>;

// The divider's throughput: 8 independent chains of vector square roots (or divisions) at the level's width.
enum class DividerOp { Sqrt, Div };
template <DividerOp Op>
[[gnu::target("avx2")]] double divider_avx2(long n) {
  __m256d a[8];
  for (int i = 0; i < 8; ++i) a[i] = _mm256_set1_pd(1.5 + 0.1 * i);
  const __m256d s = _mm256_set1_pd(1.0000001);
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < 8; ++i) a[i] = Op == DividerOp::Sqrt ? _mm256_sqrt_pd(a[i]) : _mm256_div_pd(a[i], s);
  double sum = 0;
  for (int i = 0; i < 8; ++i) sum += a[i][0];
  return sum;
}
// (GCC 12 warns of an uninitialised variable inside its own _mm512_sqrt_pd, _mm512_undefined_pd's.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
template <DividerOp Op>
[[gnu::target("avx512f")]] double divider_avx512(long n) {
  __m512d a[8];
  for (int i = 0; i < 8; ++i) a[i] = _mm512_set1_pd(1.5 + 0.1 * i);
  const __m512d s = _mm512_set1_pd(1.0000001);
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < 8; ++i) a[i] = Op == DividerOp::Sqrt ? _mm512_sqrt_pd(a[i]) : _mm512_div_pd(a[i], s);
  double sum = 0;
  for (int i = 0; i < 8; ++i) sum += a[i][0];
  return sum;
}
#pragma GCC diagnostic pop

// One vector operation's time (ns) at the level, measured here once per run (the floor's inputs).
double divider_ns(SimdLevel level, DividerOp op) {
  const long n = 4'000'000;
  for (int warm = 0; warm < 2; ++warm) {
    const auto start = std::chrono::steady_clock::now();
    double sum = 0;
    if (level == SimdLevel::Avx512)
      sum = op == DividerOp::Sqrt ? divider_avx512<DividerOp::Sqrt>(n) : divider_avx512<DividerOp::Div>(n);
    else
      sum = op == DividerOp::Sqrt ? divider_avx2<DividerOp::Sqrt>(n) : divider_avx2<DividerOp::Div>(n);
    benchmark::DoNotOptimize(sum);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    if (warm == 1) return ns / (8.0 * n);
  }
  return 0;
}

// LIGGGHTS' law's 7 square roots and 5 divisions per vector of four contacts alone (loads, the operations,
// stores; no other arithmetic, no dependence between them): what its kernel would take at the divider floor.
// And the latency of one vector root and one division (a dependent chain of each).
alignas(64) double alone_in[12][ContactBatch::kCapacity], alone_out[12][ContactBatch::kCapacity];
[[gnu::target("avx2")]] void divider_alone_avx2() {
  for (int l = 0; l < ContactBatch::kCapacity; l += 4) {
    for (int q = 0; q < 7; ++q) _mm256_store_pd(&alone_out[q][l], _mm256_sqrt_pd(_mm256_load_pd(&alone_in[q][l])));
    for (int q = 7; q < 12; ++q)
      _mm256_store_pd(&alone_out[q][l],
                      _mm256_div_pd(_mm256_load_pd(&alone_in[q][l]), _mm256_load_pd(&alone_in[q - 7][l])));
  }
}
template <DividerOp Op>
[[gnu::target("avx2")]] double divider_latency_avx2_ns(long n) {
  __m256d a = _mm256_set1_pd(1.7);
  const __m256d s = _mm256_set1_pd(1.0000001);
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) a = Op == DividerOp::Sqrt ? _mm256_sqrt_pd(a) : _mm256_div_pd(a, s);
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  benchmark::DoNotOptimize(a);
  return ns / static_cast<double>(n);
}
void BM_DividerAloneAvx2(benchmark::State& state) {
  if (best_simd_level() < SimdLevel::Avx2) {
    state.SkipWithError("this CPU lacks AVX2");
    return;
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> value(1e-7, 1e-3);
  for (auto& row : alone_in)
    for (double& x : row) x = value(rng);
  for (auto _ : state) {
    divider_alone_avx2();
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_contact"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * ContactBatch::kCapacity,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["sqrt_latency_ns"] = divider_latency_avx2_ns<DividerOp::Sqrt>(20'000'000);
  state.counters["div_latency_ns"] = divider_latency_avx2_ns<DividerOp::Div>(20'000'000);
}
BENCHMARK(BM_DividerAloneAvx2);

template <class Law>
void kernel(benchmark::State& state, const Law& law, SimdLevel level, int square_roots, int divisions) {
  if (level > best_simd_level()) {
    state.SkipWithError("this CPU lacks the level");
    return;
  }
  const PairCoefficients c = packing_pair();
  ContactBatch b = settled_contacts();
  for (auto _ : state) {
    evaluate_batch(law, c, kDt, b, level, false);  // as the force sweep's unrecorded steps
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_contact"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * b.count, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (level != SimdLevel::Baseline) {
    const double lanes = level == SimdLevel::Avx512 ? 8 : 4;
    const double sqrt_ns = divider_ns(level, DividerOp::Sqrt), div_ns = divider_ns(level, DividerOp::Div);
    state.counters["sqrt_ns"] = sqrt_ns;
    state.counters["div_ns"] = div_ns;
    state.counters["divider_floor_ns_per_contact"] = (square_roots * sqrt_ns + divisions * div_ns) / lanes;
  }
}

const Table1Law kTable1{{}, {}, {}};
const LiggghtsLaw kLiggghts{{HertzRestitution::beta_from_restitution(0.6107832936640762)}, {0.14152558575799679}, {}};

void BM_Table1Law(benchmark::State& state) {
  kernel(state, kTable1, static_cast<SimdLevel>(state.range(0)), 5, 7);
}
void BM_LiggghtsLaw(benchmark::State& state) {
  kernel(state, kLiggghts, static_cast<SimdLevel>(state.range(0)), 7, 5);
}
// range(0): SimdLevel (0 baseline, 1 avx2, 2 avx512)
BENCHMARK(BM_Table1Law)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_LiggghtsLaw)->Arg(0)->Arg(1)->Arg(2);

}  // namespace
}  // namespace dem

BENCHMARK_MAIN();
