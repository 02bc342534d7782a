// The container's walls as one piece: a type per boundary (the floor, the cylinder), each giving for a sphere
// of centre x and radius r its overlap with the wall, the unit normal from the centre towards the wall, the
// contact point on the wall's surface and whether the sphere has passed through the wall. The force sweep
// (step/forces.cpp), the reference stepper, the blow-up checks (step/system.cpp), the snapshots and the measurements
// take the geometry from here and then call the same contact law as a pair (the wall is the j side with
// infinite radius, mass and inertia, docs/physics.md §2.6; LAMMPS fix_wall_gran: the wall computes its
// geometry, the model is the pair's).
//
// The expressions are the ones the sweep has always used, in the same order, so that the bits do not change.
#pragma once

#include <cmath>

#include "boundary/container.hpp"
#include "types.hpp"

namespace dem {

// The plane z = height, the particles above it; the normal towards it is -e_z.
struct FloorWall {
  double height_m = 0;
  static FloorWall of(const Container& c) { return {c.floor_height_m}; }

  // delta = r - (z - height): > 0 when the sphere touches the floor.
  double overlap(const Vec3& x, double r) const { return r - (x.z() - height_m); }
  static Vec3 normal() { return Vec3(0, 0, -1); }
  // The sphere lies wholly below the plane: it fell through.
  bool passed(const Vec3& x, double r) const { return x.z() < height_m - r; }
};

// The side wall rho = R about the z axis, the particles inside it; the normal towards it is e_rho.
struct CylinderWall {
  double radius_m = 0;
  static CylinderWall of(const Container& c) { return {c.cylinder_radius_m}; }

  // rho = sqrt(x^2 + y^2), rather than std::hypot, whose guards against overflow and underflow are moot for
  // a container's coordinates (1e-150 < |x| < 1e150 m) and cost a share of the step (bench/BENCHMARKS.md).
  static double axis_distance(const Vec3& x) { return std::sqrt(x.x() * x.x() + x.y() * x.y()); }
  // delta = rho + r - R, from rho (the sweep computes rho once for the overlap and, if any, the normal).
  double overlap_at(double rho, double r) const { return rho + r - radius_m; }
  double overlap(const Vec3& x, double r) const { return overlap_at(axis_distance(x), r); }
  // e_rho = (x, y, 0) / rho; on the axis (rho = 0, only a sphere wider than the cylinder touches it there)
  // any horizontal direction, e_x.
  static Vec3 normal_at(const Vec3& x, double rho) {
    return rho > 0 ? Vec3(x.x() / rho, x.y() / rho, 0) : Vec3(1, 0, 0);
  }
  static Vec3 normal(const Vec3& x) { return normal_at(x, axis_distance(x)); }
  // The sphere lies wholly outside the cylinder: it passed through the wall.
  bool passed(const Vec3& x, double r) const { return axis_distance(x) > radius_m + r; }
  // The wall's area between two heights dz apart (the wall stress of a slab).
  double lateral_area(double dz) const { return 2 * M_PI * radius_m * dz; }
};

// Either wall: the point of contact on the wall's surface, x + (r - delta) n.
inline Vec3 wall_contact_point(const Vec3& x, double r, double overlap, const Vec3& normal) {
  return x + (r - overlap) * normal;
}

}  // namespace dem
