// A scene: everything a run needs, read from YAML (SI units), validated, with every default filled in.
// The keys are documented in docs/scene.md; scene_to_yaml writes the resolved scene back (stored in runs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scene_reader.hpp"
#include "system.hpp"

namespace dem {

struct ExplicitParticle {
  Vec3 position_m{0, 0, 0};
  Vec3 velocity_m_s{0, 0, 0};
  Vec3 angular_velocity_rad_s{0, 0, 0};
  double radius_m = 0;
};

// Settling criterion of one batch (physics.md §4 "at rest"): mean kinetic energy per particle below a
// threshold in units of m g d, and the bottom force steady to a relative tolerance over a window.
struct SettleSettings {
  double kinetic_energy_per_mgd = 1e-4;
  double force_tolerance = 1e-3;  // relative change of the floor force over the window
  double window_s = 0.02;
  double min_time_s = 0.05;
  double max_time_s = 2.0;
  double check_interval_s = 0.002;  // how often the criterion is evaluated
};

struct FeedingSettings {
  bool enabled = false;
  std::int64_t total_particles = 0;
  std::int64_t batches = 1;
  double insertion_gap_m = 0;     // bottom of the insertion region above the highest particle top
  double packing_of_insertion = 0.3;  // packing fraction of the inserted cloud (sets the region's height)
  Vec3 initial_velocity_m_s{0, 0, 0};
  SettleSettings settle;
};

struct MeasureSettings {
  double slab_height_m = 6e-3;  // paper: 3 d
};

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
// The resolved scene as YAML (every key, defaults filled in): parse_scene(scene_to_yaml(s)) reproduces s.
std::string scene_to_yaml(const Scene& scene);

// Builds the system with the scene's explicit particles added.
System make_system(const Scene& scene);

}  // namespace dem
