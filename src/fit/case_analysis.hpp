// One case of the study: all repeats (run files) of one parameter set. Fits every model to the bottom-gauged
// curve and to the internal slab profile of each repeat and of the pooled repeats, fits k(s), and
// summarises the repeats (mean and standard deviation). The result is the case JSON (docs/fit.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit.hpp"
#include "run_file.hpp"

namespace janssen::fit {

inline constexpr const char* case_schema = "janssen-fit/case/1";
inline constexpr double default_min_profile_depth_d = 2.0;  // particle diameters
// The fewest points of a fitted curve (--min-points' default and its least value): the modified models' free
// parameters (l, lambda; and gamma with --density free) and the degrees of freedom left for the scatter and the
// profile-likelihood interval of l, whose threshold F(1, n - p; 0.95) is 10.1 at n - p = 3, 18.5 at 2 and 161 at 1
// (docs/fit.md). A slab profile that keeps fewer slabs deeper than --min-profile-depth below its measured surface
// is not fitted: its stress fits are "not resolved", with the slabs kept and this minimum named (fits_json). The
// study's config check (study/rules/common.smk, check_slab_counts) reads this constant and
// default_min_profile_depth_d from this file, so that the study and the fitter count with the same numbers.
inline constexpr std::size_t default_min_points = 5;

struct CaseSettings {
  std::string assignment = "branch";
  DensityMode density = DensityMode::Fixed;
  SaturationCriterion saturation;
  Criterion criterion = Criterion::AICc;
  double selection_threshold = 2.0;
  std::size_t min_points = default_min_points;  // fewest points of any fitted curve
  // Slabs with depth <= this [m] are left out of the profile, k(s) and slab analyses. NaN (the default)
  // means two particle diameters: the top slabs, where sigma_zz -> 0 and the ratios are noise over noise.
  double min_profile_depth_m = not_available;
  int max_iterations = 1000;         // per fit; a fit that needs more is reported as not converged
};

struct CaseResult {
  nlohmann::json json;
  std::vector<std::string> unconverged;  // one line per fit that did not converge
};

// Throws InputError when the repeats disagree on geometry or friction, or a curve has too few points.
CaseResult analyse_case(const std::string& name, const std::vector<RunData>& runs, const CaseSettings& settings);

// The case's over_repeats (docs/fit.md "Case JSON"): per source, model and estimate the mean and sd over the
// repeats that give a value; a repeat whose lambda is not usable gives none for sigma_sat, lambda and k, which
// count the repeats that do (repeats_lambda_usable) and are "not resolved" where none does.
nlohmann::json over_repeats_json(const nlohmann::json& repeats);

// The case summary S (docs/fit.md "Case summary") of the quantity at JSON pointer `pointer` of each
// repeat: mean +- sd/sqrt(n) over the repeats; "not resolved" (value null) unless every repeat gives a value.
nlohmann::json summary_over_repeats(const nlohmann::json& repeats, const std::string& pointer);

// summary_over_repeats of a quantity each repeat reads on a grid, `width_pointer` its interval's width in the same
// unit: resolution_limited_summary_json (repeats.hpp) where every repeat gives a value, else as summary_over_repeats.
nlohmann::json grid_summary_over_repeats(const nlohmann::json& repeats, const std::string& pointer,
                                         const std::string& width_pointer);

// One stress fit as the case file holds it (repeats/<i>/fits/<source>/<model>; docs/fit.md).
nlohmann::json stress_fit_json(const StressFit& f);

// The case summary of l where it lies on a measured depth in most repeats (docs/fit.md "l at a measured depth"):
// `scatter`, the repeats' S of l at <base>/estimates/hydrostatic_depth_m/value, with its mean kept, its errors null,
// its ci95 the hull of the repeats' profile-likelihood 95 % intervals (lowest lower end to highest upper end; an end
// that did not close is l's bound, and ci95_ends says so) and the status "at a measured depth". A `scatter` without
// a value (not resolved, no value) is returned as it is.
nlohmann::json pinned_depth_summary(const nlohmann::json& repeats, const std::string& base, const nlohmann::json& scatter);

// The case summary of one stress-curve source ("bottom" or "profile"): per model, sigma_sat, lambda, k and the
// weight density over the repeats; sigma_sat, lambda and k not resolved unless every repeat's fit gives lambda
// (StressFit::lambda_usable), and lambda and k not unless the repeats' interval of lambda excludes 0 besides.
nlohmann::json stress_source_summary(const nlohmann::json& repeats, const std::string& source);

// The case summary of one stress ratio's k(s) fits, `ratio` in k_mean, k_rr, k_wall: k_inf, k_0, ell and
// k_drop as the means of every repeat's estimates where the repeats resolve the decay (all usable, their
// interval of ell excludes 0 and lies in the profile); k_inf alone where every decay is at the slab bound.
nlohmann::json stress_ratio_summary(const nlohmann::json& repeats, const std::string& ratio);

// The paired difference a - b of two estimates of one quantity of a case (docs/fit.md "Paired differences"):
// `a` and `b` are the two estimates' case summaries S, each the mean over the repeats of the per-repeat value at
// JSON pointer `a_pointer` (`b_pointer`) of each repeat; the difference is the S of the per-repeat differences
// a_i - b_i (mean +- sd/sqrt(n)), so that the noise the two estimates share in each repeat cancels. Not resolved
// (value null, with `reason`) unless both S are resolved ("ok" or "one repeat": then every repeat gives both).
// `of` names the two estimates (`a_name`, `b_name`). Throws std::logic_error where an S is not the mean of the
// per-repeat values at its pointer (the difference would then not be the difference of the case's values).
nlohmann::json paired_difference_summary(const nlohmann::json& repeats, const nlohmann::json& a, const std::string& a_pointer,
                                         const std::string& a_name, const nlohmann::json& b, const std::string& b_pointer,
                                         const std::string& b_name);

// The case's paired differences of the bottom curve's estimates (summary/paired_differences): sigma_sat of Janssen
// minus the preferred model's, of Janssen minus the measured plateau, of the preferred model minus the plateau, and
// lambda of Janssen minus the preferred model's, and the k of the bottom fit, D/(4 mu_w lambda), minus the k measured
// at the wall. `bottom` is stress_source_summary(repeats, "bottom"), `plateau` the case's
// summary/saturation_model_free/plateau_stress_Pa, `stress_ratios` the case's summary/stress_ratios.
nlohmann::json paired_differences_summary(const nlohmann::json& repeats, const nlohmann::json& bottom,
                                          const nlohmann::json& plateau, const nlohmann::json& stress_ratios);

// The overshoot verdict of a case from the repeat summary S of its largest M_app/M_fill: "detected" when the
// 95 % interval lies above 1 + overshoot_tolerance, "not detected" when below, else (or one repeat) "not resolved".
std::string overshoot_verdict(const nlohmann::json& max_apparent_over_fill_mass);

// The case's measured plateau (docs/fit.md "The measured plateau") from its repeats and the repeat summary S of
// their last-third gain: resolved where the gain's 95 % interval (one repeat: its gain) lies below
// plateau_gain_threshold, judged on the interval's upper end.
nlohmann::json plateau_summary(const nlohmann::json& repeats, const nlohmann::json& last_third_gain);

// Bottom against internal stress at matched depth (docs/fit.md "Analyses"), per batch over the repeats: the mean
// difference, its 95 % interval, and whether it agrees (the interval contains 0; n >= 2). Exposed for the tests.
nlohmann::json bottom_vs_internal_summary(const nlohmann::json& repeats);

// The plain-text summary janssen-fit case prints after writing the case file at `path` (docs/fit.md "What case
// prints"): per repeat (file, seed) the bottom curve's Janssen sigma_sat [Pa] and lambda [d] with the fit's own
// standard errors and the preferred model; then the case's S of the bottom Janssen and preferred-model sigma_sat and
// lambda as summary/bottom holds them ("not resolved" with the reason the JSON gives or implies); then the path.
// Every number is the JSON's, formatted to 6 significant digits (lambda divided by geometry/particle_diameter_m).
std::string case_summary_text(const nlohmann::json& case_json, const std::string& path);

// JSON number, or NaN for null (nlohmann writes NaN as null).
double number_or_nan(const nlohmann::json& j);

}  // namespace janssen::fit
