// Force computation: one compiled kernel per (contact law, boundary set) combination.
//
// "Model only what a scene requires": the scene picks the sub-models and boundaries once (make_force_model);
// the time loop then runs a kernel in which unused laws and walls do not exist (template parameters, not
// run-time flags). The laws are those of the registry (law/registry.hpp); the combinations that get a
// compiled kernel are the whitelist at the bottom of this file, every other one runs the same kernel
// template on the type-erased law (GenericLaw: a virtual call per piece and contact, the same arithmetic).
//
// Determinism: every particle's force is summed in a fixed order that does not depend on the thread count:
// gravity; the contacts within its own block of sweep_block_for(n) particles in the order the sweep finds
// them (rows ascending, each row's partners ascending: so first the reverse pairs whose row lies before it,
// then its own row); its wall contacts; then the reverse pairs from earlier blocks (ascending). No atomic
// additions and no reductions whose order depends on the threads (the atomics below only hand out blocks
// and say which are swept), so 1 and N threads give bitwise identical results. The blocks are fixed slices
// of the particle arrays, not the threads' shares.
//
// Why blocks: one thread sweeps a block's rows in order, and a contact whose two particles both lie in the
// block adds its force to both at once (nearly all contacts of a packing in spatial order; the share is in
// bench/BENCHMARKS.md, "Figures moved from code comments"). Only the reverse pairs that reach back into an
// earlier block (swept by another thread, maybe not yet) are stored per pair and left to the second pass,
// together with the half kick and drift of the block's particles up to the last one they reach; the block's
// sweep finishes the rest itself.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <omp.h>

#include "boundary/walls.hpp"
#include "law/contact_law.hpp"
#include "law/registry.hpp"
#include "step/contact_batch.hpp"
#include "step/parallel.hpp"
#include "step/simd_kernels.hpp"
#include "step/system.hpp"

namespace dem {

namespace {
// All ones for a contact, zero for an open pair (in_contact is 0 or 1).
inline std::uint64_t contact_mask(std::uint8_t in_contact) { return std::uint64_t{0} - in_contact; }
// v where the mask is all ones, +0 where it is zero: a select on the bits, without a branch.
inline double masked(double v, std::uint64_t mask) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) & mask);
}
inline Vec3 masked(const Vec3& v, std::uint64_t mask) {
  return Vec3(masked(v.x(), mask), masked(v.y(), mask), masked(v.z(), mask));
}
}  // namespace

template <class Law, bool Periodic, bool Floor, bool Cylinder>
class CompiledForceModel final : public ForceModel {
 public:
  CompiledForceModel(const Law& law, std::string name, ForceKernel kernel, bool half_overlap_arm)
      : law_(law), name_(std::move(name)), kernel_(kernel), half_overlap_arm_(half_overlap_arm) {}
  std::string name() const override { return name_; }
  ForceKernel kernel() const override { return kernel_; }
  HistoryLayout history_layout() const override { return law_.history_layout(); }

  bool compute(System& s, const ForcePass& pass) override {
    if (pass.half_kick_s == 0) return passes<false, false>(s, pass);
    if (pass.drift_next_step) return passes<true, true>(s, pass);
    return passes<true, false>(s, pass);
  }

 private:
  // Particles per sweep block: sweep_block_for(n) (step/parallel.hpp), n/8 up to 65,536 particles, 8192 above.
  // It is part of the summation order. The contacts of a packing in spatial order join particles at most
  // ~530 places apart (the base case's packing), so few cross a block boundary (bench/cross-block.py counts
  // them). n/8 is faster than smaller blocks (bench/BENCHMARKS.md has the shares and the speed-up), since a
  // contact within a block adds its reaction at once (sweep_block) and a block's particles stay in the L2
  // cache. Eight blocks still let two threads share them evenly.

  // How far ahead of a row its partners' state is fetched (flush): a little more than the largest j - i of
  // the base packing in spatial order (~530).
  static constexpr std::size_t kPartnerReach = 640;

  // What the sweep does to a particle once its sums are complete (see complete_particles).
  struct Finish {
    double half_dt = 0;
    bool kick = false, drift = false, have_reference = false;
  };

  // One parallel region per force evaluation: each thread sweeps its own contiguous share of the blocks in
  // ascending order (thread t of T: blocks B t/T .. B (t+1)/T - 1), then takes over the blocks of the others
  // that nobody has started yet (each block is claimed once, by an atomic exchange), from the end of their
  // shares backwards; a block's sweep finishes (kicks and drifts) its particles after the last one an
  // earlier block reaches (complete_particles). Then each thread makes the second pass over the first
  // particles of the blocks of its own share, which for block b waits only until blocks 0..b are swept (its
  // reverse pairs from earlier blocks are written then). A thread that runs out of blocks to sweep so starts
  // on the second pass at once instead of waiting at a barrier for the last block.
  // Why shares and not the next free block: with the same blocks every step, a block's particles and pairs
  // stay in the caches of the core that swept them last (a block of the base packing is ~5 MB: more than a
  // core's L2, less than an L3), instead of moving between the cores' caches every step; taking over the
  // others' unstarted blocks keeps the threads busy where the work is uneven along the particles (a fill:
  // the bottom dense, the batch falling on top nearly free of contacts). Measured in bench/BENCHMARKS.md
  // (2026-12-22, ninth session). Safe to overlap, in any assignment: a block's sweep reads
  // the state of its own particles and of partners j > i, so never of an earlier block, which is the only
  // kind the second pass (kick, drift) can be writing at the time; and the particles a sweep finishes are
  // read by no other block's rows. Each particle's sums keep their fixed order, so the bits do not depend on
  // the threads. (Finishing in the sweep took most of the second pass and its wait off the step; the
  // measured gain is in bench/BENCHMARKS.md.)
  template <bool Kick, bool Drift>
  bool passes(System& s, const ForcePass& pass) {
    const double half_dt = pass.half_kick_s;
    const std::size_t n = s.particles_.size();
    const std::size_t block = sweep_block_for(n);
    const std::size_t blocks = (n + block - 1) / block;
    swept_.assign(blocks, 0);
    claimed_.assign(blocks, 0);
    finished_from_.assign(blocks, 0);
    const bool have_reference = s.neighbors_.reference_positions().size() == n;
    refresh_list_cache(s, block, have_reference);
    const SimdLevel level = simd_level();  // here, not in the parallel region: a bad DEM_SIMD throws
    // Two batches per thread (contacts, wall contacts), reused from one evaluation to the next.
    const std::size_t threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
    if (batches_.size() < 2 * threads) batches_.resize(2 * threads);
    const Finish finish{half_dt, Kick, Drift, have_reference};
    advance_history_ = pass.advance_history;
    record_details_ = pass.record_details;
    if constexpr (Law::per_particle_rolling) {  // per evaluation; written before they are read
      rolling_resistance_.resize(n);
      pair_rolling_resistance_.resize(s.neighbors_.pair_count());
    }
    bool moved = Drift && !have_reference;
#pragma omp parallel if (n >= min_parallel_particles()) reduction(|| : moved)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
      auto share_first = [&](std::size_t u) { return blocks * u / team; };  // thread u's share starts here
      auto sweep_if_free = [&](std::size_t b) {
        if (std::atomic_ref<std::uint8_t>(claimed_[b]).exchange(1, std::memory_order_relaxed) != 0) return;
        if (sweep_block(s, b, block, pass.record_details, level, batches_[2 * t], batches_[2 * t + 1], finish,
                        finished_from_[b]))
          moved = true;
        std::atomic_ref<std::uint8_t>(swept_[b]).store(1, std::memory_order_release);
      };
      for (std::size_t b = share_first(t); b < share_first(t + 1); ++b) sweep_if_free(b);
      for (std::size_t u = 1; u < team; ++u) {  // the others' unstarted blocks, each share from its end
        const std::size_t other = (t + u) % team;
        for (std::size_t b = share_first(other + 1); b > share_first(other); --b) sweep_if_free(b - 1);
      }
      std::size_t ready = 0;  // blocks 0..ready-1 are known to be swept
      for (std::size_t b = share_first(t); b < share_first(t + 1); ++b) {
        for (unsigned spins = 0; ready <= b;) {
          if (std::atomic_ref<std::uint8_t>(swept_[ready]).load(std::memory_order_acquire)) {
            ++ready;
          } else if (++spins % 1024 == 0) {
            std::this_thread::yield();  // more threads than cores: let the sweeping one run
          }
        }
        if (finish_block<Kick, Drift>(s, b * block, finished_from_[b], half_dt, have_reference, level))
          moved = true;
      }
    }
    return moved;
  }

  // Pairs and walls of block b (see the top of the file). Leaves in p.force/p.torque everything but the
  // reverse pairs from earlier blocks, and in cross_end_[i] where i's reverse entries from the block start;
  // finishes the particles after the last one an earlier block reaches (complete_particles) and returns
  // whether one moved past half the skin. record_details: also the per-pair results only observers read.
  //
  // The rows are walked in order; each contact goes to a batch, which is evaluated in SIMD lanes when full
  // (step/contact_batch.hpp) and then added to its particles in the order the contacts were found, so that a
  // particle's sum is gravity, then its block's contacts in that order (see the top of the file).
  bool sweep_block(System& s, std::size_t b, std::size_t block, bool record_details, SimdLevel level,
                   ContactBatch& batch, ContactBatch& walls, const Finish& finish, std::size_t& finished_from) {
    Particles& p = s.particles_;
    NeighborList& nl = s.neighbors_;
    PairForces& out = s.pair_forces_;
    const Container& box = s.settings_.container;
    const Vec3 g = s.settings_.gravity_m_s2;
    const std::size_t n = p.size();
    const bool clear_every_open_pair = s.pair_histories_unchecked_;
    const System::EqualSpheres equal = s.equal_spheres_;
    batch.count = 0;
    walls.count = 0;
    const std::size_t begin = b * block, end = std::min(n, begin + block);
    // Every particle of the block starts from gravity: a contact adds to both its particles as soon as it
    // is evaluated when the partner lies in the block too (flush).
    for (std::size_t i = begin; i < end; ++i) {
      p.force[i] = p.mass[i] * g;
      p.torque[i] = Vec3::Zero();
    }
    if constexpr (Law::per_particle_rolling)
      std::fill(rolling_resistance_.begin() + begin, rolling_resistance_.begin() + end, 0.0);
    // The pair loop reads through local pointers and keeps the batch's count in a register: a store to
    // in_contact (bytes, which may alias anything) would otherwise make the compiler reload every vector's
    // data pointer and the count after each pair.
    const Vec3* const position = p.position.data();
    const double* const radius = p.radius.data();
    const std::uint32_t* const row_start = nl.row_start.data();
    const std::uint32_t* const partner = nl.partner.data();
    std::uint8_t* const in_contact = out.in_contact.data();
    double* const history = nl.history.data();
    const int history_doubles = 3 * law_.history_vectors();  // per pair (a constant for a compiled law)
    [[maybe_unused]] const Container image = box;  // a local copy, for the same reason
    if (equal.all_equal) {
      batch.fill_equal_spheres({equal.radius_m, equal.reach_m, equal.radius_eff_m, equal.sqrt_radius_eff,
                                equal.mass_eff_kg});
    } else {
      batch.equal_filled = false;
    }
    // The pair test in lanes where the level has lane kernels (step/simd_kernels.hpp), over the block's pairs in
    // order, with the same results. Not while every open pair's history is to be cleared (the first sweep
    // of a new list).
    if (has_lane_kernels(level) && !clear_every_open_pair && nl.pair_row.size() == nl.pair_count() &&
        3 * n < std::size_t{1} << 31) {
      PairSweep in;
      in.position = position->data();
      in.particles = static_cast<std::uint32_t>(n);
      in.prefetch_ahead = kPartnerReach;
      in.radius = equal.all_equal ? nullptr : radius;
      in.reach = equal.reach_m;
      in.partner = partner;
      in.pair_row = nl.pair_row.data();
      in.in_contact = in_contact;
      in.history = history;
      in.history_doubles = static_cast<std::uint32_t>(history_doubles);
      in.periodic = Periodic;
      for (int a = 0; a < 3; ++a) in.period[a] = image.period_m[a], in.inverse_period[a] = image.inverse_period[a];
      const std::uint32_t k_end = row_start[end];
      for (std::uint32_t k = row_start[begin]; k < k_end;) {
        k = sweep_pairs(level, in, k, k_end, batch);
        if (batch.count > ContactBatch::kCapacity - kMaxLaneWidth) flush(s, batch, end, record_details, level);
      }
    } else
    {
      int count = 0;
      for (std::size_t i = begin; i < end; ++i) {
        const Vec3 xi = position[i];
        const double ri = radius[i];
        for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
          const std::uint32_t j = partner[k];
          Vec3 d = position[j] - xi;
          if constexpr (Periodic) d = fast_minimum_image(image, d);
          const double reach = equal.all_equal ? equal.reach_m : ri + radius[j];
          const double dist_sq = d.squaredNorm();
          const std::uint8_t touching = dist_sq < reach * reach;
          // Without a branch (contacts and open pairs alternate unpredictably in a packing): every pair is
          // written into the next batch slot, with the separation the test computed, and only a contact keeps
          // it. An open pair forgets its tangential spring; only its flag is written, the other per-pair
          // results are meaningful only where in_contact is set (see PairForces). Its history is already zero
          // unless it was a contact at the last evaluation (System::pair_histories_unchecked_), so only a
          // contact that opens clears it: a rare, predicted branch instead of reading and writing every listed
          // pair's history.
          const std::uint8_t was_touching = in_contact[k];
          in_contact[k] = touching;
          double* const h = history + std::size_t{k} * history_doubles;
          if (clear_every_open_pair) {
            for (int m = 0; m < history_doubles; ++m) h[m] = masked(h[m], contact_mask(touching));
          } else if (was_touching > touching) {
            std::fill_n(h, history_doubles, 0.0);
          }
          batch.dx[count] = d.x(), batch.dy[count] = d.y(), batch.dz[count] = d.z();
          batch.dist_sq[count] = dist_sq;
          if (!equal.all_equal) batch.reach[count] = reach;  // else in every lane already
          batch.pair[count] = k;
          batch.particle[count] = static_cast<std::uint32_t>(i);
          count += touching;
          if (count == ContactBatch::kCapacity) {
            batch.count = count;
            flush(s, batch, end, record_details, level);
            count = 0;
          }
        }
      }
      batch.count = count;
    }
    flush(s, batch, end, record_details, level);
    // Every row of the block is in: its particles' wall contacts, and the rest of the step for those after
    // the last one an earlier block reaches.
    return complete_particles(s, b, begin, end, walls, level, finish, finished_from);
  }

  // What the sweep needs of the neighbour list that stays the same until the list changes (a rebuild, a
  // restore, a renumbering: NeighborList::version) or the blocks do: per particle, where its reverse pairs from
  // earlier blocks end (cross_end_), per block one past the last particle an earlier block reaches, and the
  // wall candidates. Computed once per list instead of at every step: the sweep's walk over every particle of
  // a block for these was most of its own share of the step (perf, bench/BENCHMARKS.md 2026-12-22 ninth
  // session).
  //
  // Wall candidates: the particles that may touch the floor or the cylinder before the list changes again.
  // Every force evaluation finds each particle within half the skin of its position at the last build
  // (NeighborList::reference_positions: a particle that moved farther triggers a rebuild first), so one
  // whose gap to both walls was more than 0.55 skins there cannot touch either until then: its overlap stays
  // below -0.05 skins (20 um for the study's 0.4 mm skin), far beyond any rounding, so the sweep's test would
  // find no contact. Only the candidates are tested (in the order of the particles, as before); the others'
  // wall slots are cleared here if they still hold a contact, as the test would clear them now (the sweep that
  // follows is the first at this list: the positions are then within half a skin of the reference too).
  // Without reference positions, while every wall slot is to be checked (System::wall_slots_unchecked_),
  // or with a period along z, every particle is tested, as before.
  void refresh_list_cache(System& s, std::size_t block, bool have_reference) {
    const Particles& p = s.particles_;
    const NeighborList& nl = s.neighbors_;
    const std::size_t n = p.size();
    const std::size_t blocks = (n + block - 1) / block;
    const bool lists = (Floor || Cylinder) && have_reference && !s.wall_slots_unchecked_ &&
                       s.settings_.container.period_m.z() == 0;
    // The same list and blocks: current, unless the candidates are wanted and were not made. (Without them,
    // while the slots are to be checked or there is no reference, every particle is tested this time.)
    if (cache_.valid && cache_.version == nl.version() && cache_.particles == n && cache_.block == block &&
        (cache_.wall_lists || !lists)) {
      cache_.wall_lists = lists;
      return;
    }
    cache_.valid = true;
    cache_.version = nl.version();
    cache_.particles = n;
    cache_.block = block;
    cross_end_.resize(n);
    last_reached_.assign(blocks, 0);
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t from = b * block, to = std::min(n, from + block);
      const std::uint32_t block_first_pair = nl.row_start[from];
      std::size_t last_reached = from;  // one past the last particle an earlier block reaches
      for (std::size_t i = from; i < to; ++i) {
        // i's reverse entries from earlier blocks come first (ascending pairs); the second pass adds them.
        std::uint32_t r = nl.reverse_start[i];
        const std::uint32_t r_end = nl.reverse_start[i + 1];
        while (r < r_end && nl.reverse_pair[r] < block_first_pair) ++r;
        cross_end_[i] = r;
        if (r != nl.reverse_start[i]) last_reached = i + 1;
      }
      last_reached_[b] = last_reached;
    }
    cache_.wall_lists = lists;
    wall_candidates_.clear();
    candidates_start_.assign(blocks + 1, 0);
    if (!lists) return;
    const std::vector<Vec3>& reference = nl.reference_positions();
    const double reach_m = 0.55 * nl.skin_m();
    [[maybe_unused]] const FloorWall floor = FloorWall::of(s.settings_.container);
    [[maybe_unused]] const CylinderWall cylinder = CylinderWall::of(s.settings_.container);
    WallContacts& wc = s.wall_contacts_;
    for (std::size_t b = 0; b < blocks; ++b) {
      candidates_start_[b] = static_cast<std::uint32_t>(wall_candidates_.size());
      for (std::size_t i = b * block, to = std::min(n, (b + 1) * block); i < to; ++i) {
        const Vec3& x = reference[i];
        const double r = p.radius[i];
        bool candidate = false;
        if constexpr (Floor) candidate = candidate || !(floor.overlap(x, r) < -reach_m);
        if constexpr (Cylinder) candidate = candidate || !(cylinder.overlap(x, r) < -reach_m);
        if (candidate) {
          wall_candidates_.push_back(static_cast<std::uint32_t>(i));
        } else {
          for (int wall = 0; wall < WallContacts::Count; ++wall)
            if (wc.overlap_m[wall].size() == n && wc.overlap_m[wall][i] != 0) open_wall_slot(wc, wall, i);
        }
      }
    }
    candidates_start_[blocks] = static_cast<std::uint32_t>(wall_candidates_.size());
  }

  // Block b's particles from..to-1, whose rows are all evaluated (so their contacts within the block are in):
  // their wall contacts (the wall candidates of the block, refresh_list_cache, or every particle), and then,
  // for the particles after the last one an earlier block reaches (finished_from on), the second half kick
  // and, with drift, the next step's first half kick and drift (finish_block's arithmetic, in the same
  // order); the others wait for the second pass. Safe with other threads: a particle that no earlier block
  // lists is read only by its own block's rows, all done, since rows after it list only partners j > i.
  // Returns whether one of them moved past half the skin.
  bool complete_particles(System& s, std::size_t b, std::size_t from, std::size_t to, ContactBatch& walls,
                          SimdLevel level, const Finish& finish, std::size_t& finished_from) {
    Particles& p = s.particles_;
    [[maybe_unused]] const std::size_t n = p.size();
    [[maybe_unused]] WallContacts& wc = s.wall_contacts_;
    if constexpr (Floor || Cylinder) {
      if (cache_.wall_lists) {
        const std::uint32_t* const candidate = wall_candidates_.data();
        const std::uint32_t q_end = candidates_start_[b + 1];
        for (std::uint32_t q = candidates_start_[b]; q < q_end; ++q) {
          prefetch_wall_slots(wc, candidate[std::min<std::size_t>(q + kWallAhead, q_end - 1)], candidate[q]);
          wall_contacts_of(s, walls, candidate[q], level);
        }
      } else {
        for (std::size_t i = from; i < to; ++i) {
          prefetch_wall_slots(wc, std::min(i + kWallAhead, n - 1), i);
          wall_contacts_of(s, walls, i, level);
        }
      }
    }
    flush_walls(s, walls, level);
    // The particles up to the last one an earlier block reaches are the second pass's, and a few more: the
    // other threads read those, and a particle's Vec3s share 64-byte lines with up to three neighbours'
    // on each side, whose writing would take the lines from the readers' caches (in small systems that made
    // 2 threads no faster than 1; bench/BENCHMARKS.md).
    constexpr std::size_t kLineNeighbours = 3;
    const std::size_t last_reached = last_reached_[b];
    finished_from = last_reached == from ? from : std::min(to, last_reached + kLineNeighbours);
    from = finished_from;
    // These particles' sums are complete (no earlier block reaches them): their rolling torque now.
    if constexpr (Law::per_particle_rolling) add_rolling_torques(p, from, to, s.settings_.dt_s, level);
    if (!finish.kick) return false;
    return kick_particles(s, from, to, finish.half_dt, finish.drift, finish.have_reference, level);
  }

  // Particle i's wall contacts: most particles touch none, and their slots were cleared when their contact
  // opened, so the common case reads one value and writes nothing (see open_wall_slot). A contact goes to a
  // batch of wall contacts (floor before cylinder: that is the order of the sums).
  void wall_contacts_of(System& s, ContactBatch& walls, std::size_t i, SimdLevel level) {
    const Particles& p = s.particles_;
    WallContacts& wc = s.wall_contacts_;
    const bool check_every_wall_slot = s.wall_slots_unchecked_;
    const Vec3& x = p.position[i];
    if constexpr (Floor) {
      const FloorWall floor = FloorWall::of(s.settings_.container);
      const double overlap = floor.overlap(x, p.radius[i]);
      if (overlap > 0) add_wall_contact(s, walls, i, WallContacts::Floor, overlap, FloorWall::normal(), level);
      else if (check_every_wall_slot || wc.overlap_m[WallContacts::Floor][i] != 0)
        open_wall_slot(wc, WallContacts::Floor, i);
    }
    if constexpr (Cylinder) {
      const CylinderWall cylinder = CylinderWall::of(s.settings_.container);
      // Most particles are far from the wall: for them the square root of rho is not taken. rho^2 below
      // (R - r)^2 (1 - 1e-6) puts the sphere at least ~5e-7 (R - r) inside, a million times the rounding of
      // rho, so the overlap rho + r - R would be negative: the same answer as computing it (the same bits).
      const double radius_i = p.radius[i];
      const double inner = cylinder.radius_m - radius_i;
      const double rho_sq = x.x() * x.x() + x.y() * x.y();  // axis_distance's sum
      bool touches = false;
      if (!(inner > 0 && rho_sq < inner * inner * (1 - 1e-6))) {
        const double rho = std::sqrt(rho_sq);  // = CylinderWall::axis_distance(x)
        const double overlap = cylinder.overlap_at(rho, radius_i);
        // The normal (two divisions) only for a particle that touches the wall.
        touches = overlap > 0;
        if (touches)
          add_wall_contact(s, walls, i, WallContacts::Cylinder, overlap, CylinderWall::normal_at(x, rho), level);
      }
      if (!touches && (check_every_wall_slot || wc.overlap_m[WallContacts::Cylinder][i] != 0))
        open_wall_slot(wc, WallContacts::Cylinder, i);
    }
  }

  // Particles from..to-1, whose sums are complete: the second half kick and, with drift, the next step's
  // first half kick and drift (System::half_kick, System::drift's arithmetic, in the same order), in lanes
  // where the level has lane kernels (step/simd_kernels.hpp, the same bits). Returns whether one of them moved
  // past half the skin.
  static bool kick_particles(System& s, std::size_t from, std::size_t to, double half_dt, bool drift,
                             bool have_reference, SimdLevel level) {
    Particles& p = s.particles_;
    const std::vector<Vec3>& reference = s.neighbors_.reference_positions();
    const double limit_sq = s.neighbors_.half_skin_sq();
    const double dt = s.settings_.dt_s;
    if (has_lane_kernels(level)) {
      KickLanes lanes;
      lanes.velocity = p.velocity.data()->data();
      lanes.angular_velocity = p.angular_velocity.data()->data();
      lanes.position = p.position.data()->data();
      lanes.force = p.force.data()->data();
      lanes.torque = p.torque.data()->data();
      lanes.mass = p.mass.data();
      lanes.inertia = p.inertia.data();
      lanes.reference = have_reference ? reference.data()->data() : nullptr;
      lanes.half_dt_s = half_dt;
      lanes.dt_s = dt;
      lanes.drift = drift;
      lanes.half_skin_sq = limit_sq;
      return kick_drift(level, lanes, from, to);
    }
    bool moved = false;
    for (std::size_t i = from; i < to; ++i) {
      System::half_kick(p, i, half_dt);
      if (drift) {
        System::half_kick(p, i, half_dt);
        System::drift_particle(p, i, dt);
        if (have_reference && NeighborList::moved_past_half_skin(p.position[i], reference[i], limit_sq)) moved = true;
      }
    }
    return moved;
  }

  // Gathers the rest of the batch's inputs (the sweep wrote each contact's pair, particle, separation and
  // reach), evaluates it and writes its results: the per-pair slots and histories, and each contact's share
  // of its particle i's force and torque, in the order the contacts were found.
  // Not inlined: one copy serves both sweeps (lanes and scalar), and it keeps its own line in a profile.
  [[gnu::noinline]] void flush(System& s, ContactBatch& batch, std::size_t block_end, bool record_details,
                               SimdLevel level) {
    if (batch.count == 0) return;
    Particles& p = s.particles_;
    PairForces& out = s.pair_forces_;
    const int history_doubles = 3 * law_.history_vectors();  // per pair, as the sweep's (a constant here)
    const System::EqualSpheres equal = s.equal_spheres_;
    const std::size_t last = p.size() - 1;
    // Through local pointers, as the sweep: a store through a vector (a byte above all, which may alias
    // anything) would otherwise make the compiler reload every vector's data pointer, and the history's
    // stride from its layout, at each contact.
    const std::uint32_t* const partner = s.neighbors_.partner.data();
    double* const history = s.neighbors_.history.data();
    const Vec3* const velocity = p.velocity.data();
    const Vec3* const spin = p.angular_velocity.data();
    // d, dist_sq and reach are the sweep's. At the lane levels, v_i - v_j, the spins and the histories a
    // vector of contacts at a time (step/simd_kernels.hpp gather_contacts, the same values; paired
    // one-thread A/Bs of the settled base packing: 1.01-1.08x on an AVX2-only Zen 3 EPYC, 1.026x at
    // AVX-512 on a Zen 5 EPYC; bench/BENCHMARKS.md 2026-12-21 and 2026-12-22); at the baseline, and for
    // unequal spheres' radii and masses, one contact at a time.
    const bool lanes = has_lane_kernels(level);
    if (lanes) {
      ContactGather in;
      in.partner = partner;
      in.velocity = velocity->data();
      in.angular_velocity = spin->data();
      in.history = history;
      in.history_doubles = static_cast<std::uint32_t>(history_doubles);
      in.prefetch_ahead = static_cast<std::uint32_t>(kPartnerReach);
      in.last = static_cast<std::uint32_t>(last);
      gather_contacts(level, in, batch);
    }
    if (!lanes || !equal.all_equal) {
      for (int l = 0; l < batch.count; ++l) {
        const std::uint32_t k = batch.pair[l];
        const std::uint32_t i = batch.particle[l];
        const std::uint32_t j = partner[k];
        if (!lanes) {
          // A particle's velocities are first read here as the partner of a row up to ~530 places before it
          // (the base packing in spatial order), long after the last step wrote them: fetch them that far ahead.
          const std::size_t ahead = std::min<std::size_t>(i + kPartnerReach, last);
          __builtin_prefetch(velocity + ahead);
          __builtin_prefetch(spin + ahead);
          const Vec3 v = velocity[i] - velocity[j];
          batch.vx[l] = v.x(), batch.vy[l] = v.y(), batch.vz[l] = v.z();
          const Vec3& wi = spin[i];
          const Vec3& wj = spin[j];
          batch.wix[l] = wi.x(), batch.wiy[l] = wi.y(), batch.wiz[l] = wi.z();
          batch.wjx[l] = wj.x(), batch.wjy[l] = wj.y(), batch.wjz[l] = wj.z();
          const double* const h = history + std::size_t{k} * history_doubles;
          for (int d = 0; d < history_doubles; ++d) batch.history[d][l] = h[d];
        }
        if (!equal.all_equal) {  // equal spheres: the same values in every lane already (fill_equal_spheres)
          const double ri = p.radius[i], rj = p.radius[j];
          const double reach = batch.reach[l];
          batch.radius_i[l] = ri;
          batch.radius_j[l] = rj;
          batch.radius_eff[l] = ri * rj / reach;
          batch.sqrt_radius_eff[l] = std::sqrt(batch.radius_eff[l]);
          batch.mass_eff[l] = reduced(p.mass[i], p.mass[j]);
        }
      }
    }
    if (half_overlap_arm_) set_half_overlap_arms(p, partner, batch);
    evaluate_batch(law_, s.particle_particle_, history_dt(s), batch, level, record_details);
    Vec3* const force = p.force.data();
    Vec3* const torque = p.torque.data();
    Vec3* const force_on_i_out = out.force_on_i.data();
    Vec3* const torque_on_j_out = out.torque_on_j.data();
    [[maybe_unused]] double* const resistance = rolling_resistance_.data();
    [[maybe_unused]] double* const pair_resistance = pair_rolling_resistance_.data();
    const bool advance_history = advance_history_;
    for (int l = 0; l < batch.count; ++l) {
      const std::uint32_t k = batch.pair[l];
      const std::uint32_t i = batch.particle[l];
      const std::uint32_t j = partner[k];
      const Vec3 force_on_i(batch.fx[l], batch.fy[l], batch.fz[l]);
      const Vec3 torque_on_j(batch.tjx[l], batch.tjy[l], batch.tjz[l]);
      if (advance_history) {
        double* const h = history + std::size_t{k} * history_doubles;
        for (int d = 0; d < history_doubles; ++d) h[d] = batch.history[d][l];
      }
      force[i] += force_on_i;
      torque[i] += Vec3(batch.tix[l], batch.tiy[l], batch.tiz[l]);
      if constexpr (Law::per_particle_rolling) resistance[i] += batch.rolling_resistance[l];
      if (j < block_end) {  // the partner is this block's too: its reaction goes straight into its sum
        force[j] -= force_on_i;
        torque[j] += torque_on_j;
        if constexpr (Law::per_particle_rolling) resistance[j] += batch.rolling_resistance[l];
      } else {  // a later block's: its second pass will read it
        force_on_i_out[k] = force_on_i;
        torque_on_j_out[k] = torque_on_j;
        if constexpr (Law::per_particle_rolling) pair_resistance[k] = batch.rolling_resistance[l];
      }
      if (record_details) {  // uniform over the sweep: predicted, and one kernel instead of two
        force_on_i_out[k] = force_on_i;
        out.tangential_on_i[k] = Vec3(batch.ftx[l], batch.fty[l], batch.ftz[l]);
        out.normal_N[k] = batch.normal_N[l];
        out.sliding[k] = batch.sliding[l] != 0 ? 1 : 0;
      }
    }
    batch.count = 0;
  }

  // contact.tangential.lever_arm = radius_minus_half_overlap: the kernel takes the batch's radius_i and
  // radius_j as the lever arms (the slip velocity's rotational part and the tangential torques), so they are
  // written here as R - delta_n/2, with delta_n computed as the kernel's first pass computes it (reach - the
  // square root of dist_sq: the same bits). In every lane, since equal spheres' lanes hold the radii from
  // fill_equal_spheres, which must refill them for the next batch of R's (equal_filled = false). Off by
  // default (R, as LAMMPS): the default path never comes here, so its bits are those before the option.
  static void set_half_overlap_arms(const Particles& p, const std::uint32_t* partner, ContactBatch& batch) {
    for (int l = 0; l < batch.count; ++l) {
      const std::uint32_t i = batch.particle[l], j = partner[batch.pair[l]];
      const double half_overlap = 0.5 * (batch.reach[l] - std::sqrt(batch.dist_sq[l]));
      batch.radius_i[l] = p.radius[i] - half_overlap;
      batch.radius_j[l] = p.radius[j] - half_overlap;
    }
    batch.equal_filled = false;
  }

  // Pair k's reaction on its partner j, masked to +0 for an open pair.
  static void add_reverse(const PairForces& pf, std::uint32_t k, Vec3& force, Vec3& torque) {
    const std::uint64_t mask = contact_mask(pf.in_contact[k]);
    force -= masked(pf.force_on_i[k], mask);
    torque += masked(pf.torque_on_j[k], mask);
  }

  // Particles touch a wall sparsely along the arrays (the cylinder: one in eight of the base packing, spread
  // over the whole block), so a wall contact's history and results lie on cache lines the hardware does not
  // fetch ahead, and each contact waited for its history (a visible share of perf's samples of the step,
  // bench/BENCHMARKS.md). A slot that
  // was a contact at the last evaluation (overlap != 0) will most likely be one again, so its history is
  // fetched a few particles ahead (its overlap's line comes with the test below; the observers' results are
  // written only on recorded evaluations, flush_walls, so they are not fetched); for the others the
  // particle's own, cached, slot is named instead, so that there is no branch. (always_inline: GCC counts prefetches as no side effect, so it took a function of them for
  // pure and dropped the call.)
  // `ahead` is the particle kWallAhead places (or candidates) after i.
  static constexpr std::size_t kWallAhead = 16;
  [[gnu::always_inline]] static void prefetch_wall_slots(const WallContacts& wc, std::size_t ahead, std::size_t i) {
    for (int wall = 0; wall < WallContacts::Count; ++wall) {
      if ((wall == WallContacts::Floor && !Floor) || (wall == WallContacts::Cylinder && !Cylinder)) continue;
      const std::size_t slot = wc.overlap_m[wall][ahead] != 0 ? ahead : i;
      __builtin_prefetch(wc.history[wall].at(slot));
    }
  }

  // A wall slot whose contact is open: the history is forgotten and the results cleared. A contact stores
  // its overlap (> 0), so a slot with overlap exactly 0 is already clear (slots start zeroed); only after
  // mutable_wall_contacts() may a slot hold a history without a contact, and the next sweep clears them all.
  static void open_wall_slot(WallContacts& wc, int wall, std::size_t i) {
    wc.history[wall].reset(i);
    wc.force[wall][i].setZero();
    wc.tangential[wall][i].setZero();
    wc.normal_N[wall][i] = 0;
    wc.overlap_m[wall][i] = 0;
    wc.sliding[wall][i] = 0;
  }

  // One wall contact of particle i (overlap > 0), with the wall on the j side (infinite radius, mass and
  // inertia); `normal` is the unit normal towards the wall. Its inputs go to the wall batch.
  void add_wall_contact(System& s, ContactBatch& walls, std::size_t i, int wall, double overlap,
                        const Vec3& normal, SimdLevel level) {
    const Particles& p = s.particles_;
    const int l = walls.count;
    const double ri = p.radius[i];
    walls.overlap[l] = overlap;
    walls.dx[l] = normal.x(), walls.dy[l] = normal.y(), walls.dz[l] = normal.z();
    walls.radius_i[l] = half_overlap_arm_ ? ri - 0.5 * overlap : ri;  // the lever arm (set_half_overlap_arms)
    walls.radius_j[l] = 0;
    const Vec3& v = p.velocity[i];
    walls.vx[l] = v.x(), walls.vy[l] = v.y(), walls.vz[l] = v.z();
    const Vec3& w = p.angular_velocity[i];
    walls.wix[l] = w.x(), walls.wiy[l] = w.y(), walls.wiz[l] = w.z();
    const double* const h = s.wall_contacts_.history[wall].at(i);
    for (int d = 0; d < 3 * law_.history_vectors(); ++d) walls.history[d][l] = h[d];
    walls.radius_eff[l] = ri;
    walls.sqrt_radius_eff[l] = std::sqrt(ri);
    walls.mass_eff[l] = p.mass[i];
    walls.pair[l] = static_cast<std::uint32_t>(wall);
    walls.particle[l] = static_cast<std::uint32_t>(i);
    if (++walls.count == ContactBatch::kCapacity) flush_walls(s, walls, level);
  }

  // Evaluates the wall batch; writes the wall slots and adds each contact to its particle, in order.
  void flush_walls(System& s, ContactBatch& walls, SimdLevel level) {
    if (walls.count == 0) return;
    evaluate_batch<Law, true>(law_, s.particle_wall_, history_dt(s), walls, level, record_details_);
    Particles& p = s.particles_;
    WallContacts& wc = s.wall_contacts_;
    for (int l = 0; l < walls.count; ++l) {
      const int wall = static_cast<int>(walls.pair[l]);
      const std::uint32_t i = walls.particle[l];
      const Vec3 f(walls.fx[l], walls.fy[l], walls.fz[l]);
      p.force[i] += f;
      p.torque[i] += Vec3(walls.tix[l], walls.tiy[l], walls.tiz[l]);
      if (advance_history_) {
        double* const h = wc.history[wall].at(i);
        for (int d = 0; d < 3 * law_.history_vectors(); ++d) h[d] = walls.history[d][l];
      }
      if constexpr (Law::per_particle_rolling) rolling_resistance_[i] += walls.rolling_resistance[l];
      wc.overlap_m[wall][i] = walls.overlap[l];  // the step needs it: it says the slot holds a contact
      // The results only observers read (floor and wall forces, snapshots), like the pairs': on the
      // evaluations that record them (the last step of System::advance, System::compute_forces). Written on
      // every step they were four more scattered lines per wall contact (one particle in eight touches the
      // cylinder, spread over the arrays). A slot whose contact opens is cleared at once (open_wall_slot),
      // so a recorded evaluation leaves every slot current.
      if (record_details_) {
        wc.force[wall][i] = f;
        wc.tangential[wall][i] = Vec3(walls.ftx[l], walls.fty[l], walls.ftz[l]);
        wc.normal_N[wall][i] = walls.normal_N[l];
        wc.sliding[wall][i] = walls.sliding[l] != 0 ? 1 : 0;
      }
    }
    walls.count = 0;
  }

  // Particles begin..end of the second pass (a block's first particles, up to where its sweep finished the
  // rest: finished_from_): adds the reverse pairs from earlier blocks; with Kick, also
  // applies the second half kick of the velocity-Verlet step (v += dt/2 F/m, w += dt/2 T/I), exactly as
  // System::step would; with Drift, then the next step's first half kick and drift, exactly as System::drift
  // would, and returns its displacement check.
  template <bool Kick, bool Drift>
  bool finish_block(System& s, std::size_t begin, std::size_t end, double half_dt, bool have_reference,
                    SimdLevel level) {
    static_assert(Kick || !Drift);
    Particles& p = s.particles_;
    const NeighborList& nl = s.neighbors_;
    const PairForces& pf = s.pair_forces_;
    for (std::size_t i = begin; i < end; ++i) {
      Vec3 force = p.force[i];
      Vec3 torque = p.torque[i];
      for (std::uint32_t r = nl.reverse_start[i]; r < cross_end_[i]; ++r) add_reverse(pf, nl.reverse_pair[r], force, torque);
      p.force[i] = force;
      p.torque[i] = torque;
      if constexpr (Law::per_particle_rolling) {  // the reverse pairs' shares (the torque below)
        double& resistance = rolling_resistance_[i];
        for (std::uint32_t r = nl.reverse_start[i]; r < cross_end_[i]; ++r) {
          const std::uint32_t k = nl.reverse_pair[r];
          if (pf.in_contact[k]) resistance += pair_rolling_resistance_[k];
        }
      }
    }
    // Each particle's sums are complete: its rolling torque (then nothing else touches its torque).
    if constexpr (Law::per_particle_rolling) add_rolling_torques(p, begin, end, s.settings_.dt_s, level);
    // Then the kicks (and drift) of the whole range, in lanes where the level has them: each particle's sum
    // is complete above, so the order of its operations is the same. (At 5,000 particles most particles are
    // finished here, not in the sweep: the scalar kicks were a sixth of a fill's samples in perf.)
    if constexpr (!Kick) return false;
    return kick_particles(s, begin, end, half_dt, Drift, have_reference, level);
  }

  // The time step of the history increment: 0 in an evaluation that must not advance the histories
  // (System::prepare: a measurement does not change the state, docs/physics.md §12).
  double history_dt(const System& s) const { return advance_history_ ? s.settings_.dt_s : 0.0; }

  // Model A: the rolling torques of particles from..to-1 (add_rolling_torque), in lanes where the level has
  // them (step/simd_kernels.hpp: the same bits; the scalar loop's branch on |needed| <= bound and its square
  // root and division per particle were a fifth of the sweep's own samples at AVX2).
  void add_rolling_torques(Particles& p, std::size_t from, std::size_t to, double dt, SimdLevel level) const {
    if (from >= to) return;
    if (has_lane_kernels(level)) {
      RollingLanes lanes;
      lanes.torque = p.torque.data()->data();
      lanes.angular_velocity = p.angular_velocity.data()->data();
      lanes.inertia = p.inertia.data();
      lanes.resistance = rolling_resistance_.data();
      lanes.dt_s = dt;
      rolling_torque(level, lanes, from, to);
      return;
    }
    for (std::size_t i = from; i < to; ++i) add_rolling_torque(p, i, dt);
  }

  // Model A: particle i's rolling torque from its resistance bound and its other torques, added to them
  // (docs/physics.md §2.5). Called once per evaluation, when i's sums are complete, before its kick.
  void add_rolling_torque(Particles& p, std::size_t i, double dt) const {
    const double resistance = rolling_resistance_[i];
    if (resistance == 0) return;
    const PlainVec3 torque(p.torque[i]);
    p.torque[i] = (torque + rolling_torque_on_particle(resistance, PlainVec3(p.angular_velocity[i]), torque,
                                                       p.inertia[i], dt))
                      .eigen();
  }

  Law law_;
  std::string name_;
  ForceKernel kernel_;
  bool half_overlap_arm_ = false;                 // contact.tangential.lever_arm (set_half_overlap_arms)
  bool advance_history_ = true;                   // this evaluation's ForcePass::advance_history
  bool record_details_ = true;                    // and its ForcePass::record_details
  std::vector<double> rolling_resistance_;        // model A, per particle: sum of mu_r F_cn of its contacts
  std::vector<double> pair_rolling_resistance_;   // model A, per pair reaching a later block: its mu_r F_cn
  // Per list (refresh_list_cache): per particle the end of its reverse entries from earlier blocks, per block
  // one past the last particle an earlier block reaches, the wall candidates in particle order and where
  // each block's start.
  struct ListCache {
    bool valid = false, wall_lists = false;
    std::uint64_t version = 0;
    std::size_t particles = 0, block = 0;
  } cache_;
  std::vector<std::uint32_t> cross_end_;
  std::vector<std::size_t> last_reached_;
  std::vector<std::uint32_t> wall_candidates_;
  std::vector<std::uint32_t> candidates_start_;
  std::vector<std::uint8_t> swept_;       // per block: 1 once its sweep is written (atomic_ref, release/acquire)
  std::vector<std::uint8_t> claimed_;     // per block: 1 once a thread has taken its sweep (atomic_ref exchange)
  std::vector<std::size_t> finished_from_;  // per block: the sweep finished its particles from here on
  std::vector<ContactBatch> batches_;     // per thread: its contact batch and its wall batch
};

// ---------------------------------------------------------------- the kernels
namespace {

template <class Law>
std::unique_ptr<ForceModel> with_boundaries(const Law& law, const ContactModelSettings& contact, const Container& c,
                                            const std::string& law_name, ForceKernel kernel) {
  const bool arm = half_overlap_lever_arm(contact);
  std::string walls = c.periodic() ? "periodic" : c.cylinder() ? "cylinder" : "open";
  if (c.floor) walls += "+floor";
  const std::string name = law_name + " | " + walls;
  if (c.periodic()) {
    if (c.floor) return std::make_unique<CompiledForceModel<Law, true, true, false>>(law, name, kernel, arm);
    return std::make_unique<CompiledForceModel<Law, true, false, false>>(law, name, kernel, arm);
  }
  if (c.cylinder()) {
    if (c.floor) return std::make_unique<CompiledForceModel<Law, false, true, true>>(law, name, kernel, arm);
    return std::make_unique<CompiledForceModel<Law, false, false, true>>(law, name, kernel, arm);
  }
  if (c.floor) return std::make_unique<CompiledForceModel<Law, false, true, false>>(law, name, kernel, arm);
  return std::make_unique<CompiledForceModel<Law, false, false, false>>(law, name, kernel, arm);
}

struct CompiledCombination {
  const char* normal;
  const char* tangential;
  const char* rolling;
  std::unique_ptr<ForceModel> (*make)(const SystemSettings&, const std::string& law_name);
};

template <class Normal, class Tangential, class Rolling>
std::unique_ptr<ForceModel> compiled_law(const SystemSettings& s, const std::string& law_name) {
  const ContactLaw<Normal, Tangential, Rolling> law{Normal::from_settings(s.contact), Tangential::from_settings(s.contact),
                                                    Rolling::from_settings(s.contact)};
  return with_boundaries(law, s.contact, s.container, law_name, ForceKernel::Compiled);
}

template <class Normal, class Tangential, class Rolling>
constexpr CompiledCombination compiled() {
  return {Normal::kName, Tangential::kName, Rolling::kName,
          [](const SystemSettings& s, const std::string& law_name) {
            return compiled_law<Normal, Tangential, Rolling>(s, law_name);
          }};
}
// The same, with a second compilation for scenes without tangential damping (gamma_t = 0): UndampedTangential
// is Tangential compiled without its damping term, which gives the same bits (law/contact_law.hpp,
// MindlinDeresiewiczModel) at less cost (bench/BENCHMARKS.md).
template <class Normal, class Tangential, class Rolling, class UndampedTangential>
constexpr CompiledCombination compiled_with_undamped() {
  static_assert(std::string_view(Tangential::kName) == UndampedTangential::kName);
  return {Normal::kName, Tangential::kName, Rolling::kName,
          [](const SystemSettings& s, const std::string& law_name) {
            if (s.contact.tangential_damping_ratio == 0)
              return compiled_law<Normal, UndampedTangential, Rolling>(s, law_name);
            return compiled_law<Normal, Tangential, Rolling>(s, law_name);
          }};
}

// The whitelist: the combinations that get a compiled kernel (each compiles 6 kernels, one per boundary
// set, with the law inlined into the SIMD lanes; the study's twice, with and without tangential damping).
// Those the study's scenes and the checks use; every other combination of registered laws runs through the
// generic kernel (the same results, slower).
const CompiledCombination kCompiledCombinations[] = {
    // The study (study/scenes/cylinder.yaml, periodic.yaml: gamma_t = 0) and scenes/demo-silo.yaml.
    compiled_with_undamped<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega, MindlinDeresiewiczUndamped>(),
    // The validation scenes without rolling resistance (tests/scenes/v1, v2, v7; test scenes).
    compiled<HertzViscoelastic, MindlinDeresiewicz, NoRolling>(),
    // The LIGGGHTS-compatible law (bench/liggghts/convert.py's matched scene).
    compiled<HertzRestitution, MindlinLinearSpring, RollingRelativeOmega>(),
};

const CompiledCombination* compiled_combination(const ContactModelSettings& c) {
  for (const CompiledCombination& k : kCompiledCombinations)
    if (c.normal == k.normal && c.tangential == k.tangential && c.rolling == k.rolling) return &k;
  return nullptr;
}

}  // namespace

const char* force_kernel_name(ForceKernel kernel) {
  return kernel == ForceKernel::Compiled ? "compiled" : "generic";
}

std::unique_ptr<ForceModel> make_force_model(const SystemSettings& s) {
  // Every name must be registered (the error names the key and the registered names), also where a
  // compiled kernel exists.
  const GenericLaw generic = generic_law(s.contact);
  const std::string law_name = s.contact.normal + "+" + s.contact.tangential + "+" + rolling_label(s.contact.rolling);
  if (const CompiledCombination* k = compiled_combination(s.contact); k && !s.contact.generic_kernel)
    return k->make(s, law_name);
  return with_boundaries(generic, s.contact, s.container, law_name, ForceKernel::Generic);
}

}  // namespace dem
