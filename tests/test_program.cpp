// Program tests (label program): the built `dem` on the scene files of tests/scenes.
//   * `dem check` accepts the good scenes and the repository's scenes; bad scenes get exit code 1 and an
//     error on stderr that names the key path; --set overrides are applied and validated; it says how much a
//     feeding scene feeds (a count in batches, batches of a size, or up to a fill height)
//   * `dem run` reproduces V1, V2, V4 and V7 (read back from the run file through src/h5)
//   * `dem run --threads 1` and `--threads 2` write bitwise identical datasets; a thread count above the bound,
//     by --threads or by OMP_NUM_THREADS under --threads 0, is refused
//   * `dem run --out` naming the scene file itself or a directory is refused, and leaves it as it was
//   * `dem profile` refuses an --out that names the run itself (by any spelling), another run, a directory or a file
//     dem did not write (not HDF5, or HDF5 without kind), writes its
//     file (kind "profile") under OUT.part and renames it when complete, updates a run in place so that a
//     failed write leaves the run as it was, refuses a profile file given as a run, a container without
//     cross-section, particles below the floor plane z = 0 (a box periodic in z, a floor-less run) and a
//     failed run (advising a smaller time step, not --resume)
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "h5file.hpp"
#include "law/contact_law.hpp"
#include "law/scales.hpp"
#include "program_support.hpp"

namespace fs = std::filesystem;

namespace {

using dem::test::kRadius;
using dem::test::sphere_mass;

const std::string kScenes = DEM_TEST_SCENES;

using Result = dem::test::ProgramResult;
using dem::test::read_text;

Result dem(const std::vector<std::string>& args) { return dem::test::run_program(DEM_EXE, args); }

std::string scene(const std::string& name) { return kScenes + "/" + name; }

// A run file in the test's working directory, removed at the end of the test.
struct RunPath {
  std::string path;
  explicit RunPath(const std::string& name) : path((fs::current_path() / (name + ".h5")).string()) {
    fs::remove(path);
  }
  ~RunPath() { fs::remove(path); }
};

// Runs a scene and opens the finished run file.
h5::File run_scene(const RunPath& out, const std::string& scene_path, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"run", scene_path, "--out", out.path, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = dem(args);
  EXPECT_EQ(r.code, 0) << r.err;
  h5::File f(out.path, h5::Mode::Read);
  EXPECT_EQ(f.root().attribute_string("status"), "finished");
  EXPECT_EQ(f.root().attribute_int("schema_version"), 1);
  return f;
}

dem::Vec3 row(const std::vector<double>& flat, std::size_t i) {
  return dem::Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
}

// ------------------------------------------------------------------ dem check

TEST(DemCheck, AcceptsTheTestScenes) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(kScenes)) {
    if (e.path().extension() != ".yaml") continue;
    const Result r = dem({"check", e.path().string()});
    EXPECT_EQ(r.code, 0) << e.path() << "\n" << r.err;
    EXPECT_NE(r.out.find("valid scene"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Hertz collision time"), std::string::npos) << r.out;
    ++count;
  }
  EXPECT_GE(count, 4);
}

// dem check states the container in particle diameters as well as in metres (the demo silo: D = 16 mm, d = 2 mm,
// so 8 d; a periodic box of 10 mm x 12 mm is 5 d x 6 d), so that a mistyped diameter shows before a run.
TEST(DemCheck, StatesTheContainerInParticleDiameters) {
  Result r = dem({"check", std::string(JANSSEN_SOURCE_DIR) + "/scenes/demo-silo.yaml"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("container                    cylinder of diameter 0.016 m = 8 d, flat floor (d = 0.002 m"),
            std::string::npos) << r.out;
  r = dem({"check", std::string(JANSSEN_SOURCE_DIR) + "/scenes/demo-silo.yaml", "--set", "container.side=periodic",
           "--set", "container.diameter=null", "--set", "container.box=[0.01, 0.012]"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("periodic box 0.01 m x 0.012 m = 5 d x 6 d, flat floor"), std::string::npos) << r.out;
}

// `dem check --json`: the derived scales as one JSON object, which the pipeline reads the Rayleigh time from
// (docs/physics.md §3). T_R against the closed form pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu)),
// computed here from the base scene's values (d = 2 mm, rho = 2500 kg/m^3, E = 1e7 Pa, nu = 0.29, no spread):
// the same formula, so 1e-12 (the printed 17 digits round-trip); and T_R ~ E^(-1/2) under an override.
double json_number(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const std::size_t at = json.find(quoted);
  if (at == std::string::npos) return std::nan("");
  return std::stod(json.substr(at + quoted.size()));
}

TEST(DemCheck, JsonGivesTheRayleighTime) {
  const std::string base = (fs::path(JANSSEN_SOURCE_DIR) / "study/scenes/cylinder.yaml").string();
  const Result r = dem({"check", "--json", base});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.out.front(), '{');
  ASSERT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line";
  const double radius = 1e-3, rho = 2500, E = 1e7, nu = 0.29;
  const double t_r = M_PI * radius * std::sqrt(rho / (E / (2 * (1 + nu)))) / (0.1631 * nu + 0.8766);
  EXPECT_NEAR(json_number(r.out, "rayleigh_time_s") / t_r, 1.0, 1e-12);
  EXPECT_NEAR(json_number(r.out, "dt_over_rayleigh") / (1.69e-5 / t_r), 1.0, 1e-12);
  EXPECT_NEAR(json_number(r.out, "rayleigh_time_s") / 8.636e-5, 1.0, 1e-4);  // docs/physics.md §3 (4 digits)
  const Result stiff = dem({"check", "--json", base, "--set", "particles.material.youngs_modulus=1e9",
                            "--set", "time.allow_unstable=true"});
  ASSERT_EQ(stiff.code, 0) << stiff.err;
  EXPECT_NEAR(json_number(stiff.out, "rayleigh_time_s") / (0.1 * t_r), 1.0, 1e-12);
}

// `dem check` says which force kernel a scene gets (human output and --json): the study's combination is on
// the compiled whitelist, one off it (the restitution normal law with the study's tangential and rolling
// laws) gets the generic one; a misspelt law is refused naming the key, the value and the registry's names.
void expect_rejected(const std::vector<std::string>& args, const std::string& key_path, const std::string& also);

std::string json_string(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": \"";
  const std::size_t at = json.find(quoted);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + quoted.size();
  return json.substr(begin, json.find('"', begin) - begin);
}

TEST(DemCheck, SaysWhichForceKernelTheSceneGets) {
  const std::string base = (fs::path(JANSSEN_SOURCE_DIR) / "study/scenes/cylinder.yaml").string();
  Result r = dem({"check", "--json", base});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_string(r.out, "force_kernel"), "compiled") << r.out;
  EXPECT_EQ(json_string(r.out, "contact_law"), "viscoelastic+mindlin_deresiewicz+rolling_own_omega | cylinder+floor");
  r = dem({"check", "--json", base, "--set", "contact.normal.model=restitution"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_string(r.out, "force_kernel"), "generic") << r.out;
  r = dem({"check", base, "--set", "contact.normal.model=restitution"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("force kernel                 generic"), std::string::npos) << r.out;
  r = dem({"check", base});
  EXPECT_NE(r.out.find("force kernel                 compiled"), std::string::npos) << r.out;
  expect_rejected({"check", base, "--set", "contact.rolling.model=own_omgea"}, "contact.rolling.model",
                  "'own_omgea', expected one of: none, own_omega, relative_omega");
}

// Without sliding friction on particles and walls the tangential model still names the law and picks the kernel
// (docs/scene.md, under container): linear_spring on the frictionless V1 scene is generic,
// mindlin_deresiewicz compiled, with the same bits (LawRegistry.WithoutSlidingFrictionTheTangentialModelPicksTheKernelButNoBit).
// dem check says so on a line of its own, and not where a material has friction.
TEST(DemCheck, SaysThatAFrictionlessScenesTangentialLawGivesNoForce) {
  const std::string v1 = (fs::path(JANSSEN_SOURCE_DIR) / "tests/scenes/v1_elastic_collision.yaml").string();
  const std::string note = "tangential force             none (sliding_friction 0 on particles and walls): the named "
                           "law linear_spring gives no force and changes no result; it only picks the kernel\n";
  Result r = dem({"check", v1, "--set", "contact.tangential.model=linear_spring"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("force kernel                 generic"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(note), std::string::npos) << r.out;
  r = dem({"check", v1});
  EXPECT_NE(r.out.find("force kernel                 compiled"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the named law mindlin_deresiewicz gives no force"), std::string::npos) << r.out;
  r = dem({"check", v1, "--set", "particles.material.sliding_friction=0.3"});  // pair contacts have one
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("tangential force "), std::string::npos) << r.out;
  r = dem({"check", (fs::path(JANSSEN_SOURCE_DIR) / "study/scenes/cylinder.yaml").string()});
  EXPECT_EQ(r.out.find("tangential force "), std::string::npos) << r.out;
}

// Every scene shipped elsewhere in the repository (scenes/, study/scenes/) must pass `dem check`.
TEST(DemCheck, AcceptsTheRepositoryScenes) {
  for (const char* dir : {"scenes", "study/scenes"}) {
    const fs::path root = fs::path(JANSSEN_SOURCE_DIR) / dir;
    if (!fs::exists(root)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (e.path().extension() != ".yaml") continue;
      const Result r = dem({"check", "--quiet", e.path().string()});
      EXPECT_EQ(r.code, 0) << e.path() << "\n" << r.err;
    }
  }
}

// `dem check` says how much a feeding scene feeds, in each way docs/scene.md gives (feeding): a count in a
// number of batches, a count in batches of a size, or batches of a size up to a fill height. A fill-height
// scene was reported as "0 particles in 1000 batches" (its count is 0 and its batches the upper bound).
TEST(DemCheck, SaysHowMuchAFeedingSceneFeeds) {
  const std::string silo = std::string(JANSSEN_SOURCE_DIR) + "/scenes/demo-silo.yaml";  // 3000 in 6 batches
  Result r = dem({"check", silo});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("feeding                      3000 particles in 6 batches\n"), std::string::npos) << r.out;
  r = dem({"check", silo, "--set", "feeding.batches=null", "--set", "feeding.batch_size=700"});
  ASSERT_EQ(r.code, 0) << r.err;
  // 3000 = 4 x 700 + 200: five batches, the last one the remainder.
  EXPECT_NE(r.out.find("3000 particles in 5 batches of 700 (the last 200)\n"), std::string::npos) << r.out;
  r = dem({"check", silo, "--set", "feeding.particles=null", "--set", "feeding.batches=null", "--set",
           "feeding.fill_height=0.05", "--set", "feeding.batch_size=500", "--set", "feeding.max_batches=40"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("batches of 500 particles until the free surface reaches 0.05 m (at most 40 batches)\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("feeding                      0 particles"), std::string::npos) << r.out;
  // One batch is one batch: a batch_size above the count read "3000 particles in 1 batches of 5000 (the last 3000)".
  r = dem({"check", silo, "--set", "feeding.batches=null", "--set", "feeding.batch_size=5000"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3000 particles in 1 batch (feeding.batch_size = 5000 holds them all)\n"), std::string::npos)
      << r.out;
}

// A bad scene: exit code 1, nothing on stdout, and stderr names the key path and the problem.
void expect_rejected(const std::vector<std::string>& args, const std::string& key_path, const std::string& also) {
  const Result r = dem(args);
  EXPECT_EQ(r.code, 1) << args[1] << "\n" << r.err;
  EXPECT_NE(r.err.find("'" + key_path + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(also), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
}

TEST(DemCheck, BadScenesGetExitCodeOneAndNameTheKey) {
  struct Case {
    const char* file;
    const char* key;
    const char* also;
  };
  const Case cases[] = {
      {"unknown_key.yaml", "particles.materail", "unknown key"},
      {"wrong_type.yaml", "time.step", "'small'"},
      {"youngs_modulus_zero.yaml", "particles.material.youngs_modulus", "> 0"},
      {"poisson_out_of_range.yaml", "walls.material.poisson_ratio", "(-1, 0.5)"},
      {"negative_friction.yaml", "particles.material.sliding_friction", ">= 0"},
      {"dt_zero.yaml", "time.step", "> 0"},
      {"particle_outside.yaml", "particles.list[1].position", "cylinder"},
      {"unstable_dt.yaml", "time.step", "stability limit"},
      {"duplicate_key.yaml", "time", "twice"},
      // A non-scalar key aborted the program (YAML::TypedBadConversion, exit 134); a typo with an empty
      // value passed.
      {"non_scalar_key.yaml", "[a]", "unknown key"},
      {"typo_empty_value.yaml", "time.duraton", "unknown key"},
      // A quoted number passed, although docs/scene.md refuses a string where a number is expected.
      {"quoted_number.yaml", "time.step", "quoted"},
      // A listed position outside the periodic box passed and was wrapped into it.
      {"periodic_outside.yaml", "particles.list[0].position", "periodic box"},
      // A rolling friction under rolling model none was read and ignored.
      {"rolling_friction_without_rolling.yaml", "particles.material.rolling_friction", "contact.rolling.model none"},
      // A wall material in a scene without walls (no floor, no cylinder) was read and ignored.
      {"wall_material_without_walls.yaml", "walls.material.sliding_friction", "a scene without walls"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = scene(std::string("bad/") + c.file);
    expect_rejected({"check", path}, c.key, c.also);
    // The error names the file too.
    EXPECT_NE(dem({"check", path}).err.find(c.file), std::string::npos);
  }
  // `dem run` refuses them the same way, before writing anything.
  RunPath out("bad_run");
  expect_rejected({"run", scene("bad/youngs_modulus_zero.yaml"), "--out", out.path}, "particles.material.youngs_modulus",
                  "> 0");
  EXPECT_FALSE(fs::exists(out.path));
  expect_rejected({"run", scene("bad/non_scalar_key.yaml"), "--out", out.path}, "[a]", "unknown key");
  EXPECT_FALSE(fs::exists(out.path));
}

TEST(DemCheck, MissingOrBrokenFilesAndBadOptions) {
  Result r = dem({"check", scene("does_not_exist.yaml")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("does_not_exist.yaml: cannot read the scene file (No such file or directory)"), std::string::npos)
      << r.err;
  // A directory read as nothing and was called "the scene is empty".
  r = dem({"check", kScenes});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(kScenes + ": is a directory, not a scene file"), std::string::npos) << r.err;
  const fs::path broken = fs::current_path() / "broken_scene.yaml";
  std::ofstream(broken) << "time: {step: [1, 2\n";
  r = dem({"check", broken.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("YAML"), std::string::npos) << r.err;
  fs::remove(broken);
  EXPECT_EQ(dem({"frobnicate"}).code, 1);
  EXPECT_EQ(dem({"run", scene("v4_static_overlap.yaml")}).code, 1);  // --out missing
}

// A numeric option out of its range is refused with exit 1 and a message saying what is expected (CLI11's own
// range checks wrote DBL_MAX out in full: "Value -1 not in range 0.000000 to 179769313486231570...").
TEST(DemCheck, BadNumericOptionsSayWhatIsExpected) {
  const std::string any_file = scene("v4_static_overlap.yaml");  // the option is refused before the file is read
  Result r = dem({"profile", any_file, "--slab-height", "-1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--slab-height: got -1, expected a number > 0 (m)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("1797693"), std::string::npos) << r.err;
  r = dem({"run", any_file, "--out", "unused.h5", "--threads", "-2"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--threads: got -2, expected a whole number from 0 to "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("unused.h5"));
  // Far more threads than cores only queue on them: --threads 10000 ran a two-sphere collision for minutes (and
  // libgomp stopped it under a memory limit) where one thread takes a second. The ceiling, max(64, 16 x the
  // processors), is named.
  for (const char* many : {"10000", "100000000000"}) {
    r = dem({"run", any_file, "--out", "unused.h5", "--threads", many});
    EXPECT_EQ(r.code, 1) << many;
    EXPECT_NE(r.err.find(std::string("--threads: got ") + many + ", expected a whole number from 0 to "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("processors here"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists("unused.h5"));
    EXPECT_FALSE(fs::exists("unused.h5.part"));
  }
}

// --threads 0 (the default) takes OMP_NUM_THREADS when it is set; that count was not bounded like an explicit
// --threads, so OMP_NUM_THREADS=10000 queued ten thousand threads on the cores. It is refused now with the same
// bound, naming the variable and its value, before any file is written; an explicit --threads still wins.
TEST(DemCheck, HugeOmpNumThreadsIsRefusedLikeHugeThreads) {
  const std::string any_file = scene("v4_static_overlap.yaml");
  const char* before = std::getenv("OMP_NUM_THREADS");
  const std::string saved = before != nullptr ? before : "";
  const std::string out = (fs::current_path() / "omp_threads_unused.h5").string();
  fs::remove(out);
  setenv("OMP_NUM_THREADS", "10000", 1);
  const Result r = dem({"run", any_file, "--out", out, "--quiet"});
  const Result explicit_threads = dem({"run", any_file, "--out", out, "--threads", "1", "--quiet"});
  if (before != nullptr) setenv("OMP_NUM_THREADS", saved.c_str(), 1);
  else unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--threads 0 takes its count from OMP_NUM_THREADS = '10000': got 10000 threads, expected a "
                       "whole number from 0 to "),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("processors here"), std::string::npos) << r.err;
  EXPECT_EQ(explicit_threads.code, 0) << explicit_threads.err;
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
  fs::remove(fs::path(out).replace_extension(".xdmf"));
}

// DEM_SIMD picks the contact kernel's instruction set (step/contact_batch.hpp); a value that is not one exits 1
// and names the variable, the value and what was expected.
TEST(DemCheck, BadSimdLevelIsRefused) {
  setenv("DEM_SIMD", "sse9", 1);
  const Result r = dem({"check", scene("v4_static_overlap.yaml")});
  unsetenv("DEM_SIMD");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("DEM_SIMD = 'sse9'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected baseline, avx2 or avx512"), std::string::npos) << r.err;
  setenv("DEM_SIMD", "baseline", 1);
  EXPECT_EQ(dem({"check", scene("v4_static_overlap.yaml")}).code, 0);
  unsetenv("DEM_SIMD");
}

// The threading policy's sizes (step/parallel.hpp) likewise: a value that is not a whole number in range exits 1
// naming the variable, the value and what was expected (it aborted on 'abc' and took '-5' as 2^64 - 5).
TEST(DemCheck, BadThreadingSizesAreRefused) {
  const struct {
    const char* name;
    const char* value;
    const char* expected;
  } cases[] = {{"DEM_MIN_PARALLEL_PARTICLES", "abc", "expected a whole number >= 0"},
               {"DEM_MIN_PARALLEL_PARTICLES", "12abc", "expected a whole number >= 0"},
               {"DEM_SWEEP_BLOCK_PARTICLES", "-5", "expected a whole number >= 1"},
               {"DEM_SWEEP_BLOCK_PARTICLES", "0", "expected a whole number >= 1"}};
  for (const auto& c : cases) {
    setenv(c.name, c.value, 1);
    const Result r = dem({"check", scene("v4_static_overlap.yaml")});
    unsetenv(c.name);
    EXPECT_EQ(r.code, 1) << c.name << "=" << c.value;
    EXPECT_NE(r.err.find(std::string(c.name) + " = '" + c.value + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
  setenv("DEM_SWEEP_BLOCK_PARTICLES", "64", 1);
  EXPECT_EQ(dem({"check", scene("v4_static_overlap.yaml")}).code, 0);
  unsetenv("DEM_SWEEP_BLOCK_PARTICLES");
}

TEST(DemCheck, OverridesAreAppliedAndValidated) {
  // --set can rescue a scene ...
  Result r = dem({"check", scene("bad/unstable_dt.yaml"), "--set", "time.allow_unstable=true"});
  EXPECT_EQ(r.code, 0) << r.err;
  // ... or break one, and the error names the overridden key.
  expect_rejected({"check", scene("v4_static_overlap.yaml"), "--set", "particles.material.poisson_ratio=0.7"},
                  "particles.material.poisson_ratio", "(-1, 0.5)");
  expect_rejected({"check", scene("v4_static_overlap.yaml"), "--set", "contact.normal.modle=restitution"},
                  "contact.normal.modle", "unknown key");
  r = dem({"check", scene("v4_static_overlap.yaml"), "--set", "no_equals_sign"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--set"), std::string::npos) << r.err;
  // A changed value shows in the report.
  r = dem({"check", scene("v1_elastic_collision.yaml"), "--set", "time.step=1.0e-6"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("1e-06 s"), std::string::npos) << r.out;
}

// ------------------------------------------------------------------ dem run: V1, V2, V4, V7

// output.sample_times are taken at the nearest whole step (docs/scene.md): 2.1e-5 s and 7.5e-5 s at dt = 3e-6 s
// are steps 7 and 25, though 2.1e-5 / 3e-6 is 6.999999999999999 in floating point. The mutation audit
// (docs/physics.md §13) found the rounding untested: a truncation took steps 6 and 24, one step early.
TEST(DemRun, SampleTimesAreTakenAtTheNearestStep) {
  RunPath out("sample_times");
  h5::File f = run_scene(out, scene("v1_elastic_collision.yaml"),
                         {"--set", "time.step=3e-6", "--set", "output.sample_interval=0", "--set",
                          "output.sample_times=[2.1e-5, 7.5e-5]"});
  const h5::Group samples = f.root().open_group("samples");
  ASSERT_EQ(samples.attribute_int("count"), 2);
  const double expected[] = {7 * 3e-6, 25 * 3e-6};
  for (int k = 0; k < 2; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d", k);
    EXPECT_NEAR(samples.open_group(name).attribute_double("time_s"), expected[k], 1e-3 * 3e-6) << "sample " << k;
  }
}

// Relative speed and contact time from the per-step samples of a two-sphere collision along x.
TEST(DemRun, V1_ElasticCollision) {
  RunPath out("v1");
  h5::File f = run_scene(out, scene("v1_elastic_collision.yaml"));
  const h5::Group samples = f.root().open_group("samples");
  const auto count = static_cast<std::size_t>(samples.attribute_int("count"));
  ASSERT_GT(count, 100u);
  double t_prev = 0, g_prev = 1, t_start = -1, t_end = -1;
  for (std::size_t k = 0; k < count; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", k);
    const h5::Group s = samples.open_group(name);
    const double t = s.attribute_double("time_s");
    const auto x = s.read_doubles("position_m");
    const double g = (row(x, 1) - row(x, 0)).norm() - 2 * kRadius;
    if (k > 0 && t_start < 0 && g_prev > 0 && g <= 0) t_start = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    if (t_start >= 0 && t_end < 0 && g_prev <= 0 && g > 0) t_end = t_prev + (t - t_prev) * (-g_prev) / (g - g_prev);
    t_prev = t, g_prev = g;
  }
  ASSERT_GT(t_start, 0);
  ASSERT_GT(t_end, t_start);
  const dem::Material mat;
  const double k = dem::hertz_constant(dem::mix(mat, mat, mat), kRadius / 2);
  const double tc = dem::hertz_collision_time(sphere_mass() / 2, k, 1.0);
  // dt = t_c/100, interpolated entry and exit: 1e-3 (the library test holds 1e-3 at t_c/200 too;
  // Verlet's phase error grows as dt^2, ~4e-5 here).
  EXPECT_NEAR((t_end - t_start) / tc, 1.0, 1e-3);
  const auto v = f.root().open_group("particles").read_doubles("velocity_m_s");
  EXPECT_NEAR((row(v, 1) - row(v, 0)).x() / 1.0, 1.0, 1e-4);  // eps = 1 (docs/physics.md: 1e-3)
  EXPECT_NEAR(row(v, 0).x() + row(v, 1).x(), 0.0, 1e-15);      // momentum, round-off of 0.5 m/s
  EXPECT_EQ(f.root().attribute_int("steps"), 150);
}

// eps(v) at several speeds, set on the command line, against Mueller-Poeschel (1%, as the library test).
TEST(DemRun, V2_RestitutionAtSeveralSpeeds) {
  const dem::Material mat;
  const double k = dem::hertz_constant(dem::mix(mat, mat, mat), kRadius / 2);
  for (double v : {0.1, 1.0, 3.0}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    RunPath out("v2_" + std::to_string(v));
    std::ostringstream v0, v1;
    v0.precision(17);
    v1.precision(17);
    v0 << "particles.list.0.velocity=[" << v / 2 << ", 0, 0]";
    v1 << "particles.list.1.velocity=[" << -v / 2 << ", 0, 0]";
    h5::File f = run_scene(out, scene("v2_viscoelastic_collision.yaml"), {"--set", v0.str(), "--set", v1.str()});
    const auto vel = f.root().open_group("particles").read_doubles("velocity_m_s");
    const double eps = (row(vel, 1) - row(vel, 0)).x() / v;
    EXPECT_NEAR(eps / dem::test::mueller_poeschel_restitution(v, 2e-5, 1.5, k, sphere_mass() / 2), 1.0, 0.01);
    // The resolved scene stored in the file carries the override.
    EXPECT_NE(f.root().attribute_string("scene_yaml").find("velocity"), std::string::npos);
  }
}

// The settled sphere: overlap (m g / k_H,w)^{2/3} and floor force m g, 1e-6 as the library test (exact
// force balance after ~75 damping times).
TEST(DemRun, V4_StaticOverlap) {
  RunPath out("v4");
  h5::File f = run_scene(out, scene("v4_static_overlap.yaml"));
  const dem::Material mat;
  const double k = dem::hertz_constant(dem::mix(mat, mat, mat), kRadius);
  const double mg = sphere_mass() * 9.81;
  const double expected = std::pow(mg / k, 2.0 / 3.0);
  const auto x = f.root().open_group("particles").read_doubles("position_m");
  EXPECT_NEAR((kRadius - x[2]) / expected, 1.0, 1e-6);
  const h5::Group c = f.root().open_group("contacts");
  const auto j = c.read_ints("j");
  const auto fn = c.read_doubles("normal_force_N");
  const auto overlap = c.read_doubles("overlap_m");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0], -1);  // the floor
  EXPECT_NEAR(fn[0] / mg, 1.0, 1e-6);
  EXPECT_NEAR(overlap[0] / expected, 1.0, 1e-6);
}

// dt = 4e-5 s is 0.463 Rayleigh times of the paper's material: below the stability limit (0.97 T_R), so accepted,
// but above 0.3 T_R. dem check warned and dem run, which a user may run without dem check, said nothing; both warn
// now, with exit 0.
TEST(DemRun, StepAboveThreeTenthsOfTheRayleighTimeIsWarnedByRunAndCheck) {
  RunPath out("coarse_step");
  const std::vector<std::string> set = {"--set", "time.step=4e-5", "--set", "time.duration=0.001"};
  std::vector<std::string> run = {"run", scene("v4_static_overlap.yaml"), "--out", out.path, "--quiet", "--no-xdmf"};
  run.insert(run.end(), set.begin(), set.end());
  std::vector<std::string> check = {"check", scene("v4_static_overlap.yaml"), "--quiet"};
  check.insert(check.end(), set.begin(), set.end());
  for (const auto& args : {run, check}) {
    SCOPED_TRACE(args[0]);
    const Result r = dem(args);
    EXPECT_EQ(r.code, 0) << r.err;
    // Both with the program's name, as their errors: dem check's warnings began "warning:" alone.
    EXPECT_EQ(r.err.rfind("dem: warning: time.step = 4e-05 s is 0.463", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("above 0.3 T_R contacts are poorly resolved"), std::string::npos) << r.err;
  }
  const Result fine = dem({"check", scene("v4_static_overlap.yaml"), "--quiet"});
  EXPECT_EQ(fine.code, 0) << fine.err;
  EXPECT_EQ(fine.err.find("Rayleigh times"), std::string::npos) << fine.err;
}

// Slide to roll from the samples: the slip v_x - R w_y falls linearly while sliding; a straight-line fit
// over the samples with slip > 0.1 v0 extrapolated to zero gives t*, and the mean speed over the last third
// of the run the rolling speed (5/7) v0. Tolerances 0.5% and 0.2% as the library test (samples every
// 1e-4 s replace the per-step record; the fit uses only the linear part).
TEST(DemRun, V7_SlideToRoll) {
  RunPath out("v7");
  h5::File f = run_scene(out, scene("v7_slide_to_roll.yaml"));
  const double v0 = 0.1, mu = 0.3, g = 9.81;
  const h5::Group samples = f.root().open_group("samples");
  const auto count = static_cast<std::size_t>(samples.attribute_int("count"));
  std::vector<double> t_fit, u_fit;
  double sum_v = 0;
  int n_roll = 0;
  double t_last = 0;
  for (std::size_t k = 0; k < count; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", k);
    const h5::Group s = samples.open_group(name);
    const double t = s.attribute_double("time_s");
    const auto v = s.read_doubles("velocity_m_s");
    const auto w = s.read_doubles("angular_velocity_rad_s");
    const double slip = v[0] - kRadius * w[1];
    if (slip > 0.1 * v0) t_fit.push_back(t), u_fit.push_back(slip);
    if (t > 0.02) sum_v += v[0], ++n_roll;
    t_last = t;
  }
  ASSERT_GT(t_fit.size(), 10u);
  ASSERT_GT(n_roll, 10);
  EXPECT_NEAR(t_last, 0.03, 1.1e-4);  // samples every 6 steps (1.014e-4 s)
  double mt = 0, mu_ = 0;
  for (std::size_t k = 0; k < t_fit.size(); ++k) mt += t_fit[k], mu_ += u_fit[k];
  mt /= static_cast<double>(t_fit.size());
  mu_ /= static_cast<double>(t_fit.size());
  double num = 0, den = 0;
  for (std::size_t k = 0; k < t_fit.size(); ++k) num += (t_fit[k] - mt) * (u_fit[k] - mu_), den += (t_fit[k] - mt) * (t_fit[k] - mt);
  const double slope = num / den;
  const double t_star = mt - mu_ / slope;
  EXPECT_NEAR(slope / (-3.5 * mu * g), 1.0, 1e-3);  // d(slip)/dt = -(7/2) mu g while sliding
  EXPECT_NEAR(t_star / (2 * v0 / (7 * mu * g)), 1.0, 5e-3);
  EXPECT_NEAR(sum_v / n_roll / (5.0 / 7.0 * v0), 1.0, 2e-3);
}

// ------------------------------------------------------------------ threads

// A cloud of 216 spheres dropped into a cylinder (walls, friction, rolling friction, many rebuilds), run
// with 1 and 2 threads: every dataset of /particles and /contacts must be bitwise identical. (Not more
// spheres: the resolved scene is stored as one HDF5 attribute, which run_file.cpp cannot write beyond
// 64 KiB, ~300 listed particles.) So few particles would run serially with any thread count: the
// environment lowers the threading threshold to 1 and the force sweep's block to 32 particles (7 blocks),
// so that both threads share every loop and the sweep's second pass (reverse pairs from earlier blocks) runs.
TEST(DemRun, OneAndTwoThreadsWriteIdenticalFiles) {
  struct Threaded {
    Threaded() {
      setenv("DEM_MIN_PARALLEL_PARTICLES", "1", 1);
      setenv("DEM_SWEEP_BLOCK_PARTICLES", "32", 1);
    }
    ~Threaded() {
      unsetenv("DEM_MIN_PARALLEL_PARTICLES");
      unsetenv("DEM_SWEEP_BLOCK_PARTICLES");
    }
  } threaded;
  const fs::path scene_path = fs::current_path() / "thread_cloud.yaml";
  {
    std::ofstream s(scene_path);
    s.precision(17);
    s << "# generated by test_program.cpp\n"
         "time: {step: 5.0e-6, duration: 0.002}\n"
         "container: {floor: true, side: cylinder, diameter: 0.018}\n"
         "particles:\n  list:\n";
    std::mt19937_64 rng(5);
    std::normal_distribution<double> gauss(0, 0.3);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        for (int c = 0; c < 6; ++c) {
          const double x = 2.15e-3 * (a - 2.5), y = 2.15e-3 * (b - 2.5), z = 2e-3 + 2.15e-3 * c;
          s << "    - {position: [" << x << ", " << y << ", " << z << "], velocity: [" << gauss(rng) << ", "
            << gauss(rng) << ", " << gauss(rng) << "]}\n";
        }
  }
  RunPath one("threads_1"), two("threads_2");
  h5::File f1 = run_scene(one, scene_path.string(), {"--threads", "1"});
  h5::File f2 = run_scene(two, scene_path.string(), {"--threads", "2"});
  EXPECT_EQ(f1.root().attribute_int("threads"), 1);
  EXPECT_EQ(f2.root().attribute_int("threads"), 2);
  const h5::Group c1 = f1.root().open_group("contacts");
  EXPECT_GT(c1.read_ints("i").size(), 20u);  // contacts exist in the final state (31 when written)
  for (const char* group : {"particles", "contacts"}) {
    const h5::Group a = f1.root().open_group(group), b = f2.root().open_group(group);
    ASSERT_EQ(a.children(), b.children());
    for (const auto& name : a.children()) {
      SCOPED_TRACE(std::string(group) + "/" + name);
      std::vector<double> da, db;
      try {
        da = a.read_doubles(name);
        db = b.read_doubles(name);
      } catch (const h5::Error&) {  // integer datasets (indices, flags)
        EXPECT_EQ(a.read_ints(name), b.read_ints(name));
        continue;
      }
      ASSERT_EQ(da.size(), db.size());
      EXPECT_EQ(std::memcmp(da.data(), db.data(), da.size() * sizeof(double)), 0);
    }
  }
  fs::remove(scene_path);
}

// `dem run --out` naming the scene file itself (any spelling, a link) replaced the scene with the run (exit 0),
// and naming an empty directory removed the directory and wrote the run in its place (exit 0; a full one gave
// "filesystem error: cannot remove: Directory not empty"). Both are refused before any work, naming --out, its
// value and what was expected, and leave what was there as it was.
TEST(DemRun, OutNamingTheSceneOrADirectoryIsRefused) {
  const fs::path scene_copy = fs::current_path() / "run_out_scene.yaml";
  fs::copy_file(scene("v1_elastic_collision.yaml"), scene_copy, fs::copy_options::overwrite_existing);
  const std::string before = read_text(scene_copy.string());
  const fs::path link = fs::current_path() / "run_out_scene_link.yaml";
  fs::remove(link);
  fs::create_symlink(scene_copy, link);
  for (const std::string& spelling : {scene_copy.string(), "./" + scene_copy.filename().string(), link.string()}) {
    SCOPED_TRACE(spelling);
    const Result r = dem({"run", scene_copy.string(), "--out", spelling, "--quiet"});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("--out " + spelling + " is the scene file " + scene_copy.string() + " itself"), std::string::npos)
        << r.err;
    EXPECT_EQ(read_text(scene_copy.string()), before) << "the scene was changed";
  }
  const fs::path dir = fs::current_path() / "run_out_directory";
  fs::remove_all(dir);
  fs::create_directory(dir);
  const Result r = dem({"run", scene_copy.string(), "--out", dir.string(), "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--out " + dir.string() + " is a directory; expected the path of the run file"), std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_directory(dir));
  fs::remove_all(dir);
  fs::remove(link);
  fs::remove(scene_copy);
}

// `--out ''` ran the whole scene, wrote it as the hidden file .part (a feeding scene its checkpoint as .ckpt too) in
// the working directory and failed only at the end ("cannot rename .part to : ..."); `--out new/`, a directory
// that does not exist, failed as "cannot create file new/.part". Both name no file: refused before any work.
TEST(DemRun, OutNamingNoFileIsRefused) {
  fs::remove(".part");
  fs::remove(".ckpt");
  const fs::path missing_dir = fs::current_path() / "run_out_no_such_dir";
  fs::remove_all(missing_dir);
  for (const std::string& out : {std::string(), missing_dir.string() + "/"}) {
    SCOPED_TRACE("--out '" + out + "'");
    const Result r = dem({"run", scene("v4_static_overlap.yaml"), "--out", out, "--quiet", "--no-xdmf"});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("--out '" + out + "' names no file (" +
                         (out.empty() ? "it is empty" : "it ends with a directory separator") +
                         "); expected the path of the run file to write, e.g. " + (fs::path(out) / "run.h5").string()),
              std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(".part"));
  EXPECT_FALSE(fs::exists(".ckpt"));
  EXPECT_FALSE(fs::exists(missing_dir));
}

// ------------------------------------------------------------------ dem profile

// A plain run with a final packing and a cross-section: the V4 sphere resting on the floor of a cylinder.
void run_plain_cylinder(const RunPath& out) {
  run_scene(out, scene("v4_static_overlap.yaml"),
            {"--set", "container.side=cylinder", "--set", "container.diameter=0.01", "--set", "time.duration=0.01"});
}

std::string root_string(const std::string& path, const std::string& name) {
  const h5::File f(path, h5::Mode::Read);
  return f.root().attribute_string(name);
}

// Runs `dem ARGS` with writes past `limit_bytes` failing (EFBIG, as on a full disk; SIGXFSZ ignored).
Result dem_with_file_size_limit(const std::vector<std::string>& args, rlim_t limit_bytes) {
  rlimit saved{};
  getrlimit(RLIMIT_FSIZE, &saved);
  rlimit limited = saved;
  limited.rlim_cur = limit_bytes;
  auto* const previous = std::signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &limited);
  const Result r = dem(args);
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  return r;
}

// `--out` naming the run itself replaced the run with its profile (exit 0, /particles, /contacts and the scene
// gone) unless the path strings were equal. Every spelling is refused now, and the run is left as it was.
TEST(DemProfile, OutNamingTheRunItselfIsRefused) {
  RunPath run("profile_self");
  run_plain_cylinder(run);
  const std::string before = read_text(run.path);
  const fs::path link = fs::current_path() / "profile_self_link.h5";
  fs::remove(link);
  fs::create_symlink(run.path, link);
  const std::string name = fs::path(run.path).filename().string();
  for (const std::string& spelling : {run.path, "./" + name, (fs::current_path() / "." / name).string(), link.string()}) {
    SCOPED_TRACE(spelling);
    const Result r = dem({"profile", run.path, "--out", spelling, "--quiet"});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("is the run file " + run.path + " itself"), std::string::npos) << r.err;
    EXPECT_EQ(read_text(run.path), before) << "the run file was changed";
  }
  fs::remove(link);
  // Another finished run is not replaced by a profile either.
  RunPath other("profile_other_run");
  run_plain_cylinder(other);
  const std::string other_before = read_text(other.path);
  const Result r = dem({"profile", run.path, "--out", other.path, "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("is a run file (kind 'run')"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(other.path), other_before);
}

// `dem profile --out` naming an empty directory removed it and wrote the profile in its place (exit 0).
TEST(DemProfile, OutNamingADirectoryIsRefused) {
  RunPath run("profile_dir_source");
  run_plain_cylinder(run);
  const fs::path dir = fs::current_path() / "profile_out_directory";
  fs::remove_all(dir);
  fs::create_directory(dir);
  const Result r = dem({"profile", run.path, "--out", dir.string(), "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--out " + dir.string() + " is a directory; expected the path of the profile file"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_directory(dir));
  fs::remove_all(dir);
}

// `dem profile --out` naming an existing file that is not HDF5 (notes.txt) overwrote it with exit 0 (taken for
// "nothing of value"); so did one naming an HDF5 file dem did not write (refused, but as "a run file"). Both are
// refused now, naming --out, its value and what was expected, and left as they were; an earlier profile file of
// dem's is replaced (docs/run-file.md, "The profile file").
TEST(DemProfile, OutNamingAFileDemDidNotWriteIsRefused) {
  RunPath run("profile_foreign_source"), prof("profile_foreign_out");
  run_plain_cylinder(run);
  const std::string notes = (fs::current_path() / "profile_notes.txt").string();
  std::ofstream(notes, std::ios::binary | std::ios::trunc) << "my notes\n";
  Result r = dem({"profile", run.path, "--out", notes, "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--out " + notes + " is an existing file that cannot be read as HDF5 ("), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("expected a new path or a profile file written by dem profile --out"), std::string::npos)
      << r.err;
  EXPECT_EQ(read_text(notes), "my notes\n") << "the file at --out was changed";
  EXPECT_FALSE(fs::exists(notes + ".part"));
  fs::remove(notes);

  const std::string foreign = (fs::current_path() / "profile_foreign.h5").string();
  {
    h5::File f(foreign, h5::Mode::Truncate);
    f.root().set_attribute("owner", "someone else");
    f.close();
  }
  const std::string foreign_before = read_text(foreign);
  r = dem({"profile", run.path, "--out", foreign, "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--out " + foreign + " is an existing HDF5 file that dem did not write"), std::string::npos)
      << r.err;
  EXPECT_EQ(read_text(foreign), foreign_before);
  fs::remove(foreign);

  // An earlier profile file is replaced, as documented.
  r = dem({"profile", run.path, "--out", prof.path, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string first = read_text(prof.path);
  r = dem({"profile", run.path, "--slab-height", "2e-05", "--out", prof.path, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_text(prof.path), first) << "the earlier profile file was not replaced";
  EXPECT_EQ(root_string(prof.path, "kind"), "profile");
}

// The profile file says what it is (kind "profile"; the run file kind "run"), is complete when it appears under
// its name (written as OUT.part, renamed), and a failed write leaves nothing at OUT (it was written in place,
// status "finished" first). dem profile refuses it as a run, naming the run it came from.
TEST(DemProfile, ProfileFileIsMarkedAndAppearsOnlyWhenComplete) {
  RunPath run("profile_source"), prof("profile_out");
  run_plain_cylinder(run);
  EXPECT_EQ(root_string(run.path, "kind"), "run");
  Result r = dem({"profile", run.path, "--out", prof.path});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("branch assignment (/profile/branch"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(prof.path + ".part"));
  EXPECT_EQ(root_string(prof.path, "kind"), "profile");
  EXPECT_EQ(root_string(prof.path, "status"), "finished");
  EXPECT_EQ(root_string(prof.path, "source_run"), run.path);
  {
    const h5::File f(prof.path, h5::Mode::Read);
    const h5::Group stats = f.root().open_group("statistics");
    EXPECT_EQ(stats.dataset_attribute_string("bin_edges", "unit"), "1");
    const h5::Group floor = stats.open_group("floor");
    EXPECT_EQ(floor.dataset_attribute_string("pdf", "unit"), "1");
    EXPECT_EQ(floor.attribute_int("count"), 1);
    EXPECT_EQ(floor.attribute_int("underflow") + floor.attribute_int("overflow"), 0);  // f = <f>: inside
  }
  r = dem({"profile", prof.path, "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(prof.path + ": is a profile file written by dem profile --out, not a run file"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(source_run: " + run.path + ")"), std::string::npos) << r.err;
  // A write that fails (a full disk) after the file is created: exit 1, nothing at OUT, no OUT.part.
  RunPath failed("profile_failed");
  r = dem_with_file_size_limit({"profile", run.path, "--out", failed.path, "--quiet"}, 4096);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(failed.path)) << "a failed profile left a file at its final path";
  EXPECT_FALSE(fs::exists(failed.path + ".part"));
}

// `dem profile RUN` (no --out) updates the run's /profile and /statistics. It wrote into the run itself, so a
// failed write left a run that says "finished" with half its profile; now it works on a copy renamed over the
// run when complete: a failure leaves the run byte for byte as it was.
TEST(DemProfile, FailedInPlaceUpdateLeavesTheRunAsItWas) {
  RunPath run("profile_in_place");
  run_plain_cylinder(run);
  const std::string before = read_text(run.path);
  const auto size = static_cast<rlim_t>(fs::file_size(run.path));
  Result r = dem_with_file_size_limit({"profile", run.path, "--quiet"}, size + 2048);  // the copy fits, the profile not
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(read_text(run.path), before) << "a failed in-place update changed the run";
  EXPECT_FALSE(fs::exists(run.path + ".profile.part"));
  r = dem({"profile", run.path, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(run.path + ".profile.part"));
  const h5::File f(run.path, h5::Mode::Read);
  EXPECT_EQ(f.root().attribute_string("status"), "finished");
  EXPECT_EQ(f.root().attribute_string("kind"), "run");
  EXPECT_TRUE(f.root().has("profile/branch"));
  EXPECT_TRUE(f.root().has("particles") && f.root().has("contacts") && f.root().has_attribute("scene_yaml"));
  // Through a link: the run it names is updated, and the link stays a link.
  const fs::path link = fs::current_path() / "profile_in_place_link.h5";
  fs::remove(link);
  fs::create_symlink(run.path, link);
  r = dem({"profile", link.string(), "--slab-height", "0.002", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_text(link), read_text(run.path));
  {
    const h5::File g(run.path, h5::Mode::Read);
    EXPECT_EQ(g.root().open_group("profile").open_group("branch").attribute_double("slab_height_m"), 0.002);
  }
  fs::remove(link);
}

// A slab height below d/100 (here 1e-9 m, a unit slip for 1 mm) is refused with exit 1 naming the option, the
// value and the bound: it was accepted, and its ~1e6 slabs per mm of packing would have taken tens of GB for a
// study fill. The bound itself (d/100 = 20 um for the run's d = 2 mm) is accepted. The run is left as it was.
TEST(DemProfile, SlabHeightBelowAHundredthOfTheDiameterIsRefused) {
  RunPath run("profile_thin_slabs"), prof("profile_thin_slabs_out");
  run_plain_cylinder(run);
  const std::string before = read_text(run.path);
  Result r = dem({"profile", run.path, "--slab-height", "1e-9", "--out", prof.path});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--slab-height: got 1e-09 m, expected a height >= the particle diameter / 100 = 2e-05 m"),
            std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(prof.path));
  EXPECT_EQ(read_text(run.path), before);
  r = dem({"profile", run.path, "--slab-height", "2e-05", "--out", prof.path, "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
}

// A slab taller than the packing (the V4 sphere: free surface about 2 mm above the floor) gives a profile with no
// slab wholly below the surface, averaged over empty space: warned about, naming the option or the scene key, with
// exit 0 (--slab-height 1 on a 5.6 cm fill printed one slab at depth -0.44 m with phi = 0.03 and no word). A slab
// below the surface height is not warned about.
TEST(DemProfile, SlabTallerThanThePackingIsWarned) {
  RunPath run("profile_tall_slab"), prof("profile_tall_slab_out");
  run_plain_cylinder(run);
  Result r = dem({"profile", run.path, "--slab-height", "0.5", "--out", prof.path, "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dem: warning: --slab-height = 0.5 m is taller than the packing (free surface at "),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no slab lies wholly below the surface"), std::string::npos) << r.err;
  r = dem({"profile", run.path, "--quiet"});  // the scene's measure.slab_height, 6 mm: taller than one sphere
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dem: warning: measure.slab_height = 0.006 m is taller than the packing"), std::string::npos)
      << r.err;
  r = dem({"profile", run.path, "--slab-height", "0.0005", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("taller than the packing"), std::string::npos) << r.err;
}

// Without a side wall the cross-section is 0: the profile was inf and NaN, with exit 0.
TEST(DemProfile, ContainerWithoutCrossSectionIsRefused) {
  RunPath run("profile_no_side"), prof("profile_no_side_out");
  run_scene(run, scene("v4_static_overlap.yaml"), {"--set", "time.duration=0.01"});
  const Result r = dem({"profile", run.path, "--out", prof.path});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no side wall (container.side: none), so its cross-section is 0 m^2"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(prof.path));
}

// The slabs are cut upward from z = 0: a box periodic in z (particles in [-Lz/2, Lz/2)) and a floor-less run
// with particles below z = 0 had those particles left out of every slab, and the profile printed with exit 0
// (three spheres at rest, two below z = 0: phi counted only the third). Both are refused now, naming why.
TEST(DemProfile, ParticlesBelowTheFloorPlaneAreRefusedNotLeftOut) {
  const fs::path scene_path = fs::current_path() / "profile_below_floor.yaml";
  {
    std::ofstream s(scene_path);
    s << "gravity: [0, 0, 0]\n"
         "time: {duration: 1.0e-4}\n"
         "container: {floor: false, side: periodic, box: [0.01, 0.01], period_z: 0.01}\n"
         "particles:\n  list:\n"
         "    - {position: [0, 0, -0.003]}\n"
         "    - {position: [0, 0, 0.003]}\n"
         "    - {position: [0.003, 0, -0.004]}\n";
  }
  {
    RunPath run("profile_periodic_z"), prof("profile_periodic_z_out");
    run_scene(run, scene_path.string());
    const Result r = dem({"profile", run.path, "--out", prof.path});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("periodic in z (container.period_z = 0.01 m)"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(prof.path));
  }
  {
    RunPath run("profile_no_floor"), prof("profile_no_floor_out");
    run_scene(run, scene_path.string(), {"--set", "container.period_z=0"});
    const Result r = dem({"profile", run.path, "--out", prof.path});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("2 of the 3 particles lie below z = 0 (the lowest, particle "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("container.floor is false"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(prof.path));
  }
  fs::remove(scene_path);
}

// A blown-up run: resuming repeats the same steps (bitwise) and fails again, so the advice is a smaller step.
// A run file of another schema version (docs/run-file.md: the reader takes version 1 only) is refused with exit 1
// naming the file, the version found and the one expected, and left as it was: read as version 1, its datasets
// would be taken for ones they may not be.
TEST(DemProfile, ARunFileOfAnotherSchemaVersionIsRefusedNamingIt) {
  RunPath run("profile_other_schema");
  run_plain_cylinder(run);
  {
    h5::File f(run.path, h5::Mode::ReadWrite);
    f.root().set_attribute("schema_version", static_cast<std::int64_t>(2));
  }
  const std::string before = read_text(run.path);
  const Result r = dem({"profile", run.path, "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(run.path + ": run-file schema_version 2, expected 1"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(run.path), before) << "a refused profile changed the run";
}

TEST(DemProfile, FailedRunAdvisesASmallerTimeStepNotResume) {
  const fs::path scene_path = fs::current_path() / "profile_blow_up.yaml";
  {
    std::ofstream s(scene_path);
    s << "time: {step: 8.6e-4, duration: 0.2, allow_unstable: true}\n"  // 10 Rayleigh times
         "container: {floor: true, side: cylinder, diameter: 0.02}\n"
         "particles:\n  list:\n"
         "    - {position: [-0.0015, 0, 0.00101], velocity: [1.0, 0, 0]}\n"
         "    - {position: [0.0015, 0, 0.00101], velocity: [-1.0, 0, 0]}\n";
  }
  RunPath run("profile_blow_up");
  const Result blown = dem({"run", scene_path.string(), "--out", run.path, "--quiet"});
  ASSERT_EQ(blown.code, 2) << blown.err;
  const std::string part = run.path + ".part";
  const Result r = dem({"profile", part, "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("it failed (particle "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dem run --resume cannot help"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("from the start with a smaller time step (time.step, below the stability limit of dt that "
                       "dem check SCENE prints)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("resume it with"), std::string::npos) << r.err;
  fs::remove(part);
  fs::remove(scene_path);
}

}  // namespace
