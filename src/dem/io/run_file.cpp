#include "io/run_file.hpp"

#include <cstdio>
#include <filesystem>

#include "durable_rename.hpp"
#include "run_file_kind.hpp"
#include "io/batch_table.hpp"
#include "io/measurements.hpp"
#include "io/xdmf.hpp"
#include "step/parallel.hpp"
#include "version.hpp"

namespace dem {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) out[3 * i + a] = v[i][a];
  return out;
}

namespace {
void write_with_unit(h5::Group& g, const std::string& name, const std::vector<double>& v, const std::string& unit) {
  g.write(name, v);
  g.set_dataset_attribute(name, "unit", unit);
}
void write_vectors(h5::Group& g, const std::string& name, const std::vector<Vec3>& v, const std::string& unit) {
  g.write(name, flatten(v), v.size(), 3);
  g.set_dataset_attribute(name, "unit", unit);
}
}  // namespace

void write_particle_arrays(h5::Group& g, const Particles& p) {
  write_vectors(g, "position_m", p.position, "m");
  write_vectors(g, "velocity_m_s", p.velocity, "m/s");
  write_vectors(g, "angular_velocity_rad_s", p.angular_velocity, "rad/s");
  write_with_unit(g, "radius_m", p.radius, "m");
  write_with_unit(g, "mass_kg", p.mass, "kg");
}

void write_contacts(h5::Group& g, const Snapshot& snap) {
  std::vector<std::int64_t> ci, cj, sliding;
  std::vector<Vec3> point, normal, force, tangential;
  std::vector<double> fn, overlap;
  for (const ContactRecord& c : snap.contacts) {
    ci.push_back(c.i);
    cj.push_back(c.j);
    point.push_back(c.point);
    normal.push_back(c.normal);
    force.push_back(c.force);
    tangential.push_back(c.tangential);
    fn.push_back(c.normal_force_N);
    overlap.push_back(c.overlap_m);
    sliding.push_back(c.sliding ? 1 : 0);
  }
  g.write("i", ci);
  g.set_dataset_attribute("i", "unit", "1");
  g.write("j", cj);
  g.set_dataset_attribute("j", "unit", "1");
  write_vectors(g, "point_m", point, "m");
  write_vectors(g, "normal", normal, "1");
  write_with_unit(g, "normal_force_N", fn, "N");
  write_vectors(g, "force_N", force, "N");
  write_vectors(g, "tangential_force_N", tangential, "N");
  write_with_unit(g, "overlap_m", overlap, "m");
  g.write("sliding", sliding);
  g.set_dataset_attribute("sliding", "unit", "1");
}

namespace {
std::vector<Vec3> read_vectors(const h5::Group& g, const std::string& name) {
  const std::vector<double> flat = g.read_doubles(name);
  const auto shape = g.shape(name);
  if (flat.size() % 3 != 0 || (shape.size() == 2 && shape[1] != 3))
    throw h5::Error("HDF5: dataset '" + name + "' in " + g.file() + " is not an n x 3 array");
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}
}  // namespace

Snapshot read_snapshot(const h5::File& file, const Scene& scene) {
  Snapshot snap;
  snap.container = scene.system.container;
  snap.wall_friction = scene.system.wall_material.sliding_friction;
  const h5::Group root = file.root();
  const h5::Group p = root.open_group("particles");
  snap.position = read_vectors(p, "position_m");
  snap.radius = p.read_doubles("radius_m");
  const h5::Group c = root.open_group("contacts");
  const auto ci = c.read_ints("i"), cj = c.read_ints("j"), sliding = c.read_ints("sliding");
  const auto point = read_vectors(c, "point_m"), normal = read_vectors(c, "normal");
  const auto force = read_vectors(c, "force_N"), tangential = read_vectors(c, "tangential_force_N");
  const auto fn = c.read_doubles("normal_force_N"), overlap = c.read_doubles("overlap_m");
  const std::size_t n = ci.size();
  for (std::size_t size : {cj.size(), sliding.size(), point.size(), normal.size(), force.size(), tangential.size(),
                           fn.size(), overlap.size()})
    if (size != n) throw h5::Error("HDF5: the /contacts datasets of " + file.path() + " differ in length");
  for (std::size_t k = 0; k < n; ++k) {
    if (ci[k] < 0 || static_cast<std::size_t>(ci[k]) >= snap.position.size() || cj[k] < ContactRecord::kSideWall ||
        (cj[k] >= 0 && static_cast<std::size_t>(cj[k]) >= snap.position.size()))
      throw h5::Error("HDF5: contact " + std::to_string(k) + " of " + file.path() + " names a particle that does not exist");
    snap.contacts.push_back(
        {ci[k], cj[k], point[k], normal[k], force[k], tangential[k], fn[k], overlap[k], sliding[k] != 0});
  }
  return snap;
}

namespace {
namespace fs = std::filesystem;

// Whether two paths name the same file: the same inode when both exist, else the same normalised path.
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

// Removes a temporary file unless released: a failed write leaves no half-written file behind.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (path_.empty()) return;
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  void release() { path_.clear(); }

 private:
  std::string path_;
};

// Moves `from` to `to` (one directory: an atomic rename, with the file and the new name flushed to the disk
// first and after: durable::sync_and_rename), as an h5::Error naming both if it fails.
void rename_into_place(const std::string& from, const std::string& to) {
  std::error_code ec;
  durable::sync_and_rename(from, to, ec);
  if (ec) throw h5::Error("cannot rename " + from + " to " + to + ": " + ec.message());
}
}  // namespace

std::string file_kind(const h5::Group& root) {
  if (root.has_attribute("kind")) return root.attribute_string("kind");
  // Written before the attribute existed: `dem profile --out` files said so in `program`.
  if (root.has_attribute("program") && root.attribute_string("program") == "dem profile") return kProfileFileKind;
  return kRunFileKind;
}

void require_run_file(const h5::Group& root, const std::string& path) {
  const std::string kind = file_kind(root);
  if (kind == kRunFileKind) return;
  if (kind == kProfileFileKind) {
    const std::string source = root.has_attribute("source_run") ? root.attribute_string("source_run") : "";
    throw h5::Error(path + ": is a profile file written by dem profile --out, not a run file: give " +
                    "the run file it was computed from" + (source.empty() ? std::string() : " (source_run: " + source + ")"));
  }
  throw h5::Error(path + ": root attribute kind is '" + kind + "', expected 'run' (a run file written by dem run)");
}

FinishedRun read_finished_run(const std::string& path) {
  FinishedRun run;
  const h5::File file(path, h5::Mode::Read);
  const h5::Group root = file.root();
  // A feeding run's checkpoint (RUN.h5.ckpt, docs/run-file.md) has no schema_version: it was refused as
  // "run-file schema_version -1", which did not say what it is or what to do. The wording is janssen-fit's too
  // (run_file_kind.hpp).
  if (h5::is_feeding_checkpoint(root))
    throw h5::Error(h5::checkpoint_given_as_run_file(path, root.attribute_int("batches_done")));
  const std::int64_t version = root.has_attribute("schema_version") ? root.attribute_int("schema_version") : -1;
  if (version != kRunFileSchemaVersion)
    throw h5::Error(path + ": run-file schema_version " + std::to_string(version) + ", expected " +
                    std::to_string(kRunFileSchemaVersion) + " (is it a run file written by dem?)");
  require_run_file(root, path);
  const std::string status = root.attribute_string("status");
  if (status == "failed") {
    // A resume replays the same steps from the last checkpoint, bitwise, and fails the same way.
    const std::string failure = root.has_attribute("failure") ? root.attribute_string("failure") : "no message";
    throw h5::Error(path + ": the run is not finished: it failed (" + failure + "); dem run --resume cannot " +
                    "help (it repeats the same steps): run the scene again from the start with a smaller time step " +
                    "(time.step, below the stability limit of dt that dem check SCENE prints)");
  }
  if (status != "finished")
    throw h5::Error(path + ": the run is not finished (status '" + status +
                    "'); a feeding run continues from its checkpoint with dem run SCENE --out RUN.h5 --resume");
  run.scene = parse_scene(YAML::Load(root.attribute_string("scene_yaml")));
  if (!root.has("contacts") || !root.has("particles"))
    throw h5::Error(path + ": no /particles and /contacts (the final packing)");
  run.snapshot = read_snapshot(file, run.scene);
  return run;
}

namespace {
// --out naming a directory: the older run's removal (RunFile, write_profile_file) took an empty directory away
// and wrote the file in its place with exit 0, and a full one gave "filesystem error: cannot remove: Directory
// not empty" after the scene had been read.
void refuse_directory(const std::string& out_path, const char* what) {
  // No file name at all: `--out ''` ran the whole fill, wrote its checkpoint and run as the hidden files .ckpt
  // and .part in the working directory, and failed at the end ("cannot rename .part to : No such file or
  // directory", exit 1); `--out new/` (a directory that does not exist) failed as "cannot create file new/.part".
  if (out_path.empty() || !fs::path(out_path).has_filename())
    throw h5::Error("--out '" + out_path + "' names no file (" +
                    (out_path.empty() ? std::string("it is empty") : "it ends with a directory separator") +
                    "); expected the path of the " + what + " to write, e.g. " +
                    (fs::path(out_path) / "run.h5").string());
  std::error_code ec;
  if (fs::is_directory(out_path, ec))
    throw h5::Error("--out " + out_path + " is a directory; expected the path of the " + what +
                    " to write, e.g. " + (fs::path(out_path) / "run.h5").string());
}
}  // namespace

void check_run_destination(const std::string& scene_path, const std::string& out_path) {
  refuse_directory(out_path, "run file");
  // The run file replaces what is at --out when it starts (RunFile): the scene itself, under any spelling,
  // was replaced by the run it described, with exit 0.
  if (same_file(scene_path, out_path))
    throw h5::Error("--out " + out_path + " is the scene file " + scene_path +
                    " itself: the run file would replace the scene; name another file");
}

void check_profile_destination(const std::string& run_path, const std::string& out_path) {
  if (out_path.empty()) return;
  refuse_directory(out_path, "profile file");
  if (same_file(run_path, out_path))
    throw h5::Error("--out " + out_path + " is the run file " + run_path +
                    " itself: writing the profile there would replace the run; leave --out out to update the run's " +
                    "/profile and /statistics in place, or name another file");
  // An existing file is replaced only if it is an earlier profile file of dem's: another run's file is finished
  // work, and a file that is not HDF5 (notes.txt, a damaged file) is nothing dem wrote. The latter was taken for
  // "nothing of value to keep" and overwritten with exit 0.
  std::error_code ec;
  if (!fs::is_regular_file(out_path, ec)) return;
  const std::string expected = "; expected a new path or a profile file written by dem profile --out "
                               "(kind 'profile'), which is replaced; name another file";
  std::string kind;
  bool has_kind = false;
  try {
    const h5::File existing(out_path, h5::Mode::Read);
    has_kind = existing.root().has_attribute("kind") || existing.root().has_attribute("program");
    kind = file_kind(existing.root());
  } catch (const h5::Error& e) {
    throw h5::Error("--out " + out_path + " is an existing file that cannot be read as HDF5 (" + e.what() +
                    "), which the profile would replace" + expected);
  }
  if (kind == kProfileFileKind) return;
  if (!has_kind)
    throw h5::Error("--out " + out_path + " is an existing HDF5 file that dem did not write (no root attribute "
                    "kind), which the profile would replace" + expected);
  throw h5::Error("--out " + out_path + " is a run file (kind '" + kind + "'), which the profile would replace" +
                  expected);
}

void write_profile_file(const std::string& run_path, const std::string& out_path, const PackingMeasurements& m) {
  check_profile_destination(run_path, out_path);
  if (out_path.empty()) {
    // In place: on a copy of the run, renamed over it when complete, so that a failure or a kill leaves the
    // run as it was (never one with half its /profile and status "finished"). Through a link, the file it
    // names is updated and the link stays a link.
    std::error_code ec;
    const std::string target = fs::canonical(run_path, ec).string();
    if (ec) throw h5::Error("cannot resolve " + run_path + ": " + ec.message());
    const std::string copy = target + ".profile.part";
    TemporaryFile guard(copy);
    fs::copy_file(target, copy, fs::copy_options::overwrite_existing, ec);
    if (ec) throw h5::Error("cannot copy " + target + " to " + copy + ": " + ec.message());
    {
      h5::File out(copy, h5::Mode::ReadWrite);
      h5::Group root = out.root();
      const std::string status = root.attribute_string("status");
      root.set_attribute("status", "running");  // the copy is no result until renamed
      write_packing_measurements(root, m);
      root.set_attribute("status", status);
      out.close();
    }
    rename_into_place(copy, target);
    guard.release();
    return;
  }
  // A new file: written as OUT.part and renamed to OUT only when complete, like the run file. An older OUT
  // (a profile: check_profile_destination keeps runs) is removed first: it must not stand for this result.
  std::error_code ec;
  fs::remove(out_path, ec);
  const std::string part = RunFile::partial_path(out_path);
  TemporaryFile guard(part);
  {
    h5::File out(part, h5::Mode::Truncate);
    h5::Group root = out.root();
    root.set_attribute("schema_version", static_cast<std::int64_t>(kRunFileSchemaVersion));
    root.set_attribute("kind", kProfileFileKind);
    root.set_attribute("program", "dem profile");
    root.set_attribute("program_version", kProgramVersion);
    root.set_attribute("source_run", run_path);
    root.set_attribute("status", "running");
    write_packing_measurements(root, m);
    root.set_attribute("status", "finished");
    out.close();
  }
  rename_into_place(part, out_path);
  guard.release();
}

RunFile::RunFile(const std::string& path, const Scene& scene, int threads)
    : path_(path), file_(partial_path(path), h5::Mode::Truncate) {
  std::filesystem::remove(path_);
  // The ParaView description of the older run points into the file just removed: left, it would describe
  // the new run with the old one's datasets (or none), and an interrupted run would leave it stale. A removal
  // that fails (a directory of that name) is no reason to refuse the run: the description written after it
  // then fails too, with the warning that says so (dem_main.cpp, run_command).
  std::error_code ignored;
  std::filesystem::remove(xdmf_path(path_), ignored);
  write_header(scene, threads);
}

void RunFile::write_header(const Scene& scene, int threads) {
  h5::Group root = file_.root();
  root.set_attribute("schema_version", static_cast<std::int64_t>(kRunFileSchemaVersion));
  root.set_attribute("kind", kRunFileKind);
  root.set_attribute("program", "dem");
  root.set_attribute("program_version", kProgramVersion);
  root.set_attribute("status", "running");
  root.set_attribute("scene_yaml", scene_to_yaml(scene));
  root.set_attribute("seed", static_cast<std::int64_t>(scene.seed));
  root.set_attribute("threads", static_cast<std::int64_t>(threads));
  // The force sweep's largest block is part of the summation order (step/parallel.hpp): another one changes the
  // results' last bits. The default is 8192; DEM_SWEEP_BLOCK_PARTICLES sets another.
  root.set_attribute("sweep_block_particles", static_cast<std::int64_t>(sweep_block_particles()));
  const Container& box = scene.system.container;
  h5::Group c = root.create_group("container");
  c.set_attribute("side", box.cylinder() ? "cylinder" : box.periodic() ? "periodic" : "none");
  c.set_attribute("floor", static_cast<std::int64_t>(box.floor ? 1 : 0));
  if (box.cylinder()) c.set_attribute("diameter_m", 2 * box.cylinder_radius_m);
  if (box.periodic()) {
    c.set_attribute("box_x_m", box.period_m.x());
    c.set_attribute("box_y_m", box.period_m.y());
  }
  c.set_attribute("cross_section_m2", box.cross_section_m2());
  h5::Group m = root.create_group("material");
  m.set_attribute("particle_density_kg_m3", scene.particle_density_kg_m3);
  m.set_attribute("particle_diameter_m", scene.particle_diameter_m);
  m.set_attribute("particle_diameter_spread", scene.diameter_spread);
  m.set_attribute("particle_sliding_friction", scene.system.particle_material.sliding_friction);
  m.set_attribute("wall_sliding_friction", scene.system.wall_material.sliding_friction);
  m.set_attribute("particle_rolling_friction_m", scene.system.particle_material.rolling_friction_m);
  m.set_attribute("wall_rolling_friction_m", scene.system.wall_material.rolling_friction_m);
  m.set_attribute("gravity_m_s2", scene.system.gravity_m_s2.norm());
  file_.flush();
}

void RunFile::write_sample(const System& system) {
  h5::Group root = file_.root();
  h5::Group samples = root.require_group("samples");
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", samples_);
  h5::Group g = samples.create_group(name);
  g.set_attribute("time_s", system.time_s());
  write_particle_arrays(g, system.particles());
  ++samples_;
  samples.set_attribute("count", static_cast<std::int64_t>(samples_));
}

void RunFile::write_batches(const std::vector<BatchRecord>& rows) {
  h5::Group root = file_.root();
  h5::Group g = root.require_group("batches");
  dem::write_batches(g, rows);
  file_.flush();
}

void RunFile::write_packing_measurements(const PackingMeasurements& measurements) {
  h5::Group root = file_.root();
  dem::write_packing_measurements(root, measurements);
}

void RunFile::write_final_state(const Particles& particles, const Snapshot& snapshot,
                                const std::vector<Eigen::Matrix3d>& stress) {
  h5::Group root = file_.root();
  root.remove("particles");
  root.remove("contacts");
  h5::Group p = root.create_group("particles");
  write_particle_arrays(p, particles);
  std::vector<double> flat;
  flat.reserve(9 * stress.size());
  for (const auto& m : stress)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) flat.push_back(m(a, b));
  p.write("stress_Pa", flat, stress.size(), 9);
  p.set_dataset_attribute("stress_Pa", "unit", "Pa");
  h5::Group c = root.create_group("contacts");
  write_contacts(c, snapshot);
}

void RunFile::finish(const System& system, double wall_time_s) {
  h5::Group root = file_.root();
  root.set_attribute("steps", static_cast<std::int64_t>(system.step_count()));
  root.set_attribute("wall_time_s", wall_time_s);
  root.set_attribute("status", "finished");
  file_.close();
  rename_into_place(partial_path(path_), path_);
}

void RunFile::mark_interrupted() {
  file_.root().set_attribute("status", "interrupted");
  file_.flush();
}

bool RunFile::is_finished(const std::string& path) {
  if (!std::filesystem::exists(path)) return false;
  const h5::File f(path, h5::Mode::Read);  // h5::Error when it cannot be read: the caller says why
  return f.root().attribute_string("status") == "finished";
}

std::string RunFile::stored_scene_yaml(const std::string& path) {
  const h5::File f(path, h5::Mode::Read);
  return f.root().attribute_string("scene_yaml");
}

void RunFile::fail(const std::string& message) {
  h5::Group root = file_.root();
  root.set_attribute("status", "failed");
  root.set_attribute("failure", message);
  file_.flush();
}

}  // namespace dem
