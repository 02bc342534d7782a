// One whole feeding fill, profiled by phase (project issue 19): runs the scene through the engine's own run
// loop (dem::run_feeding, the code behind `dem run`) with a FeedingObserver that reads the process's CPU
// clock at each phase boundary, and records every settling check. Prints
//   * per phase: CPU seconds, share of the run's CPU time, calls, and whether it is physics or protocol;
//   * per batch: the simulated time to the first check "at rest" (fill_analysis.hpp first_rest) and to the
//     acceptance, the steps and neighbour rebuilds before and after first rest, the checkpoint's CPU time;
//   * what a shorter settling window or minimum time, or a looser floor-force tolerance, would have saved
//     (a replay of the recorded checks);
//   * with --checks FILE.csv, every check (batch, time, energy, floor force, the batch's weight), so that the
//     floor force's approach to the weight can be read (the periodic box: BENCHMARKS.md, issue 19).
// The split of the steps themselves (pair loop, rebuilds, integration, energy and overlap checks) is not
// timed here (they are inside System::advance): bench/fill-profile.sh samples it with perf.
//
//   fill_profile SCENE [--set key=value ...] [--threads N] [--out RUN.h5] [--checks CHECKS.csv]
#include <CLI/CLI.hpp>
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <exception>
#include <optional>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fill_analysis.hpp"
#include "protocol/feeding.hpp"
#include "scene/scene_reader.hpp"
#include "step/system.hpp"

namespace {

using dem::FeedingPhase;
constexpr std::size_t kPhases = static_cast<std::size_t>(FeedingPhase::Count);

struct PhaseInfo {
  const char* name;
  const char* kind;  // physics: the simulated dynamics; protocol: deciding, placing, measuring, storing
};
constexpr std::array<PhaseInfo, kPhases> kPhaseInfo{{
    {"insertion", "protocol"},
    {"steps (System::advance)", "physics"},
    {"settling checks", "protocol"},
    {"batch record", "protocol"},
    {"renumbering (sort)", "protocol"},
    {"checkpoint write", "protocol"},
    {"run-file output", "protocol"},
    {"final measurements", "protocol"},
}};

// The process's CPU time (all threads), in seconds.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class PhaseProfiler final : public dem::FeedingObserver {
 public:
  void phase_begins(FeedingPhase phase) override {
    // Phases do not nest in run_feeding; if one did, its time would be counted twice.
    if (open_) throw std::logic_error(std::string("fill_profile: phase '") + info(phase).name + "' begins inside '" +
                                      info(*open_).name + "'");
    open_ = phase;
    began_s_ = cpu_seconds();
  }
  void phase_ends(FeedingPhase phase) override {
    const double spent = cpu_seconds() - began_s_;
    open_.reset();
    const auto k = static_cast<std::size_t>(phase);
    total_s[k] += spent;
    ++calls[k];
    // A batch's insertion comes before settling_begins opens its row: keep it for that row.
    if (phase == FeedingPhase::Insertion) insertion_s_ = spent;
    else if (!batch_phase_s.empty()) batch_phase_s.back()[k] += spent;
    if (phase == FeedingPhase::Steps) steps_cpu_s.back().push_back(spent);  // the interval before check k
  }
  void settling_begins(std::int64_t /*batch*/, const dem::System& system) override {
    batches.push_back({system.step_count(), system.neighbors().builds(), {}});
    double mass = 0;
    for (const double m : system.particles().mass) mass += m;
    weights_N.push_back(mass * system.settings().gravity_m_s2.norm());
    batch_phase_s.push_back({});
    steps_cpu_s.emplace_back();
    batch_phase_s.back()[static_cast<std::size_t>(FeedingPhase::Insertion)] = insertion_s_;
  }
  void settle_check(const dem::SettleCheck& check) override { batches.back().checks.push_back(check); }

  static const PhaseInfo& info(FeedingPhase p) { return kPhaseInfo[static_cast<std::size_t>(p)]; }

  std::array<double, kPhases> total_s{};
  std::array<std::uint64_t, kPhases> calls{};
  std::vector<fill_profile::BatchChecks> batches;
  std::vector<std::array<double, kPhases>> batch_phase_s;  // per batch; the final measurements in the last
  std::vector<std::vector<double>> steps_cpu_s;             // per batch, per check: the steps' CPU time
  std::vector<double> weights_N;                            // per batch: the weight of all particles then

 private:
  std::optional<FeedingPhase> open_;
  double began_s_ = 0;
  double insertion_s_ = 0;
};

[[noreturn]] void refuse(const std::string& why) {
  std::cerr << "fill_profile: " << why << "\n";
  std::exit(2);
}

double per_1000(std::uint64_t count, std::uint64_t steps) {
  return steps > 0 ? 1000.0 * static_cast<double>(count) / static_cast<double>(steps) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path, out_path = "fill-profile.h5", checks_path;
  std::vector<std::string> overrides;
  int threads = 1;
  CLI::App app{"fill_profile: one fill of a scene with its CPU time per phase and the settling criterion's cost "
               "per batch (bench/BENCHMARKS.md, 'The whole fill, end to end')"};
  app.add_option("scene", scene_path, "the scene (YAML, docs/scene.md); it must have a feeding protocol")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "key=value override of the scene (repeatable)")->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--out", out_path, "the run file to write")->capture_default_str();
  app.add_option("--checks", checks_path, "also write every settling check of every batch to this CSV");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    const dem::Scene scene = dem::load_scene(scene_path, overrides);
    if (!scene.feeding.enabled) refuse(scene_path + ": the scene has no feeding protocol (key feeding); nothing to fill");
    omp_set_num_threads(threads);
    std::filesystem::remove(out_path);
    PhaseProfiler p;
    const double start_s = cpu_seconds();
    const int code = dem::run_feeding(scene, out_path, threads, /*quiet=*/true, dem::ResumeMode::Start, &p);
    const double total_s = cpu_seconds() - start_s;
    if (code != 0) return code;
    const dem::SettleSettings& settle = scene.feeding.settle;
    const double dt = scene.system.dt_s;

    std::printf("# fill_profile %s", scene_path.c_str());
    for (const auto& o : overrides) std::printf(" --set %s", o.c_str());
    std::printf("\n# %lld particles in %zu batches, %d thread(s), dt %.4g s, neighbor.skin %.4g m (%.3g d), "
                "check interval %.4g s\n",
                static_cast<long long>(scene.feeding.total_particles), p.batches.size(), threads, dt, scene.system.skin_m,
                scene.system.skin_m / scene.particle_diameter_m, settle.check_interval_s);
    std::printf("# CPU time of the process (all threads), clock_gettime(CLOCK_PROCESS_CPUTIME_ID)\n");
    std::printf("%-26s %-9s %10s %8s %8s\n", "phase", "kind", "cpu_s", "share", "calls");
    double timed = 0;
    for (std::size_t k = 0; k < kPhases; ++k) {
      timed += p.total_s[k];
      std::printf("%-26s %-9s %10.3f %7.2f%% %8llu\n", kPhaseInfo[k].name, kPhaseInfo[k].kind, p.total_s[k],
                  100.0 * p.total_s[k] / total_s, static_cast<unsigned long long>(p.calls[k]));
    }
    // Building the system, the signal handlers, the loop's own bookkeeping and the timer calls.
    std::printf("%-26s %-9s %10.3f %7.2f%% %8s\n", "untimed (setup, loop)", "-", total_s - timed,
                100.0 * (total_s - timed) / total_s, "-");
    std::printf("%-26s %-9s %10.3f %7.2f%% %8s\n", "total", "-", total_s, 100.0, "-");

    std::printf("\n# per batch: simulated times from the start of settling; 'rest' = first check at rest by the\n"
                "# criterion's thresholds (energy < %.3g m g d and floor force changed <= %.3g since the previous\n"
                "# check); 'accepted' = the criterion held (window %.4g s, min_time %.4g s)\n",
                settle.kinetic_energy_per_mgd, settle.force_tolerance, settle.window_s, settle.min_time_s);
    std::printf("%5s %7s %8s %10s %8s %8s %8s %9s %10s %10s %10s %11s %9s\n", "batch", "checks", "rest_s", "accepted_s",
                "steps", "after_%", "rebuilds", "fall/1k", "settled/1k", "ckpt_cpu_s", "steps_cpu", "cpu_after_%",
                "ckpt/step");
    double all_cpu = 0, all_cpu_after = 0;
    std::uint64_t all_steps = 0, all_after = 0, fall_steps = 0, fall_rebuilds = 0, rest_steps = 0, rest_rebuilds = 0;
    const auto ckpt = static_cast<std::size_t>(FeedingPhase::Checkpoint);
    const auto steps_phase = static_cast<std::size_t>(FeedingPhase::Steps);
    for (std::size_t b = 0; b < p.batches.size(); ++b) {
      const fill_profile::BatchChecks& bc = p.batches[b];
      const dem::SettleCheck& last = bc.checks.back();
      const std::uint64_t steps = last.step - bc.start_step;
      const std::uint64_t rebuilds = last.rebuilds - bc.start_rebuilds;
      const auto rest = fill_profile::first_rest(bc, settle);
      fill_profile::Split s;
      if (rest) s = fill_profile::split_at(bc, *rest);
      else s = {steps, 0, rebuilds, 0};  // never at rest: every step counts as falling
      all_steps += steps;
      all_after += s.steps_after;
      fall_steps += s.steps_before;
      fall_rebuilds += s.rebuilds_before;
      rest_steps += s.steps_after;
      rest_rebuilds += s.rebuilds_after;
      // The steps' CPU time after the check of first rest (the intervals of checks rest+1 ... last).
      const std::vector<double>& cpu = p.steps_cpu_s[b];
      double cpu_after = 0;
      if (rest)
        for (std::size_t k = *rest + 1; k < cpu.size(); ++k) cpu_after += cpu[k];
      const double batch_cpu = p.batch_phase_s[b][steps_phase];
      all_cpu += batch_cpu;
      all_cpu_after += cpu_after;
      // The checkpoint's CPU time in units of one step of this batch (its mean step time).
      const double ckpt_in_steps = p.batch_phase_s[b][ckpt] / (batch_cpu / static_cast<double>(steps));
      std::printf("%5zu %7zu %8.4f %10.4f %8llu %7.1f%% %8llu %9.2f %10.2f %10.4f %10.3f %10.1f%% %9.1f\n", b + 1,
                  bc.checks.size(), rest ? bc.checks[*rest].elapsed_s : -1.0, last.accepted ? last.elapsed_s : -1.0,
                  static_cast<unsigned long long>(steps), 100.0 * static_cast<double>(s.steps_after) / static_cast<double>(steps),
                  static_cast<unsigned long long>(rebuilds), per_1000(s.rebuilds_before, s.steps_before),
                  per_1000(s.rebuilds_after, s.steps_after), p.batch_phase_s[b][ckpt], batch_cpu,
                  100.0 * cpu_after / batch_cpu, ckpt_in_steps);
    }
    std::printf("# the fill: %llu steps, %.1f%% of them (%.1f%% of the steps' CPU time) after first rest; rebuilds "
                "per 1000 steps %.2f falling, %.2f settled\n",
                static_cast<unsigned long long>(all_steps), 100.0 * static_cast<double>(all_after) / static_cast<double>(all_steps),
                100.0 * all_cpu_after / all_cpu, per_1000(fall_rebuilds, fall_steps), per_1000(rest_rebuilds, rest_steps));

    if (!checks_path.empty()) {
      std::ofstream csv(checks_path);
      csv << "batch,elapsed_s,energy_per_mgd,floor_force_N,weight_N,accepted\n";
      csv.precision(17);
      for (std::size_t b = 0; b < p.batches.size(); ++b)
        for (const dem::SettleCheck& c : p.batches[b].checks)
          csv << b + 1 << ',' << c.elapsed_s << ',' << c.energy_per_mgd << ',' << c.floor_force_N << ','
              << p.weights_N[b] << ',' << (c.accepted ? 1 : 0) << '\n';
      if (!csv) {
        std::cerr << "fill_profile: could not write --checks " << checks_path << "\n";
        return 1;
      }
    }

    // The replay with the scene's own settings must find the check at which settle() accepted each batch:
    // otherwise the replay does not follow the criterion and the rows below mean nothing.
    for (std::size_t b = 0; b < p.batches.size(); ++b) {
      const auto& bc = p.batches[b];
      const auto k = fill_profile::replay_acceptance(bc, settle, dt);
      const bool accepted = bc.checks.back().accepted;
      if (accepted ? !(k && *k + 1 == bc.checks.size()) : k.has_value()) {
        std::cerr << "fill_profile: the replay of batch " << b + 1 << " does not reproduce settle()'s verdict\n";
        return 3;
      }
    }
    struct Variant {
      const char* what;
      double window_s, min_time_s, force_tolerance;
    };
    const double tol = settle.force_tolerance;
    const Variant variants[] = {{"as run", settle.window_s, settle.min_time_s, tol},
                                {"window / 2", settle.window_s / 2, settle.min_time_s, tol},
                                {"window / 4", settle.window_s / 4, settle.min_time_s, tol},
                                {"min_time / 2", settle.window_s, settle.min_time_s / 2, tol},
                                {"both / 2", settle.window_s / 2, settle.min_time_s / 2, tol},
                                {"tolerance x 3", settle.window_s, settle.min_time_s, 3 * tol},
                                {"tolerance x 10", settle.window_s, settle.min_time_s, 10 * tol}};
    std::printf("\n# shorter settling (a physics choice: reported, not changed). Replay of the recorded checks:\n"
                "# exact for batch 1; later batches would start from another state, so their rows are estimates\n");
    std::printf("%-14s %10s %10s %10s %12s %9s %12s\n", "variant", "window_s", "min_time_s", "tolerance", "fill_steps",
                "saved_%", "saved_cpu_%");
    for (const Variant& v : variants) {
      dem::SettleSettings s = settle;
      s.window_s = v.window_s;
      s.min_time_s = v.min_time_s;
      s.force_tolerance = v.force_tolerance;
      std::uint64_t steps = 0;
      double cpu = 0;  // the steps' CPU time up to the replayed acceptance
      bool complete = true;
      for (std::size_t b = 0; b < p.batches.size(); ++b) {
        const auto& bc = p.batches[b];
        const auto k = fill_profile::replay_acceptance(bc, s, dt);
        if (!k) complete = false;
        const std::size_t last = k ? *k : bc.checks.size() - 1;
        steps += bc.checks[last].step - bc.start_step;
        for (std::size_t j = 0; j <= last; ++j) cpu += p.steps_cpu_s[b][j];
      }
      std::printf("%-14s %10.4g %10.4g %10.3g %12llu %8.1f%% %11.1f%%%s\n", v.what, v.window_s, v.min_time_s,
                  v.force_tolerance,
                  static_cast<unsigned long long>(steps),
                  100.0 * (1.0 - static_cast<double>(steps) / static_cast<double>(all_steps)), 100.0 * (1.0 - cpu / all_cpu),
                  complete ? "" : "  (some batch not accepted within the run's checks)");
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "fill_profile: " << e.what() << "\n";
    return 1;
  }
}
