// Basic types of the engine. SI units everywhere (m, kg, s, N, Pa).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <algorithm>
#include <cstddef>

#include "float_semantics.hpp"  // the build refuses -ffast-math and the like

namespace dem {

using Vec3 = Eigen::Vector3d;

// Room for n elements before a resize of a per-pair buffer: one that must grow gets an eighth more than n
// (and at least twice its old capacity, std::vector's own growth). A buffer first sized to its list exactly
// was moved to fresh pages (copied and page-faulted) at the next rebuild of a settled packing, whose pair
// count creeps up by a few dozen; for the base packing's buffers that took longer than the rebuild itself
// (bench/BENCHMARKS.md, ninth session).
template <class Vector>
void make_room(Vector& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(std::max(n + n / 8, 2 * v.capacity()));
}

}  // namespace dem
