// Basic types of the engine. SI units everywhere (m, kg, s, N, Pa).
#pragma once

#include <Eigen/Core>

namespace dem {

using Vec3 = Eigen::Vector3d;

}  // namespace dem
