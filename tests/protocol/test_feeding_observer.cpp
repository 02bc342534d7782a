// The feeding run's observer (protocol/feeding_observer.hpp) and what bench/fill_profile computes from it
// (bench/fill_analysis.hpp), in process:
//   * a run with an observer writes the same datasets, bit for bit, as one without; its phases never nest,
//     and the observed settling checks account for every step of the run;
//   * a replay of the recorded checks with the run's own settings accepts each batch at the check where
//     settle() did, a shorter window accepts no later, and settings stricter than the run's do not accept
//     within the recorded checks;
//   * first_rest finds the first check below both thresholds, and none where either is never met;
//   * a SIGTERM or SIGINT at several moments of the run (during a batch's checkpoint, after the last settling
//     check, during the final measurements) stops it before it is finished, and the resume is bitwise.
#include <gtest/gtest.h>

#include <H5Fpublic.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>  // getpid

#include "fill_analysis.hpp"
#include "protocol/feeding.hpp"
#include "protocol_support.hpp"

namespace {

namespace fs = std::filesystem;

// Records every phase and check; throws if a phase begins inside another (it would be timed twice).
class RecordingObserver final : public dem::FeedingObserver {
 public:
  void phase_begins(dem::FeedingPhase p) override {
    if (open_) throw std::logic_error("a phase begins inside another");
    open_ = p;
  }
  void phase_ends(dem::FeedingPhase p) override {
    if (open_ != p) throw std::logic_error("a phase ends that did not begin");
    open_.reset();
    ++calls[p];
  }
  void settling_begins(std::int64_t /*batch*/, const dem::System& system) override {
    batches.push_back({system.step_count(), system.neighbors().builds(), {}});
    // The batch just inserted (insert_batch appends it): its spheres' horizontal positions as drawn.
    const dem::Particles& p = system.particles();
    std::vector<std::pair<double, double>> xy;
    for (std::size_t i = particles_before_; i < p.size(); ++i) xy.emplace_back(p.position[i].x(), p.position[i].y());
    inserted_xy.push_back(std::move(xy));
    particles_before_ = p.size();
  }
  void settle_check(const dem::SettleCheck& c) override { batches.back().checks.push_back(c); }
  bool phase_open() const { return open_.has_value(); }

  std::map<dem::FeedingPhase, int> calls;
  std::vector<fill_profile::BatchChecks> batches;
  std::vector<std::vector<std::pair<double, double>>> inserted_xy;  // per batch, at its insertion

 private:
  std::optional<dem::FeedingPhase> open_;
  std::size_t particles_before_ = 0;
};

// Every dataset of a run file, by path, as raw bytes (attributes such as wall_time_s are left out).
std::map<std::string, protocol_test::RawDataset> all_datasets(const std::string& path) {
  std::map<std::string, protocol_test::RawDataset> out;
  const h5::File f(path, h5::Mode::Read);
  protocol_test::collect_datasets(f.root().id(), "", out);
  return out;
}

// A small silo (D = 8 d) fed 120 spheres in 2 batches, with the base criterion (they settle within it:
// max_time 2 s is not reached) and the paper's other settings.
dem::Scene small_fill() {
  return dem::load_scene(protocol_test::kCylinderScene,
                         {"container.diameter=0.016", "feeding.particles=120", "feeding.batches=2"});
}

struct ObservedRun {
  RecordingObserver observer;
  dem::Scene scene;
};

const ObservedRun& observed_run() {
  static const ObservedRun* run = [] {
    auto* r = new ObservedRun{{}, small_fill()};
    // One folder per test process: CTest runs each test of this file as its own process, in parallel, and
    // every one of them makes these two runs.
    const fs::path dir = fs::current_path() / ("observer_runs_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string plain = (dir / "plain.h5").string(), observed = (dir / "observed.h5").string();
    fs::remove(plain);
    fs::remove(observed);
    if (dem::run_feeding(r->scene, plain, 1, true, dem::ResumeMode::Start) != 0) throw std::runtime_error("plain run failed");
    if (dem::run_feeding(r->scene, observed, 1, true, dem::ResumeMode::Start, &r->observer) != 0)
      throw std::runtime_error("observed run failed");
    const auto a = all_datasets(plain), b = all_datasets(observed);
    if (a.empty()) throw std::runtime_error("no datasets in " + plain);
    for (const auto& [name, ra] : a) {
      const auto it = b.find(name);
      if (it == b.end() || it->second.bytes != ra.bytes || it->second.dims != ra.dims)
        throw std::runtime_error("the observed run differs in " + name);
    }
    if (a.size() != b.size()) throw std::runtime_error("the observed run has other datasets");
    fs::remove_all(dir);
    return r;
  }();
  return *run;
}

// One generator for the whole run, seeded once with the scene's seed (run_feeding, protocol/feeding.cpp): each
// batch draws the numbers after the previous batch's, so batches are independent draws. A generator seeded
// again at every batch would give every batch of the same size the same horizontal positions (the draws of
// rho, theta and the radius repeat; only the heights move with the pile), a column of copies. Independent
// continuous draws coincide with probability 0: no sphere of the second batch has the (x, y) of one of the
// first, to the last bit.
TEST(FeedingObserver, EachBatchDrawsNewPositionsFromTheOneGenerator) {
  const ObservedRun& r = observed_run();
  ASSERT_EQ(r.observer.inserted_xy.size(), 2u);
  const auto& first = r.observer.inserted_xy[0];
  const auto& second = r.observer.inserted_xy[1];
  ASSERT_EQ(first.size(), 60u);
  ASSERT_EQ(second.size(), 60u);
  for (const auto& q : second)
    EXPECT_EQ(std::count(first.begin(), first.end(), q), 0) << "batch 2 repeats batch 1's draw at (" << q.first
                                                            << ", " << q.second << ")";
}

TEST(FeedingObserver, ChangesNoDatasetAndSeesEveryPhaseOnceNotNested) {
  const ObservedRun& r = observed_run();  // throws (fails) if a dataset differs or a phase nests
  EXPECT_FALSE(r.observer.phase_open());
  const auto& calls = r.observer.calls;
  ASSERT_EQ(r.observer.batches.size(), 2u);
  EXPECT_EQ(calls.at(dem::FeedingPhase::Insertion), 2);
  EXPECT_EQ(calls.at(dem::FeedingPhase::Checkpoint), 2);
  EXPECT_EQ(calls.at(dem::FeedingPhase::BatchRecord), 2);
  EXPECT_EQ(calls.at(dem::FeedingPhase::FinalMeasurements), 1);
  std::size_t checks = 0;
  for (const auto& b : r.observer.batches) checks += b.checks.size();
  EXPECT_EQ(calls.at(dem::FeedingPhase::Steps), static_cast<int>(checks));
  EXPECT_EQ(calls.at(dem::FeedingPhase::SettleChecks), static_cast<int>(checks));
}

// Raises `signal` in this process when `phase` begins for the `nth` time (from 1): a SIGTERM or SIGINT that
// arrives at that moment of the run. run_feeding's handler only records it; the run decides where it stops.
class SignalAtPhase final : public dem::FeedingObserver {
 public:
  SignalAtPhase(dem::FeedingPhase phase, int nth, int signal) : phase_(phase), nth_(nth), signal_(signal) {}
  void phase_begins(dem::FeedingPhase p) override {
    if (p == phase_ && ++seen_ == nth_) std::raise(signal_);
  }

 private:
  dem::FeedingPhase phase_;
  int nth_, signal_, seen_ = 0;
};

// A signal stops a feeding run with 128 + signal, nothing at the run's own path, the unfinished file marked
// "interrupted" and the last checkpoint kept; --resume then gives the uninterrupted run's datasets, bit for
// bit. Also for a signal after the last settling check (while the last batch is checkpointed, or during the
// final measurements): the run used to finish then and exit 0, so that its sender (Snakemake on Ctrl-C, SLURM
// cancelling a job) counted the output incomplete and deleted it, its checkpoint already gone.
TEST(StopSignals, ASignalStopsTheRunBeforeItIsFinishedAndTheResumeIsBitwise) {
  const dem::Scene scene = small_fill();  // 2 batches
  const fs::path dir = fs::current_path() / ("signal_runs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string plain = (dir / "plain.h5").string(), run = (dir / "stopped.h5").string();
  ASSERT_EQ(dem::run_feeding(scene, plain, 1, true, dem::ResumeMode::Start), 0);
  const auto reference = all_datasets(plain);
  ASSERT_FALSE(reference.empty());
  struct Case {
    const char* when;
    dem::FeedingPhase phase;
    int nth, signal;
    std::int64_t batches_kept;  // in the checkpoint the resume continues from
  };
  for (const Case& c : {Case{"the first batch's checkpoint", dem::FeedingPhase::Checkpoint, 1, SIGTERM, 1},
                        Case{"the last batch's checkpoint", dem::FeedingPhase::Checkpoint, 2, SIGTERM, 2},
                        Case{"the final measurements", dem::FeedingPhase::FinalMeasurements, 1, SIGINT, 2}}) {
    SCOPED_TRACE(std::string("signal during ") + c.when);
    for (const std::string& f : {run, run + ".part", run + ".ckpt"}) fs::remove(f);
    SignalAtPhase signal(c.phase, c.nth, c.signal);
    EXPECT_EQ(dem::run_feeding(scene, run, 1, true, dem::ResumeMode::Start, &signal), 128 + c.signal);
    EXPECT_FALSE(fs::exists(run)) << "an interrupted run left a file at its final path";
    EXPECT_EQ(protocol_test::status_of(run + ".part"), "interrupted");
    ASSERT_TRUE(fs::exists(run + ".ckpt")) << "the checkpoint was not kept";
    {
      const h5::File ck(run + ".ckpt", h5::Mode::Read);
      EXPECT_EQ(ck.root().attribute_int("batches_done"), c.batches_kept);
    }
    ASSERT_EQ(dem::run_feeding(scene, run, 1, true, dem::ResumeMode::Resume), 0);
    EXPECT_EQ(protocol_test::status_of(run), "finished");
    EXPECT_FALSE(fs::exists(run + ".ckpt"));
    const auto resumed = all_datasets(run);
    EXPECT_EQ(resumed.size(), reference.size());
    for (const auto& [name, ra] : reference) {
      const auto it = resumed.find(name);
      EXPECT_TRUE(it != resumed.end() && it->second.bytes == ra.bytes && it->second.dims == ra.dims)
          << name << " differs from the uninterrupted run";
    }
  }
  fs::remove_all(dir);
}

TEST(FeedingObserver, TheChecksAccountForEveryStep) {
  const ObservedRun& r = observed_run();
  const auto per_check = static_cast<std::uint64_t>(
      std::llround(r.scene.feeding.settle.check_interval_s / r.scene.system.dt_s));
  std::uint64_t step = 0;
  for (const auto& b : r.observer.batches) {
    EXPECT_EQ(b.start_step, step);  // nothing steps between batches
    for (const auto& c : b.checks) EXPECT_EQ(c.step, (step += per_check));
    EXPECT_TRUE(b.checks.back().accepted);
    for (std::size_t k = 0; k + 1 < b.checks.size(); ++k) EXPECT_FALSE(b.checks[k].accepted);
  }
}

TEST(FillAnalysis, TheReplayAcceptsWhereSettleDidAndAShorterWindowNoLater) {
  const ObservedRun& r = observed_run();
  const dem::SettleSettings& s = r.scene.feeding.settle;
  const double dt = r.scene.system.dt_s;
  for (const auto& b : r.observer.batches) {
    const auto same = fill_profile::replay_acceptance(b, s, dt);
    ASSERT_TRUE(same.has_value());
    EXPECT_EQ(*same + 1, b.checks.size());
    dem::SettleSettings shorter = s;
    shorter.window_s = s.window_s / 4;
    const auto earlier = fill_profile::replay_acceptance(b, shorter, dt);
    ASSERT_TRUE(earlier.has_value());
    EXPECT_LE(*earlier, *same);
    // Stricter than the run (a kinetic energy no recorded check is below): no acceptance in the record.
    dem::SettleSettings stricter = s;
    stricter.kinetic_energy_per_mgd = 1e-30;
    EXPECT_FALSE(fill_profile::replay_acceptance(b, stricter, dt).has_value());
    // First rest comes no later than the acceptance: the acceptance meets both thresholds over a longer span.
    const auto rest = fill_profile::first_rest(b, s);
    ASSERT_TRUE(rest.has_value());
    EXPECT_LE(*rest, *same);
  }
}

fill_profile::BatchChecks synthetic(const std::vector<double>& energy, const std::vector<double>& force) {
  fill_profile::BatchChecks b;
  for (std::size_t k = 0; k < energy.size(); ++k)
    b.checks.push_back({0.002 * static_cast<double>(k + 1), 0.002 * static_cast<double>(k + 1), energy[k], force[k],
                        118 * (k + 1), k, false});
  return b;
}

TEST(FillAnalysis, FirstRestNeedsBothThresholdsAtOneCheck) {
  dem::SettleSettings s;
  s.kinetic_energy_per_mgd = 1e-4;
  s.force_tolerance = 1e-3;
  // Check 2: energy below, force still changing by 5 %; check 3: force steady (1e-4), energy above;
  // check 4: both.
  const auto b = synthetic({1.0, 1e-3, 5e-5, 2e-4, 5e-5}, {0.0, 10.0, 10.5, 10.501, 10.5015});
  const auto rest = fill_profile::first_rest(b, s);
  ASSERT_TRUE(rest.has_value());
  EXPECT_EQ(*rest, 4u);
  const fill_profile::Split split = fill_profile::split_at(b, *rest);
  EXPECT_EQ(split.steps_before, 5u * 118u);
  EXPECT_EQ(split.steps_after, 0u);
  // Never both: the energy stays above, or the force keeps changing by more than the tolerance.
  EXPECT_FALSE(fill_profile::first_rest(synthetic({1.0, 1e-3, 2e-4, 2e-4}, {0, 10, 10, 10}), s).has_value());
  EXPECT_FALSE(fill_profile::first_rest(synthetic({1.0, 5e-5, 5e-5, 5e-5}, {0, 10, 10.1, 10.2}), s).has_value());
}

}  // namespace
