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


// ---- Properties over many seeds, for both containers, equal and polydisperse spheres ----------------------

// A scene of study/scenes (cylinder.yaml: D = 20 d; periodic.yaml: a 20 d x 20 d periodic box) with overrides.
dem::Scene base_scene(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return dem::load_scene(protocol_test::kSource + "/study/scenes/" + file, overrides);
}

// Separation of two centres as the engine sees it: the nearest periodic image in a periodic box (written here
// from the box's definition, [-L/2, L/2) in x and y, not with the engine's Container::minimum_image).
double separation(const dem::Scene& scene, const Vec3& a, const Vec3& b) {
  Vec3 d = a - b;
  const auto& box = scene.system.container;
  if (box.periodic())
    for (int k = 0; k < 2; ++k) d[k] -= box.period_m[k] * std::round(d[k] / box.period_m[k]);
  return d.norm();
}

// Round-off allowance for the containment and contact tests: positions of order 1e-2 m carry errors of a few
// 1e-18 m (rho cos(theta), base + r + ...); 1e-12 m is a million times that and a billionth of a radius, so
// any real misplacement (a radius used for another sphere's, a draw over the whole cross-section) still shows.
constexpr double kRoundOff = 1e-12;

struct PropertyCount {
  std::size_t outside = 0, below_region = 0, overlaps = 0;
};

// Inserts two batches one after the other (the second onto the first, unsettled: its top is the highest
// sphere of the first's region) and checks each sphere of each batch: inside the container (cylinder:
// r_xy + r <= R with the sphere's own r; periodic box: the centre in the primary period [-L/2, L/2)), its
// bottom at least feeding.insertion_gap above the highest top before its batch, and no overlap (distance >=
// r_i + r_j, each pair with its own radii, across the periodic boundary) with any sphere inserted so far.
PropertyCount check_two_batches(const dem::Scene& scene, std::uint64_t seed, std::size_t per_batch) {
  dem::System system = dem::make_system(scene);
  const dem::Rng rng = dem::make_rng(seed);
  const auto& box = scene.system.container;
  PropertyCount c;
  for (int batch = 0; batch < 2; ++batch) {
    const std::size_t first = system.particles().size();
    double top = 0;  // the floor is at z = 0 (container.floor_height_m)
    for (std::size_t i = 0; i < first; ++i)
      top = std::max(top, system.particles().position[i].z() + system.particles().radius[i]);
    dem::insert_batch(system, scene, rng.get(), per_batch);
    const auto& x = system.particles().position;
    const auto& r = system.particles().radius;
    EXPECT_EQ(x.size(), first + per_batch);
    for (std::size_t i = first; i < x.size(); ++i) {
      if (box.cylinder()) {
        if (std::hypot(x[i].x(), x[i].y()) + r[i] > box.cylinder_radius_m + kRoundOff) ++c.outside;
      } else {
        for (int k = 0; k < 2; ++k)
          if (!(x[i][k] >= -0.5 * box.period_m[k] && x[i][k] < 0.5 * box.period_m[k])) ++c.outside;
      }
      if (x[i].z() - r[i] < top + scene.feeding.insertion_gap_m - kRoundOff) ++c.below_region;
      for (std::size_t j = 0; j < i; ++j)
        if (separation(scene, x[i], x[j]) < r[i] + r[j] - kRoundOff) ++c.overlaps;
    }
  }
  return c;
}

TEST(InsertionProperties, EverySphereIsInsideAboveThePileByTheGapAndOverlapsNone) {
  for (const char* file : {"cylinder.yaml", "periodic.yaml"})
    for (const char* spread : {"0", "0.5", "0.9"})
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        SCOPED_TRACE(std::string(file) + ", diameter_spread " + spread + ", seed " + std::to_string(seed));
        // A gap of 3 d, not the default 2 d: the test reads the scene's key, not the default. time.step: below
        // the stability limit of spread 0.9's smallest spheres (d/10: 2.4e-6 s).
        const dem::Scene scene = base_scene(file, {std::string("particles.diameter_spread=") + spread,
                                                   "feeding.insertion_gap=6e-3", "time.step=1e-6"});
        const PropertyCount c = check_two_batches(scene, seed, 600);
        EXPECT_EQ(c.outside, 0u);
        EXPECT_EQ(c.below_region, 0u);
        EXPECT_EQ(c.overlaps, 0u);
      }
}

// ---- The draws: uniform in the insertion region's volume --------------------------------------------------
//
// The first sphere of a batch into an empty container is never rejected, so its position is the raw draw.
// One such sphere for each of n = 2000 seeds gives n independent draws. In the cylinder the centre of a sphere
// of radius r is uniform in the disc of radius R - r (its accessible cross-section): t = (rho/(R - r))^2 and
// theta/(2 pi) are then uniform on [0, 1), as is z's position in the region, (z - base - r)/(H - 2r), with
// H = 2.5 r_max for a single sphere (the region's least height, far above one sphere's volume over the
// packing). In the periodic box x/L + 1/2 and y/L + 1/2 are uniform. Each is tested with a one-sample
// Kolmogorov-Smirnov test at the 0.1% level: D_n < sqrt(ln(2/alpha)/2)/sqrt(n) = 1.95/sqrt(n) = 0.0436 (the
// asymptotic critical value, accurate for n in the thousands). A radius drawn as u (R - r) instead of
// sqrt(u) (R - r) makes t = u^2, whose CDF sqrt(t) lies 0.25 above t at t = 1/4: D about 0.25, six times the
// bound (checked below on the same draws, and by hand with the code changed).

double ks_statistic_uniform(std::vector<double> u) {
  std::sort(u.begin(), u.end());
  const double n = static_cast<double>(u.size());
  double d = 0;
  for (std::size_t i = 0; i < u.size(); ++i)
    d = std::max({d, static_cast<double>(i + 1) / n - u[i], u[i] - static_cast<double>(i) / n});
  return d;
}

constexpr std::size_t kDraws = 2000;
const double kKsBound = std::sqrt(std::log(2.0 / 1e-3) / 2.0) / std::sqrt(static_cast<double>(kDraws));

struct Draws {
  std::vector<double> radial, angle, height, x, y;  // each mapped to [0, 1)
};

Draws first_draws(const dem::Scene& scene, std::uint64_t first_seed) {
  const auto& box = scene.system.container;
  const double d = scene.particle_diameter_m, r_max = 0.5 * d * (1 + scene.diameter_spread);
  const double base = scene.feeding.insertion_gap_m, H = 2.5 * r_max;
  Draws w;
  for (std::uint64_t seed = first_seed; seed < first_seed + kDraws; ++seed) {
    dem::System system = dem::make_system(scene);
    const dem::Rng rng = dem::make_rng(seed);
    dem::insert_batch(system, scene, rng.get(), 1);
    const Vec3 x = system.particles().position[0];
    const double r = system.particles().radius[0];
    w.height.push_back((x.z() - base - r) / (H - 2 * r));
    if (box.cylinder()) {
      const double rho = std::hypot(x.x(), x.y()), reach = box.cylinder_radius_m - r;
      w.radial.push_back(rho * rho / (reach * reach));
      w.angle.push_back(std::atan2(x.y(), x.x()) / (2 * M_PI) + (x.y() < 0 ? 1.0 : 0.0));
    } else {
      w.x.push_back(x.x() / box.period_m.x() + 0.5);
      w.y.push_back(x.y() / box.period_m.y() + 0.5);
    }
  }
  return w;
}

TEST(InsertionDraws, CylinderCentresAreUniformInTheAccessibleDiscAndInHeight) {
  for (const char* spread : {"0", "0.5"}) {
    SCOPED_TRACE(std::string("diameter_spread ") + spread);
    // Other seeds for each spread: the same seed draws the same position numbers whatever the spread.
    const Draws w = first_draws(base_scene("cylinder.yaml", {std::string("particles.diameter_spread=") + spread}),
                                spread == std::string("0") ? 1 : 1 + kDraws);
    ASSERT_EQ(w.radial.size(), kDraws);
    const double d_radial = ks_statistic_uniform(w.radial), d_angle = ks_statistic_uniform(w.angle),
                 d_height = ks_statistic_uniform(w.height);
    std::cout << "KS D: radial " << d_radial << ", angle " << d_angle << ", height " << d_height << " (bound "
              << kKsBound << ")\n";
    EXPECT_LT(d_radial, kKsBound);
    EXPECT_LT(d_angle, kKsBound);
    EXPECT_LT(d_height, kKsBound);
    // The test's power against a radius drawn as u (R - r): from these uniform t, such a draw gives t^2.
    std::vector<double> linear_radius;
    for (double t : w.radial) linear_radius.push_back(t * t);
    EXPECT_GT(ks_statistic_uniform(linear_radius), 4 * kKsBound);
  }
}

TEST(InsertionDraws, PeriodicBoxCentresAreUniformOverOnePeriodAndInHeight) {
  for (const char* spread : {"0", "0.5"}) {
    SCOPED_TRACE(std::string("diameter_spread ") + spread);
    const Draws w = first_draws(base_scene("periodic.yaml", {std::string("particles.diameter_spread=") + spread}),
                                spread == std::string("0") ? 1 : 1 + kDraws);
    ASSERT_EQ(w.x.size(), kDraws);
    EXPECT_LT(ks_statistic_uniform(w.x), kKsBound);
    EXPECT_LT(ks_statistic_uniform(w.y), kKsBound);
    EXPECT_LT(ks_statistic_uniform(w.height), kKsBound);
  }
}

// Every inserted sphere starts with feeding.initial_velocity and no spin (docs/scene.md, feeding).
TEST(InsertionDraws, InsertedSpheresHaveTheScenesInitialVelocityAndNoSpin) {
  const dem::Scene scene = base_scene("cylinder.yaml", {"feeding.initial_velocity=[0.1, -0.2, -0.5]"});
  dem::System system = dem::make_system(scene);
  const dem::Rng rng = dem::make_rng(3);
  dem::insert_batch(system, scene, rng.get(), 200);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < system.particles().size(); ++i)
    if (system.particles().velocity[i] != Vec3(0.1, -0.2, -0.5) ||
        system.particles().angular_velocity[i] != Vec3::Zero())
      ++wrong;
  EXPECT_EQ(wrong, 0u);
}


// ---- Edge cases of the feeding keys -----------------------------------------------------------------------

// The cloud's packing: the spheres' volume over the cross-section times the height from the region's bottom
// (the insertion gap, the container being empty) to the highest sphere top.
double cloud_packing(const dem::Scene& scene, const dem::Particles& p) {
  double volume = 0, top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    volume += 4.0 / 3.0 * M_PI * p.radius[i] * p.radius[i] * p.radius[i];
    top = std::max(top, p.position[i].z() + p.radius[i]);
  }
  return volume / (scene.system.container.cross_section_m2() * (top - scene.feeding.insertion_gap_m));
}

// A cylinder barely wider than the largest sphere (D = 1.02 d_max, the smallest container.diameter allowed
// being anything above d_max): the spheres can only stack, as a column one sphere wide. At 0.3 the region
// holds them (one sphere per 0.3 x (pi/4)(1.02 d)^2 x ... = 2.18 d of height, above the 1.34 d per sphere at
// which random sequential addition on a line jams, Renyi's 0.7476); at 0.5 (1.31 d per sphere) it cannot and
// the region grows. Both place every sphere inside, above the gap and without overlaps.
TEST(InsertionEdges, ACylinderBarelyWiderThanASphereGetsAColumn) {
  for (const char* spread : {"0", "0.5"})
    for (const char* packing : {"0.3", "0.5"}) {
      SCOPED_TRACE(std::string("diameter_spread ") + spread + ", insertion_packing " + packing);
      const double d_max = 2e-3 * (1 + std::stod(spread));
      const dem::Scene scene = base_scene(
          "cylinder.yaml", {std::string("particles.diameter_spread=") + spread, std::string("feeding.insertion_packing=") + packing,
                            "container.diameter=" + std::to_string(1.02 * d_max), "time.step=1e-6"});
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const PropertyCount c = check_two_batches(scene, seed, 100);
        EXPECT_EQ(c.outside, 0u);
        EXPECT_EQ(c.below_region, 0u);
        EXPECT_EQ(c.overlaps, 0u);
      }
    }
}

// What the growth rule makes of insertion_packing phi: the region starts at N v / (A phi) and grows by 1.25
// at a time (docs/scene.md), so a batch that fills its region (the highest of N tops lies within about 1/N of
// the region's top: 3000 here) packs at phi / 1.25^k for a whole number k of growths, k = 0 where it never
// grew. Random sequential addition of equal spheres jams at 0.3828 (Torquato, Uche & Stillinger, PRE 74,
// 061308, 2006), so at the key's upper bound, 0.5, the region must grow (k >= 1) and the cloud packs below
// the jamming limit; the walls only lower what can be reached. 1% on phi / 1.25^k: thirty times the 1/3000
// from the highest top, and a twenty-fifth of the 25% between successive powers.
// Reported with the test: the reached packing for each phi (docs/scene.md quotes them).
TEST(InsertionEdges, TheCloudPacksAtTheKeysValueOverAWholePowerOfTheGrowth) {
  for (const char* key : {"0.2", "0.25", "0.3", "0.35", "0.4", "0.45", "0.5"}) {
    SCOPED_TRACE(std::string("insertion_packing ") + key);
    const dem::Scene scene = base_scene("cylinder.yaml", {std::string("feeding.insertion_packing=") + key});
    dem::System system = dem::make_system(scene);
    const dem::Rng rng = dem::make_rng(1);
    dem::insert_batch(system, scene, rng.get(), 3000);
    ASSERT_EQ(system.particles().size(), 3000u);
    const double phi = scene.feeding.packing_of_insertion, packing = cloud_packing(scene, system.particles());
    const double growths = std::log(phi / packing) / std::log(1.25);
    std::cout << "insertion_packing " << phi << ": cloud packing " << packing << " (" << growths << " growths)\n";
    EXPECT_GT(growths, -0.05);  // never denser than asked
    EXPECT_NEAR(packing / (phi / std::pow(1.25, std::round(growths))), 1.0, 0.01);
    if (phi == 0.5) {
      EXPECT_GE(std::round(growths), 1.0);
      EXPECT_LT(packing, 0.3828);
    }
    EXPECT_EQ(check_two_batches(scene, 1, 1500).overlaps, 0u);
  }
}

// A batch too small to fill a region 2.5 largest radii tall at insertion_packing (the region's least height,
// one layer: below A (2.5 r_max) phi / v spheres, 225 at phi = 0.3 and 375 at 0.5 in the base silo) gets that
// least height whatever the key: the same seed gives the same batch, bitwise, at 0.3 and 0.5, and the cloud
// is sparser than either. Above that size the key sets the height and the batches differ.
TEST(InsertionEdges, ABatchBelowOneLayerIgnoresInsertionPacking) {
  auto batch = [](const char* key, std::size_t n) {
    const dem::Scene scene = base_scene("cylinder.yaml", {std::string("feeding.insertion_packing=") + key});
    dem::System system = dem::make_system(scene);
    const dem::Rng rng = dem::make_rng(4);
    dem::insert_batch(system, scene, rng.get(), n);
    return std::make_pair(system.particles().position, cloud_packing(scene, system.particles()));
  };
  const auto small_03 = batch("0.3", 200), small_05 = batch("0.5", 200);
  EXPECT_EQ(small_03.first, small_05.first);
  EXPECT_LT(small_03.second, 0.3);
  EXPECT_NE(batch("0.3", 400).first, batch("0.5", 400).first);
  // The gentle fill of docs/physics.md §5.8 (study/wall-rebound): 5 spheres a batch in D = 3 d, under the 5.1
  // that a region 1.25 d tall holds at 0.3 (8.4 at 0.5): its insertion_packing=0.5 places the spheres of 0.3.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::vector<Vec3> x[2];
    for (int k = 0; k < 2; ++k) {
      const dem::Scene scene = base_scene("cylinder.yaml", {"container.diameter=0.006", "feeding.particles=450",
                                                            "feeding.batches=90", "feeding.insertion_gap=0",
                                                            k == 0 ? "feeding.insertion_packing=0.3"
                                                                   : "feeding.insertion_packing=0.5"});
      dem::System system = dem::make_system(scene);
      const dem::Rng rng = dem::make_rng(seed);
      dem::insert_batch(system, scene, rng.get(), static_cast<std::size_t>(scene.feeding.batch_particles(0)));
      x[k] = system.particles().position;
    }
    ASSERT_EQ(x[0].size(), 5u);
    EXPECT_EQ(x[0], x[1]) << "seed " << seed;
  }
}

// A small insertion_packing, 1e-3: a region 10 m tall for 3000 spheres of the base silo, which nothing
// refuses (docs/scene.md: (0, 0.5]); the cloud has the key's packing (3%, as for 0.15 above: the highest of
// 3000 tops lies within about 1/3000 of the region's top, and at this dilution no sphere is ever rejected
// twice in a row, let alone 500 times).
TEST(InsertionEdges, ASmallPackingGivesATallRegionAtThatPacking) {
  const dem::Scene scene = base_scene("cylinder.yaml", {"feeding.insertion_packing=1e-3"});
  dem::System system = dem::make_system(scene);
  const dem::Rng rng = dem::make_rng(5);
  dem::insert_batch(system, scene, rng.get(), 3000);
  const double packing = cloud_packing(scene, system.particles());
  std::cout << "cloud packing " << packing << " at insertion_packing 1e-3\n";
  EXPECT_NEAR(packing / 1e-3, 1.0, 0.03);
}

}  // namespace
