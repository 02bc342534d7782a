#include "fit.hpp"

#include <algorithm>
#include <map>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <ceres/ceres.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_roots.h>
#include <glog/logging.h>

namespace janssen::fit {
namespace {

constexpr std::size_t max_parameters = 3;

// One scalar parameter of a fit. The solver works in scaled units (physical = scaled * scale) so that
// every parameter and residual is of order one and Ceres' absolute tolerances mean the same for all curves.
struct Parameter {
  double start = 0.0;  // physical units
  double lower = -HUGE_VAL;
  double upper = HUGE_VAL;
  bool fixed = false;
  double scale = 1.0;
};

struct Solution {
  std::array<double, max_parameters> values{};                          // physical units
  std::array<std::array<double, max_parameters>, max_parameters> cov{};  // physical units, scaled by residual variance
  SolverReport report;
  FitStatistics statistics;
};

// A residual model(x) - y at one point. Model: template <class T> T operator()(double x, const T* const* p) const,
// with p[i][0] the i-th parameter in scaled units and x in scaled units.
template <class Model>
struct PointResidual {
  Model model;
  double x;
  double y;
  template <class T>
  bool operator()(T const* const* p, T* residual) const {
    residual[0] = model(x, p) - T(y);
    return true;
  }
};

// Ceres logs an ERROR line through glog when the covariance is rank deficient. The fitter reports that
// itself (covariance_ok = false, standard errors null), so the message is held back while computing it.
class QuietGlog {
 public:
  QuietGlog() : saved_(FLAGS_minloglevel) { FLAGS_minloglevel = google::GLOG_FATAL; }
  ~QuietGlog() { FLAGS_minloglevel = saved_; }
  QuietGlog(const QuietGlog&) = delete;
  QuietGlog& operator=(const QuietGlog&) = delete;

 private:
  decltype(FLAGS_minloglevel) saved_;
};

std::size_t count_free(const std::array<Parameter, max_parameters>& params) {
  return static_cast<std::size_t>(std::count_if(params.begin(), params.end(), [](const Parameter& p) { return !p.fixed; }));
}

}  // namespace

FitStatistics statistics_of_residuals(const std::vector<double>& residuals, std::size_t n_free) {
  FitStatistics s;
  s.n_points = residuals.size();
  s.n_free_parameters = n_free;
  double ssr = 0.0;
  for (double r : residuals) ssr += r * r;
  const double n = static_cast<double>(s.n_points);
  s.sum_squared_residuals = ssr;
  if (s.n_points > n_free) s.residual_variance = ssr / (n - static_cast<double>(n_free));
  s.rms_residual = std::sqrt(ssr / n);
  if (ssr > 0.0) {
    // Burnham & Anderson (2002) §2.2: least squares with Gaussian errors, K includes the variance.
    const double k = static_cast<double>(n_free + 1);
    const double log_likelihood_term = n * std::log(ssr / n);
    s.aic = log_likelihood_term + 2.0 * k;
    if (n - k - 1.0 > 0.0) s.aicc = s.aic + 2.0 * k * (k + 1.0) / (n - k - 1.0);
    s.bic = log_likelihood_term + k * std::log(n);
  }
  return s;
}

namespace {

template <class Model>
Solution solve(const Curve& curve, double x_scale, double y_scale, const std::array<Parameter, max_parameters>& params,
               const Model& model, int max_iterations, bool with_covariance = true) {
  std::array<double, max_parameters> scaled{};
  for (std::size_t i = 0; i < max_parameters; ++i) scaled[i] = params[i].start / params[i].scale;

  ceres::Problem problem;
  std::vector<double*> blocks;
  for (std::size_t i = 0; i < max_parameters; ++i) {
    problem.AddParameterBlock(&scaled[i], 1);
    blocks.push_back(&scaled[i]);
  }
  for (std::size_t k = 0; k < curve.depth_m.size(); ++k) {
    auto* functor = new PointResidual<Model>{model, curve.depth_m[k] / x_scale, curve.value[k] / y_scale};
    auto* cost = new ceres::DynamicAutoDiffCostFunction<PointResidual<Model>, 4>(functor);
    for (std::size_t i = 0; i < max_parameters; ++i) cost->AddParameterBlock(1);
    cost->SetNumResiduals(1);
    problem.AddResidualBlock(cost, nullptr, blocks);
  }
  for (std::size_t i = 0; i < max_parameters; ++i) {
    const Parameter& p = params[i];
    if (p.fixed) {
      problem.SetParameterBlockConstant(&scaled[i]);
      continue;
    }
    if (std::isfinite(p.lower)) problem.SetParameterLowerBound(&scaled[i], 0, p.lower / p.scale);
    if (std::isfinite(p.upper)) problem.SetParameterUpperBound(&scaled[i], 0, p.upper / p.scale);
  }

  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  // Scaled units: residuals and parameters are O(1), so these tolerances are relative to the curve.
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-13;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  Solution out;
  out.report.converged = summary.termination_type == ceres::CONVERGENCE;
  out.report.iterations = static_cast<int>(summary.iterations.size());
  out.report.message = summary.message;
  for (std::size_t i = 0; i < max_parameters; ++i) out.values[i] = scaled[i] * params[i].scale;

  std::vector<double> residuals;
  std::array<const double*, max_parameters> p_ptr{};
  for (std::size_t i = 0; i < max_parameters; ++i) p_ptr[i] = &scaled[i];
  for (std::size_t k = 0; k < curve.depth_m.size(); ++k)
    residuals.push_back((model(curve.depth_m[k] / x_scale, p_ptr.data()) - curve.value[k] / y_scale) * y_scale);
  const std::size_t n_free = count_free(params);
  out.statistics = statistics_of_residuals(residuals, n_free);
  for (auto& row : out.cov) row.fill(0.0);
  if (!with_covariance) return out;  // a profile solve needs the cost only (covariance_ok stays false)

  // Covariance of the free parameters: Ceres gives (J^T J)^-1 for unit residual variance; scale by the
  // estimated variance SSR / (n - p) (in scaled units), then convert to physical units.
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;  // detects rank deficiency instead of returning garbage
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < max_parameters; ++i)
    for (std::size_t j = i; j < max_parameters; ++j)
      if (!params[i].fixed && !params[j].fixed) pairs.emplace_back(&scaled[i], &scaled[j]);
  const double scaled_variance = out.statistics.residual_variance / (y_scale * y_scale);
  {
    const QuietGlog quiet;
    out.report.covariance_ok = std::isfinite(scaled_variance) && covariance.Compute(pairs, &problem);
  }
  if (out.report.covariance_ok) {
    for (std::size_t i = 0; i < max_parameters; ++i) {
      for (std::size_t j = i; j < max_parameters; ++j) {
        if (params[i].fixed || params[j].fixed) continue;
        double c = 0.0;
        covariance.GetCovarianceBlock(&scaled[i], &scaled[j], &c);
        out.cov[i][j] = out.cov[j][i] = c * scaled_variance * params[i].scale * params[j].scale;
      }
    }
  }
  return out;
}

// Standard error of f(p) from its gradient: sqrt(g^T C g) (first-order propagation).
double propagated_error(const Solution& s, const std::array<double, max_parameters>& gradient) {
  if (!s.report.covariance_ok) return not_available;
  double var = 0.0;
  for (std::size_t i = 0; i < max_parameters; ++i)
    for (std::size_t j = 0; j < max_parameters; ++j) var += gradient[i] * s.cov[i][j] * gradient[j];
  return std::sqrt(std::max(var, 0.0));
}

Estimate parameter_estimate(const Solution& s, std::size_t i) {
  return {s.values[i], s.report.covariance_ok ? std::sqrt(std::max(s.cov[i][i], 0.0)) : not_available};
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

std::vector<double> log_spaced(double from, double to, std::size_t count) {
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(from * std::pow(to / from, static_cast<double>(i) / static_cast<double>(count - 1)));
  return out;
}

// ---- stress models: parameters (gamma, l, lambda) ----
constexpr std::size_t i_gamma = 0, i_depth = 1, i_lambda = 2;

// The hydrostatic variant is monotone in depth only for l <= lambda: its slope below l is
// gamma (lambda - l)/lambda e^{-(z-l)/lambda}, so for l > lambda it rises above gamma lambda at z = l and falls
// back (a D = 6 d quick-profile fit rose to 530 Pa and fell again). A silo's vertical stress does not fall
// with depth, so that variant is solved for the excess e = lambda - l >= 0 (lambda = l + e).
bool lambda_is_excess(StressModel m) { return m == StressModel::ModifiedHydrostatic; }

struct StressModelFunctor {
  StressModel model;
  template <class T>
  T operator()(double x, const T* const* p) const {
    const T lambda = lambda_is_excess(model) ? p[i_depth][0] + p[i_lambda][0] : p[i_lambda][0];
    return model_stress(model, x, p[i_gamma][0], p[i_depth][0], lambda);
  }
};

struct Start {
  double gamma;
  double depth;
  double lambda;
};

// Coarse grid over lambda for each candidate l, gamma by linear least squares when free (every model is
// linear in gamma): a start in the right basin, so that the local solver does not depend on a hand-made guess.
Start grid_start(const Curve& c, StressModel model, const StressFitSettings& s, const std::vector<double>& depths,
                 double z_max) {
  Start best{s.fixed_weight_density_Pa_m, depths.front(), std::max(z_max, depths.front())};
  double best_ssr = HUGE_VAL;
  for (double l : depths) {
    for (double lambda : log_spaced(0.01 * z_max, 1e3 * z_max, 80)) {
      if (lambda_is_excess(model) && lambda < l) continue;  // outside the monotone region
      double ff = 0.0, fy = 0.0;
      for (std::size_t k = 0; k < c.depth_m.size(); ++k) {
        const double f = model_stress(model, c.depth_m[k], 1.0, l, lambda);
        ff += f * f;
        fy += f * c.value[k];
      }
      const double gamma = s.density == DensityMode::Free ? (ff > 0.0 ? std::max(fy / ff, 1e-12) : 1.0)
                                                          : s.fixed_weight_density_Pa_m;
      double ssr = 0.0;
      for (std::size_t k = 0; k < c.depth_m.size(); ++k) {
        const double r = gamma * model_stress(model, c.depth_m[k], 1.0, l, lambda) - c.value[k];
        ssr += r * r;
      }
      if (ssr < best_ssr) {
        best_ssr = ssr;
        best = {gamma, l, lambda};
      }
    }
  }
  return best;
}

// The modified models are piecewise in l: the cost has a kink wherever l crosses a data depth (a point
// switches between the hydrostatic and the exponential branch), and a local solver stalls at such kinks.
// Between two consecutive depths the model is smooth, so l is solved in each interval [z_i, z_i+1]
// (and [0, z_0]) with bounds, and the lowest cost wins: the global least-squares solution in l.
std::vector<std::pair<double, double>> depth_intervals(const Curve& c) {
  std::vector<double> edges{0.0};
  for (double z : c.depth_m)
    if (z > 0.0) edges.push_back(z);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::pair<double, double>> intervals;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) intervals.emplace_back(edges[i], edges[i + 1]);
  return intervals;
}

bool better(const Solution& a, const Solution& b) {
  if (a.report.converged != b.report.converged) return a.report.converged;
  return a.statistics.sum_squared_residuals < b.statistics.sum_squared_residuals;
}

// 1 - sigma(z)/(gamma z) of the model at depth z (StressFit::hydrostatic_deficit): gamma cancels.
double hydrostatic_deficit(StressModel model, double z, double l, double lambda) {
  if (!(z > 0.0)) return not_available;
  return 1.0 - model_stress(model, z, 1.0, l, lambda) / z;
}

void fill_derived(StressFit& fit, const Solution& sol, const StressFitSettings& s) {
  const double gamma = sol.values[i_gamma], l = sol.values[i_depth];
  const bool excess = lambda_is_excess(fit.model);
  const double lambda = excess ? l + sol.values[i_lambda] : sol.values[i_lambda];
  fit.weight_density_Pa_m = parameter_estimate(sol, i_gamma);
  if (s.density == DensityMode::Fixed) fit.weight_density_Pa_m.std_error = 0.0;
  fit.bulk_density_kg_m3 = {gamma / s.gravity_m_s2, fit.weight_density_Pa_m.std_error / s.gravity_m_s2};
  // lambda = l + e for the hydrostatic variant: d lambda / d(l, e) = (1, 1).
  fit.lambda_m = excess ? Estimate{lambda, propagated_error(sol, {0.0, 1.0, 1.0})} : parameter_estimate(sol, i_lambda);
  if (has_hydrostatic_depth(fit.model)) fit.hydrostatic_depth_m = parameter_estimate(sol, i_depth);

  // sigma_sat = gamma lambda (docs/physics.md §5.1, §5.2 first form) or gamma (l + lambda) (§5.2 slope form).
  if (fit.model == StressModel::ModifiedSlope) {
    fit.saturation_stress_Pa = {gamma * (l + lambda), propagated_error(sol, {l + lambda, gamma, gamma})};
  } else if (excess) {  // gamma (l + e)
    fit.saturation_stress_Pa = {gamma * lambda, propagated_error(sol, {lambda, gamma, gamma})};
  } else {
    fit.saturation_stress_Pa = {gamma * lambda, propagated_error(sol, {lambda, 0.0, gamma})};
  }
  fit.extrapolated = fit.saturation_stress_Pa.value > (1.0 + extrapolation_margin) * fit.max_measured_stress_Pa;
  if (has_hydrostatic_depth(fit.model)) {  // the linearised verdict, for reference (the rule: hydrostatic_depth_resolved)
    const Estimate& ld = fit.hydrostatic_depth_m;
    fit.hydrostatic_depth_beyond_two_se = ld.value > fit.first_depth_m && ld.value > 2.0 * ld.std_error;  // false if NaN
  }
  // k = D / (4 mu_w lambda), docs/physics.md §5.1.
  const double k = s.diameter_m / (4.0 * s.wall_friction * lambda);
  fit.janssen_k = {k, k * fit.lambda_m.std_error / lambda};

  fit.depth_over_lambda = fit.max_depth_m / lambda;
  fit.hydrostatic_deficit = hydrostatic_deficit(fit.model, fit.max_depth_m, l, lambda);
  fit.lambda_determined = fit.hydrostatic_deficit >= min_hydrostatic_deficit;  // false when NaN
  fit.lambda_relative_error = fit.lambda_m.std_error / lambda;
  fit.saturated = fit.depth_over_lambda >= s.saturation.min_depth_over_lambda &&
                  fit.lambda_relative_error <= s.saturation.max_lambda_relative_error;  // false when NaN
}

// One solve of a stress model with l bounded to [l_low, l_high] (held at l_low when they are equal, or for Janssen).
Solution solve_stress(const Curve& curve, StressModel model, const StressFitSettings& s, double z_max, double sigma_max,
                      double l_low, double l_high, bool with_covariance) {
  const double lambda_low = lambda_lower_bound_over_depth * z_max;  // lambda's (or e's) solver bounds
  const double lambda_high = lambda_upper_bound_over_depth * z_max;
  const bool depth_fixed = !has_hydrostatic_depth(model) || !(l_high > l_low);
  const Start start = grid_start(curve, model, s, {depth_fixed ? l_low : 0.5 * (l_low + l_high)}, z_max);
  std::array<Parameter, max_parameters> params{};
  params[i_gamma] = {start.gamma, 1e-9 * sigma_max / z_max, HUGE_VAL, s.density == DensityMode::Fixed, sigma_max / z_max};
  params[i_depth] = {start.depth, l_low, l_high, depth_fixed, z_max};
  if (lambda_is_excess(model)) {
    params[i_lambda] = {std::max(start.lambda - start.depth, 1e-3 * z_max), lambda_low, lambda_high, false, z_max};
  } else {
    params[i_lambda] = {start.lambda, lambda_low, lambda_high, false, z_max};
  }
  return solve(curve, z_max, sigma_max, params, StressModelFunctor{model}, s.max_iterations, with_covariance);
}

// ---- profile-likelihood interval of l (docs/fit.md, "Profile-likelihood interval of l") ----

// D(l) = (n - p) (SSR_p(l) / SSR_ref - 1) - threshold, the function whose roots are the interval's ends.
struct ProfileProblem {
  const Curve* curve;
  StressModel model;
  const StressFitSettings* settings;
  double z_max, sigma_max, ssr_ref, threshold, dof;  // dof = n - p
  double l_hat, ssr_min;  // the fit's l and cost: the profile's minimum, not solved again
  int* evaluations;
  int* unconverged;
  // Every l solved so far: the bracket check and Brent's first step evaluate the grid points that bracket an end
  // again, and a profile solve is deterministic, so each l is solved once.
  std::map<double, double>* solved;
  double ssr(double l) const {
    if (l == l_hat) return ssr_min;
    if (const auto it = solved->find(l); it != solved->end()) return it->second;
    ++*evaluations;
    const Solution sol = solve_stress(*curve, model, *settings, z_max, sigma_max, l, l, false);
    if (!sol.report.converged) ++*unconverged;
    return solved->emplace(l, sol.statistics.sum_squared_residuals).first->second;
  }
  double excess(double ssr_value) const { return dof * (std::max(ssr_value, ssr_ref) / ssr_ref - 1.0) - threshold; }
};

double profile_excess(double l, void* p) {
  const auto* problem = static_cast<const ProfileProblem*>(p);
  return problem->excess(problem->ssr(l));
}

// The root of D between a (inside, D <= 0) and b (outside, D > 0): GSL's Brent solver, to 1e-9 z_max. The grid
// gave both signs and a profile solve is deterministic, so the bracket holds; checked again before GSL sees it
// (its default handler aborts on a bracket that does not straddle the root): NaN if it does not.
double profile_end(ProfileProblem& problem, double inside, double outside) {
  if (!(profile_excess(inside, &problem) <= 0.0 && profile_excess(outside, &problem) > 0.0)) return not_available;
  gsl_function f{&profile_excess, &problem};
  gsl_root_fsolver* solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  const double lo = std::min(inside, outside), hi = std::max(inside, outside);
  gsl_root_fsolver_set(solver, &f, lo, hi);
  double root = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 200; ++iteration) {
    if (gsl_root_fsolver_iterate(solver) != GSL_SUCCESS) break;
    root = gsl_root_fsolver_root(solver);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(solver), gsl_root_fsolver_x_upper(solver), 1e-9 * problem.z_max,
                               0.0) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(solver);
  return root;
}

// The profile is continuous in l (the model is: both branches give gamma l at z = l) but its slope jumps where l
// crosses a data depth, and it need not be monotone away from the minimum. So it is first evaluated on a grid
// holding 0, every data depth, the midpoints between them and l_hat; the outermost grid points below the
// threshold on either side of l_hat, with their outer neighbours, bracket the ends, which Brent then refines
// (the profile is smooth between two data depths). A side whose outermost accepted point is the bound (0 or z_max)
// does not close: that end reaches the bound.
ProfileInterval depth_profile_interval(const Curve& curve, StressModel model, const StressFitSettings& s, double z_max,
                                       double sigma_max, double l_hat, double ssr_min, std::size_t p) {
  ProfileInterval out;
  out.lower_bound = 0.0;
  out.upper_bound = z_max;
  const std::size_t n = curve.depth_m.size();
  out.threshold = profile_threshold_95(n, p);
  std::vector<double> grid{l_hat};
  for (const auto& [low, high] : depth_intervals(curve)) {
    grid.push_back(low);
    grid.push_back(0.5 * (low + high));
    grid.push_back(high);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  std::map<double, double> solved;
  ProfileProblem problem{&curve, model, &s, z_max, sigma_max, ssr_min, out.threshold, static_cast<double>(n - p),
                         l_hat, ssr_min, &out.evaluations, &out.unconverged_solves, &solved};
  std::vector<double> ssr;
  for (double l : grid) ssr.push_back(problem.ssr(l));
  // The reference is the least cost found (the fit's, unless a profile solve found a lower one), and no less than
  // n (1e-9 sigma_max)^2: below that scatter per point (an exact curve) the ratio would measure the solver's
  // roundoff, not the data. The grid point of least cost is inside (its excess is -threshold < 0).
  const auto centre = static_cast<std::size_t>(std::min_element(ssr.begin(), ssr.end()) - ssr.begin());
  const double ssr_floor = static_cast<double>(curve.depth_m.size()) * std::pow(1e-9 * sigma_max, 2);
  problem.ssr_ref = std::max(std::min(ssr_min, ssr[centre]), ssr_floor);
  std::vector<bool> inside;
  for (std::size_t i = 0; i < grid.size(); ++i) inside.push_back(i == centre || problem.excess(ssr[i]) <= 0.0);
  const auto first = static_cast<std::size_t>(std::find(inside.begin(), inside.end(), true) - inside.begin());
  const std::size_t last = grid.size() - 1 - static_cast<std::size_t>(std::find(inside.rbegin(), inside.rend(), true) - inside.rbegin());
  for (std::size_t i = first; i <= last; ++i) out.connected = out.connected && inside[i];
  if (first == 0) {
    out.lower_status = "reaches the bound";
  } else {
    out.lower = profile_end(problem, grid[first], grid[first - 1]);
    out.lower_status = std::isfinite(out.lower) ? "closed" : "not resolved";
  }
  if (last == grid.size() - 1) {
    out.upper_status = "reaches the bound";
  } else {
    out.upper = profile_end(problem, grid[last], grid[last + 1]);
    out.upper_status = std::isfinite(out.upper) ? "closed" : "not resolved";
  }
  out.computed = true;
  return out;
}

}  // namespace

// docs/fit.md "Resolved l": deeper than the first depth (a point on the hydrostatic line) and l = 0 outside the
// profile interval (its lower end closed above 0). An open lower end, an unresolved bracket or an interval not
// computed is not resolved.
bool hydrostatic_depth_resolved(double l, double first_depth_m, const ProfileInterval& p) {
  return p.computed && l > first_depth_m && p.lower_status == "closed" && p.lower > 0.0;  // false if NaN
}

MeasuredDepthMatch measured_depth_match(double l, const std::vector<double>& depths_m) {
  MeasuredDepthMatch out;
  if (!std::isfinite(l) || depths_m.empty()) return out;
  std::vector<double> edges{0.0};
  edges.insert(edges.end(), depths_m.begin(), depths_m.end());
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  double spacing = HUGE_VAL;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) spacing = std::min(spacing, edges[i + 1] - edges[i]);
  double best = HUGE_VAL;
  for (double z : depths_m) {
    if (std::fabs(z - l) < best) {
      best = std::fabs(z - l);
      out.nearest_depth_m = z;
    }
  }
  if (!(spacing > 0.0 && spacing < HUGE_VAL)) return out;  // a single depth at 0: no spacing
  out.offset_over_spacing = best / spacing;
  out.at_measured_depth = out.offset_over_spacing <= measured_depth_tolerance;
  return out;
}

double profile_threshold_95(std::size_t n_points, std::size_t n_free) {
  if (n_points <= n_free) return not_available;
  return gsl_cdf_fdist_Pinv(0.95, 1.0, static_cast<double>(n_points - n_free));
}

double profile_ssr(const Curve& curve, StressModel model, const StressFitSettings& s, double hydrostatic_depth_m) {
  if (!has_hydrostatic_depth(model)) throw std::invalid_argument("profile_ssr: " + model_key(model) + " has no l");
  const double z_max = max_abs(curve.depth_m), sigma_max = max_abs(curve.value);
  return solve_stress(curve, model, s, z_max, sigma_max, hydrostatic_depth_m, hydrostatic_depth_m, false)
      .statistics.sum_squared_residuals;
}

void check_curve(const Curve& curve, std::size_t min_points, const std::string& what) {
  if (curve.depth_m.size() != curve.value.size())
    throw std::invalid_argument(what + ": depth and value arrays differ in length");
  if (curve.depth_m.size() < min_points)
    throw std::invalid_argument(what + ": " + std::to_string(curve.depth_m.size()) + " points, at least " +
                                std::to_string(min_points) + " needed");
  for (std::size_t k = 0; k < curve.depth_m.size(); ++k)
    if (!std::isfinite(curve.depth_m[k]) || !std::isfinite(curve.value[k]))
      throw std::invalid_argument(what + ": non-finite value at point " + std::to_string(k));
}

StressFit fit_stress_model(const Curve& curve, StressModel model, const StressFitSettings& s) {
  const std::size_t n_free = (s.density == DensityMode::Free ? 1 : 0) + (has_hydrostatic_depth(model) ? 2 : 1);
  check_curve(curve, n_free + 1, "stress curve for " + model_key(model));
  if (s.density == DensityMode::Fixed && !(s.fixed_weight_density_Pa_m > 0.0))
    throw std::invalid_argument("fixed bulk density requested but no positive rho_b g given");

  const double z_max = max_abs(curve.depth_m);
  const double sigma_max = max_abs(curve.value);
  if (!(z_max > 0.0) || !(sigma_max > 0.0)) throw std::invalid_argument("stress curve is identically zero");
  auto solve_with_depth_bounds = [&](double l_low, double l_high) {
    return solve_stress(curve, model, s, z_max, sigma_max, l_low, l_high, true);
  };
  const double lambda_low = lambda_lower_bound_over_depth * z_max;
  std::optional<Solution> best;
  if (!has_hydrostatic_depth(model)) {
    best = solve_with_depth_bounds(0.0, 0.0);
  } else {
    for (const auto& [low, high] : depth_intervals(curve)) {
      Solution candidate = solve_with_depth_bounds(low, high);
      if (!best || better(candidate, *best)) best = std::move(candidate);
    }
  }
  const Solution& sol = *best;
  StressFit fit;
  fit.model = model;
  fit.density = s.density;
  fit.solver = sol.report;
  fit.statistics = sol.statistics;
  fit.max_depth_m = z_max;
  fit.max_measured_stress_Pa = *std::max_element(curve.value.begin(), curve.value.end());
  fit.first_depth_m = *std::min_element(curve.depth_m.begin(), curve.depth_m.end());
  fill_derived(fit, sol, s);
  // The excess e = lambda - l of the hydrostatic variant may sit on its lower bound: the curve then turns from
  // the hydrostatic line to its plateau within a slab, and lambda = l is still measured.
  const bool on_lower_bound = !lambda_is_excess(model) && sol.values[i_lambda] <= lambda_low * (1 + 1e-6);
  fit.lambda_usable = sol.report.converged && sol.report.covariance_ok && !on_lower_bound &&
                      fit.lambda_m.value < 1e3 * z_max && fit.lambda_determined;  // false when NaN
  if (has_hydrostatic_depth(model)) {
    if (sol.report.converged) {
      fit.hydrostatic_depth_profile = depth_profile_interval(curve, model, s, z_max, sigma_max, sol.values[i_depth],
                                                             sol.statistics.sum_squared_residuals,
                                                             sol.statistics.n_free_parameters);
    } else {
      fit.hydrostatic_depth_profile.status = "fit not converged";
    }
    fit.hydrostatic_depth_resolved = hydrostatic_depth_resolved(fit.hydrostatic_depth_m.value, fit.first_depth_m,
                                                                fit.hydrostatic_depth_profile);
    fit.hydrostatic_depth_match = measured_depth_match(fit.hydrostatic_depth_m.value, curve.depth_m);
  }
  return fit;
}

namespace {
// ---- stress-ratio profile: parameters (k_inf, k_0, ell) ----
constexpr std::size_t i_k_inf = 0, i_k_0 = 1, i_decay = 2;

struct StressRatioFunctor {
  template <class T>
  T operator()(double x, const T* const* p) const {
    return stress_ratio_profile(x, p[i_k_inf][0], p[i_k_0][0], p[i_decay][0]);
  }
};

// For a fixed ell, (k_inf, k_0) by linear least squares on the basis {1 - e^(-s/ell), e^(-s/ell)}; returns
// {k_inf, k_0, ell} and the sum of squared residuals (HUGE_VAL when the basis is degenerate).
std::pair<std::array<double, max_parameters>, double> stress_ratio_linear(const Curve& c, double ell) {
  double aa = 0, ab = 0, bb = 0, ay = 0, by = 0;
  for (std::size_t k = 0; k < c.depth_m.size(); ++k) {
    const double b = std::exp(-c.depth_m[k] / ell), a = 1.0 - b;
    aa += a * a; ab += a * b; bb += b * b; ay += a * c.value[k]; by += b * c.value[k];
  }
  const double det = aa * bb - ab * ab;
  if (!(std::fabs(det) > 1e-300)) return {{0.0, 0.0, ell}, HUGE_VAL};
  const double k_inf = (ay * bb - by * ab) / det, k_0 = (by * aa - ay * ab) / det;
  double ssr = 0.0;
  for (std::size_t k = 0; k < c.depth_m.size(); ++k) {
    const double r = stress_ratio_profile(c.depth_m[k], k_inf, k_0, ell) - c.value[k];
    ssr += r * r;
  }
  return {{k_inf, k_0, ell}, ssr};
}

// Grid over ell, each with its linear (k_inf, k_0).
std::array<double, max_parameters> stress_ratio_start(const Curve& c, double z_max) {
  std::array<double, max_parameters> best{0.0, 0.0, z_max};
  double best_ssr = HUGE_VAL;
  for (double ell : log_spaced(0.005 * z_max, 10.0 * z_max, 80)) {
    const auto [p, ssr] = stress_ratio_linear(c, ell);
    if (ssr < best_ssr) {
      best_ssr = ssr;
      best = p;
    }
  }
  return best;
}

std::array<double, max_parameters> stress_ratio_start_at(const Curve& c, double ell) {
  const auto [p, ssr] = stress_ratio_linear(c, ell);
  return ssr < HUGE_VAL ? p : std::array<double, max_parameters>{0.0, 0.0, ell};
}
}  // namespace

StressRatioFit fit_stress_ratio_profile(const Curve& curve, double min_decay_length_m, int max_iterations) {
  check_curve(curve, 4, "stress-ratio profile");
  const double z_max = max_abs(curve.depth_m);
  const double k_scale = max_abs(curve.value);
  if (!(z_max > 0.0) || !(k_scale > 0.0)) throw std::invalid_argument("stress-ratio profile is identically zero");
  // A decay shorter than a slab is not measurable: below it, (k_0, ell) slide along a valley
  // k_0 exp(-s_1/ell) = const that only the top point pins, and the solver crawls along it to its iteration
  // limit (seen on a quick-profile silo with a high top slab). So ell >= the slab height.
  const double ell_min = std::max(1e-4 * z_max, min_decay_length_m > 0.0 ? min_decay_length_m : 0.0);
  auto start = stress_ratio_start(curve, z_max);
  if (start[i_decay] < ell_min) {  // the grid's best lies below the bound: refit the linear part there
    start = stress_ratio_start_at(curve, ell_min);
  }
  start[i_k_inf] = std::max(start[i_k_inf], 1e-6 * k_scale);  // inside its bound k_inf >= 0
  std::array<Parameter, max_parameters> params{};
  params[i_k_inf] = {start[i_k_inf], 0.0, HUGE_VAL, false, k_scale};
  params[i_k_0] = {start[i_k_0], -HUGE_VAL, HUGE_VAL, false, k_scale};
  params[i_decay] = {start[i_decay], ell_min, 1e2 * z_max, false, z_max};
  const Solution sol = solve(curve, z_max, k_scale, params, StressRatioFunctor{}, max_iterations);
  StressRatioFit fit;
  fit.solver = sol.report;
  fit.statistics = sol.statistics;
  fit.k_inf = parameter_estimate(sol, i_k_inf);
  fit.k_0 = parameter_estimate(sol, i_k_0);
  fit.decay_length_m = parameter_estimate(sol, i_decay);
  fit.decay_length_bound_m = ell_min;
  fit.max_depth_m = z_max;
  // At a bound to within the solver's relative tolerance on the parameters.
  const double ell = fit.decay_length_m.value;
  fit.decay_at_lower_bound = ell <= ell_min * (1 + 1e-6);
  fit.k_inf_at_bound = fit.k_inf.value <= 1e-6 * k_scale;
  fit.decay_resolved = sol.report.covariance_ok && !fit.decay_at_lower_bound && ell < z_max &&
                       ell > 2.0 * fit.decay_length_m.std_error;  // false when NaN

  // The straight line on the same points: its AICc against the exponential's (2 parameters against 3).
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(curve.depth_m.data(), 1, curve.value.data(), 1, curve.depth_m.size(), &c0, &c1, &cov00, &cov01, &cov11,
                 &sumsq);
  std::vector<double> line_residuals;
  for (std::size_t k = 0; k < curve.depth_m.size(); ++k) line_residuals.push_back(c0 + c1 * curve.depth_m[k] - curve.value[k]);
  fit.line_statistics = statistics_of_residuals(line_residuals, 2);
  fit.line_slope = c1;
  return fit;
}

double criterion_value(const FitStatistics& s, Criterion c) {
  switch (c) {
    case Criterion::AIC: return s.aic;
    case Criterion::AICc: return s.aicc;
    case Criterion::BIC: return s.bic;
  }
  return not_available;
}

Selection compare_to_janssen(const StressFit& janssen, const StressFit& modified, Criterion c, double threshold) {
  Selection sel;
  sel.delta = criterion_value(janssen.statistics, c) - criterion_value(modified.statistics, c);
  sel.modified_justified = sel.delta > threshold;  // false when NaN
  return sel;
}

}  // namespace janssen::fit
