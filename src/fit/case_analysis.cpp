#include "case_analysis.hpp"

#include <cmath>
#include <stdexcept>

#include <gsl/gsl_statistics_double.h>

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
  return {{"model", model_key(f.model)},
          {"density", density_key(f.density)},
          {"free_parameters", free},
          {"solver", solver_json(f.solver)},
          {"estimates", estimates},
          {"statistics", statistics_json(f.statistics)},
          {"saturation",
           {{"max_depth_m", f.max_depth_m},
            {"depth_over_lambda", f.depth_over_lambda},
            {"lambda_relative_error", f.lambda_relative_error},
            {"saturated", f.saturated}}}};
}

json stress_ratio_fit_json(const StressRatioFit& f) {
  return {{"model", "k_inf + (k_0 - k_inf) exp(-s / decay_length)"},
          {"solver", solver_json(f.solver)},
          {"estimates",
           {{"k_inf", estimate_json(f.k_inf)}, {"k_0", estimate_json(f.k_0)},
            {"decay_length_m", estimate_json(f.decay_length_m)}}},
          {"decay_length_bound_m", f.decay_length_bound_m},
          {"decay_resolved", f.decay_resolved},
          {"statistics", statistics_json(f.statistics)}};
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

Curve deeper_than(const std::vector<double>& depth, const std::vector<double>& value, double min_depth) {
  Curve c;
  for (std::size_t k = 0; k < depth.size(); ++k) {
    if (depth[k] <= min_depth || !std::isfinite(value[k])) continue;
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
};

CaseCurves curves_of(const RunData& run, double min_depth) {
  CaseCurves c;
  c.bottom = Curve{run.batches.fill_height_m, run.batches.bottom_stress_Pa};
  const SlabProfile& p = run.profile;
  c.profile = deeper_than(p.depth_m, p.sigma_zz_Pa, min_depth);
  c.k_mean = deeper_than(p.depth_m, p.k_mean, min_depth);
  c.k_rr = deeper_than(p.depth_m, p.k_rr, min_depth);
  c.k_wall = deeper_than(p.depth_m, p.k_wall, min_depth);
  return c;
}

void require_points(const Curve& c, std::size_t min_points, const std::string& where, const std::string& what) {
  if (c.depth_m.size() < min_points)
    throw InputError(where + ": " + what + " has " + std::to_string(c.depth_m.size()) + " usable points, at least " +
                     std::to_string(min_points) + " needed (too few points)");
}

json fits_json(const CaseCurves& c, const StressFitSettings& fs, const CaseSettings& cs, const ConvergenceLog& log) {
  const std::string profile_name = "/profile/" + cs.assignment;
  require_points(c.bottom, cs.min_points, log.where, "/batches (bottom stress against fill height)");
  require_points(c.profile, cs.min_points, log.where, profile_name + "/sigma_zz_Pa");
  json out;
  out["bottom"] = stress_curve_json(c.bottom, fs, cs, log, "bottom");
  out["profile"] = stress_curve_json(c.profile, fs, cs, log, "profile");
  json ratios;
  for (const auto& [key, curve] : {std::pair{"k_mean", &c.k_mean}, {"k_rr", &c.k_rr}, {"k_wall", &c.k_wall}}) {
    require_points(*curve, cs.min_points, log.where, profile_name + "/" + key);
    const StressRatioFit f = fit_stress_ratio_profile(*curve, cs.max_iterations);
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

void check_same_case(const std::vector<RunData>& runs) {
  const RunData& first = runs.front();
  auto differs = [](double a, double b) { return std::fabs(a - b) > 1e-9 * std::max(std::fabs(a), std::fabs(b)); };
  for (const RunData& r : runs) {
    if (differs(r.diameter_m, first.diameter_m) || differs(r.wall_friction, first.wall_friction) ||
        differs(r.particle_friction, first.particle_friction) || differs(r.gravity_m_s2, first.gravity_m_s2) ||
        differs(r.particle_density_kg_m3, first.particle_density_kg_m3))
      throw InputError(r.file + ": diameter, friction, gravity or particle density differ from " + first.file +
                       "; the repeats of one case must share them");
  }
}

json mean_sd_json(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  json j = {{"n", values.size()}, {"mean", not_available}, {"sd", not_available}};
  if (!values.empty()) j["mean"] = gsl_stats_mean(values.data(), 1, values.size());
  if (values.size() >= 2) j["sd"] = gsl_stats_sd(values.data(), 1, values.size());  // n - 1 in the denominator
  return j;
}

// Mean and standard deviation over repeats of every estimate, keyed like the fits themselves.
json over_repeats_json(const json& repeats) {
  json out = {{"n_repeats", repeats.size()}};
  auto summarise = [&](const std::string& source, const std::string& fit_key) {
    json summary;
    const json& first = repeats.front()["fits"][source][fit_key]["estimates"];
    for (const auto& [name, unused] : first.items()) {
      std::vector<double> values;
      for (const json& r : repeats) values.push_back(number_or_nan(r["fits"][source][fit_key]["estimates"][name]["value"]));
      summary[name] = mean_sd_json(values);
    }
    return summary;
  };
  for (const char* source : {"bottom", "profile"}) {
    for (StressModel m : all_stress_models()) out[source][model_key(m)] = summarise(source, model_key(m));
    for (StressModel m : all_stress_models()) {
      if (m == StressModel::Janssen) continue;
      std::size_t justified = 0;
      for (const json& r : repeats) justified += r["fits"][source]["selection"][model_key(m)]["justified"].get<bool>() ? 1 : 0;
      out[source]["selection"][model_key(m)]["repeats_justified"] = justified;
    }
  }
  for (const char* ratio : {"k_mean", "k_rr", "k_wall"}) out["stress_ratio"][ratio] = summarise("stress_ratio", ratio);
  return out;
}

json settings_json(const CaseSettings& cs) {
  return {{"profile_assignment", cs.assignment},
          {"density", density_key(cs.density)},
          {"criterion", criterion_key(cs.criterion)},
          {"selection_threshold", cs.selection_threshold},
          {"min_points", cs.min_points},
          {"min_profile_depth_m", cs.min_profile_depth_m},
          {"max_iterations", cs.max_iterations},
          {"saturation",
           {{"min_depth_over_lambda", cs.saturation.min_depth_over_lambda},
            {"max_lambda_relative_error", cs.saturation.max_lambda_relative_error}}}};
}

}  // namespace

CaseResult analyse_case(const std::string& name, const std::vector<RunData>& runs, const CaseSettings& cs) {
  if (runs.empty()) throw InputError("case " + name + ": no run files given");
  check_same_case(runs);
  CaseResult result;
  json repeats = json::array();
  CaseCurves pooled;
  std::vector<double> weight_densities, packing_fractions;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& run = runs[i];
    const double gamma = measured_weight_density(run);
    weight_densities.push_back(gamma);
    packing_fractions.push_back(run.profile.bulk_packing_fraction);
    const CaseCurves curves = curves_of(run, cs.min_profile_depth_m);
    const ConvergenceLog log{&result.unconverged, run.file};
    json r = {{"file", run.file},
              {"seed", run.seed},
              {"program_version", run.program_version},
              {"bulk_packing_fraction", run.profile.bulk_packing_fraction},
              {"measured_weight_density_Pa_m", gamma},
              {"n_batches", run.batches.fill_height_m.size()},
              {"n_unsettled_batches",
               std::count(run.batches.settled.begin(), run.batches.settled.end(), std::int64_t{0})}};
    r["fits"] = fits_json(curves, stress_settings(run, gamma, cs), cs, log);
    repeats.push_back(r);
    append(pooled.bottom, curves.bottom);
    append(pooled.profile, curves.profile);
    append(pooled.k_mean, curves.k_mean);
    append(pooled.k_rr, curves.k_rr);
    append(pooled.k_wall, curves.k_wall);
  }
  const RunData& first = runs.front();
  // Pooled fits with fixed density use the mean measured rho_b g of the repeats.
  const double pooled_gamma = gsl_stats_mean(weight_densities.data(), 1, weight_densities.size());
  const ConvergenceLog pooled_log{&result.unconverged, "case " + name + " (pooled)"};

  json& j = result.json;
  j["schema"] = case_schema;
  j["program_version"] = JANSSEN_VERSION_STRING;
  j["case"] = name;
  j["settings"] = settings_json(cs);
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
                 {"fits", fits_json(pooled, stress_settings(first, pooled_gamma, cs), cs, pooled_log)}};
  j["over_repeats"] = over_repeats_json(repeats);
  j["converged"] = result.unconverged.empty();
  return result;
}

}  // namespace janssen::fit
