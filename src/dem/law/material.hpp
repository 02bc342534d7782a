// Materials and the mixing rules that turn two materials into the constants of one contact.
// Sources: docs/physics.md §2.1 (effective modulus), §2.4 (Mindlin shear modulus), §2.8 (LIGGGHTS G*).
#pragma once

#include <cmath>
#include <limits>

namespace dem {

struct Material {
  double youngs_modulus_Pa = 1e7;
  double poisson_ratio = 0.29;
  double sliding_friction = 0.3;    // Coulomb coefficient mu_s (dimensionless)
  double rolling_friction_m = 3e-6; // rolling-resistance length mu_r (m), docs/physics.md §2.5
};

// Constants of one kind of contact (particle-particle or particle-wall), computed once when the scene is read.
struct PairCoefficients {
  double effective_modulus_Pa = 0;        // E*: 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
  double effective_shear_modulus_Pa = 0;  // G*: 1/G* = 2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j
  double sliding_friction = 0;            // mu
  double rolling_friction_m = 0;          // mu_r (length)
  // Derived by mix(), not a free parameter: mu E* / (4 G*), the Mindlin-Deresiewicz sliding displacement per
  // unit normal overlap (law/contact_law.hpp). Kept here so that the pair loop does not divide per contact
  // (a division is slow next to the law's multiplications; its measured share: bench/BENCHMARKS.md).
  double sliding_displacement_per_overlap = 0;
};

// Mixing rule. The moduli mix as in Hertz/Mindlin theory; the friction coefficients are a property of the
// *pair*: particle-particle contacts use the particle material's, particle-wall contacts the wall's
// (a wall material states its friction against the particles).
inline PairCoefficients mix(const Material& a, const Material& b, const Material& friction_from) {
  PairCoefficients c;
  c.effective_modulus_Pa = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                                  (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
  c.effective_shear_modulus_Pa =
      1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus_Pa +
             2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus_Pa);
  c.sliding_friction = friction_from.sliding_friction;
  c.rolling_friction_m = friction_from.rolling_friction_m;
  c.sliding_displacement_per_overlap = c.sliding_friction * c.effective_modulus_Pa / (4.0 * c.effective_shear_modulus_Pa);
  return c;
}

// The most energy a tangential spring of this kind of contact holds at its Coulomb limit, in units of the normal
// spring's elastic energy (2/5) F_n delta_n at the same overlap: (3/8) mu^2 E*/G* for Mindlin-Deresiewicz, the
// larger of the two tangential laws (the linear spring's is (5/24) mu^2 E*/G*; derivation at
// System::check_energy_growth, step/system.cpp). (3/8) mu^2 E*/G* = (3/2) mu (mu E*/(4 G*)).
inline double stored_tangential_energy_ratio(const PairCoefficients& c) {
  return 1.5 * c.sliding_friction * c.sliding_displacement_per_overlap;
}

// Reduced value a*b/(a+b) with b = infinity meaning "the wall side": returns a.
inline double reduced(double a, double b) { return std::isinf(b) ? a : a * b / (a + b); }

}  // namespace dem
