// The container's geometry: which boundaries exist and where. The walls' material is in the scene.
//   floor     : plane z = floor_height_m, particles above it
//   cylinder  : side wall of radius R_c about the z axis
//   periodic  : minimum-image wrapping in x and y (box centred on the z axis, [-L/2, L/2)), optionally z
#pragma once

#include <cmath>

#include "types.hpp"

namespace dem {

enum class SideWall { None, Cylinder, Periodic };

struct Container {
  bool floor = false;
  double floor_height_m = 0;
  SideWall side = SideWall::None;
  double cylinder_radius_m = 0;
  Vec3 period_m{0, 0, 0};      // box lengths of the periodic directions, 0 for a non-periodic one
  Vec3 inverse_period{0, 0, 0};  // 1/L, or 0: lets one branch-free minimum-image formula serve all cases

  bool periodic() const { return side == SideWall::Periodic; }
  bool cylinder() const { return side == SideWall::Cylinder; }

  void set_period(const Vec3& lengths) {
    period_m = lengths;
    for (int a = 0; a < 3; ++a) inverse_period[a] = lengths[a] > 0 ? 1.0 / lengths[a] : 0.0;
  }

  // Cross-section S of the container (m^2): pi R_c^2, the periodic box area, or 0 for an open scene.
  double cross_section_m2() const {
    if (cylinder()) return M_PI * cylinder_radius_m * cylinder_radius_m;
    if (periodic()) return period_m.x() * period_m.y();
    return 0;
  }

  // Minimum image of a separation vector (identity for non-periodic directions).
  Vec3 minimum_image(Vec3 d) const {
    for (int a = 0; a < 3; ++a) d[a] -= period_m[a] * std::nearbyint(d[a] * inverse_period[a]);
    return d;
  }

  // Maps a position into the primary periodic box [-L/2, L/2) along the periodic directions. The rounding of
  // x/L + 1/2 can miss by one period within an ulp of an edge (L = 0.04 m: x = 0.02 - 3.5e-18 m went to
  // -0.02 - 3.5e-18 m, outside; x just below -L/2 stayed there), so the result is corrected by one period
  // where it fell outside: that shift is exact there (Sterbenz: |x| lies between L/2 and 2 L) and lands
  // inside, and it leaves every position the formula already placed inside as it was.
  Vec3 wrap(Vec3 x) const {
    for (int a = 0; a < 3; ++a)
      if (period_m[a] > 0) {
        const double half = 0.5 * period_m[a];
        x[a] -= period_m[a] * std::floor(x[a] * inverse_period[a] + 0.5);
        if (x[a] >= half) x[a] -= period_m[a];
        else if (x[a] < -half) x[a] += period_m[a];
      }
    return x;
  }
};

}  // namespace dem
