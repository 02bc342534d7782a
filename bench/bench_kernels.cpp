// Micro-benchmarks of the engine's kernels: the contact law on one contact, the whole force evaluation
// per contact, one neighbour-list rebuild per particle, and one time step per particle.
// Run: bench/run-benchmarks.sh (figures go to bench/BENCHMARKS.md by hand, with the machine they came from).
#include <cmath>
#include <cstdio>
#include <exception>

#include <benchmark/benchmark.h>

#include <gsl/gsl_rng.h>

#include "law/contact_law.hpp"
#include "step/contact_batch.hpp"
#include "step/system.hpp"

namespace {

using namespace dem;

// A dense periodic packing: a simple-cubic lattice of spacing 0.995 d with a small random jitter, so that
// every particle touches its six neighbours (about 3 contacts per particle), at rest.
System make_lattice(int side, bool periodic, const std::string& rolling, double skin_m = 4e-4) {
  SystemSettings s;
  s.dt_s = 1.69e-5;
  s.gravity_m_s2 = Vec3::Zero();
  s.skin_m = skin_m;
  s.contact.rolling = rolling;
  const double d = 2e-3, spacing = 0.995 * d;
  if (periodic) {
    s.container.side = SideWall::Periodic;
    s.container.set_period(Vec3(side * spacing, side * spacing, side * spacing));
  }
  System sys(s);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1);
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const Vec3 jitter(gsl_rng_uniform(rng) - 0.5, gsl_rng_uniform(rng) - 0.5, gsl_rng_uniform(rng) - 0.5);
        const Vec3 pos = (Vec3(x, y, z) - Vec3::Constant(0.5 * side)) * spacing + 1e-6 * jitter;
        sys.add_particle(pos, Vec3::Zero(), Vec3::Zero(), 0.5 * d, 2500);
      }
  gsl_rng_free(rng);
  sys.prepare();
  return sys;
}

std::size_t contacts(const System& sys) {
  std::size_t c = 0;
  for (auto v : sys.pair_forces().in_contact) c += v;
  return c;
}

void BM_ContactLawOneContact(benchmark::State& state) {
  ContactLaw<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega> law{{2e-5, 1.5}, {0.0}, {}};
  const Material m;
  const PairCoefficients c = mix(m, m, m);
  ContactInput in;
  in.overlap_m = 1e-5;
  in.normal = Vec3(0, 0, 1);
  in.slip_velocity = Vec3(1e-3, 2e-4, -1e-3);
  in.omega_i = Vec3(0.1, 0.2, 0.0);
  in.omega_j = Vec3(-0.1, 0.0, 0.3);
  in.radius_eff_m = 5e-4;
  in.sqrt_radius_eff = std::sqrt(in.radius_eff_m);
  in.mass_eff_kg = 5.2e-6;
  in.dt_s = 1.69e-5;
  ContactHistory h;
  for (auto _ : state) {
    ContactOutput out = law(c, in, h);
    benchmark::DoNotOptimize(out);
    h.slot[0] *= 0.5;  // keep it in the elastic branch
  }
  state.counters["time_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ContactLawOneContact);

void BM_ForceEvaluation(benchmark::State& state) {
  System sys = make_lattice(static_cast<int>(state.range(0)), true, "own_omega");
  const double n_contacts = static_cast<double>(contacts(sys));
  for (auto _ : state) sys.prepare();
  state.counters["contacts"] = n_contacts;
  state.counters["time_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations()) * n_contacts,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ForceEvaluation)->Arg(20)->Arg(36)->Unit(benchmark::kMillisecond);

// A rebuild of the lattice's list, periodic or not (without periodic sides as the cylinder's packings: no
// minimum image, and a cell's x-neighbours are consecutive cells).
void rebuild_lattice(benchmark::State& state, bool periodic) {
  System sys = make_lattice(static_cast<int>(state.range(0)), periodic, "own_omega");
  NeighborList list;
  const double n = static_cast<double>(sys.particles().size());
  for (auto _ : state) list.build(sys.particles(), sys.container(), sys.settings().skin_m);
  state.counters["time_per_particle"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_NeighborRebuild(benchmark::State& state) { rebuild_lattice(state, true); }
BENCHMARK(BM_NeighborRebuild)->Arg(20)->Arg(36)->Unit(benchmark::kMillisecond);
void BM_NeighborRebuildBounded(benchmark::State& state) { rebuild_lattice(state, false); }
BENCHMARK(BM_NeighborRebuildBounded)->Arg(20)->Arg(36)->Unit(benchmark::kMillisecond);

void BM_TimeStep(benchmark::State& state) {
  System sys = make_lattice(static_cast<int>(state.range(0)), true, "own_omega");
  const double n = static_cast<double>(sys.particles().size());
  for (auto _ : state) sys.step();
  state.counters["time_per_particle_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                              benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TimeStep)->Arg(20)->Arg(36)->Unit(benchmark::kMillisecond);

// The same lattice with a skin of 0.45 d: the list also holds the 12 edge neighbours at sqrt(2) spacing,
// so two thirds of its pairs are open (9 listed pairs, 3 contacts per particle), as in a loose packing.
void BM_TimeStepOpenPairs(benchmark::State& state) {
  System sys = make_lattice(static_cast<int>(state.range(0)), true, "own_omega", 9e-4);
  const double n = static_cast<double>(sys.particles().size());
  for (auto _ : state) sys.step();
  state.counters["pairs"] = static_cast<double>(sys.neighbors().pair_count());
  state.counters["contacts"] = static_cast<double>(contacts(sys));
  state.counters["time_per_particle_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                              benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TimeStepOpenPairs)->Arg(20)->Unit(benchmark::kMillisecond);

// A feeding-like column: a side x side x 2 side lattice at 1.0 d spacing in a cylinder with a floor, under
// gravity, so that the wall kernels run for every particle (few of them touch a wall) and the pile settles.
// The second argument picks the rolling model (0 none, 1 own omega = the paper's, 2 relative omega): the same
// packing with and without rolling friction shows that an unused sub-model costs nothing in the time loop.
// With periodic sides the same lattice sits in a periodic box of side (side + 0.05) d instead of the cylinder
// (the images of the outermost columns 0.05 d apart, as the cylinder is 0.05 d from the corner columns), so
// that the kernel has the minimum image on every pair and no cylinder wall.
System make_column(int side, const std::string& rolling, bool periodic) {
  SystemSettings s;
  s.contact.rolling = rolling;
  s.dt_s = 1.69e-5;
  s.skin_m = 2e-4;
  const double d = 2e-3;
  if (periodic) {
    s.container.side = SideWall::Periodic;
    s.container.set_period(Vec3((side + 0.05) * d, (side + 0.05) * d, 0));
  } else {
    s.container.side = SideWall::Cylinder;
    s.container.cylinder_radius_m = std::sqrt(2.0) * 0.5 * (side - 1) * d + 0.55 * d;
  }
  s.container.floor = true;
  s.container.floor_height_m = -0.5 * d;
  System sys(s);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1);
  for (int z = 0; z < 2 * side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const Vec3 jitter(gsl_rng_uniform(rng) - 0.5, gsl_rng_uniform(rng) - 0.5, gsl_rng_uniform(rng) - 0.5);
        const Vec3 pos = Vec3(x - 0.5 * (side - 1), y - 0.5 * (side - 1), z) * d + 1e-5 * jitter;
        sys.add_particle(pos, Vec3::Zero(), Vec3::Zero(), 0.5 * d, 2500);
      }
  gsl_rng_free(rng);
  sys.prepare();
  return sys;
}

void BM_TimeStepColumn(benchmark::State& state) {
  // Second argument: the rolling law, in the order none, own_omega, relative_omega (the registry's).
  const char* const rolling[] = {"none", "own_omega", "relative_omega"};
  System sys = make_column(static_cast<int>(state.range(0)), rolling[state.range(1)], false);
  const double n = static_cast<double>(sys.particles().size());
  for (auto _ : state) sys.step();
  state.counters["time_per_particle_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                              benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TimeStepColumn)->Args({16, 1})->Args({16, 0})->Args({16, 2})->Unit(benchmark::kMillisecond);

// Cylinder (second argument 0: the cylinder+floor kernel) against periodic sides (1: periodic+floor) on the
// same initial column, the paper's law, a fixed 300 steps from the same start, so that each variant times the
// same trajectory in every run (issue #6: a scene is not slowed by the code of features it does not use). The
// two trajectories differ (the periodic box keeps the lattice's sides in place, the cylinder lets them spread
// into its segments), so the counters give the listed pairs and contacts at the end.
void BM_TimeStepColumnSides(benchmark::State& state) {
  System sys = make_column(static_cast<int>(state.range(0)), "own_omega", state.range(1) == 1);
  const double n = static_cast<double>(sys.particles().size());
  for (auto _ : state) sys.step();
  state.counters["pairs"] = static_cast<double>(sys.neighbors().pair_count());
  state.counters["contacts"] = static_cast<double>(contacts(sys));
  state.counters["time_per_particle_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                              benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TimeStepColumnSides)->Args({16, 0})->Args({16, 1})->Iterations(300)->Unit(benchmark::kMillisecond);

}  // namespace

// DEM_SIMD is read at the first force evaluation, inside a benchmark, where its exception terminated the
// program (a core dump): read here first, so that a bad value is reported with exit 1, as dem does.
int main(int argc, char** argv) {
  try {
    (void)dem::simd_level();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_kernels: %s\n", e.what());
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
