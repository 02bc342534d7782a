// Unit tests of the pure contact law (law/contact_law.hpp), the mixing rules and the derived scales.
// V5 (Mindlin initial stiffness) and V6 (the F_t(delta_t) curve) of docs/physics.md §4 are checked here on the
// law itself; the collision and wall cases run through System in the physics tests.
// Tolerances without their own comment are round-off (1e-12 relative or tighter): the test evaluates the
// same closed form as the law, possibly in another order.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "dem_test_support.hpp"
#include "law/contact_law.hpp"
#include "law/scales.hpp"

namespace dem {
namespace {

using test::kRadius;
using test::sphere_mass;
using test::free_space_settings;

// Material of docs/physics.md §1: E = 1e7 Pa, nu = 0.29, mu_s = 0.3, mu_r = 3 um.
const Material kGlassLike{};

PairCoefficients particle_pair() { return mix(kGlassLike, kGlassLike, kGlassLike); }

ContactInput pair_input(double overlap, const Vec3& slip = Vec3::Zero(), double dt = 1e-6) {
  ContactInput in;
  in.overlap_m = overlap;
  in.normal = Vec3(0, 0, 1);
  in.slip_velocity = slip;
  in.radius_eff_m = kRadius / 2;
  in.sqrt_radius_eff = std::sqrt(in.radius_eff_m);
  in.mass_eff_kg = sphere_mass() / 2;
  in.dt_s = dt;
  return in;
}

using ElasticMindlin = ContactLaw<HertzViscoelastic, MindlinDeresiewicz, NoRolling>;

// Mixing rule against the closed forms of docs/physics.md §1 (like materials): E* = E/(2(1-nu^2)),
// G* = E/(4(2-nu)(1+nu)); k_H = (4/3) E* sqrt(R*). Round-off tolerance (1e-14 relative): same formulas.
TEST(MixingRule, LikeMaterialsGiveTheClosedForms) {
  const PairCoefficients c = particle_pair();
  const double E = kGlassLike.youngs_modulus_Pa, nu = kGlassLike.poisson_ratio;
  EXPECT_NEAR(c.effective_modulus_Pa, E / (2 * (1 - nu * nu)), 1e-14 * E);
  EXPECT_NEAR(c.effective_shear_modulus_Pa, E / (4 * (2 - nu) * (1 + nu)), 1e-14 * E);
  // docs/physics.md §1 quotes k_H = 1.6276e5 N m^-3/2 for a particle pair (4 digits given: tolerance 1e-4).
  EXPECT_NEAR(hertz_constant(c, kRadius / 2) / 1.6276e5, 1.0, 1e-4);
  // Friction of a wall contact comes from the wall material.
  Material wall = kGlassLike;
  wall.sliding_friction = 0.5;
  EXPECT_EQ(mix(kGlassLike, wall, wall).sliding_friction, 0.5);
  EXPECT_EQ(reduced(2.0, std::numeric_limits<double>::infinity()), 2.0);
  EXPECT_DOUBLE_EQ(reduced(2.0, 2.0), 1.0);
}

// Hertz + Brilliantov damping: f = k_H (delta^{3/2} + (3/2) A sqrt(delta) rate), clamped at 0.
// Tolerances: 1e-12 relative, the law evaluates the same expression in another order.
TEST(NormalLaw, ViscoelasticForceAndClamp) {
  const PairCoefficients c = particle_pair();
  const HertzViscoelastic law{2e-5, 1.5};
  const double k = hertz_constant(c, kRadius / 2);
  const double delta = 1e-6, rate = 0.3;
  const NormalForce loading = law(c, pair_input(delta).plain(), rate);
  EXPECT_NEAR(loading.elastic_N, k * std::pow(delta, 1.5), 1e-12 * loading.elastic_N);
  EXPECT_NEAR(loading.total_N, k * (std::pow(delta, 1.5) + 1.5 * 2e-5 * std::sqrt(delta) * rate),
              1e-12 * loading.total_N);
  // Fast separation: the damping would make the force attractive; it is clamped at zero.
  const NormalForce unloading = law(c, pair_input(delta).plain(), -10.0);
  EXPECT_EQ(unloading.total_N, 0.0);
  EXPECT_GT(unloading.elastic_N, 0.0);
  // The composed law returns the force on i pointing away from j (-f n).
  ContactHistory h;
  const ElasticMindlin full{law, {}, {}};
  ContactInput in = pair_input(delta, Vec3(0, 0, rate));
  const ContactOutput out = full(c, in, h);
  EXPECT_NEAR(out.normal_force.z(), -loading.total_N, 1e-12 * loading.total_N);
}

// Tsuji-type restitution damping (LIGGGHTS hertz): beta = ln e / sqrt(ln^2 e + pi^2), e = 1 gives no damping.
TEST(NormalLaw, RestitutionModelBeta) {
  EXPECT_EQ(HertzRestitution::beta_from_restitution(1.0), 0.0);
  const double e = 0.5;
  EXPECT_NEAR(HertzRestitution::beta_from_restitution(e),
              -std::log(e) / std::sqrt(std::log(e) * std::log(e) + M_PI * M_PI), 1e-15);
}

// V5: the initial tangential stiffness equals Mindlin's no-slip stiffness 8 G* sqrt(R* delta_n)
// = 4 G sqrt(R* delta_n)/(2 - nu) for like materials. A displacement of 1e-8 delta_t,max makes the secant
// differ from the tangent by a relative 2.5e-9 (the curve is 1-(1-x)^{3/2} = 1.5x - 0.375x^2 ...),
// hence the tolerance 1e-7 ("exact" up to that curvature and round-off).
TEST(TangentialLaw, MindlinInitialStiffness) {
  const PairCoefficients c = particle_pair();
  const double delta_n = 1e-6;
  const double E = kGlassLike.youngs_modulus_Pa, nu = kGlassLike.poisson_ratio;
  const double G = E / (2 * (1 + nu));
  const double expected = 4 * G * std::sqrt(kRadius / 2 * delta_n) / (2 - nu);
  const double delta_t_max = c.sliding_friction * (2 - nu) / (2 * (1 - nu)) * delta_n;
  const double delta_t = 1e-8 * delta_t_max;
  const HertzViscoelastic normal{0, 1.5};
  const ContactInput in = pair_input(delta_n);
  const NormalForce fn = normal(c, in.plain(), 0);
  PlainVec3 h{delta_t, 0, 0};
  bool sliding = false;
  const PlainVec3 f = MindlinDeresiewicz{0}(c, in.plain(), fn, PlainVec3{}, &h, sliding);
  EXPECT_FALSE(sliding);
  EXPECT_NEAR(-f.x / delta_t / expected, 1.0, 1e-7);
  EXPECT_EQ(f.y, 0.0);
  // docs/physics.md §2.4 quotes 2.027e2 N/m at delta_n = 1 um (4 digits: tolerance 1e-3).
  EXPECT_NEAR(expected / 2.027e2, 1.0, 1e-3);
  // The linear spring (LIGGGHTS) has the same stiffness 8 G* sqrt(R* delta_n) at every displacement.
  PlainVec3 h2{delta_t, 0, 0};
  const PlainVec3 f2 = MindlinLinearSpring{0}(c, in.plain(), fn, PlainVec3{}, &h2, sliding);
  EXPECT_NEAR(-f2.x / delta_t / expected, 1.0, 1e-12);
}

// V6: monotonic loading at fixed delta_n through the composed law, which integrates delta_t = int u_t dt
// itself: F_t = mu F_n [1 - (1 - delta_t/delta_t,max)^{3/2}] below delta_t,max, then flat at mu F_n.
// docs/physics.md asks for 0.5%; the history is an exact sum of equal increments, so the curve is matched to
// 1e-9 relative (round-off of 2000 additions), far tighter than needed.
TEST(TangentialLaw, MindlinDeresiewiczLoadingCurve) {
  const PairCoefficients c = particle_pair();
  const double delta_n = 1e-6;
  const double mu = c.sliding_friction;
  const ElasticMindlin law{{0, 1.5}, {0}, {}};
  const double k = hertz_constant(c, kRadius / 2);
  const double fn = k * std::pow(delta_n, 1.5);
  const double delta_t_max = mu * c.effective_modulus_Pa / (4 * c.effective_shear_modulus_Pa) * delta_n;
  const int steps = 2000;
  const double dt = 1e-6;
  const double speed = 1.5 * delta_t_max / (steps * dt);  // reaches 1.5 delta_t,max at the end
  ContactHistory h;
  int sliding_steps = 0;
  for (int s = 1; s <= steps; ++s) {
    const ContactOutput out = law(c, pair_input(delta_n, Vec3(speed, 0, 0), dt), h);
    const double displacement = s * speed * dt;
    const double x = std::min(displacement / delta_t_max, 1.0);
    const double expected = mu * fn * (1 - std::pow(1 - x, 1.5));
    ASSERT_NEAR(-out.tangential_force.x(), expected, 1e-9 * mu * fn) << "step " << s;
    EXPECT_NEAR(out.tangential_force.y(), 0.0, 1e-20);
    // Sliding is declared once delta_t reaches delta_t,max; allow the one step where round-off decides.
    if (displacement > delta_t_max * (1 + 1e-9)) {
      EXPECT_TRUE(out.sliding) << "step " << s;
      // The history is capped at delta_t,max while sliding.
      EXPECT_NEAR(h.slot[0].norm(), delta_t_max, 1e-12 * delta_t_max);
      ++sliding_steps;
    } else if (displacement < delta_t_max * (1 - 1e-9)) {
      EXPECT_FALSE(out.sliding) << "step " << s;
    }
  }
  EXPECT_GT(sliding_steps, 600);
}

// Unloading (docs/physics.md §2.4): the simplified Mindlin-Deresiewicz law is elastic below its cap, so a
// reversal retraces the loading curve, F_t = -mu F_n [1 - (1 - |delta_t|/delta_t,max)^{3/2}] delta_t_hat, from
// wherever the history stands; there is no Mindlin-Deresiewicz (Masing) unloading branch. Loaded past the cap
// (1.5 delta_t,max: it slides, the history held at delta_t,max), then the slip reversed for 3 delta_t,max at
// the same speed: the force after a reversal by D is mu F_n [1 - (D/delta_t,max)^{3/2}] (sign of the
// history), 0 at D = delta_t,max, the opposite Coulomb force from D = 2 delta_t,max on, sliding again. After
// D = 0.1 delta_t,max it is still 0.968 mu F_n, where Masing's branch, 2 mu F_n [1 - (1 - D/(2 delta_t,max))^{3/2}]
// below the top, gives 0.852 mu F_n: the simplified law is far softer just after a slide (its tangent stiffness
// there is 0, Masing's Mindlin's 8 G* sqrt(R* delta_n)), and its friction changes sign after delta_t,max
// (Masing's after 0.74 delta_t,max). Then a cycle below the cap, 0 -> 0.6 -> -0.6 -> 0 delta_t,max: the force
// at each displacement is the same on the way out and back, to round-off (1e-9 of mu F_n, as V6): no loop,
// no dissipation below the cap. Round-off tolerance as V6 (the history is a sum of equal increments).
TEST(TangentialLaw, MindlinDeresiewiczUnloadsAlongItsLoadingCurve) {
  const PairCoefficients c = particle_pair();
  const double delta_n = 1e-6, mu = c.sliding_friction, dt = 1e-6;
  const ElasticMindlin law{{0, 1.5}, {0}, {}};
  const double fn = hertz_constant(c, kRadius / 2) * std::pow(delta_n, 1.5);
  const double delta_t_max = mu * c.effective_modulus_Pa / (4 * c.effective_shear_modulus_Pa) * delta_n;
  const int per_max = 400;  // steps per delta_t,max
  const double speed = delta_t_max / (per_max * dt);
  // The force on i of the law's curve at a signed displacement along x (friction opposes the history).
  auto curve = [&](double displacement) {
    const double x = std::min(std::abs(displacement) / delta_t_max, 1.0);
    return -std::copysign(mu * fn * (1 - std::pow(1 - x, 1.5)), displacement);
  };
  ContactHistory h;
  ContactOutput out;
  for (int s = 0; s < 3 * per_max / 2; ++s) out = law(c, pair_input(delta_n, Vec3(speed, 0, 0), dt), h);
  ASSERT_TRUE(out.sliding);
  ASSERT_NEAR(h.slot[0].x(), delta_t_max, 1e-12 * delta_t_max);
  for (int s = 1; s <= 3 * per_max; ++s) {
    out = law(c, pair_input(delta_n, Vec3(-speed, 0, 0), dt), h);
    const double reversed = s * speed * dt;  // D
    ASSERT_NEAR(out.tangential_force.x(), curve(delta_t_max - reversed), 1e-9 * mu * fn) << "D = " << reversed;
    if (reversed > 1e-9 * delta_t_max && reversed < 2 * delta_t_max * (1 - 1e-9)) {
      EXPECT_FALSE(out.sliding) << s;
    }
    if (reversed > 2 * delta_t_max * (1 + 1e-9)) {
      EXPECT_TRUE(out.sliding) << s;
    }
    if (s == per_max / 10) {
      EXPECT_NEAR(out.tangential_force.x() / (mu * fn), -(1 - std::pow(0.1, 1.5)), 1e-9);
    }
  }
  EXPECT_NEAR(out.tangential_force.x(), mu * fn, 1e-9 * mu * fn);  // the opposite Coulomb force
  // A cycle below the cap from an empty spring: out and back at the same displacements.
  ContactHistory cycle;
  std::vector<double> out_forces, back_forces;
  const int quarter = 240;  // 0.6 delta_t,max
  for (int s = 0; s < 4 * quarter; ++s) {
    const double u = (s < quarter || s >= 3 * quarter) ? speed : -speed;
    const ContactOutput o = law(c, pair_input(delta_n, Vec3(u, 0, 0), dt), cycle);
    EXPECT_FALSE(o.sliding) << s;
    if (s < quarter) out_forces.push_back(o.tangential_force.x());
    if (s >= quarter && s < 2 * quarter) back_forces.push_back(o.tangential_force.x());
  }
  // Step s < quarter stands at (s + 1) units, step quarter + s at (quarter - 1 - s): the same point for
  // s' = quarter - 2 - s.
  for (int s = 0; s + 1 < quarter; ++s)
    EXPECT_NEAR(back_forces[s], out_forces[quarter - 2 - s], 1e-9 * mu * fn) << s;
  EXPECT_NEAR(cycle.slot[0].x(), 0.0, 1e-9 * delta_t_max);
}

// The tangential damping of both laws, one contact, against docs/physics.md's formulas computed here from E, nu
// and mu (not from the law's coefficients). Sticking contact, delta_n = 1 um, history |delta_t| = 0.4 delta_t,max
// along x, slip u_t in the tangent plane with a component across the history (so direction is tested too):
//   Mindlin-Deresiewicz (§2.4): delta_t,max = mu (2-nu)/(2(1-nu)) delta_n, F_cn = k_H delta^{3/2} (elastic),
//     F_t = -mu F_cn [1 - (1 - |d|/d_max)^{3/2}] d_hat - gamma_t [6 mu m* F_cn sqrt(1 - |d|/d_max)/d_max]^{1/2} u_t,
//     capped at mu F_cn along F_ct + F_dt when the damping pushes it past (flagged sliding, history kept);
//   linear spring (§2.8): k_t = 8 G* sqrt(R* delta_n), G* = E/(4(2-nu)(1+nu)), F_t = -k_t d - 2 gamma_t
//     sqrt(k_t m*) u_t, the Coulomb cap k_t |d| <= mu |F_n| on the spring with the total normal force.
// The normal force passed in has total = 1.3 x elastic, so that each law's choice of normal force shows.
// Tolerance 1e-12 relative (same closed forms in another order; the code's mu E*/(4 G*) equals the
// like-material delta_t,max to round-off). The damping term is over 30% of the force (asserted), so a wrong
// prefactor (4 for 6 under the root, or 1 for 2 in the spring's) fails by orders of magnitude more.
TEST(TangentialLaw, DampingForceFollowsTheSpec) {
  const PairCoefficients c = particle_pair();
  const double E = kGlassLike.youngs_modulus_Pa, nu = kGlassLike.poisson_ratio, mu = kGlassLike.sliding_friction;
  const double delta_n = 1e-6, r_eff = kRadius / 2, m_eff = sphere_mass() / 2, gamma_t = 0.3;
  const double e_star = E / (2 * (1 - nu * nu)), g_star = E / (4 * (2 - nu) * (1 + nu));
  const double f_cn = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(delta_n, 1.5);
  const NormalForce fn{f_cn, 1.3 * f_cn};
  const ContactInput in = pair_input(delta_n);
  const HertzViscoelastic hertz{0, 1.5};
  ASSERT_NEAR(fn.elastic_N, hertz(c, in.plain(), 0).elastic_N, 1e-12 * f_cn);
  const Vec3 d(0.4 * mu * (2 - nu) / (2 * (1 - nu)) * delta_n, 0, 0);
  auto expect_vec = [](const PlainVec3& got, const Vec3& want) {
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(got.eigen()[a], want[a], 1e-12 * want.norm()) << "component " << a;
  };

  {  // Mindlin-Deresiewicz, damped, below the cap
    const double d_max = mu * (2 - nu) / (2 * (1 - nu)) * delta_n, xi = 1 - d.norm() / d_max;
    const Vec3 u(-4e-4, -6e-4, 0);
    const Vec3 f_ct = -mu * f_cn * (1 - std::pow(xi, 1.5)) * d.normalized();
    const Vec3 f_dt = -gamma_t * std::sqrt(6 * mu * m_eff * f_cn * std::sqrt(xi) / d_max) * u;
    ASSERT_LT((f_ct + f_dt).norm(), mu * f_cn);
    ASSERT_GT(f_dt.norm(), 0.3 * (f_ct + f_dt).norm());
    PlainVec3 h(d);
    bool sliding = true;
    expect_vec(MindlinDeresiewicz{gamma_t}(c, in.plain(), fn, PlainVec3(u), &h, sliding), f_ct + f_dt);
    EXPECT_FALSE(sliding);
    // gamma_t = 0: no damping term, the elastic curve alone.
    h = PlainVec3(d);
    expect_vec(MindlinDeresiewicz{0}(c, in.plain(), fn, PlainVec3(u), &h, sliding), f_ct);
    // Ten times the slip: F_ct + F_dt exceeds mu F_cn and is scaled back to it along its own direction.
    const Vec3 fast = 10 * u;
    const Vec3 past = f_ct - gamma_t * std::sqrt(6 * mu * m_eff * f_cn * std::sqrt(xi) / d_max) * fast;
    ASSERT_GT(past.norm(), 1.5 * mu * f_cn);
    h = PlainVec3(d);
    sliding = false;
    expect_vec(MindlinDeresiewicz{gamma_t}(c, in.plain(), fn, PlainVec3(fast), &h, sliding),
               mu * f_cn * past.normalized());
    EXPECT_TRUE(sliding);
    EXPECT_EQ(h.eigen(), d);  // the history is not capped by the damping's cap
  }
  {  // linear spring, damped, spring below its cap
    const double k_t = 8 * g_star * std::sqrt(r_eff * delta_n);
    ASSERT_LT(k_t * d.norm(), mu * fn.total_N);
    const Vec3 u(4e-3, -3e-3, 0);
    const Vec3 expected = -k_t * d - 2 * gamma_t * std::sqrt(k_t * m_eff) * u;
    ASSERT_GT((expected + k_t * d).norm(), 0.3 * expected.norm());
    PlainVec3 h(d);
    bool sliding = true;
    expect_vec(MindlinLinearSpring{gamma_t}(c, in.plain(), fn, PlainVec3(u), &h, sliding), expected);
    EXPECT_FALSE(sliding);
    // Past the cap (here k_t |d| = 1.2 mu |F_n|, with the total normal force): the history is rescaled to
    // mu |F_n| / k_t and the force is -mu |F_n| d_hat, without damping.
    const Vec3 far = 1.2 * mu * fn.total_N / k_t * d.normalized();
    h = PlainVec3(far);
    expect_vec(MindlinLinearSpring{gamma_t}(c, in.plain(), fn, PlainVec3(u), &h, sliding),
               -mu * fn.total_N * d.normalized());
    EXPECT_TRUE(sliding);
    EXPECT_NEAR(h.eigen().norm(), mu * fn.total_N / k_t, 1e-12 * far.norm());
  }
}

// Friction opposes slip in any direction of the tangent plane (the sign convention of law/contact_law.hpp).
TEST(TangentialLaw, FrictionOpposesSlip) {
  const PairCoefficients c = particle_pair();
  for (const std::string model : {"mindlin_deresiewicz", "linear_spring"}) {
    const Vec3 slip(0.3, -0.4, 0);
    ContactHistory h;
    ContactOutput out;
    if (model == "mindlin_deresiewicz")
      out = ElasticMindlin{{0, 1.5}, {0}, {}}(c, pair_input(1e-6, slip), h);
    else
      out = ContactLaw<HertzViscoelastic, MindlinLinearSpring, NoRolling>{{0, 1.5}, {0}, {}}(c, pair_input(1e-6, slip), h);
    EXPECT_LT(out.tangential_force.dot(slip), 0.0);
    EXPECT_NEAR(out.tangential_force.cross(slip).norm(), 0.0, 1e-12 * out.tangential_force.norm() * slip.norm());
  }
}

// The history is rotated into the current tangent plane keeping its length; a frictionless law forgets it.
TEST(TangentialLaw, HistoryRotationAndFrictionless) {
  const PlainVec3 h = history_rotated_into_plane(PlainVec3(3e-7, 0, 4e-7), PlainVec3(0, 0, 1));
  EXPECT_NEAR(h.x, 5e-7, 1e-22);
  EXPECT_EQ(h.z, 0.0);

  PairCoefficients c = particle_pair();
  c.sliding_friction = 0;
  ContactHistory g;
  g.slot[0] = Vec3(1e-7, 0, 0);
  const ContactOutput out = ElasticMindlin{{0, 1.5}, {0}, {}}(c, pair_input(1e-6, Vec3(1, 0, 0)), g);
  EXPECT_EQ(out.tangential_force.norm(), 0.0);
  EXPECT_EQ(g.slot[0].norm(), 0.0);
}

// Rolling model A, docs/physics.md §2.5: each contact gives mu_r F_cn (the elastic normal force) as its
// share of the particle's bound, and no torque of its own. The contact is closing at 1 cm/s, so that the
// dashpot makes the total normal force differ from the elastic one (asserted): a bound taken from the total
// force is then 30% off (p A (d delta/dt) / delta = 1.5 * 2e-5 s * 0.01 m/s / 1e-6 m = 0.3).
TEST(RollingLaw, OwnOmegaGivesEachContactsResistance) {
  const PairCoefficients c = particle_pair();
  ContactInput in = pair_input(1e-6, Vec3(0, 0, 0.01));
  in.omega_i = Vec3(0, 10, 0);
  in.omega_j = Vec3(0, 0, -5);
  ContactHistory h;
  const ContactLaw<HertzViscoelastic, MindlinDeresiewicz, RollingOwnOmega> law{{2e-5, 1.5}, {0}, {}};
  const ContactOutput out = law(c, in, h);
  ASSERT_GT(out.normal.total_N, 1.2 * out.normal.elastic_N);
  const double elastic = hertz_constant(c, in.radius_eff_m) * std::pow(in.overlap_m, 1.5);
  EXPECT_NEAR(out.rolling_resistance_Nm, c.rolling_friction_m * elastic, 1e-14 * c.rolling_friction_m * elastic);
  EXPECT_EQ(out.rolling_torque_i.norm(), 0.0);
  EXPECT_EQ(out.rolling_torque_j.norm(), 0.0);
}

// The per-particle rule (the implicit step of model A) in its three regimes, against the closed forms:
//   free rotation far above the bound: magnitude C, opposing w + dt T / I (here T = 0: -C w_hat);
//   slow rotation under the bound: M = -(I w / dt + T), so that w + dt (T + M) / I = 0 exactly;
//   at rest with a static torque T below the bound: M = -T (held); above it: magnitude C against T.
TEST(RollingLaw, ParticleRuleStopsHoldsOrSlipsAtTheBound) {
  const double inertia = 4.1888e-12, dt = 1.69e-5, bound = 3e-10;
  const PlainVec3 none{};
  const PlainVec3 fast = rolling_torque_on_particle(bound, PlainVec3(0, 10, 0), none, inertia, dt);
  EXPECT_NEAR(fast.y, -bound, 1e-15 * bound);
  EXPECT_EQ(fast.x, 0.0);
  const PlainVec3 w(3e-4, -2e-4, 1e-4), t(1e-11, 2e-11, -3e-11);
  ASSERT_LT(norm(inertia / dt * w + t), bound);
  const PlainVec3 stop = rolling_torque_on_particle(bound, w, t, inertia, dt);
  const PlainVec3 w_next = w + (dt / inertia) * (t + stop);
  EXPECT_LT(norm(w_next), 1e-15 * norm(w));
  const PlainVec3 held = rolling_torque_on_particle(bound, none, t, inertia, dt);
  EXPECT_EQ(norm(held + t), 0.0);
  const PlainVec3 big(0, 0, 1e-9);
  const PlainVec3 slips = rolling_torque_on_particle(bound, none, big, inertia, dt);
  EXPECT_NEAR(slips.z, -bound, 1e-15 * bound);
  EXPECT_EQ(norm(rolling_torque_on_particle(0.0, w, t, inertia, dt)), 0.0);
}

// Relative model (LIGGGHTS cdt, docs/physics.md §2.8): equal and opposite torques, magnitude
// mu_r F_cn |w_r,t| / |w_r| (normalised by the full relative w, then the torsion part removed), no limiter.
TEST(RollingLaw, RelativeOmegaIsEqualAndOppositeAndIgnoresTorsion) {
  const PairCoefficients c = particle_pair();
  ContactInput in = pair_input(1e-6);
  in.omega_i = Vec3(0, 10, 15);  // the z part (about the normal) is torsion
  in.omega_j = Vec3(0, -10, 0);
  const NormalForce fn = HertzViscoelastic{2e-5, 1.5}(c, in.plain(), 0.01);
  ASSERT_NE(fn.elastic_N, fn.total_N);
  PlainVec3 ti, tj;
  RollingRelativeOmega{}(c, in.plain(), fn, ti, tj);
  EXPECT_EQ(norm(ti + tj), 0.0);
  EXPECT_EQ(ti.z, 0.0);
  const double expected = c.rolling_friction_m * fn.elastic_N * 20.0 / std::sqrt(20.0 * 20.0 + 15.0 * 15.0);
  EXPECT_NEAR(ti.y, -expected, 1e-15 * expected);
  // Nearly at rest: no cap (LIGGGHTS has none).
  in.omega_i = Vec3(0, 1e-12, 0);
  in.omega_j = Vec3::Zero();
  RollingRelativeOmega{}(c, in.plain(), fn, ti, tj);
  EXPECT_NEAR(ti.y, -c.rolling_friction_m * fn.elastic_N, 1e-15 * c.rolling_friction_m * fn.elastic_N);
  in.omega_i = Vec3::Zero();
  RollingRelativeOmega{}(c, in.plain(), fn, ti, tj);
  EXPECT_EQ(norm(ti), 0.0);
}

// Derived scales: the Beta-function collision time against the closed form of docs/physics.md §3,
// t_c = C (m*/k_H)^{2/5} v^{-1/5}. The exact constant is C = 2 (2/5) B(2/5, 1/2) (5/4)^{2/5} = 3.218065
// (Gamma functions evaluated here with std::tgamma, independently of GSL's Beta): round-off, 1e-12.
// docs/physics.md quotes C to 5 digits, 3.2181, and the second form 2.868 (m*^2/(R* E*^2 v))^{1/5} to 4: each is
// held to half a unit of its last digit, 0.5e-4/3.218 = 1.6e-5 (2e-5) and 0.5e-3/2.868 = 1.7e-4 (2e-4).
// The old quoted 3.2145 was 1.1e-3 low and fails the first by a factor 55. (hertz_collision_time is GSL's
// closed form, not an integration: these tolerances are the quoted digits'. The collision tests check t_c
// against a direct ODE integration, which is the non-circular check.) The maximum overlap is
// (5 m* v^2 / (4 k_H))^{2/5} = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5} (round-off).
TEST(Scales, HertzCollisionTimeClosedForm) {
  const PairCoefficients c = particle_pair();
  const double k = hertz_constant(c, kRadius / 2), m = sphere_mass() / 2;
  for (double v : {0.05, 0.1, 1.0, 3.0}) {
    const double exact = 2 * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * std::pow(1.25, 0.4);
    EXPECT_NEAR(hertz_collision_time(m, k, v) / (exact * std::pow(m / k, 0.4) * std::pow(v, -0.2)), 1.0, 1e-12);
    EXPECT_NEAR(hertz_collision_time(m, k, v) / (3.2181 * std::pow(m / k, 0.4) * std::pow(v, -0.2)), 1.0, 2e-5);
    const double e_star = c.effective_modulus_Pa, r_star = kRadius / 2;
    EXPECT_NEAR(hertz_collision_time(m, k, v) / (2.868 * std::pow(m * m / (r_star * e_star * e_star * v), 0.2)), 1.0,
                2e-4);
    EXPECT_NEAR(hertz_max_overlap(m, k, v) /
                    std::pow(15 * m * v * v / (16 * c.effective_modulus_Pa * std::sqrt(kRadius / 2)), 0.4),
                1.0, 1e-12);
  }
}

// The energy check's bound (System::check_energy_growth, step/system.cpp): the energy a tangential spring
// holds when loaded to its Coulomb limit at a fixed overlap, against the normal spring's (2/5) k_H delta^{5/2}.
// A slip u along x loads it from zero; the work done on it, the integral of -F_t . u dt (trapezoids), is
// summed up to the last step before it slides. Closed forms: Mindlin-Deresiewicz (3/8) mu^2 E*/G*, the linear
// spring (5/24) mu^2 E*/G*. Tolerance 1e-3: the last (left-out) step holds at most mu F_n u dt, 1e-4 of the
// total at ~2.4e4-3.6e4 steps to the limit; the trapezoids' own error is smaller.
template <class Tangential>
double stored_energy_at_the_limit(const PairCoefficients& c, double overlap) {
  const ContactLaw<HertzViscoelastic, Tangential, NoRolling> law{HertzViscoelastic{0, 1.5}, Tangential{0},
                                                                 NoRolling{}};
  const double u = 1e-3, dt = 1e-8;  // m/s, s: 1e-11 m a step
  ContactHistory h;
  double work = 0, previous_force = 0;
  for (int step = 0; step < 1000000; ++step) {
    const ContactOutput out = law(c, pair_input(overlap, Vec3(u, 0, 0), dt), h);
    if (out.sliding) return work;
    const double force = -out.tangential_force.x();
    work += 0.5 * (previous_force + force) * u * dt;
    previous_force = force;
  }
  return std::numeric_limits<double>::quiet_NaN();  // never slid
}

TEST(EnergyCheck, StoredTangentialEnergyAtTheCoulombLimitIsTheBoundTheCheckUses) {
  const PairCoefficients c = particle_pair();
  const double overlap = 1e-6;  // m
  const double normal_energy = 0.4 * hertz_constant(c, kRadius / 2) * std::pow(overlap, 2.5);
  const double mu = c.sliding_friction, moduli = c.effective_modulus_Pa / c.effective_shear_modulus_Pa;
  EXPECT_NEAR(stored_energy_at_the_limit<MindlinDeresiewicz>(c, overlap) / normal_energy / (0.375 * mu * mu * moduli),
              1.0, 1e-3);
  EXPECT_NEAR(stored_energy_at_the_limit<MindlinLinearSpring>(c, overlap) / normal_energy /
                  (5.0 / 24.0 * mu * mu * moduli),
              1.0, 1e-3);
  // The numbers the check's comment gives: E*/G* = 2 (2 - nu)/(1 - nu) = 4.82 at nu = 0.29, so at most
  // 1.81 mu^2 of the elastic energy, below it for the study's largest friction, 0.5 (study/config.yaml).
  const double nu = kGlassLike.poisson_ratio;
  EXPECT_NEAR(moduli, 2 * (2 - nu) / (1 - nu), 1e-12 * moduli);
  EXPECT_NEAR(0.375 * moduli, 1.81, 0.005);
  EXPECT_LT(0.375 * 0.5 * 0.5 * moduli, 1.0);
  // The ratio the check scales its allowance by (law/material.hpp) is the Mindlin-Deresiewicz one integrated
  // here, the larger of the two laws', at every friction (it scales as mu^2: checked at 0.5, 1 and 3).
  for (const double friction : {0.5, 1.0, 3.0}) {
    Material m = kGlassLike;
    m.sliding_friction = friction;
    const PairCoefficients cm = mix(m, m, m);
    const double integrated = stored_energy_at_the_limit<MindlinDeresiewicz>(cm, overlap) / normal_energy;
    EXPECT_NEAR(stored_tangential_energy_ratio(cm) / integrated, 1.0, 1e-3) << "mu = " << friction;
    EXPECT_GT(stored_tangential_energy_ratio(cm),
              stored_energy_at_the_limit<MindlinLinearSpring>(cm, overlap) / normal_energy) << "mu = " << friction;
  }
}

// The check's allowance: the elastic energy counts once up to mu = 0.74 (the study's frictions, where the
// stored tangential energy is below it) and (3/8) mu^2 E*/G* times beyond, taken from the larger of the
// particle-particle and particle-wall contacts. Without the factor, a mu = 3 packing whose tangential springs
// release their energy could be stopped as an instability (the check allowed only the elastic energy once).
TEST(EnergyCheck, TheAllowanceForStoredTangentialEnergyGrowsWithTheFriction) {
  const double nu = kGlassLike.poisson_ratio, moduli = 2 * (2 - nu) / (1 - nu);  // E*/G* of like materials
  for (const auto& [particle_mu, wall_mu] : std::vector<std::pair<double, double>>{{0.5, 0.3}, {3.0, 0.3}, {0.5, 2.0}}) {
    SystemSettings s = free_space_settings();
    s.particle_material.sliding_friction = particle_mu;
    s.wall_material.sliding_friction = wall_mu;
    const System sys(s);
    const double mu = std::max(particle_mu, wall_mu);
    EXPECT_NEAR(sys.energy_check_elastic_factor(), std::max(1.0, 0.375 * mu * mu * moduli), 1e-9 * mu * mu)
        << "particle mu " << particle_mu << ", wall mu " << wall_mu;
  }
}

}  // namespace
}  // namespace dem
