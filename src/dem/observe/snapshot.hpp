// A packing as the observers see it: particle positions and radii, the container, and the list of contacts
// with their forces. It is built either from a live System or from a run file's /particles and /contacts,
// so that `dem profile` recomputes exactly what the run measured, without re-simulating.
#pragma once

#include <cstdint>
#include <vector>

#include "boundary/container.hpp"
#include "types.hpp"

namespace dem {

class System;

struct ContactRecord {
  std::int64_t i = 0;
  std::int64_t j = 0;           // partner particle, or kFloor / kSideWall
  Vec3 point{0, 0, 0};          // pairs: middle of the overlap; walls: on the wall's surface
  Vec3 normal{0, 0, 1};         // unit, from i towards j or the wall
  Vec3 force{0, 0, 0};          // total contact force on i (N)
  Vec3 tangential{0, 0, 0};     // its tangential part (N)
  double normal_force_N = 0;    // |F_n|
  double overlap_m = 0;
  bool sliding = false;
  static constexpr std::int64_t kFloor = -1;
  static constexpr std::int64_t kSideWall = -2;
  bool is_wall() const { return j < 0; }
};

struct Snapshot {
  Container container;
  double wall_friction = 0;  // mu_w, for the wall mobilisation
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<ContactRecord> contacts;  // each pair once (i < j), then wall contacts, grouped by particle i
};

// Contacts of the current state (only pairs and walls actually in contact).
Snapshot take_snapshot(const System& system);

}  // namespace dem
