// dem: the command-line front end of the engine.
//   dem check SCENE [--set key=value ...]             validate a scene and print its derived scales
//   dem run SCENE --out RUN.h5 [--set ...] [--threads N] [--quiet] [--resume]
// Exit codes: 0 success, 1 bad input (scene, options, files), 2 the simulation failed (blow-up, particle lost).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>

#include <CLI/CLI.hpp>

#include "protocol.hpp"
#include "run_file.hpp"
#include "scales.hpp"
#include "scene.hpp"
#include "version.hpp"

namespace {

int check_command(const std::string& scene_path, const std::vector<std::string>& overrides, bool quiet) {
  const dem::Scene scene = dem::load_scene(scene_path, overrides);
  const dem::DerivedScales scales = dem::derived_scales(scene);
  const dem::System system = dem::make_system(scene);
  if (!quiet) {
    std::cout << scene_path << ": valid scene\n"
              << "contact law and boundaries   " << system.force_model_name() << "\n"
              << dem::describe_scales(scene, scales);
    if (scene.feeding.enabled)
      std::cout << "feeding                      " << scene.feeding.total_particles << " particles in "
                << scene.feeding.batches << " batches\n";
  }
  if (scales.dt_over_rayleigh > 0.3)
    std::cerr << "warning: time.step is " << scales.dt_over_rayleigh
              << " Rayleigh times; above 0.3 T_R contacts are poorly resolved\n";
  return 0;
}

// Steps at which the scene asks for particle snapshots.
std::set<std::uint64_t> sample_steps(const dem::Scene& scene, std::uint64_t total_steps) {
  std::set<std::uint64_t> steps;
  const double dt = scene.system.dt_s;
  for (double t : scene.output.sample_times_s) {
    const auto s = static_cast<std::uint64_t>(std::llround(t / dt));
    if (s <= total_steps) steps.insert(s);
  }
  if (scene.output.sample_interval_s > 0) {
    const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(scene.output.sample_interval_s / dt)));
    for (std::uint64_t s = 0; s <= total_steps; s += every) steps.insert(s);
  }
  return steps;
}

int plain_run(const dem::Scene& scene, dem::RunFile& out, int threads, bool quiet) {
  (void)threads;
  const auto start = std::chrono::steady_clock::now();
  dem::System system = dem::make_system(scene);
  system.prepare();
  const auto total = static_cast<std::uint64_t>(std::llround(scene.duration_s / scene.system.dt_s));
  const std::set<std::uint64_t> samples = sample_steps(scene, total);
  auto next = samples.begin();
  for (std::uint64_t s = 0;; ++s) {
    if (next != samples.end() && *next == s) {
      out.write_sample(system);
      ++next;
    }
    if (s == total) break;
    system.step();
  }
  out.write_final_state(system);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.finish(system, wall);
  if (!quiet)
    std::cerr << "dem: " << total << " steps, " << system.particles().size() << " particles, " << wall << " s\n";
  return 0;
}

int run_command(const std::string& scene_path, const std::vector<std::string>& overrides, const std::string& out_path,
                int threads, bool quiet, bool resume) {
  const dem::Scene scene = dem::load_scene(scene_path, overrides);
  if (threads > 0) omp_set_num_threads(threads);
  const int used_threads = omp_get_max_threads();
  if (scene.feeding.enabled) return dem::run_feeding(scene, out_path, used_threads, quiet, resume);
  if (resume) std::cerr << "dem: --resume ignored: the scene has no feeding protocol (nothing to resume)\n";
  dem::RunFile out(out_path, scene, used_threads);
  try {
    return plain_run(scene, out, used_threads, quiet);
  } catch (const dem::SimulationError& e) {
    out.fail(e.what());
    throw;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dem: discrete element simulation of granular packings (Janssen silo study)"};
  app.set_version_flag("--version", std::string(dem::kProgramVersion));
  app.require_subcommand(1);

  std::string scene_path, out_path;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false, resume = false;

  CLI::App* check = app.add_subcommand("check", "validate a scene and print its derived scales");
  check->add_option("scene", scene_path, "scene file (YAML)")->required();
  check->add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  check->add_flag("--quiet,-q", quiet, "print only warnings and errors");

  CLI::App* run = app.add_subcommand("run", "run a scene and write its HDF5 run file");
  run->add_option("scene", scene_path, "scene file (YAML)")->required();
  run->add_option("--out,-o", out_path, "run file to write (HDF5)")->required();
  run->add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  run->add_option("--threads,-t", threads, "OpenMP threads (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet,-q", quiet, "no progress on stderr");
  run->add_flag("--resume", resume, "continue a killed feeding run from its last finished batch");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    if (*check) return check_command(scene_path, overrides, quiet);
    if (*run) return run_command(scene_path, overrides, out_path, threads, quiet, resume);
  } catch (const dem::SceneError& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  } catch (const h5::Error& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  } catch (const dem::SimulationError& e) {
    std::cerr << "dem: simulation failed: " << e.what() << "\n";
    return 2;
  }
  return 1;
}
