// Numerical stability at the extremes (issue 6), label program (it runs the built `dem` as test_program.cpp):
//   * a time step of 3 and 10 Rayleigh times: exit code 2, a message naming the cause, status "failed",
//     and every dataset of the run file finite
//   * a time step of 2 Rayleigh times on a small resting heap with one spinning sphere: the rotational mode of
//     the tangential spring grows without moving the particles far (no rebuild, no large overlap); the
//     energy-growth check stops it
//   * at nu = -0.9 the tangential spring sets the stability limit: 0.9 of it is stable, the normal mode's
//     limit (refused now) blows up
//   * the paper's damping lowers the stability limit to 0.82 of 2/omega: 0.95 of 2/omega blows up a pour,
//     0.95 of the damped limit settles; A = 1e-2 s needs a step 33 times below the paper's, as a resting sphere shows
//   * particles too soft for their impact: the overlap stop names the softness, not the time step
//   * a particle launched through the floor or the cylinder wall: exit code 2, the message names it
//   * explicit particles that overlap each other or a wall by more than 5% of the radius: rejected by the
//     scene validation, naming both list entries
//   * mu = 0 and mu = 1 on a 30 degree incline: a = g sin(theta) without spin, a = (5/7) g sin(theta) rolling
//   * E = 1e9 with dt = 0.2 T_R: contact time and restitution as for the paper's material
//   * D = 8 d: a short feeding run balances the weight by floor and wall forces
//   * batches of one sphere: none is recorded as settled in the air above the packing
//   * settling that cannot meet its criterion: /batches/settled = 0 and a warning per batch
//   * no damping, mu = 0, in a D = 8 d cylinder under gravity: energy conserved to the integrator error (dt^2)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "h5file.hpp"
#include "law/contact_law.hpp"
#include "law/scales.hpp"
#include "program_support.hpp"
#include "scene/scene.hpp"

namespace fs = std::filesystem;

namespace {

using dem::test::kDensity;
using dem::test::kGravity;
using dem::test::kRadius;
using dem::test::sphere_mass;

using Result = dem::test::ProgramResult;
using dem::test::read_text;

Result dem_exe(const std::vector<std::string>& args) { return dem::test::run_program(DEM_EXE, args); }

// A generated scene and its run file in the working directory, removed at the end of the test.
struct Files {
  fs::path scene, run;
  Files(const std::string& name, const std::string& yaml)
      : scene(fs::current_path() / ("extreme_" + name + ".yaml")), run(fs::current_path() / ("extreme_" + name + ".h5")) {
    std::ofstream(scene) << yaml;
    fs::remove(run);
  }
  ~Files() {
    fs::remove(scene);
    fs::remove(run);
    fs::remove(run.string() + ".part");
    fs::remove(run.string() + ".ckpt");
    fs::remove(fs::path(run).replace_extension(".xdmf"));
  }
};

// Visits every dataset of the file (recursively); doubles are passed to `visit`, integer datasets skipped.
void for_each_double_dataset(const h5::Group& g, const std::function<void(const std::string&, const std::vector<double>&)>& visit,
                             int& datasets) {
  for (const auto& name : g.children()) {
    try {
      const h5::Group child = g.open_group(name);
      for_each_double_dataset(child, visit, datasets);
      continue;
    } catch (const h5::Error&) {
    }
    ++datasets;
    std::vector<double> d;
    try {
      d = g.read_doubles(name);
    } catch (const h5::Error&) {
      continue;  // integer datasets: always finite
    }
    visit(g.path() + "/" + name, d);
  }
}

// A failed run leaves its file under the temporary name only (RUN.h5.part), never at RUN.h5, with status
// "failed", a failure naming `failure_contains`, and only finite values in every dataset it holds (with
// `has_samples`, at least one: a scene with an output section has written samples before it failed).
void expect_failed_finite_part_file(const fs::path& run, const std::string& failure_contains, bool has_samples) {
  EXPECT_FALSE(fs::exists(run));
  ASSERT_TRUE(fs::exists(run.string() + ".part"));
  h5::File file(run.string() + ".part", h5::Mode::Read);
  EXPECT_EQ(file.root().attribute_string("status"), "failed");
  EXPECT_NE(file.root().attribute_string("failure").find(failure_contains), std::string::npos)
      << file.root().attribute_string("failure");
  int datasets = 0, values = 0;
  for_each_double_dataset(
      file.root(),
      [&](const std::string& path, const std::vector<double>& d) {
        for (double v : d) {
          ++values;
          ASSERT_TRUE(std::isfinite(v)) << path;
        }
      },
      datasets);
  if (has_samples) {
    EXPECT_GT(datasets, 0);
    EXPECT_GT(values, 0);
  }
}

// Rayleigh time of the paper's material (docs/physics.md §3) for Young's modulus E.
double rayleigh_time(double youngs_modulus_Pa) {
  const double nu = dem::Material{}.poisson_ratio;
  const double shear = youngs_modulus_Pa / (2 * (1 + nu));
  return M_PI * kRadius * std::sqrt(kDensity / shear) / (0.1631 * nu + 0.8766);
}

// ------------------------------------------------------------------ dt beyond the stability limit

// Two spheres meet at 2 m/s in a floored cylinder under gravity, every step sampled. At dt = 3 and 10 T_R
// the first contact step overlaps them by ~1-3 R: the run must stop (exit 2) naming the time step, leave
// status "failed" and write no non-finite number anywhere.
TEST(Extremes, UnstableTimeStepFailsLoudlyAndWritesNoNaN) {
  const double tr = rayleigh_time(dem::Material{}.youngs_modulus_Pa);
  for (double ratio : {3.0, 10.0}) {
    SCOPED_TRACE("dt/T_R = " + std::to_string(ratio));
    std::ostringstream y;
    y.precision(17);
    y << "time: {step: " << ratio * tr << ", duration: " << 200 * ratio * tr << ", allow_unstable: true}\n"
      << "container: {floor: true, side: cylinder, diameter: 0.02}\n"
         "particles:\n  list:\n"
         "    - {position: [-0.0015, 0, 0.00101], velocity: [1.0, 0, 0]}\n"
         "    - {position: [0.0015, 0, 0.00101], velocity: [-1.0, 0, 0]}\n"
      << "output: {sample_interval: " << ratio * tr << "}\n";
    Files f("unstable_" + std::to_string(static_cast<int>(ratio)), y.str());
    const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("simulation failed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("time step too large"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("dt/T_R = "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("particle "), std::string::npos) << r.err;
    expect_failed_finite_part_file(f.run, "time step too large", /*has_samples=*/true);
  }
}

// Three spheres resting on the floor, one spinning, at dt = 2 T_R: the tangential spring's rotational mode is
// unstable there and spins the spheres up (|w| ~ 100 rad/s) while they move a few micrometres, so neither
// the overlap check nor the non-finite check at a rebuild sees it. The mechanical energy, which friction and
// damping can only lower, grows: check_energy_growth must stop the run (exit 2) within the 0.2 s simulated
// (1160 steps, 23 checks), naming the growth, the most energetic particle and the time step, and leave a
// failed, finite, temporary run file only. (At dt = 1.4 T_R the same heap runs the 0.2 s without alarm,
// which EnergyCheckNoFalseAlarmOnAStableRun checks: the check does not fire on a stable run. The heap's
// stability limit lies between 1.5 and 1.6 T_R with the per-particle rolling limit of docs/physics.md
// §2.5 and prepare() leaving the histories; between 1.6 and 2 T_R before: both far above the study's 0.196 T_R.)
std::string spinning_heap(double dt_over_tr) {
  const double tr = rayleigh_time(dem::Material{}.youngs_modulus_Pa);
  std::ostringstream y;
  y.precision(17);
  y << "time: {step: " << dt_over_tr * tr << ", duration: 0.2, allow_unstable: true}\n"
    << "container: {floor: true, side: cylinder, diameter: 0.02}\n"
       "particles:\n  list:\n"
       "    - {position: [0, 0, 0.00099], angular_velocity: [0, 50, 0]}\n"
       "    - {position: [0.0025, 0, 0.00099]}\n"
       "    - {position: [0.00125, 0, 0.0027]}\n";
  return y.str();
}

TEST(Extremes, EnergyGrowthWithNoSourceStopsTheRun) {
  Files f("energy_growth", spinning_heap(2.0));
  const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("mechanical energy grew"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("with no source"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("most energetic"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("time step too large"), std::string::npos) << r.err;
  expect_failed_finite_part_file(f.run, "mechanical energy grew", /*has_samples=*/false);
}

TEST(Extremes, EnergyCheckNoFalseAlarmOnAStableRun) {
  Files f("energy_stable", spinning_heap(1.4));
  const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  h5::File file(f.run.string(), h5::Mode::Read);
  EXPECT_EQ(file.root().attribute_string("status"), "finished");
}

// ------------------------------------------------------------------ the tangential spring's limit (nu < 0)

// At nu = -0.9 Mindlin's tangential spring is stiffer than the normal one (k_t/k_n = 2(1 - nu)/(2 - nu) =
// 1.31), and the stability limit counts it (docs/physics.md §3) on the sticking mode's mass m*/3.5 (the slip
// turns the spheres too): sqrt(2.9/(3.5 x 3.8)) = 0.467 of the normal mode's undamped limit, below the paper's
// damped normal mode (0.70 of it at nu = -0.9), so it sets the limit. 200 spheres poured into the D = 8 d
// cylinder (seed 1, one batch; ~1000 steps at the old step, impacts at up to 0.4 m/s) blow up at 0.95 of the
// normal mode's limit (a pair overlap of 56% R at t = 0.045 s; the onset of that blow-up lies between 0.85 and
// 0.87 of it, at 0.97-1.0 of the tangential spring's limit on m* alone, the bound before the rotation was
// counted) and settle at 0.9 of the limit. The normal mode's undamped limit, which passed dem check, is refused.
TEST(Extremes, AuxeticSpheresRunStablyBelowTheTangentialLimit) {
  const std::string cylinder = std::string(JANSSEN_SOURCE_DIR) + "/study/scenes/cylinder.yaml";
  const std::vector<std::string> auxetic = {"particles.material.poisson_ratio=-0.9", "walls.material.poisson_ratio=-0.9",
                                            "container.diameter=0.016", "feeding.particles=200", "feeding.batches=1"};
  std::vector<std::string> probe = auxetic;
  probe.push_back("time.step=1e-6");
  const dem::DerivedScales sc = dem::derived_scales(dem::load_scene(cylinder, probe));
  const dem::ContactScales& pp = sc.particle_particle;  // the smaller of the two limits
  ASSERT_EQ(sc.critical_dt_s, pp.critical_dt_s);
  const double normal_limit = 2.0 / std::sqrt(1.5 * pp.hertz_constant * std::sqrt(pp.max_overlap_m) / pp.mass_eff_kg);
  // The sticking tangential mode's undamped limit, sqrt(2.9/(3.5 x 3.8)) of the normal one (no tangential
  // damping; only rounding separates the two sides).
  ASSERT_TRUE(pp.tangential_mode_limits);
  ASSERT_NEAR(sc.critical_dt_s / normal_limit, std::sqrt(2.9 / (3.5 * 3.8)), 1e-12);
  auto args = [&](const std::string& command, double dt, const std::vector<std::string>& more) {
    std::vector<std::string> a = {command, cylinder};
    std::ostringstream step;
    step.precision(17);
    step << "time.step=" << dt;
    for (const std::string& o : auxetic) a.insert(a.end(), {"--set", o});
    a.insert(a.end(), {"--set", step.str()});
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  // The old limit's step is refused ...
  Result r = dem_exe(args("check", 0.95 * normal_limit, {}));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("stability limit"), std::string::npos) << r.err;
  // ... and rightly: forced, it blows up.
  {
    Files f("auxetic_old_limit", "");
    r = dem_exe(args("run", 0.95 * normal_limit, {"--set", "time.allow_unstable=true", "--out", f.run.string(), "--quiet"}));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("time step too large"), std::string::npos) << r.err;
  }
  // 0.9 of the limit: the batch settles, and the run finishes.
  Files f("auxetic_new_limit", "");
  r = dem_exe(args("run", 0.9 * sc.critical_dt_s, {"--out", f.run.string(), "--quiet"}));
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File file(f.run.string(), h5::Mode::Read);
  EXPECT_EQ(file.root().attribute_string("status"), "finished");
  const auto settled = file.root().open_group("batches").read_ints("settled");
  ASSERT_EQ(settled.size(), 1u);
  EXPECT_EQ(settled[0], 1);
}

// ------------------------------------------------------------------ the damped limit

// The limit counts the damping of each mode (docs/physics.md §3): with the paper's A = 2e-5 s the normal
// mode's damping ratio is 0.197 at 1 m/s, and its bound 0.82 of the undamped 2/omega, which dem check gave
// before. 300 spheres poured into the D = 8 d cylinder (two batches) at 0.95 of 2/omega blew up at seeds 1-3
// (a pair overlap > 25% R, or the energy check; the paper profile of the trade study found 1.0 T_R = 0.85 of
// it unstable too), and now that step is refused, as is 0.95 of the damped normal bound (0.78 of 2/omega =
// 0.92 T_R, where settled packings chatter: docs/physics.md §3); the limit is the sticking tangential mode's
// (0.587 of 2/omega, the rotation counted), and at 0.95 of it both batches settle.
TEST(Extremes, DampedStepLimitIsStableAndTheUndampedOneIsNot) {
  const std::string cylinder = std::string(JANSSEN_SOURCE_DIR) + "/study/scenes/cylinder.yaml";
  const std::vector<std::string> pour = {"container.diameter=0.016", "feeding.particles=300", "feeding.batches=2"};
  std::vector<std::string> probe = pour;
  probe.push_back("time.step=1e-6");
  const dem::DerivedScales sc = dem::derived_scales(dem::load_scene(cylinder, probe));
  const dem::ContactScales& pp = sc.particle_particle;
  const double undamped = 2.0 / std::sqrt(1.5 * pp.hertz_constant * std::sqrt(pp.max_overlap_m) / pp.mass_eff_kg);
  ASSERT_LT(sc.critical_dt_s, 0.85 * undamped);
  ASSERT_TRUE(pp.tangential_mode_limits);
  const double zeta = pp.normal_damping_ratio;
  const double damped_normal = 2.0 * (std::sqrt(1 + zeta * zeta) - zeta) / std::sqrt(1.5 * pp.hertz_constant *
                               std::sqrt(pp.max_overlap_m) / pp.mass_eff_kg);
  auto args = [&](const std::string& command, double dt, const std::vector<std::string>& more) {
    std::vector<std::string> a = {command, cylinder};
    std::ostringstream step;
    step.precision(17);
    step << "time.step=" << dt;
    for (const std::string& o : pour) a.insert(a.end(), {"--set", o});
    a.insert(a.end(), {"--set", step.str()});
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  Result r = dem_exe(args("check", 0.95 * undamped, {}));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("stability limit"), std::string::npos) << r.err;
  r = dem_exe(args("check", 0.95 * damped_normal, {}));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("sticking tangential"), std::string::npos) << r.err;
  {
    Files f("undamped_limit", "");
    r = dem_exe(args("run", 0.95 * undamped, {"--set", "time.allow_unstable=true", "--out", f.run.string(), "--quiet"}));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("time step too large"), std::string::npos) << r.err;
  }
  Files f("damped_limit", "");
  r = dem_exe(args("run", 0.95 * sc.critical_dt_s, {"--out", f.run.string(), "--quiet"}));
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File file(f.run.string(), h5::Mode::Read);
  const auto settled = file.root().open_group("batches").read_ints("settled");
  ASSERT_EQ(settled.size(), 2u);
  EXPECT_EQ(settled[0], 1);
  EXPECT_EQ(settled[1], 1);
}

// A = 1e-2 s, 500 times the paper's (a restitution near 0): the dashpot of a sphere resting on the floor,
// c = p A k_H sqrt(delta_static) = 2.6 N s/m, gives c dt / m = 4.3 at the paper's step, above the bound 2 of
// an explicit dashpot. The step passed dem check; the sphere, started at its static overlap, chatters on the
// floor (|v| up to 3e-4 m/s) with the clamp f >= 0 rectifying the dashpot, and sinks to 0.53 of the static
// overlap, silently: nothing blows up. The step is refused now (the limit is 5.1e-7 s, from the damping at
// the 1 m/s overlap). Forced, the overlap is off by more than 20%; at 0.9 of the limit the sphere stays at
// its static overlap (Hertz, V4), to 1e-4 (measured 1e-7), at rest (|v| ~ 1e-11 m/s; bound 1e-6).
TEST(Extremes, HeavyDampingNeedsItsOwnStepLimit) {
  const std::string sphere = "container: {floor: true}\ncontact: {normal: {dissipation_time: 1.0e-2}}\n"
                             "particles:\n  list:\n    - {position: [0, 0, 0.000999415984]}\n";
  {
    Files f("heavy_damping_check", sphere + "time: {step: 1.69e-5, duration: 0.01}\n");
    const Result r = dem_exe({"check", f.scene.string()});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("'time.step'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("damping ratio"), std::string::npos) << r.err;
  }
  const dem::Scene scene = dem::parse_scene(YAML::Load(sphere + "time: {step: 1.0e-8}\n"));
  const dem::DerivedScales sc = dem::derived_scales(scene);
  EXPECT_NEAR(sc.critical_dt_s, 5.1e-7, 0.1e-7);
  // The overlap and speed of the sphere after `duration` at step dt.
  auto rest = [&](double dt, double duration, bool forced, double& overlap, double& speed) {
    std::ostringstream y;
    y.precision(17);
    y << sphere << "time: {step: " << dt << ", duration: " << duration << ", allow_unstable: " << (forced ? "true" : "false")
      << "}\n";
    Files f(forced ? "heavy_damping_forced" : "heavy_damping_stable", y.str());
    const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    h5::File file(f.run.string(), h5::Mode::Read);
    const auto x = file.root().open_group("particles").read_doubles("position_m");
    const auto v = file.root().open_group("particles").read_doubles("velocity_m_s");
    ASSERT_EQ(x.size(), 3u);
    overlap = kRadius - x[2];
    speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  };
  double overlap = 0, speed = 0;
  rest(1.69e-5, 0.05, true, overlap, speed);
  EXPECT_GT(std::abs(overlap / sc.static_floor_overlap_m - 1), 0.2);
  rest(0.9 * sc.critical_dt_s, 0.005, false, overlap, speed);
  EXPECT_NEAR(overlap / sc.static_floor_overlap_m, 1.0, 1e-4);
  EXPECT_LT(speed, 1e-6);
}

// ------------------------------------------------------------------ particles too soft for their impacts

// E = 1e4 Pa (1000 times softer than the paper's), no damping: a sphere hitting the floor at 1 m/s would
// overlap it by 1.26 R (Hertz, docs/physics.md §3), far past the 25% at which a run stops. The step is
// 0.2 T_R (T_R = 2.7e-3 s at this E) or ten times smaller: the contact is resolved, and the message blamed the
// time step ("time step too large ... dt/T_R = 0.196") whatever the step. It names the softness now, at
// both steps, and dem check warns of the overlap beforehand. (A blow-up from a large step keeps its message:
// UnstableTimeStepFailsLoudlyAndWritesNoNaN.)
TEST(Extremes, SoftParticlesAreToldApartFromATooLargeStep) {
  for (const char* step : {"5.3e-4", "5.3e-5"}) {
    SCOPED_TRACE(step);
    Files f(std::string("soft_") + (step[4] == '4' ? "a" : "b"),
            std::string("time: {step: ") + step + ", duration: 0.05}\n"
                "container: {floor: true}\ncontact: {normal: {dissipation_time: 0}}\n"
                "particles:\n  material: {youngs_modulus: 1.0e4}\n  list:\n"
                "    - {position: [0, 0, 0.0011], velocity: [0, 0, -1.0]}\n");
    const Result check = dem_exe({"check", f.scene.string()});
    EXPECT_EQ(check.code, 0) << check.err;
    EXPECT_NE(check.err.find("warning: the Hertz maximum overlap at check.impact_speed = 1 m/s is 126.5%"),
              std::string::npos) << check.err;
    const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("particle 0 overlaps the floor"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("too soft"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("particles.material.youngs_modulus = 10000 Pa"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("time step too large"), std::string::npos) << r.err;
  }
}

// ------------------------------------------------------------------ a particle leaving the container

// At 200 m/s a sphere crosses 3.4 mm, more than its diameter, in one step of 1.69e-5 s: it is behind the
// wall before any contact force acts. check_state must name it (particle 1: the other one rests).
TEST(Extremes, ParticleLaunchedThroughAWallIsDetected) {
  struct Case {
    const char* name;
    const char* velocity;
    const char* where;
  };
  for (const Case c : {Case{"floor", "[0, 0, -200]", "fell through the floor"},
                       Case{"wall", "[200, 0, 0]", "passed through the cylinder wall"}}) {
    SCOPED_TRACE(c.name);
    const std::string yaml = std::string("time: {duration: 0.001}\n") +
                             "container: {floor: true, side: cylinder, diameter: 0.02}\n"
                             "particles:\n  list:\n"
                             "    - {position: [-0.005, 0, 0.001]}\n"
                             "    - {position: [0.005, 0, 0.0015], velocity: " + c.velocity + "}\n";
    Files f(std::string("leave_") + c.name, yaml);
    const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("particle 1 " + std::string(c.where)), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("left the container"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(f.run));
    h5::File file(f.run.string() + ".part", h5::Mode::Read);
    EXPECT_EQ(file.root().attribute_string("status"), "failed");
  }
}

// ------------------------------------------------------------------ particles inserted overlapping

TEST(Extremes, OverlappingExplicitParticlesAreRejected) {
  // Centres 1.8 mm apart: overlap 0.2 mm = 20% of R > 5%. The error names both entries.
  {
    Files f("overlap_pair",
            "container: {floor: true}\nparticles:\n  list:\n"
            "    - {position: [0, 0, 0.005]}\n    - {position: [0.01, 0, 0.005]}\n"
            "    - {position: [0.0018, 0, 0.005]}\n");
    const Result r = dem_exe({"check", f.scene.string()});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("'particles.list[2].position'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("particles.list[0]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("20% of the smaller radius"), std::string::npos) << r.err;
  }
  // 1% overlap (0.01 mm) is a resting start: accepted, and it runs.
  {
    Files f("overlap_small",
            "time: {duration: 0.001}\ncontainer: {floor: true}\nparticles:\n  list:\n"
            "    - {position: [0, 0, 0.001]}\n    - {position: [0.00199, 0, 0.001]}\n");
    EXPECT_EQ(dem_exe({"check", f.scene.string()}).code, 0);
    const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
  }
  // 10% of R into the floor or the cylinder wall: rejected, naming the entry.
  for (const char* pos : {"[0, 0, 0.0009]", "[0.0091, 0, 0.005]"}) {
    SCOPED_TRACE(pos);
    Files f("overlap_wall", std::string("container: {floor: true, side: cylinder, diameter: 0.02}\n"
                                        "particles:\n  list:\n    - {position: ") + pos + "}\n");
    const Result r = dem_exe({"check", f.scene.string()});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("'particles.list[0].position'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("5% of the radius"), std::string::npos) << r.err;
  }
}

// ------------------------------------------------------------------ mu = 0 and mu = 1 on an incline

// A sphere resting on the floor with gravity tilted by 30 degrees (down-slope = +x), paper material and
// time step, no rolling resistance. Acceleration from the velocity change between t = 0.01 s and 0.03 s
// (after the start-up transient of the tangential spring), 0.5%.
struct InclineResult {
  double accel, slip, spin;
  bool slid;
};
InclineResult incline(double mu) {
  const double theta = M_PI / 6;
  dem::SystemSettings s;
  s.gravity_m_s2 = kGravity * dem::Vec3(std::sin(theta), 0, -std::cos(theta));
  s.container.floor = true;
  s.contact.rolling = "none";
  s.particle_material.sliding_friction = mu;
  s.particle_material.rolling_friction_m = 0;
  s.wall_material = s.particle_material;
  dem::System sys(s);
  const double k = dem::hertz_constant(dem::mix(s.particle_material, s.wall_material, s.wall_material), kRadius);
  const double delta = std::pow(sphere_mass() * kGravity * std::cos(theta) / k, 2.0 / 3.0);
  sys.add_particle(dem::Vec3(0, 0, kRadius - delta), dem::Vec3::Zero(), dem::Vec3::Zero(), kRadius, kDensity);
  sys.prepare();
  sys.run_for(0.01);
  const double t1 = sys.time_s(), v1 = sys.particles().velocity[0].x();
  bool slid = false;
  while (sys.time_s() < 0.03 - 0.5 * s.dt_s) {
    sys.step();
    slid = slid || sys.wall_contacts().sliding[dem::WallContacts::Floor][0] != 0;
  }
  const dem::Particles& p = sys.particles();
  return {(p.velocity[0].x() - v1) / (sys.time_s() - t1), p.velocity[0].x() - kRadius * p.angular_velocity[0].y(),
          p.angular_velocity[0].norm(), slid};
}

TEST(Extremes, FrictionlessSphereSlidesWithGSinTheta) {
  const InclineResult r = incline(0.0);
  // The floor pushes along z only and nothing acts along x but gravity's g sin(theta): the velocity gains
  // exactly g sin(theta) dt a step, up to the rounding of ~1200 additions (and of the clock): 1e-9 is far
  // above that and far below any force the step could add by mistake.
  EXPECT_NEAR(r.accel / (kGravity * 0.5), 1.0, 1e-9);
  EXPECT_EQ(r.spin, 0.0);  // no tangential force, no torque: exactly no spin
}

TEST(Extremes, FullFrictionSphereRollsWithFiveSevenths) {
  // tan 30 = 0.577 < (7/2) mu = 3.5: rolls without slipping.
  const InclineResult r = incline(1.0);
  EXPECT_NEAR(r.accel / (5.0 / 7.0 * kGravity * 0.5), 1.0, 5e-3);
  // No slip up to the ringing of the undamped tangential spring: loaded to F_t = (2/7) m g sin(theta) =
  // 1.44e-5 N at release, slip amplitude F_t / sqrt(k_t (2/7) m) ~ 5.8e-4 m/s (k_t ~ 208 N/m, as V9 at
  // 10 degrees); the bound is 1.5 times that, 0.9% of v = 0.105 m/s. And the contact never slid.
  EXPECT_LT(std::abs(r.slip), 9e-4);
  EXPECT_FALSE(r.slid);
}

// ------------------------------------------------------------------ very stiff particles

// E = 1e9 Pa (100 times the paper's), dt = 0.2 T_R (T_R is 10 times shorter): a head-on collision at 1 m/s
// keeps t_c within 2% and eps = 1 within 1e-3 (elastic, V1) and eps within 1% of Mueller-Poeschel (V2, with
// the damping time scaled to the stiffness). The contact lasts ~19 steps.
void stiff_collision(double dissipation_time_s, double& contact_time, double& eps, double& tc, double& eps_expected) {
  dem::SystemSettings s = dem::test::free_space_settings();
  s.particle_material.youngs_modulus_Pa = 1e9;
  s.wall_material = s.particle_material;
  s.contact.dissipation_time_s = dissipation_time_s;
  s.dt_s = 0.2 * rayleigh_time(1e9);
  dem::System sys(s);
  const double v = 1.0;
  sys.add_particle(dem::Vec3(-kRadius - 2e-6, 0, 0), dem::Vec3(v / 2, 0, 0), dem::Vec3::Zero(), kRadius, kDensity);
  sys.add_particle(dem::Vec3(kRadius + 2e-6, 0, 0), dem::Vec3(-v / 2, 0, 0), dem::Vec3::Zero(), kRadius, kDensity);
  sys.prepare();
  const auto gap = [&] { return (sys.particles().position[1] - sys.particles().position[0]).norm() - 2 * kRadius; };
  double t_prev = 0, g_prev = gap(), t_start = -1, t_end = -1;
  for (int k = 0; k < 400 && t_end < 0; ++k) {
    sys.step();
    const double t = sys.time_s(), g = gap();
    if (t_start < 0 && g_prev > 0 && g <= 0) t_start = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    if (t_start >= 0 && t_end < 0 && g_prev <= 0 && g > 0) t_end = t_prev + (t - t_prev) * (-g_prev) / (g - g_prev);
    t_prev = t, g_prev = g;
  }
  sys.run_for(10 * s.dt_s);
  contact_time = t_end - t_start;
  eps = (sys.particles().velocity[1] - sys.particles().velocity[0]).x() / v;
  const double k = dem::hertz_constant(dem::mix(s.particle_material, s.particle_material, s.particle_material), kRadius / 2);
  tc = dem::hertz_collision_time(sphere_mass() / 2, k, v);
  eps_expected = dissipation_time_s > 0
                     ? dem::test::mueller_poeschel_restitution(v, dissipation_time_s, 1.5, k, sphere_mass() / 2)
                     : 1.0;
  ASSERT_GT(t_start, 0);
  ASSERT_GT(t_end, t_start);
}

TEST(Extremes, StiffParticlesWithTheRayleighTimeStep) {
  double contact_time, eps, tc, eps_expected;
  stiff_collision(0.0, contact_time, eps, tc, eps_expected);
  EXPECT_NEAR(contact_time / tc, 1.0, 0.02);
  EXPECT_NEAR(eps, 1.0, 1e-3);
  // The damping time scaled with the contact time, A ~ E^{-2/5}, keeps beta, and so eps(v), as for the paper's
  // material (0.611 at 1 m/s). (With A = 2e-5 s itself the collision is nearly critically damped at this
  // stiffness, eps ~ 0.13, and Verlet's half-step damping velocity is off Mueller-Poeschel by 7% at 19 steps.)
  stiff_collision(2e-5 * std::pow(1e7 / 1e9, 0.4), contact_time, eps, tc, eps_expected);
  EXPECT_NEAR(eps / eps_expected, 1.0, 0.01);
}

// ------------------------------------------------------------------ the smallest container, D = 8 d

// 60 particles fed in 2 batches into a cylinder of D = 8 d = 16 mm; at the end of each settled batch the
// floor and wall forces carry the weight to 0.5%.
TEST(Extremes, SmallestContainerBalancesTheWeight) {
  Files f("silo_8d",
          "seed: 7\n"
          "container: {floor: true, side: cylinder, diameter: 0.016}\n"
          "feeding:\n  particles: 60\n  batches: 2\n  initial_velocity: [0, 0, -0.3]\n"
          "  settle: {min_time: 0.05, max_time: 0.6}\n");
  const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File file(f.run.string(), h5::Mode::Read);
  EXPECT_EQ(file.root().attribute_string("status"), "finished");
  const h5::Group b = file.root().open_group("batches");
  const auto mass = b.read_doubles("mass_kg");
  const auto bottom = b.read_doubles("bottom_force_z_N");
  const auto wall = b.read_doubles("wall_force_z_N");
  const auto settled = b.read_ints("settled");
  ASSERT_EQ(mass.size(), 2u);
  for (std::size_t k = 0; k < mass.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(settled[k], 1);
    // At rest the supports carry the weight, F_floor + F_wall = m (g - a_cm): the criterion accepted the batch
    // with the floor force steady to 1e-3 of its mean over its window and the kinetic energy below 1e-4 m g d a
    // sphere, so what is left is the ringing of the column, below 1e-3 of the weight; 5e-3 allows five times it
    // and fails for a batch accepted in flight (the floor then carries nothing).
    EXPECT_NEAR((bottom[k] + wall[k]) / (mass[k] * kGravity), 1.0, 5e-3);
  }
}

// ------------------------------------------------------------------ batches of one sphere

// Ten spheres fed one per batch into the D = 8 d cylinder (seeds 1 and 2). Each sphere falls 2 d onto the
// ones before and bounces; at the top of a bounce it has almost no kinetic energy, and the floor force of the
// packing below is steady. The packing's condition (floor and wall carry half the weight) let it through from
// the second batch on, since the resting spheres alone carry (k - 1)/k of it: batches were recorded as settled
// with (floor + wall)/weight = 1/2, 3/4, ..., 9/10 (seed 1: seven of the nine). The batch's own contacts must
// carry half of its weight now. At rest floor and wall carry the whole weight; the criterion accepted the
// batch with the floor force steady to 1e-3 and the kinetic energy below 1e-4 m g d a sphere, so 5e-3 allows
// five times the ringing left and fails for a sphere in the air (1/k of the weight missing, >= 1/10).
TEST(Extremes, BatchesOfOneSphereSettleOnThePacking) {
  for (const char* seed : {"1", "2"}) {
    SCOPED_TRACE(std::string("seed ") + seed);
    Files f(std::string("batches_of_one_") + seed,
            std::string("seed: ") + seed + "\n" +
                "container: {floor: true, side: cylinder, diameter: 0.016}\n"
                "feeding: {particles: 10, batch_size: 1}\n");
    const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    h5::File file(f.run.string(), h5::Mode::Read);
    const h5::Group b = file.root().open_group("batches");
    const auto mass = b.read_doubles("mass_kg");
    const auto bottom = b.read_doubles("bottom_force_z_N");
    const auto wall = b.read_doubles("wall_force_z_N");
    const auto settled = b.read_ints("settled");
    ASSERT_EQ(mass.size(), 10u);
    for (std::size_t k = 0; k < mass.size(); ++k) {
      SCOPED_TRACE(k);
      EXPECT_EQ(settled[k], 1);
      EXPECT_NEAR((bottom[k] + wall[k]) / (mass[k] * kGravity), 1.0, 5e-3);
    }
  }
}

// ------------------------------------------------------------------ settling that never meets its criterion

// max_time = min_time = 2 ms: the particles are still falling, so no batch can settle. Each batch is
// flagged 0 in /batches/settled and gets a warning on stderr; the run still finishes.
TEST(Extremes, UnsettledBatchesAreFlaggedAndWarned) {
  Files f("unsettled",
          "seed: 3\n"
          "container: {floor: true, side: cylinder, diameter: 0.02}\n"
          "feeding:\n  particles: 20\n  batches: 2\n"
          "  settle: {min_time: 0.0, max_time: 0.002, check_interval: 0.001, window: 0.001}\n");
  const Result r = dem_exe({"run", f.scene.string(), "--out", f.run.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* batch : {"batch 1 ", "batch 2 "})
    EXPECT_NE(r.err.find(std::string("dem: warning: ") + batch + "did not meet the settling criterion"), std::string::npos)
        << r.err;
  h5::File file(f.run.string(), h5::Mode::Read);
  EXPECT_EQ(file.root().attribute_string("status"), "finished");
  const auto settled = file.root().open_group("batches").read_ints("settled");
  ASSERT_EQ(settled.size(), 2u);
  EXPECT_EQ(settled[0], 0);
  EXPECT_EQ(settled[1], 0);
}

}  // namespace

namespace {

// ------------------------------------------------------------------ no damping: energy conserved in a container

// 27 spheres dropped into a D = 8 d cylinder with a floor under gravity, no damping (A = 0, no tangential
// damping), frictionless (mu = 0 on particles and walls), no rolling resistance: kinetic + potential + Hertz
// elastic energy is conserved up to the integrator's error over 0.1 s (~6000 steps at the paper's dt, many
// particle and wall impacts). Measured against the energy available to the motion (sum of m g (z - R) at the
// start): 7.8e-4 at the paper's dt (bound 1.5e-3), and the error falls as dt^2 (measured 6.5x at dt/2;
// bound > 3x), which a missing or spurious force would not do.
struct EnergyError {
  double worst_relative, max_kinetic_relative;
};
EnergyError undamped_container_energy_error(double dt_scale) {
  dem::SystemSettings s;
  s.dt_s *= dt_scale;
  s.container.floor = true;
  s.container.side = dem::SideWall::Cylinder;
  s.container.cylinder_radius_m = 8 * kRadius;
  s.contact.dissipation_time_s = 0;
  s.contact.rolling = "none";
  s.particle_material.sliding_friction = 0;
  s.particle_material.rolling_friction_m = 0;
  s.wall_material = s.particle_material;
  dem::System sys(s);
  double available = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        const dem::Vec3 x(2.6e-3 * (a - 1) + 1e-4 * c, 2.6e-3 * (b - 1) - 1e-4 * a, 3e-3 + 2.6e-3 * c);
        sys.add_particle(x, dem::Vec3(0.05 * (b - 1), 0.05 * (c - 1), 0), dem::Vec3::Zero(), kRadius, kDensity);
        available += sphere_mass() * kGravity * (x.z() - kRadius);
      }
  sys.prepare();
  const auto energy = [&] { return sys.kinetic_energy_J() + sys.potential_energy_J() + sys.elastic_energy_J(); };
  const double e0 = energy();
  double worst = 0, max_kinetic = 0;
  for (int k = 0; k < 60; ++k) {
    sys.run_for(100 * 1.69e-5);
    worst = std::max(worst, std::abs(energy() - e0));
    max_kinetic = std::max(max_kinetic, sys.kinetic_energy_J());
  }
  return {worst / available, max_kinetic / available};
}

TEST(Extremes, NoDampingConservesEnergyInTheSmallestContainer) {
  const EnergyError full = undamped_container_energy_error(1.0);
  const EnergyError half = undamped_container_energy_error(0.5);
  EXPECT_GT(full.max_kinetic_relative, 0.3);  // the particles did fall and collide
  EXPECT_LT(full.worst_relative, 1.5e-3);
  EXPECT_GT(full.worst_relative / half.worst_relative, 3.0);
}

}  // namespace
