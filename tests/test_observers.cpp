// The contact-force statistics (observe/measure.hpp) as pure functions, and their layout in a run file
// (io/measurements.hpp), on hand-made snapshots whose answers follow from the definitions:
//   * P(f/<f>) is a probability density over the log-spaced bins: it integrates to the fraction of the forces
//     inside the bins' range, and its count, mean and fraction below the mean are those of the data; the
//     forces outside the range are counted below and above it;
//   * each contact goes to the set its partner and height name (floor, side wall, interior depth band), and the
//     bands' depths follow from the free-surface height;
//   * what io/ writes is what the observer returned, under the documented names (docs/run-file.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <unistd.h>

#include "dem_test_support.hpp"
#include "h5file.hpp"
#include "io/batch_table.hpp"
#include "io/measurements.hpp"
#include "observe/measure.hpp"
#include "observe/snapshot.hpp"
#include "step/system.hpp"

namespace {

// The integral of a pdf over its bins.
double integral(const dem::ForcePdf& p, const std::vector<double>& edges) {
  double sum = 0;
  for (std::size_t b = 0; b < p.pdf.size(); ++b) sum += p.pdf[b] * (edges[b + 1] - edges[b]);
  return sum;
}

// The bin of f/<f> = x among the edges.
std::size_t bin_of(double x, const std::vector<double>& edges) {
  std::size_t b = 0;
  while (b + 1 < edges.size() && edges[b + 1] <= x) ++b;
  return b;
}

TEST(ForcePdf, IsANormalisedDensityOfTheNormalisedForces) {
  const std::vector<double> edges = dem::force_pdf_bin_edges();
  ASSERT_EQ(edges.size(), 33u);
  EXPECT_DOUBLE_EQ(edges.front(), 1e-3);
  EXPECT_DOUBLE_EQ(edges.back(), 10.0);
  // Four forces of 1 N and four of 2 N: <f> = 1.5 N, f/<f> = 2/3 and 4/3, half of them below the mean.
  const std::vector<double> forces = {1, 2, 1, 2, 1, 2, 1, 2};
  const dem::ForcePdf p = dem::force_pdf(forces);
  EXPECT_EQ(p.count, 8);
  EXPECT_DOUBLE_EQ(p.mean_normal_force_N, 1.5);
  EXPECT_DOUBLE_EQ(p.fraction_below_mean, 0.5);
  ASSERT_EQ(p.pdf.size(), 32u);
  // All values lie inside the bins, so the density integrates to 1 (to round-off of the 32 products).
  EXPECT_NEAR(integral(p, edges), 1.0, 1e-12);
  // Half the probability in each of the two bins that hold 2/3 and 4/3, nothing elsewhere.
  const std::size_t low = bin_of(2.0 / 3.0, edges), high = bin_of(4.0 / 3.0, edges);
  ASSERT_NE(low, high);
  for (std::size_t b = 0; b < p.pdf.size(); ++b) {
    const double mass = p.pdf[b] * (edges[b + 1] - edges[b]);
    EXPECT_NEAR(mass, b == low || b == high ? 0.5 : 0.0, 1e-12) << "bin " << b;
  }
}

// An exponential distribution of forces, P(f) = e^{-f} (the tail of docs/physics.md §8 with beta = 1 and no
// weak-network plateau), drawn as its N = 100000 quantiles F_k = -ln(1 - (k + 1/2)/N) so that the sample is
// deterministic: each bin's probability n_k/N must be e^{-a} - e^{-b} of its edges [a, b) (a density per unit
// f, not per unit ln f), the fraction below the mean 1 - 1/e = 0.632, the mean 1, and the first moment of the
// pdf over the bins 1. Tolerances: a quantile sample's bin counts are exact to one value in N (1e-5), and its
// mean differs from 1 by ~ln(N)/N ~ 1e-4 (the truncated tail), which moves a bin's mass by at most
// P(f) f 1e-4 < 1e-4; the first moment with each bin's mass at its geometric centre is off by the bins'
// curvature, (ln 10^(1/8))^2/24 ~ 0.3 %, and misses the mass beyond 10 <f> (11 e^{-10} = 5e-4): 1 %.
TEST(ForcePdf, AnExponentialSampleGivesTheExponentialDensity) {
  const int N = 100000;
  std::vector<double> forces(N);
  for (int k = 0; k < N; ++k) forces[static_cast<std::size_t>(k)] = -std::log(1 - (k + 0.5) / N);
  const dem::ForcePdf p = dem::force_pdf(forces);
  const std::vector<double> e = dem::force_pdf_bin_edges();
  const double mean = p.mean_normal_force_N;
  EXPECT_NEAR(mean, 1.0, 2e-4);
  EXPECT_NEAR(p.fraction_below_mean, 1 - std::exp(-mean), 2e-5);
  double moment = 0;
  for (std::size_t b = 0; b < p.pdf.size(); ++b) {
    const double mass = p.pdf[b] * (e[b + 1] - e[b]);
    // The sample's values are F = f <F>: bin [a, b) of f/<F> holds e^{-a <F>} - e^{-b <F>}.
    EXPECT_NEAR(mass, std::exp(-e[b] * mean) - std::exp(-e[b + 1] * mean), 2e-5) << "bin " << b;
    moment += mass * std::sqrt(e[b] * e[b + 1]);
  }
  EXPECT_NEAR(moment, 1.0, 0.01);
  EXPECT_NEAR(integral(p, e), 1 - static_cast<double>(p.underflow + p.overflow) / N, 1e-12);
}

TEST(ForcePdf, ForcesOutsideTheBinsCountButCarryNoDensity) {
  // Twenty forces of 1 N and one of 1000 N: <f> = 1020/21 N; 1000 N is 20.6 <f>, above the last edge (10).
  std::vector<double> forces(20, 1.0);
  forces.push_back(1000.0);
  const dem::ForcePdf p = dem::force_pdf(forces);
  EXPECT_EQ(p.count, 21);
  EXPECT_DOUBLE_EQ(p.mean_normal_force_N, 1020.0 / 21.0);
  EXPECT_DOUBLE_EQ(p.fraction_below_mean, 20.0 / 21.0);
  EXPECT_NEAR(integral(p, dem::force_pdf_bin_edges()), 20.0 / 21.0, 1e-12);
  // The one outside is counted as what it is: above the last edge.
  EXPECT_EQ(p.overflow, 1);
  EXPECT_EQ(p.underflow, 0);
}

// The forces outside the bins are counted on each side (docs/run-file.md, /statistics): below the first edge
// (f/<f> < 1e-3) and at or above the last (f/<f> >= 10), so that the pdf integrates to
// (count - underflow - overflow) / count.
TEST(ForcePdf, UnderflowAndOverflowCountTheForcesOutsideTheBins) {
  // 100 forces: 97 of 1 N, 2 of 1e-6 N and 1 of 1000 N: <f> = 10.97 N, so f/<f> = 0.091 (inside), 9.1e-8 (below
  // the first edge) and 91 (above the last).
  std::vector<double> forces(97, 1.0);
  forces.push_back(1e-6);
  forces.push_back(1e-6);
  forces.push_back(1000.0);
  const dem::ForcePdf p = dem::force_pdf(forces);
  EXPECT_EQ(p.count, 100);
  EXPECT_EQ(p.underflow, 2);
  EXPECT_EQ(p.overflow, 1);
  EXPECT_NEAR(integral(p, dem::force_pdf_bin_edges()) * static_cast<double>(p.count),
              static_cast<double>(p.count - p.underflow - p.overflow), 1e-9);
  // Inside the bins: neither.
  const dem::ForcePdf inside = dem::force_pdf({1, 2, 1, 2});
  EXPECT_EQ(inside.underflow, 0);
  EXPECT_EQ(inside.overflow, 0);
  const dem::ForcePdf empty = dem::force_pdf({});
  EXPECT_EQ(empty.underflow + empty.overflow, 0);
}

TEST(ForcePdf, EmptySetGivesZeroesNotNaN) {
  const dem::ForcePdf p = dem::force_pdf({});
  EXPECT_EQ(p.count, 0);
  EXPECT_EQ(p.mean_normal_force_N, 0.0);
  EXPECT_EQ(p.fraction_below_mean, 0.0);
  ASSERT_EQ(p.pdf.size(), 32u);
  for (double v : p.pdf) EXPECT_EQ(v, 0.0);
}

// A snapshot of 2 particles whose contacts are placed by hand: d = 1 mm, free surface at 10 d, so the
// interior bands split [2 d, 8 d] into four bands of 1.5 d.
struct HandMadePacking {
  static constexpr double d = 1e-3;
  dem::Snapshot snapshot;
  dem::Surface surface;
  HandMadePacking() {
    snapshot.container.floor = true;
    snapshot.container.side = dem::SideWall::Cylinder;
    snapshot.container.cylinder_radius_m = 5 * d;
    snapshot.position = {dem::Vec3(0, 0, 0.5 * d), dem::Vec3(0, 0, 1.5 * d)};
    snapshot.radius = {0.5 * d, 0.5 * d};
    surface.height_m = 10 * d;
    auto contact = [&](std::int64_t j, double z, double fn) {
      dem::ContactRecord c;
      c.i = 0;
      c.j = j;
      c.point = dem::Vec3(0, 0, z);
      c.normal_force_N = fn;
      snapshot.contacts.push_back(c);
    };
    contact(1, 2.5 * d, 1.0);  // band 0 (2 d to 3.5 d)
    contact(1, 3.0 * d, 3.0);  // band 0
    contact(1, 7.9 * d, 2.0);  // band 3 (6.5 d to 8 d)
    contact(1, 1.0 * d, 5.0);  // below the bands: in none
    contact(1, 9.0 * d, 5.0);  // above the bands: in none
    contact(1, 5.0 * d, 0.0);  // zero force (an open contact): left out everywhere
    contact(dem::ContactRecord::kFloor, 0.0, 4.0);
    contact(dem::ContactRecord::kFloor, 0.0, 0.0);  // left out
    contact(dem::ContactRecord::kSideWall, 4.0 * d, 6.0);
  }
};

TEST(ContactStatistics, EachContactGoesToTheSetItsPartnerAndHeightName) {
  const HandMadePacking h;
  const dem::ContactStatistics s = dem::contact_statistics(h.snapshot, h.surface, h.d);
  EXPECT_EQ(s.bin_edges, dem::force_pdf_bin_edges());
  EXPECT_EQ(s.interior_bands[0].pdf.count, 2);
  EXPECT_DOUBLE_EQ(s.interior_bands[0].pdf.mean_normal_force_N, 2.0);
  EXPECT_EQ(s.interior_bands[1].pdf.count, 0);
  EXPECT_EQ(s.interior_bands[2].pdf.count, 0);
  EXPECT_EQ(s.interior_bands[3].pdf.count, 1);
  EXPECT_EQ(s.floor.count, 1);
  EXPECT_DOUBLE_EQ(s.floor.mean_normal_force_N, 4.0);
  EXPECT_EQ(s.side_wall.count, 1);
  EXPECT_DOUBLE_EQ(s.side_wall.mean_normal_force_N, 6.0);
  // Band b spans heights 2 d + 1.5 d [b, b + 1], i.e. depths 10 d - that (band 0 is the deepest).
  for (int b = 0; b < dem::ContactStatistics::kInteriorBands; ++b) {
    EXPECT_NEAR(s.interior_bands[b].depth_bottom_m, (8.0 - 1.5 * b) * h.d, 1e-15) << "band " << b;
    EXPECT_NEAR(s.interior_bands[b].depth_top_m, (8.0 - 1.5 * (b + 1)) * h.d, 1e-15) << "band " << b;
  }
}

TEST(MeasurementGroups, WhatIsWrittenIsWhatTheObserverReturned) {
  const HandMadePacking h;
  const dem::PackingMeasurements m = dem::packing_measurements(h.snapshot, 2 * h.d, h.d);
  const std::string path = ::testing::TempDir() + "/measurement_groups_" + std::to_string(::getpid()) + ".h5";
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group root = f.root();
    root.create_group("profile").create_group("stale");  // replaced, as `dem profile` replaces an old profile
    dem::write_packing_measurements(root, m);
  }
  const h5::File f(path, h5::Mode::Read);
  const h5::Group root = f.root();
  EXPECT_EQ(root.open_group("profile").children(), (std::vector<std::string>{"branch", "centre"}));
  for (const char* name : {"centre", "branch"}) {
    const dem::SlabProfile& prof = std::string(name) == "centre" ? m.centre : m.branch;
    const h5::Group g = root.open_group("profile").open_group(name);
    EXPECT_EQ(g.attribute_string("assignment"), name);
    EXPECT_EQ(g.attribute_double("surface_height_m"), m.surface.height_m);
    EXPECT_EQ(g.read_doubles("z_centre_m"), prof.z_centre_m);
    EXPECT_EQ(g.read_doubles("packing_fraction"), prof.packing_fraction);
    EXPECT_EQ(g.dataset_attribute_string("sigma_zz_Pa", "unit"), "Pa");
  }
  const h5::Group stats = root.open_group("statistics");
  EXPECT_EQ(stats.children(), (std::vector<std::string>{"bin_edges", "floor", "interior_band_0", "interior_band_1",
                                                        "interior_band_2", "interior_band_3", "side_wall"}));
  EXPECT_EQ(stats.read_doubles("bin_edges"), m.statistics.bin_edges);
  EXPECT_EQ(stats.dataset_attribute_string("bin_edges", "unit"), "1");
  const h5::Group band0 = stats.open_group("interior_band_0");
  EXPECT_EQ(band0.read_doubles("pdf"), m.statistics.interior_bands[0].pdf.pdf);
  EXPECT_EQ(band0.dataset_attribute_string("pdf", "unit"), "1");
  EXPECT_EQ(band0.attribute_int("count"), m.statistics.interior_bands[0].pdf.count);
  for (const char* name : {"interior_band_0", "interior_band_1", "interior_band_2", "interior_band_3", "floor",
                           "side_wall"}) {
    const h5::Group g = stats.open_group(name);
    EXPECT_EQ(g.dataset_attribute_string("pdf", "unit"), "1") << name;
    EXPECT_TRUE(g.has_attribute("underflow") && g.has_attribute("overflow")) << name;
  }
  const dem::ForcePdf& floor = m.statistics.floor;
  EXPECT_EQ(stats.open_group("floor").attribute_int("underflow"), floor.underflow);
  EXPECT_EQ(stats.open_group("floor").attribute_int("overflow"), floor.overflow);
  EXPECT_EQ(band0.attribute_double("depth_bottom_m"), m.statistics.interior_bands[0].depth_bottom_m);
  EXPECT_EQ(band0.attribute_double("depth_top_m"), m.statistics.interior_bands[0].depth_top_m);
  EXPECT_EQ(stats.open_group("side_wall").attribute_double("mean_normal_force_N"), 6.0);
  std::filesystem::remove(path);
}

// The Love-Weber stress of one pressed pair whose branch crosses the periodic sides x = L/2 and y = L/2 (the
// pair straddles a corner of the box, with its branch tilted out of the plane): the tensor is
// f (2R - delta) n n^T / V, with the branch of the minimum image, |l| = 2R - delta, not the raw difference of
// the stored (wrapped) centres, which is about L long. f = (4/3) E* sqrt(R/2) delta^{3/2} (Hertz; the pair is
// at rest and frictionless, so no damping or tangential force). The same pair in the middle of the box must
// give the same tensor. Both slab assignments and each particle's own stress, f (R - delta/2) n n^T / V_p.
// Tolerance 1e-9 relative: the wrap shifts the centres by a period, rounding delta (4 um) by ~1e-18 m.
// (The per-particle stress also failed in the middle of the box: particle_stress symmetrised in place, and
// Eigen's element-wise evaluation of m = m + m^T read the upper triangle's partners already overwritten.)
TEST(LoveWeberStress, ABranchThroughThePeriodicSidesIsTheMinimumImage) {
  const double R = 1e-3, delta = 4e-6, L = 0.01;
  const dem::Vec3 n(0.8, 0.36, 0.48);  // unit: 0.64 + 0.1296 + 0.2304
  auto measure = [&](const dem::Vec3& midpoint) {
    dem::SystemSettings s = dem::test::free_space_settings();
    s.container.side = dem::SideWall::Periodic;
    s.container.set_period(dem::Vec3(L, L, 0));
    dem::System sys(s);
    sys.add_particle(midpoint - (R - 0.5 * delta) * n, dem::Vec3::Zero(), dem::Vec3::Zero(), R, 2500);
    sys.add_particle(midpoint + (R - 0.5 * delta) * n, dem::Vec3::Zero(), dem::Vec3::Zero(), R, 2500);
    sys.prepare();
    const dem::Snapshot snap = dem::take_snapshot(sys);
    EXPECT_EQ(snap.contacts.size(), 1u);
    const double f = 4.0 / 3.0 * sys.particle_particle().effective_modulus_Pa * std::sqrt(0.5 * R) * std::pow(delta, 1.5);
    const double h = 1.01 * dem::max_particle_top(snap);
    const Eigen::Matrix3d expected = f * (2 * R - delta) * n * n.transpose() / (L * L * h);
    const double scale = expected.norm();
    for (dem::SlabAssignment a : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
      const dem::SlabProfile p = dem::stress_profile(snap, h, dem::Surface{}, a);
      EXPECT_EQ(p.sigma_zz.size(), 1u);
      Eigen::Matrix3d got;
      got << p.sigma_xx[0], p.sigma_xy[0], p.sigma_xz[0], p.sigma_xy[0], p.sigma_yy[0], p.sigma_yz[0], p.sigma_xz[0],
          p.sigma_yz[0], p.sigma_zz[0];
      EXPECT_LT((got - expected).norm(), 1e-9 * scale)
          << (a == dem::SlabAssignment::Centre ? "centre" : "branch") << " at " << midpoint.transpose() << "\n" << got;
      // Both spheres lie wholly inside the slab, each cut by the periodic sides: counted whole, over L^2 h.
      EXPECT_NEAR(p.packing_fraction[0], 2 * (4.0 / 3.0 * M_PI * R * R * R) / (L * L * h), 1e-12);
    }
    const Eigen::Matrix3d own = f * (R - 0.5 * delta) * n * n.transpose() / (4.0 / 3.0 * M_PI * R * R * R);
    const std::vector<Eigen::Matrix3d> per_particle = dem::particle_stress(snap);
    for (const Eigen::Matrix3d& m : per_particle) EXPECT_LT((m - own).norm(), 1e-9 * own.norm()) << m;
    return snap;
  };
  const dem::Snapshot corner = measure(dem::Vec3(0.5 * L, 0.5 * L, 3 * R));
  // The pair really lies across the corner: its stored centres are about a box side apart in x and y.
  EXPECT_GT(std::abs(corner.position[1].x() - corner.position[0].x()), 0.5 * L);
  EXPECT_GT(std::abs(corner.position[1].y() - corner.position[0].y()), 0.5 * L);
  measure(dem::Vec3(0, 0, 3 * R));
}

// A vertical pair of spheres (r = 1 mm) in a cylinder of R_c = 5 mm, the lower centre at z_lower and the upper one
// 2r above, touching, pressed together by F = 2 N (the contact point r above the lower centre).
dem::Snapshot pressed_vertical_pair(double z_lower, double r, double Rc, double F) {
  dem::Snapshot s;
  s.container.floor = true;
  s.container.side = dem::SideWall::Cylinder;
  s.container.cylinder_radius_m = Rc;
  s.position = {dem::Vec3(0, 0, z_lower), dem::Vec3(0, 0, z_lower + 2 * r)};
  s.radius = {r, r};
  dem::ContactRecord k;
  k.i = 0;
  k.j = 1;
  k.normal = dem::Vec3(0, 0, 1);
  k.overlap_m = 0;
  k.point = s.position[0] + r * k.normal;
  k.force = dem::Vec3(0, 0, -F);  // on the lower sphere: pushed down
  k.normal_force_N = F;
  s.contacts.push_back(k);
  return s;
}

// The centre rule (docs/physics.md §6.3): each sphere's half of a pair contact, f (x) (x_i - x_c), goes to the
// slab of that sphere's centre, not to the slab of the contact point. A vertical pair (r = 1 mm, slabs of
// h = 6 mm in a cylinder of R_c = 5 mm) with the lower centre at 5.5 mm (slab 0), the upper at 7.5 mm (slab 1)
// and the contact point at 6.5 mm (slab 1), pressed by F = 2 N: each half is F r in zz, so sigma_zz = F r / V in
// both slabs (V = pi R_c^2 h). Filed by the contact point, slab 0 would read 0 and slab 1 twice as much. The
// branch rule splits the branch at the face 6 mm by length (1/4 below, 3/4 above) of F 2r: F r/2 and 3 F r/2.
// Tolerance 1e-12 relative (a few products).
TEST(LoveWeberStress, TheCentreRuleFilesEachHalfInItsOwnCentresSlab) {
  const double h = 0.006, r = 1e-3, Rc = 5e-3, F = 2.0;
  const dem::Snapshot s = pressed_vertical_pair(0.0055, r, Rc, F);
  const double v = M_PI * Rc * Rc * h;
  const dem::SlabProfile centre = dem::stress_profile(s, h, dem::Surface{}, dem::SlabAssignment::Centre);
  ASSERT_EQ(centre.sigma_zz.size(), 2u);
  EXPECT_NEAR(centre.sigma_zz[0], F * r / v, 1e-12 * F * r / v);
  EXPECT_NEAR(centre.sigma_zz[1], F * r / v, 1e-12 * F * r / v);
  const dem::SlabProfile branch = dem::stress_profile(s, h, dem::Surface{}, dem::SlabAssignment::Branch);
  ASSERT_EQ(branch.sigma_zz.size(), 2u);
  EXPECT_NEAR(branch.sigma_zz[0], 0.5 * F * r / v, 1e-12 * F * r / v);
  EXPECT_NEAR(branch.sigma_zz[1], 1.5 * F * r / v, 1e-12 * F * r / v);
}

// The same rule for the other sphere of the pair: above, only i's centre (slab 0) lay in another slab than the
// contact point, so j's half filed by the contact point's slab passed it (found by the mutation audit,
// tests/mutation/engine.yaml, E09). Here the contact point lies in i's slab and j's centre above the face: the
// lower centre at 4.5 mm and the contact point at 5.5 mm (slab 0), the upper centre at 6.5 mm (slab 1). The
// centre rule gives F r / V in both slabs (filed by the contact point: 2 F r / V in slab 0 and 0 in slab 1); the
// branch rule 3/4 of F 2r below the face and 1/4 above. Tolerance as above.
TEST(LoveWeberStress, TheCentreRuleFilesTheSecondSpheresHalfInItsOwnCentresSlab) {
  const double h = 0.006, r = 1e-3, Rc = 5e-3, F = 2.0;
  const dem::Snapshot s = pressed_vertical_pair(0.0045, r, Rc, F);
  const double v = M_PI * Rc * Rc * h;
  const dem::SlabProfile centre = dem::stress_profile(s, h, dem::Surface{}, dem::SlabAssignment::Centre);
  ASSERT_EQ(centre.sigma_zz.size(), 2u);
  EXPECT_NEAR(centre.sigma_zz[0], F * r / v, 1e-12 * F * r / v);
  EXPECT_NEAR(centre.sigma_zz[1], F * r / v, 1e-12 * F * r / v);
  const dem::SlabProfile branch = dem::stress_profile(s, h, dem::Surface{}, dem::SlabAssignment::Branch);
  ASSERT_EQ(branch.sigma_zz.size(), 2u);
  EXPECT_NEAR(branch.sigma_zz[0], 1.5 * F * r / v, 1e-12 * F * r / v);
  EXPECT_NEAR(branch.sigma_zz[1], 0.5 * F * r / v, 1e-12 * F * r / v);
}

// Branch slabs share each branch among the slabs it crosses and so sum, over all slabs, to the whole packing's
// virial sum_c f (x) l (docs/physics.md V13). Hand-made contacts in a cylinder (R_c = 5 mm, slabs of 6 mm):
// a pair side by side (a horizontal branch) and its right sphere on the side wall (a wall branch, horizontal
// as every side-wall branch is), all at z0 = 0.102 m, where z0 / h rounds to 17 while the computed face
// 17 h = 0.10200000000000001 m lies above z0 (the doubles nearest 0.102 and 17 x 0.006 differ by an ulp); and a tilted pair across the faces at 12 and 18 mm. Expected: the sum of
// V sigma over the slabs is the virial of the four contacts, exactly up to rounding (1e-12 relative: a few
// products per entry); the horizontal branches lie whole in one slab, the one that holds the wall contact's
// pressure, where sigma_rr of the wall branch gives k_wall = p_w / sigma_zz consistently. (The horizontal
// branches were lost from every slab: their end's slab 17 tested z0 against its computed bottom 17 h.)
TEST(LoveWeberStress, BranchSlabsSumToTheVirialWithAHorizontalBranchAtAFace) {
  const double h = 0.006, r = 1e-3, Rc = 5e-3;
  const double z0 = 0.102;
  ASSERT_EQ(static_cast<long>(std::floor(z0 / h)), 17);  // the rounding this test is about
  ASSERT_LT(z0, 17 * h);
  dem::Snapshot s;
  s.container.floor = true;
  s.container.side = dem::SideWall::Cylinder;
  s.container.cylinder_radius_m = Rc;
  s.wall_friction = 0.3;
  const dem::Vec3 a(Rc - 3 * r, 0, z0), b(Rc - r, 0, z0);  // a touches b, b touches the wall at (Rc, 0, z0)
  const dem::Vec3 c(0, 1e-3, 0.011), e(0, 1e-3 + 1.2e-3, 0.011 + 1.6e-3);  // |c - e| = 2 mm, across 12 mm
  s.position = {a, b, c, e};
  s.radius = {r, r, r, r};
  Eigen::Matrix3d virial = Eigen::Matrix3d::Zero();
  auto pair = [&](std::int64_t i, std::int64_t j, const dem::Vec3& force) {
    dem::ContactRecord k;
    k.i = i;
    k.j = j;
    k.normal = (s.position[j] - s.position[i]).normalized();
    k.overlap_m = 0;
    k.point = s.position[i] + r * k.normal;
    k.force = force;
    k.normal_force_N = std::abs(force.dot(k.normal));
    s.contacts.push_back(k);
    virial += force * (s.position[i] - s.position[j]).transpose();
  };
  pair(0, 1, dem::Vec3(-2.0, 0.0, 0.3));  // on a: pushed away from b, with friction
  pair(2, 3, dem::Vec3(0.0, -0.6, -0.8));
  dem::ContactRecord w;
  w.i = 1;
  w.j = dem::ContactRecord::kSideWall;
  w.normal = dem::Vec3(1, 0, 0);
  w.point = dem::Vec3(Rc, 0, z0);
  w.force = dem::Vec3(-1.5, 0.0, 0.4);  // inward normal force, upward friction
  w.normal_force_N = 1.5;
  s.contacts.push_back(w);
  virial += w.force * (b - w.point).transpose();
  dem::ContactRecord fl;  // sphere c on the floor, so that every slab from the floor up is loaded
  fl.i = 2;
  fl.j = dem::ContactRecord::kFloor;
  fl.normal = dem::Vec3(0, 0, -1);
  fl.point = dem::Vec3(c.x(), c.y(), 0);
  fl.force = dem::Vec3(0, 0, 0.8);
  fl.normal_force_N = 0.8;
  s.contacts.push_back(fl);
  virial += fl.force * (c - fl.point).transpose();

  const dem::SlabProfile p = dem::stress_profile(s, h, dem::Surface{}, dem::SlabAssignment::Branch);
  const double area = M_PI * Rc * Rc;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < p.sigma_zz.size(); ++k) {
    Eigen::Matrix3d m;
    m << p.sigma_xx[k], p.sigma_xy[k], p.sigma_xz[k], p.sigma_xy[k], p.sigma_yy[k], p.sigma_yz[k], p.sigma_xz[k],
        p.sigma_yz[k], p.sigma_zz[k];
    sum += m * area * h;
  }
  const Eigen::Matrix3d sym = 0.5 * (virial + virial.transpose());
  EXPECT_LT((sum - sym).norm(), 1e-12 * sym.norm()) << "sum over slabs\n" << sum << "\nvirial\n" << sym;
  // The horizontal branches: sigma_xx = (2 N x 2 mm + 1.5 N x 1 mm) / V, all in the slab of the wall pressure.
  const std::size_t k17 = 17;
  ASSERT_EQ(p.sigma_xx.size(), 18u);
  const double pw = 1.5 / (2 * M_PI * Rc * h), sxx = (2.0 * 2 * r + 1.5 * r) / (area * h);
  EXPECT_NEAR(p.wall_pressure_Pa[k17], pw, 1e-12 * pw);
  EXPECT_NEAR(p.sigma_xx[k17], sxx, 1e-12 * sxx);
  EXPECT_NEAR(p.sigma_rr[k17], sxx, 1e-12 * sxx);  // on the x axis, e_r = e_x
  EXPECT_EQ(p.sigma_xx[16], 0.0);
}

// The cylindrical components and the wall row of a slab, written out for hand-made contacts in one slab of a
// cylinder (R_c = 5 mm, h = 6 mm; both assignments). Sphere a, at azimuth 30 deg, touches the wall: force
// A contact of sphere i with j (a sphere or a wall) at `point`, its force on sphere i, normal force and sliding
// flag: the Love-Weber slab tests and the wall-mobilisation test below build their snapshots from these.
void add_contact(dem::Snapshot& s, std::int64_t i, std::int64_t j, const dem::Vec3& point, const dem::Vec3& normal,
                 const dem::Vec3& force, double fn, bool sliding = false) {
  dem::ContactRecord k;
  k.i = i;
  k.j = j;
  k.point = point;
  k.normal = normal;
  k.force = force;
  k.normal_force_N = fn;
  k.sliding = sliding;
  s.contacts.push_back(k);
}

// f_w = -F_n e_r + F_t e_t + F_z e_z on a, branch l = r_a - x_c = -r e_r. Sphere b above a presses on it
// (f = -F e_z on a, branch -2 r e_z); sphere c beside a along a's e_t presses on it (f = -G e_t, branch
// -2 r e_t). Compression positive, per docs/physics.md §6.3 and docs/run-file.md: sigma_zz = 2 r F / V,
// sigma_rz = -r F_z / (2 V) (the symmetric part of f_z l_r), sigma_rr = r F_n / V + the pair a-c's share
// (e_r . T e_r, with e_r at the contact point in the branch form, at each sphere's centre in the centre form:
// the pair's branch is azimuthal only at a), p_w = F_n / (2 pi R_c h), tau_w = F_z / (2 pi R_c h),
// k_wall = p_w / sigma_zz, mobilisation = F_z / (mu_w F_n). Tolerance 1e-12 relative (a few products).
TEST(LoveWeberStress, CylindricalComponentsAndTheWallRowOfASlab) {
  const double Rc = 5e-3, h = 6e-3, r = 1e-3, mu_w = 0.3;
  const double Fn = 1.5, Ft = 0.2, Fz = 0.4, F = 2.0, G = 0.7;
  const double phi = M_PI / 6;
  const dem::Vec3 er(std::cos(phi), std::sin(phi), 0), et(-std::sin(phi), std::cos(phi), 0), ez(0, 0, 1);
  const double z = 2e-3;
  const dem::Vec3 a = (Rc - r) * er + z * ez, c = a + 2 * r * et, q = a + r * et;  // q: the a-c contact point
  dem::Snapshot s;
  s.container.floor = true;
  s.container.side = dem::SideWall::Cylinder;
  s.container.cylinder_radius_m = Rc;
  s.wall_friction = mu_w;
  s.position = {a, a + 2 * r * ez, c};
  s.radius = {r, r, r};
  auto contact = [&](std::int64_t j, const dem::Vec3& point, const dem::Vec3& normal, const dem::Vec3& force, double fn) {
    add_contact(s, 0, j, point, normal, force, fn);
  };
  contact(dem::ContactRecord::kSideWall, Rc * er + z * ez, er, -Fn * er + Ft * et + Fz * ez, Fn);
  contact(1, a + r * ez, ez, -F * ez, F);
  contact(2, q, et, -G * et, G);
  // (e_t . e_r(x))^2 and (e_t . e_t(x))^2: the share of G's azimuthal branch seen as rr and tt at x.
  auto cos2 = [&](const dem::Vec3& x) {
    const dem::Vec3 e(x.x(), x.y(), 0);
    return std::pow(et.dot(e.normalized()), 2);
  };
  const double V = M_PI * Rc * Rc * h, wall = 2 * M_PI * Rc * h;
  for (dem::SlabAssignment assign : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
    const bool branch = assign == dem::SlabAssignment::Branch;
    const std::string what = branch ? "branch" : "centre";
    const dem::SlabProfile p = dem::stress_profile(s, h, dem::Surface{}, assign);
    ASSERT_EQ(p.sigma_zz.size(), 1u) << what;
    auto near = [&](double got, double want, const char* name) {
      EXPECT_NEAR(got, want, 1e-12 * std::abs(want)) << what << " " << name;
    };
    // The pair a-c: 2 r G e_t e_t^T, whole at q (branch), or r G at a (where e_r = er) and r G at c (centre).
    const double ac_rr = branch ? 2 * r * G * cos2(q) : r * G * cos2(c);
    const double ac_tt = branch ? 2 * r * G * (1 - cos2(q)) : r * G + r * G * (1 - cos2(c));
    near(p.sigma_zz[0], 2 * r * F / V, "sigma_zz");
    near(p.sigma_rr[0], (r * Fn + ac_rr) / V, "sigma_rr");
    near(p.sigma_tt[0], ac_tt / V, "sigma_tt");
    near(p.sigma_rz[0], -0.5 * r * Fz / V, "sigma_rz");
    near(p.sigma_h[0], 0.5 * (r * Fn + 2 * r * G) / V, "sigma_h");  // rr + tt = xx + yy, whatever the frames
    near(p.sigma_rr[0] + p.sigma_tt[0], 2 * p.sigma_h[0], "rr + tt");
    near(p.wall_pressure_Pa[0], Fn / wall, "p_w");
    near(p.wall_shear_Pa[0], Fz / wall, "tau_w");
    near(p.k_wall[0], (Fn / wall) / (2 * r * F / V), "k_wall");
    near(p.mobilisation[0], Fz / (mu_w * Fn), "mobilisation");
    near(p.n_particles[0], 3, "n_particles");
    near(p.coordination[0], 5.0 / 3.0, "coordination");  // a: 3 contacts, b and c: 1 each
    near(p.pair_coordination[0], 4.0 / 3.0, "pair coordination");  // a: 2 with particles (b, c), b and c: 1
    near(p.mean_normal_force_N[0], 0.5 * (F + G), "mean pair normal force");
  }
}

// k_wall is the wall's pressure over the slab's vertical stress, p_w / sigma_zz, whatever the horizontal stress
// inside (docs/run-file.md; a mutant taking it over sigma_rr was killed only by the test above). One slab of a
// cylinder (R_c = 5 mm, h = 6 mm): sphere a on the x axis touches the wall (normal force F_n = 1.5 N, p_w =
// F_n / (2 pi R_c h)) and carries sphere b above it (F = 2 N, sigma_zz = 2 r F / V). A sphere c beside a, pressing
// on it along e_r with G, adds 2 r G / V to sigma_rr (branch form: the pair's branch lies along e_x = e_r)
// and nothing to sigma_zz or p_w: k_rr = sigma_rr / sigma_zz, F_n / (2 F) = 0.375 without c, grows by
// 2 r G / (2 r F) = G / F = 0.35, and k_wall stays F_n R_c / (4 r F) = 0.9375 (V / (2 pi R_c h) = R_c / 2).
// Doubling F halves them. Tolerance 1e-12 relative (a few products).
TEST(LoveWeberStress, KWallIsTheWallPressureOverTheVerticalStressNotTheRadial) {
  const double Rc = 5e-3, h = 6e-3, r = 1e-3, Fn = 1.5, G = 0.7, z = 2e-3;
  const double V = M_PI * Rc * Rc * h;
  const dem::Vec3 ex(1, 0, 0), ez(0, 0, 1), a = (Rc - r) * ex + z * ez;
  auto slab = [&](double F, bool with_c) {
    dem::Snapshot s;
    s.container.floor = true;
    s.container.side = dem::SideWall::Cylinder;
    s.container.cylinder_radius_m = Rc;
    s.wall_friction = 0.3;
    s.position = {a, a + 2 * r * ez, a - 2 * r * ex};
    s.radius = {r, r, r};
    auto contact = [&](std::int64_t j, const dem::Vec3& point, const dem::Vec3& normal, const dem::Vec3& force, double fn) {
      add_contact(s, 0, j, point, normal, force, fn);
    };
    contact(dem::ContactRecord::kSideWall, Rc * ex + z * ez, ex, -Fn * ex, Fn);
    contact(1, a + r * ez, ez, -F * ez, F);
    if (with_c) contact(2, a - r * ex, -ex, G * ex, G);
    const dem::SlabProfile p = dem::stress_profile(s, h, dem::Surface{}, dem::SlabAssignment::Branch);
    EXPECT_EQ(p.sigma_zz.size(), 1u);
    return p;
  };
  for (double F : {2.0, 4.0}) {
    SCOPED_TRACE("F = " + std::to_string(F) + " N");
    const double k_wall = 0.9375 * 2.0 / F, k_rr = 0.375 * 2.0 / F;  // the values at F = 2 N, halved at 4 N
    for (bool with_c : {false, true}) {
      const dem::SlabProfile p = slab(F, with_c);
      const double rr = (r * Fn + (with_c ? 2 * r * G : 0.0)) / V;
      EXPECT_NEAR(p.sigma_rr[0], rr, 1e-12 * rr) << with_c;
      EXPECT_NEAR(p.k_wall[0], k_wall, 1e-12 * k_wall) << with_c;
      EXPECT_NEAR(p.k_rr[0], k_rr + (with_c ? 0.35 * 2.0 / F : 0.0), 1e-12 * k_rr) << with_c;
    }
  }
}

// The particle stress is the symmetric part of sum_c f_c (x) (r_i - x_c) over the particle's volume
// (docs/run-file.md, /particles/stress_Pa), for a contact force with a tangential part (so the sum itself is
// not symmetric): one sphere on the floor pushed by f = (1, -2, 3) N at the point below it, branch
// l = r_i - x_c = (0, 0, R). Expected sym(f l^T)/V written out: the xz and yz entries are f_x R/2 and f_y R/2,
// the zz entry f_z R, the rest zero. Exact up to the rounding of a few products: 1e-12 relative.
TEST(ParticleStress, IsTheSymmetricPartOverTheParticlesVolume) {
  const double R = 0.5e-3;
  dem::Snapshot s;
  s.container.floor = true;
  s.position = {dem::Vec3(1e-3, 2e-3, R)};
  s.radius = {R};
  dem::ContactRecord c;
  c.i = 0;
  c.j = dem::ContactRecord::kFloor;
  c.point = dem::Vec3(1e-3, 2e-3, 0);
  c.force = dem::Vec3(1, -2, 3);
  c.normal = dem::Vec3(0, 0, -1);
  c.normal_force_N = 3;
  s.contacts.push_back(c);
  const double volume = 4.0 / 3.0 * M_PI * R * R * R;
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected(0, 2) = expected(2, 0) = 0.5 * 1 * R / volume;
  expected(1, 2) = expected(2, 1) = 0.5 * -2 * R / volume;
  expected(2, 2) = 3 * R / volume;
  const std::vector<Eigen::Matrix3d> got = dem::particle_stress(s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_LT((got[0] - expected).norm(), 1e-12 * expected.norm()) << got[0];
}


// Crystal packings in a laterally periodic box (docs/physics.md §7 on what phi and Z measure), whose answers are
// textbook numbers: simple cubic, phi = pi/6 = 0.5236 and Z = 6; face-centred cubic, phi = pi/(3 sqrt 2) =
// 0.7405 and Z = 12. The spheres are built with radius R = R0 (1 + eps), R0 half the nearest-neighbour distance,
// so that each neighbour pair overlaps by 2 R0 eps and the engine's own force evaluation (System::prepare) finds
// the contacts; phi is then the textbook value times (1 + eps)^3. The box holds whole cells across (n x n) and
// the layers sit off the slab faces, so that every slab of height a (one cell) between the lattice's first and
// last layers cuts spheres by caps whose volumes add up to exactly the cell's content (the density of a lattice
// is periodic in z with period a): phi there is exact up to round-off (1e-12 relative: a few hundred cap
// volumes summed), and each particle with its centre in such a slab has its full shell of neighbours, so Z is
// the integer exactly; the slabs with the first or the last layer have fewer (counted in each test).
struct Lattice {
  std::vector<dem::Vec3> basis;  // in units of the cell edge a
  double nearest;                // nearest-neighbour distance in units of a
};

dem::Snapshot lattice_snapshot(const Lattice& lattice, double a, int n, int layers_of_cells, double z0, double eps,
                               bool floor = false) {
  dem::SystemSettings s = dem::test::free_space_settings();
  s.container.floor = floor;
  s.container.side = dem::SideWall::Periodic;
  s.container.set_period(dem::Vec3(n * a, n * a, 0));
  dem::System sys(s);
  const double R = 0.5 * lattice.nearest * a * (1 + eps);
  for (int k = 0; k < layers_of_cells; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (const dem::Vec3& b : lattice.basis)
          sys.add_particle(dem::Vec3((i + b.x() + 0.25) * a - 0.5 * n * a, (j + b.y() + 0.25) * a - 0.5 * n * a,
                                     z0 + (k + b.z()) * a),
                           dem::Vec3::Zero(), dem::Vec3::Zero(), R, 2500);
  sys.prepare();
  return dem::take_snapshot(sys);
}

TEST(PackingStructure, SimpleCubicLatticeGivesPhiPiOverSixAndSixContacts) {
  const double a = 2e-3, eps = 1e-6;
  const Lattice sc{{dem::Vec3(0, 0, 0)}, 1.0};
  // Eight layers at z = (k + 0.625) a, k = 0 ... 7: slabs of height a from the floor hold one layer's centres
  // each, and caps of two neighbouring layers' spheres.
  const dem::Snapshot snap = lattice_snapshot(sc, a, 5, 8, 0.625 * a, eps);
  ASSERT_EQ(snap.position.size(), 200u);
  ASSERT_EQ(snap.contacts.size(), 25u * (2 * 8 + 7));  // per column of 8: 8 x 2 in the plane, 7 between layers
  const double phi = M_PI / 6 * std::pow(1 + eps, 3);
  for (dem::SlabAssignment as : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
    const dem::SlabProfile p = dem::stress_profile(snap, a, dem::Surface{}, as);
    ASSERT_EQ(p.packing_fraction.size(), 9u);  // the top at 7.625 a + R, just above 8 a
    for (std::size_t k = 1; k <= 6; ++k) {
      EXPECT_NEAR(p.packing_fraction[k], phi, 1e-12 * phi) << "slab " << k;
      EXPECT_EQ(p.coordination[k], 6.0) << "slab " << k;
      EXPECT_EQ(p.pair_coordination[k], 6.0) << "slab " << k;
      EXPECT_EQ(p.n_particles[k], 25.0) << "slab " << k;
    }
    // The end layers have a neighbour fewer: 5 contacts each.
    EXPECT_EQ(p.coordination[0], 5.0);
    EXPECT_EQ(p.coordination[7], 5.0);
  }
  // Thin bins of a/8 over whole cells average to phi; each bin alone lies between 0.18 (the bin at the contact
  // plane) and 0.77 (the bins beside the layer of centres).
  const dem::PackingProfile thin = dem::packing_profile(snap, a / 8);
  double sum = 0;
  for (std::size_t k = 8; k < 56; ++k) sum += thin.packing_fraction[k];
  EXPECT_NEAR(sum / 48, phi, 1e-12 * phi);
  // Counted by volume, not by centre: no bin exceeds the area fraction of the disc through the centres,
  // pi R^2 / a^2 = pi/4 (centres alone would put 8 phi = 4.2 in one bin of each cell and 0 in the rest), and
  // the bins by the contact planes hold caps of two layers, not nothing.
  for (std::size_t k = 8; k < 56; ++k) {
    EXPECT_LT(thin.packing_fraction[k], M_PI / 4 * std::pow(1 + eps, 2)) << "bin " << k;
    EXPECT_GT(thin.packing_fraction[k], 0.17) << "bin " << k;
  }
  EXPECT_GT(*std::max_element(thin.packing_fraction.begin() + 8, thin.packing_fraction.begin() + 56), 1.4 * phi);
  // The bulk value of the free-surface scan: bins of d/4 (d = 2 R ~ a) from 2 d up to 3 d below the top
  // (7.625 a + R = 8.125 a, so up to 5.125 a: the bins [2 a, 5 a), three whole cells).
  const dem::Surface surface = dem::free_surface(snap, a);
  EXPECT_NEAR(surface.bulk_packing_fraction, phi, 1e-12 * phi);
}

TEST(PackingStructure, FaceCentredCubicLatticeGivesPhi07405AndTwelveContacts) {
  const double a = 2 * std::sqrt(2.0) * 1e-3, eps = 1e-6;  // nearest neighbours at a / sqrt 2 = 2 mm
  const Lattice fcc{{dem::Vec3(0, 0, 0), dem::Vec3(0.5, 0.5, 0), dem::Vec3(0.5, 0, 0.5), dem::Vec3(0, 0.5, 0.5)},
                    1 / std::sqrt(2.0)};
  // Four cells high, eight layers at z = (1.125 + k/2) a, k = 0 ... 7.
  const dem::Snapshot snap = lattice_snapshot(fcc, a, 4, 4, 1.125 * a, eps);
  ASSERT_EQ(snap.position.size(), 4u * 16 * 4);
  // Per particle 12 neighbours, 4 of them in each of the layers above and below: each of the 8 layers of 32
  // has 4 x 32 / 2 bonds in its plane, and each of the 7 pairs of adjacent layers 4 x 32 between them.
  ASSERT_EQ(snap.contacts.size(), 8u * 64 + 7u * 128);
  const double phi = M_PI / (3 * std::sqrt(2.0)) * std::pow(1 + eps, 3);
  for (dem::SlabAssignment as : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
    const dem::SlabProfile p = dem::stress_profile(snap, a, dem::Surface{}, as);
    ASSERT_EQ(p.packing_fraction.size(), 5u);  // top 4.625 a + R = 4.98 a
    // Slabs [a, 2 a) ... [3 a, 4 a): the missing layer below the first (at 0.625 a) would reach only 0.98 a,
    // and the last layer lies at 4.625 a, so all three hold whole cells.
    for (std::size_t k = 1; k <= 3; ++k) EXPECT_NEAR(p.packing_fraction[k], phi, 1e-12 * phi) << "slab " << k;
    // Slabs 2 and 3 hold no end layer: 12 contacts each; slab 1 holds the first layer (8 contacts) and a full
    // one (12): 10 on average.
    for (std::size_t k = 2; k <= 3; ++k) {
      EXPECT_EQ(p.coordination[k], 12.0) << "slab " << k;
      EXPECT_EQ(p.pair_coordination[k], 12.0) << "slab " << k;
      EXPECT_EQ(p.n_particles[k], 64.0) << "slab " << k;
    }
    EXPECT_EQ(p.coordination[1], 10.0);
  }
}

// Which contacts the coordination numbers count (docs/run-file.md, /profile): the simple-cubic lattice of
// PackingStructure above, its first layer resting on the floor (centres at R0 = a/2, overlap R0 eps) in a
// cylinder-free periodic box. The floor layer's particles have 4 neighbours in their plane, 1 above and the
// floor: `coordination` counts 6, `pair_coordination` 5; the layers above have 6 of both.
TEST(PackingStructure, PairCoordinationLeavesTheFloorContactsOut) {
  const double a = 2e-3, eps = 1e-6;
  const Lattice sc{{dem::Vec3(0, 0, 0)}, 1.0};
  const dem::Snapshot snap = lattice_snapshot(sc, a, 5, 6, 0.5 * a, eps, true);
  std::size_t floor_contacts = 0;
  for (const dem::ContactRecord& c : snap.contacts) floor_contacts += c.j == dem::ContactRecord::kFloor ? 1 : 0;
  ASSERT_EQ(floor_contacts, 25u);
  for (dem::SlabAssignment as : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
    const dem::SlabProfile p = dem::stress_profile(snap, a, dem::Surface{}, as);
    EXPECT_EQ(p.coordination[0], 6.0);
    EXPECT_EQ(p.pair_coordination[0], 5.0);
    for (std::size_t k = 1; k <= 4; ++k) {
      EXPECT_EQ(p.coordination[k], 6.0) << "slab " << k;
      EXPECT_EQ(p.pair_coordination[k], 6.0) << "slab " << k;
    }
    EXPECT_EQ(p.pair_coordination[5], 5.0);  // the top layer
  }
}

// The ratios, the depth and the sliding fractions of a slab (docs/run-file.md, /profile/<assignment>), on the
// hand-made contacts of CylindricalComponentsAndTheWallRowOfASlab with sliding flags, and a light contact b-c:
// the wall contact and the pairs a-b and a-c slide, b-c does not. By the documented definitions: k_mean =
// sigma_h / sigma_zz, k_rr = sigma_rr / sigma_zz, depth_m = z_s - z_centre, sliding_fraction = 2/3 (three pair
// contacts, two sliding), wall_sliding_fraction = 1 (one wall contact, sliding); slab 1, between those and a
// lone sphere in slab 2, holds no particle and no contact: NaN for every ratio. Tolerance 1e-12 relative (a
// quotient of sums of a few products); the fractions are ratios of small integers (2/3 to the last bit).
TEST(LoveWeberStress, RatiosDepthAndSlidingFractionsOfASlab) {
  const double Rc = 5e-3, h = 6e-3, r = 1e-3, z = 2e-3, zs = 9.5e-3;
  const double phi = M_PI / 6;
  const dem::Vec3 er(std::cos(phi), std::sin(phi), 0), et(-std::sin(phi), std::cos(phi), 0), ez(0, 0, 1);
  const dem::Vec3 a = (Rc - r) * er + z * ez, c = a + 2 * r * et;
  dem::Snapshot s;
  s.container.floor = true;
  s.container.side = dem::SideWall::Cylinder;
  s.container.cylinder_radius_m = Rc;
  s.wall_friction = 0.3;
  s.position = {a, a + 2 * r * ez, c, dem::Vec3(0, 0, 2.5 * h)};  // the 4th alone in slab 2
  s.radius = {r, r, r, r};
  auto contact = [&](std::int64_t i, std::int64_t j, const dem::Vec3& point, const dem::Vec3& normal,
                     const dem::Vec3& force, double fn, bool sliding) {
    add_contact(s, i, j, point, normal, force, fn, sliding);
  };
  contact(0, dem::ContactRecord::kSideWall, Rc * er + z * ez, er, -1.5 * er + 0.2 * et + 0.4 * ez, 1.5, true);
  contact(0, 1, a + r * ez, ez, -2.0 * ez, 2.0, true);
  contact(0, 2, a + r * et, et, -0.7 * et, 0.7, true);
  const dem::Vec3 n_bc = (et - ez).normalized();  // b to c, a light contact added for the sliding count
  contact(1, 2, a + r * ez + r * et, n_bc, -0.1 * n_bc, 0.1, false);
  dem::Surface surface;
  surface.height_m = zs;
  for (dem::SlabAssignment assign : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
    const std::string what = assign == dem::SlabAssignment::Branch ? "branch" : "centre";
    const dem::SlabProfile p = dem::stress_profile(s, h, surface, assign);
    ASSERT_EQ(p.sigma_zz.size(), 3u) << what;
    ASSERT_GT(p.sigma_zz[0], 0) << what;
    auto near = [&](double got, double want, const char* name) {
      EXPECT_NEAR(got, want, 1e-12 * std::abs(want)) << what << " " << name;
    };
    near(p.k_mean[0], p.sigma_h[0] / p.sigma_zz[0], "k_mean");
    near(p.k_rr[0], p.sigma_rr[0] / p.sigma_zz[0], "k_rr");
    EXPECT_NE(p.sigma_rr[0], p.sigma_tt[0]) << what;  // so that k_rr tells sigma_rr from sigma_tt
    EXPECT_NE(p.sigma_rr[0], p.sigma_h[0]) << what;
    for (std::size_t k = 0; k < 3; ++k) near(p.depth_m[k], zs - (static_cast<double>(k) + 0.5) * h, "depth");
    EXPECT_DOUBLE_EQ(p.sliding_fraction[0], 2.0 / 3.0) << what;
    EXPECT_EQ(p.wall_sliding_fraction[0], 1.0) << what;
    // Slab 1 holds no particle and no contact: every ratio NaN; slab 2 only the lone sphere: no contact.
    for (const auto* v : {&p.k_mean, &p.k_rr, &p.k_wall, &p.mobilisation, &p.coordination, &p.mean_normal_force_N,
                          &p.sliding_fraction, &p.wall_sliding_fraction})
      EXPECT_TRUE(std::isnan((*v)[1])) << what << " slab 1";
    EXPECT_EQ(p.coordination[2], 0.0) << what;
    EXPECT_TRUE(std::isnan(p.sliding_fraction[2])) << what;
  }
}

// Every dataset of /profile/<assignment> holds the SlabProfile field of its name, with the unit of the table in
// docs/run-file.md (transcribed here, not taken from the writer): each field is filled with its own values
// (field number q: q + 0.25 and q + 0.5 for two slabs), so a dataset written from another field, or a unit
// written wrong, shows. (MeasurementGroups.WhatIsWrittenIsWhatTheObserverReturned reads back only a few.)
TEST(MeasurementGroups, EveryProfileDatasetIsItsFieldWithTheDocumentedUnit) {
  dem::SlabProfile prof;
  struct Column {
    const char* name;
    std::vector<double> dem::SlabProfile::*field;
    const char* unit;
  };
  using P = dem::SlabProfile;
  const std::vector<Column> table = {
      {"z_bottom_m", &P::z_bottom_m, "m"}, {"z_top_m", &P::z_top_m, "m"}, {"z_centre_m", &P::z_centre_m, "m"},
      {"depth_m", &P::depth_m, "m"}, {"sigma_zz_Pa", &P::sigma_zz, "Pa"}, {"sigma_rr_Pa", &P::sigma_rr, "Pa"},
      {"sigma_tt_Pa", &P::sigma_tt, "Pa"}, {"sigma_rz_Pa", &P::sigma_rz, "Pa"}, {"sigma_xx_Pa", &P::sigma_xx, "Pa"},
      {"sigma_yy_Pa", &P::sigma_yy, "Pa"}, {"sigma_xy_Pa", &P::sigma_xy, "Pa"}, {"sigma_xz_Pa", &P::sigma_xz, "Pa"},
      {"sigma_yz_Pa", &P::sigma_yz, "Pa"}, {"sigma_h_Pa", &P::sigma_h, "Pa"},
      {"antisymmetric_norm_Pa", &P::antisymmetric_norm, "Pa"}, {"packing_fraction", &P::packing_fraction, "1"},
      {"coordination", &P::coordination, "1"}, {"pair_coordination", &P::pair_coordination, "1"},
      {"n_particles", &P::n_particles, "1"}, {"wall_pressure_Pa", &P::wall_pressure_Pa, "Pa"},
      {"wall_shear_Pa", &P::wall_shear_Pa, "Pa"}, {"k_mean", &P::k_mean, "1"}, {"k_rr", &P::k_rr, "1"},
      {"k_wall", &P::k_wall, "1"}, {"mobilisation", &P::mobilisation, "1"},
      {"mean_normal_force_N", &P::mean_normal_force_N, "N"}, {"sliding_fraction", &P::sliding_fraction, "1"},
      {"wall_sliding_fraction", &P::wall_sliding_fraction, "1"}};
  auto values = [](std::size_t q) {
    return std::vector<double>{static_cast<double>(q) + 0.25, static_cast<double>(q) + 0.5};
  };
  for (std::size_t q = 0; q < table.size(); ++q) prof.*(table[q].field) = values(q);
  const std::string path = ::testing::TempDir() + "/profile_columns_" + std::to_string(::getpid()) + ".h5";
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group g = f.root().create_group("branch");
    dem::write_profile(g, prof);
  }
  const h5::File f(path, h5::Mode::Read);
  const h5::Group g = f.root().open_group("branch");
  for (std::size_t q = 0; q < table.size(); ++q) {
    EXPECT_EQ(g.read_doubles(table[q].name), values(q)) << table[q].name;
    EXPECT_EQ(g.dataset_attribute_string(table[q].name, "unit"), table[q].unit) << table[q].name;
  }
  EXPECT_EQ(g.children().size(), table.size());  // no dataset the table does not name
  std::filesystem::remove(path);
}

// The batch table (/batches, docs/run-file.md): every column holds the BatchRecord field of its name, with the
// documented unit, and read_batches (which a resumed run's checkpoint goes through) gives the rows back. Each
// field of row k holds its own value (field number q: 10 k + q), so two columns swapped on writing or on
// reading, or a unit written wrong, show.
TEST(BatchTable, EveryColumnIsItsFieldWithTheDocumentedUnitAndReadsBack) {
  std::vector<dem::BatchRecord> rows(2);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double b = 10.0 * static_cast<double>(k);
    rows[k] = {b + 1, static_cast<std::int64_t>(b + 2), b + 3, b + 4, b + 5, b + 6, b + 7, b + 8, b + 9, b + 10,
               b + 11, static_cast<std::int64_t>(k)};
  }
  struct Column {
    const char* name;
    double (*get)(const dem::BatchRecord&);
    const char* unit;
  };
  const std::vector<Column> table = {
      {"time_s", [](const dem::BatchRecord& r) { return r.time_s; }, "s"},
      {"mass_kg", [](const dem::BatchRecord& r) { return r.mass_kg; }, "kg"},
      {"fill_height_m", [](const dem::BatchRecord& r) { return r.fill_height_m; }, "m"},
      {"max_top_m", [](const dem::BatchRecord& r) { return r.max_top_m; }, "m"},
      {"bottom_force_z_N", [](const dem::BatchRecord& r) { return r.bottom_force_z_N; }, "N"},
      {"bottom_stress_Pa", [](const dem::BatchRecord& r) { return r.bottom_stress_Pa; }, "Pa"},
      {"wall_force_z_N", [](const dem::BatchRecord& r) { return r.wall_force_z_N; }, "N"},
      {"wall_force_normal_N", [](const dem::BatchRecord& r) { return r.wall_force_normal_N; }, "N"},
      {"kinetic_energy_J", [](const dem::BatchRecord& r) { return r.kinetic_energy_J; }, "J"},
      {"settle_time_s", [](const dem::BatchRecord& r) { return r.settle_time_s; }, "s"}};
  const std::string path = ::testing::TempDir() + "/batch_columns_" + std::to_string(::getpid()) + ".h5";
  {
    h5::File f(path, h5::Mode::Truncate);
    h5::Group g = f.root().create_group("batches");
    dem::write_batches(g, rows);
  }
  const h5::File f(path, h5::Mode::Read);
  const h5::Group g = f.root().open_group("batches");
  for (const Column& c : table) {
    EXPECT_EQ(g.read_doubles(c.name), (std::vector<double>{c.get(rows[0]), c.get(rows[1])})) << c.name;
    EXPECT_EQ(g.dataset_attribute_string(c.name, "unit"), c.unit) << c.name;
  }
  EXPECT_EQ(g.read_ints("index"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(g.read_ints("n_particles"), (std::vector<std::int64_t>{2, 12}));
  EXPECT_EQ(g.read_ints("settled"), (std::vector<std::int64_t>{0, 1}));
  for (const char* name : {"index", "n_particles", "settled"}) EXPECT_EQ(g.dataset_attribute_string(name, "unit"), "1");
  const std::vector<dem::BatchRecord> back = dem::read_batches(g);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (const Column& c : table) EXPECT_EQ(c.get(back[k]), c.get(rows[k])) << "row " << k << " " << c.name;
    EXPECT_EQ(back[k].n_particles, rows[k].n_particles) << "row " << k;
    EXPECT_EQ(back[k].settled, rows[k].settled) << "row " << k;
  }
  std::filesystem::remove(path);
}

// The free-surface height (docs/run-file.md, surface_height_m) of the simple-cubic lattice of
// SimpleCubicLatticeGivesPhiPiOverSixAndSixContacts, whose top layer's bins of d/4 (d = a) have packing
// fractions that follow from the cap volumes: with the layer's centre c = 7.625 a in the middle of the bin
// [7.5 a, 7.75 a), the two bins above hold the slices u = z - c in [a/8, 3a/8] and [3a/8, a/2] of its spheres,
//     phi = pi/(a^2 a/4) int (R^2 - u^2) du = 35 pi/192 (0.573) and 11 pi/384 (0.090)   (R = a/2),
// and the bulk value is pi/6 (checked there). Scanning down, the first bin reaching half of it (pi/12, 0.262) is
// [7.75 a, 8 a), and the interpolation between its centre and the bin above gives
//     z_s = 7.875 a + (a/4) (35/192 - 1/12) / (35/192 - 11/384) = 7.875 a + (a/4) 38/59 = 8.0360 a.
// (Half the bulk value is the definition: at 0.3 of it the same bins give 8.09 a.) Tolerance 1e-5 a: the
// spheres' radius is R (1 + 1e-6) so that the engine finds the contacts, which moves each phi, and so the
// interpolated height, by a few 1e-6 relative.
TEST(PackingStructure, FreeSurfaceOfTheSimpleCubicLatticeIsWherePhiFallsToHalfItsBulkValue) {
  const double a = 2e-3, eps = 1e-6;
  const Lattice sc{{dem::Vec3(0, 0, 0)}, 1.0};
  const dem::Snapshot snap = lattice_snapshot(sc, a, 5, 8, 0.625 * a, eps);
  const dem::Surface surface = dem::free_surface(snap, a);
  EXPECT_NEAR(surface.bulk_packing_fraction, M_PI / 6, 1e-5);
  EXPECT_NEAR(surface.height_m, (7.875 + 0.25 * 38.0 / 59.0) * a, 1e-5 * a);
}

// fraction_below_mean counts the contacts with F_n < <F_n> (docs/run-file.md, /statistics), strictly: a set of
// equal forces (a crystal's, loaded evenly) has none below its mean. The mean of four 2 N is 2 N exactly.
TEST(ForcePdf, EqualForcesHaveNoneBelowTheirMean) {
  const dem::ForcePdf p = dem::force_pdf({2.0, 2.0, 2.0, 2.0});
  EXPECT_EQ(p.mean_normal_force_N, 2.0);
  EXPECT_EQ(p.fraction_below_mean, 0.0);
}

}  // namespace
