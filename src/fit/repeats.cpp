#include "repeats.hpp"

#include <cmath>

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

}  // namespace janssen::fit
