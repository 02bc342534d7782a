#include "parallel.hpp"
#include "neighbor_list.hpp"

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
  for (std::size_t i = 0; i < n; ++i) {
    int idx[3];
    for (int a = 0; a < 3; ++a) {
      double x = p.position[i][a];
      if (wrap_[a]) x -= c.period_m[a] * std::floor((x - lo[a]) * c.inverse_period[a]);
      idx[a] = std::clamp(static_cast<int>(std::floor((x - origin_[a]) / cell_size_[a])), 0, cells_[a] - 1);
    }
    const std::uint32_t cell_index =
        static_cast<std::uint32_t>((idx[2] * cells_[1] + idx[1]) * cells_[0] + idx[0]);
    cell_of_[i] = cell_index;
    ++cell_start_[cell_index + 1];
  }
  for (std::size_t k = 0; k < total; ++k) cell_start_[k + 1] += cell_start_[k];
  cell_particles_.resize(n);
  count_.assign(total, 0);
  for (std::size_t i = 0; i < n; ++i) {  // serial: keeps particles in index order within a cell
    const std::uint32_t cc = cell_of_[i];
    cell_particles_[cell_start_[cc] + count_[cc]++] = static_cast<std::uint32_t>(i);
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

  // Neighbour cells of a cell: offsets -1..1, wrapped where periodic, clamped otherwise, de-duplicated
  // (a periodic direction with fewer than 3 cells would otherwise visit a cell twice).
  auto for_each_neighbor_cell = [&](std::uint32_t cell, auto&& visit) {
    const int cx = static_cast<int>(cell % cells_[0]);
    const int cy = static_cast<int>((cell / cells_[0]) % cells_[1]);
    const int cz = static_cast<int>(cell / (cells_[0] * cells_[1]));
    int list[27];
    int count = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int q[3] = {cx + dx, cy + dy, cz + dz};
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            if (q[a] < 0 || q[a] >= cells_[a]) {
              if (wrap_[a]) q[a] = (q[a] + cells_[a]) % cells_[a];
              else inside = false;
            }
          }
          if (!inside) continue;
          const int id = (q[2] * cells_[1] + q[1]) * cells_[0] + q[0];
          if (std::find(list, list + count, id) == list + count) list[count++] = id;
        }
    for (int k = 0; k < count; ++k) visit(static_cast<std::uint32_t>(list[k]));
  };

  auto is_candidate = [&](std::size_t i, std::uint32_t j) {
    const Vec3 d = c.minimum_image(p.position[j] - p.position[i]);
    const double reach = p.radius[i] + p.radius[j] + skin_m;
    return d.squaredNorm() < reach * reach;
  };

  // Pass 1: count partners per particle. Pass 2: fill and sort each row. Both are independent per row.
  row_start.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for_each_neighbor_cell(cell_of_[i], [&](std::uint32_t cell) {
      for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const std::uint32_t j = cell_particles_[k];
        if (j > i && is_candidate(i, j)) ++count;
      }
    });
    row_start[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
  partner.resize(row_start[n]);
#pragma omp parallel for schedule(dynamic, 256) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t fill = row_start[i];
    for_each_neighbor_cell(cell_of_[i], [&](std::uint32_t cell) {
      for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const std::uint32_t j = cell_particles_[k];
        if (j > i && is_candidate(i, j)) partner[fill++] = j;
      }
    });
    std::sort(partner.begin() + row_start[i], partner.begin() + row_start[i + 1]);
  }
  carry_history_over();
  build_reverse_index();
  reference_position_ = p.position;
  ++builds_;
}

void NeighborList::restore(std::vector<std::uint32_t> rows, std::vector<std::uint32_t> partners,
                           std::vector<ContactHistory> histories, std::vector<Vec3> reference_positions,
                           double skin_m) {
  if (rows.empty() || rows.back() != partners.size() || histories.size() != partners.size() ||
      reference_positions.size() + 1 != rows.size())
    throw std::invalid_argument("NeighborList::restore: inconsistent arrays");
  row_start = std::move(rows);
  partner = std::move(partners);
  history = std::move(histories);
  reference_position_ = std::move(reference_positions);
  skin_m_ = skin_m;
  build_reverse_index();
}

// Reverse index, in ascending pair order (serial, deterministic).
void NeighborList::build_reverse_index() {
  const std::size_t n = row_start.size() - 1;
  reverse_start.assign(n + 1, 0);
  for (std::uint32_t j : partner) ++reverse_start[j + 1];
  for (std::size_t i = 0; i < n; ++i) reverse_start[i + 1] += reverse_start[i];
  reverse_pair.resize(partner.size());
  count_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      reverse_pair[reverse_start[j] + count_[j]++] = k;
    }
}

void NeighborList::carry_history_over() {
  const std::size_t n = row_start.size() - 1;
  history.assign(partner.size(), ContactHistory{});
  if (old_row_start_.empty()) return;
  const std::size_t old_n = old_row_start_.size() - 1;
#pragma omp parallel for schedule(dynamic, 256) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < std::min(n, old_n); ++i) {
    // Both rows are sorted by partner: merge.
    std::uint32_t a = old_row_start_[i];
    const std::uint32_t a_end = old_row_start_[i + 1];
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1] && a < a_end; ++k) {
      while (a < a_end && old_partner_[a] < partner[k]) ++a;
      if (a < a_end && old_partner_[a] == partner[k]) history[k] = old_history_[a];
    }
  }
}

bool NeighborList::needs_rebuild(const Particles& p) const {
  if (reference_position_.size() != p.size()) return true;
  const double limit_sq = 0.25 * skin_m_ * skin_m_;
  const std::size_t n = p.size();
  bool rebuild = false;
#pragma omp parallel for reduction(|| : rebuild) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i)
    if ((p.position[i] - reference_position_[i]).squaredNorm() > limit_sq) rebuild = true;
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
