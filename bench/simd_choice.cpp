// The measured comparison behind the choice of SIMD library (README, dependencies): the force sweep's pair
// test at the AVX2 level written with Google Highway (the engine's own kernel, step/simd_kernels.cpp) against the
// same test written with xsimd 8.1 (libxsimd-dev), on one random cloud of listed pairs, alternated in one
// invocation; prints the best of each in ns per listed pair and checks that both found the same contacts.
// xsimd 8.1 has no compress, no masked load and no run-time lane permutation, so its version gathers the
// positions (three gathers per particle side) and packs the contacts with a scalar loop over the mask;
// Highway's loads the positions with masked loads and a transposition and packs them with Compress.
// xsimd 8.1 also needs its instruction set switched on for the whole file (-mavx2: its register types do
// not exist otherwise, and a target attribute does not make them), so its run-time dispatch takes one file
// per instruction set; Highway compiles one file for every set (foreach_target).
// Build and run: bench/simd-choice.sh BUILD_DIR (needs libxsimd-dev; not part of the build).
#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "step/contact_batch.hpp"
#include "step/simd_kernels.hpp"

namespace {
using namespace dem;
using Batch = xsimd::batch<double>;  // the default architecture: AVX2 with FMA under -mavx2 -mfma
using Index = xsimd::batch<std::int64_t>;

// The pair test of step/simd_kernels.cpp (equal spheres, not periodic), four pairs at a time with xsimd.
std::uint32_t sweep_xsimd(const PairSweep& in, std::uint32_t k, std::uint32_t k_end, ContactBatch& b) {
  int count = b.count;
  const Batch reach(in.reach);
  alignas(32) std::int64_t index[4];
  alignas(32) double dx[4], dy[4], dz[4], dsq[4], touch[4];
  for (; k + 4 <= k_end && count <= ContactBatch::kCapacity - 4; k += 4) {
    Batch c[2][3];  // [j or i][component]
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t* particle = side == 0 ? in.partner + k : in.pair_row + k;
      for (int l = 0; l < 4; ++l) index[l] = 3 * std::int64_t{particle[l]};
      const Index base = xsimd::load_aligned(index);
      for (int a = 0; a < 3; ++a) c[side][a] = Batch::gather(in.position + a, base);
    }
    const Batch ddx = c[0][0] - c[1][0], ddy = c[0][1] - c[1][1], ddz = c[0][2] - c[1][2];
    const Batch dist_sq = (ddx * ddx + ddy * ddy) + ddz * ddz;
    const auto touching = dist_sq < reach * reach;
    ddx.store_aligned(dx), ddy.store_aligned(dy), ddz.store_aligned(dz), dist_sq.store_aligned(dsq);
    xsimd::select(touching, Batch(1.0), Batch(0.0)).store_aligned(touch);
    for (int l = 0; l < 4; ++l) {
      const std::uint8_t t = touch[l] != 0;
      const std::uint8_t was = in.in_contact[k + l];
      in.in_contact[k + l] = t;
      if (was > t) in.history[k + l] = ContactHistory{};
      b.dx[count] = dx[l], b.dy[count] = dy[l], b.dz[count] = dz[l], b.dist_sq[count] = dsq[l];
      b.pair[count] = k + l;
      b.particle[count] = in.pair_row[k + l];
      count += t;
    }
  }
  b.count = count;
  return k;
}
}  // namespace

int main() {
  if (best_simd_level() < SimdLevel::Avx2) {
    std::printf("simd_choice: this CPU has no AVX2\n");
    return 0;
  }
  // A dense random cloud of equal spheres, every pair within reach + a skin listed (CSR order).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 20000;
  const double radius = 1e-3, box = radius * std::cbrt(n * 4.19 / 0.55);
  std::vector<double> x(3 * n);
  for (double& v : x) v = box * unit(rng);
  std::vector<std::uint32_t> partner, pair_row;
  const int cells_for_order = static_cast<int>(box / (2.3 * radius));
  {  // the engine keeps its particles in spatial order (feeding renumbers them): sort by cell
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    auto key = [&](int i) {
      int c[3];
      for (int a = 0; a < 3; ++a) c[a] = std::min(cells_for_order - 1, static_cast<int>(x[3 * i + a] / (box / cells_for_order)));
      return (c[2] * cells_for_order + c[1]) * cells_for_order + c[0];
    };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
    std::vector<double> sorted(3 * n);
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) sorted[3 * i + a] = x[3 * order[i] + a];
    x = sorted;
  }
  const int cells = static_cast<int>(box / (2.3 * radius));
  const double cell = box / cells;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(cells) * cells * cells);
  auto at = [&](int i, int a) { return std::min(cells - 1, static_cast<int>(x[3 * i + a] / cell)); };
  for (int i = 0; i < n; ++i) grid[(at(i, 0) * cells + at(i, 1)) * cells + at(i, 2)].push_back(i);
  for (int i = 0; i < n; ++i) {
    for (int cx = std::max(0, at(i, 0) - 1); cx <= std::min(cells - 1, at(i, 0) + 1); ++cx)
      for (int cy = std::max(0, at(i, 1) - 1); cy <= std::min(cells - 1, at(i, 1) + 1); ++cy)
        for (int cz = std::max(0, at(i, 2) - 1); cz <= std::min(cells - 1, at(i, 2) + 1); ++cz)
          for (int j : grid[(cx * cells + cy) * cells + cz]) {
            if (j <= i) continue;
            double d2 = 0;
            for (int a = 0; a < 3; ++a) d2 += (x[3 * j + a] - x[3 * i + a]) * (x[3 * j + a] - x[3 * i + a]);
            if (d2 < (2.3 * radius) * (2.3 * radius)) partner.push_back(j), pair_row.push_back(i);
          }
  }
  const auto pairs = static_cast<std::uint32_t>(partner.size());
  std::vector<std::uint8_t> flags(pairs, 0);
  std::vector<ContactHistory> history(pairs);
  PairSweep in;
  in.position = x.data();
  in.particles = n;
  in.prefetch_ahead = 640;
  in.reach = 2 * radius;
  in.partner = partner.data();
  in.pair_row = pair_row.data();
  in.in_contact = flags.data();
  in.history = history.data();
  ContactBatch batch;
  const std::uint32_t whole_groups = pairs - pairs % 4;  // the xsimd version has no scalar tail
  auto sweep = [&](bool highway, std::size_t& contacts) {
    contacts = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::uint32_t k = 0; k < whole_groups;) {
      k = highway ? sweep_pairs(SimdLevel::Avx2, in, k, whole_groups, batch) : sweep_xsimd(in, k, whole_groups, batch);
      if (batch.count > ContactBatch::kCapacity - kMaxLaneWidth || k == whole_groups) {
        contacts += static_cast<std::size_t>(batch.count);
        batch.count = 0;
      }
    }
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / whole_groups;
  };
  double best_highway = 1e30, best_xsimd = 1e30;
  std::size_t contacts_highway = 0, contacts_xsimd = 0;
  for (int rep = 0; rep < 20; ++rep) {
    best_highway = std::min(best_highway, sweep(true, contacts_highway));
    best_xsimd = std::min(best_xsimd, sweep(false, contacts_xsimd));
  }
  std::printf("listed pairs %u, contacts: Highway %zu, xsimd %zu\n", whole_groups, contacts_highway, contacts_xsimd);
  if (contacts_highway != contacts_xsimd) return 1;
  std::printf("pair test at AVX2, ns per listed pair, best of 20: Highway %.3f, xsimd %.3f, xsimd/Highway %.2f\n",
              best_highway, best_xsimd, best_xsimd / best_highway);
  return 0;
}
