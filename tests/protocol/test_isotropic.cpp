// Isotropically compressed 3D-periodic packings (no gravity, no walls) give a diagonal Love-Weber stress
// tensor with equal diagonal entries (docs/physics.md §6.1), measured with take_snapshot + stress_profile.
//
// stress_profile cuts slabs along z from z = 0, while a z-periodic box holds its particles in [-L/2, L/2):
// the snapshot's positions are shifted by +L/2 in z, and one slab of height L is used with the Centre
// assignment. For a pair the Centre form adds f (x) (x_i - c) for i and -f (x) (x_j' - c) for j, with x_j'
// the image of j next to i, i.e. f (x) (x_i - x_j'), the pair form with the minimum image; so the one slab
// holds the exact whole-box tensor (the Branch form would clip branches that cross the box's top face). The
// test also sums f (x) l over the contacts itself and requires the two to agree to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "observe/measure.hpp"
#include "observe/snapshot.hpp"
#include "step/system.hpp"

namespace {

using dem::Vec3;
using Tensor = Eigen::Matrix3d;

constexpr double kR = 1e-3;  // m, the paper's spheres (d = 2 mm)

dem::SystemSettings periodic_settings(double side_m) {
  dem::SystemSettings s;  // paper material and contact law (docs/physics.md §1-§2)
  s.gravity_m_s2 = Vec3::Zero();
  s.container.floor = false;
  s.container.side = dem::SideWall::Periodic;
  s.container.set_period(Vec3(side_m, side_m, side_m));
  return s;
}

// Whole-box tensor through the observers (see the file comment) and directly from the contacts.
struct BoxStress {
  Tensor profile = Tensor::Zero(), direct = Tensor::Zero();
  std::vector<Tensor> per_contact;  // f (x) l / V of each contact
};

BoxStress box_stress(const dem::System& system) {
  dem::Snapshot s = dem::take_snapshot(system);
  const double L = system.container().period_m.z();
  const double V = L * L * L;
  BoxStress out;
  for (const dem::ContactRecord& c : s.contacts) {
    EXPECT_FALSE(c.is_wall());
    const double l = s.radius[c.i] + s.radius[c.j] - c.overlap_m;
    const Tensor t = c.force * (-l * c.normal).transpose() / V;  // l = x_i - x_j' = -|l| n
    out.direct += t;
    out.per_contact.push_back(t);
  }
  for (Vec3& x : s.position) x.z() += 0.5 * L;
  for (dem::ContactRecord& c : s.contacts) c.point.z() += 0.5 * L;
  const dem::SlabProfile prof = dem::stress_profile(s, L, dem::Surface{}, dem::SlabAssignment::Centre);
  out.profile << prof.sigma_xx[0], prof.sigma_xy[0], prof.sigma_xz[0], prof.sigma_xy[0], prof.sigma_yy[0],
      prof.sigma_yz[0], prof.sigma_xz[0], prof.sigma_yz[0], prof.sigma_zz[0];
  EXPECT_NEAR(prof.slab_height_m, L, 1e-15);
  EXPECT_EQ(static_cast<std::size_t>(prof.n_particles[0]), s.position.size());
  return out;
}

void relax(dem::System& system, int steps) {
  for (int k = 0; k < steps; ++k) system.step();
}

// FCC crystal, 4 x 4 x 4 cells (256 spheres), nearest neighbours overlapping by delta = 0.2% of d, with a
// random jitter of +-delta/4 per coordinate, relaxed with the contact damping. For the perfect crystal every
// sphere has 12 contacts at overlap delta, and by cubic symmetry the stress is p 1 with
//     p = (1/3V) sum_c |f_c| |l_c| = 6 N f(delta) (d - delta) / (3 V),   f = k_H delta^{3/2}, k_H = (4/3) E* sqrt(R/2).
// Tolerances: diagonal entries equal and off-diagonals zero to 1% of p (the relaxed jitter leaves force
// differences of a few % of the mean on individual contacts, averaging out over 1536 contacts by cubic
// symmetry; a wrong minimum image across a face or a missing component is tens of percent); p within 2% of
// the crystal value (the jitter changes the mean overlap only in second order, ~(1/4)^2 of delta's 3/2 law).
TEST(IsotropicStress, CompressedFccCrystalIsIsotropicWithTheCrystalPressure) {
  const int cells = 4;
  const double delta = 0.002 * 2 * kR;
  const double a = std::sqrt(2.0) * (2 * kR - delta);
  const double L = cells * a;
  dem::System system(periodic_settings(L));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.25 * delta, 0.25 * delta);
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const Vec3& b : basis) {
          Vec3 x = (Vec3(i, j, k) + b + Vec3(0.25, 0.25, 0.25)) * a - Vec3(0.5, 0.5, 0.5) * L;
          x += Vec3(jitter(rng), jitter(rng), jitter(rng));
          system.add_particle(x, Vec3::Zero(), Vec3::Zero(), kR, 2500);
        }
  system.prepare();
  relax(system, 3000);
  const BoxStress st = box_stress(system);
  const std::size_t n = system.particles().size();
  ASSERT_EQ(n, 256u);
  EXPECT_EQ(st.per_contact.size(), 6 * n);
  const double p = st.profile.trace() / 3;
  const double e_star = system.particle_particle().effective_modulus_Pa;
  const double k_h = 4.0 / 3.0 * e_star * std::sqrt(0.5 * kR);
  const double p_fcc = 6.0 * static_cast<double>(n) * k_h * std::pow(delta, 1.5) * (2 * kR - delta) / (3 * L * L * L);
  std::cout << "FCC: p = " << p << " Pa (crystal " << p_fcc << " Pa), tensor/p =\n" << st.profile / p << "\n";
  // The profile stores the symmetric part (the stress; docs/physics.md §6.1).
  EXPECT_LT((st.profile - 0.5 * (st.direct + st.direct.transpose())).norm(), 1e-12 * st.direct.norm());
  EXPECT_NEAR(p, p_fcc, 0.02 * p_fcc);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(st.profile(r, c), r == c ? p : 0.0, 0.01 * p) << "(" << r << "," << c << ")";
}

// A random packing: 300 spheres placed at random without overlaps at phi = 0.35, then compressed
// isotropically by rescaling the box and positions in 1% steps (relaxing 300 steps after each) to phi = 0.64,
// above the frictional jamming point (~0.59-0.63, docs/physics.md §7), and relaxed. Its stress is isotropic only
// statistically: each component's deviation from p 1 must stay within 4 standard errors, the standard error
// being sd(per-contact contribution) x sqrt(contacts) (independent contacts; force balance correlates them and
// makes the real fluctuation smaller, so this is conservative). 4 sigma: a false alarm once in ~10^4 runs of
// a fixed seed is irrelevant, while an anisotropy from a bug (a periodic direction mishandled, a component
// transposed into another) is of order p itself, i.e. ~ 30 standard errors.
TEST(IsotropicStress, CompressedRandomPackingIsIsotropicWithinStatistics) {
  const std::size_t n = 300;
  const double v_sphere = 4.0 / 3.0 * M_PI * kR * kR * kR;
  double L = std::cbrt(static_cast<double>(n) * v_sphere / 0.35);
  const double L_final = std::cbrt(static_cast<double>(n) * v_sphere / 0.64);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Vec3> x, v;
  const dem::Container probe = periodic_settings(L).container;
  while (x.size() < n) {
    const Vec3 c(u(rng) * L, u(rng) * L, u(rng) * L);
    bool free = true;
    for (const Vec3& y : x) free = free && probe.minimum_image(y - c).norm() >= 2 * kR;
    if (free) x.push_back(c);
  }
  v.assign(n, Vec3::Zero());
  std::vector<Vec3> w(n, Vec3::Zero());
  auto build = [&](double side) {
    auto sys = std::make_unique<dem::System>(periodic_settings(side));
    for (std::size_t i = 0; i < n; ++i) sys->add_particle(x[i], v[i], w[i], kR, 2500);
    sys->prepare();
    return sys;
  };
  std::unique_ptr<dem::System> system;
  while (L > L_final) {
    const double next = std::max(L_final, 0.99 * L);
    for (Vec3& y : x) y *= next / L;
    L = next;
    system = build(L);
    relax(*system, 300);
    x = system->particles().position;
    v = system->particles().velocity;
    w = system->particles().angular_velocity;
  }
  system = build(L);
  relax(*system, 4000);
  const BoxStress st = box_stress(*system);
  const double p = st.profile.trace() / 3;
  const double nc = static_cast<double>(st.per_contact.size());
  std::cout << "random: " << nc << " contacts, p = " << p << " Pa, tensor/p =\n" << st.profile / p << "\n";
  // The profile stores the symmetric part (the stress; docs/physics.md §6.1).
  EXPECT_LT((st.profile - 0.5 * (st.direct + st.direct.transpose())).norm(), 1e-12 * st.direct.norm());
  ASSERT_GT(nc, 2.0 * static_cast<double>(n)) << "not jammed: too few contacts for a load-bearing packing";
  ASSERT_GT(p, 0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double mean = 0, var = 0;
      for (const Tensor& t : st.per_contact) mean += t(r, c);
      mean /= nc;
      for (const Tensor& t : st.per_contact) var += (t(r, c) - mean) * (t(r, c) - mean);
      const double standard_error = std::sqrt(var / (nc - 1)) * std::sqrt(nc);
      const double sym = 0.5 * (st.profile(r, c) + st.profile(c, r));
      std::cout << "(" << r << "," << c << ") deviation " << (sym - (r == c ? p : 0.0)) / standard_error
                << " standard errors (" << standard_error / p << " p)\n";
      EXPECT_LT(std::abs(sym - (r == c ? p : 0.0)), 4 * standard_error) << "(" << r << "," << c << ")";
    }
}

}  // namespace
