// Oblique impacts on the floor in gross sliding: the tangential impulse against the normal impulse, for the
// two tangential laws (docs/physics.md §2.4, §2.8 and §2.9). No gravity; the sphere comes in at
// v = (1, 0, -0.1) m/s without spin, so the slip (1 m/s, falling by (7/2) dv_t ~ 0.17 m/s) never reverses
// and every step of the contact is sliding (asserted). Velocity Verlet applies each evaluation's force for
// one full dt (two half kicks), so a velocity change is exactly dt/m times the sum of the evaluated forces.
//   Linear spring (Coulomb cap mu |F_n| with the total normal force): in gross sliding |F_t| = mu F_n at
//     every step, hence dv_t = mu dv_n = mu (1 + e) v_n exactly, to round-off.
//   Simplified Mindlin-Deresiewicz (Yu's cap mu F_cn with the elastic force k_H delta^{3/2}): dv_t = mu J_el/m
//     with J_el = dt sum k_H delta_k^{3/2} over the steps in contact, computed here from the overlaps the
//     engine reports and k_H from the mixing rule; this differs from mu (1 + e) v_n, by the amount §2.9 gives.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"

namespace dem {
namespace {

using test::kRadius;
using test::sphere_mass;

struct Impact {
  double dv_t = 0;        // change of v_x (negative: friction opposes the slip)
  double dv_n = 0;        // change of v_z (positive: the floor pushes up)
  double elastic_impulse_Ns = 0;  // dt sum k_H delta^{3/2}
  int contact_steps = 0, sliding_steps = 0;
};

Impact oblique_impact(const std::string& tangential) {
  SystemSettings s = test::free_space_settings();
  s.container.floor = true;
  s.contact.dissipation_time_s = 2e-5;  // Table 1's A, clamped viscoelastic Hertz (docs/physics.md §2.3)
  s.contact.tangential = tangential;
  s.particle_material.sliding_friction = 0.3;
  s.wall_material = s.particle_material;
  const Vec3 v0(1.0, 0, -0.1);
  System sys(s);
  sys.add_particle(Vec3(0, 0, kRadius + 0.5 * std::abs(v0.z()) * s.dt_s), v0, Vec3::Zero(), kRadius, test::kDensity);
  sys.prepare();
  const double k_hertz = hertz_constant(sys.particle_wall(), kRadius);
  Impact r;
  for (int step = 0; step < 2000; ++step) {
    sys.step();
    const double overlap = sys.wall_contacts().overlap_m[WallContacts::Floor][0];
    if (overlap > 0) {
      ++r.contact_steps;
      r.sliding_steps += sys.wall_contacts().sliding[WallContacts::Floor][0];
      r.elastic_impulse_Ns += s.dt_s * (k_hertz * overlap * std::sqrt(overlap));
    } else if (r.contact_steps > 0) {
      break;
    }
  }
  const Vec3 v = sys.particles().velocity[0];
  r.dv_t = v.x() - v0.x();
  r.dv_n = v.z() - v0.z();
  return r;
}

// Round-off: each step's |F_t| is mu F_n to a few ulps and about 15 forces are summed, so 1e-12 relative
// is three orders above the error and far below any physical difference.
TEST(ObliqueImpulse, LinearSpringGivesMuOnePlusEVnInGrossSliding) {
  const double mu = 0.3;
  const Impact r = oblique_impact("linear_spring");
  ASSERT_GT(r.contact_steps, 5);
  ASSERT_EQ(r.sliding_steps, r.contact_steps);
  ASSERT_GT(r.dv_n, 0.1);  // the sphere bounced: dv_n = (1 + e) v_n
  EXPECT_NEAR(-r.dv_t / (mu * r.dv_n), 1.0, 1e-12);
}

// The same impact with the Mindlin-Deresiewicz law: the tangential impulse is mu times the elastic normal
// impulse (1e-12, as above), and that is not mu times the actual one: the law's deviation from
// mu (1 + e) v_n is exactly mu (J_el - m dv_n) / m. Its size at Table 1's dt is recorded in
// docs/physics.md §2.9; here it is required to be a real deviation (above 0.1 %), so that a change of the
// cap to the total force cannot pass unnoticed.
TEST(ObliqueImpulse, MindlinDeresiewiczFollowsItsElasticImpulse) {
  const double mu = 0.3, m = sphere_mass();
  const Impact r = oblique_impact("mindlin_deresiewicz");
  ASSERT_GT(r.contact_steps, 5);
  ASSERT_EQ(r.sliding_steps, r.contact_steps);
  EXPECT_NEAR(-r.dv_t / (mu * r.elastic_impulse_Ns / m), 1.0, 1e-12);
  const double shortfall = 1.0 - (-r.dv_t) / (mu * r.dv_n);
  EXPECT_GT(std::abs(shortfall), 1e-3);
  RecordProperty("shortfall_vs_mu_1_plus_e_vn", std::to_string(shortfall));
  std::printf("Mindlin-Deresiewicz: dv_t / (mu (1+e) v_n) = 1 - %.4g (e = %.4f)\n", shortfall, r.dv_n / 0.1 - 1);
}

}  // namespace
}  // namespace dem
