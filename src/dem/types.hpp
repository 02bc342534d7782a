// Basic types of the engine. SI units everywhere (m, kg, s, N, Pa).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace dem {

using Vec3 = Eigen::Vector3d;

}  // namespace dem
