// The feeding protocol's insertion of a batch (dem::insert_batch), in process: the spheres do not overlap,
// lie inside the cylinder, and are added in spatial order (layers from the bottom), which keeps a packing's
// neighbours near each other in the particle arrays (the cost of the random order: bench/BENCHMARKS.md).
#include <gtest/gtest.h>

#include <cmath>

#include "protocol/insertion.hpp"
#include "protocol_support.hpp"

namespace {

using dem::Vec3;

struct InsertedBatch {
  dem::Scene scene;
  std::vector<Vec3> x;
  std::vector<double> r;
};

// 3,000 spheres of the base case (d = 2 mm, D = 20 d) into the empty silo: about 16 layers of 190.
InsertedBatch insert_base_case_batch(std::size_t count) {
  InsertedBatch b{dem::load_scene(protocol_test::kSource + "/study/scenes/cylinder.yaml"), {}, {}};
  dem::System system = dem::make_system(b.scene);
  const dem::Rng rng = dem::make_rng(7);  // the protocol's generator, seeded as a scene's seed seeds it
  dem::insert_batch(system, b.scene, rng.get(), count);
  b.x = system.particles().position;
  b.r = system.particles().radius;
  return b;
}

TEST(Insertion, BatchDoesNotOverlapAndLiesInsideTheCylinder) {
  const InsertedBatch b = insert_base_case_batch(3000);
  ASSERT_EQ(b.x.size(), 3000u);
  const double R = b.scene.system.container.cylinder_radius_m;
  std::size_t overlaps = 0, outside = 0;
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    // 1e-12 m: round-off of rho cos(theta) at R = 2 cm; any real misplacement is a fraction of a radius.
    if (std::hypot(b.x[i].x(), b.x[i].y()) + b.r[i] > R + 1e-12 || b.x[i].z() - b.r[i] < 0) ++outside;
    for (std::size_t j = i + 1; j < b.x.size(); ++j)
      if ((b.x[i] - b.x[j]).norm() < b.r[i] + b.r[j]) ++overlaps;
  }
  EXPECT_EQ(overlaps, 0u);
  EXPECT_EQ(outside, 0u);
}

TEST(Insertion, BatchIsAddedInLayersFromTheBottom) {
  const std::size_t n = 3000;
  const InsertedBatch b = insert_base_case_batch(n);
  const double d = b.scene.particle_diameter_m;
  const double cell = d * (1 + b.scene.diameter_spread);  // the layer height insert_batch sorts by
  // Layers of one cell added from the bottom: a particle can lie at most one cell below its predecessor
  // (same layer). In the order of the random draws about half the particles would break this.
  std::size_t out_of_order = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (b.x[i].z() < b.x[i - 1].z() - cell) ++out_of_order;
  EXPECT_EQ(out_of_order, 0u);
  // What the order is for: near neighbours (centres within 1.5 d) are near in the arrays. With ~190 spheres a
  // layer they are at most two layers apart (~400 places, mean ~100); in random order the mean index distance
  // of any two particles is n/3 = 1000. The bound n/10 separates the two with a wide margin either side.
  double sum = 0;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((b.x[i] - b.x[j]).norm() < 1.5 * d) {
        sum += static_cast<double>(j - i);
        ++pairs;
      }
  ASSERT_GT(pairs, n);  // the batch is dense enough to have neighbours at all
  const double mean_index_distance = sum / static_cast<double>(pairs);
  std::cout << "mean index distance of neighbours: " << mean_index_distance << " over " << pairs << " pairs\n";
  EXPECT_LT(mean_index_distance, n / 10.0);
}

}  // namespace
