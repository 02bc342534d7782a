// Helpers of the feeding-protocol tests (tests/protocol): run the built `dem` program, cache a run between
// the test processes of one binary, read run files back (through src/h5 and the engine's own reader), and
// compare datasets bitwise.
//
// Why a cache: gtest_discover_tests runs every test in its own process, so a GTest SetUpTestSuite would
// repeat a simulation per test. `cached_run` keeps a finished run file in the build tree under a name derived
// from the full command (arguments, scene file contents, and the dem binary's size and time stamp), and
// serialises concurrent test processes (ctest -j) with flock, so each distinct simulation runs once per build.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <hdf5.h>

#include "h5file.hpp"
#include "io/run_file.hpp"
#include "observe/snapshot.hpp"
#include "scene/scene.hpp"

namespace protocol_test {

namespace fs = std::filesystem;

inline const std::string kDem = DEM_EXE;
inline const std::string kSource = JANSSEN_SOURCE_DIR;

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int code = -1;  // exit status, or -signal when killed
  std::string out, err;
};

// Starts `dem ARGS` with stdout/stderr redirected to files; returns the child's pid.
inline pid_t spawn_dem(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo >= 0) ::dup2(fo, 1);
    if (fe >= 0) ::dup2(fe, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kDem.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(kDem.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

inline int wait_code(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1000;
}

// Runs `dem ARGS` to the end, capturing exit code, stdout and stderr.
inline Result run_dem(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out = fs::temp_directory_path() / ("dem_protocol_out_" + tag);
  const fs::path err = fs::temp_directory_path() / ("dem_protocol_err_" + tag);
  Result r;
  r.code = wait_code(spawn_dem(args, out, err));
  r.out = read_text(out);
  r.err = read_text(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// The dem binary's identity for the cache key: a rebuilt engine invalidates every cached run.
inline std::string binary_stamp() {
  struct stat st {};
  if (::stat(kDem.c_str(), &st) != 0) return "missing";
  return std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}

inline std::string status_of(const std::string& path) {
  try {
    const h5::File f(path, h5::Mode::Read);
    const h5::Group root = f.root();
    return root.has_attribute("status") ? root.attribute_string("status") : "";
  } catch (const h5::Error&) {
    return "";
  }
}

// `dem run SCENE --out <cache>/NAME-<key>.h5 --threads 1 --quiet ARGS...`, run once per distinct command and
// dem build; returns the path of the finished run file. Throws (with dem's stderr) if the run fails.
inline std::string cached_run(const std::string& name, const std::string& scene, const std::vector<std::string>& args) {
  std::string key = binary_stamp() + "\n" + read_text(scene);
  for (const auto& a : args) key += "\n" + a;
  const fs::path dir = fs::current_path() / "protocol_runs";
  fs::create_directories(dir);
  std::ostringstream hex;
  hex << std::hex << std::hash<std::string>{}(key);
  const std::string path = (dir / (name + "-" + hex.str() + ".h5")).string();
  const std::string lock_path = path + ".lock";
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT, 0644);
  if (lock < 0) throw std::runtime_error("cannot open " + lock_path);
  ::flock(lock, LOCK_EX);
  std::string failure;
  if (status_of(path) != "finished") {
    // Runs of the same name made by an older dem build are stale: remove them (they only take disk space).
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      if (f.rfind(name + "-", 0) == 0 && e.path().extension() == ".h5" && e.path().string() != path) fs::remove(e.path());
    }
    std::vector<std::string> full = {"run", scene, "--out", path, "--threads", "1", "--quiet"};
    full.insert(full.end(), args.begin(), args.end());
    const Result r = run_dem(full);
    if (r.code != 0 || status_of(path) != "finished")
      failure = "dem run for " + name + " failed (exit " + std::to_string(r.code) + "): " + r.err;
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  if (!failure.empty()) throw std::runtime_error(failure);
  return path;
}

// Overrides "--set key=value" as a flat argument list.
inline std::vector<std::string> sets(const std::vector<std::string>& assignments) {
  std::vector<std::string> v;
  for (const auto& a : assignments) {
    v.push_back("--set");
    v.push_back(a);
  }
  return v;
}

// The scene a run file stores (resolved YAML) and its final packing as the observers see it.
struct RunData {
  dem::Scene scene;
  dem::Snapshot snapshot;
  std::vector<double> mass;  // per particle (kg)
};

inline RunData read_run(const std::string& path) {
  RunData r;
  const h5::File f(path, h5::Mode::Read);
  r.scene = dem::parse_scene(YAML::Load(f.root().attribute_string("scene_yaml")));
  r.snapshot = dem::read_snapshot(f, r.scene);
  r.mass = f.root().open_group("particles").read_doubles("mass_kg");
  return r;
}

inline std::vector<double> read_doubles(const std::string& path, const std::string& group, const std::string& name) {
  const h5::File f(path, h5::Mode::Read);
  return f.root().open_group(group).read_doubles(name);
}
inline std::vector<std::int64_t> read_ints(const std::string& path, const std::string& group, const std::string& name) {
  const h5::File f(path, h5::Mode::Read);
  return f.root().open_group(group).read_ints(name);
}

// ---------------------------------------------------------------- bitwise comparison
// Every dataset under a group, recursively, as raw bytes in its file type (so doubles compare bit for bit).
struct RawDataset {
  std::string type;  // class and size, e.g. "1:8" for a 64-bit float
  std::vector<hsize_t> dims;
  std::vector<unsigned char> bytes;
};

inline void collect_datasets(hid_t group, const std::string& prefix, std::map<std::string, RawDataset>& out) {
  std::vector<std::string> names;
  auto cb = [](hid_t, const char* n, const H5L_info_t*, void* op) -> herr_t {
    static_cast<std::vector<std::string>*>(op)->emplace_back(n);
    return 0;
  };
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, cb, &names);
  for (const auto& n : names) {
    H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
    H5Oget_info_by_name3(group, n.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT);
#else
    H5Oget_info_by_name(group, n.c_str(), &info, H5P_DEFAULT);
#endif
    const std::string path = prefix + "/" + n;
    if (info.type == H5O_TYPE_GROUP) {
      const hid_t g = H5Gopen2(group, n.c_str(), H5P_DEFAULT);
      collect_datasets(g, path, out);
      H5Gclose(g);
    } else if (info.type == H5O_TYPE_DATASET) {
      const hid_t d = H5Dopen2(group, n.c_str(), H5P_DEFAULT);
      const hid_t t = H5Dget_type(d);
      const hid_t s = H5Dget_space(d);
      RawDataset r;
      r.type = std::to_string(static_cast<int>(H5Tget_class(t))) + ":" + std::to_string(H5Tget_size(t));
      r.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
      H5Sget_simple_extent_dims(s, r.dims.data(), nullptr);
      r.bytes.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)) * H5Tget_size(t));
      if (!r.bytes.empty()) H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.bytes.data());
      H5Sclose(s);
      H5Tclose(t);
      H5Dclose(d);
      out[path] = std::move(r);
    }
  }
}

// Datasets of `group` (e.g. "/batches") in a run file, keyed by their path.
inline std::map<std::string, RawDataset> datasets(const std::string& file, const std::string& group) {
  std::map<std::string, RawDataset> out;
  const h5::File f(file, h5::Mode::Read);
  const h5::Group root = f.root();
  if (!root.has(group.substr(1))) return out;
  const h5::Group g = root.open_group(group.substr(1));
  collect_datasets(g.id(), group, out);
  return out;
}

// Paths whose bytes, type or shape differ between two files (missing on either side counts).
inline std::vector<std::string> differing_datasets(const std::string& a, const std::string& b, const std::string& group) {
  const auto da = datasets(a, group), db = datasets(b, group);
  std::vector<std::string> diff;
  for (const auto& [name, ra] : da) {
    const auto it = db.find(name);
    if (it == db.end()) {
      diff.push_back(name + " (only in the first)");
    } else if (ra.type != it->second.type || ra.dims != it->second.dims || ra.bytes != it->second.bytes) {
      diff.push_back(name);
    }
  }
  for (const auto& [name, rb] : db)
    if (!da.count(name)) diff.push_back(name + " (only in the second)");
  return diff;
}

}  // namespace protocol_test

namespace protocol_test {

// "At rest" in the sense of docs/physics.md §4: kinetic energy below 1e-6 N m g d (the settle criterion's
// kinetic_energy is per particle, in m g d) and the bottom force constant to 1e-4 over 1000 steps
// (window = 1000 dt = 1000 x 1.69e-5 s).
// "At rest" for the balance tests (docs/physics.md §4: bottom force constant to 1e-4 over 1000 steps), with the
// kinetic energy taken down to 1e-8 m g d per particle instead of docs/physics.md's 1e-6. Why: the balances
// (V10, V11) hold up to the packing's net inertia sum(m a), and the floor-force criterion does not see a
// vibration that the side wall carries. A coherent vertical mode of angular frequency w with momentum
// |P| <= M sqrt(2 eps g d) (all the kinetic energy in it) gives |sum m a| / (M g) <= w sqrt(2 eps d / g).
// For the test silo (D = 8 d, about 40 d of packing) the quarter-wave mode is near 55 Hz (sound speed
// ~18 m/s at 1 kPa for E = 1e7 Pa), so eps = 1e-6 would allow 0.7 % and eps = 1e-8 allows 0.07 %, inside
// the tests' 0.1 %. Seen: with 1e-6 one realisation of the cylinder run left 0.16 % in its first batch; with
// 1e-8 the largest residual over four seeds was 0.025 %, for about 3 % more settling time.
inline std::vector<std::string> at_rest_settle() {
  return {"feeding.settle.kinetic_energy=1e-8", "feeding.settle.force_tolerance=1e-4", "feeding.settle.window=0.0169"};
}

inline std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The paper's periodic validation box (study/scenes/periodic.yaml) scaled down: 10 d x 10 d, 1200 spheres in
// 3 batches (a pile of about 10 d), settled to rest. About 15 s of CPU.
inline const std::string kPeriodicScene = kSource + "/study/scenes/periodic.yaml";
inline std::vector<std::string> periodic_overrides() {
  return sets(concat({"container.box=[0.02,0.02]", "feeding.particles=1200", "feeding.batches=3"}, at_rest_settle()));
}
inline std::string periodic_run() { return cached_run("periodic-small", kPeriodicScene, periodic_overrides()); }

// The paper's silo (study/scenes/cylinder.yaml) scaled down to a small silo: D = 8 d, 2400 spheres in 5
// batches (a fill of about 45 d = 5.6 D, several Janssen lengths), settled to rest. About 30 s of CPU.
inline const std::string kCylinderScene = kSource + "/study/scenes/cylinder.yaml";
inline std::vector<std::string> cylinder_overrides() {
  return sets(concat({"container.diameter=0.016", "feeding.particles=2400", "feeding.batches=5"}, at_rest_settle()));
}
inline std::string cylinder_run() { return cached_run("cylinder-small", kCylinderScene, cylinder_overrides()); }
// The same small silo with polydisperse spheres: diameters uniform in d (1 +- 0.3) (particles.diameter_spread).
inline std::string polydisperse_cylinder_run() {
  return cached_run("cylinder-small-poly", kCylinderScene,
                    concat(cylinder_overrides(), sets({"particles.diameter_spread=0.3"})));
}

}  // namespace protocol_test
