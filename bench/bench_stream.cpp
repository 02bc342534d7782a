// The machine's rates for the floor estimate of a time step (bench/BENCHMARKS.md, "Floor"):
//   memory bandwidth: STREAM-like copy (a = b), triad (a = b + s c) and read-only sum over arrays far larger
//                     than the caches, with 1 and 2 threads (the bytes counted are those the loop names;
//                     the write-allocate read of a store is not counted, as in STREAM);
//   clock           : a chain of dependent integer additions (1 cycle each on x86-64) gives cycles per second;
//   flop rate       : 8 independent multiply-add chains of doubles (the portable build has no FMA: a
//                     multiplication and an addition each), the core's double-precision scalar/SSE2 rate;
//   SIMD flop rate  : 12 independent chains of 8-lane multiply-adds (AVX-512, where the CPU has it; the
//                     contact kernel's instruction set), bound by the vector units' throughput, not by
//                     latency: what a second thread adds to such code (a second core with its own vector
//                     units: 2x; a core shared with another guest or a lower clock with both busy: less).
// Usage: bench_stream [MiB per array, default 256]. Best of 5 repetitions of each loop.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {
#if defined(__x86_64__) && defined(__GNUC__)
// Gflop/s of one thread running 12 chains of 8-lane y = y * m + k (16 flops per lane-pair).
[[gnu::target("avx512f")]] double simd_flop_rate(long iters) {
  typedef double v8 __attribute__((vector_size(64)));
  v8 y[12];
  for (int c = 0; c < 12; ++c) {
    const v8 start = {1.0 + c, 2, 3, 4, 5, 6, 7, 8};
    y[c] = start;
  }
  const double mv = 0.999999999, kv = 1e-9;
  const v8 m = {mv, mv, mv, mv, mv, mv, mv, mv}, k = {kv, kv, kv, kv, kv, kv, kv, kv};
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < iters; ++i) {
    for (v8& v : y) v = v * m + k;
    asm volatile("" : "+v"(y[0]), "+v"(y[1]), "+v"(y[2]), "+v"(y[3]));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double check = 0;
  for (const v8& v : y) check += v[0];
  return 12.0 * 8 * 2 * static_cast<double>(iters) / s * 1e-9 + 0 * check;
}
#endif

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

template <class F>
double best_of(int reps, F f) {
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const double t = now_s();
    f();
    best = std::min(best, now_s() - t);
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const std::size_t mib = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 256;
  const std::size_t n = mib * 1024 * 1024 / sizeof(double);
  std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 1.0;
    b[i] = 2.0;
    c[i] = 0.5;
  }
  std::printf("arrays of %zu MiB\n", mib);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const double s = 1.0000001;
    const double copy = best_of(5, [&] {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) a[i] = b[i];
    });
    const double triad = best_of(5, [&] {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    });
    double sum = 0;
    const double read = best_of(5, [&] {  // 8 partial sums, so that the loop is not bound by the add latency
      double t = 0;
#pragma omp parallel for schedule(static) reduction(+ : t)
      for (std::size_t i = 0; i < n; i += 8)
        t += ((b[i] + b[i + 1]) + (b[i + 2] + b[i + 3])) + ((b[i + 4] + b[i + 5]) + (b[i + 6] + b[i + 7]));
      sum += t;
    });
    const double bytes = static_cast<double>(n * sizeof(double));
    std::printf("threads %d: copy %.1f GB/s, triad %.1f GB/s, read %.1f GB/s (checksum %.3g)\n", threads,
                2 * bytes / copy * 1e-9, 3 * bytes / triad * 1e-9, bytes / read * 1e-9, sum + a[n / 2]);
  }
  // Clock: 4e8 dependent additions.
  {
    const long iters = 400000000;
    long x = 0;
    const double t = best_of(3, [&] {
      long v = 1;
      for (long i = 0; i < iters; ++i) {
        v += i;
        asm volatile("" : "+r"(v));
      }
      x += v;
    });
    std::printf("clock: %.2f GHz (dependent integer additions; %ld)\n", iters / t * 1e-9, x & 1);
  }
  // Flop rate: 8 independent chains of y = y * m + k (2 flops each), on 1 thread and on 2 threads at once
  // (if the two cores were SMT siblings of one physical core, each thread would get about half the rate).
  for (int threads : {1, 2}) {
    const long iters = 100000000;
    double total = 0, worst = 1e30;
    omp_set_num_threads(threads);
    const double t0 = now_s();
#pragma omp parallel reduction(+ : total) reduction(min : worst)
    {
      double y[8] = {1, 2, 3, 4, 5, 6, 7, 8};
      const double m = 0.999999999, k = 1e-9;
      const double t = now_s();
      for (long i = 0; i < iters; ++i) {
        for (double& v : y) v = v * m + k;
        asm volatile("" : "+x"(y[0]), "+x"(y[1]), "+x"(y[2]), "+x"(y[3]));
      }
      const double rate = 16.0 * static_cast<double>(iters) / (now_s() - t) * 1e-9;
      total += rate + 0 * y[5];
      worst = std::min(worst, rate);
    }
    std::printf("flops, %d thread(s) at once: %.2f Gflop/s in all, slowest thread %.2f (8 chains of multiply + add, "
                "doubles; %.1f s)\n", threads, total, worst, now_s() - t0);
  }
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx512f")) {
    for (int threads : {1, 2}) {
      double total = 0, worst = 1e30;
      omp_set_num_threads(threads);
#pragma omp parallel reduction(+ : total) reduction(min : worst)
      {
        const double rate = simd_flop_rate(50000000);
        total += rate;
        worst = std::min(worst, rate);
      }
      std::printf("SIMD flops, %d thread(s) at once: %.1f Gflop/s in all, slowest thread %.1f (12 chains of 8-lane "
                  "multiply + add, AVX-512)\n", threads, total, worst);
    }
  }
#endif
  return 0;
}
