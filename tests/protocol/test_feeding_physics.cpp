// Physics validation of the feeding protocol and the stress observers (docs/physics.md §4 V10-V13, §5, §6), on
// packings poured through `dem run` (the full protocol: insertion, settling to rest, batch records, final
// measurements) and read back from the run files:
//   V10  periodic hydrostatic column: bottom force = N m g; slab sigma_zz = rho_p g (integral of phi)
//   V11  cylinder global balance: bottom force + side-wall vertical force = N m g
//   V12  per-plane / per-slab vertical balance with the branch-fraction slabs
//   V13  virial identity of the whole packing
//   Janssen effect in a small silo: the bottom stress falls clearly below rho_b g H and saturates
// The two runs (periodic-small, cylinder-small; see protocol_support.hpp) are made once per build and shared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include "observe/measure.hpp"
#include "protocol_support.hpp"

namespace {

using namespace protocol_test;
using dem::ContactRecord;
using dem::Vec3;

double gravity(const RunData& r) { return r.scene.system.gravity_m_s2.norm(); }

double total_weight(const RunData& r) {
  return gravity(r) * std::accumulate(r.mass.begin(), r.mass.end(), 0.0);
}

// Net contact force on each particle (pairs: f on i, -f on j; walls: f on i), from the stored contacts.
std::vector<Vec3> net_contact_forces(const dem::Snapshot& s) {
  std::vector<Vec3> f(s.position.size(), Vec3::Zero());
  for (const ContactRecord& c : s.contacts) {
    f[static_cast<std::size_t>(c.i)] += c.force;
    if (!c.is_wall()) f[static_cast<std::size_t>(c.j)] -= c.force;
  }
  return f;
}

// Upward side-wall force on each particle.
std::vector<double> side_wall_fz(const dem::Snapshot& s) {
  std::vector<double> f(s.position.size(), 0.0);
  for (const ContactRecord& c : s.contacts)
    if (c.j == ContactRecord::kSideWall) f[static_cast<std::size_t>(c.i)] += c.force.z();
  return f;
}

// ------------------------------------------------------------------------------------------- batches
// Every batch of both runs must have ended by the settling criterion (the "at rest" of docs/physics.md §4), or
// the balance tests below test a moving packing.
TEST(FeedingAtRest, EveryBatchMeetsTheSettlingCriterion) {
  for (const std::string& path : {periodic_run(), cylinder_run()}) {
    const auto settled = read_ints(path, "batches", "settled");
    const auto n = read_ints(path, "batches", "n_particles");
    const auto ke = read_doubles(path, "batches", "kinetic_energy_J");
    const RunData r = read_run(path);
    const double d = r.scene.particle_diameter_m;
    const double mgd = r.mass.front() * gravity(r) * d;
    ASSERT_EQ(settled.size(), static_cast<std::size_t>(r.scene.feeding.batches)) << path;
    for (std::size_t b = 0; b < settled.size(); ++b) {
      EXPECT_EQ(settled[b], 1) << path << " batch " << b;
      EXPECT_LT(ke[b], 1e-6 * static_cast<double>(n[b]) * mgd) << path << " batch " << b;
    }
    EXPECT_EQ(n.back(), static_cast<std::int64_t>(r.snapshot.position.size()));
    EXPECT_EQ(n.back(), r.scene.feeding.total_particles);
  }
}

// ------------------------------------------------------------------------------------------- V10
// Bottom force of the periodic box equals the weight, batch by batch. Tolerance 1e-3 (docs/physics.md V10):
// at rest the packing's net force sum(m a) is bounded by the settle criterion (bottom force steady to 1e-4
// over 1000 steps), so 1e-3 leaves a factor 10; a single floor contact lost or counted twice would already
// move the sum by about 1/(number of floor contacts) ~ 1%, ten times the tolerance.
TEST(V10PeriodicColumn, BottomForceEqualsWeight) {
  const std::string path = periodic_run();
  const RunData r = read_run(path);
  const auto force = read_doubles(path, "batches", "bottom_force_z_N");
  const auto stress = read_doubles(path, "batches", "bottom_stress_Pa");
  const auto mass = read_doubles(path, "batches", "mass_kg");
  const double g = gravity(r);
  const double area = r.snapshot.container.cross_section_m2();
  ASSERT_DOUBLE_EQ(area, 0.02 * 0.02);
  for (std::size_t b = 0; b < force.size(); ++b) {
    const double weight = mass[b] * g;
    EXPECT_NEAR(force[b], weight, 1e-3 * weight) << "batch " << b;
    EXPECT_NEAR(stress[b], weight / area, 1e-3 * weight / area) << "batch " << b;
  }
  // The final packing's stored floor contacts carry the same weight (no side wall in a periodic box).
  double floor = 0, wall = 0;
  for (const ContactRecord& c : r.snapshot.contacts) {
    if (c.j == ContactRecord::kFloor) floor += c.force.z();
    if (c.j == ContactRecord::kSideWall) wall += 1;
  }
  EXPECT_EQ(wall, 0);
  EXPECT_NEAR(floor, total_weight(r), 1e-3 * total_weight(r));
  EXPECT_NEAR(mass.back(), std::accumulate(r.mass.begin(), r.mass.end(), 0.0), 1e-12 * mass.back());
}

// rho_p g times the integral of the measured packing fraction from the top of the pile (where phi = 0) down
// to z, averaged over [a, b]: the hydrostatic sigma_zz of a slab (docs/physics.md V10). phi is taken in bins of
// d/40 (exact sphere-bin volumes); the slab average of the cumulative integral uses the trapezoidal rule on
// the bin edges, whose error (bins 1/40 of the slab) is far below 1e-4 of the value.
struct Hydrostatic {
  dem::PackingProfile phi;
  double rho_g = 0;
  std::vector<double> above;  // integral of phi from edge k to the top, at every bin edge
  Hydrostatic(const RunData& r, double bin) {
    phi = dem::packing_profile(r.snapshot, bin);
    rho_g = r.scene.particle_density_kg_m3 * gravity(r);
    above.assign(phi.packing_fraction.size() + 1, 0.0);
    for (std::size_t k = phi.packing_fraction.size(); k-- > 0;) above[k] = above[k + 1] + phi.packing_fraction[k] * bin;
  }
  double slab_mean(double a, double b) const {
    const double bin = phi.bin_m;
    const auto ka = static_cast<std::size_t>(std::llround(a / bin)), kb = static_cast<std::size_t>(std::llround(b / bin));
    double sum = 0;
    for (std::size_t k = ka; k < kb; ++k) {
      const double lo = k < above.size() ? above[k] : 0.0, hi = k + 1 < above.size() ? above[k + 1] : 0.0;
      sum += 0.5 * (lo + hi) * bin;
    }
    return rho_g * sum / (b - a);
  }
};

// Slab sigma_zz (branch-fraction assignment, the reference of docs/physics.md §6.1c) against rho_p g int phi ds.
// Compared slabs: those whose top lies at least 2 d below the free surface z_s. Above that the integral is the
// weight of one or two loose layers, and the difference between counting a sphere's weight at its centre
// (what the contact forces carry across a plane) and spreading it over its volume (what int phi does) is a
// sizeable fraction of it; docs/physics.md §7 also flags the top 1-2 d. Tolerance 2% (docs/physics.md V10): below 2 d
// the weight above a plane is >= 2 layers of ~115 spheres, the centre-versus-volume difference is a fraction
// of a sphere's weight per crossing sphere, random in sign, i.e. well under 1%; the rest residual is 1e-3.
// A wrong slab volume, a branch counted twice or a missing floor contact would be off by >> 2%.
void expect_hydrostatic(const RunData& r, const dem::SlabProfile& prof, const std::string& what) {
  const double d = r.scene.particle_diameter_m;
  const Hydrostatic hyd(r, prof.slab_height_m / 40 < d / 40 ? prof.slab_height_m / 40 : d / 40);
  int compared = 0;
  for (std::size_t k = 0; k < prof.sigma_zz.size(); ++k) {
    if (prof.z_top_m[k] > prof.surface_height_m - 2 * d) continue;
    const double expected = hyd.slab_mean(prof.z_bottom_m[k], prof.z_top_m[k]);
    EXPECT_NEAR(prof.sigma_zz[k], expected, 0.02 * expected)
        << what << " slab " << k << " [" << prof.z_bottom_m[k] << ", " << prof.z_top_m[k] << "] m";
    std::cout << what << " slab " << k << " sigma_zz " << prof.sigma_zz[k] << " Pa, rho_p g int phi " << expected
              << " Pa, rel " << prof.sigma_zz[k] / expected - 1 << "\n";
    ++compared;
  }
  EXPECT_GE(compared, 2) << what << ": too few slabs below the surface layer to test anything";
}

TEST(V10PeriodicColumn, SlabStressFollowsIntegratedPackingFraction) {
  const std::string path = periodic_run();
  const RunData r = read_run(path);
  const double d = r.scene.particle_diameter_m;
  // The run's own profile (the paper's 3 d slabs), as stored in /profile/branch ...
  dem::SlabProfile stored;
  {
    const h5::File f(path, h5::Mode::Read);
    const h5::Group g = f.root().open_group("profile").open_group("branch");
    stored.slab_height_m = g.attribute_double("slab_height_m");
    stored.surface_height_m = g.attribute_double("surface_height_m");
    stored.z_bottom_m = g.read_doubles("z_bottom_m");
    stored.z_top_m = g.read_doubles("z_top_m");
    stored.sigma_zz = g.read_doubles("sigma_zz_Pa");
  }
  ASSERT_NEAR(stored.slab_height_m, 3 * d, 1e-12);
  expect_hydrostatic(r, stored, "stored 3 d slabs");
  // ... and thin slabs of one diameter recomputed from the stored contacts, which test more depths.
  const dem::Surface surface = dem::free_surface(r.snapshot, d);
  EXPECT_NEAR(surface.height_m, stored.surface_height_m, 1e-12);
  expect_hydrostatic(r, dem::stress_profile(r.snapshot, d, surface, dem::SlabAssignment::Branch), "1 d slabs");
}

// ------------------------------------------------------------------------------------------- V11
// Bottom plus side-wall vertical force equals the weight in the cylinder, batch by batch (/batches) and in
// the final packing's stored contacts. Tolerance 1e-3 (docs/physics.md V11), justified as for V10; here most of
// the weight hangs on the wall (Janssen), so a sign error or a missing tangential part of the wall force
// would be off by tens of percent.
TEST(V11CylinderBalance, BottomPlusWallEqualsWeight) {
  const std::string path = cylinder_run();
  const RunData r = read_run(path);
  const auto bottom = read_doubles(path, "batches", "bottom_force_z_N");
  const auto wall = read_doubles(path, "batches", "wall_force_z_N");
  const auto mass = read_doubles(path, "batches", "mass_kg");
  const double g = gravity(r);
  for (std::size_t b = 0; b < bottom.size(); ++b) {
    const double weight = mass[b] * g;
    EXPECT_NEAR(bottom[b] + wall[b], weight, 1e-3 * weight) << "batch " << b;
  }
  // The wall really carries load here (otherwise this test would be V10 again).
  EXPECT_GT(wall.back(), 0.2 * mass.back() * g);
  double floor = 0, side = 0;
  for (const ContactRecord& c : r.snapshot.contacts) {
    if (c.j == ContactRecord::kFloor) floor += c.force.z();
    if (c.j == ContactRecord::kSideWall) side += c.force.z();
  }
  EXPECT_NEAR(floor + side, total_weight(r), 1e-3 * total_weight(r));
}

// ------------------------------------------------------------------------------------------- V12
// Vertical balance of the material above a plane, as the branch-fraction slabs measure it.
// With branch fractions, V sigma_zz(slab [a, b]) = int_a^b T(z) dz, where T(z) is the total vertical force
// carried across the plane z by the branches that cross it (pair branches centre to centre, floor branches
// floor to centre). Newton for the spheres whose centres lie above z gives, exactly,
//     T(z) = sum_{z_i > z} (m_i g - f_wall,z,i) + R(z),     R(z) = sum_{z_i > z} (F_i - m_i g)_z,
// with f_wall,z,i the upward side-wall force on sphere i and F_i its net contact force: the weight above minus
// the wall friction above (docs/physics.md V12 in its exact plane form), plus the rest residual R. So
//     A h sigma_zz(slab) = sum_i (m_i g - f_wall,z,i) clamp(z_i - a, 0, h) + int R.
void expect_branch_slabs_carry_weight_minus_wall_friction_above(const std::string& path) {
  const RunData r = read_run(path);
  const dem::Snapshot& s = r.snapshot;
  const double d = r.scene.particle_diameter_m, g = gravity(r);
  const double h = 0.5 * d;  // thin slabs: many planes tested
  const dem::Surface surface = dem::free_surface(s, d);
  const dem::SlabProfile prof = dem::stress_profile(s, h, surface, dem::SlabAssignment::Branch);
  const double area = s.container.cross_section_m2();
  const std::vector<double> fw = side_wall_fz(s);
  const std::vector<Vec3> net = net_contact_forces(s);
  double worst_exact = 0, worst_rest = 0;
  int compared = 0;
  for (std::size_t k = 0; k < prof.sigma_zz.size(); ++k) {
    const double a = prof.z_bottom_m[k];
    double load = 0, residual = 0, weight_above = 0;
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      const double w = std::clamp(s.position[i].z() - a, 0.0, h);
      load += (r.mass[i] * g - fw[i]) * w;
      residual += (net[i].z() - r.mass[i] * g) * w;
      if (s.position[i].z() > a) weight_above += r.mass[i] * g;
    }
    const double measured = area * h * prof.sigma_zz[k];
    // (1) The branch-fraction slab is exactly the plane balance: round-off only (relative to the weight above,
    // the size of the terms summed). This is the property that makes it the reference (docs/physics.md §6.1c).
    const double scale = weight_above * h;
    if (scale > 0) {
      EXPECT_NEAR(measured, load + residual, 1e-9 * scale) << "slab " << k;
      worst_exact = std::max(worst_exact, std::abs(measured - load - residual) / scale);
    }
    // (2) At rest the residual is small: the slab carries the weight above minus the wall friction above.
    // Compared below the top 2 d (where fewer than two layers lie above) with a tolerance of 1% of the weight
    // above: the settle criterion bounds the net force of the packing to ~1e-4 of its weight, and R(z) is a
    // partial sum of the same residual forces; 1% is tighter than docs/physics.md's 3% because the exact plane
    // form has no slab-averaging error. A wrong sign or a missing part of the wall force would be off by the
    // wall load, ~50% of the weight here.
    if (prof.z_top_m[k] <= surface.height_m - 2 * d) {
      EXPECT_NEAR(measured, load, 0.01 * scale) << "slab " << k;
      worst_rest = std::max(worst_rest, std::abs(measured - load) / scale);
      ++compared;
    }
  }
  std::cout << "V12: " << compared << " slabs; worst exact-identity error " << worst_exact
            << " of the weight above, worst rest residual " << worst_rest << "\n";
  EXPECT_GE(compared, 60);
}

TEST(V12SlabBalance, BranchSlabsCarryWeightMinusWallFrictionAbove) {
  expect_branch_slabs_carry_weight_minus_wall_friction_above(cylinder_run());
}

// The same balance for a polydisperse packing (diameters d (1 +- 0.3)): each sphere's own mass in the weight,
// its own radius in the branch vectors (x_j = x_i + (R_i + R_j - delta) n) and the volume it puts in each slab.
// The same tolerances: the identity is exact whatever the sizes, and the rest residual is bounded by the same
// settle criterion. The sizes really differ in the run (checked), so this is not the monodisperse test again.
TEST(V12SlabBalance, PolydisperseBranchSlabsCarryWeightMinusWallFrictionAbove) {
  const std::string path = polydisperse_cylinder_run();
  const RunData r = read_run(path);
  const auto [lo, hi] = std::minmax_element(r.snapshot.radius.begin(), r.snapshot.radius.end());
  const double d = r.scene.particle_diameter_m;
  EXPECT_LT(2 * *lo, 0.75 * d);
  EXPECT_GT(2 * *hi, 1.25 * d);
  expect_branch_slabs_carry_weight_minus_wall_friction_above(path);
  // V11 for it: floor and wall carry the weight of every batch (1e-3, V11's tolerance).
  const auto bottom = read_doubles(path, "batches", "bottom_force_z_N");
  const auto wall = read_doubles(path, "batches", "wall_force_z_N");
  const auto mass = read_doubles(path, "batches", "mass_kg");
  for (std::size_t b = 0; b < bottom.size(); ++b)
    EXPECT_NEAR(bottom[b] + wall[b], mass[b] * gravity(r), 1e-3 * mass[b] * gravity(r)) << "batch " << b;
  // The slabs' packing fraction integrates to the spheres' volume above the floor (exact partial-sphere
  // volumes; only the static floor overlaps, ~1e-4 R deep, lie below z = 0: 1e-5 of the volume).
  const dem::SlabProfile prof =
      dem::stress_profile(r.snapshot, 3 * d, dem::free_surface(r.snapshot, d), dem::SlabAssignment::Branch);
  double phi_volume = 0, volume = 0;
  for (double phi : prof.packing_fraction) phi_volume += phi * 3 * d * r.snapshot.container.cross_section_m2();
  for (double rad : r.snapshot.radius) volume += 4.0 / 3.0 * M_PI * rad * rad * rad;
  EXPECT_NEAR(phi_volume / volume, 1.0, 1e-5);
}

// The slab-difference form of docs/physics.md V12 with the run's own 3 d slabs (/profile/branch):
//     A [sigma_zz(k) - sigma_zz(k+1)] = (weight - upward wall friction) of the material between the slab centres.
// With slab averages this is exact when "between the slab centres" means a tent weight: from the plane form
// above, A [sigma(k) - sigma(k+1)] = (1/h) int_{slab k} [T(z) - T(z + h)] dz = sum_i (m_i g - f_wall,z,i) t_k(z_i),
// t_k rising linearly from 0 at the centre of slab k to 1 at the face between the slabs and back to 0 at the
// centre of slab k+1 (plus the rest residual). Tolerance 3% of the tent-weighted weight (docs/physics.md V12);
// relative to the weight, not to the difference, because at depth the weight is almost all carried by the
// wall and the difference tends to 0. (Taking instead rho_b = rho_p phi from the slabs' volumes and tau_w from
// the wall contacts whose point lies in each slab, as the paper's reading of V12 does, mixes three different
// weightings; in this run that estimate is off by up to ~6% of a slab's weight: sphere caps crossing the outer
// faces and wall layering, not a balance error. It is not asserted.)
TEST(V12SlabBalance, PaperSlabDifferencesMatchWeightMinusWallFrictionBetweenCentres) {
  const std::string path = cylinder_run();
  const RunData r = read_run(path);
  const dem::Snapshot& s = r.snapshot;
  const h5::File f(path, h5::Mode::Read);
  const h5::Group g = f.root().open_group("profile").open_group("branch");
  const double h = g.attribute_double("slab_height_m");
  const double zs = g.attribute_double("surface_height_m");
  const auto szz = g.read_doubles("sigma_zz_Pa"), zbot = g.read_doubles("z_bottom_m"), ztop = g.read_doubles("z_top_m");
  const double area = s.container.cross_section_m2();
  const double d = r.scene.particle_diameter_m, grav = gravity(r);
  const std::vector<double> fw = side_wall_fz(s);
  ASSERT_NEAR(h, 3 * d, 1e-12);
  int compared = 0;
  for (std::size_t k = 0; k + 1 < szz.size(); ++k) {
    if (ztop[k + 1] > zs - 2 * d) break;
    const double face = zbot[k + 1];
    double weight = 0, load = 0;
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      const double t = std::max(0.0, 1 - std::abs(s.position[i].z() - face) / h);
      weight += r.mass[i] * grav * t;
      load += (r.mass[i] * grav - fw[i]) * t;
    }
    const double lhs = area * (szz[k] - szz[k + 1]);
    EXPECT_NEAR(lhs, load, 0.03 * weight) << "slabs " << k << ", " << k + 1;
    std::cout << "V12 paper slabs " << k << "/" << k + 1 << ": A dsigma " << lhs << " N, weight - wall friction "
              << load << " N, weight " << weight << " N\n";
    ++compared;
  }
  EXPECT_GE(compared, 8);
}

// ------------------------------------------------------------------------------------------- V13
// Virial identity of the whole packing (docs/physics.md V13), with one slab that holds the whole packing:
//     V sigma_ab = sum_i F_i,a r_i,b - sum_wall f_a x_c,b          (exact, any state; F_i net contact force)
//               = -sum_i m_i g_a r_i,b - sum_wall f_a x_c,b        (at rest, F_i = -m_i g)
// Force index first, compression positive; the floor's contact points lie at z = 0 and drop out of the b = z
// column. The profile stores the symmetric part, so both sides are symmetrised.
TEST(V13Virial, WholePackingSlabEqualsVirialOfExternalForces) {
  const RunData r = read_run(cylinder_run());
  const dem::Snapshot& s = r.snapshot;
  const double d = r.scene.particle_diameter_m, g = gravity(r);
  const double top = dem::max_particle_top(s);
  const dem::Surface surface = dem::free_surface(s, d);
  Eigen::Matrix3d exact = Eigen::Matrix3d::Zero(), rest = Eigen::Matrix3d::Zero();
  const std::vector<Vec3> net = net_contact_forces(s);
  const Vec3 gvec = r.scene.system.gravity_m_s2;
  double scale = 0;  // size of the terms: sum m g |r|
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    exact += net[i] * s.position[i].transpose();
    rest -= r.mass[i] * gvec * s.position[i].transpose();
    scale += r.mass[i] * g * s.position[i].norm();
  }
  for (const ContactRecord& c : s.contacts)
    if (c.is_wall()) {
      exact -= c.force * c.point.transpose();
      rest -= c.force * c.point.transpose();
    }
  auto sym = [](const Eigen::Matrix3d& m) -> Eigen::Matrix3d { return 0.5 * (m + m.transpose()); };
  for (dem::SlabAssignment a : {dem::SlabAssignment::Centre, dem::SlabAssignment::Branch}) {
    const dem::SlabProfile prof = dem::stress_profile(s, 1.01 * top, surface, a);
    ASSERT_GE(prof.sigma_zz.size(), 1u);
    const double volume = s.container.cross_section_m2() * prof.slab_height_m;
    Eigen::Matrix3d measured;
    measured << prof.sigma_xx[0], prof.sigma_xy[0], prof.sigma_xz[0], prof.sigma_xy[0], prof.sigma_yy[0],
        prof.sigma_yz[0], prof.sigma_xz[0], prof.sigma_yz[0], prof.sigma_zz[0];
    measured *= volume;
    // Round-off: sums of ~1e4 products of the same magnitude, relative 1e-10 of the terms leaves a margin of
    // 1e3-1e4 over double round-off while any misassigned contact is ~1e-4 of the sum or more.
    EXPECT_LT((measured - sym(exact)).norm(), 1e-10 * scale) << (a == dem::SlabAssignment::Centre ? "centre" : "branch");
    // At rest, the zz statement of docs/physics.md V13: V sigma_zz = g sum m z - sum_side f_z z_c. The residual
    // is sum (F_i + m_i g)_z z_i, bounded by the same rest criterion as V11 (vertical net forces: bottom force
    // steady to 1e-4, global balance to 1e-3), so 1e-3 of g sum m z. The other components are not asserted in
    // the rest form: their residual sum F_x z comes from horizontal sway of the column in the cylinder,
    // which the rest criterion (kinetic energy and the floor's vertical force) does not bound; the exact
    // form above holds for them.
    double zz_terms = 0;
    for (std::size_t i = 0; i < s.position.size(); ++i) zz_terms += r.mass[i] * g * s.position[i].z();
    EXPECT_NEAR(measured(2, 2), rest(2, 2), 1e-3 * zz_terms) << (a == dem::SlabAssignment::Centre ? "centre" : "branch");
    std::cout << "V13 " << (a == dem::SlabAssignment::Centre ? "centre" : "branch") << ": |exact diff|/scale "
              << (measured - sym(exact)).norm() / scale << ", |rest diff|/scale " << (measured - sym(rest)).norm() / scale
              << ", zz: V sigma " << measured(2, 2) << " vs " << rest(2, 2) << "\n";
  }
  // The zz statement of docs/physics.md spelled out: V sigma_zz = g sum m z - sum_side f_z z_c.
  double zz = 0;
  for (std::size_t i = 0; i < s.position.size(); ++i) zz += r.mass[i] * g * s.position[i].z();
  for (const ContactRecord& c : s.contacts)
    if (c.j == ContactRecord::kSideWall) zz -= c.force.z() * c.point.z();
  EXPECT_NEAR(rest(2, 2), zz, 1e-12 * scale);
}

// ------------------------------------------------------------------------------------------- Janssen
// The small silo (D = 8 d, fill 5.6 D) shows the Janssen effect: once the fill height H exceeds a few D the
// bottom stress falls clearly below the hydrostatic rho_b g H and saturates (docs/physics.md §5.1, §5.7; there
// lambda = D/(4 mu_w k) ~ 13 d for k = 0.5, so the Janssen ratio sigma/(rho_b g H) at H = 45 d is ~0.3).
// Thresholds: at H > 4 D the ratio must be < 0.75 (hydrostatic is 1; the uncertainties of rho_b (a few %)
// and of H (half a diameter in 45 d) are far smaller than the gap); and growing the fill by the last batch
// (+25% of H) must raise the bottom stress by less than 5% (saturation; hydrostatic would give +25%).
TEST(JanssenSilo, BottomStressFallsBelowHydrostaticAndSaturates) {
  const std::string path = cylinder_run();
  const RunData r = read_run(path);
  const auto H = read_doubles(path, "batches", "fill_height_m");
  const auto sigma = read_doubles(path, "batches", "bottom_stress_Pa");
  const h5::File f(path, h5::Mode::Read);
  const double phi = f.root().open_group("profile").open_group("branch").attribute_double("bulk_packing_fraction");
  const double D = 2 * r.snapshot.container.cylinder_radius_m;
  ASSERT_GT(phi, 0.5);
  ASSERT_LT(phi, 0.7);
  const double rho_b_g = r.scene.particle_density_kg_m3 * phi * gravity(r);
  int deep = 0;
  for (std::size_t b = 0; b < H.size(); ++b) {
    const double ratio = sigma[b] / (rho_b_g * H[b]);
    std::cout << "batch " << b << ": H = " << H[b] / D << " D, sigma_bottom = " << sigma[b]
              << " Pa, sigma/(rho_b g H) = " << ratio << "\n";
    // "A few D": 4 D. Batch-wise pouring compacts the top of the pile and can push the bottom stress above
    // hydrostatic for shallow fills (reverse Janssen, docs/physics.md §5.5), so the shallow batches are not tested.
    if (H[b] > 4 * D) {
      EXPECT_LT(ratio, 0.75) << "batch " << b;
      ++deep;
    }
  }
  EXPECT_GE(deep, 2);
  const std::size_t last = H.size() - 1;
  EXPECT_GT(H[last], 1.2 * H[last - 1]);
  EXPECT_LT(sigma[last], 1.05 * sigma[last - 1]);
}

}  // namespace
