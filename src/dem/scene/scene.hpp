// A scene: everything a run needs, read from YAML (SI units), validated, with every default filled in.
// The keys are documented in docs/scene.md; scene_to_yaml writes the resolved scene back (stored in runs).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scene/scene_reader.hpp"
#include "step/system.hpp"

namespace dem {

struct ExplicitParticle {
  Vec3 position_m{0, 0, 0};
  Vec3 velocity_m_s{0, 0, 0};
  Vec3 angular_velocity_rad_s{0, 0, 0};
  double radius_m = 0;
};

// Settling criterion of one batch (docs/scene.md, feeding.settle): mean kinetic energy per particle below a
// threshold in units of m g d, the bottom force steady to a relative tolerance over a window, and floor and
// wall carrying at least half the weight (protocol/settling.hpp).
struct SettleSettings {
  double kinetic_energy_per_mgd = 1e-4;
  double force_tolerance = 1e-3;  // relative change of the floor force over the window
  double window_s = 0.02;
  double min_time_s = 0.05;
  double max_time_s = 2.0;
  double check_interval_s = 0.002;  // how often the criterion is evaluated
  // The steps between two checks: check_interval rounded to whole steps of `dt_s`, at least one (settle()).
  std::uint64_t steps_per_check(double dt_s) const {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(check_interval_s / dt_s)));
  }
  // The earliest time after a batch's insertion at which the criterion can hold (SettleCriterion::accepts): the
  // checks come every steps_per_check steps from the insertion on, and the floor force is compared over the
  // checks of a whole window, which the first check spans at the check window - dt/2 after it (and min_time).
  double earliest_acceptance_s(double dt_s) const {
    const double interval = static_cast<double>(steps_per_check(dt_s)) * dt_s;
    const double spanned = (1 + std::ceil((window_s - 0.5 * dt_s) / interval - 1e-9)) * interval;
    return std::max(spanned, std::ceil(min_time_s / interval - 1e-9) * interval);
  }
  // The check at which settle() stops at the latest: the first at or after max_time.
  double last_check_s(double dt_s) const {
    const double interval = static_cast<double>(steps_per_check(dt_s)) * dt_s;
    return std::max(1.0, std::ceil(max_time_s / interval - 1e-9)) * interval;
  }
};

// How much is fed: a number of particles (`particles`) or a target fill height (`fill_height`), in a
// number of batches (`batches`) or in batches of a size (`batch_size`). A fill-height run feeds batches of
// batch_size until the free surface reaches the target, at most max_batches of them.
struct FeedingSettings {
  bool enabled = false;
  std::int64_t total_particles = 0;   // 0 in fill-height mode
  double fill_height_m = 0;           // 0 in particle-count mode
  std::int64_t batches = 1;           // count mode: number of batches; height mode: the upper bound max_batches
  std::int64_t batch_size = 0;        // 0 when `batches` was given
  bool by_fill_height() const { return fill_height_m > 0; }
  // Particles in batch b (0-based): equal batches differing by at most one, or batch_size (the last one
  // takes the remainder in count mode).
  std::int64_t batch_particles(std::int64_t b) const {
    if (batch_size > 0)
      return by_fill_height() ? batch_size : std::min(batch_size, total_particles - b * batch_size);
    return total_particles / batches + (b < total_particles % batches ? 1 : 0);
  }
  double insertion_gap_m = 0;     // bottom of the insertion region above the highest particle top
  double packing_of_insertion = 0.3;  // packing fraction of the inserted cloud (sets the region's height)
  Vec3 initial_velocity_m_s{0, 0, 0};
  SettleSettings settle;
};

struct MeasureSettings {
  double slab_height_m = 6e-3;  // paper: 3 d
};

// The thinnest slab accepted, in particle diameters (scene key measure.slab_height, `dem profile --slab-height`):
// d/100 resolves the layering near a wall (~d/10) ten times over. Thinner slabs resolve nothing more, and their
// number grows as 1/h: a slab height given in the wrong unit (2e-9 for 2 mm) was accepted, and at the run's
// final measurement, after the whole simulation, its 4.5e7 slabs of a 9 cm fill would need ~19 GB (about 50
// doubles a slab: the accumulators and the datasets).
inline constexpr double kMinSlabHeightOverDiameter = 0.01;

// The study's time step in Rayleigh times of its spheres, dt/T_R: study/scenes/*.yaml step 1.69e-5 s, and the
// paper's material and spheres (d = 2 mm) have T_R = 8.636e-5 s (docs/physics.md §3), 0.1957, written to the
// three figures the scenes give their step in. A refused time step's message quotes it, with the step it gives
// for the refused scene's own spheres (check_time_step); the test Scene.StudyScenesStepTheQuotedFraction reads
// every study scene and fails when one steps another fraction (a step or a material changed without this).
inline constexpr double kStudyStepOverRayleighTime = 0.196;
// Above this dt/T_R a scene is warned about (dem check and dem run; scene_warnings): a contact is resolved in too
// few steps, though the step may still be below the stability limit (0.69 T_R for the paper's material, docs/scene.md).
inline constexpr double kWarnStepOverRayleighTime = 0.3;
// A feeding scene stepped below this many Rayleigh times (a twentieth of the study's 0.196) is warned about: its
// batches take 20 times the study's steps or more (docs/scene.md, "Stability limit").
inline constexpr double kWarnFeedingStepBelowRayleighTime = 0.01;

struct OutputSettings {
  double sample_interval_s = 0;         // 0: no periodic snapshots
  std::vector<double> sample_times_s;   // explicit snapshot times
};

struct Scene {
  std::uint64_t seed = 1;
  double duration_s = 0;      // plain runs: simulated time to integrate
  bool allow_unstable_dt = false;
  double impact_speed_m_s = 1.0;  // for derived scales and the stability check
  double particle_density_kg_m3 = 2500;
  double particle_diameter_m = 2e-3;
  double diameter_spread = 0;     // relative half-width of a uniform diameter distribution
  std::vector<ExplicitParticle> particles;
  FeedingSettings feeding;
  MeasureSettings measure;
  OutputSettings output;
  SystemSettings system;  // time step, gravity, skin, materials, container, contact models
};

// Parses and validates a scene tree. Throws SceneError naming the key path.
Scene parse_scene(const YAML::Node& root);
// Reads a scene file, applies "key.path=value" overrides, parses and validates it.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// What a valid scene does that it probably does not mean, one line each (dem check and dem run print them
// as warnings): a time.step above kWarnStepOverRayleighTime Rayleigh times, an output.sample_interval below
// time.step (a snapshot every step), a soft material for check.impact_speed, a settling window that no batch can
// span before feeding.settle.max_time.
std::vector<std::string> scene_warnings(const Scene& scene);
// The resolved scene as YAML (every key, defaults filled in; contact.tangential.lever_arm only where it is not
// the default "radius", which is what every older dem's runs used): parse_scene(scene_to_yaml(s)) reproduces s.
std::string scene_to_yaml(const Scene& scene);

// One key in which two resolved scenes (scene_to_yaml texts) differ: its dotted path (list elements by index,
// "particles.list[3].position") and its value in each, as written there ("(absent)" where one lacks the key).
struct SceneChange {
  std::string key, old_value, new_value;
};
// The keys in which `new_yaml` differs from `old_yaml`, in the order of old_yaml, then those only new_yaml has.
std::vector<SceneChange> scene_changes(const std::string& old_yaml, const std::string& new_yaml);
// Whether a feeding run's state after a batch (what its checkpoint holds) and everything it computes from
// there depend on the scene key: false only for output.*, time.duration (plain runs only), time.allow_unstable
// and check.impact_speed (they only accept or refuse the scene) and measure.slab_height (read only by the final
// measurements, after the last batch). docs/run-file.md, "The checkpoint".
bool affects_feeding_state(const std::string& key);

// Builds the system with the scene's explicit particles added.
System make_system(const Scene& scene);

}  // namespace dem
