#include "search/neighbor_list.hpp"
#include "step/parallel.hpp"
#include "step/simd_kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

namespace {
constexpr std::size_t kMaxCellsPerParticle = 8;  // bounds the grid when a few particles fly far apart
}

void NeighborList::bin_particles(const Particles& p, const Container& c, double cell_min_m) {
  const std::size_t n = p.size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
  }
  if (n == 0) lo = hi = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    wrap_[a] = c.period_m[a] > 0;
    if (wrap_[a]) {
      lo[a] = -0.5 * c.period_m[a];
      hi[a] = 0.5 * c.period_m[a];
    }
  }
  // Enlarge cells if the grid would be far larger than the particle count (sparse clouds).
  double cell = cell_min_m;
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      cells_[a] = std::max(1, static_cast<int>(std::floor(extent / cell)));
      total *= static_cast<std::size_t>(cells_[a]);
    }
    if (total <= kMaxCellsPerParticle * n + 64) break;
    cell *= 1.5;
  }
  for (int a = 0; a < 3; ++a) {
    origin_[a] = lo[a];
    const double extent = std::max(hi[a] - lo[a], 0.0);
    // Non-periodic directions: cells of width >= cell; the last cell absorbs the remainder.
    cell_size_[a] = wrap_[a] ? extent / cells_[a] : std::max(cell, extent / cells_[a]);
  }
  const std::size_t total = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  cell_of_.resize(n);
  cell_start_.assign(total + 1, 0);
  // Each particle's cell in parallel (three divisions and floors each: the serial loop was a tenth of a
  // rebuild on two threads), then the counts in order.
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) {
    int idx[3];
    for (int a = 0; a < 3; ++a) {
      double x = p.position[i][a];
      if (wrap_[a]) x -= c.period_m[a] * std::floor((x - lo[a]) * c.inverse_period[a]);
      idx[a] = std::clamp(static_cast<int>(std::floor((x - origin_[a]) / cell_size_[a])), 0, cells_[a] - 1);
    }
    cell_of_[i] = static_cast<std::uint32_t>((idx[2] * cells_[1] + idx[1]) * cells_[0] + idx[0]);
  }
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t k = 0; k < total; ++k) cell_start_[k + 1] += cell_start_[k];
  // kMaxLaneWidth entries more: the lane test (collect_candidates) reads up to that far past a run's end.
  cell_particles_.resize(n + kMaxLaneWidth);
  count_.assign(total, 0);
  cell_position_.resize(n + kMaxLaneWidth);
  cell_radius_.resize(n + kMaxLaneWidth);
  std::fill(cell_particles_.begin() + static_cast<std::ptrdiff_t>(n), cell_particles_.end(), 0u);
  std::fill(cell_position_.begin() + static_cast<std::ptrdiff_t>(n), cell_position_.end(), Vec3::Zero());
  std::fill(cell_radius_.begin() + static_cast<std::ptrdiff_t>(n), cell_radius_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {  // serial: keeps particles in index order within a cell
    const std::uint32_t cc = cell_of_[i];
    const std::uint32_t slot = cell_start_[cc] + count_[cc]++;
    cell_particles_[slot] = static_cast<std::uint32_t>(i);
    cell_position_[slot] = p.position[i];
    cell_radius_[slot] = p.radius[i];
  }
}

void NeighborList::build(const Particles& p, const Container& c, double skin_m) {
  const std::size_t n = p.size();
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw std::length_error("too many particles");
  skin_m_ = skin_m;
  double max_radius = 0;
  for (double r : p.radius) max_radius = std::max(max_radius, r);
  bin_particles(p, c, 2 * max_radius + skin_m);

  old_row_start_.swap(row_start);
  old_partner_.swap(partner);
  old_history_.swap(history);

  // Neighbour cells of a cell: offsets -1..1 along each axis, wrapped where periodic, dropped outside
  // otherwise, de-duplicated per axis (a periodic direction with fewer than 3 cells would otherwise visit a
  // cell twice). The product of the per-axis sets is the set of distinct neighbour cells.
  auto axis_cells = [&](int a, int centre, int* out) {
    int m = 0;
    for (int d = -1; d <= 1; ++d) {
      int q = centre + d;
      if (q < 0 || q >= cells_[a]) {
        if (!wrap_[a]) continue;
        q = (q + cells_[a]) % cells_[a];
      }
      bool seen = false;
      for (int t = 0; t < m; ++t) seen = seen || out[t] == q;
      if (!seen) out[m++] = q;
    }
    return m;
  };
  const bool periodic = c.period_m.x() > 0 || c.period_m.y() > 0 || c.period_m.z() > 0;
  // The candidate test in lanes where the level has them (step/simd_kernels.hpp collect_candidates: the same
  // arithmetic, so the same pairs).
  // (Its j > i compares 32-bit lanes as signed: particle indices below 2^31.)
  const SimdLevel level = simd_level();
  const bool lanes = has_lane_kernels(level) && n <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
  CandidateTest lane_test;
  lane_test.position = cell_position_.data()->data();
  lane_test.radius = cell_radius_.data();
  lane_test.particle = cell_particles_.data();
  lane_test.skin = skin_m;
  lane_test.periodic = periodic;
  for (int a = 0; a < 3; ++a) lane_test.period[a] = c.period_m[a], lane_test.inverse_period[a] = c.inverse_period[a];
  // Appends the partners j > i of particle i to `row` from `used` on, sorted (one pass: count and fill at
  // once), and returns how many. `row` only grows (its elements past `used` are scratch): resizing it per
  // row zero-filled every candidate's slot.
  auto collect_row = [&](std::size_t i, std::vector<std::uint32_t>& row, std::size_t used) {
    const std::uint32_t cell = cell_of_[i];
    const int cx = static_cast<int>(cell % cells_[0]);
    const int cy = static_cast<int>((cell / cells_[0]) % cells_[1]);
    const int cz = static_cast<int>(cell / (cells_[0] * cells_[1]));
    int qx[3], qy[3], qz[3];
    const int nx = axis_cells(0, cx, qx), ny = axis_cells(1, cy, qy), nz = axis_cells(2, cz, qz);
    // The candidates as runs of consecutive slots of the cell-ordered arrays: a cell's x-neighbours are
    // consecutive cells, so one run each (y, z) unless x wraps round; in the order of the cells.
    bool x_consecutive = true;
    for (int e = 1; e < nx; ++e) x_consecutive = x_consecutive && qx[e] == qx[e - 1] + 1;
    std::uint32_t runs[2 * 27];
    int run_count = 0;
    std::size_t candidates = 0;
    for (int a = 0; a < nz; ++a)
      for (int b = 0; b < ny; ++b) {
        const std::uint32_t row_of_cells = static_cast<std::uint32_t>((qz[a] * cells_[1] + qy[b]) * cells_[0]);
        for (int e = 0; e < nx; ++e) {
          const int last = x_consecutive ? nx - 1 : e;
          const std::uint32_t begin = cell_start_[row_of_cells + static_cast<std::uint32_t>(qx[e])];
          const std::uint32_t end = cell_start_[row_of_cells + static_cast<std::uint32_t>(qx[last]) + 1];
          runs[2 * run_count] = begin;
          runs[2 * run_count + 1] = end;
          run_count += end > begin;
          candidates += end - begin;
          e = last;
        }
      }
    if (row.size() < used + candidates + kMaxLaneWidth)
      row.resize(std::max(2 * row.size(), used + candidates + kMaxLaneWidth));
    std::uint32_t* out = row.data() + used;
    const Vec3 xi = p.position[i];
    const double ri = p.radius[i];
    std::size_t kept = 0;
    if (lanes) {
      CandidateTest test = lane_test;
      for (int a = 0; a < 3; ++a) test.position_i[a] = xi[a];
      test.radius_i = ri;
      test.i = static_cast<std::uint32_t>(i);
      kept = collect_candidates(level, test, runs, run_count, out);
    } else {
      // Every candidate is written and kept only if j > i and within reach: no branch on the two tests,
      // which are true about half and a quarter of the time in no predictable order (their mispredictions
      // were most of a rebuild's time).
      for (int r = 0; r < run_count; ++r)
        for (std::uint32_t k = runs[2 * r]; k < runs[2 * r + 1]; ++k) {
          const std::uint32_t j = cell_particles_[k];
          Vec3 d = cell_position_[k] - xi;
          if (periodic) d = fast_minimum_image(c, d);
          const double reach = ri + cell_radius_[k] + skin_m;  // same order as brute_force_pairs
          out[kept] = j;
          kept += static_cast<std::size_t>(j > i) & static_cast<std::size_t>(d.squaredNorm() < reach * reach);
        }
    }
    std::sort(out, out + kept);
    return static_cast<std::uint32_t>(kept);
  };

  // Rows are independent: each thread collects a contiguous block of rows into its own buffer, then the
  // blocks are copied into place after a prefix sum. The result does not depend on the thread count.
  row_start.assign(n + 1, 0);
  const bool threaded = n >= min_parallel_particles();
  const std::size_t max_threads = threaded ? static_cast<std::size_t>(omp_get_max_threads()) : 1;
  if (thread_partners_.size() < max_threads) thread_partners_.resize(max_threads);
#pragma omp parallel if (threaded)
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
    std::vector<std::uint32_t>& rows = thread_partners_[t];
    std::size_t used = 0;
    for (std::size_t i = begin; i < end; ++i) used += row_start[i + 1] = collect_row(i, rows, used);
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
      make_room(partner, row_start[n]);
      partner.resize(row_start[n]);
    }
    std::copy(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(used), partner.begin() + row_start[begin]);
  }
  carry_history_over();
  build_reverse_index();
  reference_position_.resize(n);
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) reference_position_[i] = p.position[i];
  ++builds_;
}

void NeighborList::restore(std::vector<std::uint32_t> rows, std::vector<std::uint32_t> partners,
                           HistoryStore histories, std::vector<Vec3> reference_positions,
                           double skin_m) {
  // Everything is checked before anything is taken: a restore that throws leaves the list as it was (it
  // moved the rows and partners in before it checked the histories' slots). The rows are checked as
  // build_reverse_index needs them: from 0, non-decreasing, each partner j of row i in (i, n).
  if (rows.empty() || rows.front() != 0 || rows.back() != partners.size() || histories.size() != partners.size() ||
      reference_positions.size() + 1 != rows.size())
    throw std::invalid_argument("NeighborList::restore: inconsistent arrays");
  const std::size_t n = reference_positions.size();
  for (std::size_t i = 0; i < n; ++i)  // first: then every row lies within the partners
    if (rows[i + 1] < rows[i])
      throw std::invalid_argument("NeighborList::restore: row_start[" + std::to_string(i + 1) + "] = " +
                                  std::to_string(rows[i + 1]) + " is below row_start[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = rows[i]; k < rows[i + 1]; ++k)
      if (partners[k] <= i || partners[k] >= n)
        throw std::invalid_argument("NeighborList::restore: partner[" + std::to_string(k) + "] = " +
                                    std::to_string(partners[k]) + " in the row of particle " + std::to_string(i) +
                                    ", expected a particle index in (" + std::to_string(i) + ", " +
                                    std::to_string(n) + ")");
  if (!(histories.layout() == history.layout()))
    throw std::invalid_argument("NeighborList::restore: histories of slots (" + histories.layout().names() +
                                "), the law's are (" + history.layout().names() + ")");
  row_start = std::move(rows);
  partner = std::move(partners);
  history = std::move(histories);
  reference_position_ = std::move(reference_positions);
  skin_m_ = skin_m;
  build_reverse_index();
}

void NeighborList::renumber(const std::vector<std::uint32_t>& new_index) {
  const std::size_t n = row_start.size() - 1;
  if (new_index.size() != n) throw std::invalid_argument("NeighborList::renumber: wrong number of particles");
  // Counting sort by the new row, then each (short) row by partner.
  std::vector<std::uint32_t> rows(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k)
      ++rows[std::min(new_index[i], new_index[partner[k]]) + 1];
  for (std::size_t i = 0; i < n; ++i) rows[i + 1] += rows[i];
  std::vector<std::uint32_t> partners(partner.size());
  HistoryStore histories(history.layout());
  histories.resize(history.size());
  count_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      std::uint32_t a = new_index[i], b = new_index[partner[k]];
      const bool swapped = a > b;
      if (swapped) std::swap(a, b);
      const std::uint32_t slot = rows[a] + count_[a]++;
      partners[slot] = b;
      histories.copy_from(slot, history, k);
      if (swapped) histories.swap_sides(slot);
    }
  for (std::size_t a = 0; a < n; ++a) {
    for (std::uint32_t k = rows[a] + 1; k < rows[a + 1]; ++k) {  // insertion sort: rows hold a few pairs
      const std::uint32_t b = partners[k];
      const ContactHistory h = histories.get(k);
      std::uint32_t m = k;
      for (; m > rows[a] && partners[m - 1] > b; --m) {
        partners[m] = partners[m - 1];
        histories.copy_from(m, histories, m - 1);
      }
      partners[m] = b;
      histories.set(m, h);
    }
  }
  row_start = std::move(rows);
  partner = std::move(partners);
  history = std::move(histories);
  if (reference_position_.size() == n) {
    std::vector<Vec3> reference(n);
    for (std::size_t i = 0; i < n; ++i) reference[new_index[i]] = reference_position_[i];
    reference_position_ = std::move(reference);
  }
  build_reverse_index();
}

// Reverse index, in ascending pair order (serial, deterministic).
void NeighborList::build_reverse_index() {
  ++version_;  // every change of the list (build, restore, renumber) ends here
  const std::size_t n = row_start.size() - 1;
  reverse_start.assign(n + 1, 0);
  for (std::uint32_t j : partner) ++reverse_start[j + 1];
  for (std::size_t i = 0; i < n; ++i) reverse_start[i + 1] += reverse_start[i];
  make_room(reverse_pair, partner.size());
  make_room(pair_row, partner.size());
  reverse_pair.resize(partner.size());
  pair_row.resize(partner.size());
  count_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      reverse_pair[reverse_start[j] + count_[j]++] = k;
      pair_row[k] = static_cast<std::uint32_t>(i);
    }
}

void NeighborList::carry_history_over() {
  const std::size_t n = row_start.size() - 1;
  history.resize(partner.size());
  const std::size_t old_n = old_row_start_.empty() ? 0 : old_row_start_.size() - 1;
  // Every row in parallel: zero its histories, then carry over those of the pairs it had before.
#pragma omp parallel for schedule(dynamic, 256) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) history.reset(k);
    if (i >= old_n) continue;
    // Both rows are sorted by partner: merge.
    std::uint32_t a = old_row_start_[i];
    const std::uint32_t a_end = old_row_start_[i + 1];
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1] && a < a_end; ++k) {
      while (a < a_end && old_partner_[a] < partner[k]) ++a;
      if (a < a_end && old_partner_[a] == partner[k]) history.copy_from(k, old_history_, a);
    }
  }
}

bool NeighborList::needs_rebuild(const Particles& p) const {
  if (reference_position_.size() != p.size()) return true;
  const double limit_sq = half_skin_sq();
  const std::size_t n = p.size();
  bool rebuild = false;
#pragma omp parallel for reduction(|| : rebuild) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i)
    if (moved_past_half_skin(p.position[i], reference_position_[i], limit_sq)) rebuild = true;
  return rebuild;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p, const Container& c,
                                                                       double skin_m) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = c.minimum_image(p.position[j] - p.position[i]);
      const double reach = p.radius[i] + p.radius[j] + skin_m;
      if (d.squaredNorm() < reach * reach) pairs.emplace_back(i, j);
    }
  return pairs;
}

}  // namespace dem
