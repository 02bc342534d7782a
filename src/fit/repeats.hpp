// Repeat-level statistics: what every reported uncertainty of a case is made of.
//
// The points of one fill are cumulative loads of one packing, so their residuals about a fitted curve are
// strongly correlated: a fit's own covariance (or one of the repeats joined end to end) shrinks like
// 1/sqrt(repeats x points) when the information grows only with the number of independent packings. The
// repeats are independent (their seeds differ), so a case's estimate is the mean of the repeats' own
// estimates, its standard error sd/sqrt(n) (gsl_stats_sd, n - 1), and its 95 % interval
// mean +- t(0.975, n - 1) sd/sqrt(n) (Student, since sd is estimated from n values; gsl_cdf_tdist_Pinv).
// With one repeat there is no scatter: the error is not available ("one repeat"), never a number.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace janssen::fit {

struct RepeatSummary {
  std::size_t n = 0;  // finite values used
  double mean = 0.0;
  double sd = 0.0;
  double std_error = 0.0;       // sd / sqrt(n)
  double t_quantile = 0.0;      // t(0.975, n - 1)
  double half_width_95 = 0.0;   // t_quantile * std_error
  bool has_error() const;       // n >= 2
};

// Non-finite values are left out (a repeat whose fit gave no such value).
RepeatSummary summarise_repeats(std::vector<double> values);

// True when the 95 % interval lies wholly above `threshold` (n >= 2).
bool significantly_above(const RepeatSummary& s, double threshold);
bool significantly_below(const RepeatSummary& s, double threshold);

// The JSON form used throughout the case file:
// {value, std_error, sd, n, t_quantile_95, ci95: [low, high], status}
// status: "ok", "one repeat" (value of the single repeat, errors null) or "no value" (value null).
nlohmann::json repeat_summary_json(const RepeatSummary& s);
nlohmann::json repeat_summary_json(const std::vector<double>& values);

// A quantity that each repeat can only place within an interval of the grid it is read on (docs/fit.md
// "Quantities read on a grid"): `values` are the repeats' interval midpoints, `widths` the interval widths. The
// true value is taken uniform over its interval (GUM, JCGM 100:2008, 4.3.7 and F.2.2.1: standard uncertainty
// width / sqrt(12)); when the repeats fall into the same interval that error is common to all of them and does
// not average out, so the case's standard uncertainty is sqrt(sd^2/n + (mean width)^2/12), and its 95 % interval
// value +- t(0.975, nu_eff) u with nu_eff from Welch-Satterthwaite (GUM G.4.1, the resolution term with infinite
// degrees of freedom; nu_eff truncated to an integer, infinite when the repeats agree exactly). The JSON is
// repeat_summary_json's with std_error the combined uncertainty and t_quantile_95 that of nu_eff, plus
// repeat_std_error (sd/sqrt(n)), resolution_m (the mean width), resolution_std_uncertainty (width/sqrt(12)),
// effective_dof (null for infinite) and `uncertainty` saying what std_error is. One repeat: "one repeat", no error.
nlohmann::json resolution_limited_summary_json(const std::vector<double>& values, const std::vector<double>& widths);

}  // namespace janssen::fit
