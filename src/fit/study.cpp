#include "study.hpp"

#include <algorithm>
#include <iterator>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <gsl/gsl_fit.h>

#include "case_analysis.hpp"
#include "fit.hpp"
#include "latex.hpp"
#include "run_file.hpp"

namespace janssen::fit {

using nlohmann::json;

CaseFile read_case_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open case file");
  CaseFile c{path, {}};
  try {
    c.json = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!c.json.is_object() || c.json.value("schema", "") != case_schema)
    throw InputError(path + ": not a janssen-fit case file (schema must be '" + std::string(case_schema) + "')");
  return c;
}

namespace {

const char* const sources[] = {"bottom", "profile"};
const char* const ratios[] = {"k_mean", "k_rr", "k_wall"};

const json& at(const CaseFile& c, const std::string& pointer) {
  const json::json_pointer p(pointer);
  if (!c.json.contains(p)) throw InputError(c.path + ": missing '" + pointer + "' in case file");
  return c.json.at(p);
}

Estimate estimate_at(const CaseFile& c, const std::string& pointer) {
  const json& e = at(c, pointer);
  return {number_or_nan(e.value("value", json())), number_or_nan(e.value("std_error", json()))};
}

// What the study uses of one case: pooled fits, repeat summaries and the geometry.
struct CaseRow {
  std::string name, letters;
  double diameter_m = 0, particle_diameter_m = 0, wall_friction = 0, packing_fraction = 0;
  std::size_t repeats = 0;
  json fits;          // /pooled/fits
  json over_repeats;  // /over_repeats
};

CaseRow row_of(const CaseFile& c) {
  CaseRow r;
  r.name = at(c, "/case").get<std::string>();
  try {
    r.letters = latex::letters_only(r.name);
  } catch (const std::invalid_argument& e) {
    throw InputError(c.path + ": " + e.what());
  }
  r.diameter_m = number_or_nan(at(c, "/geometry/diameter_m"));
  r.particle_diameter_m = number_or_nan(at(c, "/geometry/particle_diameter_m"));
  r.wall_friction = number_or_nan(at(c, "/geometry/wall_friction"));
  r.packing_fraction = number_or_nan(at(c, "/geometry/bulk_packing_fraction/mean"));
  r.repeats = at(c, "/over_repeats/n_repeats").get<std::size_t>();
  // Touch every field the study reads so a truncated file fails here, naming the field.
  for (const char* s : sources)
    for (StressModel m : all_stress_models())
      for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"})
        estimate_at(c, std::string("/pooled/fits/") + s + "/" + model_key(m) + "/estimates/" + q);
  for (const char* k : ratios) estimate_at(c, std::string("/pooled/fits/stress_ratio/") + k + "/estimates/k_inf");
  r.fits = at(c, "/pooled/fits");
  r.over_repeats = at(c, "/over_repeats");
  return r;
}

Estimate estimate_in(const json& fit_json, const std::string& name) {
  const json& e = fit_json.at("estimates").value(name, json::object());
  return {number_or_nan(e.value("value", json())), number_or_nan(e.value("std_error", json()))};
}

// ---- trends ----
struct TrendPoint {
  std::string case_name;
  double x;
  Estimate y;
};

// Weighted straight line y = c0 + c1 x with weights 1/se^2 (gsl_fit_wlinear); the covariance is the one
// implied by the weights, and chi^2/dof says whether the scatter exceeds the stated errors.
json weighted_line_json(const std::vector<TrendPoint>& points) {
  std::vector<double> x, y, w;
  json used = json::array(), skipped = json::array();
  for (const TrendPoint& p : points) {
    if (std::isfinite(p.y.value) && std::isfinite(p.y.std_error) && p.y.std_error > 0.0) {
      x.push_back(p.x);
      y.push_back(p.y.value);
      w.push_back(1.0 / (p.y.std_error * p.y.std_error));
      used.push_back(p.case_name);
    } else {
      skipped.push_back(p.case_name);
    }
  }
  json out = {{"cases", used}, {"cases_without_uncertainty", skipped}, {"n_points", x.size()}};
  const std::set<double> distinct(x.begin(), x.end());
  if (distinct.size() < 2) return out;
  double c0, c1, cov00, cov01, cov11, chisq;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chisq);
  const std::size_t dof = x.size() - 2;
  out["intercept"] = {{"value", c0}, {"std_error", std::sqrt(cov00)}};
  out["slope"] = {{"value", c1}, {"std_error", std::sqrt(cov11)}};
  out["covariance_intercept_slope"] = cov01;
  out["chi2"] = chisq;
  out["dof"] = dof;
  out["reduced_chi2"] = dof > 0 ? chisq / static_cast<double>(dof) : not_available;
  return out;
}

struct Trend {
  std::string source, relation, group_label, group_letters;
  json result;
};

// Groups cases by a key (to 6 significant digits) and fits sigma_sat against x(case) per group.
template <class Key, class X>
std::vector<Trend> trends_by(const std::vector<CaseRow>& rows, const std::string& relation, Key key, X x,
                             const std::string& group_prefix) {
  std::vector<Trend> out;
  for (const char* source : sources) {
    std::map<std::string, std::vector<TrendPoint>> groups;
    for (const CaseRow& r : rows)
      groups[latex::compact(key(r))].push_back(
          {r.name, x(r), estimate_in(r.fits.at(source).at("janssen"), "saturation_stress_Pa")});
    for (const auto& [label, points] : groups) {
      json result = weighted_line_json(points);
      if (!result.contains("slope")) continue;  // fewer than two distinct x in this group
      out.push_back({source, relation, label, group_prefix + latex::letters_only(label), result});
    }
  }
  return out;
}

std::vector<Trend> all_trends(const std::vector<CaseRow>& rows) {
  auto d_in_particles = [](const CaseRow& r) { return r.diameter_m / r.particle_diameter_m; };
  // D in particle diameters, as on the figures' axes: the slope is in Pa per d (one unit system in the paper).
  auto trends = trends_by(rows, "saturation_stress_vs_diameter", [](const CaseRow& r) { return r.wall_friction; },
                          d_in_particles, "Mu");
  auto by_mu = trends_by(rows, "saturation_stress_vs_inverse_wall_friction", d_in_particles,
                         [](const CaseRow& r) { return 1.0 / r.wall_friction; }, "D");
  trends.insert(trends.end(), by_mu.begin(), by_mu.end());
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

Estimate in_particle_diameters(Estimate e, double d) { return {e.value / d, e.std_error / d}; }

void add_case_macros(latex::MacroFile& m, const CaseRow& r) {
  const std::string suffix = "Case" + r.letters;
  const double d = r.particle_diameter_m;
  m.add("DiameterOverD" + suffix, latex::significant(r.diameter_m / d, 3));
  m.add("WallFriction" + suffix, latex::significant(r.wall_friction, 3));
  m.add("PackingFraction" + suffix, latex::significant(r.packing_fraction, 3));
  m.add("Repeats" + suffix, std::to_string(r.repeats));
  for (const char* source : sources) {
    const std::string src = capitalised(source);
    const json& fits = r.fits.at(source);
    for (StressModel model : all_stress_models()) {
      const json& f = fits.at(model_key(model));
      const std::string p = src + model_macro_name(model);
      const Estimate sat = estimate_in(f, "saturation_stress_Pa");
      m.add_with_error(p + "SatStress", suffix, sat.value, sat.std_error);
      const Estimate lambda = in_particle_diameters(estimate_in(f, "lambda_m"), d);
      m.add_with_error(p + "Lambda", suffix, lambda.value, lambda.std_error);
      const Estimate k = estimate_in(f, "janssen_k");
      m.add_with_error(p + "K", suffix, k.value, k.std_error);
      if (has_hydrostatic_depth(model)) {
        const Estimate l = in_particle_diameters(estimate_in(f, "hydrostatic_depth_m"), d);
        m.add_with_error(p + "Depth", suffix, l.value, l.std_error);
        const Estimate l_over_diameter{l.value * d / r.diameter_m, l.std_error * d / r.diameter_m};
        m.add_with_error(p + "DepthOverDiameter", suffix, l_over_diameter.value, l_over_diameter.std_error);
        m.add(p + "DeltaIC" + suffix,
              latex::significant(number_or_nan(fits.at("selection").at(model_key(model)).at("delta")), 3));
      }
      m.add(p + "Saturated" + suffix, f.at("saturation").at("saturated").get<bool>() ? "yes" : "no");
      const json& rep = r.over_repeats.at(source).at(model_key(model)).at("saturation_stress_Pa");
      const auto [mean, sd] = latex::rounded(number_or_nan(rep.at("mean")), number_or_nan(rep.at("sd")));
      m.add(p + "SatStressRepMean" + suffix, mean);
      m.add(p + "SatStressRepSd" + suffix, sd);
    }
    m.add(src + "PreferredModel" + suffix, model_text(fits.at("selection").at("preferred").get<std::string>()));
  }
  for (const char* ratio : ratios) {
    const json& f = r.fits.at("stress_ratio").at(ratio);
    const std::string p = capitalised(ratio);  // KMean, KRr, KWall
    const Estimate inf = estimate_in(f, "k_inf"), zero = estimate_in(f, "k_0");
    const Estimate decay = in_particle_diameters(estimate_in(f, "decay_length_m"), d);
    m.add_with_error(p + "Inf", suffix, inf.value, inf.std_error);
    m.add_with_error(p + "Zero", suffix, zero.value, zero.std_error);
    m.add_with_error(p + "DecayLength", suffix, decay.value, decay.std_error);
  }
}

// chi^2/nu of a trend, or why there is none (a line through two points has no degree of freedom left).
std::string reduced_chi2_text(const json& result) {
  const double chi2 = number_or_nan(result.value("reduced_chi2", json()));
  if (std::isfinite(chi2)) return latex::significant(chi2, 3);
  return latex::not_available(result.value("dof", 0) == 0 ? "no degree of freedom" : "not finite");
}

void add_trend_macros(latex::MacroFile& m, const Trend& t) {
  const std::string relation =
      t.relation == "saturation_stress_vs_diameter" ? "SatStressVsDiameter" : "SatStressVsInverseFriction";
  const std::string prefix = "Trend" + capitalised(t.source) + relation;
  const std::string suffix = "Group" + t.group_letters;
  for (const char* coeff : {"slope", "intercept"}) {
    const Estimate e{number_or_nan(t.result.at(coeff).at("value")), number_or_nan(t.result.at(coeff).at("std_error"))};
    m.add_with_error(prefix + capitalised(coeff), suffix, e.value, e.std_error);
  }
  m.add(prefix + "ReducedChiSq" + suffix, reduced_chi2_text(t.result));
  m.add(prefix + "Points" + suffix, std::to_string(t.result.at("n_points").get<std::size_t>()));
}

// ---- tables ----
std::string pm(const Estimate& e) { return latex::plus_minus(e.value, e.std_error); }

std::string saturation_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Pooled Janssen fits (janssen-fit study). sigma_sat in Pa, lambda in particle diameters d.\n"
    << "\\begin{tabular}{lrrr|rrr|rrr}\n\\hline\n"
    << "case & $D/d$ & $\\mu_w$ & $\\phi$ & \\multicolumn{3}{c|}{bottom} & \\multicolumn{3}{c}{profile} \\\\\n"
    << " & & & & $\\sigma_\\mathrm{sat}$ (Pa) & $\\lambda/d$ & $k$ & $\\sigma_\\mathrm{sat}$ (Pa) & $\\lambda/d$ & $k$ \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    t << latex::escape_text(r.name) << " & " << latex::significant(r.diameter_m / r.particle_diameter_m, 3) << " & "
      << latex::significant(r.wall_friction, 3) << " & " << latex::significant(r.packing_fraction, 3);
    for (const char* source : sources) {
      const json& f = r.fits.at(source).at("janssen");
      t << " & " << pm(estimate_in(f, "saturation_stress_Pa")) << " & "
        << pm(in_particle_diameters(estimate_in(f, "lambda_m"), r.particle_diameter_m)) << " & "
        << pm(estimate_in(f, "janssen_k"));
    }
    t << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

std::string modified_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Pooled modified Janssen fits (janssen-fit study): l and lambda in particle diameters d;\n"
    << "% Delta = criterion(Janssen) - criterion(modified), positive favours the modified model.\n"
    << "\\begin{tabular}{ll|rrr|rrr|l}\n\\hline\n"
    << "case & data & \\multicolumn{3}{c|}{hydrostatic top} & \\multicolumn{3}{c|}{continuous slope} & preferred \\\\\n"
    << " & & $l/d$ & $\\lambda/d$ & $\\Delta$ & $l/d$ & $\\lambda/d$ & $\\Delta$ & \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    for (const char* source : sources) {
      const json& fits = r.fits.at(source);
      t << latex::escape_text(r.name) << " & " << source;
      for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope}) {
        const json& f = fits.at(model_key(m));
        t << " & " << pm(in_particle_diameters(estimate_in(f, "hydrostatic_depth_m"), r.particle_diameter_m)) << " & "
          << pm(in_particle_diameters(estimate_in(f, "lambda_m"), r.particle_diameter_m)) << " & "
          << latex::significant(number_or_nan(fits.at("selection").at(model_key(m)).at("delta")), 3);
      }
      t << " & " << model_text(fits.at("selection").at("preferred").get<std::string>()) << " \\\\\n";
    }
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

std::string stress_ratio_table(const std::vector<CaseRow>& rows) {
  std::ostringstream t;
  t << "% Pooled fits of k(s) = k_inf + (k_0 - k_inf) exp(-s/ell) (janssen-fit study); ell in particle diameters d.\n"
    << "\\begin{tabular}{lrr|rrr|rrr|rrr}\n\\hline\n"
    << "case & $D/d$ & $\\mu_w$ & \\multicolumn{3}{c|}{$k_\\mathrm{mean}$} & \\multicolumn{3}{c|}{$k_{rr}$} & "
       "\\multicolumn{3}{c}{$k_\\mathrm{wall}$} \\\\\n"
    << " & & & $k_\\infty$ & $k_0$ & $\\ell/d$ & $k_\\infty$ & $k_0$ & $\\ell/d$ & $k_\\infty$ & $k_0$ & $\\ell/d$ \\\\\n\\hline\n";
  for (const CaseRow& r : rows) {
    t << latex::escape_text(r.name) << " & " << latex::significant(r.diameter_m / r.particle_diameter_m, 3) << " & "
      << latex::significant(r.wall_friction, 3);
    for (const char* ratio : ratios) {
      const json& f = r.fits.at("stress_ratio").at(ratio);
      t << " & " << pm(estimate_in(f, "k_inf")) << " & " << pm(estimate_in(f, "k_0")) << " & "
        << pm(in_particle_diameters(estimate_in(f, "decay_length_m"), r.particle_diameter_m));
    }
    t << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

std::string trend_table(const std::vector<Trend>& trends) {
  std::ostringstream t;
  t << "% Weighted linear fits sigma_sat = c0 + c1 x (janssen-fit study, gsl_fit_wlinear, weights 1/se^2).\n"
    << "% x = D/d (fixed mu_w) or x = 1/mu_w (fixed D/d); c0 in Pa, c1 in Pa per d or Pa.\n"
    << "\\begin{tabular}{lllrrrr}\n\\hline\n"
    << "data & relation & group & $c_0$ & $c_1$ & $\\chi^2/\\nu$ & points \\\\\n\\hline\n";
  for (const Trend& tr : trends) {
    const bool by_d = tr.relation == "saturation_stress_vs_diameter";
    const Estimate c0{number_or_nan(tr.result["intercept"]["value"]), number_or_nan(tr.result["intercept"]["std_error"])};
    const Estimate c1{number_or_nan(tr.result["slope"]["value"]), number_or_nan(tr.result["slope"]["std_error"])};
    t << tr.source << " & " << (by_d ? "$\\sigma_\\mathrm{sat}(D)$" : "$\\sigma_\\mathrm{sat}(1/\\mu_w)$") << " & "
      << (by_d ? "$\\mu_w = " : "$D/d = ") << tr.group_label << "$ & " << pm(c0) << " & " << pm(c1) << " & "
      << reduced_chi2_text(tr.result) << " & " << tr.result["n_points"].get<std::size_t>()
      << " \\\\\n";
  }
  t << "\\hline\n\\end{tabular}\n";
  return t.str();
}

json case_summary_json(const CaseRow& r) {
  json s = {{"case", r.name},           {"macro_letters", r.letters},          {"diameter_m", r.diameter_m},
            {"wall_friction", r.wall_friction}, {"bulk_packing_fraction", r.packing_fraction}, {"repeats", r.repeats}};
  for (const char* source : sources) {
    for (StressModel m : all_stress_models()) {
      const json& f = r.fits.at(source).at(model_key(m));
      s[source][model_key(m)] = {{"saturation_stress_Pa", f.at("estimates").at("saturation_stress_Pa")},
                                 {"lambda_m", f.at("estimates").at("lambda_m")},
                                 {"janssen_k", f.at("estimates").at("janssen_k")},
                                 {"saturated", f.at("saturation").at("saturated")}};
      if (has_hydrostatic_depth(m)) s[source][model_key(m)]["hydrostatic_depth_m"] = f.at("estimates").at("hydrostatic_depth_m");
    }
    s[source]["preferred"] = r.fits.at(source).at("selection").at("preferred");
  }
  for (const char* ratio : ratios) s["stress_ratio"][ratio] = r.fits.at("stress_ratio").at(ratio).at("estimates");
  return s;
}

}  // namespace

StudyOutput analyse_study(const std::vector<CaseFile>& cases, const std::set<std::string>& trend_exclude) {
  if (cases.empty()) throw InputError("study: no case files given");
  std::vector<CaseRow> rows;
  std::map<std::string, std::string> letters_to_file;
  for (const CaseFile& c : cases) {
    rows.push_back(row_of(c));
    const auto [it, fresh] = letters_to_file.emplace(rows.back().letters, c.path);
    if (!fresh)
      throw InputError(c.path + ": case '" + rows.back().name + "' gives the macro letters '" + rows.back().letters +
                       "' already used by " + it->second);
  }
  for (const std::string& name : trend_exclude)
    if (std::none_of(rows.begin(), rows.end(), [&](const CaseRow& r) { return r.name == name; }))
      throw InputError("study: --trend-exclude names '" + name + "', which is not one of the cases given");
  std::vector<CaseRow> trend_rows;
  std::copy_if(rows.begin(), rows.end(), std::back_inserter(trend_rows),
               [&](const CaseRow& r) { return trend_exclude.count(r.name) == 0; });
  const std::vector<Trend> trends = all_trends(trend_rows);

  StudyOutput out;
  out.json["schema"] = study_schema;
  out.json["program_version"] = JANSSEN_VERSION_STRING;
  for (const CaseFile& c : cases) out.json["case_files"].push_back(c.path);
  for (const CaseRow& r : rows) out.json["cases"].push_back(case_summary_json(r));
  out.json["trends"] = json::array();
  for (const Trend& t : trends)
    out.json["trends"].push_back({{"source", t.source}, {"relation", t.relation}, {"group", t.group_label},
                                  {"macro_group", t.group_letters}, {"fit", t.result}});

  latex::MacroFile macros;
  macros.add("StudyCases", std::to_string(rows.size()));
  for (const CaseRow& r : rows) add_case_macros(macros, r);
  for (const Trend& t : trends) add_trend_macros(macros, t);
  out.macros = macros.text(
      "Generated by janssen-fit study " + std::string(JANSSEN_VERSION_STRING) +
      "; do not edit.\nNaming scheme: docs/fit.md. Lengths lambda, l, ell are in particle diameters d, stresses in Pa.");
  out.tables["table-saturation.tex"] = saturation_table(rows);
  out.tables["table-modified.tex"] = modified_table(rows);
  out.tables["table-stress-ratio.tex"] = stress_ratio_table(rows);
  out.tables["table-trends.tex"] = trend_table(trends);
  return out;
}

}  // namespace janssen::fit
