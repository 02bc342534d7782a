#include "analyses.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gsl/gsl_sf_lambert.h>

namespace janssen::fit {

using nlohmann::json;

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0, double extend) {
  const std::size_t n = x.size();
  if (n < 2 || !(x0 >= x.front()) || !(x0 <= x.back() + extend)) return not_available;
  std::size_t hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), x0) - x.begin());
  hi = std::clamp<std::size_t>(hi, 1, n - 1);
  const std::size_t lo = hi - 1;
  if (!(x[hi] > x[lo])) return y[lo];
  return y[lo] + (y[hi] - y[lo]) * (x0 - x[lo]) / (x[hi] - x[lo]);
}

HydrostaticExtent hydrostatic_extent(const std::vector<double>& depth_m, const std::vector<double>& sigma_Pa,
                                     double weight_density_Pa_m, double band) {
  HydrostaticExtent e;
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    if (sigma_Pa[i] >= (1.0 - band) * weight_density_Pa_m * depth_m[i]) continue;
    if (i == 0) {
      e.status = "below the first slab";
    } else {
      e.depth_m = depth_m[i - 1];
      e.below_depth_m = depth_m[i];
      e.status = "resolved";
    }
    return e;
  }
  e.status = depth_m.empty() ? "below the first slab" : "hydrostatic throughout";
  return e;
}

double janssen_hydrostatic_extent_over_lambda(double band) {
  const double c = 1.0 - band;
  return (1.0 + c * gsl_sf_lambert_W0(-std::exp(-1.0 / c) / c)) / c;
}

namespace {

double mean_of_finite(const std::vector<double>& v) {
  double sum = 0.0;
  std::size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      sum += x;
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : not_available;
}

// The slabs of the profile fits, sorted by depth: depth > min_depth, with a stress of their own
// (slab_has_estimate); the slabs of the floor layer (for h >= d the slab on the floor; in_floor_layer,
// run_file.hpp) are left out of the wall, balance and three-k analyses, since the floor's contacts load them and
// dilute their horizontal and wall stresses.
std::vector<std::size_t> analysed_slabs(const RunData& run, double min_depth, bool drop_floor_slab) {
  const SlabProfile& p = run.profile;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.depth_m.size(); ++i) {
    if (!(p.depth_m[i] > min_depth) || !slab_has_estimate(p, i)) continue;
    if (drop_floor_slab && in_floor_layer(p, i, run.particle_diameter_m)) continue;
    idx.push_back(i);
  }
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p.depth_m[a] < p.depth_m[b]; });
  return idx;
}

json apparent_mass_json(const RepeatAnalysisInput& in, std::vector<std::string>* unconverged) {
  const RunData& run = *in.run;
  const BatchTable& b = run.batches;
  std::vector<double> fill_mass = b.mass_kg, apparent(b.bottom_force_z_N.size()), ratio(b.mass_kg.size());
  double max_ratio = -HUGE_VAL;
  std::size_t max_batch = 0;
  for (std::size_t k = 0; k < apparent.size(); ++k) {
    apparent[k] = b.bottom_force_z_N[k] / run.gravity_m_s2;
    ratio[k] = fill_mass[k] > 0.0 ? apparent[k] / fill_mass[k] : not_available;
    if (ratio[k] > max_ratio) {
      max_ratio = ratio[k];
      max_batch = k;
    }
  }
  // Screening mass: Janssen's law in masses, M_app = M_s (1 - e^{-M_fill / M_s}), fitted like a bottom curve
  // with "depth" M_fill, "stress" M_app and the weight density fixed at 1 (so that lambda is M_s).
  StressFitSettings fs;
  fs.density = DensityMode::Fixed;
  fs.fixed_weight_density_Pa_m = 1.0;
  fs.gravity_m_s2 = 1.0;
  fs.diameter_m = 1.0;
  fs.wall_friction = 1.0;
  fs.max_iterations = in.max_iterations;
  // An analysis, not one of the case's fits: a screening fit that does not converge, or whose M_s ends on the
  // solver's upper bound (lambda_upper_bound_over_depth x the largest fill mass, within 1 %: no screening within
  // the data, e.g. an apparent mass at or above the filling mass throughout), gives a null M_s with its reason,
  // not exit code 3.
  json screening = {{"value", nullptr}, {"std_error", nullptr}, {"status", "no fit"}};
  double screening_over_fill = not_available;
  (void)unconverged;
  try {
    const StressFit f = fit_stress_model(Curve{fill_mass, apparent}, StressModel::Janssen, fs);
    const double largest = *std::max_element(fill_mass.begin(), fill_mass.end());
    if (!f.solver.converged) {
      screening["status"] = "not converged: " + f.solver.message;
    } else if (f.lambda_m.value >= 0.99 * lambda_upper_bound_over_depth * largest) {
      screening["status"] = "not resolved (no screening within the data)";
    } else {
      screening = {{"value", f.lambda_m.value}, {"std_error", f.lambda_m.std_error}, {"status", "ok"}};
      screening_over_fill = f.lambda_m.value / fill_mass.back();
    }
  } catch (const std::invalid_argument&) {
    screening["status"] = "no fit (degenerate curve)";
  }
  return {{"fill_mass_kg", fill_mass},
          {"apparent_mass_kg", apparent},
          {"apparent_over_fill_mass", ratio},
          {"final_apparent_over_fill_mass", ratio.back()},
          {"max_apparent_over_fill_mass", max_ratio},
          {"max_batch", max_batch},
          {"overshoot_tolerance", overshoot_tolerance},
          {"overshoot_detected", max_ratio > 1.0 + overshoot_tolerance},
          {"screening_mass_kg", screening},
          {"screening_mass_over_final_fill_mass", screening_over_fill},
          {"final_fill_mass_kg", fill_mass.back()}};
}

// The bottom stress gained over the last third of the fill, relative to the final one:
// (sigma_b(H) - sigma_b(2H/3)) / sigma_b(H), with sigma_b(2H/3) interpolated between batches (and sigma_b = 0
// at H = 0). Hydrostatic: 1/3; Janssen at H = 3 lambda: 9 %; saturated: 0.
json saturation_json(const RunData& run, const json& apparent) {
  std::vector<double> h{0.0}, s{0.0};
  h.insert(h.end(), run.batches.fill_height_m.begin(), run.batches.fill_height_m.end());
  s.insert(s.end(), run.batches.bottom_stress_Pa.begin(), run.batches.bottom_stress_Pa.end());
  std::vector<std::size_t> order(h.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return h[a] < h[b]; });
  std::vector<double> hs, ss;
  for (std::size_t i : order) {
    hs.push_back(h[i]);
    ss.push_back(s[i]);
  }
  const double h_final = run.batches.fill_height_m.back(), s_final = run.batches.bottom_stress_Pa.back();
  const double h_two_thirds = 2.0 * h_final / 3.0;
  const double s_two_thirds = interpolate(hs, ss, h_two_thirds);
  // The measured plateau: the mean bottom stress of the batches in the last third of the fill (fill height >=
  // 2H/3, the last batch always among them). Whether it is the plateau the curve saturates at is the case's
  // verdict on the last-third gain (case_analysis.cpp, plateau_gain_threshold), not this repeat's.
  double plateau_sum = 0.0;
  std::size_t plateau_batches = 0;
  const double from = h_two_thirds * (1.0 - 1e-12);
  for (std::size_t b = 0; b < run.batches.fill_height_m.size(); ++b)
    if (run.batches.fill_height_m[b] >= from) {
      plateau_sum += run.batches.bottom_stress_Pa[b];
      ++plateau_batches;
    }
  return {{"final_apparent_over_fill_mass", apparent.at("final_apparent_over_fill_mass")},
          {"fill_height_m", h_final},
          {"bottom_stress_Pa", s_final},
          {"bottom_stress_at_two_thirds_Pa", s_two_thirds},
          {"last_third_gain", s_final > 0.0 ? (s_final - s_two_thirds) / s_final : not_available},
          {"plateau_stress_Pa", plateau_batches > 0 ? plateau_sum / static_cast<double>(plateau_batches) : not_available},
          {"plateau_batches", plateau_batches}};
}

json wall_json(const RepeatAnalysisInput& in) {
  const RunData& run = *in.run;
  const SlabProfile& p = run.profile;
  std::vector<double> depth, mobilisation;
  for (std::size_t i : analysed_slabs(run, in.min_profile_depth_m, true)) {
    depth.push_back(p.depth_m[i]);
    mobilisation.push_back(p.mobilisation[i]);
  }
  json j = {{"depth_m", depth}, {"mobilisation", mobilisation}, {"mean_mobilisation", mean_of_finite(mobilisation)}};
  if (run.wall_contacts.has_contacts && run.wall_contacts.count > 0) {
    j["wall_contacts"] = run.wall_contacts.count;
    j["sliding_wall_contacts"] = run.wall_contacts.sliding;
    j["coulomb_fraction"] = static_cast<double>(run.wall_contacts.sliding) / static_cast<double>(run.wall_contacts.count);
  } else {
    j["wall_contacts"] = run.wall_contacts.count;
    j["sliding_wall_contacts"] = nullptr;
    j["coulomb_fraction"] = nullptr;
  }
  return j;
}

// Between neighbouring slabs a (shallower) and b: (sigma_b - sigma_a) / (s_b - s_a) against the mean of
// rho_p phi g - 4 tau_w / D over the two: the horizontal slice balance of docs/physics.md §5.1 before Janssen's
// tau_w = mu_w k sigma_z is put in.
json force_balance_json(const RepeatAnalysisInput& in) {
  const RunData& run = *in.run;
  const SlabProfile& p = run.profile;
  const auto idx = analysed_slabs(run, in.min_profile_depth_m, true);
  std::vector<double> depth, gradient, expected, residual;
  double ssq = 0.0;
  for (std::size_t k = 0; k + 1 < idx.size(); ++k) {
    const std::size_t a = idx[k], b = idx[k + 1];
    const double ds = p.depth_m[b] - p.depth_m[a];
    if (!(ds > 0.0) || !std::isfinite(p.wall_shear_Pa[a]) || !std::isfinite(p.wall_shear_Pa[b])) continue;
    const double g = (p.sigma_zz_Pa[b] - p.sigma_zz_Pa[a]) / ds;
    const double weight = run.particle_density_kg_m3 * run.gravity_m_s2 * 0.5 * (p.packing_fraction[a] + p.packing_fraction[b]);
    const double wall = 4.0 / run.diameter_m * 0.5 * (p.wall_shear_Pa[a] + p.wall_shear_Pa[b]);
    depth.push_back(0.5 * (p.depth_m[a] + p.depth_m[b]));
    gradient.push_back(g);
    expected.push_back(weight - wall);
    residual.push_back(g - (weight - wall));
    ssq += residual.back() * residual.back();
  }
  const double rms = residual.empty() ? not_available : std::sqrt(ssq / static_cast<double>(residual.size()));
  return {{"depth_m", depth},
          {"stress_gradient_Pa_m", gradient},
          {"weight_minus_wall_shear_Pa_m", expected},
          {"residual_Pa_m", residual},
          {"n_slab_pairs", residual.size()},
          {"rms_residual_Pa_m", rms},
          {"relative_rms_residual", rms / in.weight_density_Pa_m}};
}

json stress_ratios_json(const RepeatAnalysisInput& in) {
  const RunData& run = *in.run;
  const SlabProfile& p = run.profile;
  std::vector<double> k_wall, k_shear, shear_ratio;
  for (std::size_t i : analysed_slabs(run, in.min_profile_depth_m, true)) {
    if (!(p.sigma_zz_Pa[i] > 0.0)) continue;
    k_wall.push_back(p.k_wall[i]);
    shear_ratio.push_back(p.wall_shear_Pa[i] / p.sigma_zz_Pa[i]);
    k_shear.push_back(shear_ratio.back() / run.wall_friction);
  }
  const double k_of = run.diameter_m / (4.0 * run.wall_friction);  // k = D / (4 mu_w lambda)
  return {{"k_from_bottom_fit", k_of / in.bottom_fit_lambda_m},
          {"k_from_profile_fit", k_of / in.profile_fit_lambda_m},
          {"k_wall_measured", mean_of_finite(k_wall)},
          {"k_from_wall_shear", mean_of_finite(k_shear)},
          {"wall_shear_over_vertical_stress", mean_of_finite(shear_ratio)},
          {"n_slabs", k_wall.size()}};
}

json scaling_json(const RepeatAnalysisInput& in) {
  const RunData& run = *in.run;
  const SlabProfile& p = run.profile;
  std::vector<double> x, y;
  for (std::size_t i : analysed_slabs(run, 0.0, false)) {
    x.push_back(p.depth_m[i] / run.diameter_m);
    y.push_back(p.sigma_zz_Pa[i] / (in.weight_density_Pa_m * run.diameter_m));
  }
  return {{"depth_over_diameter", x}, {"sigma_zz_over_weight_density_diameter", y}};
}

// The bottom stress after batch b is the vertical stress at depth H_b below that packing's surface; the
// internal profile of the final packing is interpolated at the same depth (and extrapolated by at most half
// a slab below its deepest slab centre, where the last batch's fill height lies).
json bottom_vs_internal_json(const RunData& run) {
  const SlabProfile& p = run.profile;
  const auto idx = analysed_slabs(run, 0.0, false);
  std::vector<double> depth, sigma;
  for (std::size_t i : idx) {
    depth.push_back(p.depth_m[i]);
    sigma.push_back(p.sigma_zz_Pa[i]);
  }
  json internal = json::array(), difference = json::array();
  for (std::size_t b = 0; b < run.batches.fill_height_m.size(); ++b) {
    const double s = interpolate(depth, sigma, run.batches.fill_height_m[b], 0.5 * p.slab_height_m + 1e-12);
    internal.push_back(s);
    difference.push_back(run.batches.bottom_stress_Pa[b] - s);
  }
  return {{"fill_height_m", run.batches.fill_height_m},
          {"bottom_stress_Pa", run.batches.bottom_stress_Pa},
          {"internal_stress_Pa", internal},
          {"difference_Pa", difference}};
}

// How deep the internal profile stays on the hydrostatic line (hydrostatic_extent above), on the slabs of the
// profile fits, and that depth over the Janssen length of the same profile's fit, to set beside Janssen's own
// value janssen_hydrostatic_extent_over_lambda(): a modified-model fit with l close to lambda is a profile
// hydrostatic down to about lambda, where Janssen's law has left the line at a tenth of it.
// The slabs place the end of the region only between the last slab within the band and the first one below it
// (docs/fit.md "Quantities read on a grid"): `extent_m` is the midpoint of the two, `resolution_m` their
// distance (one slab height where no slab between them was left out), which the case's summary turns into the
// resolution term of its uncertainty (resolution_limited_summary_json); the two slab depths are kept beside it.
json hydrostatic_extent_json(const RepeatAnalysisInput& in) {
  const RunData& run = *in.run;
  const SlabProfile& p = run.profile;
  std::vector<double> depth, sigma;
  for (std::size_t i : analysed_slabs(run, in.min_profile_depth_m, false)) {
    depth.push_back(p.depth_m[i]);
    sigma.push_back(p.sigma_zz_Pa[i]);
  }
  const HydrostaticExtent e = hydrostatic_extent(depth, sigma, in.weight_density_Pa_m);
  const double lambda = in.profile_fit_lambda_m;
  const double extent = 0.5 * (e.depth_m + e.below_depth_m), width = e.below_depth_m - e.depth_m;
  const bool per_lambda = std::isfinite(lambda) && lambda > 0.0;
  return {{"band", hydrostatic_band},
          {"status", e.status},
          {"extent_m", extent},
          {"last_in_band_depth_m", e.depth_m},
          {"first_below_band_depth_m", e.below_depth_m},
          {"resolution_m", width},
          {"slab_height_m", p.slab_height_m},
          {"extent_over_janssen_lambda", per_lambda ? extent / lambda : not_available},
          {"resolution_over_janssen_lambda", per_lambda ? width / lambda : not_available},
          {"janssen_extent_over_lambda", janssen_hydrostatic_extent_over_lambda()}};
}

}  // namespace

json repeat_analyses_json(const RepeatAnalysisInput& in, std::vector<std::string>* unconverged) {
  json apparent = apparent_mass_json(in, unconverged);
  json j;
  j["saturation_model_free"] = saturation_json(*in.run, apparent);
  j["apparent_mass"] = std::move(apparent);
  j["wall"] = wall_json(in);
  j["force_balance"] = force_balance_json(in);
  j["stress_ratios"] = stress_ratios_json(in);
  j["scaling"] = scaling_json(in);
  j["bottom_vs_internal"] = bottom_vs_internal_json(*in.run);
  j["hydrostatic_extent"] = hydrostatic_extent_json(in);
  return j;
}

}  // namespace janssen::fit
