// The feeding protocol's insertion of a batch (dem::insert_batch), in process: the spheres do not overlap,
// lie inside the cylinder, and are added in spatial order (layers from the bottom), which keeps a packing's
// neighbours near each other in the particle arrays (the cost of the random order: bench/BENCHMARKS.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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
InsertedBatch insert_base_case_batch(std::size_t count, const std::vector<std::string>& overrides = {},
                                     std::uint64_t seed = 7) {
  InsertedBatch b{dem::load_scene(protocol_test::kSource + "/study/scenes/cylinder.yaml", overrides), {}, {}};
  dem::System system = dem::make_system(b.scene);
  const dem::Rng rng = dem::make_rng(seed);  // the protocol's generator, seeded as a scene's seed seeds it
  dem::insert_batch(system, b.scene, rng.get(), count);
  b.x = system.particles().position;
  b.r = system.particles().radius;
  return b;
}

// No two spheres overlap, and every one lies inside the cylinder and above the floor.
void expect_no_overlap_inside_the_cylinder(const InsertedBatch& b) {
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

TEST(Insertion, BatchDoesNotOverlapAndLiesInsideTheCylinder) {
  const InsertedBatch b = insert_base_case_batch(3000);
  ASSERT_EQ(b.x.size(), 3000u);
  expect_no_overlap_inside_the_cylinder(b);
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

// Polydisperse batches (particles.diameter_spread s: diameters uniform in d(1 +- s)). The diameters lie in
// the range and have the uniform distribution's moments: mean d, variance s^2 d^2 / 3. With n = 3000 draws
// the sample mean's standard error is s d / sqrt(3 n) = 0.5% of d at s = 0.5 and the sample variance's about
// sqrt(4/5)/sqrt(n) = 1.6% of its value: the tolerances, 1.5% and 6%, are 3 and 4 standard errors. Spheres
// of different sizes do not overlap (each pair is tested with its own radii) and lie inside the cylinder.
TEST(Insertion, PolydisperseDiametersAreUniformInTheRangeAndDoNotOverlap) {
  const double s = 0.5;
  const InsertedBatch b = insert_base_case_batch(3000, {"particles.diameter_spread=0.5"});
  ASSERT_EQ(b.x.size(), 3000u);
  const double d = b.scene.particle_diameter_m;
  double sum = 0, sum2 = 0;
  std::size_t out_of_range = 0;
  for (double r : b.r) {
    if (2 * r < d * (1 - s) || 2 * r > d * (1 + s)) ++out_of_range;
    sum += 2 * r;
  }
  const double n = static_cast<double>(b.r.size()), mean = sum / n;
  for (double r : b.r) sum2 += (2 * r - mean) * (2 * r - mean);
  EXPECT_EQ(out_of_range, 0u);
  EXPECT_NEAR(mean / d, 1.0, 0.015);
  EXPECT_NEAR(sum2 / (n - 1) / (s * s * d * d / 3), 1.0, 0.06);
  expect_no_overlap_inside_the_cylinder(b);
}

// The inserted cloud's packing fraction is feeding.insertion_packing for a polydisperse batch as for equal
// spheres: the region's height is the batch's volume over (packing x cross section), with the mean volume of
// the distribution, (pi/6) d^3 (1 + s^2). Measured as the spheres' volume over the cross section times the
// height from the region's bottom (the insertion gap, the silo being empty) to the highest sphere top; the
// highest of 3000 tops lies within about 1/3000 of the height of the region's top: 3% holds the target with
// margin. At 0.15 the region never grows (it grows by 1.25 after 500 failed tries in a row, which the base
// scene's 0.3 reaches near the end of a batch: its cloud packs at 0.24, reported with the test). With d^3
// alone the region was set for 0.15 (1 + s^2): 1.25 times the target at s = 0.5 (measured 0.189), 1.81 times
// at s = 0.9 (0.27, crowded enough to grow by trial and error: 0.176).
TEST(Insertion, PolydisperseCloudHasTheScenesInsertionPacking) {
  for (double s : {0.0, 0.5, 0.9}) {
    SCOPED_TRACE("diameter_spread = " + std::to_string(s));
    const InsertedBatch b = insert_base_case_batch(
        3000, {"particles.diameter_spread=" + std::to_string(s), "feeding.insertion_packing=0.15",
               "time.step=1e-6"});  // below the limit of s = 0.9's smallest spheres, d/10 (2.4e-6 s)
    double volume = 0, top = 0;
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      volume += 4.0 / 3.0 * M_PI * b.r[i] * b.r[i] * b.r[i];
      top = std::max(top, b.x[i].z() + b.r[i]);
    }
    const double area = b.scene.system.container.cross_section_m2();
    const double packing = volume / (area * (top - b.scene.feeding.insertion_gap_m));
    std::cout << "spread " << s << ": cloud packing " << packing << " (target 0.15)\n";
    EXPECT_NEAR(packing / b.scene.feeding.packing_of_insertion, 1.0, 0.03);
  }
}

// Reproducibility: the same seed gives the same diameters and positions (bitwise); another seed other ones.
TEST(Insertion, PolydisperseBatchIsTheSameForTheSameSeed) {
  const std::vector<std::string> spread{"particles.diameter_spread=0.3"};
  const InsertedBatch a = insert_base_case_batch(500, spread, 11), b = insert_base_case_batch(500, spread, 11),
                      c = insert_base_case_batch(500, spread, 12);
  EXPECT_EQ(a.r, b.r);
  EXPECT_EQ(a.x, b.x);
  std::vector<double> ra = a.r, rc = c.r;
  std::sort(ra.begin(), ra.end());
  std::sort(rc.begin(), rc.end());
  EXPECT_NE(ra, rc);
}

}  // namespace
