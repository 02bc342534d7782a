// Neighbour search: a cell grid builds a Verlet list (half list, i < j) with a skin; the list is rebuilt when
// any particle has moved more than half the skin since the last build, which guarantees that no pair can
// come into contact unseen (two particles approach by at most the skin between builds).
//
// The list is stored row-wise (CSR): the partners of i are partner[row_start[i] .. row_start[i+1]), sorted.
// Each pair owns its contact history; a rebuild carries the history of every surviving pair over, so
// histories survive rebuilds and periodic wrapping (pairs are keyed by particle indices, not positions).
// A reverse index (pairs in which a particle is the partner) lets each particle gather its forces in a fixed
// order, so that results do not depend on the number of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "boundary/container.hpp"
#include "law/history.hpp"
#include "particles.hpp"

namespace dem {

class NeighborList {
 public:
  // Builds the list for the current positions; histories of pairs present before are kept.
  void build(const Particles& particles, const Container& container, double skin_m);
  // True when some particle has moved past half the skin since the last build (moved_past_half_skin), or
  // none was made.
  bool needs_rebuild(const Particles& particles) const;
  // The rebuild rule, the one copy of it: particle position x has moved past half the skin since the build
  // put it at `reference`, with half_skin_sq = (skin/2)^2 from half_skin_sq(). Written !(d^2 <= (skin/2)^2),
  // so that a non-finite position also counts as moved (the rebuild then runs System::check_state, which
  // stops the run). needs_rebuild, System::drift and the force evaluation's second pass (step/forces.cpp
  // kick_particles) call it; the lane kernel (step/simd_kernels.cpp KickDrift) is its comparison in lanes,
  // checked against it (tests/test_kick_lanes.cpp).
  static bool moved_past_half_skin(const Vec3& x, const Vec3& reference, double half_skin_sq) {
    return !((x - reference).squaredNorm() <= half_skin_sq);
  }
  static double half_skin_sq(double skin_m) { return 0.25 * skin_m * skin_m; }
  double half_skin_sq() const { return half_skin_sq(skin_m_); }

  std::size_t pair_count() const { return partner.size(); }
  // Restores a list saved by a checkpoint (rows, partners, histories and the positions of the last build),
  // so that a resumed run rebuilds at the same steps as an uninterrupted one. Throws std::invalid_argument,
  // leaving the list as it was, for arrays that do not make a list (sizes, rows, partners) or histories of
  // other slots than the list's.
  void restore(std::vector<std::uint32_t> rows, std::vector<std::uint32_t> partners,
               HistoryStore histories, std::vector<Vec3> reference_positions, double skin_m);
  // Follows a renumbering of the particles (new_index[old] is the new index of particle old): the same pairs,
  // histories and reference positions, stored for the new indices. A pair whose two particles swap order is
  // stored from the other side, each history slot as the law declares (HistoryStore::swap_sides: a
  // displacement of i relative to j is negated).
  void renumber(const std::vector<std::uint32_t>& new_index);
  const std::vector<Vec3>& reference_positions() const { return reference_position_; }
  std::size_t builds() const { return builds_; }
  // Changes whenever the pairs, their order or the reference positions change (build, restore, renumber): what
  // a user caches from the list (step/forces.cpp: the wall candidates) is current while it is the same.
  std::uint64_t version() const { return version_; }
  double skin_m() const { return skin_m_; }

  std::vector<std::uint32_t> row_start;      // size n+1
  std::vector<std::uint32_t> partner;        // j of each pair, j > i
  // The law's history slots (law/history.hpp); every history is forgotten. The System sets it from its law.
  void set_history_layout(const HistoryLayout& layout) {
    history.set_layout(layout);
    old_history_.set_layout(layout);
  }
  HistoryStore history;                      // one per pair
  std::vector<std::uint32_t> reverse_start;  // size n+1
  std::vector<std::uint32_t> reverse_pair;   // pair indices in which the particle is the partner, ascending
  std::vector<std::uint32_t> pair_row;       // i of each pair (the row it lies in): lets a sweep run over pairs

 private:
  void build_reverse_index();
  void bin_particles(const Particles& particles, const Container& container, double cell_min_m);
  void carry_history_over();

  double skin_m_ = 0;
  std::size_t builds_ = 0;
  std::uint64_t version_ = 0;
  std::vector<Vec3> reference_position_;
  // cell grid
  int cells_[3] = {1, 1, 1};
  Vec3 origin_{0, 0, 0};
  Vec3 cell_size_{1, 1, 1};
  bool wrap_[3] = {false, false, false};
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_particles_;
  std::vector<Vec3> cell_position_;  // positions and radii in cell order (contiguous candidate scans)
  std::vector<double> cell_radius_;
  std::vector<std::vector<std::uint32_t>> thread_partners_;  // per-thread rows of one build, reused
  // previous list, for carrying histories over
  std::vector<std::uint32_t> old_row_start_;
  std::vector<std::uint32_t> old_partner_;
  HistoryStore old_history_;
  std::vector<std::uint32_t> count_;
};

// Container::minimum_image with a cheaper rounding: (x + 1.5*2^52) - 1.5*2^52 rounds to nearest-even exactly
// like std::nearbyint for |x| < 2^51 (the default rounding mode is never changed here), but is two additions
// instead of a library call that forces every vector register to be spilled in the pair loops. The only
// possible difference is the sign of a component that is exactly zero when x_j - x_i is -0.0, which the
// squared distance and the forces cannot see.
// (-ffast-math would fold the two additions away, so that build keeps the library call.)
inline Vec3 fast_minimum_image(const Container& c, Vec3 d) {
#if defined(__FAST_MATH__)
  return c.minimum_image(d);
#else
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52
  for (int a = 0; a < 3; ++a) d[a] -= c.period_m[a] * ((d[a] * c.inverse_period[a] + kRound) - kRound);
  return d;
#endif
}

// Reference implementation for tests: every pair closer than R_i + R_j + skin (minimum image), i < j.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& particles,
                                                                       const Container& container, double skin_m);

}  // namespace dem
