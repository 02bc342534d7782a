// The stress models the fitter fits, written once as templates so that Ceres can differentiate them
// (T = ceres::Jet) and the rest of the code can evaluate them (T = double).
//
// Notation (docs/physics.md §5): z is the depth below the free surface [m], gamma = rho_b g is the weight
// density of the bulk [Pa/m], lambda = D / (4 mu_w k) is the Janssen length [m], l is the depth of the
// hydrostatic top region [m].
//
// Every model is homogeneous in (length, stress): scaling z, lambda, l by Z and sigma by S (so gamma by S/Z)
// leaves its form unchanged. The fitter relies on this to solve in scaled units.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace janssen::fit {

enum class StressModel {
  Janssen,               // docs/physics.md §5.1, Janssen (1895)
  ModifiedHydrostatic,   // docs/physics.md §5.2 first reading (Vanel et al. 2000): keeps the Janssen asymptote
  ModifiedSlope,         // docs/physics.md §5.2 alternative reading: continuous slope, asymptote shifted by gamma l
};

inline const std::vector<StressModel>& all_stress_models() {
  static const std::vector<StressModel> models{StressModel::Janssen, StressModel::ModifiedHydrostatic,
                                               StressModel::ModifiedSlope};
  return models;
}

// Key used in JSON output and on the command line.
inline std::string model_key(StressModel m) {
  switch (m) {
    case StressModel::Janssen: return "janssen";
    case StressModel::ModifiedHydrostatic: return "modified_hydrostatic";
    case StressModel::ModifiedSlope: return "modified_slope";
  }
  return "unknown";
}

inline bool has_hydrostatic_depth(StressModel m) { return m != StressModel::Janssen; }

// Janssen (1895), docs/physics.md §5.1: sigma(z) = gamma lambda (1 - exp(-z / lambda)).
template <class T>
T janssen_stress(double depth, const T& gamma, const T& lambda) {
  using std::exp;
  return gamma * lambda * (1.0 - exp(-depth / lambda));
}

// Modified Janssen, docs/physics.md §5.2 first form (Vanel et al. 2000; Landry et al. 2003):
// sigma = gamma z for z <= l, sigma = gamma [lambda + (l - lambda) exp(-(z - l) / lambda)] for z >= l.
template <class T>
T modified_hydrostatic_stress(double depth, const T& gamma, const T& hydrostatic_depth, const T& lambda) {
  using std::exp;
  if (depth <= hydrostatic_depth) return gamma * depth;
  return gamma * (lambda + (hydrostatic_depth - lambda) * exp(-(depth - hydrostatic_depth) / lambda));
}

// Modified Janssen, docs/physics.md §5.2 alternative (continuous slope):
// sigma = gamma z for z <= l, sigma = gamma [l + lambda (1 - exp(-(z - l) / lambda))] for z >= l.
template <class T>
T modified_slope_stress(double depth, const T& gamma, const T& hydrostatic_depth, const T& lambda) {
  using std::exp;
  if (depth <= hydrostatic_depth) return gamma * depth;
  return gamma * (hydrostatic_depth + lambda * (1.0 - exp(-(depth - hydrostatic_depth) / lambda)));
}

// One entry point for all three; hydrostatic_depth is ignored by Janssen.
template <class T>
T model_stress(StressModel m, double depth, const T& gamma, const T& hydrostatic_depth, const T& lambda) {
  switch (m) {
    case StressModel::Janssen: return janssen_stress(depth, gamma, lambda);
    case StressModel::ModifiedHydrostatic: return modified_hydrostatic_stress(depth, gamma, hydrostatic_depth, lambda);
    case StressModel::ModifiedSlope: return modified_slope_stress(depth, gamma, hydrostatic_depth, lambda);
  }
  return gamma * depth;
}

// Asymptotic decrease of the stress ratio with depth (docs/physics.md §9, "k not constant, decreasing
// asymptotically"): k(s) = k_inf + (k_0 - k_inf) exp(-s / ell).
template <class T>
T stress_ratio_profile(double depth, const T& k_inf, const T& k_0, const T& decay_length) {
  using std::exp;
  return k_inf + (k_0 - k_inf) * exp(-depth / decay_length);
}

}  // namespace janssen::fit
