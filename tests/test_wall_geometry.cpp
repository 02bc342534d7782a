// The walls' geometry (boundary/walls.hpp) against the closed forms: a sphere of radius r at x.
//   floor z = h:       delta = r - (z - h), n = -e_z, contact point (x, y, h), through when z < h - r;
//   cylinder rho = R:  delta = rho + r - R, n = (x, y, 0)/rho, contact point R n + z e_z, through when
//                      rho > R + r.
// The cases are chosen so that every value is exact in binary (a 3-4-5 triangle, dyadic lengths): the
// comparisons are exact, apart from the contact point on the cylinder (two roundings: 1 ulp of R each).
#include <gtest/gtest.h>

#include <cmath>

#include "boundary/walls.hpp"

namespace dem {
namespace {

TEST(WallGeometry, Floor) {
  const FloorWall floor{0.5};
  const Vec3 x(0.25, -0.75, 0.625);
  EXPECT_EQ(floor.overlap(x, 0.25), 0.125);       // 0.25 - (0.625 - 0.5)
  EXPECT_EQ(floor.overlap(x, 0.0625), -0.0625);   // above the floor: no contact
  EXPECT_EQ(FloorWall::normal(), Vec3(0, 0, -1));
  EXPECT_EQ(wall_contact_point(x, 0.25, floor.overlap(x, 0.25), FloorWall::normal()), Vec3(0.25, -0.75, 0.5));
  EXPECT_FALSE(floor.passed(x, 0.25));
  EXPECT_FALSE(floor.passed(Vec3(0, 0, 0.375), 0.25));  // centre below the plane, the sphere still across it
  EXPECT_TRUE(floor.passed(Vec3(0, 0, 0.125), 0.25));   // wholly below
}

TEST(WallGeometry, Cylinder) {
  const CylinderWall cylinder{5.0};
  const Vec3 x(3.0, 4.0, 7.0);  // rho = 5 exactly
  EXPECT_EQ(CylinderWall::axis_distance(x), 5.0);
  EXPECT_EQ(cylinder.overlap(x, 0.5), 0.5);
  EXPECT_EQ(CylinderWall::normal(x), Vec3(0.6, 0.8, 0));
  EXPECT_EQ(CylinderWall::normal(Vec3(0, 0, 1)), Vec3(1, 0, 0));  // on the axis: e_x
  const Vec3 point = wall_contact_point(Vec3(1.5, 2.0, 7.0), 0.5, cylinder.overlap(Vec3(1.5, 2.0, 7.0), 0.5),
                                        CylinderWall::normal(Vec3(1.5, 2.0, 7.0)));
  EXPECT_LT((point - Vec3(3.0, 4.0, 7.0)).norm(), 4 * std::ldexp(1.0, -50));  // on the wall, R n + z e_z
  EXPECT_LT(cylinder.overlap(Vec3(1.5, 2.0, 7.0), 0.5), 0);  // rho = 2.5: inside, no contact
  EXPECT_FALSE(cylinder.passed(Vec3(3.0, 4.0, 0), 0.5));
  EXPECT_TRUE(cylinder.passed(Vec3(3.6, 4.8, 0), 0.5));  // rho = 6 > R + r = 5.5
  EXPECT_DOUBLE_EQ(cylinder.lateral_area(0.5), 2 * M_PI * 5.0 * 0.5);
}

}  // namespace
}  // namespace dem
