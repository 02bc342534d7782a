// dem: the command-line front end of the engine.
//   dem check SCENE [--set key=value ...] [--json]    validate a scene and print its derived scales
//   dem run SCENE --out RUN.h5 [--set ...] [--threads N] [--quiet] [--resume [--restart-if-changed]] [--no-xdmf]
//   dem profile RUN.h5 [--slab-height H] [--out PROFILE.h5]  recompute the final packing's slab profile
//   dem xdmf RUN.h5                                       (re)write RUN.xdmf for ParaView (dem run writes it too)
// Exit codes: 0 success, 1 bad input (scene, options, files), 2 the simulation failed (blow-up, particle lost).
#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "io/run_file.hpp"
#include "io/xdmf.hpp"
#include "law/scales.hpp"
#include "observe/measure.hpp"
#include "protocol/feeding.hpp"
#include "scene/scene.hpp"
#include "step/contact_batch.hpp"
#include "step/parallel.hpp"
#include "version.hpp"

namespace {

// Checks of numeric options whose messages say what is expected ("--slab-height: got -1, expected a number > 0
// (m)"); CLI11's PositiveNumber and NonNegativeNumber print their range with DBL_MAX written out in full.
CLI::Validator positive_number(const std::string& unit) {
  const std::string expected = "a number > 0 (" + unit + ")";
  return CLI::Validator(
      [expected](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || !(v > 0))
          return "got " + text + ", expected " + expected;
        return "";
      },
      "> 0 " + unit);
}
// --threads: 0 (all cores) up to max(64, 16 x the processors OpenMP sees). More only queues threads on the cores:
// --threads 10000 ran a two-sphere collision for minutes instead of a second on two cores, and under a memory
// limit libgomp stopped it with "Thread creation failed" after the run file was begun.
int max_threads() { return std::max(64, 16 * omp_get_num_procs()); }
std::string thread_count_expected() {
  return "a whole number from 0 to " + std::to_string(max_threads()) + " (OpenMP threads; 0: all cores; at most " +
         "max(64, 16 x the " + std::to_string(omp_get_num_procs()) + " processors here))";
}
CLI::Validator thread_count() {
  const std::string expected = thread_count_expected();
  return CLI::Validator(
      [expected](std::string& text) -> std::string {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < 0 || v > max_threads())
          return "got " + text + ", expected " + expected;
        return "";
      },
      "0-" + std::to_string(max_threads()));
}

int check_command(const std::string& scene_path, const std::vector<std::string>& overrides, bool quiet,
                  bool json) {
  const dem::Scene scene = dem::load_scene(scene_path, overrides);
  const dem::DerivedScales scales = dem::derived_scales(scene);
  const dem::System system = dem::make_system(scene);
  if (json) {  // machine-readable: the derived scales only (the pipeline reads the Rayleigh time from here)
    std::cout << dem::scales_json(scene, scales, system.force_model_name(),
                                  dem::force_kernel_name(system.force_kernel()))
              << "\n";
  } else if (!quiet) {
    std::cout << scene_path << ": valid scene\n"
              << "contact law and boundaries   " << system.force_model_name() << "\n"
              << "force kernel                 " << dem::force_kernel_name(system.force_kernel())
              << (system.force_kernel() == dem::ForceKernel::Compiled
                      ? " (this combination of laws is compiled in)\n"
                      : " (this combination is not on the compiled whitelist: correct, slower)\n");
    // The kernel follows the model names only (docs/scene.md, under container): without sliding
    // friction the named tangential law still picks it, though it gives no force (tests/test_law_state.cpp,
    // LawRegistry.WithoutSlidingFrictionTheTangentialModelPicksTheKernelButNoBit).
    if (scene.system.particle_material.sliding_friction == 0 && scene.system.wall_material.sliding_friction == 0)
      std::cout << "tangential force             none (sliding_friction 0 on particles and walls): the named law "
                << scene.system.contact.tangential << " gives no force and changes no result; it only picks the kernel\n";
    std::cout << "SIMD level                   " << dem::simd_level_name(dem::simd_level()) << " (this CPU: up to "
              << dem::simd_level_name(dem::best_simd_level()) << "; DEM_SIMD lowers it)\n"
              << dem::describe_scales(scene, scales);
    // The container in particle diameters too: a silo of a few d (or fewer) runs, and is valid DEM, but a user
    // who mistyped a diameter should see the ratio before the run, not after it.
    const dem::Container& box = scene.system.container;
    const double d = scene.particle_diameter_m;
    std::cout << "container                    ";
    if (box.cylinder())
      std::cout << "cylinder of diameter " << 2 * box.cylinder_radius_m << " m = " << 2 * box.cylinder_radius_m / d
                << " d";
    else if (box.periodic())
      std::cout << "periodic box " << box.period_m.x() << " m x " << box.period_m.y() << " m = " << box.period_m.x() / d
                << " d x " << box.period_m.y() / d << " d";
    else
      std::cout << "no side walls";
    std::cout << (box.floor ? ", flat floor" : ", no floor") << " (d = " << d << " m, particles.diameter)\n";
    // How much is fed (docs/scene.md, feeding): a count in batches, or batches of a size up to a height.
    const dem::FeedingSettings& f = scene.feeding;
    if (f.enabled && f.by_fill_height())
      std::cout << "feeding                      batches of " << f.batch_size
                << " particles until the free surface reaches " << f.fill_height_m << " m (at most " << f.batches
                << (f.batches == 1 ? " batch)\n" : " batches)\n");
    else if (f.enabled)
      std::cout << "feeding                      " << f.total_particles << " particles in " << f.batches
                << (f.batches == 1 ? " batch" : " batches")
                << (f.batch_size > 0 && f.batches == 1
                        ? " (feeding.batch_size = " + std::to_string(f.batch_size) + " holds them all)"
                    : f.batch_size > 0 ? " of " + std::to_string(f.batch_size) + " (the last " +
                                           std::to_string(f.batch_particles(f.batches - 1)) + ")"
                                     : std::string())
                << "\n";
  }
  for (const std::string& w : dem::scene_warnings(scene)) std::cerr << "dem: warning: " << w << "\n";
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
  for (std::uint64_t s = 0;;) {
    if (next != samples.end() && *next == s) {
      out.write_sample(system);
      ++next;
    }
    if (s == total) break;
    // Straight on to the next sample (or the end): System::advance fuses the steps in between.
    const std::uint64_t until = next != samples.end() ? std::min(*next, total) : total;
    system.advance(until - s);
    s = until;
  }
  const dem::Snapshot snapshot = dem::take_snapshot(system);
  out.write_final_state(system.particles(), snapshot, dem::particle_stress(snapshot));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.finish(system, wall);
  if (!quiet)
    std::cerr << "dem: " << total << " steps, " << system.particles().size() << " particles, " << wall << " s\n";
  return 0;
}

int run_command(const std::string& scene_path, const std::vector<std::string>& overrides, const std::string& out_path,
                int threads, bool quiet, dem::ResumeMode resume, bool write_xdmf) {
  dem::check_run_destination(scene_path, out_path);  // before any work: --out must not be a directory or the scene
  const dem::Scene scene = dem::load_scene(scene_path, overrides);
  for (const std::string& w : dem::scene_warnings(scene)) std::cerr << "dem: warning: " << w << "\n";
  if (threads > 0) omp_set_num_threads(threads);
  const int used_threads = omp_get_max_threads();
  int code = 0;
  if (scene.feeding.enabled) {
    code = dem::run_feeding(scene, out_path, used_threads, quiet, resume);
  } else {
    if (resume != dem::ResumeMode::Start)
      std::cerr << "dem: --resume ignored: the scene has no feeding protocol (nothing to resume)\n";
    dem::RunFile out(out_path, scene, used_threads);
    try {
      code = plain_run(scene, out, used_threads, quiet);
    } catch (const dem::SimulationError& e) {
      out.fail(e.what());
      throw;
    }
  }
  if (code == 0 && write_xdmf) {
    // The run is finished and in place (its checkpoint removed): a failure to write the ParaView description
    // beside it must not fail the run, or Make and Snakemake would delete the finished RUN.h5 as the output of
    // a failed job and the run would start again from the beginning. `dem xdmf RUN.h5` writes it later.
    try {
      const std::string xdmf = dem::write_xdmf(out_path);
      if (!quiet) std::cerr << "dem: ParaView description " << xdmf << "\n";
    } catch (const h5::Error& e) {
      std::cerr << "dem: warning: the run " << out_path << " is finished, but its ParaView description was not "
                << "written: " << e.what() << "; write it with dem xdmf " << out_path << "\n";
    }
  }
  return code;
}

// Recomputes /profile and /statistics of a finished run from its /particles and /contacts.
int profile_command(const std::string& run_path, double slab_height_m, const std::string& out_path, bool quiet) {
  dem::check_profile_destination(run_path, out_path);  // before any work: --out must not name the run itself
  const dem::FinishedRun run = dem::read_finished_run(run_path);
  const dem::Container& box = run.scene.system.container;
  if (!(box.cross_section_m2() > 0)) {
    std::cerr << "dem: error: " << run_path << ": the container has no side wall (container.side: none), so its "
              << "cross-section is " << box.cross_section_m2() << " m^2: slab stresses and packing fractions are "
              << "per unit cross-section and cannot be computed; dem profile needs a cylinder or a periodic box\n";
    return 1;
  }
  // The slabs are cut upward from the floor plane z = 0 (docs/physics.md §6): a sphere whose centre lies below
  // it is in no slab. A box periodic in z holds its particles in [-Lz/2, Lz/2), so half of them were left out
  // of every slab and its branches through z = +-Lz/2 cut, and the profile was printed with exit 0; so was one
  // of a floor-less run whose particles fell below z = 0.
  if (box.period_m.z() > 0) {
    std::cerr << "dem: error: " << run_path << ": the container is periodic in z (container.period_z = "
              << box.period_m.z() << " m), so it has no floor and its particles lie in [" << -0.5 * box.period_m.z()
              << ", " << 0.5 * box.period_m.z() << ") m: the slabs are cut upward from the floor plane z = 0, and "
              << "dem profile needs a packing on a floor (container.period_z: 0)\n";
    return 1;
  }
  {
    std::size_t below = 0, lowest = 0;
    const std::vector<dem::Vec3>& x = run.snapshot.position;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].z() < 0) {
        if (below == 0 || x[i].z() < x[lowest].z()) lowest = i;
        ++below;
      }
    if (below > 0) {
      std::cerr << "dem: error: " << run_path << ": " << below << " of the " << x.size()
                << " particles lie below z = 0 (the lowest, particle " << lowest << ", at z = " << x[lowest].z()
                << " m; container.floor is " << (box.floor ? "true" : "false")
                << "): the slabs are cut upward from the floor plane z = 0, so they would be in no slab; dem "
                << "profile needs a packing above z = 0\n";
      return 1;
    }
  }
  const bool slab_height_given = slab_height_m > 0;
  if (!slab_height_given) slab_height_m = run.scene.measure.slab_height_m;
  const double thinnest = dem::kMinSlabHeightOverDiameter * run.scene.particle_diameter_m;
  if (slab_height_m < thinnest) {
    std::cerr << "dem: error: --slab-height: got " << slab_height_m << " m, expected a height >= the particle "
              << "diameter / 100 = " << thinnest << " m (the run's particles.diameter is "
              << run.scene.particle_diameter_m << " m; the paper's slabs are 3 d)\n";
    return 1;
  }
  const dem::PackingMeasurements measured =
      dem::packing_measurements(run.snapshot, slab_height_m, run.scene.particle_diameter_m);
  dem::write_profile_file(run_path, out_path, measured);
  // A slab taller than the packing: the profile's one slab reaches above the free surface, and its packing
  // fraction and stresses are averages over the empty space there too (--slab-height 1 on a fill of 5.6 cm printed
  // one slab at depth -0.44 m with phi = 0.03, exit 0 and no word).
  const std::string taller = dem::slab_taller_than_packing_warning(
      slab_height_given ? "--slab-height" : "measure.slab_height", slab_height_m, measured.surface.height_m,
      run.scene.particle_diameter_m);
  if (!taller.empty()) std::cerr << "dem: warning: " << taller << "\n";
  if (!quiet) {
    const dem::Surface& surface = measured.surface;
    const dem::SlabProfile& prof = measured.branch;
    std::printf("# %s: %zu slabs of %.4g m, free surface at %.4g m, bulk packing fraction %.4f\n", run_path.c_str(),
                prof.depth_m.size(), slab_height_m, surface.height_m, surface.bulk_packing_fraction);
    std::printf("# branch assignment (/profile/branch; /profile/centre is in the file too)\n");
    std::printf("# %10s %10s %12s %12s %8s %8s %8s\n", "z_centre_m", "depth_m", "sigma_zz_Pa", "sigma_h_Pa", "phi",
                "k_mean", "k_wall");
    for (std::size_t k = 0; k < prof.depth_m.size(); ++k)
      std::printf("  %10.4g %10.4g %12.5g %12.5g %8.4f %8.4f %8.4f\n", prof.z_centre_m[k], prof.depth_m[k],
                  prof.sigma_zz[k], prof.sigma_h[k], prof.packing_fraction[k], prof.k_mean[k], prof.k_wall[k]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dem: discrete element simulation of granular packings (Janssen silo study)"};
  app.set_version_flag("--version", std::string(dem::kProgramVersion));
  app.require_subcommand(1);

  std::string scene_path, out_path;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false, resume = false, restart_if_changed = false, json = false, no_xdmf = false;

  CLI::App* check = app.add_subcommand("check", "validate a scene and print its derived scales");
  check->add_option("scene", scene_path, "scene file (YAML)")->required();
  check->add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  check->add_flag("--quiet,-q", quiet, "print only warnings and errors");
  check->add_flag("--json", json, "print the derived scales as one JSON object (SI units) on stdout");

  CLI::App* run = app.add_subcommand("run", "run a scene and write its HDF5 run file");
  run->add_option("scene", scene_path, "scene file (YAML)")->required();
  run->add_option("--out,-o", out_path, "run file to write (HDF5)")->required();
  run->add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  run->add_option("--threads,-t", threads, "OpenMP threads; 0, the default: OMP_NUM_THREADS if set, else all cores; results do not depend on it")
      ->check(thread_count());
  run->add_flag("--quiet,-q", quiet, "no progress on stderr");
  run->add_flag("--no-xdmf", no_xdmf,
                "do not write RUN.xdmf, the ParaView description, beside the finished run (dem xdmf RUN.h5 "
                "writes it later); a run that replaces RUN.h5 removes the older RUN.xdmf either way");
  CLI::Option* resume_flag =
      run->add_flag("--resume", resume, "continue a killed feeding run from its last finished batch");
  run->add_flag("--restart-if-changed", restart_if_changed,
                "with --resume: a checkpoint or finished run made with another scene is removed and the run starts "
                "from the beginning (without it, such a resume is refused)")
      ->needs(resume_flag);

  std::string run_path;
  double slab_height_m = 0;
  CLI::App* profile = app.add_subcommand("profile", "recompute the slab profile of a finished run");
  profile->add_option("run", run_path, "run file (HDF5) written by dem run")->required()->check(CLI::ExistingFile);
  profile->add_option("--slab-height", slab_height_m, "slab height in m (default: the scene's measure.slab_height)")
      ->check(positive_number("m"));
  profile->add_option("--out,-o", out_path,
                      "write the profile to this new file (kind \"profile\") instead of updating the run file; it "
                      "may not name the run file itself");
  profile->add_flag("--quiet,-q", quiet, "do not print the profile table");

  CLI::App* xdmf = app.add_subcommand("xdmf", "write RUN.xdmf beside a run file, for ParaView");
  xdmf->add_option("run", run_path, "run file (HDF5) written by dem run")->required()->check(CLI::ExistingFile);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    // The contact kernel's instruction set (DEM_SIMD may lower it) and the threading policy's sizes
    // (DEM_MIN_PARALLEL_PARTICLES, DEM_SWEEP_BLOCK_PARTICLES, step/parallel.hpp): a bad value stops here,
    // before any work.
    (void)dem::simd_level();
    (void)dem::min_parallel_particles();
    (void)dem::sweep_block_particles();
    // --threads 0 takes OMP_NUM_THREADS when it is set: the same bound as an explicit --threads applies (it was
    // not checked, so OMP_NUM_THREADS=10000 queued ten thousand threads on the cores, as --threads 10000 did).
    if (*run && threads == 0 && omp_get_max_threads() > max_threads()) {
      const char* env = std::getenv("OMP_NUM_THREADS");
      throw std::invalid_argument("--threads 0 takes its count from OMP_NUM_THREADS = '" +
                                  std::string(env != nullptr ? env : "") + "': got " +
                                  std::to_string(omp_get_max_threads()) + " threads, expected " +
                                  thread_count_expected() + "; set OMP_NUM_THREADS lower or give --threads");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  }
  try {
    if (*check) return check_command(scene_path, overrides, quiet, json);
    if (*run) {
      const dem::ResumeMode mode = !resume ? dem::ResumeMode::Start
                                   : restart_if_changed ? dem::ResumeMode::ResumeOrRestart
                                                        : dem::ResumeMode::Resume;
      return run_command(scene_path, overrides, out_path, threads, quiet, mode, !no_xdmf);
    }
    if (*profile) return profile_command(run_path, slab_height_m, out_path, quiet);
    if (*xdmf) {
      std::cout << dem::write_xdmf(run_path) << "\n";
      return 0;
    }
  } catch (const dem::SceneError& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  } catch (const h5::Error& e) {
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  } catch (const dem::SimulationError& e) {
    std::cerr << "dem: simulation failed: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A file operation beside the HDF5 writes (removing an older run, renaming a finished file into place)
    // failed: bad input or a full or unwritable directory, reported like an HDF5 write error, not a crash.
    std::cerr << "dem: error: " << e.what() << "\n";
    return 1;
  } catch (const YAML::Exception& e) {
    // The scene reader turns what it meets into SceneErrors; a YAML error escaping it is still bad input
    // (a scene the reader does not expect), not a crash.
    std::cerr << "dem: error: " << (scene_path.empty() ? run_path : scene_path)
              << ": the scene could not be read as YAML (" << e.what() << ")\n";
    return 1;
  }
  return 1;
}
