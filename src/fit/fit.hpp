// Least-squares fits of the stress models (models.hpp) to a curve sigma(z), and of the stress-ratio profile
// k(s), with Ceres. Uncertainties are Ceres' covariance (J^T J)^-1 scaled by the residual variance
// SSR / (n - p): the points carry no individual errors, so their scatter about the model estimates them.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "models.hpp"

namespace janssen::fit {

inline constexpr double not_available = std::numeric_limits<double>::quiet_NaN();

// A fitted or derived quantity. std_error is NaN when it could not be determined (rank-deficient covariance).
struct Estimate {
  double value = not_available;
  double std_error = not_available;
};

// Points of one curve: x is depth below the free surface [m], y is a stress [Pa] or a stress ratio [1].
struct Curve {
  std::vector<double> depth_m;
  std::vector<double> value;
};

// Goodness of fit and information criteria for Gaussian errors of unknown variance
// (Burnham & Anderson 2002, §2.2): with K = free parameters + 1 (the variance),
// AIC = n ln(SSR/n) + 2K, AICc = AIC + 2K(K+1)/(n-K-1), BIC = n ln(SSR/n) + K ln n.
struct FitStatistics {
  std::size_t n_points = 0;
  std::size_t n_free_parameters = 0;
  double sum_squared_residuals = not_available;
  double residual_variance = not_available;  // SSR / (n - p): the "reduced chi^2" for unit weights
  double rms_residual = not_available;       // sqrt(SSR / n)
  double aic = not_available;
  double aicc = not_available;
  double bic = not_available;
};

struct SolverReport {
  bool converged = false;
  bool covariance_ok = false;
  int iterations = 0;
  std::string message;
};

enum class DensityMode { Fixed, Free };
inline std::string density_key(DensityMode d) { return d == DensityMode::Fixed ? "fixed" : "free"; }

// When the fitted lambda counts as determined ("saturated"): the data reach deep enough, and lambda's
// relative standard error is small enough. Both thresholds are options of the program (docs/fit.md).
struct SaturationCriterion {
  double min_depth_over_lambda = 2.0;  // max depth / lambda: sigma has reached 1 - e^-2 = 86% of sigma_sat
  double max_lambda_relative_error = 0.2;
};

struct StressFitSettings {
  DensityMode density = DensityMode::Fixed;
  double fixed_weight_density_Pa_m = not_available;  // gamma = rho_b g, used when density is Fixed
  double gravity_m_s2 = 9.81;                         // to report rho_b = gamma / g
  double diameter_m = not_available;                  // to report k = D / (4 mu_w lambda)
  double wall_friction = not_available;
  SaturationCriterion saturation;
  int max_iterations = 1000;  // solver iterations before giving up (reported as not converged)
};

// Profile-likelihood 95 % interval of one parameter (docs/fit.md, "Profile-likelihood interval of l"): the set of
// trial values theta at which the cost minimised over the other parameters, SSR_p(theta), satisfies
// (n - p) (SSR_p(theta) / SSR_min - 1) <= F(1, n - p; 0.95), n points and p free parameters: the profile t statistic
// of Bates & Watts (1988), Nonlinear Regression Analysis, ch. 6, squared (t^2 = F(1, nu)), exact for a linear model;
// for large n it is Wilks' n ln(SSR_p/SSR_min) <= chi2_1(0.95).
// The reference SSR_min is floored at n (1e-9 sigma_max)^2: an exact curve's roundoff is not a scatter.
// An end that does not close inside the parameter's bounds is null (NaN) with the status "reaches the bound";
// a computed end has the status "closed".
struct ProfileInterval {
  bool computed = false;  // false: not computed for this fit (`status` says why)
  std::string status;     // why not computed; empty when computed
  double lower = not_available;
  double upper = not_available;
  std::string lower_status;  // "closed" | "reaches the bound" | "not resolved" (the root bracket failed; never seen)
  std::string upper_status;
  double lower_bound = not_available;  // the parameter's bounds the profile is searched in
  double upper_bound = not_available;
  double threshold = not_available;    // F(1, n - p; 0.95): 4.105 for 40 points and 3 free parameters
  // Whether every trial point of the search grid between the two ends lies below the threshold: false when the
  // accepted set has a gap, and [lower, upper] is then its hull.
  bool connected = true;
  int evaluations = 0;         // profile solves
  int unconverged_solves = 0;  // of them, those Ceres ended without CONVERGENCE (their cost is an upper bound)
};

// The threshold of ProfileInterval, F(1, n - p; 0.95) (gsl_cdf_fdist_Pinv), and the method's words.
double profile_threshold_95(std::size_t n_points, std::size_t n_free);
inline constexpr const char* profile_method = "profile likelihood: (n-p)(SSR_p/SSR_min - 1) <= F(1, n-p; 0.95)";

// The rule for a resolved l (StressFit::hydrostatic_depth_resolved, docs/fit.md "Resolved l"): l deeper than the
// curve's first depth and the profile interval p computed with its lower end closed above 0. False if l is NaN.
bool hydrostatic_depth_resolved(double l, double first_depth_m, const ProfileInterval& p);

// Where l lies against the curve's measured depths (docs/fit.md "l at a measured depth"). The cost of a modified
// model has a kink wherever l crosses a data depth (a point changes branch), and its least value can sit on the kink:
// then l is a data depth to solver precision (each interval between two depths is solved with l bounded to it, and a
// minimum on the kink is a bound of both; Ceres ends on it, to the roundoff of l's scaled units) and the repeats'
// scatter of l is the scatter of that depth between fills, not what the data say about l.
struct MeasuredDepthMatch {
  double nearest_depth_m = not_available;  // the data depth closest to l
  double offset_over_spacing = not_available;  // |l - nearest| / the smallest spacing of the depths (and 0)
  bool at_measured_depth = false;              // offset_over_spacing <= measured_depth_tolerance
};
// 1e-6 of the smallest spacing: a bound is met to ~1e-16 of z_max, so a pinned l lies far inside; the paper records'
// interior minima lie no closer than 2.4e-4 of a spacing (docs/fit.md), so none is taken for a kink.
inline constexpr double measured_depth_tolerance = 1e-6;
// The smallest spacing is that of the sorted distinct depths with 0 prepended (the edges of the intervals l is
// solved in). NaN l, or no depth: not at a measured depth, NaN numbers.
MeasuredDepthMatch measured_depth_match(double l, const std::vector<double>& depths_m);

struct StressFit {
  StressModel model = StressModel::Janssen;
  DensityMode density = DensityMode::Fixed;
  SolverReport solver;
  FitStatistics statistics;
  Estimate weight_density_Pa_m;   // gamma = rho_b g (std_error 0 when fixed)
  Estimate bulk_density_kg_m3;    // rho_b = gamma / g
  Estimate lambda_m;
  Estimate hydrostatic_depth_m;   // l; NaN for Janssen
  Estimate saturation_stress_Pa;  // gamma lambda (Janssen, hydrostatic variant) or gamma (l + lambda) (slope variant)
  Estimate janssen_k;             // D / (4 mu_w lambda)
  double max_depth_m = not_available;
  double depth_over_lambda = not_available;
  double lambda_relative_error = not_available;
  bool saturated = false;
  // The largest measured stress of the curve, and whether sigma_sat lies more than
  // `extrapolation_margin` (20 %) above it: such a sigma_sat is an extrapolation of the model, not a
  // measurement, and is marked "extrapolated".
  double max_measured_stress_Pa = not_available;
  bool extrapolated = false;
  // Modified models: l is resolved when it lies deeper than the first data depth (at least one point in the
  // hydrostatic part) and its profile interval (hydrostatic_depth_profile) excludes l = 0: the lower end closes
  // above 0 (the function hydrostatic_depth_resolved above). Not resolved where the interval was not computed
  // (fit not converged). Always false for Janssen. hydrostatic_depth_beyond_two_se is the earlier, linearised rule (deeper
  // than the first depth and l > 2 s.e.), kept for reference only: on few points or with free density it calls l
  // resolved where the data do not exclude l = 0 (docs/fit.md "Resolved l").
  double first_depth_m = not_available;
  bool hydrostatic_depth_resolved = false;
  bool hydrostatic_depth_beyond_two_se = false;
  // lambda is usable when the fit gives it as an estimate: the solver converged with a covariance, and lambda
  // lies above its lower bound 1e-4 z_max (for the hydrostatic variant, whose excess e = lambda - l may sit on
  // its bound, lambda = l) and below 1e3 z_max, with
  // z_max the deepest depth. Beyond that the curve differs from the hydrostatic line rho_b g z by less than
  // z_max / (2 lambda) = 0.05 % at its deepest point, far below any measured scatter: the solver stops wherever
  // the flat valley ends (at or near lambda's upper bound 1e4 z_max), and lambda, sigma_sat and k are the
  // bound's values, not estimates. Whether lambda is resolved is judged over the repeats (docs/fit.md).
  bool lambda_usable = false;
  // How far the fitted curve falls below the hydrostatic line gamma z within the data: 1 - sigma(z_max) /
  // (gamma z_max) at the deepest depth z_max (every model is concave through 0, so this is the largest deficit
  // over the data). lambda is determined by the data only where it is at least min_hydrostatic_deficit
  // (lambda_determined; lambda_usable requires it): the data fix gamma (the initial slope), and lambda only
  // through this deficit (docs/fit.md "Models", determined lambda).
  double hydrostatic_deficit = not_available;
  bool lambda_determined = false;
  // Modified models (either density): the profile-likelihood 95 % interval of l, which covers where the
  // linearised +-2 s.e. does not with free density (docs/fit.md, "Standard errors"). Not computed for Janssen.
  ProfileInterval hydrostatic_depth_profile;
  // Modified models: whether l lies on a measured depth of the curve (MeasuredDepthMatch). Default for Janssen.
  MeasuredDepthMatch hydrostatic_depth_match;
};

// The least deficit below the hydrostatic line at which a fit's lambda counts as determined (StressFit).
// lambda is read from the deficit delta: for Janssen delta = 1 - (1 - e^{-x})/x ~ x/2 with x = z_max/lambda, so
// lambda ~ z_max/(2 delta), and an error b in the stresses relative to gamma z moves lambda by the fraction
// ~ b/delta. b = 5 %, the band of the hydrostatic extent (analyses.hpp hydrostatic_band: the top slabs' stresses
// scatter by a few per cent, and gamma = rho_p phi g comes from a measured phi). 2 b: an error b then moves
// lambda by at most half. For Janssen's law: z_max/lambda >= 0.215. A frictionless packing's bottom fit
// (lambda 1.25 m, sigma_sat ten times the deepest stress: z_max/lambda ~ 0.1, delta ~ 5 %) reported "ok".
inline constexpr double min_hydrostatic_deficit = 0.10;

inline constexpr double extrapolation_margin = 0.2;

// The solver's bounds on lambda (on the excess e = lambda - l for the hydrostatic variant), in units of the
// curve's deepest depth z_max (fit_stress_model). A fit that ends at the upper one found no curvature in the
// data (see StressFit::lambda_usable; analyses.cpp's screening mass tests for it).
inline constexpr double lambda_lower_bound_over_depth = 1e-4;
inline constexpr double lambda_upper_bound_over_depth = 1e4;

StressFit fit_stress_model(const Curve& curve, StressModel model, const StressFitSettings& settings);

// The profile of l: the least sum of squared residuals of `model` (a modified one) over its other free parameters
// with l held at `hydrostatic_depth_m`, solved as fit_stress_model solves (same start grid, bounds, solver).
// Exposed for the tests; fit_stress_model's interval is built from it.
double profile_ssr(const Curve& curve, StressModel model, const StressFitSettings& settings, double hydrostatic_depth_m);

struct StressRatioFit {
  SolverReport solver;
  FitStatistics statistics;
  Estimate k_inf;
  Estimate k_0;
  Estimate decay_length_m;
  // The smallest decay length the data can resolve: the slab height (m), the fit's lower bound on ell. The
  // slab height, not the spacing of the depths, because repeats with offset surface heights interleave their
  // depths (pooled, the spacing collapses to a fraction of d) while no slab resolves structure finer than
  // itself.
  double decay_length_bound_m = 0;
  // ell is resolved when it lies strictly inside (bound, z_max), is more than 2 standard errors from 0, and
  // the covariance exists. A decay at the bound is too short to measure (k_0 only extrapolates the top
  // point; k_inf is then the plateau); one beyond z_max is a curvature the data do not show.
  bool decay_resolved = false;
  bool decay_at_lower_bound = false;
  // k_inf is bounded below at 0 (a stress ratio is not negative); a fit that ends on the bound is flagged.
  bool k_inf_at_bound = false;
  double max_depth_m = not_available;
  // The straight line k = a + b s on the same points (gsl_fit_linear), for the AICc comparison of the
  // "k decreases to a constant" claim: an exponential approach must beat a line.
  FitStatistics line_statistics;
  double line_slope = not_available;
};

// k(s) = k_inf + (k_0 - k_inf) exp(-s / ell) fitted to (depth, k); non-finite points must be removed first.
// ell is bounded below by min_decay_length_m (the slab height; see StressRatioFit::decay_resolved).
StressRatioFit fit_stress_ratio_profile(const Curve& curve, double min_decay_length_m, int max_iterations = 1000);

// AIC, AICc and BIC of a least-squares fit with these residuals and free parameters (FitStatistics).
FitStatistics statistics_of_residuals(const std::vector<double>& residuals, std::size_t n_free);

enum class Criterion { AIC, AICc, BIC };
inline std::string criterion_key(Criterion c) {
  return c == Criterion::AIC ? "aic" : c == Criterion::AICc ? "aicc" : "bic";
}
double criterion_value(const FitStatistics& s, Criterion c);

// Model selection between Janssen and a modified model: the modified model (one more parameter) is
// justified when its criterion is lower than Janssen's by more than `threshold` (2 is the usual
// "substantially better" margin, Burnham & Anderson 2002, §2.6).
struct Selection {
  double delta = not_available;  // criterion(Janssen) - criterion(modified): positive favours the modified model
  bool modified_justified = false;
};
Selection compare_to_janssen(const StressFit& janssen, const StressFit& modified, Criterion c, double threshold);

// Throws std::invalid_argument for curves too short for the model or with non-finite values.
void check_curve(const Curve& curve, std::size_t min_points, const std::string& what);

}  // namespace janssen::fit
