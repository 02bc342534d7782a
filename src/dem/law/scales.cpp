#include "law/scales.hpp"

#include <cmath>
#include <sstream>

#include <gsl/gsl_sf_gamma.h>

#include "law/contact_law.hpp"
#include "law/registry.hpp"
#include "scene/scene.hpp"

namespace dem {

double rayleigh_time(double radius_m, double density_kg_m3, const Material& material) {
  const double shear_modulus = material.youngs_modulus_Pa / (2 * (1 + material.poisson_ratio));
  return M_PI * radius_m * std::sqrt(density_kg_m3 / shear_modulus) / (0.1631 * material.poisson_ratio + 0.8766);
}

double hertz_max_overlap(double m, double k, double v) { return std::pow(5.0 * m * v * v / (4.0 * k), 0.4); }

double hertz_collision_time(double m, double k, double v) {
  const double integral = 0.4 * gsl_sf_beta(0.4, 0.5);
  return 2.0 * integral * hertz_max_overlap(m, k, v) / v;
}

namespace {
// Velocity Verlet on a spring k, mass m and dashpot c, the force taking the half-step velocity (as every law
// here does): x_{n+1} = x_n + dt v_{n+1/2}, v_{n+3/2} = v_{n+1/2} - dt (omega^2 x_{n+1} + 2 zeta omega
// v_{n+1/2}). Its amplification matrix has trace 2 - w^2 - 2 zeta w and determinant 1 - 2 zeta w (w = omega dt),
// both roots inside the unit circle for w^2 + 4 zeta w < 4: dt < 2 (sqrt(1 + zeta^2) - zeta) / omega, written
// without the cancellation. zeta = 0 gives 2/omega exactly.
double damped_limit(double omega, double zeta) { return 2.0 / (omega * (std::sqrt(1.0 + zeta * zeta) + zeta)); }
}  // namespace

ContactModeBound contact_mode_bound(const PairCoefficients& c, double reff, double meff, double overlap_m,
                                    const ContactModelSettings& law) {
  ContactModeBound s;
  // The contact's two spring modes at the overlap delta (docs/physics.md §3): the normal one,
  // dF_n/d delta = (3/2) k_H sqrt(delta) = 2 E* sqrt(R* delta) on m*, and, where there is friction, the sticking
  // tangential one, of the stiffness and damping the scene's tangential law states (its mode_stiffness and
  // mode_damping_ratio, law/contact_law.hpp: for both built-in laws Mindlin's k_t = 8 G* sqrt(R* delta), their
  // initial slope, and the dashpot 2 gamma_t sqrt(k_t m*); a law of another stiffness, tests/two_spring_law.hpp:
  // two springs in parallel, 2 k_t, gets its own bound) on the mass m*/3.5 (kStickingSlipMassFactor, scales.hpp:
  // the slip turns the spheres too): omega_t = sqrt(3.5 k_t/m*) and zeta_t = sqrt(3.5) gamma_t (the same
  // damping force on a mass 3.5 times smaller). For the built-in laws omega_t^2/omega_n^2 = 3.5 (4 G*/E*) =
  // 7(1 - nu)/(2 - nu) for like materials, above 1 for every nu < 5/6 (2.91 at the paper's nu = 0.29, 2/omega_t
  // = 0.587 of 2/omega_n; 4.59 at nu = -0.9): with friction and undamped the tangential mode limits. Each mode's
  // bound counts its damping (damped_limit): the normal one's damping ratio is the scene's normal law's (its
  // damping_ratio, law/contact_law.hpp): the viscoelastic law's p A omega_n / 3 (0.197 for the paper's material at
  // 1 m/s: 0.82 of 2/omega, still above the tangential 0.587), the restitution law's sqrt(5/6) |beta|.
  const double normal_stiffness = 1.5 * hertz_constant(c, reff) * std::sqrt(overlap_m);
  const double normal_omega = std::sqrt(normal_stiffness / meff);
  s.normal_omega_rad_s = normal_omega;
  s.normal_damping_ratio = normal_law(law.normal).make(law)->damping_ratio(normal_omega);
  s.critical_dt_s = damped_limit(normal_omega, s.normal_damping_ratio);
  if (c.sliding_friction > 0) {
    const auto tangential = tangential_law(law.tangential).make(law);
    const double tangential_stiffness = tangential->mode_stiffness(c, reff, overlap_m);
    s.tangential_stiffness_N_m = tangential_stiffness;
    s.tangential_omega_rad_s = std::sqrt(kStickingSlipMassFactor * tangential_stiffness / meff);
    s.tangential_damping_ratio = std::sqrt(kStickingSlipMassFactor) * tangential->mode_damping_ratio();
    const double tangential_dt = damped_limit(s.tangential_omega_rad_s, s.tangential_damping_ratio);
    s.tangential_mode_limits = tangential_dt < s.critical_dt_s;
    if (s.tangential_mode_limits) s.critical_dt_s = tangential_dt;
  }
  return s;
}

namespace {
ContactScales contact_scales(const PairCoefficients& c, double reff, double meff, double v,
                             const ContactModelSettings& law) {
  ContactScales s;
  s.radius_eff_m = reff;
  s.mass_eff_kg = meff;
  s.hertz_constant = hertz_constant(c, reff);
  s.collision_time_s = hertz_collision_time(meff, s.hertz_constant, v);
  s.max_overlap_m = hertz_max_overlap(meff, s.hertz_constant, v);
  const ContactModeBound b = contact_mode_bound(c, reff, meff, s.max_overlap_m, law);
  s.critical_dt_s = b.critical_dt_s;
  s.tangential_mode_limits = b.tangential_mode_limits;
  s.normal_damping_ratio = b.normal_damping_ratio;
  s.tangential_damping_ratio = b.tangential_damping_ratio;
  return s;
}
}  // namespace

DerivedScales derived_scales(const Scene& scene) {
  DerivedScales d;
  const Material& mat = scene.system.particle_material;
  double radius = 0.5 * scene.particle_diameter_m * (1 - scene.diameter_spread);
  for (const auto& q : scene.particles) radius = std::min(radius, q.radius_m);
  d.rayleigh_time_s = rayleigh_time(radius, scene.particle_density_kg_m3, mat);
  d.dt_over_rayleigh = scene.system.dt_s / d.rayleigh_time_s;
  d.impact_speed_m_s = scene.impact_speed_m_s;
  const double mass = scene.particle_density_kg_m3 * 4.0 / 3.0 * M_PI * radius * radius * radius;
  const PairCoefficients pp = mix(mat, mat, mat);
  const PairCoefficients pw = mix(mat, scene.system.wall_material, scene.system.wall_material);
  d.particle_particle = contact_scales(pp, radius / 2, mass / 2, scene.impact_speed_m_s, scene.system.contact);
  d.particle_wall = contact_scales(pw, radius, mass, scene.impact_speed_m_s, scene.system.contact);
  d.critical_dt_s = std::min(d.particle_particle.critical_dt_s, d.particle_wall.critical_dt_s);
  d.static_floor_overlap_m =
      std::pow(mass * scene.system.gravity_m_s2.norm() / d.particle_wall.hertz_constant, 2.0 / 3.0);
  return d;
}

std::string describe_scales(const Scene& scene, const DerivedScales& s) {
  std::ostringstream o;
  o.precision(4);
  o << "time step dt                 " << scene.system.dt_s << " s\n"
    << "Rayleigh time T_R            " << s.rayleigh_time_s << " s   (dt/T_R = " << s.dt_over_rayleigh << ")\n"
    << "stability limit of dt        " << s.critical_dt_s << " s   (at impact speed " << s.impact_speed_m_s << " m/s"
    << "; damping ratio of the normal mode " << s.particle_particle.normal_damping_ratio
    << (s.particle_particle.tangential_mode_limits || s.particle_wall.tangential_mode_limits
            ? "; the sticking tangential mode, spring and rotation, limits it"
            : "")
    << ")\n";
  auto line = [&](const char* name, const ContactScales& c) {
    o << name << ": R* = " << c.radius_eff_m << " m, m* = " << c.mass_eff_kg << " kg, k_H = " << c.hertz_constant
      << " N/m^1.5\n"
      << "    Hertz collision time " << c.collision_time_s << " s (" << c.collision_time_s / scene.system.dt_s
      << " steps), max overlap " << c.max_overlap_m << " m (" << c.max_overlap_m / scene.particle_diameter_m
      << " d)\n";
  };
  line("particle-particle", s.particle_particle);
  line("particle-wall    ", s.particle_wall);
  o << "static overlap on the floor  " << s.static_floor_overlap_m << " m\n";
  return o.str();
}

std::string scales_json(const Scene& scene, const DerivedScales& s, const std::string& contact_law,
                        const std::string& force_kernel) {
  std::ostringstream o;
  o.precision(17);  // every double round-trips
  auto contact = [&](const ContactScales& c) {
    o << "{\"radius_eff_m\": " << c.radius_eff_m << ", \"mass_eff_kg\": " << c.mass_eff_kg
      << ", \"hertz_constant\": " << c.hertz_constant << ", \"collision_time_s\": " << c.collision_time_s
      << ", \"max_overlap_m\": " << c.max_overlap_m << ", \"critical_dt_s\": " << c.critical_dt_s << "}";
  };
  o << "{";
  // (Law names are registry names: lower case letters, digits and underscores, nothing to escape.)
  if (!contact_law.empty()) o << "\"contact_law\": \"" << contact_law << "\", ";
  if (!force_kernel.empty()) o << "\"force_kernel\": \"" << force_kernel << "\", ";
  o << "\"dt_s\": " << scene.system.dt_s << ", \"rayleigh_time_s\": " << s.rayleigh_time_s
    << ", \"dt_over_rayleigh\": " << s.dt_over_rayleigh << ", \"impact_speed_m_s\": " << s.impact_speed_m_s
    << ", \"critical_dt_s\": " << s.critical_dt_s << ", \"static_floor_overlap_m\": " << s.static_floor_overlap_m
    << ", \"particle_particle\": ";
  contact(s.particle_particle);
  o << ", \"particle_wall\": ";
  contact(s.particle_wall);
  o << "}";
  return o.str();
}

}  // namespace dem
