// Times a fixed number of steps of a settled packing, the way LIGGGHTS' "Loop time" does: the particles of a
// LIGGGHTS data file (the same file LIGGGHTS reads, see convert.py) are added to a scene without particles,
// forces are computed once, and only the steps are timed. Prints key = value lines: the timing, the checks
// of the side-by-side comparison (floor force, contacts with overlap > 0) and the memory of the engine.
//
// Usage: bench_packing SCENE.yaml PACKING.data [--steps N] [--threads T] [--split R] [--set key=value ...]
//   --split R : after the timed run, also time R neighbour rebuilds and R force evaluations alone (the
//               per-kernel figures; the rest of a step is the integration and the displacement check).
#include <CLI/CLI.hpp>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "observe/measure.hpp"
#include "scene/scene.hpp"
#include "step/contact_batch.hpp"
#include "step/system.hpp"

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
// Resident set size now (bytes), from /proc/self/statm.
double rss_bytes() {
  std::ifstream f("/proc/self/statm");
  double pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

struct Atom {
  dem::Vec3 x;
  double radius, density;
};

// The "Atoms" section of a LIGGGHTS data file (atom_style granular): id type diameter density x y z.
std::vector<Atom> read_data_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::string line;
  while (std::getline(f, line) && line.rfind("Atoms", 0) != 0) {
  }
  std::vector<Atom> atoms;
  while (std::getline(f, line)) {
    if (line.empty()) {
      if (atoms.empty()) continue;
      break;
    }
    std::istringstream s(line);
    long id, type;
    double diameter, density, x, y, z;
    if (!(s >> id >> type >> diameter >> density >> x >> y >> z)) throw std::runtime_error("bad line in " + path + ": " + line);
    atoms.push_back({dem::Vec3(x, y, z), 0.5 * diameter, density});
  }
  return atoms;
}

struct Checks {
  std::size_t pair_contacts = 0, floor_contacts = 0, cylinder_contacts = 0;
  double floor_force_N = 0;
};

// Contacts with overlap > 0 from the positions (the same geometric test LIGGGHTS' contact/atom makes), and the
// floor force of the last force evaluation.
Checks checks(const dem::System& sys) {
  Checks c;
  const dem::Particles& p = sys.particles();
  const dem::NeighborList& nl = sys.neighbors();
  const dem::Container& box = sys.container();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      const double reach = p.radius[i] + p.radius[j];
      if (box.minimum_image(p.position[j] - p.position[i]).squaredNorm() < reach * reach) ++c.pair_contacts;
    }
    const dem::Vec3& x = p.position[i];
    if (box.floor && x.z() - p.radius[i] < box.floor_height_m) ++c.floor_contacts;
    if (box.cylinder() && std::hypot(x.x(), x.y()) + p.radius[i] > box.cylinder_radius_m) ++c.cylinder_contacts;
  }
  c.floor_force_N = dem::boundary_forces(sys).floor_force_z_N;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path, data_path;
  long steps = 2000, split = 0;
  int threads = 0;
  std::vector<std::string> overrides;
  CLI::App app{"bench_packing: time steps of a settled packing (a LIGGGHTS data file) under a scene's laws, in ns "
               "per particle-step (bench/liggghts/compare.sh, bench/BENCHMARKS.md)"};
  app.add_option("scene", scene_path, "the scene (YAML, docs/scene.md) whose laws and step run")
      ->required()->check(CLI::ExistingFile);
  app.add_option("packing", data_path, "the packing, a LIGGGHTS data file (bench/liggghts/convert.py)")->required();
  // A count that is not a number (std::atol gave 0) made every figure 1e9 wall / (n x 0 steps) = inf.
  app.add_option("--steps", steps, "steps to time")->check(CLI::Range(1L, 1L << 40))->capture_default_str();
  app.add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or every core)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--split", split, "after the timed run, also time R neighbour rebuilds, R force evaluations and R steps alone (0: none)")
      ->check(CLI::Range(0L, 1L << 40))->capture_default_str();
  app.add_option("--set", overrides, "key=value override of the scene (repeatable)")->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  }
  if (threads > 0) omp_set_num_threads(threads);
  try {
    const dem::Scene scene = dem::load_scene(scene_path, overrides);
    const std::vector<Atom> atoms = read_data_file(data_path);
    const double rss_before = rss_bytes();
    dem::System sys = dem::make_system(scene);
    sys.particles().reserve(atoms.size());
    for (const Atom& a : atoms) sys.add_particle(a.x, dem::Vec3::Zero(), dem::Vec3::Zero(), a.radius, a.density);
    const auto n = static_cast<double>(atoms.size());
    sys.prepare();
    const Checks c0 = checks(sys);
    const std::size_t builds0 = sys.neighbors().builds();
    const double w0 = now_s(), c0_cpu = cpu_s();
    sys.advance(static_cast<std::uint64_t>(steps));  // as the protocol steps (System::advance)
    const double wall = now_s() - w0, cpu = cpu_s() - c0_cpu;
    const Checks c1 = checks(sys);
    const double rss_after = rss_bytes();
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("law = %s\n", sys.force_model_name().c_str());
    // The lane kernels' level in use (DEM_SIMD lowers it): the A/B scripts print it beside their figures.
    std::printf("simd_level = %s\n", dem::simd_level_name(dem::simd_level()));
    std::printf("threads = %d\nparticles = %.0f\nsteps = %ld\n", omp_get_max_threads(), n, steps);
    std::printf("wall_s = %.4f\ncpu_s = %.4f\n", wall, cpu);
    std::printf("ns_per_particle_step = %.2f\n", 1e9 * wall / (n * static_cast<double>(steps)));
    std::printf("cpu_ns_per_particle_step = %.2f\n", 1e9 * cpu / (n * static_cast<double>(steps)));
    std::printf("skin_m = %.6g\nrebuilds = %zu\nlisted_pairs = %zu\nlisted_pairs_per_particle = %.3f\n",
                sys.settings().skin_m, sys.neighbors().builds() - builds0, sys.neighbors().pair_count(),
                static_cast<double>(sys.neighbors().pair_count()) / n);
    std::printf("start_floor_force_N = %.10g\nstart_pair_contacts = %zu\nstart_floor_contacts = %zu\n"
                "start_cylinder_contacts = %zu\n", c0.floor_force_N, c0.pair_contacts, c0.floor_contacts,
                c0.cylinder_contacts);
    std::printf("floor_force_N = %.10g\npair_contacts = %zu\nfloor_contacts = %zu\ncylinder_contacts = %zu\n",
                c1.floor_force_N, c1.pair_contacts, c1.floor_contacts, c1.cylinder_contacts);
    std::printf("contacts_per_particle = %.4f\n",
                (2.0 * static_cast<double>(c1.pair_contacts) + static_cast<double>(c1.floor_contacts + c1.cylinder_contacts)) / n);
    std::printf("kinetic_energy_J = %.6g\n", sys.kinetic_energy_J());
    std::printf("peak_rss_bytes = %.0f\nengine_rss_bytes = %.0f\nengine_bytes_per_particle = %.1f\n",
                1024.0 * static_cast<double>(ru.ru_maxrss), rss_after - rss_before, (rss_after - rss_before) / n);
    if (split > 0) {
      dem::NeighborList list;
      list.build(sys.particles(), sys.container(), sys.settings().skin_m);
      double t = now_s();
      for (long r = 0; r < split; ++r) list.build(sys.particles(), sys.container(), sys.settings().skin_m);
      const double rebuild = (now_s() - t) / static_cast<double>(split);
      // prepare() = displacement check + force evaluation (pairs, walls, gather) without the kicks.
      t = now_s();
      for (long r = 0; r < split; ++r) sys.prepare();
      const double force = (now_s() - t) / static_cast<double>(split);
      t = now_s();
      for (long r = 0; r < split; ++r) sys.step();
      const double step = (now_s() - t) / static_cast<double>(split);
      std::printf("split_rebuild_ns_per_particle = %.2f\n", 1e9 * rebuild / n);
      std::printf("split_force_ns_per_particle = %.2f\n", 1e9 * force / n);
      std::printf("split_step_ns_per_particle = %.2f\n", 1e9 * step / n);
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_packing: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
