// The study across cases: reads case JSON files (case_analysis.hpp), tabulates sigma_sat, lambda, k, l and
// k_inf per case, fits the trends sigma_sat(D) at fixed wall friction and sigma_sat(1/mu_w) at fixed D with
// weighted linear least squares (gsl_fit_wlinear, weights 1/se^2), and produces the study JSON, LaTeX
// tables and the LaTeX macro file (naming scheme: docs/fit.md).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit.hpp"

namespace janssen::fit {

inline constexpr const char* study_schema = "janssen-fit/study/1";

struct CaseFile {
  std::string path;
  nlohmann::json json;
};

// Reads and checks a case JSON; throws InputError naming the file and the problem.
CaseFile read_case_file(const std::string& path);

// One case's point of a trend (study.json `trends`): x, the case's repeat summary y (mean, sd/sqrt(n)), the
// number of repeats n behind it and the summary's status ("ok", "one repeat", "not resolved", "no value").
struct TrendPoint {
  std::string case_name;
  double x = 0.0;
  Estimate y;
  std::size_t repeats = 0;
  std::string status;
};

// The weighted straight line through the points with an error (weights 1/se^2), in the form of study.json's
// trend `fit` (docs/fit.md "Trends"): a point without an error is left out and named in `cases_left_out`
// with its reason; with fewer than two distinct x there is no slope.
nlohmann::json weighted_line_json(const std::vector<TrendPoint>& points);

struct StudyOutput {
  nlohmann::json json;
  std::string macros;                         // contents of macros.tex
  std::map<std::string, std::string> tables;  // file name -> LaTeX tabular
};

// Throws InputError for missing fields (naming the file and the JSON pointer) or clashing case names.
// Cases named in `trend_exclude` are tabulated and get their macros but are left out of the trends (e.g. a
// deeper fill of a case already in the series, which would count the same D and mu twice).
StudyOutput analyse_study(const std::vector<CaseFile>& cases, const std::set<std::string>& trend_exclude = {});

}  // namespace janssen::fit
