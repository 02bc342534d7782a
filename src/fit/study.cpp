#include "study.hpp"

#include <algorithm>
#include <iterator>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include "analyses.hpp"
#include "case_analysis.hpp"
#include "repeats.hpp"
#include "fit.hpp"
#include "latex.hpp"
#include "run_file.hpp"

namespace janssen::fit {

using nlohmann::json;

CaseFile read_case_file(const std::string& path) {
  // A directory opened as a stream throws std::ios_base::failure when read, which escaped main: `janssen-fit
  // study --out DIR SOMEDIR` aborted with "terminate called after throwing ... Is a directory" (exit 134).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a case file (expected a case JSON written by janssen-fit case)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open case file");
  // A run file given to study was "not valid JSON (... last read: '\x89')": say what it is and what study reads.
  char signature[8] = {};
  in.read(signature, sizeof signature);
  if (in.gcount() == sizeof signature && std::string(signature, sizeof signature) == "\x89HDF\r\n\x1a\n")
    throw InputError(path + ": is an HDF5 file (a run file of dem run?), not a case file: janssen-fit study reads the " +
                     "case JSON files that janssen-fit case --name NAME --out DIR RUN.h5... writes (DIR/NAME.json)");
  in.clear();
  in.seekg(0);
  CaseFile c{path, {}};
  try {
    c.json = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  } catch (const std::ios_base::failure& e) {
    throw InputError(path + ": cannot read case file (" + e.what() + ")");
  }
  if (!c.json.is_object() || !c.json.contains("schema") || c.json.at("schema") != case_schema)
    throw InputError(path + ": not a janssen-fit case file (schema must be '" + std::string(case_schema) + "')");
  return c;
}

namespace {

const char* const sources[] = {"bottom", "profile"};
const char* const ratios[] = {"k_mean", "k_rr", "k_wall"};

// A value in a case file that knows where it is: every read of a case file goes through one, so that a missing
// key or a value of the wrong type is bad input naming the file and the JSON pointer (nlohmann's own exception,
// "key 'modified_slope' not found", aborted the study with neither). The file outlives it (analyse_study's cases).
class Field {
 public:
  Field() = default;
  explicit Field(const CaseFile& c) : json_(&c.json), file_(&c.path) {}

  // The member `key`; missing (or this not an object): bad input.
  Field at(const std::string& key) const {
    const std::string p = pointer_ + "/" + key;
    if (!json_->is_object() || !json_->contains(key)) throw InputError(*file_ + ": missing '" + p + "' in case file");
    return Field(json_->at(key), file_, p);
  }
  // The member at a JSON pointer below this one, e.g. "/geometry/diameter_m".
  Field at_pointer(const std::string& pointer) const {
    Field f = *this;
    for (std::size_t begin = 1; begin <= pointer.size();) {
      const std::size_t end = std::min(pointer.find('/', begin), pointer.size());
      f = f.at(pointer.substr(begin, end - begin));
      begin = end + 1;
    }
    return f;
  }
  // The member `key` of an object, or null where the object has none.
  Field member_or_null(const std::string& key) const {
    require(json_->is_object(), "an object");
    return json_->contains(key) ? at(key) : Field(null_json(), file_, pointer_ + "/" + key);
  }

  const json& raw() const { return *json_; }
  double number() const { return number_or_nan(*json_); }  // NaN for null (JSON has no NaN)
  double finite_number() const {
    require(json_->is_number() && std::isfinite(json_->get<double>()), "a finite number");
    return json_->get<double>();
  }
  std::size_t count() const {
    require(json_->is_number_integer() && json_->get<std::int64_t>() >= 0, "an integer >= 0");
    return json_->get<std::size_t>();
  }
  bool flag() const {
    require(json_->is_boolean(), "true or false");
    return json_->get<bool>();
  }
  std::string text() const {
    require(json_->is_string(), "a string");
    return json_->get<std::string>();
  }
  std::vector<double> numbers() const {
    std::vector<double> v;
    for (const Field& e : elements()) {
      e.require(e.json_->is_number(), "a number");
      v.push_back(e.json_->get<double>());
    }
    return v;
  }
  std::vector<Field> elements() const {
    require(json_->is_array(), "an array");
    std::vector<Field> out;
    for (std::size_t k = 0; k < json_->size(); ++k)
      out.push_back(Field((*json_)[k], file_, pointer_ + "/" + std::to_string(k)));
    return out;
  }
  // Throws InputError naming this value and what was expected when `ok` is false.
  void require(bool ok, const std::string& expected) const {
    if (!ok)
      throw InputError(*file_ + ": '" + pointer_ + "' in case file is " + json_->dump().substr(0, 80) + ", expected " +
                       expected);
  }

 private:
  Field(const json& j, const std::string* file, std::string pointer)
      : json_(&j), file_(file), pointer_(std::move(pointer)) {}
  static const json& null_json() {
    static const json null;
    return null;
  }
  static const std::string& no_file() {
    static const std::string none = "(no case file)";
    return none;
  }
  const json* json_ = &null_json();
  const std::string* file_ = &no_file();
  std::string pointer_;
};

Estimate estimate_of(const Field& e) {
  return {e.member_or_null("value").number(), e.member_or_null("std_error").number()};
}

// What the study uses of one case: pooled fits, repeat summaries and the geometry.
struct CaseRow {
  std::string name, letters;
  double diameter_m = 0, particle_diameter_m = 0, wall_friction = 0, packing_fraction = 0;
  Field packing_fraction_summary;  // /geometry/bulk_packing_fraction: S over the repeats
  std::size_t repeats = 0;
  Field fits;          // /pooled/fits (point estimates only, never reported with their errors)
  Field over_repeats;  // /over_repeats
  Field summary;       // /summary: the repeat-level results every table, macro and trend uses
  Field repeat_files;  // /repeats (the scaling collapse reads their profiles)
};

CaseRow row_of(const CaseFile& c) {
  CaseRow r;
  const Field root(c);
  auto at = [&](const std::string& pointer) { return root.at_pointer(pointer); };
  r.name = at("/case").text();
  try {
    r.letters = latex::letters_only(r.name);
  } catch (const std::invalid_argument& e) {
    throw InputError(c.path + ": " + e.what());
  }
  r.diameter_m = at("/geometry/diameter_m").finite_number();
  r.particle_diameter_m = at("/geometry/particle_diameter_m").finite_number();
  r.wall_friction = at("/geometry/wall_friction").finite_number();
  r.packing_fraction = at("/geometry/bulk_packing_fraction/mean").number();
  r.packing_fraction_summary = at("/geometry/bulk_packing_fraction");
  r.repeats = at("/over_repeats/n_repeats").count();
  // Touch the main fields so a truncated file fails here; every later read goes through Field as well.
  for (const char* s : sources)
    for (StressModel m : all_stress_models())
      for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"})
        estimate_of(at(std::string("/pooled/fits/") + s + "/" + model_key(m) + "/estimates/" + q));
  for (const char* k : ratios) estimate_of(at(std::string("/pooled/fits/stress_ratio/") + k + "/estimates/k_inf"));
  for (const char* s : sources)
    for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) at(std::string("/summary/") + s + "/janssen/" + q);
  for (const char* k : ratios) at(std::string("/summary/stress_ratio/") + k + "/k_inf");
  for (const char* q : {"apparent_mass", "saturation_model_free", "wall", "force_balance", "stress_ratios", "bottom_vs_internal",
                        "hydrostatic_extent"})
    at(std::string("/summary/") + q);
  r.fits = at("/pooled/fits");
  r.over_repeats = at("/over_repeats");
  r.summary = at("/summary");
  r.repeat_files = at("/repeats");
  return r;
}


// A repeat summary (repeats.hpp) as an Estimate: mean and sd/sqrt(n); NaN error with one repeat.
Estimate summary_estimate(const Field& s) { return estimate_of(s); }

std::string summary_status(const Field& s) {
  const Field status = s.member_or_null("status");
  return status.raw().is_null() ? "no value" : status.text();
}

// Repeats that resolve a value with no spread at all: status "ok" (n >= 2) and an sd, hence s.e., of exactly 0.
bool identical_repeats(const Field& s) {
  const Estimate e = summary_estimate(s);
  return summary_status(s) == "ok" && std::isfinite(e.value) && e.std_error == 0.0;
}

// A case's point of a trend: its repeat summary, with the repeats it came from (the error's degrees of freedom).
TrendPoint trend_point(const std::string& name, double x, const Field& s) {
  const Field n = s.member_or_null("n");
  return {name, x, summary_estimate(s), n.raw().is_null() ? 0 : n.count(), summary_status(s)};
}

// Why a case is left out of the preferred model's l lines (case_point): its preferred model has no l.
constexpr const char* janssen_preferred_reason = "preferred model Janssen's (no l)";

}  // namespace

// ---- trends ----
namespace {
// The 95 % two-sided quantile of a coefficient sum_i a_i y_i of the weighted line, where each y_i is a mean over
// n_i repeats with the standard error se_i estimated from those repeats (n_i - 1 degrees of freedom): Student's
// t with the Welch-Satterthwaite degrees of freedom nu = (sum v_i)^2 / sum v_i^2 / (n_i - 1), v_i = a_i^2 se_i^2
// (as docs/trade.md's shifts). The normal 1.96 used before treated the repeats' errors as known: with two
// cases of two repeats each the slope's "95 %" interval covered the truth 82 % of the time, 92 % with four
// cases of three (tests/fit/test_trends.cpp).
double welch_quantile(const std::vector<double>& a, const std::vector<double>& se, const std::vector<std::size_t>& n) {
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double v = a[i] * a[i] * se[i] * se[i];
    sum += v;
    sum_sq += v * v / static_cast<double>(n[i] - 1);
  }
  if (!(sum_sq > 0.0)) return gsl_cdf_ugaussian_Pinv(0.975);
  return gsl_cdf_tdist_Pinv(0.975, sum * sum / sum_sq);
}
}  // namespace

// Weighted straight line y = c0 + c1 x with weights 1/se^2 (gsl_fit_wlinear), se the repeat-level standard
// error of each case (sd/sqrt(n)). A case without one is left out and named with the reason in
// `cases_left_out` (and in `cases_without_uncertainty`): its value is null, never a 0 in the fit.
json weighted_line_json(const std::vector<TrendPoint>& points) {
  std::vector<double> x, y, w, se;
  std::vector<std::size_t> n;
  json used = json::array(), skipped = json::array(), left_out = json::array();
  for (const TrendPoint& p : points) {
    if (std::isfinite(p.y.value) && std::isfinite(p.y.std_error) && p.y.std_error > 0.0 && p.repeats >= 2) {
      x.push_back(p.x);
      y.push_back(p.y.value);
      se.push_back(p.y.std_error);
      w.push_back(1.0 / (p.y.std_error * p.y.std_error));
      n.push_back(p.repeats);
      used.push_back(p.case_name);
    } else {
      skipped.push_back(p.case_name);
      const std::string reason = p.status == "not resolved"          ? "not resolved"
                                 : p.status == "one repeat"          ? "one repeat (no error)"
                                 : p.status == "ok" && p.repeats < 2 ? "fewer than two repeats"
                                 : p.status == "ok"                  ? "no scatter over the repeats (error 0)"
                                 : p.status == "at a measured depth" ? "at a measured depth (no repeat error)"
                                 : p.status == janssen_preferred_reason ? janssen_preferred_reason
                                                                     : "no value";
      left_out.push_back({{"case", p.case_name}, {"reason", reason}});
    }
  }
  json out = {{"cases", used}, {"cases_without_uncertainty", skipped}, {"cases_left_out", left_out}, {"n_points", x.size()}};
  const std::set<double> distinct(x.begin(), x.end());
  if (distinct.size() < 2) return out;
  double c0, c1, cov00, cov01, cov11, chisq;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chisq);
  const std::size_t dof = x.size() - 2;
  // The weights' covariance assumes the errors are right. Where the cases scatter more than their errors
  // (chi^2/nu > 1) the errors are too small for this relation, and the covariance is scaled up by chi^2/nu
  // (Birge ratio squared); it is never scaled down, since the errors come from the repeats. With two cases
  // (nu = 0) nothing tests the errors, and the weights' covariance stands.
  const double reduced = dof > 0 ? chisq / static_cast<double>(dof) : not_available;
  const double scale = std::isfinite(reduced) ? std::max(1.0, reduced) : 1.0;
  // The coefficients' 95 % two-sided quantiles. Where the covariance was scaled by chi^2/nu the error is
  // estimated from the scatter of the points: Student's t with nu = points - 2. Where the weights' covariance
  // stands, the error is the repeats' and has their degrees of freedom (welch_quantile): slope =
  // sum_i a_i y_i with a_i = w_i (x_i - xbar)/Sxx, intercept = sum_i (w_i/S - xbar a_i) y_i (xbar, S, Sxx
  // weighted).
  double s = 0.0, sx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    s += w[i];
    sx += w[i] * x[i];
  }
  const double xbar = sx / s;
  double sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sxx += w[i] * (x[i] - xbar) * (x[i] - xbar);
  std::vector<double> a_slope, a_intercept;
  for (std::size_t i = 0; i < x.size(); ++i) {
    a_slope.push_back(w[i] * (x[i] - xbar) / sxx);
    a_intercept.push_back(w[i] / s - xbar * a_slope.back());
  }
  const double points_quantile = dof > 0 ? gsl_cdf_tdist_Pinv(0.975, static_cast<double>(dof)) : not_available;
  const double slope_quantile = scale > 1.0 ? points_quantile : welch_quantile(a_slope, se, n);
  const double intercept_quantile = scale > 1.0 ? points_quantile : welch_quantile(a_intercept, se, n);
  out["intercept"] = {{"value", c0}, {"std_error", std::sqrt(cov00 * scale)}, {"quantile_95", intercept_quantile}};
  out["slope"] = {{"value", c1}, {"std_error", std::sqrt(cov11 * scale)}, {"quantile_95", slope_quantile}};
  out["covariance_intercept_slope"] = cov01 * scale;
  out["covariance_scale"] = scale;
  out["chi2"] = chisq;
  out["dof"] = dof;
  out["reduced_chi2"] = reduced;
  return out;
}

namespace {

struct Trend {
  std::string source, relation, group_label, group_letters;
  json result;
  double particle_diameter_m = 1.0;  // the paper's length unit d: tables and macros give lengths in d
};

// Groups cases by a key (to 6 significant digits) and fits a repeat-level quantity against x(case) per group.
// The summary S a relation fits (Relation::estimate): under summary/<source>/ for a relative path, or the path itself
// under summary/ where it starts with '/' (a quantity of the case, not of one source's fits).
Field relation_estimate(const CaseRow& r, const std::string& source, const std::string& estimate) {
  if (!estimate.empty() && estimate.front() == '/') return r.summary.at_pointer(estimate);
  return r.summary.at(source).at_pointer("/" + estimate);
}

// The estimate of the case's preferred model's hydrostatic depth (preferred_depth_vs_*): l of summary/<source>/<preferred>
// where the preferred model is a modified one; a case whose preferred model is Janssen's has no l and is left out
// of the line with that reason (janssen_preferred_reason). l keeps every rule of its S: not resolved unless
// resolved in most repeats, and an l at a measured depth in most repeats has no repeat error (its interval is the
// hull of the profile intervals), so it is left out too (weighted_line_json).
constexpr const char* preferred_depth_estimate = "preferred_hydrostatic_depth_m";

TrendPoint case_point(const CaseRow& r, const std::string& source, const std::string& estimate, double x) {
  if (estimate != preferred_depth_estimate) return trend_point(r.name, x, relation_estimate(r, source, estimate));
  const Field named = r.summary.at(source).at("preferred");
  const std::string preferred = named.text();
  bool known = false;
  for (StressModel m : all_stress_models()) known = known || preferred == model_key(m);
  named.require(known, "a model key (janssen, modified_hydrostatic or modified_slope)");
  if (preferred == model_key(StressModel::Janssen)) return {r.name, x, {not_available, not_available}, 0, janssen_preferred_reason};
  return trend_point(r.name, x, r.summary.at(source).at(preferred).at("hydrostatic_depth_m"));
}

template <class Key, class X>
std::vector<Trend> trends_by(const std::vector<CaseRow>& rows, const std::string& relation, const std::string& estimate,
                             bool bottom_only, Key key, X x, const std::string& group_prefix) {
  std::vector<Trend> out;
  for (const char* source : sources) {
    if (bottom_only && std::string(source) != "bottom") continue;
    std::map<std::string, std::vector<TrendPoint>> groups;
    for (const CaseRow& r : rows)
      groups[latex::compact(key(r))].push_back(case_point(r, source, estimate, x(r)));
    for (const auto& [label, points] : groups) {
      // A group of cases at one x is no series (a friction case alone in its D/d group); a series whose cases
      // with errors span fewer than two x has no line, and is kept (without a slope) to say which cases were
      // left out and why (study.json trends_not_fitted).
      std::set<double> xs;
      for (const TrendPoint& p : points) xs.insert(p.x);
      if (xs.size() < 2) continue;
      out.push_back({source, relation, label, group_prefix + latex::letters_only(label), weighted_line_json(points),
                     rows.empty() ? 1.0 : rows.front().particle_diameter_m});
    }
  }
  return out;
}

// The relations: sigma_sat, lambda and k = D/(4 mu_w lambda) against D at fixed mu_w, and against the wall
// friction at fixed D/d. Janssen (docs/physics.md §5.1): sigma_sat = gamma D/(4 mu_w k) and lambda = D/(4 mu_w k),
// so both are linear in D and in 1/mu_w at constant k; lambda and k do not contain gamma = rho_p phi g, so a
// change of phi with D or mu cannot make their trends.
// The saturation stress has three estimates (docs/fit.md "Trends"): Janssen's gamma lambda, the case's preferred
// model's (summary/<source>/preferred_saturation_stress_Pa) and the measured plateau of the bottom curve
// (summary/saturation_model_free/plateau_stress_Pa); the claims (study/scripts/claims.py) ask whether a trend's
// verdict is the same for all three. The Janssen length has two: Janssen's and the preferred model's
// (summary/<source>/preferred_lambda_m, its exponential's decay length), whose trends the claims judge alike.
struct Relation {
  const char* key;
  const char* quantity;  // what is fitted: saturation_stress_Pa, lambda_m or janssen_k (its unit)
  const char* estimate;  // the summary S fitted: under summary/<source>/, or under summary/ when it starts with '/'
  const char* macro;
  const char* y_tex;      // the table's y
  bool against_diameter;  // else against the wall friction (1/mu_w, or mu_w for k)
  bool inverse_friction;
  bool bottom_only;       // the plateau is the bottom curve's; the preferred model's trends only the claims use
  // A paired difference of two estimates (summary/paired_differences, docs/fit.md "Paired differences"): its slope is
  // the difference of the two estimates' slopes with the error of the pair, for the claims' slope-size comparison
  // (claims.py slope_sizes_text); in study.json only, not in the trend table or the macros.
  bool paired = false;
  // In study.json only as well, but no paired difference: the preferred model's l (the claims' sentence on where
  // that model carries the friction, claims.py friction_carrier_sentence).
  bool study_only = false;
};
const Relation relations[] = {
    {"saturation_stress_vs_diameter", "saturation_stress_Pa", "janssen/saturation_stress_Pa", "SatStressVsDiameter",
     "\\sigma_\\mathrm{sat}", true, false, false},
    {"saturation_stress_vs_inverse_wall_friction", "saturation_stress_Pa", "janssen/saturation_stress_Pa",
     "SatStressVsInverseFriction", "\\sigma_\\mathrm{sat}", false, true, false},
    {"lambda_vs_diameter", "lambda_m", "janssen/lambda_m", "LambdaVsDiameter", "\\lambda/d", true, false, false},
    {"lambda_vs_inverse_wall_friction", "lambda_m", "janssen/lambda_m", "LambdaVsInverseFriction", "\\lambda/d", false,
     true, false},
    {"janssen_k_vs_diameter", "janssen_k", "janssen/janssen_k", "KVsDiameter", "k", true, false, false},
    {"janssen_k_vs_wall_friction", "janssen_k", "janssen/janssen_k", "KVsFriction", "k", false, false, false},
    {"preferred_saturation_stress_vs_diameter", "saturation_stress_Pa", "preferred_saturation_stress_Pa",
     "PreferredSatStressVsDiameter", "\\sigma_\\mathrm{sat}^\\mathrm{pref}", true, false, true},
    {"preferred_saturation_stress_vs_inverse_wall_friction", "saturation_stress_Pa", "preferred_saturation_stress_Pa",
     "PreferredSatStressVsInverseFriction", "\\sigma_\\mathrm{sat}^\\mathrm{pref}", false, true, true},
    {"preferred_lambda_vs_diameter", "lambda_m", "preferred_lambda_m", "PreferredLambdaVsDiameter",
     "\\lambda^\\mathrm{pref}/d", true, false, true},
    {"preferred_lambda_vs_inverse_wall_friction", "lambda_m", "preferred_lambda_m", "PreferredLambdaVsInverseFriction",
     "\\lambda^\\mathrm{pref}/d", false, true, true},
    {"plateau_stress_vs_diameter", "saturation_stress_Pa", "/saturation_model_free/plateau_stress_Pa",
     "PlateauStressVsDiameter", "\\sigma_\\mathrm{plateau}", true, false, true},
    {"plateau_stress_vs_inverse_wall_friction", "saturation_stress_Pa", "/saturation_model_free/plateau_stress_Pa",
     "PlateauStressVsInverseFriction", "\\sigma_\\mathrm{plateau}", false, true, true},
    // The paired differences, a - b per repeat, of the estimates above (Janssen's, the preferred model's, the plateau).
    {"saturation_stress_janssen_minus_preferred_vs_diameter", "saturation_stress_Pa",
     "/paired_differences/saturation_stress_janssen_minus_preferred_Pa", "SatStressJanssenMinusPreferredVsDiameter",
     "\\sigma_\\mathrm{sat}-\\sigma_\\mathrm{sat}^\\mathrm{pref}", true, false, true, true},
    {"saturation_stress_janssen_minus_preferred_vs_inverse_wall_friction", "saturation_stress_Pa",
     "/paired_differences/saturation_stress_janssen_minus_preferred_Pa",
     "SatStressJanssenMinusPreferredVsInverseFriction", "\\sigma_\\mathrm{sat}-\\sigma_\\mathrm{sat}^\\mathrm{pref}",
     false, true, true, true},
    {"saturation_stress_janssen_minus_plateau_vs_diameter", "saturation_stress_Pa",
     "/paired_differences/saturation_stress_janssen_minus_plateau_Pa", "SatStressJanssenMinusPlateauVsDiameter",
     "\\sigma_\\mathrm{sat}-\\sigma_\\mathrm{plateau}", true, false, true, true},
    {"saturation_stress_janssen_minus_plateau_vs_inverse_wall_friction", "saturation_stress_Pa",
     "/paired_differences/saturation_stress_janssen_minus_plateau_Pa", "SatStressJanssenMinusPlateauVsInverseFriction",
     "\\sigma_\\mathrm{sat}-\\sigma_\\mathrm{plateau}", false, true, true, true},
    {"saturation_stress_preferred_minus_plateau_vs_diameter", "saturation_stress_Pa",
     "/paired_differences/saturation_stress_preferred_minus_plateau_Pa", "SatStressPreferredMinusPlateauVsDiameter",
     "\\sigma_\\mathrm{sat}^\\mathrm{pref}-\\sigma_\\mathrm{plateau}", true, false, true, true},
    {"saturation_stress_preferred_minus_plateau_vs_inverse_wall_friction", "saturation_stress_Pa",
     "/paired_differences/saturation_stress_preferred_minus_plateau_Pa",
     "SatStressPreferredMinusPlateauVsInverseFriction", "\\sigma_\\mathrm{sat}^\\mathrm{pref}-\\sigma_\\mathrm{plateau}",
     false, true, true, true},
    {"lambda_janssen_minus_preferred_vs_diameter", "lambda_m", "/paired_differences/lambda_janssen_minus_preferred_m",
     "LambdaJanssenMinusPreferredVsDiameter", "(\\lambda-\\lambda^\\mathrm{pref})/d", true, false, true, true},
    {"lambda_janssen_minus_preferred_vs_inverse_wall_friction", "lambda_m",
     "/paired_differences/lambda_janssen_minus_preferred_m", "LambdaJanssenMinusPreferredVsInverseFriction",
     "(\\lambda-\\lambda^\\mathrm{pref})/d", false, true, true, true},
    // The hydrostatic depth l of the case's preferred model where it is a modified one (case_point): in the
    // continuous-slope reading sigma_sat = gamma (l + lambda), so a friction or a diameter can move sigma_sat
    // through l at a constant lambda (docs/physics.md §5.2); these lines say whether it does.
    {"preferred_depth_vs_diameter", "hydrostatic_depth_m", preferred_depth_estimate, "PreferredDepthVsDiameter",
     "l^\\mathrm{pref}/d", true, false, true, false, true},
    {"preferred_depth_vs_inverse_wall_friction", "hydrostatic_depth_m", preferred_depth_estimate,
     "PreferredDepthVsInverseFriction", "l^\\mathrm{pref}/d", false, true, true, false, true},
};

bool only_in_study_json(const Relation& r) { return r.paired || r.study_only; }

const Relation& relation_named(const std::string& key) {
  for (const Relation& r : relations)
    if (key == r.key) return r;
  throw std::logic_error("unknown relation " + key);
}

std::vector<Trend> all_trends(const std::vector<CaseRow>& rows) {
  auto d_in_particles = [](const CaseRow& r) { return r.diameter_m / r.particle_diameter_m; };
  auto friction = [](const CaseRow& r) { return r.wall_friction; };
  std::vector<Trend> trends;
  for (const Relation& rel : relations) {
    std::vector<Trend> t;
    if (rel.against_diameter)
      t = trends_by(rows, rel.key, rel.estimate, rel.bottom_only, friction, [](const CaseRow& r) { return r.diameter_m; },
                    "Mu");
    else if (rel.inverse_friction)
      t = trends_by(rows, rel.key, rel.estimate, rel.bottom_only, d_in_particles,
                    [](const CaseRow& r) { return 1.0 / r.wall_friction; }, "D");
    else
      t = trends_by(rows, rel.key, rel.estimate, rel.bottom_only, d_in_particles, friction, "D");
    trends.insert(trends.end(), t.begin(), t.end());
  }
  return trends;
}

// ---- macros ----
std::string capitalised(const std::string& source) { return latex::letters_only(source); }

const char* model_macro_name(StressModel m) {
  switch (m) {
    case StressModel::Janssen: return "Janssen";
    case StressModel::ModifiedHydrostatic: return "ModHydro";
    case StressModel::ModifiedSlope: return "ModSlope";
  }
  return "";
}

const char* model_text(const std::string& key) {
  if (key == "modified_hydrostatic") return "modified Janssen (hydrostatic top)";
  if (key == "modified_slope") return "modified Janssen (continuous slope)";
  return "Janssen";
}


// An l at a measured depth in most repeats (case_analysis.hpp pinned_depth_summary): its mean and the hull of the
// repeats' profile-likelihood intervals, "v\,[lo,\,hi]" (math, without the $), scaled.
// The hull alone, "[lo,\,hi]" (math, without the $), scaled; empty where the S has no two-number ci95.
std::string hull_text(const Field& s, double scale) {
  const Field ci = s.member_or_null("ci95");
  if (ci.raw().is_null() || !ci.raw().is_array() || ci.raw().size() != 2) return "";
  return "[" + latex::significant(number_or_nan(ci.raw()[0]) * scale, 3) + ",\\," +
         latex::significant(number_or_nan(ci.raw()[1]) * scale, 3) + "]";
}

std::string value_and_hull(const Field& s, double scale) {
  const std::string v = latex::significant(summary_estimate(s).value * scale, 3), hull = hull_text(s, scale);
  return hull.empty() ? v : v + "\\," + hull;
}

// The mark of an l at a measured depth in the tables (the table's footnote, pinned_footnote, says what it is).
constexpr const char* pinned_mark = "^\\ddagger";

// A repeat summary as three macros <prefix><suffix>, <prefix>Err<suffix>, <prefix>PM<suffix>, scaled by
// `scale` (1/d for lengths in particle diameters). Status "ok": value, s.e. (sd/sqrt(n)), v \pm e.
// "one repeat": the value, and "n/a (one repeat)" for the error. "not resolved" and "no value": words.
// Repeats that all give the same value (sd 0: a fraction of wall contacts at the Coulomb limit that is 0 in every
// repeat) have no spread to round to: the value, "0 (identical repeats)" and "v (the same in all n repeats)";
// plus_minus read "0 (s.e.\ n/a)" there, as if an error were missing.
void add_summary_macros(latex::MacroFile& m, const std::string& prefix, const std::string& suffix, const Field& s,
                        double scale = 1.0) {
  const std::string status = summary_status(s);
  const Estimate e = summary_estimate(s);
  if (status == "ok" && identical_repeats(s)) {
    const std::string v = latex::significant(e.value * scale, 3);
    m.add(prefix + suffix, v);
    m.add(prefix + "Err" + suffix, "0 (identical repeats)");
    m.add(prefix + "PM" + suffix, "\\ensuremath{" + v + "}~(the same in all " + std::to_string(s.at("n").count()) +
                                      " repeats)");
  } else if (status == "ok") {
    m.add_with_error(prefix, suffix, e.value * scale, e.std_error * scale);
  } else if (status == "at a measured depth") {  // no sd/sqrt(n): the hull of the repeats' profile intervals
    m.add(prefix + suffix, latex::significant(e.value * scale, 3));
    m.add(prefix + "Err" + suffix, "\\ensuremath{" + hull_text(s, scale) + "}~(at a measured depth)");
    m.add(prefix + "PM" + suffix, "\\ensuremath{" + value_and_hull(s, scale) + "}~(at a measured depth)");
  } else if (status == "one repeat") {
    const std::string v = latex::significant(e.value * scale, 3);
    m.add(prefix + suffix, v);
    m.add(prefix + "Err" + suffix, "n/a (one repeat)");
    m.add(prefix + "PM" + suffix, "\\ensuremath{" + v + "}~(one repeat)");
  } else {
    const std::string word = status == "not resolved" ? "not resolved" : latex::not_available("no estimate");
    m.add(prefix + suffix, word);
    m.add(prefix + "Err" + suffix, latex::not_available(status == "not resolved" ? "not resolved" : "no estimate"));
    m.add(prefix + "PM" + suffix, word);
  }
}

std::string count_of(const Field& count, std::size_t n) { return std::to_string(count.count()) + " of " + std::to_string(n); }

void add_case_macros(latex::MacroFile& m, const CaseRow& r) {
  const std::string suffix = "Case" + r.letters;
  const double d = r.particle_diameter_m;
  const Field& sum = r.summary;
  m.add("DiameterOverD" + suffix, latex::significant(r.diameter_m / d, 3));
  m.add("WallFriction" + suffix, latex::significant(r.wall_friction, 3));
  m.add("PackingFraction" + suffix, latex::significant(r.packing_fraction, 3));
  m.add("Repeats" + suffix, std::to_string(r.repeats));
  for (const char* source : sources) {
    const std::string src = capitalised(source);
    for (StressModel model : all_stress_models()) {
      const Field f = sum.at(source).at(model_key(model));
      const std::string p = src + model_macro_name(model);
      add_summary_macros(m, p + "SatStress", suffix, f.at("saturation_stress_Pa"));
      add_summary_macros(m, p + "Lambda", suffix, f.at("lambda_m"), 1.0 / d);
      add_summary_macros(m, p + "K", suffix, f.at("janssen_k"));
      if (has_hydrostatic_depth(model)) {
        add_summary_macros(m, p + "Depth", suffix, f.at("hydrostatic_depth_m"), 1.0 / d);
        add_summary_macros(m, p + "DepthOverDiameter", suffix, f.at("hydrostatic_depth_m"), 1.0 / r.diameter_m);
        m.add(p + "DepthStatus" + suffix, f.at("hydrostatic_depth_status").text());
        m.add(p + "JustifiedRepeats" + suffix, count_of(f.at("repeats_justified"), r.repeats));
        m.add(p + "DepthResolvedRepeats" + suffix, count_of(f.at("repeats_resolved"), r.repeats));
        // Pooled criterion difference (a point estimate of the evidence; the verdicts count repeats).
        m.add(p + "DeltaIC" + suffix,
              latex::significant(r.fits.at(source).at("selection").at(model_key(model)).at("delta").number(), 3));
      }
      m.add(p + "Saturated" + suffix, f.at("repeats_saturated").count() * 2 > r.repeats ? "yes" : "no");
      m.add(p + "Extrapolated" + suffix, f.at("extrapolated").flag() ? "yes" : "no");
      // Mean and sd of the repeats' sigma_sat, where the summary resolves it (every repeat's lambda usable): there
      // over_repeats' mean is over every repeat. Elsewhere over_repeats averages only the usable repeats (a
      // selection, and none where no repeat's lambda is usable: before, the bound's gamma lambda, 3.5e6 Pa for
      // a hydrostatic fill, entered it), which the macros must not report.
      const Field rep = r.over_repeats.at(source).at(model_key(model)).at("saturation_stress_Pa");
      if (summary_status(f.at("saturation_stress_Pa")) == "not resolved") {
        m.add(p + "SatStressRepMean" + suffix, "not resolved");
        m.add(p + "SatStressRepSd" + suffix, "not resolved");
      } else {
        const auto [mean, sd] = latex::rounded(rep.at("mean").number(), rep.at("sd").number());
        m.add(p + "SatStressRepMean" + suffix, mean);
        m.add(p + "SatStressRepSd" + suffix, summary_status(rep) != "ok" ? "n/a (one repeat)"
                                             : rep.at("sd").number() == 0.0 ? "0 (identical repeats)" : sd);
      }
    }
    m.add(src + "PreferredModel" + suffix, model_text(sum.at(source).at("preferred").text()));
    add_summary_macros(m, src + "PreferredSatStress", suffix, sum.at(source).at("preferred_saturation_stress_Pa"));
    add_summary_macros(m, src + "PreferredLambda", suffix, sum.at(source).at("preferred_lambda_m"), 1.0 / d);
  }
  for (const char* ratio : ratios) {
    const Field f = sum.at("stress_ratio").at(ratio);
    const std::string p = capitalised(ratio);  // KMean, KRr, KWall
    add_summary_macros(m, p + "Inf", suffix, f.at("k_inf"));
    add_summary_macros(m, p + "Zero", suffix, f.at("k_0"));
    add_summary_macros(m, p + "DecayLength", suffix, f.at("decay_length_m"), 1.0 / d);
    m.add(p + "DecayStatus" + suffix, f.at("status").text());
  }
  const Field am = sum.at("apparent_mass");
  add_summary_macros(m, "ApparentMassFinalRatio", suffix, am.at("final_apparent_over_fill_mass"));
  add_summary_macros(m, "ApparentMassMaxRatio", suffix, am.at("max_apparent_over_fill_mass"));
  add_summary_macros(m, "ScreeningMass", suffix, am.at("screening_mass_kg"));
  add_summary_macros(m, "ScreeningMassOverFill", suffix, am.at("screening_mass_over_final_fill_mass"));
  m.add("Overshoot" + suffix, am.at("overshoot").text());
  m.add("OvershootRepeats" + suffix, count_of(am.at("repeats_with_overshoot"), r.repeats));
  add_summary_macros(m, "LastThirdGain", suffix, sum.at("saturation_model_free").at("last_third_gain"));
  // The measured plateau and the two fits' sigma_sat against it, in per cent (docs/fit.md "Analyses").
  add_summary_macros(m, "PlateauStress", suffix, sum.at("saturation_model_free").at("plateau_stress_Pa"));
  const Field est = sum.at("saturation_estimates");
  add_summary_macros(m, "JanssenOverPlateauPercent", suffix, est.at("janssen_over_plateau"), 100.0);
  add_summary_macros(m, "PreferredOverPlateauPercent", suffix, est.at("preferred_over_plateau"), 100.0);
  add_summary_macros(m, "Mobilisation", suffix, sum.at("wall").at("mean_mobilisation"));
  add_summary_macros(m, "CoulombFraction", suffix, sum.at("wall").at("coulomb_fraction"));
  add_summary_macros(m, "ForceBalanceResidual", suffix, sum.at("force_balance").at("relative_rms_residual"));
  const Field k = sum.at("stress_ratios");
  add_summary_macros(m, "KFromBottomFit", suffix, k.at("k_from_bottom_fit"));
  add_summary_macros(m, "KFromProfileFit", suffix, k.at("k_from_profile_fit"));
  add_summary_macros(m, "KWallMeasured", suffix, k.at("k_wall_measured"));
  add_summary_macros(m, "KFromWallShear", suffix, k.at("k_from_wall_shear"));
  const Field bi = sum.at("bottom_vs_internal");
  m.add("BottomInternalAgree" + suffix, count_of(bi.at("n_agree"), bi.at("n_matched").count()));
  const Field he = sum.at("hydrostatic_extent");
  add_summary_macros(m, "HydrostaticExtent", suffix, he.at("extent_m"), 1.0 / d);  // in d
  add_summary_macros(m, "HydrostaticExtentOverLambda", suffix, he.at("extent_over_janssen_lambda"));
}

// The paper gives lengths in particle diameters d (the figures' axes are D/d and lambda/d), while study.json
// keeps SI. A trend's coefficients in those units: x = D/d multiplies the slope by d; y = lambda/d divides
// both coefficients by d.
struct DisplayScale {
  double intercept, slope;
};
DisplayScale display_scale(const Trend& t) {
  const Relation& rel = relation_named(t.relation);
  const double d = t.particle_diameter_m;
  const std::string q = rel.quantity;
  const double y = q == "lambda_m" || q == "hydrostatic_depth_m" ? 1.0 / d : 1.0;
  return {y, y * (rel.against_diameter ? d : 1.0)};
}

// chi^2/nu of a trend, or why there is none (a line through two points has no degree of freedom left).
std::string reduced_chi2_text(const json& result) {
  const double chi2 = number_or_nan(result.value("reduced_chi2", json()));
  if (std::isfinite(chi2)) return latex::significant(chi2, 3);
  return latex::not_available(result.value("dof", 0) == 0 ? "no degree of freedom" : "not finite");
}

void add_trend_macros(latex::MacroFile& m, const Trend& t) {
  const std::string prefix = "Trend" + capitalised(t.source) + relation_named(t.relation).macro;
  const std::string suffix = "Group" + t.group_letters;
  const DisplayScale scale = display_scale(t);
  for (const char* coeff : {"slope", "intercept"}) {
    const double f = std::string(coeff) == "slope" ? scale.slope : scale.intercept;
    const Estimate e{number_or_nan(t.result.at(coeff).at("value")), number_or_nan(t.result.at(coeff).at("std_error"))};
    m.add_with_error(prefix + capitalised(coeff), suffix, e.value * f, e.std_error * f);
  }
  m.add(prefix + "ReducedChiSq" + suffix, reduced_chi2_text(t.result));
  m.add(prefix + "Points" + suffix, std::to_string(t.result.at("n_points").get<std::size_t>()));
}

// ---- tables ----
std::string pm(const Estimate& e) { return latex::plus_minus(e.value, e.std_error); }

// A table cell of a repeat summary: $v \pm e$, $v$ (1) for one repeat, n.r. for not resolved, -- for none; an l at a
// measured depth in most repeats: $v\,[lo,\,hi]^\ddagger$ (value_and_hull), no sd/sqrt(n).
std::string cell(const Field& s, double scale = 1.0) {
  const std::string status = summary_status(s);
  const Estimate e = summary_estimate(s);
  // Identical repeats: their spread, 0, is the error ("v (s.e.\ n/a)" from pm() said it was missing).
  if (status == "ok" && identical_repeats(s)) return "\\ensuremath{" + latex::significant(e.value * scale, 3) + " \\pm 0}";
  if (status == "ok") return pm({e.value * scale, e.std_error * scale});
  if (status == "at a measured depth") return "\\ensuremath{" + value_and_hull(s, scale) + pinned_mark + "}";
  if (status == "one repeat") return latex::significant(e.value * scale, 3) + "\\,(1)";
  if (status == "not resolved") return "n.r.";
  return "--";
}

const char* table_note =
    "% Repeat-level results: mean over the n repeats +- sd/sqrt(n); (1) = one repeat, no error; n.r. = not resolved;\n"
    "% a dagger marks a sigma_sat more than 20 % above the largest measured stress (an extrapolation).\n";

// A case's configured D/d and mu_w in the tables, with the digits they were given: three significant digits printed
// D = 8 d and mu_w = 0.3 as "8.00" and "0.300" (Tables 5, 8 and 11 of the paper), beside Table 2's "8" and "0.3".
std::string configured(double value) { return latex::compact(value); }

std::string saturation_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Janssen fits of each repeat, summarised over repeats (janssen-fit study). sigma_sat in Pa, lambda in d.\n"
    << table_note << "\\begin{tabular}{lrrrr|rrr|rrr}\n\\hline\n"
    << "case & $D/d$ & $\\mu_w$ & $\\phi$ & $n$ & \\multicolumn{3}{c|}{bottom} & \\multicolumn{3}{c}{profile} \\\\\n"
    << " & & & & & $\\sigma_\\mathrm{sat}$ (Pa) & $\\lambda/d$ & $k$ & $\\sigma_\\mathrm{sat}$ (Pa) & $\\lambda/d$ & $k$ \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    t << latex::escape_text(r.name) << " & " << configured(r.diameter_m / r.particle_diameter_m) << " & "
      << configured(r.wall_friction) << " & " << latex::significant(r.packing_fraction, 3) << " & " << r.repeats;
    for (const char* source : sources) {
      const Field f = r.summary.at(source).at("janssen");
      // The dagger marks a value: a sigma_sat not resolved (n.r.) is no extrapolation of anything.
      const bool has_value = !f.at("saturation_stress_Pa").member_or_null("value").raw().is_null();
      t << " & " << cell(f.at("saturation_stress_Pa")) << (has_value && f.at("extrapolated").flag() ? "$^\\dagger$" : "")
        << " & "
        << cell(f.at("lambda_m"), 1.0 / r.particle_diameter_m) << " & " << cell(f.at("janssen_k"));
    }
    t << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

// The three estimates of the bottom saturation stress per case (docs/fit.md "The measured plateau"): Janssen's,
// the preferred model's (J, MH, MS) and the measured plateau with the upper end of the last-third gain's 95 %
// interval that decides whether it is resolved; the fits' sigma_sat over the plateau, minus one, in per cent.
std::string saturation_estimates_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Three estimates of the bottom saturation stress (janssen-fit study), Pa; the gain's upper 95 % bound and the\n"
    << "% fits' sigma_sat / plateau - 1 in per cent (repeat-level, paired by repeat).\n"
    << table_note << "\\begin{tabular}{lr|r|rrrr|rr}\n\\hline\n"
    << "case & $n$ & gain (\\%) & $\\sigma_\\mathrm{sat}^\\mathrm{J}$ & preferred & $\\sigma_\\mathrm{sat}^\\mathrm{pref}$ & "
    << "$\\sigma_\\mathrm{plateau}$ & J (\\%) & pref (\\%) \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    const Field b = r.summary.at("bottom");
    const Field p = r.summary.at("saturation_model_free").at("plateau_stress_Pa");
    const Field est = r.summary.at("saturation_estimates");
    const std::string preferred = b.at("preferred").text();
    const char* short_name = preferred == "modified_hydrostatic" ? "MH" : preferred == "modified_slope" ? "MS" : "J";
    const double gain_upper = p.at("gain_upper").number();
    t << latex::escape_text(r.name) << " & " << r.repeats << " & "
      << (std::isfinite(gain_upper) ? latex::significant(100.0 * gain_upper, 2) : std::string("--")) << " & "
      << cell(b.at("janssen").at("saturation_stress_Pa")) << " & " << short_name << " & "
      << cell(b.at("preferred_saturation_stress_Pa")) << " & " << cell(p) << " & "
      << cell(est.at("janssen_over_plateau"), 100.0) << " & " << cell(est.at("preferred_over_plateau"), 100.0)
      << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

std::string modified_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  bool any_pinned = false;
  t << "% Modified Janssen fits of each repeat (janssen-fit study): l and lambda in d, over repeats; l is given\n"
    << "% only where it is resolved (deeper than the first data point, l = 0 outside its 95 % profile-likelihood\n"
    << "% interval) in most repeats; a double dagger marks an l on a measured depth in most repeats (mean and the hull\n"
    << "% of the repeats' profile intervals, no s.e.);\n"
    << "% J = repeats in which the model beats Janssen by the criterion margin.\n"
    << table_note << "\\begin{tabular}{ll|rrr|rrr|l}\n\\hline\n"
    << "case & data & \\multicolumn{3}{c|}{hydrostatic top} & \\multicolumn{3}{c|}{continuous slope} & preferred \\\\\n"
    << " & & $l/d$ & $\\lambda/d$ & J & $l/d$ & $\\lambda/d$ & J & \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    for (const char* source : sources) {
      const Field sum = r.summary.at(source);
      t << latex::escape_text(r.name) << " & " << source;
      for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope}) {
        const Field f = sum.at(model_key(m));
        t << " & " << cell(f.at("hydrostatic_depth_m"), 1.0 / r.particle_diameter_m) << " & "
          << cell(f.at("lambda_m"), 1.0 / r.particle_diameter_m) << " & " << count_of(f.at("repeats_justified"), r.repeats);
      }
      t << " & " << model_text(sum.at("preferred").text()) << " \\\\\n";
      for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope})
        any_pinned = any_pinned || summary_status(sum.at(model_key(m)).at("hydrostatic_depth_m")) == "at a measured depth";
    }
  }
  t << "\\hline\n";
  // The mark's footnote, only where a cell carries it (docs/fit.md "l at a measured depth").
  if (any_pinned)
    t << "\\multicolumn{9}{l}{$" << pinned_mark << "$\\,$l$ at a measured depth: mean [hull of the repeats' profile "
      << "intervals]} \\\\\n";  // short: a wider line than the rows would shrink the whole table (the caption explains)
  t << "\\end{tabular}\n";
  return t.str();
}

std::string stress_ratio_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Fits of k(s) = k_inf + (k_0 - k_inf) exp(-s/ell) to each repeat (janssen-fit study); ell in d. A decay is\n"
    << "% resolved when ell lies between the slab height and the deepest slab and is > 2 s.e. from 0 in most repeats;\n"
    << "% otherwise k_0 and ell are n.r.; k_inf is n.r. unless most repeats give one (a resolved decay, or a decay\n"
    << "% shorter than a slab, whose plateau it is).\n"
    << table_note << "\\begin{tabular}{lrr|rrr|rrr|rrr}\n\\hline\n"
    << "case & $D/d$ & $\\mu_w$ & \\multicolumn{3}{c|}{$k_\\mathrm{mean}$} & \\multicolumn{3}{c|}{$k_{rr}$} & "
       "\\multicolumn{3}{c}{$k_\\mathrm{wall}$} \\\\\n"
    << " & & & $k_\\infty$ & $k_0$ & $\\ell/d$ & $k_\\infty$ & $k_0$ & $\\ell/d$ & $k_\\infty$ & $k_0$ & $\\ell/d$ \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    t << latex::escape_text(r.name) << " & " << configured(r.diameter_m / r.particle_diameter_m) << " & "
      << configured(r.wall_friction);
    for (const char* ratio : ratios) {
      const Field f = r.summary.at("stress_ratio").at(ratio);
      t << " & " << cell(f.at("k_inf")) << " & " << cell(f.at("k_0")) << " & "
        << cell(f.at("decay_length_m"), 1.0 / r.particle_diameter_m);
    }
    t << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

// The 95 % interval of a trend's intercept in the table's units, c0 +- quantile_95 se ("$[230, 290]$"), for the
// relations Janssen's law with a constant k makes proportional (sigma_sat and lambda: through the origin); "--"
// for k (its Janssen line is flat, not through the origin) and where the intercept has no error.
std::string intercept_interval_cell(const Trend& tr) {
  if (std::string(relation_named(tr.relation).quantity) == "janssen_k") return "--";
  const json& c = tr.result.at("intercept");
  const double f = display_scale(tr).intercept;
  const double v = number_or_nan(c.at("value")) * f, e = number_or_nan(c.at("std_error")) * f,
               q = number_or_nan(c.value("quantile_95", json()));
  if (!std::isfinite(v) || !std::isfinite(e) || !std::isfinite(q)) return "--";
  return "$[" + latex::significant(v - q * e, 3) + ", " + latex::significant(v + q * e, 3) + "]$";
}

std::string trend_table(const std::vector<Trend>& trends) {
  std::ostringstream t;
  t << "% Weighted linear fits y = c0 + c1 x across cases (janssen-fit study, gsl_fit_wlinear, weights 1/se^2 with\n"
    << "% se the repeat-level error of each case; covariance scaled by max(1, chi2/nu)). SI units: sigma_sat in Pa,\n"
    << "% lambda in m, D in m in study.json; here in particle diameters: x = D/d, lambda/d.\n"
    << "% c0 (95 %): the intercept's 95 % interval, c0 +- quantile_95 se, for sigma_sat and lambda, which Janssen's law\n"
    << "% with a constant k puts through the origin (claims.py rule_proportional); -- for k, whose Janssen slope is 0.\n"
    << "\\begin{tabular}{lllrrrrr}\n\\hline\n"
    << "data & relation & group & $c_0$ & $c_0$ (95\\,\\%) & $c_1$ & $\\chi^2/\\nu$ & points \\\\\n\\hline\n";
  for (const Trend& tr : trends) {
    const Relation& rel = relation_named(tr.relation);
    if (only_in_study_json(rel)) continue;  // the claims' paired differences and l's lines (study.json only)
    const std::string y = rel.y_tex;
    const std::string x = rel.against_diameter ? "D/d" : rel.inverse_friction ? "1/\\mu_w" : "\\mu_w";
    const DisplayScale scale = display_scale(tr);
    const Estimate c0{number_or_nan(tr.result["intercept"]["value"]) * scale.intercept,
                      number_or_nan(tr.result["intercept"]["std_error"]) * scale.intercept};
    const Estimate c1{number_or_nan(tr.result["slope"]["value"]) * scale.slope,
                      number_or_nan(tr.result["slope"]["std_error"]) * scale.slope};
    t << tr.source << " & $" << y << "(" << x << ")$ & " << (rel.against_diameter ? "$\\mu_w = " : "$D/d = ")
      << tr.group_label << "$ & " << pm(c0) << " & " << intercept_interval_cell(tr) << " & " << pm(c1) << " & "
      << reduced_chi2_text(tr.result) << " & " << tr.result["n_points"].get<std::size_t>()
      << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

// The model-free analyses per case (docs/fit.md "Analyses").
std::string analyses_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Model-free analyses (janssen-fit study). M_app = bottom force / g, M_fill = mass filled, M_s = screening mass;\n"
    << "% gain = relative rise of the bottom stress over the last third of the fill; mobilisation = mean over slabs of\n"
    << "% tau_w/(mu_w p_w); Coulomb = fraction of wall contacts at the Coulomb limit; balance = rms residual of\n"
    << "% d sigma_zz/ds = rho_p phi g - 4 tau_w/D over rho_b g; s_h = hydrostatic extent (sigma_zz within the band\n"
    << "% below rho_b g s), in d and over the profile's Janssen lambda: the midpoint of the last slab within the band\n"
    << "% and the first below it, +- the repeats' s.e. combined with that slab spacing over sqrt(12) (docs/fit.md).\n"
    << table_note << "\\begin{tabular}{lr|rrrr|rrr|rr}\n\\hline\n"
    << "case & $n$ & $M_\\mathrm{app}/M_\\mathrm{fill}$ & max & $M_s/M_\\mathrm{fill}$ & gain & mobilisation & Coulomb & "
       "balance & $s_h/d$ & $s_h/\\lambda$ \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    const Field& s = r.summary;
    t << latex::escape_text(r.name) << " & " << r.repeats << " & "
      << cell(s.at("apparent_mass").at("final_apparent_over_fill_mass")) << " & "
      << cell(s.at("apparent_mass").at("max_apparent_over_fill_mass")) << " & "
      << cell(s.at("apparent_mass").at("screening_mass_over_final_fill_mass")) << " & "
      << cell(s.at("saturation_model_free").at("last_third_gain")) << " & " << cell(s.at("wall").at("mean_mobilisation"))
      << " & " << cell(s.at("wall").at("coulomb_fraction")) << " & "
      << cell(s.at("force_balance").at("relative_rms_residual")) << " & "
      << cell(s.at("hydrostatic_extent").at("extent_m"), 1.0 / r.particle_diameter_m) << " & "
      << cell(s.at("hydrostatic_extent").at("extent_over_janssen_lambda")) << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

// The seed paper's question: does the bottom fit predict the inside? Three stress ratios side by side.
std::string three_k_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Three stress ratios (janssen-fit study): D/(4 mu_w lambda) of the bottom and of the profile Janssen fits;\n"
    << "% k_wall = p_w/sigma_zz measured; tau_w/(mu_w sigma_zz), which needs no full mobilisation. Slab means below\n"
    << "% the excluded top, then over repeats.\n"
    << table_note << "\\begin{tabular}{lrr|rrrr}\n\\hline\n"
    << "case & $D/d$ & $\\mu_w$ & $k$ (bottom fit) & $k$ (profile fit) & $k_\\mathrm{wall}$ & "
       "$\\tau_w/(\\mu_w\\sigma_{zz})$ \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    const Field k = r.summary.at("stress_ratios");
    t << latex::escape_text(r.name) << " & " << configured(r.diameter_m / r.particle_diameter_m) << " & "
      << configured(r.wall_friction) << " & " << cell(k.at("k_from_bottom_fit")) << " & "
      << cell(k.at("k_from_profile_fit")) << " & " << cell(k.at("k_wall_measured")) << " & "
      << cell(k.at("k_from_wall_shear")) << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

// Scaling collapse across diameters at fixed mu_w: sigma_zz / (rho_b g D) against s / D. Janssen's law
// (docs/physics.md §5.1) in these variables is (lambda/D)(1 - exp(-(s/D)/(lambda/D))) with lambda/D = 1/(4 mu_w k),
// independent of D: the curves collapse when k does not depend on D. Each case's curve is the mean over its
// repeats, interpolated on a common grid of s/D; the spread is the sd across cases over their mean.
json scaling_collapse_json(const std::vector<CaseRow>& rows) {
  json out = json::array();
  std::map<std::string, std::vector<const CaseRow*>> groups;
  for (const CaseRow& r : rows) groups[latex::compact(r.wall_friction)].push_back(&r);
  for (const auto& [label, members] : groups) {
    std::set<double> diameters;
    for (const CaseRow* r : members) diameters.insert(r->diameter_m);
    if (diameters.size() < 2) continue;
    double lo = 0.0, hi = HUGE_VAL;
    for (const CaseRow* r : members)
      for (const Field& rep : r->repeat_files.elements()) {
        const auto x = rep.at("analyses").at("scaling").at("depth_over_diameter").numbers();
        if (x.size() < 2) continue;
        lo = std::max(lo, x.front());
        hi = std::min(hi, x.back());
      }
    if (!(hi > lo)) continue;
    constexpr int n_grid = 20;
    std::vector<double> grid;
    for (int k = 0; k < n_grid; ++k) grid.push_back(lo + (hi - lo) * k / (n_grid - 1));
    json curves = json::object(), names = json::array();
    std::vector<std::vector<double>> case_curves;
    for (const CaseRow* r : members) {
      std::vector<double> mean(grid.size(), 0.0);
      std::size_t used = 0;
      for (const Field& rep : r->repeat_files.elements()) {
        const Field scaling = rep.at("analyses").at("scaling");
        const auto x = scaling.at("depth_over_diameter").numbers();
        const Field y_field = scaling.at("sigma_zz_over_weight_density_diameter");
        const auto y = y_field.numbers();
        y_field.require(y.size() == x.size(), std::to_string(x.size()) + " numbers, as many as depth_over_diameter");
        if (x.size() < 2) continue;
        ++used;
        for (std::size_t k = 0; k < grid.size(); ++k) mean[k] += interpolate(x, y, grid[k], 1e-9);
      }
      if (used == 0) continue;
      for (double& v : mean) v /= static_cast<double>(used);
      curves[r->name] = mean;
      names.push_back(r->name);
      case_curves.push_back(mean);
    }
    std::vector<double> spread;
    double max_spread = 0.0, sum_spread = 0.0;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      std::vector<double> v;
      for (const auto& c : case_curves) v.push_back(c[k]);
      const RepeatSummary rs = summarise_repeats(v);
      const double rel = rs.sd / rs.mean;
      spread.push_back(rel);
      if (std::isfinite(rel)) {
        max_spread = std::max(max_spread, rel);
        sum_spread += rel;
      }
    }
    out.push_back({{"group", label},
                   {"wall_friction", members.front()->wall_friction},
                   {"cases", names},
                   {"depth_over_diameter", grid},
                   {"sigma_zz_over_weight_density_diameter", curves},
                   {"relative_spread", spread},
                   {"max_relative_spread", max_spread},
                   {"mean_relative_spread", sum_spread / static_cast<double>(grid.size())}});
  }
  return out;
}

// Per case in study.json: the repeat-level results under the keys older readers used (bottom/profile/<model>,
// stress_ratio/<ratio>), each estimate a repeat summary {value, std_error, n, ci95, status}; the pooled fits as
// point estimates under "pooled"; the whole case summary under "summary".
json case_summary_json(const CaseRow& r) {
  json s = {{"case", r.name},           {"macro_letters", r.letters},          {"diameter_m", r.diameter_m},
            {"wall_friction", r.wall_friction}, {"bulk_packing_fraction", r.packing_fraction}, {"repeats", r.repeats},
            {"particle_diameter_m", r.particle_diameter_m},
            {"bulk_packing_fraction_over_repeats", r.packing_fraction_summary.raw()}};
  for (const char* source : sources) {
    for (StressModel m : all_stress_models()) {
      const Field f = r.summary.at(source).at(model_key(m));
      json e = {{"saturation_stress_Pa", f.at("saturation_stress_Pa").raw()},
                {"lambda_m", f.at("lambda_m").raw()},
                {"janssen_k", f.at("janssen_k").raw()},
                {"saturated", f.at("repeats_saturated").count() * 2 > r.repeats},
                {"extrapolated", f.at("extrapolated").raw()}};
      if (has_hydrostatic_depth(m)) e["hydrostatic_depth_m"] = f.at("hydrostatic_depth_m").raw();
      s[source][model_key(m)] = e;
      // The pooled fit's point estimates, under the rule of the repeats' (stress_source_summary): sigma_sat,
      // lambda and k only where the pooled fit gives lambda as an estimate (lambda_usable), null otherwise, with
      // `lambda_status` saying which (the pooled slope fit of the paper profile's D8 bottom gave a lambda there).
      const Field pf = r.fits.at(source).at(model_key(m));
      const bool lambda_usable = pf.at("lambda_usable").flag();
      const Field p = pf.at("estimates");
      const auto point = [&](const char* q) { return lambda_usable ? p.at(q).at("value").raw() : json(nullptr); };
      s["pooled"][source][model_key(m)] = {{"saturation_stress_Pa", point("saturation_stress_Pa")},
                                           {"lambda_m", point("lambda_m")},
                                           {"janssen_k", point("janssen_k")},
                                           {"lambda_status", lambda_usable ? "usable" : "not resolved"}};
    }
    s[source]["preferred"] = r.summary.at(source).at("preferred").raw();
  }
  for (const char* ratio : ratios) {
    const Field f = r.summary.at("stress_ratio").at(ratio);
    s["stress_ratio"][ratio] = {{"k_inf", f.at("k_inf").raw()},
                                {"k_0", f.at("k_0").raw()},
                                {"decay_length_m", f.at("decay_length_m").raw()},
                                {"status", f.at("status").raw()}};
  }
  s["summary"] = r.summary.raw();
  return s;
}

}  // namespace

StudyOutput analyse_study(const std::vector<CaseFile>& cases, const std::set<std::string>& trend_exclude) {
  if (cases.empty()) throw InputError("study: no case files given");
  std::vector<CaseRow> rows;
  std::map<std::string, std::string> letters_to_file;
  // One case file given twice (under any spelling) was refused for a clash of its macro letters with itself.
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      if (same_file(cases[i].path, cases[j].path))
        throw InputError(cases[i].path + ": given twice (case files " + std::to_string(j + 1) + " and " +
                         std::to_string(i + 1) + " are " + cases[j].path + "); each case is given once");
    }
  for (const CaseFile& c : cases) {
    rows.push_back(row_of(c));
    const auto [it, fresh] = letters_to_file.emplace(rows.back().letters, c.path);
    if (!fresh)
      throw InputError(c.path + ": case '" + rows.back().name + "' gives the macro letters '" + rows.back().letters +
                       "' already used by " + it->second);
  }
  // One particle diameter d for the study: it is the unit of the tables', macros' and trends' lengths (D/d,
  // lambda/d), and the trends took the first case's d for every group, so a case of another d was grouped by its
  // own D/d but reported in the first case's unit without a word.
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double d0 = rows.front().particle_diameter_m, d = rows[i].particle_diameter_m;
    if (std::fabs(d - d0) > 1e-9 * std::max(std::fabs(d), std::fabs(d0)))
      throw InputError(cases[i].path + ": '/geometry/particle_diameter_m' is " + number_text(d) + " m, but " +
                       number_text(d0) + " m in " + cases.front().path +
                       "; the cases of one study must share the particle diameter d, the unit of its lengths");
  }
  for (const std::string& name : trend_exclude)
    if (std::none_of(rows.begin(), rows.end(), [&](const CaseRow& r) { return r.name == name; }))
      throw InputError("study: --trend-exclude names '" + name + "', which is not one of the cases given");
  std::vector<CaseRow> trend_rows;
  std::copy_if(rows.begin(), rows.end(), std::back_inserter(trend_rows),
               [&](const CaseRow& r) { return trend_exclude.count(r.name) == 0; });
  std::vector<Trend> trends, not_fitted;
  for (Trend& t : all_trends(trend_rows)) (t.result.contains("slope") ? trends : not_fitted).push_back(std::move(t));

  StudyOutput out;
  out.json["schema"] = study_schema;
  out.json["program_version"] = JANSSEN_VERSION_STRING;
  for (const CaseFile& c : cases) out.json["case_files"].push_back(c.path);
  for (const CaseRow& r : rows) out.json["cases"].push_back(case_summary_json(r));
  out.json["trends"] = json::array();
  for (const Trend& t : trends)
    out.json["trends"].push_back({{"source", t.source}, {"relation", t.relation}, {"group", t.group_label},
                                  {"macro_group", t.group_letters}, {"fit", t.result}});
  out.json["trends_not_fitted"] = json::array();
  for (const Trend& t : not_fitted)
    out.json["trends_not_fitted"].push_back({{"source", t.source}, {"relation", t.relation}, {"group", t.group_label},
                                             {"fit", t.result}});

  latex::MacroFile macros;
  macros.add("StudyCases", std::to_string(rows.size()));
  // The hydrostatic extent's band in per cent and Janssen's own extent in lambda (analyses.hpp).
  macros.add("HydrostaticBandPercent", latex::significant(100.0 * hydrostatic_band, 1));
  // The last-third gain below which a case's measured plateau is reported (analyses.hpp), in per cent.
  macros.add("PlateauGainThresholdPercent", latex::significant(100.0 * plateau_gain_threshold, 1));
  macros.add("JanssenHydrostaticExtentOverLambda", latex::significant(janssen_hydrostatic_extent_over_lambda(), 2));
  for (const CaseRow& r : rows) add_case_macros(macros, r);
  for (const Trend& t : trends)
    if (!only_in_study_json(relation_named(t.relation))) add_trend_macros(macros, t);
  out.tables["table-saturation.tex"] = saturation_table(rows);
  out.tables["table-modified.tex"] = modified_table(rows);
  out.tables["table-saturation-estimates.tex"] = saturation_estimates_table(rows);
  out.tables["table-stress-ratio.tex"] = stress_ratio_table(rows);
  out.tables["table-trends.tex"] = trend_table(trends);
  out.tables["table-analyses.tex"] = analyses_table(rows);
  out.tables["table-three-k.tex"] = three_k_table(rows);
  out.json["scaling_collapse"] = scaling_collapse_json(trend_rows);
  for (const json& c : out.json["scaling_collapse"]) {
    const std::string suffix = "GroupMu" + latex::letters_only(c.at("group").get<std::string>());
    macros.add("CollapseMaxSpread" + suffix, latex::significant(number_or_nan(c.at("max_relative_spread")), 2));
    macros.add("CollapseMeanSpread" + suffix, latex::significant(number_or_nan(c.at("mean_relative_spread")), 2));
    macros.add("CollapseCases" + suffix, std::to_string(c.at("cases").size()));
  }
  out.macros = macros.text(
      "Generated by janssen-fit study " + std::string(JANSSEN_VERSION_STRING) +
      "; do not edit.\nNaming scheme: docs/fit.md. Lengths lambda, l, ell are in particle diameters d, stresses in Pa.");
  return out;
}

}  // namespace janssen::fit
