#include "protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <unordered_map>

#include <csignal>

#include <gsl/gsl_rng.h>

#include "measure.hpp"
#include "run_file.hpp"

namespace dem {

namespace {

// SIGTERM / SIGINT: the handler only records the signal; the run stops at the next settling check (never in
// the middle of writing a checkpoint), keeps its last checkpoint and can be resumed.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void request_stop(int signal) { stop_signal = signal; }

struct Interrupted {
  int signal;
};

class StopSignals {
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGTERM, &action, &old_term_);
    sigaction(SIGINT, &action, &old_int_);
  }
  ~StopSignals() {
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_term_ {};
  struct sigaction old_int_ {};
};

// ---------------------------------------------------------------- the batch table
struct BatchRecord {
  double time_s = 0;
  std::int64_t n_particles = 0;
  double mass_kg = 0, fill_height_m = 0, max_top_m = 0;
  double bottom_force_z_N = 0, bottom_stress_Pa = 0, wall_force_z_N = 0, wall_force_normal_N = 0;
  double kinetic_energy_J = 0, settle_time_s = 0;
  std::int64_t settled = 0;
};

void write_batches(h5::Group& g, const std::vector<BatchRecord>& rows) {
  auto column = [&](const char* name, const char* unit, auto get) {
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(get(r));
    g.write(name, v);
    g.set_dataset_attribute(name, "unit", unit);
  };
  auto int_column = [&](const char* name, auto get) {
    std::vector<std::int64_t> v;
    for (const auto& r : rows) v.push_back(get(r));
    g.write(name, v);
    g.set_dataset_attribute(name, "unit", "1");
  };
  std::vector<std::int64_t> index(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) index[k] = static_cast<std::int64_t>(k);
  g.write("index", index);
  g.set_dataset_attribute("index", "unit", "1");
  column("time_s", "s", [](const BatchRecord& r) { return r.time_s; });
  int_column("n_particles", [](const BatchRecord& r) { return r.n_particles; });
  column("mass_kg", "kg", [](const BatchRecord& r) { return r.mass_kg; });
  column("fill_height_m", "m", [](const BatchRecord& r) { return r.fill_height_m; });
  column("max_top_m", "m", [](const BatchRecord& r) { return r.max_top_m; });
  column("bottom_force_z_N", "N", [](const BatchRecord& r) { return r.bottom_force_z_N; });
  column("bottom_stress_Pa", "Pa", [](const BatchRecord& r) { return r.bottom_stress_Pa; });
  column("wall_force_z_N", "N", [](const BatchRecord& r) { return r.wall_force_z_N; });
  column("wall_force_normal_N", "N", [](const BatchRecord& r) { return r.wall_force_normal_N; });
  column("kinetic_energy_J", "J", [](const BatchRecord& r) { return r.kinetic_energy_J; });
  int_column("settled", [](const BatchRecord& r) { return r.settled; });
  column("settle_time_s", "s", [](const BatchRecord& r) { return r.settle_time_s; });
}

std::vector<BatchRecord> read_batches(const h5::Group& g) {
  const auto t = g.read_doubles("time_s");
  const auto n = g.read_ints("n_particles");
  const auto mass = g.read_doubles("mass_kg"), fill = g.read_doubles("fill_height_m"), top = g.read_doubles("max_top_m");
  const auto bf = g.read_doubles("bottom_force_z_N"), bs = g.read_doubles("bottom_stress_Pa");
  const auto wz = g.read_doubles("wall_force_z_N"), wn = g.read_doubles("wall_force_normal_N");
  const auto ke = g.read_doubles("kinetic_energy_J"), st = g.read_doubles("settle_time_s");
  const auto settled = g.read_ints("settled");
  std::vector<BatchRecord> rows(t.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    rows[k] = {t[k], n[k], mass[k], fill[k], top[k], bf[k], bs[k], wz[k], wn[k], ke[k], st[k], settled[k]};
  return rows;
}

// ---------------------------------------------------------------- random numbers
struct RngDeleter {
  void operator()(gsl_rng* r) const { gsl_rng_free(r); }
};
using Rng = std::unique_ptr<gsl_rng, RngDeleter>;

Rng make_rng(std::uint64_t seed) {
  Rng r(gsl_rng_alloc(gsl_rng_mt19937));
  gsl_rng_set(r.get(), static_cast<unsigned long>(seed));
  return r;
}

// ---------------------------------------------------------------- settling
struct SettleResult {
  bool settled = false;
  double time_s = 0;
};

SettleResult settle(System& system, const Scene& scene) {
  const SettleSettings& c = scene.feeding.settle;
  const double dt = scene.system.dt_s;
  const double d = scene.particle_diameter_m;
  const double g = scene.system.gravity_m_s2.norm();
  const double unit_energy = scene.particle_density_kg_m3 * M_PI / 6.0 * d * d * d * g * d;  // m g d
  const auto steps_per_check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.check_interval_s / dt)));
  const double t0 = system.time_s();
  std::vector<std::pair<double, double>> window;  // (time, floor force)
  for (;;) {
    system.advance(steps_per_check);
    if (stop_signal != 0) throw Interrupted{stop_signal};
    const double elapsed = system.time_s() - t0;
    const double force = boundary_forces(system).floor_force_z_N;
    window.emplace_back(system.time_s(), force);
    // Keep the samples of the last `window` seconds plus the newest one at or before its start.
    const double window_start = system.time_s() - c.window_s + 0.5 * dt;
    while (window.size() > 1 && window[1].first <= window_start) window.erase(window.begin());
    const double energy = system.kinetic_energy_J() / static_cast<double>(system.particles().size()) / unit_energy;
    bool steady = window.front().first <= window_start;
    if (steady) {
      double lo = window.front().second, hi = lo, sum = 0;
      for (const auto& [t, f] : window) {
        lo = std::min(lo, f);
        hi = std::max(hi, f);
        sum += f;
      }
      const double mean = sum / static_cast<double>(window.size());
      steady = hi - lo <= c.force_tolerance * std::abs(mean);
    }
    if (elapsed >= c.min_time_s && energy < c.kinetic_energy_per_mgd && steady) return {true, elapsed};
    if (elapsed >= c.max_time_s) return {false, elapsed};
  }
}

BatchRecord record_batch(const System& system, const Scene& scene, const SettleResult& settled) {
  BatchRecord r;
  const Particles& p = system.particles();
  r.time_s = system.time_s();
  r.n_particles = static_cast<std::int64_t>(p.size());
  for (double m : p.mass) r.mass_kg += m;
  r.fill_height_m = free_surface(take_snapshot(system), scene.particle_diameter_m).height_m;
  r.max_top_m = max_particle_top(system);
  const BoundaryForces b = boundary_forces(system);
  r.bottom_force_z_N = b.floor_force_z_N;
  r.bottom_stress_Pa = b.floor_force_z_N / system.container().cross_section_m2();
  r.wall_force_z_N = b.wall_force_z_N;
  r.wall_force_normal_N = b.wall_force_normal_N;
  r.kinetic_energy_J = system.kinetic_energy_J();
  r.settled = settled.settled ? 1 : 0;
  r.settle_time_s = settled.time_s;
  return r;
}

// ---------------------------------------------------------------- checkpoints
std::string checkpoint_path(const std::string& out) { return out + ".ckpt"; }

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

}  // namespace

// The System's part of a checkpoint: particles, neighbour list with its histories, wall histories. The
// histories are written as the law declares them (law/history.hpp), one row per contact.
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
  const std::vector<Vec3> x = unflatten(pg.read_doubles("position"));
  for (std::size_t i = 0; i < radius.size(); ++i) system.add_particle(x[i], Vec3::Zero(), Vec3::Zero(), radius[i], 1.0);
  p.velocity = unflatten(pg.read_doubles("velocity"));
  p.angular_velocity = unflatten(pg.read_doubles("angular_velocity"));
  p.force = unflatten(pg.read_doubles("force"));
  p.torque = unflatten(pg.read_doubles("torque"));
  p.mass = pg.read_doubles("mass");
  p.inertia = pg.read_doubles("inertia");
  h5::Group ng = root.open_group("neighbors");
  const auto rows = ng.read_ints("row_start");
  const auto partners = ng.read_ints("partner");
  const HistoryLayout layout = system.history_layout();
  system.restore_neighbors(std::vector<std::uint32_t>(rows.begin(), rows.end()),
                           std::vector<std::uint32_t>(partners.begin(), partners.end()),
                           read_histories(ng, "history", layout, partners.size()),
                           unflatten(ng.read_doubles("reference_position")));
  h5::Group wg = root.open_group("walls");
  WallContacts& wc = system.mutable_wall_contacts();
  wc.history[WallContacts::Floor] = read_histories(wg, "floor_history", layout, p.size());
  wc.history[WallContacts::Cylinder] = read_histories(wg, "cylinder_history", layout, p.size());
}

namespace {
struct ProtocolState {
  std::int64_t batches_done = 0;
  double wall_time_s = 0;
  std::vector<BatchRecord> batches;
};

// The checkpoint is a separate HDF5 file written under a temporary name and renamed into place, so a kill at
// any moment leaves either the previous or the new checkpoint, never a half-written one.
void write_checkpoint(const std::string& out, const System& system, const gsl_rng* rng, const ProtocolState& st) {
  const std::string final_path = checkpoint_path(out);
  const std::string tmp = final_path + ".tmp";
  try {
    h5::File f(tmp, h5::Mode::Truncate);
    h5::Group root = f.root();
    root.set_attribute("batches_done", st.batches_done);
    root.set_attribute("time_s", system.time_s());
    root.set_attribute("steps", static_cast<std::int64_t>(system.step_count()));
    root.set_attribute("wall_time_s", st.wall_time_s);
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
  std::filesystem::rename(tmp, final_path);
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

void write_final_measurements(RunFile& out, System& system, const Scene& scene) {
  // Refresh the per-contact forces the observers read (same call in a resumed run: results stay identical).
  system.prepare();
  h5::Group root = out.root();
  write_packing_measurements(root, take_snapshot(system), scene.measure.slab_height_m, scene.particle_diameter_m);
  out.write_final_state(system);
}

std::string format_duration(double seconds) {
  char buf[32];
  if (seconds < 120) std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  else if (seconds < 7200) std::snprintf(buf, sizeof buf, "%.1f min", seconds / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------- insertion
// Places `count` spheres at random, without overlaps, in a region of the container's cross-section whose
// bottom lies `insertion_gap` above the highest particle top, so nothing overlaps the pile either. The region
// is as tall as the batch needs at the scene's insertion packing; when a sphere cannot be placed after many
// tries the region grows upward (more layers).
void insert_batch(System& system, const Scene& scene, gsl_rng* rng, std::size_t count) {
  const Container& box = system.container();
  const double d = scene.particle_diameter_m;
  const double r_max = 0.5 * d * (1 + scene.diameter_spread);
  const double base = max_particle_top(system) + scene.feeding.insertion_gap_m;
  const double mean_volume = M_PI / 6.0 * d * d * d;
  double height = std::max(2.5 * r_max, static_cast<double>(count) * mean_volume /
                                             (box.cross_section_m2() * scene.feeding.packing_of_insertion));
  const double cell = 2 * r_max;
  const bool periodic = box.periodic();
  const int nx = periodic ? std::max(1, static_cast<int>(std::floor(box.period_m.x() / cell))) : 0;
  const int ny = periodic ? std::max(1, static_cast<int>(std::floor(box.period_m.y() / cell))) : 0;
  auto cell_index = [&](const Vec3& x, int& ix, int& iy, int& iz) {
    if (periodic) {
      ix = static_cast<int>(std::floor((x.x() + 0.5 * box.period_m.x()) / box.period_m.x() * nx)) % nx;
      iy = static_cast<int>(std::floor((x.y() + 0.5 * box.period_m.y()) / box.period_m.y() * ny)) % ny;
    } else {
      ix = static_cast<int>(std::floor(x.x() / cell));
      iy = static_cast<int>(std::floor(x.y() / cell));
    }
    iz = static_cast<int>(std::floor((x.z() - base) / cell));
  };
  auto key = [](int ix, int iy, int iz) {
    return (static_cast<std::int64_t>(ix) + (1 << 20)) | ((static_cast<std::int64_t>(iy) + (1 << 20)) << 21) |
           ((static_cast<std::int64_t>(iz) + (1 << 20)) << 42);
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  std::vector<Vec3> placed;
  std::vector<double> radii;
  placed.reserve(count);
  const double spread = scene.diameter_spread;
  for (std::size_t q = 0; q < count; ++q) {
    const double r = 0.5 * d * (1 + spread * (2 * gsl_rng_uniform(rng) - 1));
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 500 == 0) height *= 1.25;  // crowded: add room above
      Vec3 x;
      if (box.cylinder()) {
        const double reach = box.cylinder_radius_m - r;
        const double rho = reach * std::sqrt(gsl_rng_uniform(rng));
        const double theta = 2 * M_PI * gsl_rng_uniform(rng);
        x = Vec3(rho * std::cos(theta), rho * std::sin(theta), 0);
      } else {
        x = Vec3((gsl_rng_uniform(rng) - 0.5) * box.period_m.x(), (gsl_rng_uniform(rng) - 0.5) * box.period_m.y(), 0);
      }
      x.z() = base + r + (height - 2 * r) * gsl_rng_uniform(rng);
      int ix, iy, iz;
      cell_index(x, ix, iy, iz);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            int cx = ix + dx, cy = iy + dy;
            if (periodic) {
              cx = (cx + nx) % nx;
              cy = (cy + ny) % ny;
            }
            auto it = grid.find(key(cx, cy, iz + dz));
            if (it == grid.end()) continue;
            for (std::size_t other : it->second) {
              const Vec3 sep = box.minimum_image(placed[other] - x);
              const double reach = r + radii[other];
              if (sep.squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      grid[key(ix, iy, iz)].push_back(placed.size());
      placed.push_back(x);
      radii.push_back(r);
      break;
    }
  }
  // Add the batch in spatial order (layers of one cell from the bottom, rows in y, then x), not in the order
  // the random draws placed it. A batch keeps its layering while it falls and settles and each batch lands on
  // the previous one, so the particle arrays stay roughly sorted by height: a particle's neighbours are
  // near it in memory, and the contact loop's reads of their state hit the caches. On the settled 45,000-sphere
  // base packing the random order cost 1.5-1.7x the time per step of a spatially sorted one
  // (bench/BENCHMARKS.md). The draws, and so the placed spheres, are the same in either order.
  struct CellOf {
    int iz, iy, ix;
  };
  std::vector<CellOf> cell_of(placed.size());
  for (std::size_t q = 0; q < placed.size(); ++q) cell_index(placed[q], cell_of[q].ix, cell_of[q].iy, cell_of[q].iz);
  std::vector<std::size_t> order(placed.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const CellOf& ca = cell_of[a];
    const CellOf& cb = cell_of[b];
    if (ca.iz != cb.iz) return ca.iz < cb.iz;
    if (ca.iy != cb.iy) return ca.iy < cb.iy;
    if (ca.ix != cb.ix) return ca.ix < cb.ix;
    return a < b;  // a total order: the same scene and seed always give the same arrays
  });
  for (std::size_t q : order)
    system.add_particle(placed[q], scene.feeding.initial_velocity_m_s, Vec3::Zero(), radii[q], scene.particle_density_kg_m3);
}

int run_feeding(const Scene& scene, const std::string& out_path, int threads, bool quiet, bool resume) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const StopSignals stop_signals;
  System system = make_system(scene);
  Rng rng = make_rng(scene.seed);
  ProtocolState st;
  // A file at out_path is always a finished run (RunFile renames it into place only when it is complete).
  // Resuming it does nothing, even if a kill between that rename and the checkpoint's removal left one behind.
  if (resume && std::filesystem::exists(out_path)) {
    try {
      h5::File f(out_path, h5::Mode::Read);
      if (f.root().attribute_string("status") == "finished") {
        std::filesystem::remove(checkpoint_path(out_path));
        if (!quiet) std::cerr << "dem: " << out_path << " is already finished; nothing to resume\n";
        return 0;
      }
    } catch (const h5::Error&) {
      // unreadable: run it again below
    }
  }
  const bool have_checkpoint = resume && std::filesystem::exists(checkpoint_path(out_path));
  if (resume && !have_checkpoint && !quiet)
    std::cerr << "dem: no checkpoint for " << out_path << ": starting from the beginning\n";
  if (have_checkpoint) {
    st = read_checkpoint(out_path, system, rng.get());
    if (!quiet) std::cerr << "dem: resuming " << out_path << " after batch " << st.batches_done << " of " << scene.feeding.batches << "\n";
  } else {
    system.prepare();
  }
  // The run file (out_path.part until it is finished) is rewritten from the checkpoint on resume: it can
  // always be regenerated, whatever state a kill left it in.
  RunFile out(out_path, scene, threads);
  {
    h5::Group root = out.root();
    h5::Group bg = root.create_group("batches");
    write_batches(bg, st.batches);
    out.flush();
  }
  const double wall_before = st.wall_time_s;
  const FeedingSettings& feed = scene.feeding;
  const std::int64_t batches = feed.batches;
  const std::int64_t first_batch = st.batches_done;
  // Fill-height mode: done once the free surface has reached the target.
  auto target_reached = [&] {
    return feed.by_fill_height() && !st.batches.empty() && st.batches.back().fill_height_m >= feed.fill_height_m;
  };
  try {
    for (std::int64_t b = first_batch; b < batches && !target_reached(); ++b) {
      const auto batch_start = Clock::now();
      const std::uint64_t steps_before = system.step_count();
      const std::int64_t count = feed.batch_particles(b);
      insert_batch(system, scene, rng.get(), static_cast<std::size_t>(count));
      const SettleResult settled = settle(system, scene);
      st.batches.push_back(record_batch(system, scene, settled));
      // Renumber the whole packing in spatial order. Each batch goes in spatially ordered (insert_batch), but
      // the particles move while they fall and settle, and a settled packing in its own order cost 1.2x the
      // time per step of the same packing sorted (bench/BENCHMARKS.md). Before the checkpoint, so that a
      // resumed run starts from the same arrays as one that was never stopped.
      system.sort_spatially();
      st.batches_done = b + 1;
      st.wall_time_s = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
      write_checkpoint(out_path, system, rng.get(), st);
      {
        h5::Group root = out.root();
        h5::Group bg = root.open_group("batches");
        write_batches(bg, st.batches);
        out.flush();
      }
      const double batch_wall = std::chrono::duration<double>(Clock::now() - batch_start).count();
      const double steps_per_s = static_cast<double>(system.step_count() - steps_before) / std::max(batch_wall, 1e-9);
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      // A batch costs about as much as the particles it settles, so batch k weighs k: the time left is the
      // elapsed time scaled by the weights of the batches to come over those done in this process.
      const BatchRecord& last = st.batches.back();
      const double expected_batches =
          feed.by_fill_height() && last.fill_height_m > 0
              ? std::min<double>(static_cast<double>(batches),
                                 std::ceil(feed.fill_height_m / (last.fill_height_m / static_cast<double>(b + 1))))
              : static_cast<double>(batches);
      auto weight = [](double from, double to) { return 0.5 * (to * (to + 1) - from * (from + 1)); };  // sum k, from < k <= to
      const double done_weight = weight(static_cast<double>(first_batch), static_cast<double>(b + 1));
      const double left = done_weight > 0 ? elapsed * weight(static_cast<double>(b + 1), expected_batches) / done_weight : 0;
      if (!settled.settled)
        std::cerr << "dem: warning: batch " << b + 1 << " did not meet the settling criterion within "
                  << scene.feeding.settle.max_time_s << " s (feeding.settle.max_time); recorded as unsettled\n";
      if (!quiet) {
        const BatchRecord& r = last;
        std::fprintf(stderr,
                     "dem: batch %lld/%.0f  N=%lld  t=%.3f s  %s after %.3f s  bottom %.1f Pa  fill %.1f mm  "
                     "%.0f steps/s  left ~%s\n",
                     static_cast<long long>(b + 1), expected_batches, static_cast<long long>(r.n_particles),
                     r.time_s, settled.settled ? "settled" : "time limit", r.settle_time_s, r.bottom_stress_Pa,
                     1e3 * r.fill_height_m, steps_per_s, format_duration(std::max(0.0, left)).c_str());
      }
    }
    if (feed.by_fill_height() && !target_reached())
      std::cerr << "dem: warning: the fill height " << feed.fill_height_m << " m was not reached in feeding.max_batches = "
                << batches << " batches\n";
    write_final_measurements(out, system, scene);
  } catch (const SimulationError& e) {
    out.fail(e.what());
    throw;
  } catch (const Interrupted& stop) {
    out.root().set_attribute("status", "interrupted");
    out.flush();
    if (st.batches_done > 0)
      std::cerr << "dem: stopped by signal " << stop.signal << " after batch " << st.batches_done << "; the checkpoint "
                << checkpoint_path(out_path) << " is kept: continue with dem run --resume\n";
    else
      std::cerr << "dem: stopped by signal " << stop.signal << " before the first batch finished; nothing to keep\n";
    return 128 + stop.signal;
  }
  st.wall_time_s = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
  out.finish(system, st.wall_time_s);
  std::filesystem::remove(checkpoint_path(out_path));
  if (!quiet)
    std::cerr << "dem: finished " << out_path << ": " << system.particles().size() << " particles, "
              << system.step_count() << " steps, " << format_duration(st.wall_time_s) << "\n";
  return 0;
}

}  // namespace dem
