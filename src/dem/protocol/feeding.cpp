// The feeding run loop: signals, progress printing and the sequence of the protocol's steps. The steps
// themselves live beside it: insertion.cpp (placing a batch), settling.cpp (the settling criterion),
// observe/ (what is measured) and io/ (the run file and the checkpoint).
#include "protocol/feeding.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include <csignal>

#include "h5file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_file.hpp"
#include "observe/batch_record.hpp"
#include "observe/measure.hpp"
#include "protocol/insertion.hpp"
#include "protocol/settling.hpp"
#include "step/parallel.hpp"
#include "observe/snapshot.hpp"
#include "version.hpp"

namespace dem {

namespace {

// SIGTERM / SIGINT: the handler only records the signal; the run stops at the next settling check, or before
// its run file is finished if no check follows (never in the middle of writing a checkpoint), keeps its last
// checkpoint and can be resumed.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void request_stop(int signal) { stop_signal = signal; }

struct Interrupted {
  int signal;
};

class StopSignals {
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGTERM, &action, &old_term_);
    sigaction(SIGINT, &action, &old_int_);
  }
  ~StopSignals() {
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_term_ {};
  struct sigaction old_int_ {};
};

// Called between settling intervals, and before and after the final measurements: the only places a signal
// stops the run.
void stop_if_signalled() {
  if (stop_signal != 0) throw Interrupted{stop_signal};
}

// ---------------------------------------------------------------- wall-clock time and progress
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The run's wall-clock time over all its processes: what earlier processes spent (from the checkpoint) plus
// this process's time.
struct RunClock {
  Clock::time_point start = Clock::now();
  double before_s = 0;
  double total_s() const { return before_s + seconds_since(start); }
};

std::string format_duration(double seconds) {
  char buf[32];
  if (seconds < 120) std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  else if (seconds < 7200) std::snprintf(buf, sizeof buf, "%.1f min", seconds / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
  return buf;
}

struct Remaining {
  double expected_batches = 0;  // fill-height mode: extrapolated from the fill height per batch, at most max_batches
  double time_s = 0;
};

// A batch costs about as much as the particles it settles, so batch k weighs k: the time left is the elapsed
// time scaled by the weights of the batches to come over those done in this process.
Remaining estimate_remaining(const FeedingSettings& feed, const BatchRecord& last, std::int64_t first_batch,
                             std::int64_t batches_done, double elapsed_s) {
  const auto batches = static_cast<double>(feed.batches);
  const auto done = static_cast<double>(batches_done);
  Remaining r;
  r.expected_batches = feed.by_fill_height() && last.fill_height_m > 0
                           ? std::min<double>(batches, std::ceil(feed.fill_height_m / (last.fill_height_m / done)))
                           : batches;
  auto weight = [](double from, double to) { return 0.5 * (to * (to + 1) - from * (from + 1)); };  // sum k, from < k <= to
  const double done_weight = weight(static_cast<double>(first_batch), done);
  r.time_s = done_weight > 0 ? elapsed_s * weight(done, r.expected_batches) / done_weight : 0;
  return r;
}

void print_batch_line(const BatchRecord& r, std::int64_t batch_number, const SettleResult& settled,
                      const Remaining& remaining, double steps_per_s) {
  std::fprintf(stderr,
               "dem: batch %lld/%.0f  N=%lld  t=%.3f s  %s after %.3f s  bottom %.1f Pa  fill %.1f mm  "
               "%.0f steps/s  left ~%s\n",
               static_cast<long long>(batch_number), remaining.expected_batches, static_cast<long long>(r.n_particles),
               r.time_s, settled.settled ? "settled" : "time limit", r.settle_time_s, r.bottom_stress_Pa,
               1e3 * r.fill_height_m, steps_per_s, format_duration(std::max(0.0, remaining.time_s)).c_str());
}

// ---------------------------------------------------------------- the steps of run_feeding
// "scene key 'K' was OLD, now NEW (and 2 more: K2, K3)": the first of `changes` (not empty) and the others' keys.
std::string describe_changes(const std::vector<SceneChange>& changes) {
  const SceneChange& first = changes.front();
  std::string text = "scene key '" + first.key + "' was " + first.old_value + ", now " + first.new_value;
  if (changes.size() == 1) return text;
  text += " (and " + std::to_string(changes.size() - 1) + " more: ";
  constexpr std::size_t kNamed = 5;
  for (std::size_t k = 1; k < changes.size() && k <= kNamed; ++k) text += (k > 1 ? ", " : "") + changes[k].key;
  return text + (changes.size() > kNamed + 1 ? ", ...)" : ")");
}

// A file at out_path is always a finished run (RunFile renames it into place only when it is complete).
// Resuming it does nothing, even if a kill between that rename and the checkpoint's removal left one behind,
// provided it is a run of this very scene (every key: the file is the result of the scene it stores). One of
// another scene is refused, or with ResumeOrRestart run afresh (RunFile replaces it).
// A file at out_path that cannot be read (a damaged disk: HDF5 refuses it, e.g. a checksum error) or is not a
// finished run cannot be checked either: refused like a checkpoint that cannot be read, naming the file and
// HDF5's reason, or with ResumeOrRestart replaced by a run afresh with a line saying why. It was taken for
// "not finished" and rerun with no word, so a damaged result vanished without the user being told.
// Reading the status and the scene checks only the file's metadata (HDF5's own checksums): damage in a dataset's
// values (a flipped byte in /profile or /particles) was not seen, and the damaged run was taken as done. So every
// dataset is read through its Fletcher-32 checksum (h5::File::verify_datasets) before the run counts as finished:
// a full read and decompression of the file, paid only when a resume finds the run finished (its cost and the
// command that measures it: docs/run-file.md, "The checkpoint").
bool already_finished(const std::string& out_path, const std::string& scene_yaml, ResumeMode mode, bool quiet) {
  if (!std::filesystem::exists(out_path)) return false;
  // A file that is not this run's intact result: refused, or with ResumeOrRestart rerun with a line saying why.
  auto not_this_result = [&](const std::string& why) {
    if (mode == ResumeMode::Resume)
      throw SceneError("cannot resume " + out_path + ": the file there is not this run's result: " + why +
                       "; run without --resume to replace it, or with --resume --restart-if-changed");
    std::cerr << "dem: " << out_path << " " << why.substr(3) << "; running it afresh\n";
    return false;
  };
  std::string stored_scene;
  try {
    if (!RunFile::is_finished(out_path))
      return not_this_result("it is not a finished run (its status is not 'finished')");
    stored_scene = RunFile::stored_scene_yaml(out_path);
  } catch (const h5::Error& e) {
    return not_this_result(std::string("it cannot be read (") + e.what() + ")");
  }
  const std::vector<SceneChange> changes = scene_changes(stored_scene, scene_yaml);
  if (!changes.empty()) {
    const std::string why = out_path + " is a finished run of another scene: " + describe_changes(changes);
    if (mode == ResumeMode::Resume)
      throw SceneError("cannot resume: " + why +
                       "; run without --resume to replace it, or with --resume --restart-if-changed");
    std::cerr << "dem: " << why << "; running it afresh\n";
    return false;
  }
  try {
    (void)h5::File(out_path, h5::Mode::Read).verify_datasets();
  } catch (const h5::Error& e) {
    return not_this_result(std::string("it cannot be read (") + e.what() + ")");
  }
  std::filesystem::remove(checkpoint_path(out_path));
  if (!quiet) std::cerr << "dem: " << out_path << " is already finished; nothing to resume\n";
  return true;
}

// Why the checkpoint of out_path cannot continue a run of the scene `scene_yaml`; empty when it can. It can when
// this very dem (program_version) wrote it and the scene it was made with differs at most in keys no batch
// depends on (affects_feeding_state): the resumed run is then bitwise the uninterrupted run of this scene. A
// checkpoint without the record (written by a dem before checkpoints stored their scene) cannot be checked, and
// is treated as made with another scene.
std::string checkpoint_mismatch(const std::string& out_path, const std::string& scene_yaml, bool quiet) {
  const std::optional<std::string> stored = checkpoint_scene_yaml(out_path);
  if (!stored)
    return "it holds no record of the scene it was made with (written by an older dem), so it cannot be checked "
           "against this scene";
  // Another engine would make the batches after the checkpoint: the result would be neither engine's run of
  // the scene, and the run file would name only the second (the runs of one record come from one engine).
  const std::optional<std::string> version = checkpoint_program_version(out_path);
  if (!version)
    return "it holds no record of the dem that wrote it (written by an older dem), so it cannot be checked "
           "against this dem (" + std::string(kProgramVersion) + ")";
  if (*version != kProgramVersion)
    return "it was made by another version of dem: " + *version + ", this is " + kProgramVersion +
           " (the batches after it would come from another engine)";
  // The sweep's largest block is part of the summation order (step/parallel.hpp): batches after the checkpoint
  // summed in other blocks would be neither block size's run, bitwise, of the scene.
  const std::optional<std::int64_t> block = checkpoint_sweep_block_particles(out_path);
  const auto ours = static_cast<std::int64_t>(sweep_block_particles());
  if (!block)
    return "it holds no record of the force sweep's block size it was made with (written by an older dem), so it "
           "cannot be checked against this run's (" + std::to_string(ours) + ")";
  if (*block != ours)
    return "it was made with the force sweep's largest block of " + std::to_string(*block) +
           " particles (DEM_SWEEP_BLOCK_PARTICLES), this run has " + std::to_string(ours) +
           " (part of the summation order: the batches after it would differ in their last bits from either's "
           "uninterrupted run; DEM_SWEEP_BLOCK_PARTICLES=" + std::to_string(*block) + " continues it)";
  std::vector<SceneChange> changes = scene_changes(*stored, scene_yaml);
  std::vector<SceneChange> harmless;
  for (auto it = changes.begin(); it != changes.end();)
    if (affects_feeding_state(it->key)) ++it;
    else {
      harmless.push_back(*it);
      it = changes.erase(it);
    }
  if (!changes.empty()) return "it was made with another scene: " + describe_changes(changes);
  if (!harmless.empty() && !quiet)
    std::cerr << "dem: the scene differs from the checkpoint's only in keys no batch depends on: "
              << describe_changes(harmless) << "\n";
  return "";
}

// The state to start from: the checkpoint's when resuming one, else the empty system.
ProtocolState start_or_resume(System& system, gsl_rng* rng, const Scene& scene, const std::string& scene_yaml,
                              const std::string& out_path, ResumeMode mode, bool quiet) {
  const std::string checkpoint = checkpoint_path(out_path);
  const bool have_checkpoint = mode != ResumeMode::Start && std::filesystem::exists(checkpoint);
  if (mode != ResumeMode::Start && !have_checkpoint && !quiet)
    std::cerr << "dem: no checkpoint for " << out_path << ": starting from the beginning\n";
  if (have_checkpoint) {
    // A checkpoint that cannot be read (not HDF5, truncated: written atomically, so a kill never leaves one,
    // but a crash of the machine before the data reached the disk, or a damaged disk, can) cannot be checked
    // either: refused like one of another scene, or removed with --restart-if-changed, so that the pipeline
    // does not fail on it at every attempt. Read whole, not only its root attributes: one whose scene and
    // version can be read but a dataset cannot (a damaged block, a dataset of the wrong length) was refused
    // with --restart-if-changed too, and kept, and failed the pipeline at every attempt.
    std::string mismatch;
    try {
      mismatch = checkpoint_mismatch(out_path, scene_yaml, quiet);
      if (mismatch.empty()) {
        ProtocolState st = read_checkpoint(out_path, system, rng);
        if (!quiet)
          std::cerr << "dem: resuming " << out_path << " after batch " << st.batches_done << " of "
                    << scene.feeding.batches << "\n";
        return st;
      }
    } catch (const h5::Error& e) {
      mismatch = std::string("it cannot be read (") + e.what() + ")";
    } catch (const SimulationError& e) {  // read_checkpoint's checks of the datasets' lengths and rows
      mismatch = std::string("it cannot be read (") + e.what() + ")";
    }
    if (mode == ResumeMode::Resume)
      throw SceneError("cannot resume " + out_path + " from its checkpoint " + checkpoint + ": " + mismatch +
                       "; resume with the scene it was made with, or start afresh (dem run without --resume, "
                       "or with --resume --restart-if-changed)");
    std::filesystem::remove(checkpoint);
    std::cerr << "dem: removed the checkpoint " << checkpoint << ": " << mismatch << "; starting " << out_path
              << " from the beginning\n";
    // A read that failed part way has filled some of the system (and perhaps the generator): start from the
    // state a run from the beginning starts from.
    system = make_system(scene);
    seed_rng(rng, scene.seed);
  }
  system.prepare();
  return {};
}

// Batch b (0-based): insert it, let it settle, record it, renumber the packing.
SettleResult feed_batch(System& system, const Scene& scene, gsl_rng* rng, std::int64_t b, ProtocolState& st,
                        FeedingObserver* observer) {
  const std::size_t batch_begin = system.particles().size();  // insert_batch appends the batch
  {
    const ObservedPhase phase(observer, FeedingPhase::Insertion);
    insert_batch(system, scene, rng, static_cast<std::size_t>(scene.feeding.batch_particles(b)));
  }
  if (observer != nullptr) observer->settling_begins(b, system);
  const SettleResult settled = settle(system, scene, stop_if_signalled, observer, batch_begin);
  {
    const ObservedPhase phase(observer, FeedingPhase::BatchRecord);
    st.batches.push_back(record_batch(system, scene, settled.settled, settled.time_s));
  }
  // Renumber the whole packing in spatial order. Each batch goes in spatially ordered (insert_batch), but
  // the particles move while they fall and settle, and a packing in its own order runs slower than the same
  // packing sorted (bench/BENCHMARKS.md, "Figures moved from code comments"). Before the checkpoint, so that a
  // resumed run starts from the same arrays as one that was never stopped.
  {
    const ObservedPhase phase(observer, FeedingPhase::Renumbering);
    system.sort_spatially();
  }
  st.batches_done = b + 1;
  return settled;
}

// The checkpoint first, then the run file's /batches: a kill between the two leaves a checkpoint one batch
// ahead of the run file, which a resume rewrites from the checkpoint.
void save_progress(RunFile& out, const std::string& out_path, const std::string& scene_yaml, const System& system,
                   const gsl_rng* rng, const ProtocolState& st, FeedingObserver* observer) {
  {
    const ObservedPhase phase(observer, FeedingPhase::Checkpoint);
    write_checkpoint(out_path, scene_yaml, system, rng, st);
  }
  const ObservedPhase phase(observer, FeedingPhase::RunFileOutput);
  out.write_batches(st.batches);
}

// The final packing: the slab profiles, the contact statistics and the particles' and contacts' state.
void write_final_measurements(RunFile& out, System& system, const Scene& scene) {
  // Refresh the per-contact forces the observers read (same call in a resumed run: results stay identical).
  system.prepare();
  const Snapshot snapshot = take_snapshot(system);
  const PackingMeasurements measured =
      packing_measurements(snapshot, scene.measure.slab_height_m, scene.particle_diameter_m);
  out.write_packing_measurements(measured);
  // dem profile warned of a slab taller than the packing, and dem run, which writes the same profile, did not.
  const std::string taller = slab_taller_than_packing_warning("measure.slab_height", scene.measure.slab_height_m,
                                                              measured.surface.height_m, scene.particle_diameter_m);
  if (!taller.empty()) std::cerr << "dem: warning: " << taller << "\n";
  out.write_final_state(system.particles(), snapshot, particle_stress(snapshot));
}

int report_interrupted(RunFile& out, const std::string& out_path, const ProtocolState& st, int signal) {
  out.mark_interrupted();
  if (st.batches_done > 0)
    std::cerr << "dem: stopped by signal " << signal << " after batch " << st.batches_done << "; the checkpoint "
              << checkpoint_path(out_path) << " is kept: continue with dem run --resume\n";
  else
    std::cerr << "dem: stopped by signal " << signal << " before the first batch finished; nothing to keep\n";
  return 128 + signal;
}

}  // namespace

int run_feeding(const Scene& scene, const std::string& out_path, int threads, bool quiet, ResumeMode resume,
                FeedingObserver* observer) {
  RunClock clock;
  const StopSignals stop_signals;
  System system = make_system(scene);
  Rng rng = make_rng(scene.seed);
  // What the checkpoints record, and a resume checks: the resolved scene (seed included), as the run file stores it.
  const std::string scene_yaml = scene_to_yaml(scene);
  if (resume != ResumeMode::Start && already_finished(out_path, scene_yaml, resume, quiet)) return 0;
  ProtocolState st = start_or_resume(system, rng.get(), scene, scene_yaml, out_path, resume, quiet);
  clock.before_s = st.wall_time_s;
  // The run file (out_path.part until it is finished) is rewritten from the checkpoint on resume: it can
  // always be regenerated, whatever state a kill left it in.
  std::optional<ObservedPhase> opening(std::in_place, observer, FeedingPhase::RunFileOutput);
  RunFile out(out_path, scene, threads);
  out.write_batches(st.batches);
  opening.reset();
  const FeedingSettings& feed = scene.feeding;
  const std::int64_t first_batch = st.batches_done;
  // Fill-height mode: done once the free surface has reached the target.
  auto target_reached = [&] {
    return feed.by_fill_height() && !st.batches.empty() && st.batches.back().fill_height_m >= feed.fill_height_m;
  };
  try {
    for (std::int64_t b = first_batch; b < feed.batches && !target_reached(); ++b) {
      const auto batch_start = Clock::now();
      const std::uint64_t steps_before = system.step_count();
      const SettleResult settled = feed_batch(system, scene, rng.get(), b, st, observer);
      st.wall_time_s = clock.total_s();
      save_progress(out, out_path, scene_yaml, system, rng.get(), st, observer);
      if (!settled.settled)
        std::cerr << "dem: warning: batch " << b + 1 << " did not meet the settling criterion within "
                  << feed.settle.max_time_s << " s (feeding.settle.max_time); recorded as unsettled\n";
      if (!quiet) {
        const double steps_per_s =
            static_cast<double>(system.step_count() - steps_before) / std::max(seconds_since(batch_start), 1e-9);
        const Remaining remaining =
            estimate_remaining(feed, st.batches.back(), first_batch, st.batches_done, seconds_since(clock.start));
        print_batch_line(st.batches.back(), b + 1, settled, remaining, steps_per_s);
      }
    }
    if (feed.by_fill_height() && !target_reached())
      std::cerr << "dem: warning: the fill height " << feed.fill_height_m << " m was not reached in feeding.max_batches = "
                << feed.batches << " batches (the packing reached "
                << (st.batches.empty() ? 0.0 : st.batches.back().fill_height_m) << " m)\n";
    // A signal that came after the last settling check (while the last batch was recorded and checkpointed, or
    // during the final measurements) stops the run here too, before the run file is renamed into place: it
    // ends "interrupted" with its last checkpoint, as the signal's sender expects, instead of a finished run
    // that the sender (Snakemake, SLURM) counts as incomplete and deletes, its checkpoint gone. The resume
    // redoes only the final measurements, bitwise the same.
    stop_if_signalled();
    {
      const ObservedPhase phase(observer, FeedingPhase::FinalMeasurements);
      write_final_measurements(out, system, scene);
    }
    stop_if_signalled();
  } catch (const SimulationError& e) {
    out.fail(e.what());
    throw;
  } catch (const Interrupted& stop) {
    return report_interrupted(out, out_path, st, stop.signal);
  }
  st.wall_time_s = clock.total_s();
  {
    const ObservedPhase phase(observer, FeedingPhase::RunFileOutput);
    out.finish(system, st.wall_time_s);
  }
  std::filesystem::remove(checkpoint_path(out_path));
  if (!quiet) {
    // How many batches settled, where the warnings of the unsettled ones have scrolled away (a frictionless fill
    // had 2 of 6 batches run to max_time and ended with "finished" alone).
    std::size_t settled = 0;
    for (const BatchRecord& r : st.batches) settled += r.settled != 0 ? 1 : 0;
    std::cerr << "dem: finished " << out_path << ": " << system.particles().size() << " particles, "
              << system.step_count() << " steps, " << format_duration(st.wall_time_s) << "; " << settled << " of "
              << st.batches.size() << " batches settled"
              << (settled < st.batches.size() ? " (the others ran to feeding.settle.max_time)" : "") << "\n";
  }
  return 0;
}

}  // namespace dem
