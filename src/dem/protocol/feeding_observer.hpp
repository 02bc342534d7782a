// An optional observer of the feeding run (run_feeding, settle): told when each of the protocol's phases
// begins and ends, and given each settling check's values. bench/fill_profile times the phases with it and
// measures what the settling criterion costs (bench/BENCHMARKS.md, "The whole fill, end to end"). It only
// reads: a run with an observer writes the same run file, bit for bit, as one without (tests/protocol).
#pragma once

#include <cstdint>

namespace dem {

class System;

// The phases of a feeding run, in the order of one batch. Every call of the engine in run_feeding falls in
// one of them, except building the system and opening the signals (before the first batch).
enum class FeedingPhase {
  Insertion,          // insert_batch: placing a batch above the pile without overlaps
  Steps,              // System::advance inside settle(): pair loop, rebuilds, integration, energy checks
  SettleChecks,       // the settling criterion after each check interval: floor force, kinetic energy, window
  BatchRecord,        // record_batch: the per-batch measurements of /batches
  Renumbering,        // System::sort_spatially after each batch
  Checkpoint,         // write_checkpoint after each batch
  RunFileOutput,      // opening the run file, writing /batches after each batch, finishing it
  FinalMeasurements,  // the final packing: prepare(), snapshot, profiles, /particles and /contacts
  Count
};

// One settling check: what settle() computed after a check interval of steps.
struct SettleCheck {
  double time_s = 0;            // System::time_s() at the check
  double elapsed_s = 0;         // simulated time since the batch's settling began
  double energy_per_mgd = 0;    // mean kinetic energy per particle in units of m g d
  double floor_force_N = 0;     // the floor's force on the packing, z component
  std::uint64_t step = 0;       // System::step_count() after the interval
  std::uint64_t rebuilds = 0;   // NeighborList::builds() after the interval
  bool accepted = false;        // the criterion held at this check (settle() returns settled)
  double supported_force_N = 0; // floor plus side-wall force on the packing, z components
  double weight_N = 0;          // the packing's weight, total mass times -g_z
  double batch_supported_N = 0; // the contact forces on the batch's particles, z components
  double batch_weight_N = 0;    // the batch's weight, its mass times -g_z
};

class FeedingObserver {
 public:
  virtual ~FeedingObserver() = default;
  virtual void phase_begins(FeedingPhase /*phase*/) {}
  virtual void phase_ends(FeedingPhase /*phase*/) {}
  // Batch `batch` (0-based) starts its settling (after its insertion).
  virtual void settling_begins(std::int64_t /*batch*/, const System& /*system*/) {}
  virtual void settle_check(const SettleCheck& /*check*/) {}
};

// Calls phase_begins on construction and phase_ends on destruction (also when an exception leaves the
// scope); does nothing without an observer.
class ObservedPhase {
 public:
  ObservedPhase(FeedingObserver* observer, FeedingPhase phase) : observer_(observer), phase_(phase) {
    if (observer_ != nullptr) observer_->phase_begins(phase_);
  }
  ~ObservedPhase() {
    if (observer_ != nullptr) observer_->phase_ends(phase_);
  }
  ObservedPhase(const ObservedPhase&) = delete;
  ObservedPhase& operator=(const ObservedPhase&) = delete;

 private:
  FeedingObserver* observer_;
  FeedingPhase phase_;
};

}  // namespace dem
