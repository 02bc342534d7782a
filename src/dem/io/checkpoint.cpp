#include "io/checkpoint.hpp"

#include <filesystem>
#include <stdexcept>

#include "durable_rename.hpp"
#include "h5file.hpp"
#include "io/batch_table.hpp"
#include "io/run_file.hpp"
#include "step/parallel.hpp"
#include "version.hpp"

namespace dem {

namespace {

std::vector<Vec3> unflatten(const std::vector<double>& flat) {
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}

// A history store as a dataset: one row per contact, the law's slots side by side (x, y, z each; the group's
// attribute NAME_slots names them). A law without history writes nothing.
void write_histories(h5::Group& g, const std::string& name, const HistoryStore& h) {
  if (h.doubles_per_contact() == 0) return;
  g.write(name, h.values(), h.size(), static_cast<std::size_t>(h.doubles_per_contact()));
  g.set_attribute(name + "_slots", h.layout().names());
}
HistoryStore read_histories(const h5::Group& g, const std::string& name, const HistoryLayout& layout,
                            std::size_t contacts) {
  HistoryStore h(layout);
  if (layout.doubles() == 0) {
    h.resize(contacts);
    return h;
  }
  try {
    h.assign_values(g.read_doubles(name), contacts);
  } catch (const std::invalid_argument& e) {
    throw SimulationError("resume: checkpoint dataset '" + name + "' does not fit the scene's contact law: " +
                          e.what());
  }
  return h;
}

// A dataset of the checkpoint's particles must hold `per_particle` values for each of the n particles (n is the
// length of /particles/radius): a checkpoint of other particles (edited, or not this program's) would
// otherwise be read past its arrays' ends.
std::vector<double> read_per_particle(const h5::Group& g, const std::string& name, std::size_t per_particle,
                                      std::size_t n) {
  std::vector<double> v = g.read_doubles(name);
  if (v.size() != per_particle * n)
    throw SimulationError("resume: checkpoint dataset '" + g.path() + "/" + name + "' has " +
                          std::to_string(v.size()) + " values, expected " + std::to_string(per_particle * n) + " (" +
                          std::to_string(per_particle) + " per particle for the " + std::to_string(n) +
                          " particles of /particles/radius)");
  return v;
}

// The neighbour list's rows must be n + 1 ascending offsets into the partners, and every partner a particle.
void check_neighbor_rows(const std::vector<std::int64_t>& rows, const std::vector<std::int64_t>& partners,
                         std::size_t n) {
  auto refuse = [](const std::string& what) {
    throw SimulationError("resume: checkpoint neighbour list: " + what);
  };
  if (rows.size() != n + 1)
    refuse("/neighbors/row_start has " + std::to_string(rows.size()) + " entries, expected " + std::to_string(n + 1) +
           " (one more than the particles)");
  if (rows[0] != 0) refuse("/neighbors/row_start[0] = " + std::to_string(rows[0]) + ", expected 0");
  for (std::size_t i = 0; i < n; ++i)
    if (rows[i + 1] < rows[i])
      refuse("/neighbors/row_start[" + std::to_string(i + 1) + "] = " + std::to_string(rows[i + 1]) +
             ", expected at least the entry before it, " + std::to_string(rows[i]));
  if (rows[n] != static_cast<std::int64_t>(partners.size()))
    refuse("/neighbors/row_start ends at " + std::to_string(rows[n]) + ", expected " +
           std::to_string(partners.size()) + " (the length of /neighbors/partner)");
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = rows[i]; k < rows[i + 1]; ++k) {
      const std::int64_t j = partners[static_cast<std::size_t>(k)];
      if (j <= static_cast<std::int64_t>(i) || j >= static_cast<std::int64_t>(n))
        refuse("/neighbors/partner[" + std::to_string(k) + "] = " + std::to_string(j) + " in the row of particle " +
               std::to_string(i) + ", expected a particle index in (" + std::to_string(i) + ", " +
               std::to_string(n) + ")");
    }
}

}  // namespace

std::string checkpoint_path(const std::string& out) { return out + ".ckpt"; }

void write_system_state(h5::Group& root, const System& system) {
  const Particles& p = system.particles();
  h5::Group pg = root.create_group("particles");
  pg.write("position", flatten(p.position), p.size(), 3);
  pg.write("velocity", flatten(p.velocity), p.size(), 3);
  pg.write("angular_velocity", flatten(p.angular_velocity), p.size(), 3);
  pg.write("force", flatten(p.force), p.size(), 3);
  pg.write("torque", flatten(p.torque), p.size(), 3);
  pg.write("radius", p.radius);
  pg.write("mass", p.mass);
  pg.write("inertia", p.inertia);
  const NeighborList& nl = system.neighbors();
  h5::Group ng = root.create_group("neighbors");
  ng.write("row_start", std::vector<std::int64_t>(nl.row_start.begin(), nl.row_start.end()));
  ng.write("partner", std::vector<std::int64_t>(nl.partner.begin(), nl.partner.end()));
  write_histories(ng, "history", nl.history);
  ng.write("reference_position", flatten(nl.reference_positions()), nl.reference_positions().size(), 3);
  const WallContacts& wc = system.wall_contacts();
  h5::Group wg = root.create_group("walls");
  write_histories(wg, "floor_history", wc.history[WallContacts::Floor]);
  write_histories(wg, "cylinder_history", wc.history[WallContacts::Cylinder]);
}

void read_system_state(const h5::Group& root, System& system) {
  h5::Group pg = root.open_group("particles");
  const std::vector<double> radius = pg.read_doubles("radius");
  Particles& p = system.particles();
  if (p.size() != 0) throw SimulationError("resume: the system must start empty");
  const std::size_t n = radius.size();
  const std::vector<Vec3> x = unflatten(read_per_particle(pg, "position", 3, n));
  for (std::size_t i = 0; i < n; ++i) system.add_particle(x[i], Vec3::Zero(), Vec3::Zero(), radius[i], 1.0);
  p.velocity = unflatten(read_per_particle(pg, "velocity", 3, n));
  p.angular_velocity = unflatten(read_per_particle(pg, "angular_velocity", 3, n));
  p.force = unflatten(read_per_particle(pg, "force", 3, n));
  p.torque = unflatten(read_per_particle(pg, "torque", 3, n));
  p.mass = read_per_particle(pg, "mass", 1, n);
  p.inertia = read_per_particle(pg, "inertia", 1, n);
  h5::Group ng = root.open_group("neighbors");
  const auto rows = ng.read_ints("row_start");
  const auto partners = ng.read_ints("partner");
  check_neighbor_rows(rows, partners, n);
  const HistoryLayout layout = system.history_layout();
  system.restore_neighbors(std::vector<std::uint32_t>(rows.begin(), rows.end()),
                           std::vector<std::uint32_t>(partners.begin(), partners.end()),
                           read_histories(ng, "history", layout, partners.size()),
                           unflatten(read_per_particle(ng, "reference_position", 3, n)));
  h5::Group wg = root.open_group("walls");
  WallContacts& wc = system.mutable_wall_contacts();
  wc.history[WallContacts::Floor] = read_histories(wg, "floor_history", layout, p.size());
  wc.history[WallContacts::Cylinder] = read_histories(wg, "cylinder_history", layout, p.size());
}

void write_checkpoint(const std::string& out, const std::string& scene_yaml, const System& system, const gsl_rng* rng,
                      const ProtocolState& st) {
  const std::string final_path = checkpoint_path(out);
  const std::string tmp = final_path + ".tmp";
  try {
    h5::File f(tmp, h5::Mode::Truncate);
    h5::Group root = f.root();
    root.set_attribute("batches_done", st.batches_done);
    root.set_attribute("time_s", system.time_s());
    root.set_attribute("steps", static_cast<std::int64_t>(system.step_count()));
    root.set_attribute("wall_time_s", st.wall_time_s);
    root.set_attribute("scene_yaml", scene_yaml);
    root.set_attribute("program_version", kProgramVersion);
    root.set_attribute("sweep_block_particles", static_cast<std::int64_t>(sweep_block_particles()));
    write_system_state(root, system);
    const auto* bytes = static_cast<const unsigned char*>(gsl_rng_state(rng));
    std::vector<std::int64_t> state(bytes, bytes + gsl_rng_size(rng));
    root.write("rng_state", state);
    h5::Group bg = root.create_group("batches");
    write_batches(bg, st.batches);
    f.flush();
  } catch (const h5::Error&) {
    std::filesystem::remove(tmp);  // a half-written checkpoint must not be left behind; the previous one stays
    throw;
  }
  // Flushed before and after the rename (durable::sync_and_rename): after a machine crash the checkpoint under
  // its name is the whole of the last one written, never an empty file that would block the resume.
  std::error_code ec;
  durable::sync_and_rename(tmp, final_path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw h5::Error("cannot rename " + tmp + " to " + final_path + ": " + ec.message());
  }
}

std::optional<std::string> checkpoint_scene_yaml(const std::string& out) {
  const h5::File f(checkpoint_path(out), h5::Mode::Read);
  const h5::Group root = f.root();
  if (!root.has_attribute("scene_yaml")) return std::nullopt;
  return root.attribute_string("scene_yaml");
}

std::optional<std::string> checkpoint_program_version(const std::string& out) {
  const h5::File f(checkpoint_path(out), h5::Mode::Read);
  const h5::Group root = f.root();
  if (!root.has_attribute("program_version")) return std::nullopt;
  return root.attribute_string("program_version");
}

std::optional<std::int64_t> checkpoint_sweep_block_particles(const std::string& out) {
  const h5::File f(checkpoint_path(out), h5::Mode::Read);
  const h5::Group root = f.root();
  if (!root.has_attribute("sweep_block_particles")) return std::nullopt;
  return root.attribute_int("sweep_block_particles");
}

ProtocolState read_checkpoint(const std::string& out, System& system, gsl_rng* rng) {
  h5::File f(checkpoint_path(out), h5::Mode::Read);
  h5::Group root = f.root();
  ProtocolState st;
  st.batches_done = root.attribute_int("batches_done");
  st.wall_time_s = root.attribute_double("wall_time_s");
  system.set_clock(root.attribute_double("time_s"), static_cast<std::uint64_t>(root.attribute_int("steps")));
  read_system_state(root, system);
  const auto state = root.read_ints("rng_state");
  if (state.size() != gsl_rng_size(rng)) throw SimulationError("resume: checkpoint random-generator state has the wrong size");
  auto* bytes = static_cast<unsigned char*>(gsl_rng_state(rng));
  for (std::size_t k = 0; k < state.size(); ++k) bytes[k] = static_cast<unsigned char>(state[k]);
  st.batches = read_batches(root.open_group("batches"));
  return st;
}

}  // namespace dem
