#include "repeats.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include "fit.hpp"

namespace janssen::fit {

bool RepeatSummary::has_error() const { return n >= 2; }

RepeatSummary summarise_repeats(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  RepeatSummary s;
  s.n = values.size();
  if (s.n == 0) {
    s.mean = s.sd = s.std_error = s.t_quantile = s.half_width_95 = not_available;
    return s;
  }
  s.mean = gsl_stats_mean(values.data(), 1, values.size());
  if (s.n < 2) {
    s.sd = s.std_error = s.t_quantile = s.half_width_95 = not_available;
    return s;
  }
  s.sd = gsl_stats_sd(values.data(), 1, values.size());  // n - 1 in the denominator
  s.std_error = s.sd / std::sqrt(static_cast<double>(s.n));
  s.t_quantile = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(s.n - 1));
  s.half_width_95 = s.t_quantile * s.std_error;
  return s;
}

bool significantly_above(const RepeatSummary& s, double threshold) {
  return s.has_error() && s.mean - s.half_width_95 > threshold;
}
bool significantly_below(const RepeatSummary& s, double threshold) {
  return s.has_error() && s.mean + s.half_width_95 < threshold;
}

nlohmann::json repeat_summary_json(const RepeatSummary& s) {
  nlohmann::json j = {{"n", s.n}, {"value", s.mean}, {"std_error", s.std_error}, {"sd", s.sd},
                      {"t_quantile_95", s.t_quantile}};
  if (s.has_error()) {
    j["ci95"] = {s.mean - s.half_width_95, s.mean + s.half_width_95};
    j["status"] = "ok";
  } else {
    j["ci95"] = nullptr;
    j["status"] = s.n == 1 ? "one repeat" : "no value";
  }
  return j;
}

nlohmann::json repeat_summary_json(const std::vector<double>& values) {
  return repeat_summary_json(summarise_repeats(values));
}

nlohmann::json resolution_limited_summary_json(const std::vector<double>& values, const std::vector<double>& widths) {
  if (values.size() != widths.size())
    throw std::invalid_argument("resolution_limited_summary_json: " + std::to_string(values.size()) + " values but " +
                                std::to_string(widths.size()) + " widths");
  std::vector<double> v, w;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) {
      if (!(std::isfinite(widths[i]) && widths[i] >= 0.0))
        throw std::invalid_argument("resolution_limited_summary_json: width " + std::to_string(widths[i]) +
                                    " of repeat " + std::to_string(i) + ", expected a finite width >= 0");
      v.push_back(values[i]);
      w.push_back(widths[i]);
    }
  const RepeatSummary s = summarise_repeats(v);
  nlohmann::json j = repeat_summary_json(s);
  const double width = w.empty() ? not_available : gsl_stats_mean(w.data(), 1, w.size());
  const double u_q = width / std::sqrt(12.0);  // a position uniform over one cell (GUM 4.3.7)
  j["resolution_m"] = width;
  j["resolution_std_uncertainty"] = u_q;
  j["repeat_std_error"] = s.std_error;
  if (!s.has_error()) {
    j["effective_dof"] = nullptr;
    return j;
  }
  const double u = std::hypot(s.std_error, u_q);
  // Welch-Satterthwaite: nu_eff = u^4 / (u_repeat^4 / (n - 1) + u_q^4 / infinity), truncated (GUM G.4.1); the
  // factor 1 + 1e-12 keeps a round-off below an integer from costing a whole degree of freedom.
  const double nu = s.std_error > 0.0
                        ? std::floor(std::pow(u / s.std_error, 4) * static_cast<double>(s.n - 1) * (1.0 + 1e-12))
                        : HUGE_VAL;
  const double t = std::isfinite(nu) ? gsl_cdf_tdist_Pinv(0.975, nu) : gsl_cdf_ugaussian_Pinv(0.975);
  j["std_error"] = u;
  j["t_quantile_95"] = t;
  j["effective_dof"] = std::isfinite(nu) ? nlohmann::json(nu) : nlohmann::json(nullptr);
  j["ci95"] = {s.mean - t * u, s.mean + t * u};
  j["uncertainty"] = "sqrt(repeat s.e.^2 + resolution^2/12): the repeats' scatter and the grid the value is read on";
  return j;
}

}  // namespace janssen::fit
