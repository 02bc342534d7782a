#include "case_analysis.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <gsl/gsl_statistics_double.h>

#include "analyses.hpp"
#include "repeats.hpp"

namespace janssen::fit {

using nlohmann::json;

double number_or_nan(const json& j) { return j.is_number() ? j.get<double>() : not_available; }

namespace {

json estimate_json(const Estimate& e) { return {{"value", e.value}, {"std_error", e.std_error}}; }

json statistics_json(const FitStatistics& s) {
  return {{"n_points", s.n_points},
          {"n_free_parameters", s.n_free_parameters},
          {"sum_squared_residuals", s.sum_squared_residuals},
          {"residual_variance", s.residual_variance},
          {"rms_residual", s.rms_residual},
          {"aic", s.aic},
          {"aicc", s.aicc},
          {"bic", s.bic}};
}

json solver_json(const SolverReport& r) {
  return {{"converged", r.converged}, {"covariance_ok", r.covariance_ok}, {"iterations", r.iterations},
          {"message", r.message}};
}

// One fit's word on its lambda, and with it on sigma_sat and k (docs/fit.md "Models": usable and determined lambda):
// "not resolved" where the fit does not give lambda as an estimate; the solver's numbers stay under `estimates`
// for diagnosis, and the case summary reports them only where every repeat's lambda is usable.
std::string lambda_status(const StressFit& f) { return f.lambda_usable ? "usable" : "not resolved"; }
// The deficit that determines lambda is twice the hydrostatic extent's band (fit.hpp min_hydrostatic_deficit).
static_assert(min_hydrostatic_deficit == 2.0 * hydrostatic_band);

// The profile-likelihood 95 % interval of one parameter (fit.hpp ProfileInterval; docs/fit.md). An end that does not
// close inside the bounds is null, with its status saying so.
json profile_interval_json(const ProfileInterval& p) {
  if (!p.computed) return {{"lower", nullptr}, {"upper", nullptr}, {"status", p.status}, {"method", profile_method}};
  return {{"lower", p.lower},
          {"upper", p.upper},
          {"lower_status", p.lower_status},
          {"upper_status", p.upper_status},
          {"bounds", {p.lower_bound, p.upper_bound}},
          {"connected", p.connected},
          {"profile_solves", p.evaluations},
          {"unconverged_solves", p.unconverged_solves},
          {"threshold", p.threshold},
          {"method", profile_method}};
}

}  // namespace

json stress_fit_json(const StressFit& f) {
  json free = json::array({"lambda_m"});
  if (has_hydrostatic_depth(f.model)) free.push_back("hydrostatic_depth_m");
  if (f.density == DensityMode::Free) free.push_back("weight_density_Pa_m");
  json estimates = {{"weight_density_Pa_m", estimate_json(f.weight_density_Pa_m)},
                    {"bulk_density_kg_m3", estimate_json(f.bulk_density_kg_m3)},
                    {"lambda_m", estimate_json(f.lambda_m)},
                    {"saturation_stress_Pa", estimate_json(f.saturation_stress_Pa)},
                    {"janssen_k", estimate_json(f.janssen_k)}};
  if (has_hydrostatic_depth(f.model)) estimates["hydrostatic_depth_m"] = estimate_json(f.hydrostatic_depth_m);
  json out = {{"model", model_key(f.model)},
          {"density", density_key(f.density)},
          {"free_parameters", free},
          {"solver", solver_json(f.solver)},
          {"estimates", estimates},
          {"statistics", statistics_json(f.statistics)},
          {"saturation",
           {{"max_depth_m", f.max_depth_m},
            {"depth_over_lambda", f.depth_over_lambda},
            {"lambda_relative_error", f.lambda_relative_error},
            {"saturated", f.saturated},
            {"max_measured_stress_Pa", f.max_measured_stress_Pa},
            {"extrapolated", f.extrapolated}}},
          {"first_depth_m", f.first_depth_m},
          {"hydrostatic_depth_resolved", f.hydrostatic_depth_resolved},
          {"lambda_usable", f.lambda_usable},
          {"hydrostatic_deficit", f.hydrostatic_deficit},
          {"lambda_determined", f.lambda_determined},
          {"lambda_status", lambda_status(f)}};
  if (has_hydrostatic_depth(f.model)) {
    out["hydrostatic_depth_beyond_two_se"] = f.hydrostatic_depth_beyond_two_se;  // the linearised rule, for reference
    out["profile_interval_95"] = {{"hydrostatic_depth_m", profile_interval_json(f.hydrostatic_depth_profile)}};
    // l on a measured depth (fit.hpp MeasuredDepthMatch; docs/fit.md "l at a measured depth").
    const MeasuredDepthMatch& at = f.hydrostatic_depth_match;
    out["hydrostatic_depth_at_measured_depth"] = at.at_measured_depth;
    out["hydrostatic_depth_nearest_measured_depth_m"] = at.nearest_depth_m;
    out["hydrostatic_depth_offset_over_spacing"] = at.offset_over_spacing;
  }
  return out;
}

namespace {

// An unresolved decay is reported as such: its k_0 and ell are null (they would be a number +- a huge
// error), and k_inf is kept only where the decay sits at the slab-height bound (then k_inf is the plateau
// below the top slab). The solver's numbers stay under raw_estimates for diagnosis, not for reporting.
json stress_ratio_fit_json(const StressRatioFit& f) {
  json estimates = {{"k_inf", estimate_json(f.k_inf)}, {"k_0", estimate_json(f.k_0)},
                    {"decay_length_m", estimate_json(f.decay_length_m)}};
  json reported = estimates;
  if (!f.decay_resolved) {
    reported["k_0"] = {{"value", nullptr}, {"std_error", nullptr}};
    reported["decay_length_m"] = {{"value", nullptr}, {"std_error", nullptr}};
    if (!f.decay_at_lower_bound) reported["k_inf"] = {{"value", nullptr}, {"std_error", nullptr}};
  }
  const double aicc_exp = f.statistics.aicc, aicc_line = f.line_statistics.aicc;
  return {{"model", "k_inf + (k_0 - k_inf) exp(-s / decay_length)"},
          {"solver", solver_json(f.solver)},
          {"status", f.decay_resolved ? "resolved" : "not resolved"},
          {"estimates", reported},
          {"raw_estimates", estimates},
          {"decay_length_bound_m", f.decay_length_bound_m},
          {"decay_resolved", f.decay_resolved},
          {"decay_at_lower_bound", f.decay_at_lower_bound},
          {"k_inf_at_bound", f.k_inf_at_bound},
          {"max_depth_m", f.max_depth_m},
          {"statistics", statistics_json(f.statistics)},
          {"line", {{"slope_per_m", f.line_slope}, {"statistics", statistics_json(f.line_statistics)}}},
          {"exponential_better_than_line", aicc_exp < aicc_line}};  // false when either is NaN
}

// A stress-ratio curve too short to fit (fits_json): the shape of a fit's JSON, every estimate null, decay_resolved
// false, so that the case summary counts the repeat as not usable; `reason` says why in "reason" and in the
// solver's message (converged false: there was no fit).
json unfitted_stress_ratio_json(const Curve& curve, double slab_height_m, const std::string& reason) {
  StressRatioFit f;
  f.solver.message = "not fitted: " + reason;
  f.decay_length_bound_m = slab_height_m;
  f.statistics.n_points = curve.depth_m.size();
  f.line_statistics.n_points = curve.depth_m.size();
  if (!curve.depth_m.empty()) f.max_depth_m = *std::max_element(curve.depth_m.begin(), curve.depth_m.end());
  json out = stress_ratio_fit_json(f);
  out["reason"] = reason;
  return out;
}

// Collects the names of fits that did not converge, so the program can say so and exit non-zero.
struct ConvergenceLog {
  std::vector<std::string>* lines;
  std::string where;
  void check(const SolverReport& r, const std::string& what) const {
    if (!r.converged) lines->push_back(where + ": " + what + ": " + r.message);
  }
};

// Fits all three stress models to one curve and compares each modified model to Janssen.
json stress_curve_json(const Curve& curve, const StressFitSettings& fs, const CaseSettings& cs, const ConvergenceLog& log,
                       const std::string& source) {
  json out;
  std::vector<StressFit> fits;
  for (StressModel m : all_stress_models()) {
    fits.push_back(fit_stress_model(curve, m, fs));
    log.check(fits.back().solver, source + "/" + model_key(m));
    out[model_key(m)] = stress_fit_json(fits.back());
  }
  json selection = {{"criterion", criterion_key(cs.criterion)}, {"threshold", cs.selection_threshold}};
  std::string preferred = model_key(StressModel::Janssen);
  double best_delta = cs.selection_threshold;
  for (std::size_t i = 1; i < fits.size(); ++i) {
    const Selection sel = compare_to_janssen(fits[0], fits[i], cs.criterion, cs.selection_threshold);
    selection[model_key(fits[i].model)] = {{"delta", sel.delta}, {"justified", sel.modified_justified}};
    if (sel.modified_justified && sel.delta > best_delta) {
      best_delta = sel.delta;
      preferred = model_key(fits[i].model);
    }
  }
  selection["preferred"] = preferred;
  out["selection"] = selection;
  out["n_points"] = curve.depth_m.size();
  return out;
}

// The points (depth, value) of the slabs deeper than min_depth with a finite value and a stress of their own
// (slab_has_estimate: a centre slab without centres says sigma = 0); with `skip_floor_layer`, not those of the
// slabs in the floor layer (in_floor_layer, run_file.hpp).
Curve deeper_than(const SlabProfile& p, const std::vector<double>& value, double min_depth, bool skip_floor_layer,
                  double particle_diameter_m) {
  const std::vector<double>& depth = p.depth_m;
  Curve c;
  for (std::size_t k = 0; k < depth.size(); ++k) {
    if (depth[k] <= min_depth || !std::isfinite(value[k]) || !slab_has_estimate(p, k)) continue;
    if (skip_floor_layer && in_floor_layer(p, k, particle_diameter_m)) continue;
    c.depth_m.push_back(depth[k]);
    c.value.push_back(value[k]);
  }
  return c;
}

void append(Curve& to, const Curve& from) {
  to.depth_m.insert(to.depth_m.end(), from.depth_m.begin(), from.depth_m.end());
  to.value.insert(to.value.end(), from.value.begin(), from.value.end());
}

// The curves of one repeat, or of all repeats pooled.
struct CaseCurves {
  Curve bottom;
  Curve profile;
  Curve k_mean, k_rr, k_wall;
  double slab_height_m = 0.0;  // the shortest decay length k(s) can resolve
};

CaseCurves curves_of(const RunData& run, double min_depth) {
  CaseCurves c;
  c.bottom = Curve{run.batches.fill_height_m, run.batches.bottom_stress_Pa};
  const SlabProfile& p = run.profile;
  const double d = run.particle_diameter_m;
  // sigma_zz down to the floor; the stress ratios without the floor layer, where they are diluted by an amount
  // set by the slab height (run_file.hpp): as the deepest points of k(s) the floor slab's ratios (k_mean 0.41 to
  // 0.56 against 0.79 above, at h = 1 to 3 d) pulled k_inf of the small silo down by 0.07 to 0.17, by an amount
  // that changed with h (k_wall: 0.57, 0.47, 0.55 at h = 3, 2, 1 d; 0.64 at each h without the floor slab).
  // Measured by `/usr/bin/python3 bench/floor_slab_dilution.py` (ctest floor_slab_dilution checks the statement).
  c.profile = deeper_than(p, p.sigma_zz_Pa, min_depth, false, d);
  c.k_mean = deeper_than(p, p.k_mean, min_depth, true, d);
  c.k_rr = deeper_than(p, p.k_rr, min_depth, true, d);
  c.k_wall = deeper_than(p, p.k_wall, min_depth, true, d);
  c.slab_height_m = p.slab_height_m;
  return c;
}

void require_points(const Curve& c, std::size_t min_points, const std::string& where, const std::string& what) {
  if (c.depth_m.size() < min_points)
    throw InputError(where + ": " + what + " has " + std::to_string(c.depth_m.size()) + " usable points, at least " +
                     std::to_string(min_points) + " needed (too few points)");
}

// The distinct depths of a curve, ascending; depths closer than 1e-9 of the deepest count as one.
std::vector<double> distinct_depths(const Curve& c) {
  std::vector<double> z = c.depth_m;
  std::sort(z.begin(), z.end());
  const double tolerance = z.empty() ? 0.0 : 1e-9 * std::max(std::fabs(z.front()), std::fabs(z.back()));
  std::vector<double> distinct;
  for (double v : z)
    if (distinct.empty() || v - distinct.back() > tolerance) distinct.push_back(v);
  return distinct;
}

// A curve needs at least as many distinct depths as its largest model has free parameters: with every batch
// at one fill height the fits still "converged" and gave a sigma_sat from one point's value (exit 0).
void require_distinct_depths(const Curve& c, std::size_t n_free, const std::string& where, const std::string& dataset,
                             const std::string& what) {
  const std::vector<double> distinct = distinct_depths(c);
  const std::vector<double>& z = c.depth_m;
  if (distinct.size() >= n_free) return;
  std::string values;
  for (double v : distinct) values += (values.empty() ? "" : ", ") + number_text(v) + " m";
  throw InputError(where + ": " + dataset + " has " + std::to_string(distinct.size()) + " distinct value" +
                   (distinct.size() == 1 ? "" : "s") + " (" + values + ") in " + std::to_string(z.size()) +
                   " points; expected at least " + std::to_string(n_free) + " distinct " + what +
                   ", one per free parameter of the largest model");
}

// The stress fits of a slab profile that keeps too few slabs (fits_json): every model in the shape of a fit, its
// estimates null (NaN), not converged ("not fitted: " and the reason in the solver's message: there was no fit),
// lambda not usable, l not resolved, no model justified; so that the case summary reports the profile's
// sigma_sat, lambda, k and l "not resolved" (stress_source_summary) rather than numbers from a fit of too few points.
json unfitted_stress_curve_json(const Curve& curve, const StressFitSettings& fs, const CaseSettings& cs,
                                const std::string& reason) {
  json out;
  for (StressModel m : all_stress_models()) {
    StressFit f;
    f.model = m;
    f.density = fs.density;
    f.solver.message = "not fitted: " + reason;
    f.statistics.n_points = curve.depth_m.size();
    if (!curve.depth_m.empty()) {
      f.max_depth_m = *std::max_element(curve.depth_m.begin(), curve.depth_m.end());
      f.first_depth_m = *std::min_element(curve.depth_m.begin(), curve.depth_m.end());
    }
    f.hydrostatic_depth_profile.status = "not fitted";
    out[model_key(m)] = stress_fit_json(f);
  }
  json selection = {{"criterion", criterion_key(cs.criterion)}, {"threshold", cs.selection_threshold},
                    {"preferred", nullptr}};
  for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope})
    selection[model_key(m)] = {{"delta", nullptr}, {"justified", false}};
  out["selection"] = selection;
  out["n_points"] = curve.depth_m.size();
  return out;
}

// Why a slab profile is too short for the stress fits, or empty where it is not: the slabs it keeps (deeper than
// --min-profile-depth below the free surface the run file measured, depth_m, with a stress of their own) against
// --min-points. The study counts them before it simulates, on the fill height it asks for at the nominal packing
// fraction (study/rules/common.smk, check_slab_counts); a denser packing puts the surface lower and can keep one
// slab fewer than counted there, so the fitter counts them again on the measured surface.
// The rule both refusals below state, in one wording: which slabs count.
std::string counted_slabs_rule(const CaseSettings& cs) {
  return "deeper than " + number_text(cs.min_profile_depth_m) + " m (--min-profile-depth) below its measured surface";
}

std::string too_few_slabs(const Curve& profile, const CaseSettings& cs, const std::string& profile_name) {
  const std::size_t kept = profile.depth_m.size();
  if (kept >= cs.min_points) return {};
  return profile_name + " keeps " + std::to_string(kept) + " slab" + (kept == 1 ? "" : "s") + " " +
         counted_slabs_rule(cs) + "; at least " + std::to_string(cs.min_points) + " needed (--min-points)";
}

// The fits of one repeat's curves, or of the pooled curves. `profile_refused`: a reason not to fit the profile
// (the pooled profile of repeats one of which keeps too few slabs); otherwise too_few_slabs decides.
json fits_json(const CaseCurves& c, const StressFitSettings& fs, const CaseSettings& cs, const ConvergenceLog& log,
               const std::string& profile_refused = "") {
  const std::string profile_name = "/profile/" + cs.assignment;
  require_points(c.bottom, cs.min_points, log.where, "/batches (bottom stress against fill height)");
  const std::string profile_reason =
      profile_refused.empty() ? too_few_slabs(c.profile, cs, profile_name + "/sigma_zz_Pa") : profile_refused;
  // The modified models: l and lambda, and gamma with --density free.
  const std::size_t stress_free = 2 + (cs.density == DensityMode::Free ? 1 : 0);
  require_distinct_depths(c.bottom, stress_free, log.where, "/batches/fill_height_m", "fill heights");
  if (profile_reason.empty())
    require_distinct_depths(c.profile, stress_free, log.where, profile_name + "/depth_m", "slab depths");
  // fit.cpp refuses a curve it cannot fit with std::invalid_argument (one that is identically zero, e.g.): bad
  // input, named here with the dataset it came from (uncaught, it aborted the program).
  auto fitted = [&](const std::string& dataset, auto fit) {
    try {
      return fit();
    } catch (const std::invalid_argument& e) {
      throw InputError(log.where + ": " + dataset + ": " + e.what());
    }
  };
  json out;
  out["bottom"] = fitted("/batches/bottom_stress_Pa", [&] { return stress_curve_json(c.bottom, fs, cs, log, "bottom"); });
  out["profile"] = profile_reason.empty() ? fitted(profile_name + "/sigma_zz_Pa",
                                                   [&] { return stress_curve_json(c.profile, fs, cs, log, "profile"); })
                                          : unfitted_stress_curve_json(c.profile, fs, cs, profile_reason);
  // What the profile kept and needed, and whether it was fitted (docs/fit.md "Too few slabs").
  out["profile"]["slabs_kept"] = c.profile.depth_m.size();
  out["profile"]["slabs_needed"] = cs.min_points;
  out["profile"]["status"] = profile_reason.empty() ? "fitted" : "not resolved";
  if (!profile_reason.empty()) out["profile"]["reason"] = profile_reason;
  json ratios;
  for (const auto& [key, curve] : {std::pair{"k_mean", &c.k_mean}, {"k_rr", &c.k_rr}, {"k_wall", &c.k_wall}}) {
    // A k(s) curve with fewer points than --min-points, or fewer distinct depths than its three parameters
    // (k_inf, k_0, ell), is not fitted: that ratio is reported not resolved, with the reason, and the case's
    // stress fits are kept. A shallow fill in slabs of 3 d has this: sigma_zz keeps the floor slab and has
    // min_points, the ratios leave it out (in_floor_layer) and have one point fewer. (Refusing the whole case
    // here made the quick profile's 15 d trade fill fail once the floor slab left the ratio fits.)
    const std::size_t n_distinct = distinct_depths(*curve).size();
    if (curve->depth_m.size() < cs.min_points || n_distinct < 3) {
      ratios[key] = unfitted_stress_ratio_json(*curve, c.slab_height_m,
                                               profile_name + "/" + key + " has " +
                                                   std::to_string(curve->depth_m.size()) + " usable points at " +
                                                   std::to_string(n_distinct) + " distinct depths; at least " +
                                                   std::to_string(cs.min_points) + " points at 3 depths needed");
      continue;
    }
    const StressRatioFit f = fitted(profile_name + "/" + key,
                                    [&] { return fit_stress_ratio_profile(*curve, c.slab_height_m, cs.max_iterations); });
    log.check(f.solver, std::string("stress_ratio/") + key);
    ratios[key] = stress_ratio_fit_json(f);
  }
  out["stress_ratio"] = ratios;
  return out;
}

StressFitSettings stress_settings(const RunData& run, double weight_density, const CaseSettings& cs) {
  StressFitSettings fs;
  fs.density = cs.density;
  fs.fixed_weight_density_Pa_m = weight_density;
  fs.gravity_m_s2 = run.gravity_m_s2;
  fs.diameter_m = run.diameter_m;
  fs.wall_friction = run.wall_friction;
  fs.saturation = cs.saturation;
  fs.max_iterations = cs.max_iterations;
  return fs;
}

// gamma = rho_b g = rho_p phi g (docs/physics.md §5.1) with phi the measured bulk packing fraction.
double measured_weight_density(const RunData& run) {
  return run.particle_density_kg_m3 * run.profile.bulk_packing_fraction * run.gravity_m_s2;
}

// Each repeat is a different run: a file given twice, or two files of one seed, would count one run as two
// repeats (sd = 0, a zero-width interval).
void check_distinct_runs(const std::vector<RunData>& runs) {
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      if (same_file(runs[i].file, runs[j].file))
        throw InputError(runs[i].file + ": given twice (run files " + std::to_string(j + 1) + " and " +
                         std::to_string(i + 1) + " are " + runs[j].file + "); each repeat must be a different run");
      if (runs[i].seed == runs[j].seed)
        throw InputError(runs[i].file + ": seed " + std::to_string(runs[i].seed) + " is also the seed of " + runs[j].file +
                         "; the repeats of one case must have distinct seeds (one run counted twice gives sd = 0)");
    }
}

// The repeats share the parameters of the case; the first that differs is named, with both values and files.
// The particle diameter among them: the case's lengths are given in units of the first run's d (the fitted
// lambda and depths over d, D/d in the tables), so a repeat of another d was pooled and reported in the
// wrong unit without a word. And the size spread: repeats of a monodisperse and a polydisperse packing are
// different cases (another packing fraction, another lambda), pooled without a word before the run file
// recorded the spread (the value of a file written before that is its scene_yaml's, RunData).
//
// The parameters first, then the seeds: two runs of different cases under one seed (a D = 6 d and a D = 8 d fill,
// both seed 1) were told "the repeats of one case must have distinct seeds", as if one run had been given twice.
void check_same_case(const std::vector<RunData>& runs) {
  struct Shared {
    const char* group;
    const char* attribute;
    double RunData::*value;
  };
  static const Shared shared[] = {{"/container", "diameter_m", &RunData::diameter_m},
                                  {"/material", "wall_sliding_friction", &RunData::wall_friction},
                                  {"/material", "particle_sliding_friction", &RunData::particle_friction},
                                  {"/material", "gravity_m_s2", &RunData::gravity_m_s2},
                                  {"/material", "particle_density_kg_m3", &RunData::particle_density_kg_m3},
                                  {"/material", "particle_diameter_m", &RunData::particle_diameter_m},
                                  {"/material", "particle_diameter_spread", &RunData::particle_diameter_spread}};
  const RunData& first = runs.front();
  auto differs = [](double a, double b) { return std::fabs(a - b) > 1e-9 * std::max(std::fabs(a), std::fabs(b)); };
  for (const RunData& r : runs)
    for (const Shared& s : shared)
      if (differs(r.*s.value, first.*s.value))
        throw InputError(r.file + ": attribute '" + s.attribute + "' on '" + s.group + "' is " + number_text(r.*s.value) +
                         ", but " + number_text(first.*s.value) + " in " + first.file +
                         "; the repeats of one case must share it");
  check_distinct_runs(runs);
}

// {n, mean, sd} (kept for older readers) and the repeat summary of repeats.hpp (value, std_error, ci95, status).
json mean_sd_json(const std::vector<double>& values) {
  const RepeatSummary r = summarise_repeats(values);
  json j = repeat_summary_json(r);
  j["mean"] = r.mean;
  return j;
}

}  // namespace

// Mean and standard deviation over repeats of every estimate, keyed like the fits themselves: over the repeats
// that give a value (n of them). sigma_sat, lambda and k of a stress fit whose lambda is not usable
// (StressFit::lambda_usable: at a solver bound, or not determined by the data) are the solver's numbers, not
// estimates: such a repeat gives no value for them (a hydrostatic curve's gamma 10^4 z_max entered the mean as
// 3.5e6 Pa with status "ok"), the entry counts the repeats that do (`repeats_lambda_usable`), and with none it is
// "not resolved" (value null). This is a diagnostic: what is reported is the case summary, which needs every repeat.
json over_repeats_json(const json& repeats) {
  json out = {{"n_repeats", repeats.size()}};
  auto summarise = [&](const std::string& source, const std::string& fit_key, bool stress_model) {
    json summary;
    const json& first = repeats.front()["fits"][source][fit_key]["estimates"];
    auto lambda_usable = [](const json& fit) { return fit.value("lambda_usable", false); };
    std::size_t usable = 0;
    if (stress_model)
      for (const json& r : repeats) usable += lambda_usable(r["fits"][source][fit_key]) ? 1 : 0;
    for (const auto& [name, unused] : first.items()) {
      const bool made_of_lambda = stress_model && (name == "saturation_stress_Pa" || name == "lambda_m" || name == "janssen_k");
      std::vector<double> values;
      for (const json& r : repeats) {
        const json& f = r["fits"][source][fit_key];
        values.push_back(made_of_lambda && !lambda_usable(f) ? not_available : number_or_nan(f["estimates"][name]["value"]));
      }
      json e = mean_sd_json(values);
      if (made_of_lambda) {
        e["repeats_lambda_usable"] = usable;
        if (usable == 0) {
          for (const char* q : {"value", "mean", "std_error", "sd", "t_quantile_95", "ci95"}) e[q] = nullptr;
          e["status"] = "not resolved";
        }
      }
      summary[name] = e;
    }
    return summary;
  };
  for (const char* source : {"bottom", "profile"}) {
    for (StressModel m : all_stress_models()) out[source][model_key(m)] = summarise(source, model_key(m), true);
    for (StressModel m : all_stress_models()) {
      if (m == StressModel::Janssen) continue;
      std::size_t justified = 0;
      for (const json& r : repeats) justified += r["fits"][source]["selection"][model_key(m)]["justified"].get<bool>() ? 1 : 0;
      out[source]["selection"][model_key(m)]["repeats_justified"] = justified;
    }
  }
  for (const char* ratio : {"k_mean", "k_rr", "k_wall"}) out["stress_ratio"][ratio] = summarise("stress_ratio", ratio, false);
  return out;
}

namespace {

json settings_json(const CaseSettings& cs) {
  return {{"profile_assignment", cs.assignment},
          {"density", density_key(cs.density)},
          {"criterion", criterion_key(cs.criterion)},
          {"selection_threshold", cs.selection_threshold},
          {"min_points", cs.min_points},
          {"min_profile_depth_m", cs.min_profile_depth_m},
          {"min_profile_depth_default", "2 particle diameters"},
          {"max_iterations", cs.max_iterations},
          {"saturation",
           {{"min_depth_over_lambda", cs.saturation.min_depth_over_lambda},
            {"max_lambda_relative_error", cs.saturation.max_lambda_relative_error}}}};
}


// ---- the case summary: repeat-level results, what tables, figures and text report ----
double number_at(const json& j, const std::string& pointer) {
  const json::json_pointer p(pointer);
  return j.contains(p) ? number_or_nan(j.at(p)) : not_available;
}

bool bool_at(const json& j, const std::string& pointer) {
  const json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_boolean() && j.at(p).get<bool>();
}

std::size_t count_true(const json& repeats, const std::string& pointer) {
  std::size_t n = 0;
  for (const json& r : repeats) n += bool_at(r, pointer) ? 1 : 0;
  return n;
}

bool majority(std::size_t count, std::size_t n) { return 2 * count > n; }

json not_resolved_json(std::size_t n) {
  return {{"n", n}, {"value", nullptr}, {"std_error", nullptr}, {"sd", nullptr}, {"t_quantile_95", nullptr},
          {"ci95", nullptr}, {"status", "not resolved"}};
}

// The mean over the case's repeats of selection/<model>/delta = criterion(Janssen) - criterion(model): null unless
// every repeat has a finite delta (a mean over the repeats that have one would compare the two models on different
// fills). The two modified models have the same free parameters (l, lambda, and gamma where free), so of two
// models the larger mean delta is the lower mean criterion, the better fit on average.
json mean_delta_over_repeats(const json& repeats, const std::string& source, StressModel m) {
  double sum = 0.0;
  for (const json& r : repeats) {
    const double d = number_at(r, "/fits/" + source + "/selection/" + model_key(m) + "/delta");
    if (!std::isfinite(d)) return nullptr;
    sum += d;
  }
  return repeats.empty() ? json(nullptr) : json(sum / static_cast<double>(repeats.size()));
}

// The case's preferred model from its summary of one source (docs/fit.md, Case summary, `preferred`). A candidate is
// a modified model justified in most repeats and with l resolved in most repeats; of two candidates the one justified
// in more repeats, and at equal counts the one with the larger `mean_delta`: each repeat's own selection prefers the
// larger delta, and the case follows its repeats rather than the order of a loop (that order kept the hydrostatic-top
// model in every case of the paper profile, whose repeats' own selection preferred the continuous slope in all 36
// bottom fits and 32 of the 36 profile fits). Only an exactly equal mean, or one not available (a repeat without a
// finite delta), keeps modified_hydrostatic. None: Janssen.
std::string preferred_over_repeats(const json& source_summary, std::size_t n) {
  struct Candidate {
    std::string key;
    std::size_t justified;
    double mean_delta;
  };
  std::vector<Candidate> candidates;
  for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope}) {
    const json& s = source_summary.at(model_key(m));
    const std::size_t j = s.at("repeats_justified").get<std::size_t>(), r = s.at("repeats_resolved").get<std::size_t>();
    if (majority(j, n) && majority(r, n))
      candidates.push_back({model_key(m), j, s.contains("mean_delta") ? number_or_nan(s.at("mean_delta")) : not_available});
  }
  if (candidates.empty()) return model_key(StressModel::Janssen);
  if (candidates.size() == 1) return candidates[0].key;
  const Candidate &h = candidates[0], &sl = candidates[1];  // modified_hydrostatic, modified_slope
  if (sl.justified != h.justified) return sl.justified > h.justified ? sl.key : h.key;
  return sl.mean_delta > h.mean_delta ? sl.key : h.key;  // false for equal means and for NaN
}

}  // namespace

// A case reports a repeat-level quantity only where every repeat gives one: the mean of the repeats that
// happened to give a value is a selection, biased towards the fills in which it was easy to measure (with the
// majority rule of before, the paper profile's D12 reported the decay length of k_wall as 13.8 +- 0.4 d from
// the three repeats whose own fits resolved it, where the four repeats' estimates give 16 +- 3 d). Otherwise
// the value is null and the status "not resolved", with `repeats_with_value` saying how many gave one. None at
// all stays "no value" (nothing to resolve, e.g. no contact data).
namespace {

// Each repeat's number at `pointer` (NaN where it has none).
std::vector<double> values_over_repeats(const json& repeats, const std::string& pointer) {
  std::vector<double> v;
  for (const json& r : repeats) v.push_back(number_at(r, pointer));
  return v;
}

// The rule above: "not resolved" with `repeats_with_value` where some but not all repeats give a value; null otherwise.
json partly_given(const std::vector<double>& v) {
  const auto with_value = static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
  if (with_value == 0 || with_value == v.size()) return nullptr;
  json s = not_resolved_json(v.size());
  s["repeats_with_value"] = with_value;
  return s;
}

}  // namespace

json summary_over_repeats(const json& repeats, const std::string& pointer) {
  const std::vector<double> v = values_over_repeats(repeats, pointer);
  if (json s = partly_given(v); !s.is_null()) return s;
  return repeat_summary_json(v);
}

// The same for a quantity read on a grid (docs/fit.md "Quantities read on a grid"): each repeat's resolution at
// `width_pointer` enters the case's uncertainty.
json grid_summary_over_repeats(const json& repeats, const std::string& pointer, const std::string& width_pointer) {
  const std::vector<double> v = values_over_repeats(repeats, pointer);
  if (json s = partly_given(v); !s.is_null()) return s;
  return resolution_limited_summary_json(v, values_over_repeats(repeats, width_pointer));
}

json pinned_depth_summary(const json& repeats, const std::string& base, const json& scatter) {
  const std::string st = scatter.value("status", "");
  if (st != "ok" && st != "one repeat") return scatter;  // no value to report: as it is
  json out = scatter;
  for (const char* q : {"std_error", "sd", "t_quantile_95"}) out[q] = nullptr;
  double lower = HUGE_VAL, upper = -HUGE_VAL;
  bool lower_closed = true, upper_closed = true;
  for (const json& r : repeats) {
    const std::string p = base + "/profile_interval_95/hydrostatic_depth_m";
    const double lo = number_at(r, p + "/lower"), hi = number_at(r, p + "/upper");
    // An end that did not close reaches l's bound: 0 below, the deepest depth above.
    if (std::isfinite(lo)) {
      lower = std::min(lower, lo);
    } else {
      lower_closed = false;
      lower = std::min(lower, 0.0);
    }
    if (std::isfinite(hi)) {
      upper = std::max(upper, hi);
    } else {
      upper_closed = false;
      const double bound = number_at(r, p + "/bounds/1");
      upper = std::max(upper, std::isfinite(bound) ? bound : number_at(r, base + "/saturation/max_depth_m"));
    }
  }
  out["ci95"] = {lower, upper};
  out["ci95_ends"] = {lower_closed ? "closed" : "reaches the bound", upper_closed ? "closed" : "reaches the bound"};
  out["interval"] = "hull of the repeats' profile-likelihood 95 % intervals";
  out["status"] = "at a measured depth";
  out["repeats_at_measured_depth"] = count_true(repeats, base + "/hydrostatic_depth_at_measured_depth");
  return out;
}

json stress_source_summary(const json& repeats, const std::string& source) {
  const std::size_t n = repeats.size();
  std::size_t unfitted = 0;  // repeats whose curve was not fitted (a profile that keeps too few slabs)
  for (const json& r : repeats) {
    const json::json_pointer status("/fits/" + source + "/status");
    unfitted += r.contains(status) && r.at(status) == "not resolved" ? 1 : 0;
  }
  json out;
  for (StressModel m : all_stress_models()) {
    const std::string base = "/fits/" + source + "/" + model_key(m);
    json s;
    for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k", "weight_density_Pa_m"})
      s[q] = summary_over_repeats(repeats, base + "/estimates/" + q + "/value");
    // sigma_sat, lambda and k need every repeat's fit to give lambda as an estimate (StressFit::lambda_usable:
    // not a hydrostatic curve, whose lambda is the solver's bound; the mean of such lambdas read "970,000 +-
    // 300,000 d"). lambda and k are resolved when, besides, the repeats' 95 % interval of lambda excludes 0
    // (one repeat: its fit puts lambda more than 2 standard errors from 0); k = D / (4 mu_w lambda) is unbounded
    // otherwise. sigma_sat is kept then: in the slope variant it is gamma (l + lambda), which the data fix even
    // where they do not fix lambda alone.
    const std::size_t usable = count_true(repeats, base + "/lambda_usable");
    s["repeats_lambda_usable"] = usable;
    bool lambda_resolved = usable == n;
    if (lambda_resolved && n == 1) {
      lambda_resolved = number_at(repeats[0], base + "/estimates/lambda_m/value") >
                        2.0 * number_at(repeats[0], base + "/estimates/lambda_m/std_error");
    } else if (lambda_resolved) {
      std::vector<double> lambdas;
      for (const json& r : repeats) lambdas.push_back(number_at(r, base + "/estimates/lambda_m/value"));
      lambda_resolved = significantly_above(summarise_repeats(lambdas), 0.0);
    }
    s["lambda_resolved"] = lambda_resolved;
    std::vector<const char*> unresolved;
    if (usable < n) unresolved.push_back("saturation_stress_Pa");
    if (!lambda_resolved) unresolved.insert(unresolved.end(), {"lambda_m", "janssen_k"});
    for (const char* q : unresolved) {
      s[q] = not_resolved_json(n);
      s[q]["repeats_lambda_usable"] = usable;
    }
    const std::size_t extrapolated = count_true(repeats, base + "/saturation/extrapolated");
    s["repeats_extrapolated"] = extrapolated;
    s["extrapolated"] = majority(extrapolated, n);
    s["repeats_saturated"] = count_true(repeats, base + "/saturation/saturated");
    std::vector<double> max_measured;
    for (const json& r : repeats) max_measured.push_back(number_at(r, base + "/saturation/max_measured_stress_Pa"));
    s["max_measured_stress_Pa"] = repeat_summary_json(max_measured);
    if (has_hydrostatic_depth(m)) {
      const std::size_t resolved = count_true(repeats, base + "/hydrostatic_depth_resolved");
      const std::size_t justified = count_true(repeats, "/fits/" + source + "/selection/" + model_key(m) + "/justified");
      s["repeats_resolved"] = resolved;
      s["repeats_justified"] = justified;
      s["hydrostatic_depth_m"] = majority(resolved, n) ? summary_over_repeats(repeats, base + "/estimates/hydrostatic_depth_m/value")
                                                        : not_resolved_json(n);
      s["hydrostatic_depth_status"] = majority(resolved, n) ? "resolved" : "not resolved";
      // l on a measured depth in most repeats: the repeats' scatter is that of the depth l sits on, so the S keeps
      // the mean and takes the hull of the repeats' profile intervals as its interval (pinned_depth_summary); the
      // repeats' S stays beside it under a name that says what it is.
      const std::size_t at_depth = count_true(repeats, base + "/hydrostatic_depth_at_measured_depth");
      s["repeats_at_measured_depth"] = at_depth;
      s["hydrostatic_depth_at_measured_depth"] = majority(at_depth, n);
      if (majority(resolved, n) && majority(at_depth, n)) {
        s["hydrostatic_depth_repeat_scatter_m"] = s["hydrostatic_depth_m"];
        s["hydrostatic_depth_m"] = pinned_depth_summary(repeats, base, s["hydrostatic_depth_m"]);
      }
    }
    // A profile too short to fit in some repeat (fits_json, too_few_slabs): its S that are not resolved say why.
    if (unfitted > 0)
      for (auto& [key, q] : s.items())
        if (q.is_object() && q.value("status", "") == "not resolved" && !q.contains("reason"))
          q["reason"] = std::to_string(unfitted) + " of " + std::to_string(n) + " repeat" + (n == 1 ? "" : "s") +
                        " keep too few slabs to fit (repeats/<i>/fits/" + source + "/reason)";
    out[model_key(m)] = s;
  }
  if (source == "profile") out["repeats_too_few_slabs"] = unfitted;
  // Preferred over repeats (preferred_over_repeats): a modified model justified and with l resolved in most
  // repeats; of two, the one justified more often, and at equal counts the larger mean delta.
  for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope})
    out[model_key(m)]["mean_delta"] = mean_delta_over_repeats(repeats, source, m);
  const std::string preferred = preferred_over_repeats(out, n);
  out["preferred"] = preferred;
  // The preferred model's sigma_sat, the case's S of that model (the same object, with the model named): what the
  // criterion says the curve is, beside Janssen's.
  out["preferred_saturation_stress_Pa"] = out[preferred]["saturation_stress_Pa"];
  out["preferred_saturation_stress_Pa"]["model"] = preferred;
  // Its Janssen length lambda, likewise the same S with the model named: the exponential's decay length below the
  // hydrostatic region of either modified model (docs/physics.md §5.2), which a constant k puts at D/(4 mu_w k) as
  // Janssen's (in the continuous-slope reading, k of the stress in excess of the top's gamma l). It keeps every
  // rule that S has: not resolved unless every repeat's lambda is usable (converged, off its bounds, and the curve
  // at least min_hydrostatic_deficit below the hydrostatic line: lambda_determined) and the repeats' interval
  // excludes 0. A modified model whose l is not resolved in most repeats is never the preferred one (above), so
  // such a case gives Janssen's lambda here, not the modified model's.
  out["preferred_lambda_m"] = out[preferred]["lambda_m"];
  out["preferred_lambda_m"]["model"] = preferred;
  return out;
}

// The paired difference of two estimates (case_analysis.hpp; docs/fit.md "Paired differences"). Both estimates of a
// case come from the same fills: a fill that packed looser than its siblings raises Janssen's sigma_sat, the
// preferred model's and its plateau together, so their case values correlate positively over the repeats and the
// error of their difference is below sqrt(se_a^2 + se_b^2). The per-repeat difference carries exactly that: its sd
// over the repeats is sqrt(sd_a^2 + sd_b^2 - 2 cov_ab).
json paired_difference_summary(const json& repeats, const json& a, const std::string& a_pointer, const std::string& a_name,
                               const json& b, const std::string& b_pointer, const std::string& b_name) {
  const std::size_t n = repeats.size();
  auto resolved = [](const json& s) {
    const std::string st = s.value("status", "");
    return st == "ok" || st == "one repeat";
  };
  json out;
  if (!resolved(a) || !resolved(b)) {
    auto why = [](const std::string& name, const json& s) {
      const std::string st = s.value("status", "");
      return name + (st == "no value" ? " has no value" : st.empty() ? " has no status" : " is " + st);
    };
    out = not_resolved_json(n);
    out["reason"] = !resolved(a) && !resolved(b) ? why(a_name, a) + " and " + why(b_name, b)
                    : !resolved(a)               ? why(a_name, a)
                                                 : why(b_name, b);
  } else {
    std::vector<double> diff, va, vb;
    for (const json& r : repeats) {
      va.push_back(number_at(r, a_pointer));
      vb.push_back(number_at(r, b_pointer));
      diff.push_back(va.back() - vb.back());
    }
    // A resolved S is the mean of every repeat's value at its pointer (summary_over_repeats): anything else is a
    // pointer that does not match how the case value is formed, and the difference would not be its difference.
    auto check = [&](const std::vector<double>& v, const json& s, const std::string& name) {
      const RepeatSummary rs = summarise_repeats(v);
      const double value = number_or_nan(s.at("value"));
      if (rs.n != n || !(std::fabs(rs.mean - value) <= 1e-9 * std::max(std::fabs(value), 1e-300)))
        throw std::logic_error("paired difference: " + name + " (" + number_text(value) +
                               ") is not the mean of the repeats' values (" + number_text(rs.mean) + ", " +
                               std::to_string(rs.n) + " of " + std::to_string(n) + ")");
    };
    check(va, a, a_name);
    check(vb, b, b_name);
    out = repeat_summary_json(diff);
  }
  out["of"] = {a_name, b_name};
  return out;
}

json paired_differences_summary(const json& repeats, const json& bottom, const json& plateau, const json& stress_ratios) {
  const std::string preferred = bottom.at("preferred");
  const std::string fits = "/fits/bottom/", est = "/estimates/";
  const std::string janssen_sat = fits + "janssen" + est + "saturation_stress_Pa/value";
  const std::string preferred_sat = fits + preferred + est + "saturation_stress_Pa/value";
  const std::string plateau_value = "/analyses/saturation_model_free/plateau_stress_Pa";
  const json& js = bottom.at("janssen").at("saturation_stress_Pa");
  const json& ps = bottom.at("preferred_saturation_stress_Pa");
  const std::string jn = "bottom/janssen/saturation_stress_Pa", pn = "bottom/preferred_saturation_stress_Pa",
                    qn = "saturation_model_free/plateau_stress_Pa";
  json out;
  out["preferred_model"] = preferred;
  out["saturation_stress_janssen_minus_preferred_Pa"] =
      paired_difference_summary(repeats, js, janssen_sat, jn, ps, preferred_sat, pn);
  out["saturation_stress_janssen_minus_plateau_Pa"] =
      paired_difference_summary(repeats, js, janssen_sat, jn, plateau, plateau_value, qn);
  out["saturation_stress_preferred_minus_plateau_Pa"] =
      paired_difference_summary(repeats, ps, preferred_sat, pn, plateau, plateau_value, qn);
  out["lambda_janssen_minus_preferred_m"] =
      paired_difference_summary(repeats, bottom.at("janssen").at("lambda_m"), fits + "janssen" + est + "lambda_m/value",
                                "bottom/janssen/lambda_m", bottom.at("preferred_lambda_m"),
                                fits + preferred + est + "lambda_m/value", "bottom/preferred_lambda_m");
  // Janssen's k implied by the bottom fit, D/(4 mu_w lambda), and the k measured at the wall come from the same fills
  // too (a fill that packs looser changes lambda and the wall's stresses together): the record's rule (c),
  // study/scripts/janssen_checks.py k_agreement, compares them with the error of their pair.
  const std::string ratios = "/analyses/stress_ratios/";
  out["k_from_bottom_fit_minus_k_wall_measured"] =
      paired_difference_summary(repeats, stress_ratios.at("k_from_bottom_fit"), ratios + "k_from_bottom_fit",
                                "stress_ratios/k_from_bottom_fit", stress_ratios.at("k_wall_measured"),
                                ratios + "k_wall_measured", "stress_ratios/k_wall_measured");
  return out;
}

namespace {

// Whether one repeat's k(s) fit gives usable estimates: its solver converged with a covariance and the decay
// length lies off its slab-height bound and inside the profile (a longer one is the fit's extrapolation).
// Usable is weaker than the repeat's own `decay_resolved` (which also asks ell > 2 of the fit's standard
// errors): whether the case resolves the decay is judged on the scatter of the repeats' estimates instead.
bool decay_usable(const json& r, const std::string& base) {
  const double ell = number_at(r, base + "/raw_estimates/decay_length_m/value");
  return bool_at(r, base + "/solver/converged") && bool_at(r, base + "/solver/covariance_ok") &&
         !bool_at(r, base + "/decay_at_lower_bound") && ell > 0.0 && ell < number_at(r, base + "/max_depth_m");
}

std::vector<double> raw_values(const json& repeats, const std::string& base, const std::string& q) {
  std::vector<double> v;
  for (const json& r : repeats) v.push_back(number_at(r, base + "/raw_estimates/" + q + "/value"));
  return v;
}

}  // namespace

// The case's k(s) over its repeats (docs/fit.md "Resolved over repeats", its k(s) item). With one repeat,
// that repeat's fit as reported. With more: the decay is resolved when every repeat's fit is usable
// (decay_usable) and the 95 % interval of the repeats' decay lengths (mean +- t sd/sqrt(n)) excludes 0 and lies inside the profile; then
// k_inf, k_0, ell and k_drop = k_0 - k_inf are the means of all the repeats' estimates, their errors the
// repeats' scatter. The mean of only the repeats whose own fits resolved the decay would be a selection (the
// longer, less certain decays drop out). A decay not resolved leaves k_inf only where every repeat's decay sat
// at the slab-height bound (k_inf is then the plateau below the top slab), and never at its bound 0.
json stress_ratio_summary(const json& repeats, const std::string& ratio) {
  const std::size_t n = repeats.size();
  const std::string base = "/fits/stress_ratio/" + ratio;
  std::size_t usable = 0, at_slab_bound = 0;
  for (const json& r : repeats) {
    usable += decay_usable(r, base) ? 1 : 0;
    at_slab_bound += bool_at(r, base + "/decay_at_lower_bound") ? 1 : 0;
  }
  const std::size_t k_inf_at_bound = count_true(repeats, base + "/k_inf_at_bound");
  json s = {{"repeats_resolved", count_true(repeats, base + "/decay_resolved")},
            {"repeats_usable", usable},
            {"repeats_exponential_better_than_line", count_true(repeats, base + "/exponential_better_than_line")},
            {"repeats_k_inf_at_bound", k_inf_at_bound},
            {"max_depth_m", summary_over_repeats(repeats, base + "/max_depth_m")}};
  bool resolved = false;
  if (n == 1) {
    resolved = bool_at(repeats[0], base + "/decay_resolved");
    for (const char* q : {"k_inf", "k_0", "decay_length_m"})
      s[q] = summary_over_repeats(repeats, base + "/estimates/" + q + "/value");
  } else if (usable == n) {
    const RepeatSummary ell = summarise_repeats(raw_values(repeats, base, "decay_length_m"));
    const double depth = number_or_nan(s["max_depth_m"]["value"]);
    resolved = ell.n == n && significantly_above(ell, 0.0) && ell.mean + ell.half_width_95 < depth;
    if (resolved) {
      for (const char* q : {"k_inf", "k_0", "decay_length_m"}) s[q] = repeat_summary_json(raw_values(repeats, base, q));
      if (k_inf_at_bound > 0) s["k_inf"] = not_resolved_json(n);
    }
  }
  if (!resolved) {
    s["k_0"] = s["decay_length_m"] = not_resolved_json(n);
    if (n > 1) {
      s["k_inf"] = not_resolved_json(n);
      if (at_slab_bound == n && k_inf_at_bound == 0) s["k_inf"] = repeat_summary_json(raw_values(repeats, base, "k_inf"));
    }
  }
  if (s["k_inf"]["status"] == "no value") s["k_inf"] = not_resolved_json(n);  // each decay ran beyond the data
  s["status"] = resolved ? "resolved" : "not resolved";
  const std::string k_inf_status = s["k_inf"]["status"];
  if (resolved && (k_inf_status == "ok" || k_inf_status == "one repeat")) {
    std::vector<double> drop;
    for (const json& r : repeats) {
      const std::string from = n == 1 ? "/estimates/" : "/raw_estimates/";
      drop.push_back(number_at(r, base + from + "k_0/value") - number_at(r, base + from + "k_inf/value"));
    }
    s["k_drop"] = repeat_summary_json(drop);  // k_0 - k_inf
  } else {
    s["k_drop"] = not_resolved_json(n);
  }
  return s;
}

// The case's overshoot verdict (docs/fit.md "Case summary"), judged like every other claim on the repeats' 95 %
// interval, here of the largest M_app/M_fill of each fill (`max_ratio`, its repeat summary S): "detected" when the
// interval lies above 1 + overshoot_tolerance, "not detected" when it lies below, "not resolved" when it reaches
// that line or there is no interval (one repeat, no value). A majority of repeats above the line counted as
// detected before: the paper record's D8, 1.067 +- 0.038 over four repeats (interval 0.95 to 1.19), was detected.
std::string overshoot_verdict(const json& max_ratio) {
  const double line = 1.0 + overshoot_tolerance;
  const json ci = max_ratio.value("ci95", json());
  if (max_ratio.value("status", "") != "ok" || !ci.is_array() || ci.size() != 2 || !ci[0].is_number() ||
      !ci[1].is_number())
    return "not resolved";
  if (ci[0].get<double>() > line) return "detected";
  if (ci[1].get<double>() < line) return "not detected";
  return "not resolved";
}

namespace {

// Element-wise repeat summary of equally indexed arrays (batches of one case): {value: [...], std_error: [...],
// half_width_95: [...], n: [...]}; the shortest array sets the length.
json per_index_summary(const json& repeats, const std::string& pointer) {
  std::size_t len = SIZE_MAX;
  for (const json& r : repeats) len = std::min(len, r.at(json::json_pointer(pointer)).size());
  json out = {{"value", json::array()}, {"std_error", json::array()}, {"half_width_95", json::array()}, {"n", json::array()}};
  for (std::size_t k = 0; k < len; ++k) {
    std::vector<double> v;
    for (const json& r : repeats) v.push_back(number_or_nan(r.at(json::json_pointer(pointer)).at(k)));
    const RepeatSummary rs = summarise_repeats(v);
    out["value"].push_back(rs.mean);
    out["std_error"].push_back(rs.std_error);
    out["half_width_95"].push_back(rs.half_width_95);
    out["n"].push_back(rs.n);
  }
  return out;
}

}  // namespace

// Bottom against internal stress at matched depth: per batch, the repeats' mean difference and its 95 %
// interval; a batch agrees when the interval contains 0 (n >= 2). The relative half-width says how
// informative the comparison is (an interval of +-100 % agrees with anything).
json bottom_vs_internal_summary(const json& repeats) {
  const std::string base = "/analyses/bottom_vs_internal";
  json diff = per_index_summary(repeats, base + "/difference_Pa");
  json bottom = per_index_summary(repeats, base + "/bottom_stress_Pa");
  json fill = per_index_summary(repeats, base + "/fill_height_m");
  json agree = json::array(), relative_half_width = json::array();
  std::size_t matched = 0, agreeing = 0;
  std::vector<double> widths;
  for (std::size_t k = 0; k < diff["value"].size(); ++k) {
    const double d = number_or_nan(diff["value"][k]), hw = number_or_nan(diff["half_width_95"][k]);
    const double b = number_or_nan(bottom["value"][k]);
    if (!std::isfinite(d) || !std::isfinite(hw) || !(b > 0.0)) {
      agree.push_back(nullptr);
      relative_half_width.push_back(nullptr);
      continue;
    }
    ++matched;
    const bool a = std::fabs(d) <= hw;
    agreeing += a ? 1 : 0;
    agree.push_back(a);
    relative_half_width.push_back(hw / b);
    widths.push_back(hw / b);
  }
  double median_width = not_available;
  if (!widths.empty()) {
    std::sort(widths.begin(), widths.end());
    median_width = widths[widths.size() / 2];
  }
  return {{"fill_height_m", fill["value"]},
          {"bottom_stress_Pa", bottom},
          {"internal_stress_Pa", per_index_summary(repeats, base + "/internal_stress_Pa")},
          {"difference_Pa", diff},
          {"agree", agree},
          {"relative_half_width_95", relative_half_width},
          {"n_matched", matched},
          {"n_agree", agreeing},
          {"median_relative_half_width_95", median_width}};
}

namespace {

json analyses_summary(const json& repeats) {
  const std::string a = "/analyses";
  json s;
  s["apparent_mass"] = {
      {"final_apparent_over_fill_mass", summary_over_repeats(repeats, a + "/apparent_mass/final_apparent_over_fill_mass")},
      {"max_apparent_over_fill_mass", summary_over_repeats(repeats, a + "/apparent_mass/max_apparent_over_fill_mass")},
      {"screening_mass_kg", summary_over_repeats(repeats, a + "/apparent_mass/screening_mass_kg/value")},
      {"screening_mass_over_final_fill_mass", summary_over_repeats(repeats, a + "/apparent_mass/screening_mass_over_final_fill_mass")},
      {"final_fill_mass_kg", summary_over_repeats(repeats, a + "/apparent_mass/final_fill_mass_kg")},
      {"repeats_with_overshoot", count_true(repeats, a + "/apparent_mass/overshoot_detected")},
      {"overshoot_tolerance", overshoot_tolerance},
      {"fill_mass_kg", per_index_summary(repeats, a + "/apparent_mass/fill_mass_kg")},
      {"apparent_over_fill_mass", per_index_summary(repeats, a + "/apparent_mass/apparent_over_fill_mass")}};
  s["apparent_mass"]["overshoot"] = overshoot_verdict(s["apparent_mass"]["max_apparent_over_fill_mass"]);
  s["saturation_model_free"] = {
      {"final_apparent_over_fill_mass", summary_over_repeats(repeats, a + "/saturation_model_free/final_apparent_over_fill_mass")},
      {"last_third_gain", summary_over_repeats(repeats, a + "/saturation_model_free/last_third_gain")}};
  s["wall"] = {{"mean_mobilisation", summary_over_repeats(repeats, a + "/wall/mean_mobilisation")},
               {"coulomb_fraction", summary_over_repeats(repeats, a + "/wall/coulomb_fraction")}};
  s["force_balance"] = {{"relative_rms_residual", summary_over_repeats(repeats, a + "/force_balance/relative_rms_residual")},
                        {"rms_residual_Pa_m", summary_over_repeats(repeats, a + "/force_balance/rms_residual_Pa_m")}};
  // k = D/(4 mu_w lambda) and s_h/lambda exist only where the repeat's Janssen fit gives lambda as an estimate
  // (usable_lambda in case_analysis): with lambda resolved in no repeat they were "no value", which the paper printed
  // "D/(4 mu_w lambda) = n/a (no estimate)"; they are not resolved, as that lambda is.
  auto resolved_only_with_lambda = [&](json summary) {
    if (summary.value("status", "") != "no value" || repeats.empty()) return summary;
    json out = not_resolved_json(repeats.size());
    out["repeats_with_value"] = 0;
    out["reason"] = "lambda not resolved in any repeat";
    return out;
  };
  json k;
  for (const char* q : {"k_from_bottom_fit", "k_from_profile_fit", "k_wall_measured", "k_from_wall_shear",
                        "wall_shear_over_vertical_stress"})
    k[q] = summary_over_repeats(repeats, a + "/stress_ratios/" + q);
  for (const char* q : {"k_from_bottom_fit", "k_from_profile_fit"}) k[q] = resolved_only_with_lambda(k[q]);
  s["stress_ratios"] = k;
  s["bottom_vs_internal"] = bottom_vs_internal_summary(repeats);
  // The extent is read on the slabs: each repeat places it within one slab spacing, the same spacing in every
  // repeat, so the case's uncertainty combines the repeats' scatter with that resolution (docs/fit.md
  // "Quantities read on a grid"); the repeats' s.e. alone gave D12 of the paper profile 23.700 +- 0.090 d on
  // 3 d slabs, its four repeats ending the region in the same slab.
  const json extent = grid_summary_over_repeats(repeats, a + "/hydrostatic_extent/extent_m",
                                                a + "/hydrostatic_extent/resolution_m");
  json extent_over_lambda = grid_summary_over_repeats(repeats, a + "/hydrostatic_extent/extent_over_janssen_lambda",
                                                      a + "/hydrostatic_extent/resolution_over_janssen_lambda");
  const std::string extent_status = extent.value("status", "");
  if (extent_status == "ok" || extent_status == "one repeat")  // an extent, but no lambda to measure it in
    extent_over_lambda = resolved_only_with_lambda(extent_over_lambda);
  s["hydrostatic_extent"] = {
      {"band", hydrostatic_band},
      {"extent_m", extent},
      {"extent_over_janssen_lambda", extent_over_lambda},
      {"janssen_extent_over_lambda", janssen_hydrostatic_extent_over_lambda()}};
  return s;
}

}  // namespace

// The measured plateau of the case (docs/fit.md "The measured plateau"): the repeats' mean of their last-third mean bottom
// stress, reported where the case's last-third gain shows the curve to have stopped rising (the upper end of the
// gain's 95 % interval, one repeat: its gain, below plateau_gain_threshold), else "not resolved" with the reason.
json plateau_summary(const json& repeats, const json& gain) {
  const std::size_t n = repeats.size();
  json s = summary_over_repeats(repeats, "/analyses/saturation_model_free/plateau_stress_Pa");
  double upper = not_available;
  const std::string status = gain.value("status", "");
  if (status == "ok") upper = number_or_nan(gain.at("ci95").at(1));
  if (status == "one repeat") upper = number_or_nan(gain.at("value"));
  const bool resolved = std::isfinite(upper) && upper < plateau_gain_threshold &&
                        (s.value("status", "") == "ok" || s.value("status", "") == "one repeat");
  if (!resolved) {
    s = not_resolved_json(n);
    s["reason"] = std::isfinite(upper)
                      ? "the last-third gain (" + std::string(status == "ok" ? "upper end of its 95 % interval " : "") +
                            number_text(upper) + ") is not below " + number_text(plateau_gain_threshold) +
                            ": the curve still rises"
                      : "no last-third gain";
  }
  s["resolved"] = resolved;
  s["gain_threshold"] = plateau_gain_threshold;
  s["gain_upper"] = upper;
  return s;
}

namespace {

// Janssen's and the preferred model's sigma_sat against the measured plateau, each as the repeats' S of
// sigma_sat / plateau - 1 (paired by repeat: one fill gives both); not resolved where the plateau or that
// sigma_sat is.
json saturation_estimates_json(const json& repeats, const json& bottom, const json& plateau) {
  const std::size_t n = repeats.size();
  const std::string preferred = bottom.at("preferred");
  json out = {{"preferred_model", preferred},
              {"janssen_saturation_stress_Pa", bottom.at("janssen").at("saturation_stress_Pa")},
              {"preferred_saturation_stress_Pa", bottom.at("preferred_saturation_stress_Pa")},
              {"plateau_stress_Pa", plateau}};
  auto over_plateau = [&](const std::string& model) {
    const json& sat = bottom.at(model).at("saturation_stress_Pa");
    const std::string st = sat.value("status", "");
    if (!plateau.at("resolved").get<bool>() || (st != "ok" && st != "one repeat")) return not_resolved_json(n);
    std::vector<double> v;
    for (const json& r : repeats)
      v.push_back(number_at(r, "/fits/bottom/" + model + "/estimates/saturation_stress_Pa/value") /
                      number_at(r, "/analyses/saturation_model_free/plateau_stress_Pa") - 1.0);
    return repeat_summary_json(v);
  };
  out["janssen_over_plateau"] = over_plateau("janssen");
  out["preferred_over_plateau"] = over_plateau(preferred);
  return out;
}

json case_summary(const json& repeats) {
  json s = {{"n_repeats", repeats.size()},
            {"interval", "mean over repeats +- t(0.975, n-1) sd/sqrt(n); std_error = sd/sqrt(n)"}};
  for (const char* source : {"bottom", "profile"}) s[source] = stress_source_summary(repeats, source);
  for (const char* ratio : {"k_mean", "k_rr", "k_wall"}) s["stress_ratio"][ratio] = stress_ratio_summary(repeats, ratio);
  s.update(analyses_summary(repeats));
  json& model_free = s["saturation_model_free"];
  model_free["plateau_stress_Pa"] = plateau_summary(repeats, model_free.at("last_third_gain"));
  s["saturation_estimates"] = saturation_estimates_json(repeats, s.at("bottom"), model_free.at("plateau_stress_Pa"));
  s["paired_differences"] =
      paired_differences_summary(repeats, s.at("bottom"), model_free.at("plateau_stress_Pa"), s.at("stress_ratios"));
  return s;
}

// The pooled profile pools the repeats' slabs: where a repeat keeps too few, the pooled curve has its few depths
// (the repeats' slabs lie at nearly the same depths) and is not fitted either; the reason names those repeats.
std::string pooled_profile_refused(const std::vector<std::string>& short_profiles, std::size_t n_repeats,
                                   const CaseSettings& cs) {
  if (short_profiles.empty()) return {};
  std::string files;
  for (const std::string& f : short_profiles) files += (files.empty() ? "" : ", ") + f;
  return "the profile of " + std::to_string(short_profiles.size()) + " of " + std::to_string(n_repeats) + " repeat" +
         (n_repeats == 1 ? "" : "s") + " (" + files + ") keeps fewer than " + std::to_string(cs.min_points) +
         " slabs (--min-points) " + counted_slabs_rule(cs);
}

}  // namespace

CaseResult analyse_case(const std::string& name, const std::vector<RunData>& runs, const CaseSettings& cs) {
  if (runs.empty()) throw InputError("case " + name + ": no run files given");
  check_same_case(runs);
  CaseSettings settings = cs;
  if (!std::isfinite(settings.min_profile_depth_m))
    settings.min_profile_depth_m = default_min_profile_depth_d * runs.front().particle_diameter_m;
  if (settings.min_profile_depth_m < 0.0)
    throw InputError("--min-profile-depth is " + std::to_string(settings.min_profile_depth_m) +
                     " m; expected a depth >= 0 m");
  const double min_depth = settings.min_profile_depth_m;
  CaseResult result;
  json repeats = json::array();
  CaseCurves pooled;
  std::vector<double> weight_densities, packing_fractions;
  std::vector<std::string> short_profiles;  // the repeats whose profile keeps too few slabs to fit
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& run = runs[i];
    const double gamma = measured_weight_density(run);
    weight_densities.push_back(gamma);
    packing_fractions.push_back(run.profile.bulk_packing_fraction);
    const CaseCurves curves = curves_of(run, min_depth);
    const ConvergenceLog log{&result.unconverged, run.file};
    json r = {{"file", run.file},
              {"seed", run.seed},
              {"program_version", run.program_version},
              {"bulk_packing_fraction", run.profile.bulk_packing_fraction},
              {"measured_weight_density_Pa_m", gamma},
              {"n_batches", run.batches.fill_height_m.size()},
              {"n_unsettled_batches",
               std::count(run.batches.settled.begin(), run.batches.settled.end(), std::int64_t{0})}};
    r["fits"] = fits_json(curves, stress_settings(run, gamma, settings), settings, log);
    if (r["fits"]["profile"]["status"] != "fitted") short_profiles.push_back(run.file);
    RepeatAnalysisInput in;
    in.run = &run;
    in.weight_density_Pa_m = gamma;
    in.min_profile_depth_m = min_depth;
    // The k = D/(4 mu_w lambda) and s_h/lambda of the analyses only from a lambda the fit gives as an estimate
    // (lambda_usable: determined by the data, off the solver's bounds); otherwise they are null, not a number.
    auto usable_lambda = [&](const char* source) {
      const json& f = r["fits"][source]["janssen"];
      return f.value("lambda_usable", false) ? number_or_nan(f["estimates"]["lambda_m"]["value"]) : not_available;
    };
    in.bottom_fit_lambda_m = usable_lambda("bottom");
    in.profile_fit_lambda_m = usable_lambda("profile");
    in.max_iterations = cs.max_iterations;
    r["analyses"] = repeat_analyses_json(in, &result.unconverged);
    repeats.push_back(r);
    append(pooled.bottom, curves.bottom);
    append(pooled.profile, curves.profile);
    append(pooled.k_mean, curves.k_mean);
    append(pooled.k_rr, curves.k_rr);
    append(pooled.k_wall, curves.k_wall);
    pooled.slab_height_m = std::max(pooled.slab_height_m, curves.slab_height_m);
  }
  const RunData& first = runs.front();
  // Pooled fits with fixed density use the mean measured rho_b g of the repeats.
  const double pooled_gamma = gsl_stats_mean(weight_densities.data(), 1, weight_densities.size());
  const ConvergenceLog pooled_log{&result.unconverged, "case " + name + " (pooled)"};

  json& j = result.json;
  j["schema"] = case_schema;
  j["program_version"] = JANSSEN_VERSION_STRING;
  j["case"] = name;
  j["settings"] = settings_json(settings);
  j["geometry"] = {{"diameter_m", first.diameter_m},
                   {"particle_diameter_m", first.particle_diameter_m},
                   {"diameter_over_particle_diameter", first.diameter_m / first.particle_diameter_m},
                   {"wall_friction", first.wall_friction},
                   {"particle_friction", first.particle_friction},
                   {"particle_density_kg_m3", first.particle_density_kg_m3},
                   {"gravity_m_s2", first.gravity_m_s2},
                   {"bulk_packing_fraction", mean_sd_json(packing_fractions)}};
  j["repeats"] = repeats;
  j["pooled"] = {{"measured_weight_density_Pa_m", pooled_gamma},
                 {"fits", fits_json(pooled, stress_settings(first, pooled_gamma, settings), settings, pooled_log,
                                    pooled_profile_refused(short_profiles, runs.size(), settings))}};
  j["over_repeats"] = over_repeats_json(repeats);
  j["summary"] = case_summary(repeats);
  j["converged"] = result.unconverged.empty();
  return result;
}

namespace {

// v to `digits` significant digits (%g): the summary's numbers to 6, its shares (the extrapolation notes' percentages,
// not values to recompute) to 3.
std::string significant_text(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string g6(double v) { return significant_text(v, 6); }

// "V +- SE UNIT" of one fit estimate {value, std_error}; "no value" where the value is null.
std::string estimate_text(const json& e, double scale, const std::string& unit) {
  const double v = number_or_nan(e.value("value", json())), se = number_or_nan(e.value("std_error", json()));
  if (!std::isfinite(v)) return "no value";
  return g6(v / scale) + (std::isfinite(se) ? " +- " + g6(se / scale) : std::string(" (no s.e.)")) + " " + unit;
}

// Why an S of summary/bottom/<model> is not resolved: its `reason`, else what its counts say (stress_source_summary,
// summary_over_repeats).
std::string not_resolved_reason(const json& s, const json& model_summary, bool is_lambda) {
  if (s.contains("reason") && s["reason"].is_string()) return s["reason"].get<std::string>();
  const std::size_t n = s.value("n", std::size_t{0});
  const std::string of_n = " of " + std::to_string(n) + " repeat" + (n == 1 ? "" : "s") + "; every repeat's is needed";
  if (s.contains("repeats_lambda_usable") && s["repeats_lambda_usable"].get<std::size_t>() < n)
    return "lambda usable in " + std::to_string(s["repeats_lambda_usable"].get<std::size_t>()) + of_n;
  if (s.contains("repeats_with_value")) return "a value in " + std::to_string(s["repeats_with_value"].get<std::size_t>()) + of_n;
  if (is_lambda && !model_summary.value("lambda_resolved", true))
    return n == 1 ? "one repeat, whose lambda is within 2 s.e. of 0; repeat-level errors need two repeats"
                  : "the repeats' 95 % interval of lambda includes 0";
  return "see the case file";
}

std::string percent_text(double fraction) { return significant_text(100.0 * fraction, 3); }

// A repeat's mark beside its sigma_sat where the fit's `saturation/extrapolated` is set (docs/fit.md, Statistics,
// the extrapolated sigma_sat): how far sigma_sat lies above the curve's largest measured stress, and that stress;
// "" otherwise.
std::string repeat_extrapolation_text(const json& fit) {
  const json& sat = fit.at("saturation");
  if (!sat.value("extrapolated", false)) return "";
  const double v = number_or_nan(fit.at("estimates").at("saturation_stress_Pa").value("value", json()));
  const double measured = number_or_nan(sat.value("max_measured_stress_Pa", json()));
  return " (extrapolated: " + percent_text(v / measured - 1.0) + " % above the largest measured stress, " + g6(measured) +
         " Pa)";
}

// The case's note under a sigma_sat it reports as a value while some repeats mark it extrapolated: in how many, and
// how far it lies from the measured plateau (summary/saturation_estimates/<which>_over_plateau, paired by repeat),
// with the plateau (docs/fit.md "What case prints"); "" where no repeat is extrapolated or sigma_sat has no value
// (a "not resolved" is no extrapolation of anything, as the tables' dagger).
std::string case_extrapolation_text(const json& model_summary, const json& sat, const json& over_plateau,
                                    const json& plateau) {
  const std::size_t k = model_summary.value("repeats_extrapolated", std::size_t{0}), n = sat.value("n", std::size_t{0});
  const std::string status = sat.value("status", "");
  if (k == 0 || (status != "ok" && status != "one repeat")) return "";
  std::string t = "    extrapolated in " + std::to_string(k) + " of " + std::to_string(n) + " repeat" + (n == 1 ? "" : "s");
  const std::string ps = plateau.value("status", "");
  if (ps != "ok" && ps != "one repeat") {
    const std::string reason = plateau.contains("reason") && plateau["reason"].is_string() ? plateau["reason"].get<std::string>()
                                                                                           : "see the case file";
    return t + "; the measured plateau not resolved (" + reason + ")\n";
  }
  const double r = number_or_nan(over_plateau.value("value", json())), r_se = number_or_nan(over_plateau.value("std_error", json()));
  const bool errors = over_plateau.value("status", "") == "ok" && ps == "ok";
  t += ": " + percent_text(std::fabs(r)) + (errors ? " +- " + percent_text(r_se) : "") + " % " + (r < 0.0 ? "below" : "above") +
       " the measured plateau, " + g6(number_or_nan(plateau.value("value", json())));
  if (errors) t += " +- " + g6(number_or_nan(plateau.value("std_error", json())));
  return t + " Pa\n";
}

// One S (docs/fit.md "Case summary") as text: "V +- SE UNIT (95 % CI [lo, hi], n repeats)", "V UNIT (error not
// resolved: one repeat; ...)", "not resolved (REASON)" or "no value".
std::string case_value_text(const json& s, const json& model_summary, double scale, const std::string& unit, bool is_lambda) {
  const std::string status = s.value("status", "");
  const double v = number_or_nan(s.value("value", json()));
  if (status == "ok" && std::isfinite(v)) {
    std::string t = g6(v / scale) + " +- " + g6(number_or_nan(s.value("std_error", json())) / scale) + " " + unit;
    t += " (";
    if (s.contains("ci95") && s["ci95"].is_array() && s["ci95"].size() == 2)
      t += "95 % CI [" + g6(number_or_nan(s["ci95"][0]) / scale) + ", " + g6(number_or_nan(s["ci95"][1]) / scale) + "], ";
    return t + std::to_string(s.value("n", std::size_t{0})) + " repeats)";
  }
  if (status == "one repeat" && std::isfinite(v))
    return g6(v / scale) + " " + unit + " (error not resolved: one repeat; repeat-level errors need two repeats)";
  if (status == "not resolved") return "not resolved (" + not_resolved_reason(s, model_summary, is_lambda) + ")";
  return status.empty() ? "no value" : status;
}

}  // namespace

std::string case_summary_text(const json& j, const std::string& path) {
  const double d = j.at("geometry").at("particle_diameter_m").get<double>();
  const json& repeats = j.at("repeats");
  std::ostringstream out;
  out << "janssen-fit: case " << j.at("case").get<std::string>() << ", " << repeats.size() << " repeat"
      << (repeats.size() == 1 ? "" : "s") << "; bottom-stress curve, lambda in particle diameters d = " << g6(d) << " m\n";
  for (std::size_t i = 0; i < repeats.size(); ++i) {
    const json& r = repeats[i];
    const json& bottom = r.at("fits").at("bottom");
    const json& jf = bottom.at("janssen");
    const json& est = jf.at("estimates");
    out << "  repeat " << i + 1 << " (" << std::filesystem::path(r.at("file").get<std::string>()).filename().string()
        << ", seed " << r.at("seed").dump() << "): ";
    // A lambda the fit does not resolve leaves sigma_sat = gamma lambda unresolved too: the line said "Janssen
    // sigma_sat = 3.08778e+06 +- 1.79151e+09 Pa (extrapolated: 9.28e+05 % above ...)" for a hydrostatic fill and
    // marked only lambda. It now says so first, with the fit's numbers after (the case file's, as before).
    if (jf.value("lambda_usable", true))
      out << "Janssen sigma_sat = " << estimate_text(est.at("saturation_stress_Pa"), 1.0, "Pa") << repeat_extrapolation_text(jf)
          << ", lambda = " << estimate_text(est.at("lambda_m"), d, "d");
    else
      out << "Janssen sigma_sat and lambda not resolved (lambda " << jf.value("lambda_status", "not usable")
          << "; the fit's sigma_sat = " << estimate_text(est.at("saturation_stress_Pa"), 1.0, "Pa")
          << ", lambda = " << estimate_text(est.at("lambda_m"), d, "d") << ")";
    out << "; preferred " << bottom.at("selection").at("preferred").get<std::string>() << '\n';
  }
  out << "  (repeat errors: the fit's own s.e.; the case's below are over the repeats, docs/fit.md)\n";
  const json& b = j.at("summary").at("bottom");
  const json& js = b.at("janssen");
  const json& estimates = j.at("summary").at("saturation_estimates");
  const json& plateau = estimates.at("plateau_stress_Pa");
  out << "  case Janssen sigma_sat: " << case_value_text(js.at("saturation_stress_Pa"), js, 1.0, "Pa", false) << '\n';
  out << case_extrapolation_text(js, js.at("saturation_stress_Pa"), estimates.at("janssen_over_plateau"), plateau);
  out << "  case Janssen lambda: " << case_value_text(js.at("lambda_m"), js, d, "d", true) << '\n';
  const std::string preferred = b.at("preferred").get<std::string>();
  out << "  case preferred model: " << preferred << '\n';
  if (preferred != "janssen") {
    const json& ps = b.at(preferred);
    out << "  case " << preferred << " sigma_sat: " << case_value_text(b.at("preferred_saturation_stress_Pa"), ps, 1.0, "Pa", false) << '\n';
    out << case_extrapolation_text(ps, b.at("preferred_saturation_stress_Pa"), estimates.at("preferred_over_plateau"), plateau);
    out << "  case " << preferred << " lambda: " << case_value_text(b.at("preferred_lambda_m"), ps, d, "d", true) << '\n';
  }
  if (!j.value("converged", true)) out << "  some fits did not converge (converged: false)\n";
  out << "janssen-fit: wrote " << path << '\n';
  return out.str();
}

}  // namespace janssen::fit
