// Measurements do not change the state they measure (docs/physics.md §12): System::prepare(), which the
// feeding run calls to refresh the per-contact forces before it writes the final measurements (and which
// starts every run), evaluates the forces without advancing the tangential histories. It used to add one
// increment u_t dt to every contact's history without a drift, so writing the final measurements twice
// changed the state, and the final state written after them was not the one the run reached.
#include <gtest/gtest.h>

#include <vector>

#include "dem_test_support.hpp"

namespace dem {
namespace {

using test::kRadius;

// Three spheres in a cylinder on the floor, sliding and spinning against each other, the floor and the wall
// (Table 1's law: friction 0.3, model A rolling), so that every kind of history is non-zero and changing.
System sliding_cluster() {
  SystemSettings s;
  s.container.floor = true;
  s.container.side = SideWall::Cylinder;
  s.container.cylinder_radius_m = 4 * kRadius;
  System sys(s);
  // Resting 1 um in the floor; the first two overlap by 0.3 um and approach at 2 mm/s while sliding past
  // each other at 2 cm/s; the third runs into the cylinder wall at 1 cm/s while sliding along it.
  const double z = kRadius - 1e-6;
  sys.add_particle(Vec3(-kRadius + 1.5e-7, 0, z), Vec3(1e-3, 0.02, 0), Vec3(0, 3, 1), kRadius, test::kDensity);
  sys.add_particle(Vec3(kRadius - 1.5e-7, 0, z), Vec3(-1e-3, 0, 0), Vec3(1, 0, 0), kRadius, test::kDensity);
  sys.add_particle(Vec3(0, 3 * kRadius + 1e-6, z), Vec3(0.01, 0.01, 0), Vec3(0, 0, 2), kRadius, test::kDensity);
  sys.prepare();
  return sys;
}

struct State {
  std::vector<Vec3> x, v, w, pair_history, floor_history, wall_history;
  bool operator==(const State&) const = default;
};

State state_of(const System& sys) {
  State st;
  const Particles& p = sys.particles();
  st.x = p.position, st.v = p.velocity, st.w = p.angular_velocity;
  auto vectors = [](const HistoryStore& h, std::vector<Vec3>& out) {
    for (std::size_t k = 0; k < h.size(); ++k) out.push_back(h.vec(k, 0));
  };
  vectors(sys.neighbors().history, st.pair_history);
  vectors(sys.wall_contacts().history[WallContacts::Floor], st.floor_history);
  vectors(sys.wall_contacts().history[WallContacts::Cylinder], st.wall_history);
  return st;
}

bool any_nonzero(const std::vector<Vec3>& v) {
  for (const Vec3& x : v)
    if (x != Vec3::Zero()) return true;
  return false;
}

// Bitwise: a measurement is not allowed to change a single bit of the state.
TEST(Measurement, PrepareTwiceLeavesTheStateIdentical) {
  System sys = sliding_cluster();
  sys.advance(20);
  const State before = state_of(sys);
  ASSERT_TRUE(any_nonzero(before.pair_history));
  ASSERT_TRUE(any_nonzero(before.floor_history));
  ASSERT_TRUE(any_nonzero(before.wall_history));
  sys.prepare();
  const std::vector<Vec3> force = sys.particles().force, torque = sys.particles().torque;
  sys.prepare();
  const State after = state_of(sys);
  EXPECT_TRUE(after.x == before.x && after.v == before.v && after.w == before.w) << "prepare() moved the particles";
  EXPECT_TRUE(after.pair_history == before.pair_history) << "prepare() changed a pair history";
  EXPECT_TRUE(after.floor_history == before.floor_history) << "prepare() changed a floor history";
  EXPECT_TRUE(after.wall_history == before.wall_history) << "prepare() changed a cylinder history";
  // The second measurement sees what the first saw (prepare() does overwrite the forces, with those of the
  // full-step velocities: the feeding run measures only at its end, after its last step).
  EXPECT_TRUE(sys.particles().force == force);
  EXPECT_TRUE(sys.particles().torque == torque);
}

}  // namespace
}  // namespace dem
