// Derived time and length scales of a scene (docs/physics.md §3), computed, never guessed.
#pragma once

#include <string>

namespace dem {

struct Scene;
struct Material;
struct PairCoefficients;
struct ContactModelSettings;

// Rayleigh time of a sphere, T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) with G = E / (2 (1 + nu))
// (docs/physics.md §3). The one place it is computed: derived_scales, the blow-up messages (step/system.cpp) and,
// through `dem check --json`, the pipeline use it.
double rayleigh_time(double radius_m, double density_kg_m3, const Material& material);

struct ContactScales {
  double radius_eff_m = 0;
  double mass_eff_kg = 0;
  double hertz_constant = 0;       // k_H = (4/3) E* sqrt(R*)  (N m^-3/2)
  double collision_time_s = 0;     // elastic Hertz contact duration at the impact speed
  double max_overlap_m = 0;        // elastic maximum overlap at the impact speed
  // The smaller of the two spring modes' bounds at delta_max, 2 / (omega (sqrt(1 + zeta^2) + zeta)), the
  // stability bound of velocity Verlet with the damping on the half-step velocity (docs/physics.md §3;
  // 2/omega undamped): the normal mode omega^2 = k_n / m* with k_n = (3/2) k_H sqrt(delta_max), and, where there
  // is friction, the sticking tangential mode omega_t^2 = kStickingSlipMassFactor k_t / m* (the slip also turns
  // the spheres: see contact_mode_bound) with k_t the tangential law's mode_stiffness (Mindlin's
  // 8 G* sqrt(R* delta_max) for both built-in laws); zeta the mode's damping ratio (below).
  double critical_dt_s = 0;
  // The tangential mode sets critical_dt_s: with friction for every nu of the built-in laws undamped (3.5 k_t/k_n
  // = 7(1 - nu)/(2 - nu) > 1 for nu < 5/6), unless the normal damping is large (zeta_n > 0.56 at nu = 0.29).
  bool tangential_mode_limits = false;
  // Damping ratios of the modes at delta_max, c / (2 sqrt(k m)) with the mode's mass m: normal (m = m*)
  // viscoelastic p A omega_n / 3, restitution sqrt(5/6) |beta(e)| (at any overlap); tangential (m = m*/3.5)
  // sqrt(3.5) times the law's mode_damping_ratio (contact.tangential.damping_ratio gamma_t for both built-in laws).
  double normal_damping_ratio = 0;
  double tangential_damping_ratio = 0;
};

// While a contact sticks, its slip s (the contact point's relative displacement) obeys
// d2s/dt2 = F_t (1/m_i + R_i^2/I_i + 1/m_j + R_j^2/I_j): the tangential force moves the centres and, through its
// torque R n x F_t, turns the spheres, whose w x R n adds to the slip. For solid spheres (I = (2/5) m R^2,
// R^2/I = 5/(2m), particles.hpp) that is 3.5 (1/m_i + 1/m_j) = 3.5/m* for any two radii, and 3.5/m for a sphere on
// a wall (which adds nothing): the sticking mode's mass is m*/3.5 (docs/physics.md §3). It is the largest factor
// any of the engine's options gives: contact.tangential.lever_arm = radius_minus_half_overlap lowers R_i^2 to
// (R_i - delta/2)^2, a rolling resistance that holds a sphere's rotation takes its R^2/I out, and the inertia
// is (2/5) m R^2 always (no option sets another or freezes the rotation): the bound stays on the safe side.
inline constexpr double kStickingSlipMassFactor = 3.5;

// The same bound for one contact at any overlap (contact_scales takes it at delta_max): the step limit of
// its normal and sticking tangential modes with their damping, and the modes' omega. The blow-up messages
// (step/system.cpp) use it to tell an unresolved contact from a resolved one with a large overlap.
struct ContactModeBound {
  double critical_dt_s = 0;
  bool tangential_mode_limits = false;
  double normal_damping_ratio = 0;
  // The sticking tangential mode's, on the mass m*/3.5: sqrt(3.5) times the law's mode_damping_ratio (the law's
  // damping force 2 zeta sqrt(k_t m*) u_t over 2 sqrt(k_t m*/3.5)).
  double tangential_damping_ratio = 0;
  double normal_omega_rad_s = 0;
  double tangential_omega_rad_s = 0;    // sqrt(3.5 k_t / m*), the rotation counted (0 without friction)
  double tangential_stiffness_N_m = 0;  // k_t, the tangential law's mode_stiffness (0 without friction: no mode)
};
ContactModeBound contact_mode_bound(const PairCoefficients& c, double radius_eff_m, double mass_eff_kg,
                                    double overlap_m, const ContactModelSettings& law);

struct DerivedScales {
  double rayleigh_time_s = 0;  // T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
  double dt_over_rayleigh = 0;
  double impact_speed_m_s = 0;
  ContactScales particle_particle;
  ContactScales particle_wall;
  double static_floor_overlap_m = 0;  // (m g / k_H,wall)^{2/3}: one sphere resting on the floor
  double critical_dt_s = 0;           // the smaller of the two contacts'
};

// Scales for two spheres of the scene's nominal diameter and for a sphere against the wall.
DerivedScales derived_scales(const Scene& scene);

// Hertz (elastic) contact duration t_c = 2 I (delta_max / v), with
// delta_max = (5 m* v^2 / (4 k_H))^{2/5} and I = int_0^1 (1 - x^{5/2})^{-1/2} dx = (2/5) B(2/5, 1/2)
// (Johnson 1985, Contact Mechanics §11.4; docs/physics.md §3).
double hertz_collision_time(double mass_eff_kg, double hertz_constant, double speed_m_s);
double hertz_max_overlap(double mass_eff_kg, double hertz_constant, double speed_m_s);

// Human-readable report for `dem check`.
std::string describe_scales(const Scene& scene, const DerivedScales& s);
// The same scales as one JSON object (SI units, keys named as the struct fields), for `dem check --json`.
// With a force model's name and kernel (dem check --json), those too: "contact_law" (the name dem check
// prints, e.g. "viscoelastic+mindlin_deresiewicz+rolling_own_omega | cylinder+floor") and "force_kernel"
// ("compiled" or "generic", step/forces.cpp).
std::string scales_json(const Scene& scene, const DerivedScales& s, const std::string& contact_law = "",
                        const std::string& force_kernel = "");

}  // namespace dem
