#include "run_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "h5file.hpp"
#include "run_file_kind.hpp"

namespace janssen::fit {

std::string number_text(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;  // a path that does not exist is not equivalent to another: the reader names it later
  return a == b || std::filesystem::equivalent(a, b, ec);
}

namespace {

// Names the object the way docs/run-file.md does: "/batches/fill_height_m".
std::string object_path(const h5::Group& g, const std::string& name) {
  return g.path() == "/" ? "/" + name : g.path() + "/" + name;
}

// Built by appending: GCC 12 gives a false -Wrestrict for "'" + std::string (GCC bug 105329).
std::string quoted(const std::string& s) {
  std::string q(1, '\'');
  q.append(s).push_back('\'');
  return q;
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw InputError(file + ": " + what + " (see docs/run-file.md, schema version 1)");
}

h5::Group open_group(const h5::Group& parent, const std::string& name, const std::string& what) {
  if (!parent.has(name)) fail(parent.file(), "missing group '" + object_path(parent, name) + "' (" + what + ")");
  return parent.open_group(name);
}

void require_attribute(const h5::Group& g, const std::string& name) {
  if (!g.has_attribute(name)) fail(g.file(), "missing attribute '" + name + "' on '" + g.path() + "'");
}

double positive_attribute(const h5::Group& g, const std::string& name) {
  require_attribute(g, name);
  const double v = g.attribute_double(name);
  if (!(std::isfinite(v) && v > 0.0))
    fail(g.file(), "attribute '" + name + "' on '" + g.path() + "' must be positive, is " + std::to_string(v));
  return v;
}

double non_negative_attribute(const h5::Group& g, const std::string& name) {
  require_attribute(g, name);
  const double v = g.attribute_double(name);
  if (!(std::isfinite(v) && v >= 0.0))
    fail(g.file(), "attribute '" + name + "' on '" + g.path() + "' must be non-negative, is " + std::to_string(v));
  return v;
}

// Checks existence, rank 1, the expected length (if any) and the "unit" attribute of a dataset.
void check_dataset(const h5::Group& g, const std::string& name, const std::string& unit, std::size_t expected_length) {
  const std::string where = quoted(object_path(g, name));
  if (!g.has(name)) fail(g.file(), "missing dataset " + where);
  const auto shape = g.shape(name);
  if (shape.size() != 1) fail(g.file(), "dataset " + where + " must be 1-D");
  if (expected_length != 0 && shape[0] != expected_length)
    fail(g.file(), "dataset " + where + " has " + std::to_string(shape[0]) + " entries, expected " +
                       std::to_string(expected_length) + " like the other datasets of its group");
  std::string actual_unit;
  try {
    actual_unit = g.dataset_attribute_string(name, "unit");
  } catch (const h5::Error&) {
    fail(g.file(), "dataset " + where + " has no 'unit' attribute");
  }
  if (actual_unit != unit) fail(g.file(), "dataset " + where + " has unit '" + actual_unit + "', expected '" + unit + "'");
}

std::vector<double> read_doubles(const h5::Group& g, const std::string& name, const std::string& unit,
                                 std::size_t expected_length, bool require_finite) {
  check_dataset(g, name, unit, expected_length);
  auto v = g.read_doubles(name);
  if (require_finite)
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]))
        fail(g.file(), "dataset '" + object_path(g, name) + "' has a non-finite value at index " + std::to_string(k));
  return v;
}

std::vector<std::int64_t> read_ints(const h5::Group& g, const std::string& name, std::size_t expected_length) {
  check_dataset(g, name, "1", expected_length);
  return g.read_ints(name);
}

void check_root(const h5::Group& root) {
  const std::string& file = root.file();
  // dem's checkpoint of an unfinished feeding run (RUN.h5.ckpt) has no schema_version: "missing attribute
  // 'schema_version'" did not say what it is or what to give instead. The wording is dem's too (run_file_kind.hpp),
  // without fail()'s pointer to the schema: the file is no run file of any schema.
  if (h5::is_feeding_checkpoint(root))
    throw InputError(h5::checkpoint_given_as_run_file(file, root.attribute_int("batches_done")));
  require_attribute(root, "schema_version");
  const std::int64_t version = root.attribute_int("schema_version");
  if (version != supported_schema_version)
    fail(file, "schema_version is " + std::to_string(version) + ", this janssen-fit reads only version " +
                   std::to_string(supported_schema_version));
  // What the file is (root attribute kind): "run"; files written before the attribute existed have none, and
  // are runs unless `program` says "dem profile" (a `dem profile --out` file: the profile without the batches).
  const std::string program = root.has_attribute("program") ? root.attribute_string("program") : "";
  const std::string kind = root.has_attribute("kind")   ? root.attribute_string("kind")
                           : program == "dem profile" ? "profile"
                                                      : "run";
  if (kind == "profile") {
    const std::string source = root.has_attribute("source_run") ? root.attribute_string("source_run") : "";
    fail(file, "is a profile file written by dem profile --out, not a run file: janssen-fit reads "
               "the run file itself" + (source.empty() ? std::string() : " (source_run: " + source + ")"));
  }
  if (kind != "run") fail(file, "root attribute kind is " + quoted(kind) + ", expected 'run' (a run file written by dem run)");
  require_attribute(root, "status");
  const std::string status = root.attribute_string("status");
  if (status != "finished") {
    std::string why = "run is not finished: root attribute status = '" + status + "'";
    if (status == "failed" && root.has_attribute("failure")) why += " (failure: " + root.attribute_string("failure") + ")";
    fail(file, why + "; only finished runs are results");
  }
  for (const char* name : {"program", "program_version", "scene_yaml", "seed"}) require_attribute(root, name);
}

void read_container(const h5::Group& root, RunData& run) {
  const h5::Group c = open_group(root, "container", "container geometry");
  require_attribute(c, "side");
  const std::string side = c.attribute_string("side");
  if (side != "cylinder")
    fail(run.file, "/container side is '" + side + "': Janssen fits need a cylinder (D and wall friction)");
  require_attribute(c, "floor");
  if (c.attribute_int("floor") != 1) fail(run.file, "/container floor is not 1: no bottom stress to fit");
  run.diameter_m = positive_attribute(c, "diameter_m");
  run.cross_section_m2 = positive_attribute(c, "cross_section_m2");
}

// The size spread, d(1 +- spread) (docs/scene.md particles.diameter_spread): /material's
// particle_diameter_spread. A file written before that attribute existed has the spread only in its resolved
// scene (root attribute scene_yaml, where dem has written particles.diameter_spread, default filled in, since
// its first version): it is read from there, so that an older polydisperse run is not taken for a
// monodisperse one. The study's runs were all monodisperse (study/config.yaml sets no spread).
double diameter_spread(const h5::Group& root, const h5::Group& m) {
  const char* name = "particle_diameter_spread";
  double v = 0.0;
  std::string where = "attribute '" + std::string(name) + "' on '" + m.path() + "'";
  if (m.has_attribute(name)) {
    v = m.attribute_double(name);
  } else {
    where = "particles.diameter_spread in the root attribute scene_yaml (the file has no " + where + ")";
    YAML::Node spread;
    try {
      const YAML::Node scene = YAML::Load(root.attribute_string("scene_yaml"));
      // yaml-cpp gives a missing key an invalid node, which throws when asked its type: IsDefined first.
      const YAML::Node particles = scene.IsMap() ? scene["particles"] : YAML::Node();
      if (particles.IsDefined() && particles.IsMap()) spread = particles["diameter_spread"];
      if (!spread.IsDefined() || !spread.IsScalar())
        fail(m.file(), "has no attribute '" + std::string(name) + "' on '" + m.path() +
                           "' and no particles.diameter_spread in its scene_yaml: the size spread of the run is unknown");
      v = spread.as<double>();
    } catch (const YAML::Exception& e) {
      fail(m.file(), where + " cannot be read as a number: " + e.what());
    }
  }
  if (!(std::isfinite(v) && v >= 0.0 && v < 1.0)) fail(m.file(), where + " is " + number_text(v) + ", expected a number in [0, 1)");
  return v;
}

void read_material(const h5::Group& root, RunData& run) {
  const h5::Group m = open_group(root, "material", "material parameters");
  run.particle_density_kg_m3 = positive_attribute(m, "particle_density_kg_m3");
  run.particle_diameter_m = positive_attribute(m, "particle_diameter_m");
  run.particle_friction = non_negative_attribute(m, "particle_sliding_friction");
  // lambda = D/(4 mu_w k) needs mu_w > 0. A frictionless wall (walls.material.sliding_friction: 0, a control a
  // user may well run) was refused as "must be positive, is 0.000000", which did not say why: said here.
  require_attribute(m, "wall_sliding_friction");
  run.wall_friction = m.attribute_double("wall_sliding_friction");
  if (!(std::isfinite(run.wall_friction) && run.wall_friction > 0.0))
    fail(m.file(), "attribute 'wall_sliding_friction' on '" + m.path() + "' is " + number_text(run.wall_friction) +
                       ", expected a wall friction mu_w > 0: a frictionless wall carries none of the weight, the column "
                       "is hydrostatic and has no Janssen saturation to fit (lambda = D/(4 mu_w k) and k = D/(4 mu_w "
                       "lambda) need mu_w > 0); its bottom stress is rho_b g H (compare it with that instead)");
  run.gravity_m_s2 = positive_attribute(m, "gravity_m_s2");
  run.particle_diameter_spread = diameter_spread(root, m);
}

void read_batches(const h5::Group& root, RunData& run, std::size_t min_batches) {
  const h5::Group b = open_group(root, "batches", "the batch table");
  check_dataset(b, "index", "1", 0);
  const std::size_t n = b.shape("index")[0];
  if (n < min_batches)
    fail(run.file, "/batches has " + std::to_string(n) + " rows, at least " + std::to_string(min_batches) +
                       " are needed for the fits (too few points)");
  run.batches.fill_height_m = read_doubles(b, "fill_height_m", "m", n, true);
  run.batches.bottom_stress_Pa = read_doubles(b, "bottom_stress_Pa", "Pa", n, true);
  // The floor carries the weight it is pressed with: a negative bottom stress is a broken file, and the fits
  // would run to the bounds on it (sigma_sat ~ 0) without a word.
  const auto index = b.read_ints("index");
  for (std::size_t k = 0; k < n; ++k)
    if (run.batches.bottom_stress_Pa[k] < 0.0)
      fail(run.file, "dataset '/batches/bottom_stress_Pa' is " + number_text(run.batches.bottom_stress_Pa[k]) +
                         " Pa at row " + std::to_string(k) + " (batch index " + std::to_string(index[k]) +
                         "), expected >= 0 Pa");
  run.batches.bottom_force_z_N = read_doubles(b, "bottom_force_z_N", "N", n, true);
  run.batches.mass_kg = read_doubles(b, "mass_kg", "kg", n, true);
  run.batches.wall_force_z_N = read_doubles(b, "wall_force_z_N", "N", n, true);
  run.batches.n_particles = read_ints(b, "n_particles", n);
  run.batches.settled = read_ints(b, "settled", n);
}

void read_profile(const h5::Group& root, RunData& run, const std::string& assignment) {
  const h5::Group profiles = open_group(root, "profile", "slab stress profiles");
  const h5::Group p = open_group(profiles, assignment, "slab profile with '" + assignment + "' assignment");
  SlabProfile& out = run.profile;
  out.assignment = assignment;
  out.slab_height_m = positive_attribute(p, "slab_height_m");
  out.surface_height_m = positive_attribute(p, "surface_height_m");
  out.bulk_packing_fraction = positive_attribute(p, "bulk_packing_fraction");
  if (out.bulk_packing_fraction >= 1.0)
    fail(run.file, "bulk_packing_fraction on '" + p.path() + "' must be below 1");
  check_dataset(p, "depth_m", "m", 0);
  const std::size_t n = p.shape("depth_m")[0];
  out.depth_m = read_doubles(p, "depth_m", "m", n, true);
  out.sigma_zz_Pa = read_doubles(p, "sigma_zz_Pa", "Pa", n, true);
  out.k_mean = read_doubles(p, "k_mean", "1", n, false);
  out.k_rr = read_doubles(p, "k_rr", "1", n, false);
  out.k_wall = read_doubles(p, "k_wall", "1", n, false);
  out.z_bottom_m = read_doubles(p, "z_bottom_m", "m", n, true);
  out.packing_fraction = read_doubles(p, "packing_fraction", "1", n, true);
  out.wall_pressure_Pa = read_doubles(p, "wall_pressure_Pa", "Pa", n, false);
  out.wall_shear_Pa = read_doubles(p, "wall_shear_Pa", "Pa", n, false);
  out.mobilisation = read_doubles(p, "mobilisation", "1", n, false);
  out.n_particles = read_doubles(p, "n_particles", "1", n, true);
}

// Optional: the Coulomb-limit fraction of the wall contacts is null without /contacts.
void read_wall_contacts(const h5::Group& root, RunData& run) {
  if (!root.has("contacts")) return;
  const h5::Group c = root.open_group("contacts");
  check_dataset(c, "j", "1", 0);
  const std::size_t n = c.shape("j")[0];
  const auto partner = read_ints(c, "j", n);
  const auto sliding = read_ints(c, "sliding", n);
  constexpr std::int64_t cylinder_wall = -2;  // docs/run-file.md: j = -2 for the cylinder wall
  run.wall_contacts.has_contacts = true;
  for (std::size_t k = 0; k < n; ++k) {
    if (partner[k] != cylinder_wall) continue;
    ++run.wall_contacts.count;
    run.wall_contacts.sliding += sliding[k] != 0 ? 1 : 0;
  }
}

h5::File open_run_file(const std::string& path) {
  try {
    return h5::File(path, h5::Mode::Read);
  } catch (const h5::Error&) {
    throw InputError(path + ": not an HDF5 file, or a corrupt or truncated one (expected a run file, docs/run-file.md)");
  }
}

}  // namespace

bool slab_has_estimate(const SlabProfile& p, std::size_t i) {
  return p.assignment != "centre" || p.n_particles[i] > 0;
}

bool in_floor_layer(const SlabProfile& p, std::size_t i, double particle_diameter_m) {
  return !(p.z_bottom_m[i] >= particle_diameter_m);
}

RunData read_run_file(const std::string& path, const std::string& assignment, std::size_t min_batches) {
  if (assignment != "branch" && assignment != "centre")
    throw InputError("profile assignment must be 'branch' or 'centre', not '" + assignment + "'");
  // HDF5 says only "missing, unreadable or not an HDF5 file": which of them is told here.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(path + ": no such file (expected a run file, docs/run-file.md)");
  if (std::filesystem::is_directory(status)) throw InputError(path + ": is a directory, not a run file");
  if (!std::ifstream(path, std::ios::binary)) throw InputError(path + ": exists but cannot be read (permissions?)");
  try {
    const h5::File file = open_run_file(path);
    const h5::Group root = file.root();
    RunData run;
    run.file = path;
    check_root(root);
    run.seed = root.attribute_int("seed");
    run.program_version = root.attribute_string("program_version");
    read_container(root, run);
    read_material(root, run);
    read_batches(root, run, min_batches);
    read_profile(root, run, assignment);
    read_wall_contacts(root, run);
    return run;
  } catch (const h5::Error& e) {
    // The wrapper's messages already name the file and the object.
    throw InputError(std::string(e.what()));
  }
}

}  // namespace janssen::fit
