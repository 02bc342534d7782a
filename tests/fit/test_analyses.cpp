// The estimators of issue 17 (docs/fit.md "Statistics" and "Analyses"): k(s) with a slab-height bound, k_inf
// at 0, unresolved decays reported as such; a monotone modified Janssen model whose l is reported only where
// resolved; the extrapolation mark; and, through the built program on synthetic run files, the apparent mass,
// the overshoot, the wall analyses, the slab force balance, the bottom-vs-internal comparison, one-repeat
// cases, the --min-profile-depth default and the trends' chi^2 scaling. Each estimator is tested on data where
// it must report the thing and on data where it must not.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analyses.hpp"
#include "case_analysis.hpp"
#include "fit.hpp"
#include "repeats.hpp"
#include "synthetic.hpp"

namespace {

using namespace janssen::fit;
using nlohmann::json;
using synthetic::RunFileSpec;
using synthetic::Silo;

// ---- k(s) ----

// Two repeats whose free surfaces differ by 0.3 slab: pooled, their depths interleave at 0.3 and 0.7 slab.
// The profile is flat below a high top slab, so the decay is shorter than a slab. The bound must stay the
// slab height (the old bound, the closest spacing of the pooled depths, fell to 0.3 slab), the fit must end
// on it and say the decay is not resolved, and k_inf must be the plateau.
TEST(StressRatioBound, OffsetSurfacesKeepTheSlabHeightAsBound) {
  const double slab = 0.006, plateau = 0.8;
  synthetic::Rng rng(5);
  Curve pooled;
  for (double offset : {0.0, 0.3 * slab}) {
    for (int i = 0; i < 15; ++i) {
      const double depth = 0.5 * slab + offset + slab * i;
      pooled.depth_m.push_back(depth);
      pooled.value.push_back(i == 0 ? 1.6 : plateau + rng.gaussian(0.02));
    }
  }
  const StressRatioFit f = fit_stress_ratio_profile(pooled, slab);
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  EXPECT_DOUBLE_EQ(f.decay_length_bound_m, slab);
  EXPECT_TRUE(f.decay_at_lower_bound);
  EXPECT_FALSE(f.decay_resolved);
  // 28 plateau points of noise 0.02: standard error 0.004. At the bound the top excess (0.8) still decays only
  // by e^-1 per slab, so the slabs below the top ones carry part of it and pull k_inf by ~0.02; 0.04 allows both.
  EXPECT_NEAR(f.k_inf.value, plateau, 0.04);
}

// A k that falls linearly over the whole profile has no plateau: the exponential fit runs its decay length
// beyond the data (the ci paper's "0 +- 13000"), and must say "not resolved"; the straight line fits better.
TEST(StressRatioBound, LinearProfileIsNotResolvedAndTheLineWins) {
  synthetic::Rng rng(7);
  const Curve c = synthetic::curve(synthetic::depths(30, 0.2), [](double s) { return 0.9 - 1.5 * s; }, 0.01, rng);
  const StressRatioFit f = fit_stress_ratio_profile(c, 0.2 / 30);
  EXPECT_FALSE(f.decay_resolved) << "ell = " << f.decay_length_m.value << " +- " << f.decay_length_m.std_error;
  EXPECT_LT(f.line_statistics.aicc, f.statistics.aicc + 2.0);  // no substantial gain over the line
}

// k falling towards a negative asymptote: k_inf stops at its bound 0 and says so; a decay to 0.5 does not.
TEST(StressRatioBound, KInfIsBoundedAtZeroAndFlagged) {
  synthetic::Rng rng(9);
  const Curve toward_negative = synthetic::curve(synthetic::depths(30, 0.2),
                                                 [](double s) { return synthetic::stress_ratio(s, -0.4, 0.9, 0.1); }, 0.005, rng);
  const StressRatioFit f = fit_stress_ratio_profile(toward_negative, 0.2 / 30);
  EXPECT_GE(f.k_inf.value, 0.0);
  EXPECT_TRUE(f.k_inf_at_bound);
  const Curve to_half = synthetic::curve(synthetic::depths(30, 0.2),
                                         [](double s) { return synthetic::stress_ratio(s, 0.5, 0.9, 0.03); }, 0.005, rng);
  const StressRatioFit g = fit_stress_ratio_profile(to_half, 0.2 / 30);
  EXPECT_FALSE(g.k_inf_at_bound);
  EXPECT_TRUE(g.decay_resolved);
}

// ---- the case summary over repeats ----

// One repeat's k(s) fit as the case file holds it (stress_ratio_fit_json): the solver's numbers under
// raw_estimates, the reported ones under estimates (null where the repeat's own fit does not resolve the
// decay). `resolved` is the repeat's own verdict (ell > 2 of its fit's standard errors, among others).
json ratio_repeat(bool resolved, double k_inf, double ell, double k_0 = 1.0, bool at_slab_bound = false,
                  bool k_inf_at_bound = false) {
  const json raw = {{"k_inf", {{"value", k_inf}, {"std_error", 0.01}}},
                    {"k_0", {{"value", k_0}, {"std_error", 0.05}}},
                    {"decay_length_m", {{"value", ell}, {"std_error", resolved ? 0.005 : 0.03}}}};
  json reported = raw;
  if (!resolved) {
    reported["k_0"] = reported["decay_length_m"] = {{"value", nullptr}, {"std_error", nullptr}};
    if (!at_slab_bound) reported["k_inf"] = {{"value", nullptr}, {"std_error", nullptr}};
  }
  json r;
  r["fits"]["stress_ratio"]["k_wall"] = {
      {"decay_resolved", resolved}, {"decay_at_lower_bound", at_slab_bound}, {"exponential_better_than_line", true},
      {"k_inf_at_bound", k_inf_at_bound}, {"max_depth_m", 0.25},
      {"solver", {{"converged", true}, {"covariance_ok", true}}}, {"estimates", reported}, {"raw_estimates", raw}};
  return r;
}

double mean_of(std::initializer_list<double> v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// sd / sqrt(n), the sd with n - 1 in the denominator: the repeat summary's standard error.
double standard_error_of(std::initializer_list<double> v) {
  const double m = mean_of(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  const double n = static_cast<double>(v.size());
  return std::sqrt(ss / (n - 1)) / std::sqrt(n);
}

// Three repeats whose own fits resolve the decay and a fourth whose longer decay its fit does not (the paper
// profile's D12 k_wall: 14.3, 14.0, 13.0 and 24.3 d). The case's decay is the mean of all four estimates, with
// the four's scatter as its error; the mean of the three alone (the majority rule of before) dropped the
// longest decay, a selection: 13.8 +- 0.4 d instead of 16 +- 3 d.
TEST(CaseSummary, TheDecayIsTheMeanOfEveryRepeatsEstimate) {
  const json repeats = json::array({ratio_repeat(true, 0.70, 0.0286, 0.98), ratio_repeat(true, 0.69, 0.0280, 1.08),
                                    ratio_repeat(true, 0.71, 0.0260, 1.10), ratio_repeat(false, 0.70, 0.0486, 0.95)});
  const json s = stress_ratio_summary(repeats, "k_wall");
  EXPECT_EQ(s.at("status"), "resolved");
  EXPECT_EQ(s.at("repeats_resolved"), 3);
  EXPECT_EQ(s.at("repeats_usable"), 4);
  EXPECT_EQ(s.at("decay_length_m").at("n"), 4);
  EXPECT_NEAR(s.at("decay_length_m").at("value").get<double>(), mean_of({0.0286, 0.0280, 0.0260, 0.0486}), 1e-15);
  EXPECT_NEAR(s.at("k_0").at("value").get<double>(), mean_of({0.98, 1.08, 1.10, 0.95}), 1e-15);
  EXPECT_NEAR(s.at("k_inf").at("value").get<double>(), mean_of({0.70, 0.69, 0.71, 0.70}), 1e-15);
  EXPECT_NEAR(s.at("k_drop").at("value").get<double>(), mean_of({0.98, 1.08, 1.10, 0.95}) - 0.70, 1e-12);
  // Its error is the four estimates' scatter (sd/sqrt(4)), not any one fit's.
  EXPECT_NEAR(s.at("decay_length_m").at("std_error").get<double>(), standard_error_of({0.0286, 0.0280, 0.0260, 0.0486}),
              1e-15);
}

// Four repeats none of whose own fits resolves the decay, but whose estimates agree (the paper profile's D8):
// the repeats resolve it together; their scatter, not the single fits' errors, is what varies.
TEST(CaseSummary, RepeatsThatAgreeResolveADecayNoSingleFitResolves) {
  const json repeats = json::array({ratio_repeat(false, 0.78, 0.021), ratio_repeat(false, 0.76, 0.039),
                                    ratio_repeat(false, 0.75, 0.024), ratio_repeat(false, 0.76, 0.039)});
  const json s = stress_ratio_summary(repeats, "k_wall");
  EXPECT_EQ(s.at("repeats_resolved"), 0);
  EXPECT_EQ(s.at("status"), "resolved");
  EXPECT_NEAR(s.at("decay_length_m").at("value").get<double>(), mean_of({0.021, 0.039, 0.024, 0.039}), 1e-15);
}

// Estimates that scatter over zero (95 % interval of the four: 0.038 +- 0.075 m) are not a resolved decay,
// whatever each fit said; nor is a case in which one repeat's decay runs beyond the profile (its ell is the
// fit's extrapolation, not an estimate), nor one whose repeat fit ended on the slab-height bound.
TEST(CaseSummary, ADecayIsNotResolvedWhenTheRepeatsDoNotDetermineIt) {
  const json scattered = json::array({ratio_repeat(true, 0.7, 0.001), ratio_repeat(true, 0.7, 0.05),
                                      ratio_repeat(true, 0.7, 0.002), ratio_repeat(true, 0.7, 0.1)});
  const json s = stress_ratio_summary(scattered, "k_wall");
  EXPECT_EQ(s.at("status"), "not resolved");
  for (const char* q : {"k_inf", "k_0", "decay_length_m", "k_drop"}) {
    EXPECT_EQ(s.at(q).at("status"), "not resolved") << q;
    EXPECT_TRUE(s.at(q).at("value").is_null()) << q;
  }
  const json beyond = json::array({ratio_repeat(true, 0.7, 0.03), ratio_repeat(true, 0.7, 0.03),
                                   ratio_repeat(false, 0.7, 0.40), ratio_repeat(true, 0.7, 0.03)});  // 0.40 > 0.25 m
  const json b = stress_ratio_summary(beyond, "k_wall");
  EXPECT_EQ(b.at("repeats_usable"), 3);
  EXPECT_EQ(b.at("status"), "not resolved");
  EXPECT_TRUE(b.at("k_inf").at("value").is_null());
  const json one_at_bound = json::array({ratio_repeat(true, 0.7, 0.03), ratio_repeat(false, 0.8, 0.006, 1.5, true),
                                         ratio_repeat(true, 0.7, 0.03), ratio_repeat(true, 0.7, 0.03)});
  EXPECT_EQ(stress_ratio_summary(one_at_bound, "k_wall").at("status"), "not resolved");
  EXPECT_TRUE(stress_ratio_summary(one_at_bound, "k_wall").at("k_inf").at("value").is_null());
}

// Four usable repeats (each decay inside the 0.25 m profile) whose 95 % interval of the decay length,
// 0.17 +- t(0.975, 3) 0.035 = 0.06..0.28 m, reaches beyond the profile: the decay is not shown to end inside
// the data, so it is not resolved (the mean alone, 0.17 m, lies inside).
TEST(CaseSummary, ADecayWhoseIntervalReachesBeyondTheProfileIsNotResolved) {
  const json repeats = json::array({ratio_repeat(true, 0.7, 0.10), ratio_repeat(true, 0.7, 0.24),
                                    ratio_repeat(true, 0.7, 0.12), ratio_repeat(true, 0.7, 0.22)});
  const json s = stress_ratio_summary(repeats, "k_wall");
  EXPECT_EQ(s.at("repeats_usable"), 4);
  const double hw = 3.182446 * standard_error_of({0.10, 0.24, 0.12, 0.22});
  ASSERT_GT(0.17 + hw, 0.25);
  ASSERT_GT(0.17 - hw, 0.0);
  EXPECT_EQ(s.at("status"), "not resolved");
  EXPECT_TRUE(s.at("decay_length_m").at("value").is_null());
}

// One of two repeats is no majority (docs/fit.md "Resolved over repeats": most repeats): a hydrostatic depth
// resolved and justified in one repeat of two, or a sigma_sat extrapolated in one of two, is not the case's.
// `n` profile repeats of which the first `holding` extrapolate sigma_sat, resolve the hydrostatic depth (0.03 m) and
// justify both modified models; the others do none of it (the two majority tests below).
json repeats_holding(std::size_t holding, std::size_t n) {
  json repeats = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const bool yes = i < holding;
    json r;
    for (const char* m : {"janssen", "modified_hydrostatic", "modified_slope"}) {
      r["fits"]["profile"][m]["saturation"]["extrapolated"] = yes;
      r["fits"]["profile"][m]["hydrostatic_depth_resolved"] = yes;
      r["fits"]["profile"][m]["estimates"]["hydrostatic_depth_m"] = {{"value", 0.03}, {"std_error", 0.001}};
    }
    for (const char* m : {"modified_hydrostatic", "modified_slope"})
      r["fits"]["profile"]["selection"][m]["justified"] = yes;
    repeats.push_back(r);
  }
  return repeats;
}

TEST(CaseSummary, OneRepeatOfTwoIsNotAMajority) {
  const json s = stress_source_summary(repeats_holding(1, 2), "profile");
  EXPECT_EQ(s.at("janssen").at("repeats_extrapolated"), 1);
  EXPECT_FALSE(s.at("janssen").at("extrapolated").get<bool>());
  for (const char* m : {"modified_hydrostatic", "modified_slope"}) {
    EXPECT_EQ(s.at(m).at("repeats_resolved"), 1) << m;
    EXPECT_EQ(s.at(m).at("hydrostatic_depth_status"), "not resolved") << m;
  }
  EXPECT_EQ(s.at("preferred"), "janssen");
}

// A tie is no majority (docs/fit.md: "most repeats"; case_analysis.cpp's majority, 2 count > n): with four
// repeats, two extrapolating sigma_sat, or with l resolved and the model justified, leave the case not
// extrapolated, l "not resolved" and Janssen preferred; three of four make it the case's. A mutant counting
// half as most (2 count >= n) was seen only by the two-repeat test above.
TEST(CaseSummary, TwoRepeatsOfFourAreNoMajorityAndThreeAre) {
  for (std::size_t holding : {2u, 3u}) {
    SCOPED_TRACE(std::to_string(holding) + " of 4");
    const json s = stress_source_summary(repeats_holding(holding, 4), "profile");
    const bool most = holding == 3;
    EXPECT_EQ(s.at("janssen").at("repeats_extrapolated"), holding);
    EXPECT_EQ(s.at("janssen").at("extrapolated").get<bool>(), most);
    for (const char* m : {"modified_hydrostatic", "modified_slope"}) {
      EXPECT_EQ(s.at(m).at("repeats_resolved"), holding) << m;
      EXPECT_EQ(s.at(m).at("hydrostatic_depth_status"), most ? "resolved" : "not resolved") << m;
      // The case's l goes with its status: a number only where most repeats resolve it (a mutant that reported
      // it where any repeat did kept the status right and gave two of four repeats' l as the case's).
      EXPECT_EQ(s.at(m).at("hydrostatic_depth_m").at("status"), most ? "ok" : "not resolved") << m;
      EXPECT_EQ(s.at(m).at("hydrostatic_depth_m").at("value").is_null(), !most) << m;
    }
    EXPECT_EQ(s.at("preferred"), most ? "modified_hydrostatic" : "janssen");
  }
}

// One repeat of bottom fits with Janssen's and the modified models' sigma_sat and lambda as given, the hydrostatic-top
// model justified and its l resolved (so it is preferred with most repeats like it; `l_resolved` false: not), and the
// repeat's measured plateau (none where null). `modified_usable` false: the modified models' lambda is not usable in
// this repeat (the 10 % rule), so the preferred model's sigma_sat and lambda are not resolved for the case.
json estimates_repeat(double janssen_sat, double modified_sat, double janssen_lambda, double modified_lambda,
                      json plateau, bool modified_usable = true, bool l_resolved = true) {
  json r;
  for (const char* m : {"janssen", "modified_hydrostatic", "modified_slope"}) {
    const bool modified = std::string(m) != "janssen";
    const double lambda = modified ? modified_lambda : janssen_lambda;
    json& f = r["fits"]["bottom"][m];
    f["estimates"]["lambda_m"] = {{"value", lambda}, {"std_error", 0.001}};
    f["estimates"]["saturation_stress_Pa"] = {{"value", modified ? modified_sat : janssen_sat}, {"std_error", 10.0}};
    f["estimates"]["janssen_k"] = {{"value", 0.04 / (4.0 * 0.3 * lambda)}, {"std_error", 0.01}};
    f["estimates"]["weight_density_Pa_m"] = {{"value", 8829.0}, {"std_error", 0.0}};
    f["lambda_usable"] = modified ? modified_usable : true;
    f["saturation"] = {{"extrapolated", false}, {"saturated", true}, {"max_measured_stress_Pa", janssen_sat}};
    if (modified) {
      f["hydrostatic_depth_resolved"] = l_resolved;
      f["estimates"]["hydrostatic_depth_m"] = {{"value", 0.03}, {"std_error", 0.001}};
      r["fits"]["bottom"]["selection"][m]["justified"] = std::string(m) == "modified_hydrostatic";
    }
  }
  if (!plateau.is_null()) r["analyses"]["saturation_model_free"]["plateau_stress_Pa"] = plateau;
  return r;
}

// The preferred model's Janssen length (summary/<source>/preferred_lambda_m): the preferred model's lambda_m S with
// the model named, so that it keeps that S's not-resolved rules. Three repeats of bottom fits: Janssen's lambda
// 0.060-0.064 m, the hydrostatic-top model's 0.050-0.054 m (its l resolved and the model justified in every
// repeat, so it is preferred). One repeat whose modified fit falls less than 10 % below the hydrostatic line
// (lambda_determined false, so lambda_usable false) leaves the preferred lambda not resolved, not the mean of the
// other two, while Janssen's stays resolved. A modified model whose l is resolved in only one repeat of three is
// not preferred: the preferred lambda is then Janssen's, the same number.
json lambda_repeat(double janssen_lambda, double modified_lambda, bool modified_usable, bool l_resolved) {
  // sigma_sat = gamma lambda with gamma = 8829 Pa/m in every model; no measured plateau.
  return estimates_repeat(8829.0 * janssen_lambda, 8829.0 * modified_lambda, janssen_lambda, modified_lambda, json(),
                          modified_usable, l_resolved);
}

TEST(CaseSummary, ThePreferredLambdaIsThePreferredModelsWithItsNotResolvedRules) {
  const json resolved = json::array({lambda_repeat(0.060, 0.050, true, true), lambda_repeat(0.062, 0.052, true, true),
                                     lambda_repeat(0.064, 0.054, true, true)});
  const json s = stress_source_summary(resolved, "bottom");
  ASSERT_EQ(s.at("preferred"), "modified_hydrostatic");
  const json& pref = s.at("preferred_lambda_m");
  EXPECT_EQ(pref.at("model"), "modified_hydrostatic");
  EXPECT_EQ(pref.at("status"), "ok");
  EXPECT_NEAR(pref.at("value").get<double>(), 0.052, 1e-12);
  EXPECT_NEAR(pref.at("std_error").get<double>(), standard_error_of({0.050, 0.052, 0.054}), 1e-12);
  EXPECT_NEAR(s.at("janssen").at("lambda_m").at("value").get<double>(), 0.062, 1e-12);  // not Janssen's

  // The 10 % rule in one repeat: not resolved, with the repeats that gave a usable lambda counted.
  const json shallow = json::array({lambda_repeat(0.060, 0.050, true, true), lambda_repeat(0.062, 0.052, false, true),
                                    lambda_repeat(0.064, 0.054, true, true)});
  const json u = stress_source_summary(shallow, "bottom");
  ASSERT_EQ(u.at("preferred"), "modified_hydrostatic");
  EXPECT_EQ(u.at("preferred_lambda_m").at("status"), "not resolved");
  EXPECT_TRUE(u.at("preferred_lambda_m").at("value").is_null());
  EXPECT_EQ(u.at("preferred_lambda_m").at("repeats_lambda_usable"), 2);
  EXPECT_EQ(u.at("preferred_lambda_m").at("model"), "modified_hydrostatic");
  EXPECT_EQ(u.at("janssen").at("lambda_m").at("status"), "ok");

  // l resolved in one repeat of three: Janssen preferred, and its lambda is the preferred one.
  const json no_l = json::array({lambda_repeat(0.060, 0.050, true, true), lambda_repeat(0.062, 0.052, true, false),
                                 lambda_repeat(0.064, 0.054, true, false)});
  const json j = stress_source_summary(no_l, "bottom");
  ASSERT_EQ(j.at("preferred"), "janssen");
  EXPECT_EQ(j.at("preferred_lambda_m").at("model"), "janssen");
  EXPECT_EQ(j.at("preferred_lambda_m").at("value"), j.at("janssen").at("lambda_m").at("value"));
  EXPECT_EQ(j.at("preferred_lambda_m").at("std_error"), j.at("janssen").at("lambda_m").at("std_error"));
}

// Every repeat's decay at the slab-height bound: no decay, but k_inf is the plateau below the top slab. A
// k_inf on its bound 0 is not an estimate: not resolved, and k_drop with it.
TEST(CaseSummary, APlateauKeepsKInfAndABoundKInfDoesNot) {
  const json plateau = json::array({ratio_repeat(false, 0.80, 0.006, 1.5, true), ratio_repeat(false, 0.82, 0.006, 1.5, true)});
  const json p = stress_ratio_summary(plateau, "k_wall");
  EXPECT_EQ(p.at("status"), "not resolved");
  EXPECT_TRUE(p.at("decay_length_m").at("value").is_null());
  EXPECT_NEAR(p.at("k_inf").at("value").get<double>(), 0.81, 1e-12);
  const json zero = json::array({ratio_repeat(true, 0.0, 0.03, 1.0, false, true), ratio_repeat(true, 0.1, 0.03),
                                 ratio_repeat(true, 0.1, 0.031)});
  const json z = stress_ratio_summary(zero, "k_wall");
  EXPECT_EQ(z.at("status"), "resolved");
  EXPECT_TRUE(z.at("k_inf").at("value").is_null());
  EXPECT_EQ(z.at("k_drop").at("status"), "not resolved");
  EXPECT_NEAR(z.at("decay_length_m").at("value").get<double>(), mean_of({0.03, 0.03, 0.031}), 1e-15);
}

// ---- paired differences (summary/paired_differences, docs/fit.md "Paired differences") ----

json stress_ratios_of(const json& repeats) {
  json k;
  for (const char* q : {"k_from_bottom_fit", "k_wall_measured"})
    k[q] = summary_over_repeats(repeats, std::string("/analyses/stress_ratios/") + q);
  return k;
}

json paired_of(const json& repeats) {
  const json bottom = stress_source_summary(repeats, "bottom");
  return paired_differences_summary(repeats, bottom,
                                    summary_over_repeats(repeats, "/analyses/saturation_model_free/plateau_stress_Pa"),
                                    stress_ratios_of(repeats));
}

// Four repeats: each paired difference is the repeats' mean of their own differences a_i - b_i with the error
// sd/sqrt(4) of those differences (not sqrt(se_a^2 + se_b^2)), and its mean is the difference of the case values.
TEST(PairedDifference, IsTheSummaryOfTheRepeatsOwnDifferences) {
  const double js[] = {1010, 955, 1040, 990}, ms[] = {905, 870, 925, 880}, jl[] = {0.110, 0.104, 0.116, 0.108},
               ml[] = {0.098, 0.097, 0.101, 0.095}, pl[] = {860, 842, 871, 851};
  json repeats = json::array();
  for (int i = 0; i < 4; ++i) repeats.push_back(estimates_repeat(js[i], ms[i], jl[i], ml[i], pl[i]));
  const json bottom = stress_source_summary(repeats, "bottom");
  ASSERT_EQ(bottom.at("preferred"), "modified_hydrostatic");
  const json p = paired_of(repeats);
  EXPECT_EQ(p.at("preferred_model"), "modified_hydrostatic");
  auto check = [&](const char* key, std::initializer_list<double> d, double a_value, double b_value) {
    SCOPED_TRACE(key);
    const json& s = p.at(key);
    ASSERT_EQ(s.at("status"), "ok");
    EXPECT_EQ(s.at("n"), 4);
    EXPECT_NEAR(s.at("value").get<double>(), mean_of(d), 1e-9 * std::fabs(mean_of(d)));
    EXPECT_NEAR(s.at("value").get<double>(), a_value - b_value, 1e-9 * std::fabs(a_value));
    EXPECT_NEAR(s.at("std_error").get<double>(), standard_error_of(d), 1e-9 * standard_error_of(d));
  };
  const json& jsat = bottom.at("janssen").at("saturation_stress_Pa");
  const json& psat = bottom.at("preferred_saturation_stress_Pa");
  const double plateau = mean_of({860, 842, 871, 851});
  check("saturation_stress_janssen_minus_preferred_Pa", {1010 - 905, 955 - 870, 1040 - 925, 990 - 880},
        jsat.at("value"), psat.at("value"));
  check("saturation_stress_janssen_minus_plateau_Pa", {1010 - 860, 955 - 842, 1040 - 871, 990 - 851},
        jsat.at("value"), plateau);
  check("saturation_stress_preferred_minus_plateau_Pa", {905 - 860, 870 - 842, 925 - 871, 880 - 851},
        psat.at("value"), plateau);
  check("lambda_janssen_minus_preferred_m", {0.110 - 0.098, 0.104 - 0.097, 0.116 - 0.101, 0.108 - 0.095},
        bottom.at("janssen").at("lambda_m").at("value"), bottom.at("preferred_lambda_m").at("value"));
  EXPECT_EQ(p.at("saturation_stress_janssen_minus_plateau_Pa").at("of"),
            json({"bottom/janssen/saturation_stress_Pa", "saturation_model_free/plateau_stress_Pa"}));
  // One repeat: that repeat's difference, without an error.
  const json one = paired_of(json::array({repeats[0]}));
  EXPECT_EQ(one.at("saturation_stress_janssen_minus_preferred_Pa").at("status"), "one repeat");
  EXPECT_NEAR(one.at("saturation_stress_janssen_minus_preferred_Pa").at("value").get<double>(), 105.0, 1e-9);
  EXPECT_FALSE(std::isfinite(number_or_nan(one.at("saturation_stress_janssen_minus_preferred_Pa").at("std_error"))));
}

// A repeat that does not resolve one estimate leaves every difference with that estimate not resolved (null, with
// the reason), not the mean over the repeats that resolve both; the differences of the other estimates stand.
TEST(PairedDifference, AnEstimateOneRepeatDoesNotResolveLeavesItsDifferencesNotResolved) {
  json repeats = json::array({estimates_repeat(1010, 905, 0.110, 0.098, 860), estimates_repeat(955, 870, 0.104, 0.097, 842),
                              estimates_repeat(1040, 925, 0.116, 0.101, 871, false)});
  ASSERT_EQ(stress_source_summary(repeats, "bottom").at("preferred"), "modified_hydrostatic");
  const json p = paired_of(repeats);
  for (const char* key : {"saturation_stress_janssen_minus_preferred_Pa", "saturation_stress_preferred_minus_plateau_Pa",
                          "lambda_janssen_minus_preferred_m"}) {
    EXPECT_EQ(p.at(key).at("status"), "not resolved") << key;
    EXPECT_TRUE(p.at(key).at("value").is_null()) << key;
    EXPECT_TRUE(p.at(key).at("std_error").is_null()) << key;
    EXPECT_NE(p.at(key).at("reason").get<std::string>().find("preferred"), std::string::npos) << key;
  }
  EXPECT_EQ(p.at("saturation_stress_janssen_minus_plateau_Pa").at("status"), "ok");
  // A plateau missing in one repeat: the differences with the plateau are not resolved, Janssen - preferred stands.
  json no_plateau = json::array({estimates_repeat(1010, 905, 0.110, 0.098, 860), estimates_repeat(955, 870, 0.104, 0.097, 842),
                                 estimates_repeat(1040, 925, 0.116, 0.101, nullptr)});
  const json q = paired_of(no_plateau);
  EXPECT_EQ(q.at("saturation_stress_janssen_minus_plateau_Pa").at("status"), "not resolved");
  EXPECT_EQ(q.at("saturation_stress_preferred_minus_plateau_Pa").at("status"), "not resolved");
  EXPECT_EQ(q.at("saturation_stress_preferred_minus_plateau_Pa").at("reason"),
            "saturation_model_free/plateau_stress_Pa is not resolved");
  EXPECT_EQ(q.at("saturation_stress_janssen_minus_preferred_Pa").at("status"), "ok");
}

// Estimates that share each repeat's noise (a fill that packs looser raises all three): the repeats' common
// shifts e_i = +30, -25, +40, -45 Pa on top of 1000, 900 and 850 Pa, with own noise of 1-2 Pa. Each estimate's error
// is about 20 Pa; sqrt(se_a^2 + se_b^2) about 29 Pa; the paired difference's about 1 Pa, the own noise's alone.
// A paired error computed as the independent one would fail the bound.
TEST(PairedDifference, SharedNoiseCancelsInThePairedError) {
  const double e[] = {30, -25, 40, -45}, own_a[] = {1, -2, 0.5, 0.5}, own_b[] = {-1, 1, 1.5, -1.5}, own_c[] = {0.5, 0.5, -1, 0};
  json repeats = json::array();
  for (int i = 0; i < 4; ++i)
    repeats.push_back(estimates_repeat(1000 + e[i] + own_a[i], 900 + e[i] + own_b[i], 0.11, 0.10 + 0.001 * i,
                                       850 + e[i] + own_c[i]));
  const json bottom = stress_source_summary(repeats, "bottom");
  const json p = paired_of(repeats);
  const double se_a = bottom.at("janssen").at("saturation_stress_Pa").at("std_error");
  const double se_b = bottom.at("preferred_saturation_stress_Pa").at("std_error");
  const double se_c = summary_over_repeats(repeats, "/analyses/saturation_model_free/plateau_stress_Pa").at("std_error");
  ASSERT_GT(se_a, 15.0);
  ASSERT_GT(se_b, 15.0);
  const double paired = p.at("saturation_stress_janssen_minus_preferred_Pa").at("std_error");
  EXPECT_LT(paired, 0.1 * std::hypot(se_a, se_b));
  EXPECT_NEAR(paired, standard_error_of({2, -3, -1, 2}), 1e-9);
  EXPECT_LT(p.at("saturation_stress_janssen_minus_plateau_Pa").at("std_error").get<double>(), 0.1 * std::hypot(se_a, se_c));
  EXPECT_LT(p.at("saturation_stress_preferred_minus_plateau_Pa").at("std_error").get<double>(), 0.1 * std::hypot(se_b, se_c));
}

// ---- the case's preferred model when both modified models qualify (summary/<source>/preferred) ----

// One repeat of bottom fits with both modified models' l resolved, each justified where its delta exceeds the
// default threshold 2 (as compare_to_janssen decides), and each with its own sigma_sat and lambda: the hydrostatic-top
// model 900 Pa and 0.050 m, the continuous-slope model 950 Pa and 0.030 m (sigma_sat = gamma (l + lambda)), Janssen
// 1000 Pa and 0.110 m, so which model the case prefers shows in every number that follows it.
json tie_repeat(double delta_hydrostatic, double delta_slope, double offset = 0.0) {
  json r = estimates_repeat(1000.0 + offset, 900.0 + offset, 0.110, 0.050, 850.0 + offset);
  json& b = r["fits"]["bottom"];
  b["modified_slope"]["estimates"]["saturation_stress_Pa"]["value"] = 950.0 + 2.0 * offset;
  b["modified_slope"]["estimates"]["lambda_m"]["value"] = 0.030 + 1e-4 * offset;
  for (const auto& [m, d] : {std::pair{"modified_hydrostatic", delta_hydrostatic}, std::pair{"modified_slope", delta_slope}})
    b["selection"][m] = {{"delta", d}, {"justified", d > 2.0}};
  return r;
}

json tie_case(std::initializer_list<std::pair<double, double>> deltas) {
  json repeats = json::array();
  double offset = 0.0;
  for (const auto& [h, s] : deltas) repeats.push_back(tie_repeat(h, s, offset += 3.0));
  return repeats;
}

// Both justified in all three repeats: the larger mean delta decides (the same K, so the lower mean AICc), and the
// preferred sigma_sat, lambda and the paired differences are the continuous-slope model's. The fixed order of before
// (modified_hydrostatic at equal counts, whatever the deltas) fails here.
TEST(PreferredModel, AtEqualCountsTheLargerMeanDeltaDecides) {
  const json repeats = tie_case({{20.0, 30.0}, {25.0, 24.0}, {22.0, 35.0}});
  const json s = stress_source_summary(repeats, "bottom");
  ASSERT_EQ(s.at("modified_hydrostatic").at("repeats_justified"), 3);
  ASSERT_EQ(s.at("modified_slope").at("repeats_justified"), 3);
  EXPECT_NEAR(s.at("modified_hydrostatic").at("mean_delta").get<double>(), 67.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.at("modified_slope").at("mean_delta").get<double>(), 89.0 / 3.0, 1e-12);
  EXPECT_EQ(s.at("preferred"), "modified_slope");
  // sigma_sat and lambda of the preferred model are the continuous slope's S, named so.
  const json& sat = s.at("preferred_saturation_stress_Pa");
  EXPECT_EQ(sat.at("model"), "modified_slope");
  EXPECT_NEAR(sat.at("value").get<double>(), mean_of({956, 962, 968}), 1e-9);
  EXPECT_EQ(sat.at("value"), s.at("modified_slope").at("saturation_stress_Pa").at("value"));
  EXPECT_EQ(sat.at("std_error"), s.at("modified_slope").at("saturation_stress_Pa").at("std_error"));
  EXPECT_NE(sat.at("value"), s.at("modified_hydrostatic").at("saturation_stress_Pa").at("value"));
  EXPECT_EQ(s.at("preferred_lambda_m").at("model"), "modified_slope");
  EXPECT_NEAR(s.at("preferred_lambda_m").at("value").get<double>(), mean_of({0.0303, 0.0306, 0.0309}), 1e-12);
  // The paired differences pair Janssen with the same model, repeat by repeat.
  const json p = paired_of(repeats);
  EXPECT_EQ(p.at("preferred_model"), "modified_slope");
  EXPECT_NEAR(p.at("saturation_stress_janssen_minus_preferred_Pa").at("value").get<double>(),
              mean_of({1003 - 956, 1006 - 962, 1009 - 968}), 1e-9);
  EXPECT_NEAR(p.at("saturation_stress_preferred_minus_plateau_Pa").at("value").get<double>(),
              mean_of({956 - 853, 962 - 856, 968 - 859}), 1e-9);
  EXPECT_NEAR(p.at("lambda_janssen_minus_preferred_m").at("value").get<double>(),
              mean_of({0.110 - 0.0303, 0.110 - 0.0306, 0.110 - 0.0309}), 1e-12);
}

// The mean, not the repeats' majority: the continuous slope has the larger delta in two repeats of three, the
// hydrostatic top the larger mean (20 against 12): the hydrostatic top is preferred, and its sigma_sat reported.
TEST(PreferredModel, AtEqualCountsTheLargerMeanDeltaOfTheHydrostaticTopKeepsIt) {
  const json s = stress_source_summary(tie_case({{10.0, 12.0}, {10.0, 12.0}, {40.0, 12.0}}), "bottom");
  EXPECT_EQ(s.at("preferred"), "modified_hydrostatic");
  EXPECT_EQ(s.at("preferred_saturation_stress_Pa").at("model"), "modified_hydrostatic");
  EXPECT_EQ(s.at("preferred_saturation_stress_Pa").at("value"),
            s.at("modified_hydrostatic").at("saturation_stress_Pa").at("value"));
}

// A count is a majority of repeats before a mean is compared: the model justified in more repeats wins whatever its
// mean delta (here the other's mean is far larger, from two large deltas and one below the threshold), both ways.
TEST(PreferredModel, AHigherCountWinsOverALargerMeanDelta) {
  const json h = stress_source_summary(tie_case({{5.0, 100.0}, {5.0, 100.0}, {5.0, 1.0}}), "bottom");
  ASSERT_EQ(h.at("modified_hydrostatic").at("repeats_justified"), 3);
  ASSERT_EQ(h.at("modified_slope").at("repeats_justified"), 2);
  EXPECT_EQ(h.at("preferred"), "modified_hydrostatic");
  const json s = stress_source_summary(tie_case({{100.0, 5.0}, {1.0, 5.0}, {100.0, 5.0}}), "bottom");
  EXPECT_EQ(s.at("preferred"), "modified_slope");
  EXPECT_EQ(s.at("preferred_saturation_stress_Pa").at("model"), "modified_slope");
}

// Only an exactly equal mean keeps modified_hydrostatic, as does a mean that is not available (a repeat whose delta
// is null: the means would compare different fills), which the summary writes as null.
TEST(PreferredModel, AnExactTieOrNoMeanKeepsTheHydrostaticTop) {
  const json tie = stress_source_summary(tie_case({{10.0, 12.0}, {14.0, 11.0}, {9.0, 10.0}}), "bottom");
  ASSERT_EQ(tie.at("modified_hydrostatic").at("mean_delta"), tie.at("modified_slope").at("mean_delta"));
  EXPECT_EQ(tie.at("preferred"), "modified_hydrostatic");
  json missing = tie_case({{3.0, 30.0}, {3.0, 30.0}, {1.0, 30.0}});
  missing[2]["fits"]["bottom"]["selection"]["modified_slope"] = {{"delta", nullptr}, {"justified", false}};
  const json m = stress_source_summary(missing, "bottom");
  ASSERT_EQ(m.at("modified_slope").at("repeats_justified"), 2);
  ASSERT_EQ(m.at("modified_hydrostatic").at("repeats_justified"), 2);
  EXPECT_TRUE(m.at("modified_slope").at("mean_delta").is_null());
  EXPECT_EQ(m.at("preferred"), "modified_hydrostatic");
}

// The k of the bottom fit, D/(4 mu_w lambda), against the k measured at the wall (the record's rule (c),
// study/scripts/janssen_checks.py): both from the same fills, here with the repeats' common shifts e_i = +0.06, -0.05,
// +0.08, -0.09 and own noise of 0.002-0.006. The pair is the S of the repeats' own differences k_fit,i - k_wall,i: its
// value the difference of the case values, its error sd/sqrt(4) of the differences (about 0.003) with t(0.975, 3),
// far below the independent sqrt(se_fit^2 + se_wall^2) (about 0.05). A repeat without a wall k leaves the pair not
// resolved, with the reason naming it, as it leaves k_wall_measured.
TEST(PairedDifference, TheBottomFitsKMinusTheWallKIsTheRepeatsOwnDifferences) {
  const double e[] = {0.06, -0.05, 0.08, -0.09}, own_fit[] = {0.004, -0.006, 0.002, 0.0},
               own_wall[] = {-0.002, 0.003, 0.005, -0.004};
  json repeats = json::array();
  std::vector<double> d;
  for (int i = 0; i < 4; ++i) {
    json r = estimates_repeat(1000, 900, 0.11, 0.10, 850);
    const double k_fit = 0.62 + e[i] + own_fit[i], k_wall = 0.55 + e[i] + own_wall[i];
    r["analyses"]["stress_ratios"] = {{"k_from_bottom_fit", k_fit}, {"k_wall_measured", k_wall}};
    d.push_back(k_fit - k_wall);
    repeats.push_back(r);
  }
  const json k = stress_ratios_of(repeats);
  const json pair = paired_of(repeats).at("k_from_bottom_fit_minus_k_wall_measured");
  ASSERT_EQ(pair.at("status"), "ok");
  EXPECT_EQ(pair.at("n"), 4);
  EXPECT_EQ(pair.at("of"), json({"stress_ratios/k_from_bottom_fit", "stress_ratios/k_wall_measured"}));
  const double fit = k.at("k_from_bottom_fit").at("value"), wall = k.at("k_wall_measured").at("value");
  EXPECT_NEAR(pair.at("value").get<double>(), fit - wall, 1e-12);
  EXPECT_NEAR(pair.at("value").get<double>(), mean_of({d[0], d[1], d[2], d[3]}), 1e-12);
  const double se = standard_error_of({d[0], d[1], d[2], d[3]});
  EXPECT_NEAR(pair.at("std_error").get<double>(), se, 1e-9 * se);
  EXPECT_NEAR(pair.at("t_quantile_95").get<double>(), 3.182446, 1e-5);  // t(0.975, 3)
  const double independent =
      std::hypot(k.at("k_from_bottom_fit").at("std_error").get<double>(), k.at("k_wall_measured").at("std_error").get<double>());
  ASSERT_GT(independent, 0.04);
  EXPECT_LT(pair.at("std_error").get<double>(), 0.1 * independent);

  repeats[2]["analyses"]["stress_ratios"]["k_wall_measured"] = nullptr;
  const json lost = paired_of(repeats).at("k_from_bottom_fit_minus_k_wall_measured");
  EXPECT_EQ(lost.at("status"), "not resolved");
  EXPECT_TRUE(lost.at("value").is_null());
  EXPECT_TRUE(lost.at("std_error").is_null());
  EXPECT_EQ(lost.at("reason"), "stress_ratios/k_wall_measured is not resolved");
}

// An S that is not the mean of the per-repeat values the difference is made of is a programming error, not a
// difference: the pair's pointer does not match how that case value is formed.
TEST(PairedDifference, ASummaryThatIsNotTheMeanOfItsPointerIsRefused) {
  const json repeats = json::array({json{{"a", 2.0}, {"b", 1.0}}, json{{"a", 4.0}, {"b", 1.5}}});
  const json a = summary_over_repeats(repeats, "/a"), b = summary_over_repeats(repeats, "/b");
  EXPECT_NEAR(paired_difference_summary(repeats, a, "/a", "a", b, "/b", "b").at("value").get<double>(), 1.75, 1e-12);
  EXPECT_THROW(paired_difference_summary(repeats, a, "/b", "a", b, "/b", "b"), std::logic_error);
}

// One repeat of one: that repeat's fit as reported (no repeat interval to judge on).
TEST(CaseSummary, OneRepeatIsItsOwnFit) {
  const json s = stress_ratio_summary(json::array({ratio_repeat(true, 0.7, 0.03)}), "k_wall");
  EXPECT_EQ(s.at("status"), "resolved");
  EXPECT_EQ(s.at("decay_length_m").at("status"), "one repeat");
  const json u = stress_ratio_summary(json::array({ratio_repeat(false, 0.7, 0.03)}), "k_wall");
  EXPECT_EQ(u.at("status"), "not resolved");
  EXPECT_TRUE(u.at("k_inf").at("value").is_null());
}

// Any other repeat-level quantity: a value only where every repeat gives one (two of three is a selection);
// none at all stays "no value" (nothing to resolve), and one repeat of one is that repeat's value.
TEST(CaseSummary, AQuantityMissingInAnyRepeatIsNotResolved) {
  auto repeat = [](json v) { return json{{"q", v}}; };
  const json most = json::array({repeat(1.0), repeat(nullptr), repeat(3.0)});
  EXPECT_EQ(summary_over_repeats(most, "/q").at("status"), "not resolved");
  EXPECT_TRUE(summary_over_repeats(most, "/q").at("value").is_null());
  EXPECT_EQ(summary_over_repeats(most, "/q").at("repeats_with_value"), 2);
  const json none = json::array({repeat(nullptr), repeat(nullptr)});
  EXPECT_EQ(summary_over_repeats(none, "/q").at("status"), "no value");
  const json single = json::array({repeat(2.0)});
  EXPECT_EQ(summary_over_repeats(single, "/q").at("status"), "one repeat");
  const json all = json::array({repeat(1.0), repeat(2.0), repeat(3.0)});
  EXPECT_EQ(summary_over_repeats(all, "/q").at("status"), "ok");
  EXPECT_NEAR(summary_over_repeats(all, "/q").at("value").get<double>(), 2.0, 1e-12);
}

// ---- lambda not resolved ----

// A hydrostatic bottom curve (sigma = rho g z: no saturation within the data) leaves lambda undetermined: noise
// free, the solver stops near its upper bound 1e4 z_max; with noise of 1 Pa, at ~2700 z_max: neither is an
// estimate. A Janssen curve saturating within the data (z_max = 5 lambda) gives one. A case reports lambda,
// sigma_sat and k only where every repeat gives lambda and the repeats' interval excludes 0 (a paper-style
// table printed "lambda/d = 970,000 +- 300,000" and k = (8 +- 7)e-5 for repeats of hydrostatic curves).
TEST(LambdaResolved, AHydrostaticCurveGivesNoLambdaAndTheCaseSaysNotResolved) {
  synthetic::Rng rng(3);
  const double gamma = 0.6 * 2500 * 9.81, lambda = 0.05;
  StressFitSettings settings;
  settings.fixed_weight_density_Pa_m = gamma;
  settings.diameter_m = 0.04;
  settings.wall_friction = 0.3;
  for (double noise : {0.0, 1.0}) {
    const Curve hydrostatic = synthetic::curve(synthetic::depths(9, 0.25), [&](double z) { return gamma * z; }, noise, rng);
    const StressFit h = fit_stress_model(hydrostatic, StressModel::Janssen, settings);
    EXPECT_FALSE(h.lambda_usable) << "noise " << noise << " Pa: lambda = " << h.lambda_m.value << " +- " << h.lambda_m.std_error;
  }
  const Curve saturating = synthetic::curve(synthetic::depths(9, 0.25),
                                            [&](double z) { return synthetic::janssen(z, gamma, lambda); }, 1.0, rng);
  const StressFit j = fit_stress_model(saturating, StressModel::Janssen, settings);
  EXPECT_TRUE(j.lambda_usable);
  EXPECT_NEAR(j.lambda_m.value, lambda, 0.002);  // noise 1 Pa against sigma_sat = 736 Pa

  auto repeat = [](bool usable, double value, double error) {
    json r;
    json& f = r["fits"]["bottom"]["janssen"];
    for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k", "weight_density_Pa_m"})
      f["estimates"][q] = {{"value", value}, {"std_error", error}};
    f["lambda_usable"] = usable;
    return r;
  };
  auto summary = [](const json& repeats) { return stress_source_summary(repeats, "bottom").at("janssen"); };
  const json mixed = json::array({repeat(false, 2500.0, 900.0), repeat(true, 0.05, 0.001), repeat(false, 2500.0, 900.0)});
  const json s = summary(mixed);
  EXPECT_EQ(s.at("repeats_lambda_usable"), 1);
  EXPECT_FALSE(s.at("lambda_resolved"));
  for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
    EXPECT_EQ(s.at(q).at("status"), "not resolved") << q;
    EXPECT_TRUE(s.at(q).at("value").is_null()) << q;
  }
  EXPECT_EQ(s.at("weight_density_Pa_m").at("status"), "ok");  // gamma does not depend on lambda
  // Usable in every repeat but scattered over 0 (mean 0.34, 95 % interval +- 1.4 m): lambda and k are not
  // resolved; sigma_sat (gamma (l + lambda) in the slope variant, fixed where lambda alone is not) is kept.
  const json scattered = json::array({repeat(true, 0.01, 0.001), repeat(true, 1.0, 0.5), repeat(true, 0.02, 0.001)});
  const json sc = summary(scattered);
  EXPECT_FALSE(sc.at("lambda_resolved"));
  EXPECT_TRUE(sc.at("lambda_m").at("value").is_null());
  EXPECT_TRUE(sc.at("janssen_k").at("value").is_null());
  EXPECT_EQ(sc.at("saturation_stress_Pa").at("status"), "ok");
  const json fine = json::array({repeat(true, 0.05, 0.002), repeat(true, 0.052, 0.002)});  // t(1) = 12.7: 0.051 +- 0.013
  EXPECT_TRUE(summary(fine).at("lambda_resolved"));
  EXPECT_NEAR(summary(fine).at("lambda_m").at("value").get<double>(), 0.051, 1e-12);
  // One repeat: its own fit decides (lambda more than 2 of its standard errors from 0).
  EXPECT_TRUE(summary(json::array({repeat(true, 0.05, 0.002)})).at("lambda_resolved"));
  EXPECT_FALSE(summary(json::array({repeat(true, 0.05, 0.03)})).at("lambda_resolved"));
}

// ---- modified Janssen ----

bool non_decreasing(const StressFit& f, double z_max) {
  double previous = -HUGE_VAL;
  for (int i = 0; i <= 400; ++i) {
    const double z = z_max * i / 400.0;
    const double s = model_stress(f.model, z, f.weight_density_Pa_m.value, f.hydrostatic_depth_m.value, f.lambda_m.value);
    if (s < previous - 1e-9 * std::fabs(previous)) return false;
    previous = s;
  }
  return true;
}

// Data that rise hydrostatically to 2 lambda and then fall back towards gamma lambda (the unphysical shape
// an unconstrained hydrostatic variant took on a D = 6 d fill): the fitted curve must still be monotone, with
// l <= lambda.
TEST(ModifiedJanssen, HydrostaticVariantIsMonotone) {
  const Silo silo;
  synthetic::Rng rng(11);
  const double lambda = silo.lambda(), l = 2.0 * lambda;
  const Curve c = synthetic::curve(synthetic::depths(20, 5.0 * lambda),
                                   [&](double z) { return synthetic::modified_hydrostatic(z, silo.gamma(), l, lambda); },
                                   0.002 * silo.gamma() * lambda, rng);
  const StressFit f = fit_stress_model(c, StressModel::ModifiedHydrostatic, synthetic::settings_for(silo));
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  EXPECT_LE(f.hydrostatic_depth_m.value, f.lambda_m.value * (1 + 1e-9));
  EXPECT_TRUE(non_decreasing(f, 5.0 * lambda));
  EXPECT_LE(f.hydrostatic_depth_m.value, f.max_depth_m);  // l < H
}

// l is resolved only when it lies below the first data depth and its profile interval excludes 0: on Janssen data (l = 0) it
// must not be in most of 20 noisy curves; on modified data with l = 0.75 D and 8 of 40 points above l it must.
TEST(ModifiedJanssen, HydrostaticDepthIsResolvedOnlyWhereTheDataSeeIt) {
  const Silo silo;
  const double lambda = silo.lambda(), l = 0.75 * silo.diameter_m;
  int resolved_janssen = 0, resolved_modified = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const double noise = 0.01 * silo.gamma() * lambda;
    const auto z = synthetic::depths(40, 4.0 * lambda);
    const Curve janssen = synthetic::curve(z, [&](double x) { return synthetic::janssen(x, silo.gamma(), lambda); }, noise, rng);
    const Curve modified = synthetic::curve(
        z, [&](double x) { return synthetic::modified_hydrostatic(x, silo.gamma(), l, lambda); }, noise, rng);
    resolved_janssen += fit_stress_model(janssen, StressModel::ModifiedHydrostatic, synthetic::settings_for(silo))
                            .hydrostatic_depth_resolved;
    resolved_modified += fit_stress_model(modified, StressModel::ModifiedHydrostatic, synthetic::settings_for(silo))
                             .hydrostatic_depth_resolved;
  }
  ::testing::Test::RecordProperty("resolved on Janssen data", resolved_janssen);
  ::testing::Test::RecordProperty("resolved on modified data", resolved_modified);
  // Measured: 0 of 20 on Janssen data, 20 of 20 on modified data (the old rule, l > 2 s.e.: 3 and 20). A 95 %
  // interval's lower end lies above a true l = 0 by chance in about 2.5 % of curves: Binomial(20, 0.025), mean 0.5,
  // P(> 2) = 1.3 %; the old rule's 3 fails the bound.
  EXPECT_LE(resolved_janssen, 2);
  EXPECT_GE(resolved_modified, 18);
}

// sigma_sat more than 20 % above the largest measured stress is an extrapolation: a fill to lambda / 2 must
// be marked, one to 5 lambda must not.
TEST(Extrapolation, ShallowFillIsMarked) {
  const Silo silo;
  synthetic::Rng rng(13);
  const double lambda = silo.lambda();
  for (const auto& [depth, expected] : {std::pair{0.5 * lambda, true}, std::pair{5.0 * lambda, false}}) {
    const Curve c = synthetic::curve(synthetic::depths(9, depth),
                                     [&](double z) { return synthetic::janssen(z, silo.gamma(), lambda); }, 1.0, rng);
    const StressFit f = fit_stress_model(c, StressModel::Janssen, synthetic::settings_for(silo));
    EXPECT_EQ(f.extrapolated, expected) << "fill " << depth / lambda << " lambda: sigma_sat " << f.saturation_stress_Pa.value
                                        << ", largest measured " << f.max_measured_stress_Pa;
  }
}

// ---- through the program ----

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

json run_case(const std::string& label, std::vector<RunFileSpec> specs, std::vector<std::string> extra = {}) {
  const std::string dir = synthetic::temporary_directory(label);
  std::vector<std::string> args{"case", "--name", label, "--out", dir + "/out"};
  args.insert(args.end(), extra.begin(), extra.end());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::string path = dir + "/repeat" + std::to_string(i) + ".h5";
    synthetic::write_run_file(path, specs[i]);
    args.push_back(path);
  }
  const auto r = synthetic::run_program(args);
  EXPECT_EQ(r.exit_code, 0) << r.standard_error;
  return read_json(dir + "/out/" + label + ".json");
}

std::vector<RunFileSpec> repeats(RunFileSpec base, int n) {
  std::vector<RunFileSpec> out;
  for (int i = 0; i < n; ++i) {
    base.seed = 100 + static_cast<unsigned long>(i);
    out.push_back(base);
  }
  return out;
}

double value(const json& summary) { return summary.at("value").get<double>(); }

// Janssen in masses: M_app = M_s (1 - e^{-M_fill/M_s}) with M_s = gamma lambda S / g (S the cross-section).
TEST(ProgramAnalyses, ScreeningMassIsJanssensAndNoOvershootWithout) {
  RunFileSpec spec;
  spec.max_fill_m = 4.0 * spec.silo.lambda();
  const json j = run_case("screening", repeats(spec, 3));
  const json& am = j.at("summary").at("apparent_mass");
  const Silo& s = spec.silo;
  const double area = M_PI * s.diameter_m * s.diameter_m / 4.0;
  const double truth = s.gamma() * s.lambda() * area / s.gravity_m_s2;
  const json& ms = am.at("screening_mass_kg");
  EXPECT_EQ(ms.at("n"), 3);
  EXPECT_LE(std::fabs(value(ms) - truth), ms.at("ci95")[1].get<double>() - value(ms)) << value(ms) << " vs " << truth;
  EXPECT_NEAR(value(ms), truth, 0.01 * truth);  // noise 2 Pa on sigma_sat ~ 980 Pa
  EXPECT_EQ(am.at("overshoot"), "not detected");
  EXPECT_EQ(am.at("repeats_with_overshoot"), 0);
  // Final ratio: lambda (1 - e^{-H/lambda}) / H at H = 4 lambda = 0.245.
  EXPECT_NEAR(value(am.at("final_apparent_over_fill_mass")), (1 - std::exp(-4.0)) / 4.0, 0.005);
  // Last-third gain of Janssen at H = 4 lambda: (e^{-8/3} - e^{-4}) / (1 - e^{-4}) = 0.052.
  const double gain = (std::exp(-8.0 / 3.0) - std::exp(-4.0)) / (1 - std::exp(-4.0));
  EXPECT_NEAR(value(j.at("summary").at("saturation_model_free").at("last_third_gain")), gain, 0.01);
}

// The measured plateau (docs/fit.md "Analyses"): the mean bottom stress over the batches of the last third of the
// fill, reported where the case's last-third gain lies below plateau_gain_threshold (2 %) at 95 %.
// The law sampled at the batches' fill heights H (b + 1) / n, b = 0 .. n - 1: its mean over those at or above 2H/3.
double sampled_plateau(const RunFileSpec& spec) {
  const Silo& s = spec.silo;
  double sum = 0.0;
  int count = 0;
  for (std::size_t b = 0; b < spec.n_batches; ++b) {
    const double h = spec.max_fill_m * static_cast<double>(b + 1) / static_cast<double>(spec.n_batches);
    if (h < 2.0 * spec.max_fill_m / 3.0) continue;
    sum += synthetic::modified_hydrostatic(h, s.gamma(), spec.hydrostatic_depth_m, s.lambda());
    ++count;
  }
  return sum / count;
}

// Janssen's law sampled to H = 7 lambda (gain 0.85 %): the plateau is the sampled law's mean over the last third
// (batches 14 to 20 of 20), 0.33 % below gamma lambda (the mean of e^{-h/lambda} over h = 4.9 .. 7 lambda); the noise
// (2 Pa per batch, 7 batches x 3 repeats: 0.44 Pa on the mean of 981 Pa) is well inside 1.5 Pa.
TEST(ProgramAnalyses, TheMeasuredPlateauOfASaturatedFillIsTheLawsLastThird) {
  RunFileSpec spec;
  spec.max_fill_m = 7.0 * spec.silo.lambda();
  const json j = run_case("plateau_saturated", repeats(spec, 3));
  const double gamma_lambda = spec.silo.gamma() * spec.silo.lambda();
  const double truth = sampled_plateau(spec);
  ASSERT_NEAR(truth / gamma_lambda, 1.0, 0.005);  // the sampled law itself: within e^-5 of its plateau
  const json& p = j.at("summary").at("saturation_model_free").at("plateau_stress_Pa");
  ASSERT_EQ(p.at("status"), "ok") << p.dump();
  EXPECT_TRUE(p.at("resolved").get<bool>());
  EXPECT_NEAR(value(p), truth, 1.5);
  EXPECT_NEAR(value(p) / gamma_lambda, 1.0, 0.005);
  EXPECT_EQ(j.at("repeats")[0].at("analyses").at("saturation_model_free").at("plateau_batches"), 7);
  // Janssen's sigma_sat against it: gamma lambda / plateau - 1 = +0.33 %, paired by repeat.
  const json& est = j.at("summary").at("saturation_estimates");
  EXPECT_NEAR(value(est.at("janssen_over_plateau")), gamma_lambda / truth - 1.0, 0.002);
  EXPECT_EQ(est.at("janssen_over_plateau").at("n"), 3);
  // The preferred model's sigma_sat is that model's summary, named.
  const json& bottom = j.at("summary").at("bottom");
  const std::string preferred = bottom.at("preferred");
  EXPECT_EQ(bottom.at("preferred_saturation_stress_Pa").at("model"), preferred);
  EXPECT_EQ(value(bottom.at("preferred_saturation_stress_Pa")), value(bottom.at(preferred).at("saturation_stress_Pa")));
  EXPECT_EQ(est.at("preferred_model"), preferred);
}

// A curve that has not saturated has no measured plateau: to 2 lambda it gains 15 % over its last third, to
// 5 lambda still 2.9 % (> 2 %: the mean of its last third lies 1.7 % below gamma lambda); both "not resolved",
// and so are the fits' sigma_sat against it.
TEST(ProgramAnalyses, AFillStillRisingHasNoMeasuredPlateau) {
  for (double fill : {2.0, 5.0}) {
    RunFileSpec spec;
    spec.max_fill_m = fill * spec.silo.lambda();
    const json j = run_case("plateau_rising" + std::to_string(static_cast<int>(fill)), repeats(spec, 3));
    const json& gain = j.at("summary").at("saturation_model_free").at("last_third_gain");
    const double law = (std::exp(-2.0 * fill / 3.0) - std::exp(-fill)) / (1.0 - std::exp(-fill));
    EXPECT_NEAR(value(gain), law, 0.005) << fill;
    const json& p = j.at("summary").at("saturation_model_free").at("plateau_stress_Pa");
    EXPECT_EQ(p.at("status"), "not resolved") << fill;
    EXPECT_FALSE(p.at("resolved").get<bool>());
    EXPECT_TRUE(p.at("value").is_null());
    EXPECT_NE(p.at("reason").get<std::string>().find("still rises"), std::string::npos) << p.dump();
    // The repeats' own last-third means are kept (the case does not report them).
    EXPECT_TRUE(j.at("repeats")[0].at("analyses").at("saturation_model_free").at("plateau_stress_Pa").is_number());
    const json& est = j.at("summary").at("saturation_estimates");
    EXPECT_EQ(est.at("janssen_over_plateau").at("status"), "not resolved");
    EXPECT_EQ(est.at("preferred_over_plateau").at("status"), "not resolved");
  }
}

// On modified (hydrostatic-top) data the AICc prefers the modified model; its sigma_sat = gamma lambda is then the
// preferred one, and it lies on the measured plateau (fill to 7 lambda below l = D: the plateau is the sampled law's).
TEST(ProgramAnalyses, ThePreferredModelsSaturationStressOnModifiedData) {
  RunFileSpec spec;
  spec.hydrostatic_depth_m = spec.silo.diameter_m;
  spec.max_fill_m = spec.hydrostatic_depth_m + 7.0 * spec.silo.lambda();
  const json j = run_case("plateau_modified", repeats(spec, 3));
  const json& bottom = j.at("summary").at("bottom");
  ASSERT_EQ(bottom.at("preferred"), "modified_hydrostatic");
  const json& pref = bottom.at("preferred_saturation_stress_Pa");
  EXPECT_EQ(pref.at("model"), "modified_hydrostatic");
  const double gamma_lambda = spec.silo.gamma() * spec.silo.lambda();
  EXPECT_NEAR(value(pref), gamma_lambda, 0.005 * gamma_lambda);
  const double truth = sampled_plateau(spec);
  const json& est = j.at("summary").at("saturation_estimates");
  EXPECT_NEAR(value(est.at("preferred_over_plateau")), gamma_lambda / truth - 1.0, 0.003);
  EXPECT_EQ(value(est.at("preferred_saturation_stress_Pa")), value(pref));
}

TEST(ProgramAnalyses, OvershootIsDetectedAndQuantified) {
  RunFileSpec spec;
  spec.overshoot_batch = 2;
  spec.overshoot_ratio = 1.17;
  const json j = run_case("overshoot", repeats(spec, 2));
  const json& am = j.at("summary").at("apparent_mass");
  EXPECT_EQ(am.at("overshoot"), "detected");
  EXPECT_EQ(am.at("repeats_with_overshoot"), 2);
  EXPECT_NEAR(value(am.at("max_apparent_over_fill_mass")), 1.17, 1e-9);
  EXPECT_EQ(j.at("repeats")[0].at("analyses").at("apparent_mass").at("max_batch"), 2);
}

// A Janssen length far beyond the data is not determined by them (docs/fit.md "Models", determined lambda): the data fix
// gamma (the initial slope) and lambda only through the deficit below gamma z. A curve with z_max = lambda/8 lies
// within 6 % of the hydrostatic line (delta = 1 - (1 - e^{-x})/x at x = 1/8), below the 10 % bound: with 2 Pa
// of noise on 3700 Pa its own fit gives lambda to a per cent, and the rule of before (lambda < 1e3 z_max) called it
// usable, as a frictionless packing's lambda of 1.25 m with sigma_sat ten times the data. A curve to x = 0.3
// (delta = 14 %) and a saturating one (x = 3) are determined.
TEST(LambdaDetermined, ANearlyHydrostaticCurveIsNotResolvedASaturatingOneIs) {
  synthetic::Rng rng(5);
  const double gamma = 0.6 * 2500 * 9.81, z_max = 0.25;
  StressFitSettings settings;
  settings.fixed_weight_density_Pa_m = gamma;
  settings.diameter_m = 0.04;
  settings.wall_friction = 0.3;
  auto fit_at = [&](double x) {
    const double lambda = z_max / x;
    const Curve c = synthetic::curve(synthetic::depths(20, z_max),
                                     [&](double z) { return synthetic::janssen(z, gamma, lambda); }, 2.0, rng);
    return fit_stress_model(c, StressModel::Janssen, settings);
  };
  auto janssen_deficit = [](double x) { return 1.0 - (1.0 - std::exp(-x)) / x; };
  const StressFit flat = fit_at(0.125);
  EXPECT_NEAR(flat.hydrostatic_deficit, janssen_deficit(0.125), 0.005);
  EXPECT_LT(flat.lambda_m.value, 1e3 * z_max);                    // inside the old bound: "usable" before
  EXPECT_LT(flat.lambda_m.std_error, 0.1 * flat.lambda_m.value);  // and its own error small
  EXPECT_FALSE(flat.lambda_determined);
  EXPECT_FALSE(flat.lambda_usable);
  for (double x : {0.3, 3.0}) {
    const StressFit f = fit_at(x);
    EXPECT_NEAR(f.hydrostatic_deficit, janssen_deficit(x), 0.01) << x;
    EXPECT_TRUE(f.lambda_determined) << x;
    EXPECT_TRUE(f.lambda_usable) << x;
  }
  // The bound in z_max/lambda for Janssen's law: delta(0.2146) = 10 %.
  EXPECT_NEAR(janssen_deficit(0.2146), min_hydrostatic_deficit, 1e-4);
}

// Through the program: repeats of a silo with lambda = 8 z_max (wall friction 0.01) report sigma_sat, lambda and k
// as not resolved, each repeat's fit says so (lambda_status), and the analyses' k from the bottom fit is no number;
// the default silo, filled to 3.75 lambda, reports them.
TEST(ProgramAnalyses, ALambdaFarBeyondTheDataIsNotResolved) {
  RunFileSpec spec;
  spec.silo.wall_friction = 0.01;
  spec.silo.janssen_k = 0.5;  // lambda = 2 m
  spec.max_fill_m = spec.silo.lambda() / 8.0;
  const json j = run_case("nearlyhydrostatic", repeats(spec, 3));
  const json& bottom = j.at("summary").at("bottom").at("janssen");
  for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
    EXPECT_EQ(bottom.at(q).at("status"), "not resolved") << q;
    EXPECT_TRUE(bottom.at(q).at("value").is_null()) << q;
  }
  EXPECT_EQ(bottom.at("repeats_lambda_usable"), 0);
  // The diagnostic over_repeats says so too: it read "ok" with the mean of the three solver numbers.
  for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
    const json& o = j.at("over_repeats").at("bottom").at("janssen").at(q);
    EXPECT_EQ(o.at("status"), "not resolved") << q;
    EXPECT_TRUE(o.at("value").is_null()) << q;
    EXPECT_EQ(o.at("n"), 0) << q;
    EXPECT_EQ(o.at("repeats_lambda_usable"), 0) << q;
  }
  const json& fit = j.at("repeats")[0].at("fits").at("bottom").at("janssen");
  EXPECT_EQ(fit.at("lambda_status"), "not resolved");
  EXPECT_FALSE(fit.at("lambda_determined").get<bool>());
  EXPECT_LT(fit.at("hydrostatic_deficit").get<double>(), min_hydrostatic_deficit);
  EXPECT_TRUE(j.at("summary").at("stress_ratios").at("k_from_bottom_fit").at("value").is_null());
  // k = D/(4 mu_w lambda) is not resolved with that lambda, not "no value" (which the paper printed
  // "D/(4 mu_w lambda) = n/a (no estimate)"), and says why.
  for (const char* q : {"k_from_bottom_fit", "k_from_profile_fit"}) {
    const json& k = j.at("summary").at("stress_ratios").at(q);
    EXPECT_EQ(k.at("status"), "not resolved") << q;
    EXPECT_EQ(k.at("repeats_with_value"), 0) << q;
    EXPECT_EQ(k.at("reason"), "lambda not resolved in any repeat") << q;
  }

  const json deep = run_case("saturating", repeats(RunFileSpec{}, 3));
  const json& b = deep.at("summary").at("bottom").at("janssen");
  EXPECT_EQ(b.at("saturation_stress_Pa").at("status"), "ok");
  EXPECT_EQ(b.at("lambda_m").at("status"), "ok");
  EXPECT_EQ(deep.at("repeats")[0].at("fits").at("bottom").at("janssen").at("lambda_status"), "usable");
  EXPECT_EQ(deep.at("summary").at("stress_ratios").at("k_from_bottom_fit").at("status"), "ok");
  const json& o = deep.at("over_repeats").at("bottom").at("janssen").at("lambda_m");
  EXPECT_EQ(o.at("status"), "ok");
  EXPECT_EQ(o.at("n"), 3);
  EXPECT_EQ(o.at("repeats_lambda_usable"), 3);
}

// over_repeats (the case's diagnostic mean and sd of every estimate): a repeat whose lambda is not usable gives no
// sigma_sat, lambda or k there (its numbers are the solver's at the bound: lambda 10^4 z_max, sigma_sat gamma times
// that), so the entry is the mean over the usable repeats with their count; gamma, which does not depend on lambda,
// keeps every repeat. Three repeats of every model and source; the bottom Janssen fit of the second sits at the
// bound (lambda 2500 m); the profile Janssen fits are not usable in any repeat.
TEST(OverRepeats, ALambdaThatIsNotUsableEntersNoMean) {
  auto repeat = [](double lambda, bool bottom_usable) {
    json r;
    for (const char* source : {"bottom", "profile"}) {
      for (const char* m : {"janssen", "modified_hydrostatic", "modified_slope"}) {
        json& f = r["fits"][source][m];
        const bool janssen = std::string(m) == "janssen";
        const double l = janssen ? lambda : 0.06;
        f["estimates"]["lambda_m"] = {{"value", l}, {"std_error", 0.001}};
        f["estimates"]["saturation_stress_Pa"] = {{"value", 8829.0 * l}, {"std_error", 10.0}};
        f["estimates"]["janssen_k"] = {{"value", 0.04 / (4.0 * 0.3 * l)}, {"std_error", 0.01}};
        f["estimates"]["weight_density_Pa_m"] = {{"value", 8829.0}, {"std_error", 0.0}};
        f["lambda_usable"] = !janssen || (std::string(source) == "bottom" && bottom_usable);
        if (!janssen) r["fits"][source]["selection"][m]["justified"] = false;
      }
    }
    for (const char* ratio : {"k_mean", "k_rr", "k_wall"})
      r["fits"]["stress_ratio"][ratio]["estimates"]["k_inf"] = {{"value", 0.5}, {"std_error", 0.01}};
    return r;
  };
  const json repeats = json::array({repeat(0.05, true), repeat(2500.0, false), repeat(0.07, true)});
  const json o = over_repeats_json(repeats);
  const json& bottom = o.at("bottom").at("janssen");
  EXPECT_EQ(bottom.at("lambda_m").at("n"), 2);
  EXPECT_EQ(bottom.at("lambda_m").at("repeats_lambda_usable"), 2);
  EXPECT_NEAR(bottom.at("lambda_m").at("value").get<double>(), 0.06, 1e-12);  // not (0.05 + 2500 + 0.07) / 3
  EXPECT_NEAR(bottom.at("lambda_m").at("sd").get<double>(), std::sqrt(2.0) * 0.01, 1e-12);
  EXPECT_EQ(bottom.at("lambda_m").at("status"), "ok");
  EXPECT_NEAR(bottom.at("saturation_stress_Pa").at("mean").get<double>(), 8829.0 * 0.06, 1e-9);
  EXPECT_EQ(bottom.at("janssen_k").at("n"), 2);
  EXPECT_EQ(bottom.at("weight_density_Pa_m").at("n"), 3);  // gamma: every repeat
  EXPECT_FALSE(bottom.at("weight_density_Pa_m").contains("repeats_lambda_usable"));
  for (const char* q : {"saturation_stress_Pa", "lambda_m", "janssen_k"}) {
    const json& p = o.at("profile").at("janssen").at(q);
    EXPECT_EQ(p.at("status"), "not resolved") << q;
    EXPECT_TRUE(p.at("value").is_null()) << q;
    EXPECT_EQ(p.at("repeats_lambda_usable"), 0) << q;
  }
  EXPECT_EQ(o.at("bottom").at("modified_slope").at("lambda_m").at("n"), 3);
  EXPECT_EQ(o.at("stress_ratio").at("k_wall").at("k_inf").at("n"), 3);
  EXPECT_FALSE(o.at("stress_ratio").at("k_wall").at("k_inf").contains("repeats_lambda_usable"));
}

// The measured plateau is resolved only where the whole 95 % interval of the last-third gain lies below the
// threshold (0.02), i.e. on its upper end: gains 0, 0.01, 0.02 (mean 0.01, interval 0.01 +- 4.30 x 0.0058, to 0.035)
// may still rise and are not resolved, though the mean and the lower end are below; gains 0.004 to 0.006 (upper
// end 0.0075) are, with the repeats' mean plateau.
TEST(PlateauSummary, IsResolvedOnlyWhereTheGainsUpperEndIsBelowTheThreshold) {
  json repeats = json::array();
  for (double p : {980.0, 982.0, 984.0}) {
    json r;
    r["analyses"]["saturation_model_free"]["plateau_stress_Pa"] = p;
    repeats.push_back(r);
  }
  const json rising = plateau_summary(repeats, repeat_summary_json(std::vector<double>{0.0, 0.01, 0.02}));
  EXPECT_FALSE(rising.at("resolved").get<bool>()) << rising.dump();
  EXPECT_TRUE(rising.at("value").is_null()) << rising.dump();
  EXPECT_GT(rising.at("gain_upper").get<double>(), plateau_gain_threshold);
  const json flat = plateau_summary(repeats, repeat_summary_json(std::vector<double>{0.004, 0.005, 0.006}));
  EXPECT_TRUE(flat.at("resolved").get<bool>()) << flat.dump();
  EXPECT_NEAR(flat.at("value").get<double>(), 982.0, 1e-9);
  EXPECT_LT(flat.at("gain_upper").get<double>(), plateau_gain_threshold);
}

// The overshoot verdict is judged on the repeats' 95 % interval of the largest M_app/M_fill, as every other claim:
// D8-like data of the paper record (mean 1.067 over four repeats, three of them above 1 + tolerance, the interval
// reaching below 1) is not resolved, where the majority rule of before said detected; an interval wholly above
// the line is detected, one wholly below is not, one repeat (no interval) is not resolved.
TEST(OvershootVerdict, IsJudgedOnTheRepeatsInterval) {
  const std::vector<double> d8_like{0.985, 1.02, 1.105, 1.158};
  const json d8 = repeat_summary_json(d8_like);
  ASSERT_GT(d8.at("value").get<double>(), 1.0 + overshoot_tolerance);
  ASSERT_LT(d8.at("ci95")[0].get<double>(), 1.0);
  EXPECT_EQ(std::count_if(d8_like.begin(), d8_like.end(), [](double x) { return x > 1.0 + overshoot_tolerance; }), 3);
  EXPECT_EQ(overshoot_verdict(d8), "not resolved");
  EXPECT_EQ(overshoot_verdict(repeat_summary_json(std::vector<double>{1.15, 1.17, 1.16, 1.18})), "detected");
  EXPECT_EQ(overshoot_verdict(repeat_summary_json(std::vector<double>{0.95, 0.96, 0.97})), "not detected");
  // Above 1 but within the tolerance: not an overshoot.
  EXPECT_EQ(overshoot_verdict(repeat_summary_json(std::vector<double>{1.001, 1.002, 1.003})), "not detected");
  EXPECT_EQ(overshoot_verdict(repeat_summary_json(std::vector<double>{1.3})), "not resolved");
  EXPECT_EQ(overshoot_verdict(json{{"value", nullptr}, {"status", "not resolved"}, {"ci95", nullptr}}), "not resolved");
}

// Through the program: two repeats that overshoot by 17 % and 3 %, whose interval (t = 12.7) reaches below the
// line, are not resolved, though both repeats overshoot; the per-repeat count says 2.
TEST(ProgramAnalyses, OvershootOfScatteredRepeatsIsNotResolved) {
  RunFileSpec spec;
  spec.overshoot_batch = 2;
  std::vector<RunFileSpec> specs = repeats(spec, 2);
  specs[0].overshoot_ratio = 1.17;
  specs[1].overshoot_ratio = 1.03;
  const json j = run_case("overshoot_scattered", specs);
  const json& am = j.at("summary").at("apparent_mass");
  EXPECT_EQ(am.at("repeats_with_overshoot"), 2);
  EXPECT_EQ(am.at("overshoot"), "not resolved");
}

// The slab force balance closes on a profile whose wall shear is the one the law needs, and opens (by about
// the wall term, ~half of rho_b g) when that shear is doubled. Noise: 2 Pa per slab over 6.25 mm slabs gives a
// gradient noise sqrt(2) 2 / 0.00625 = 450 Pa/m, 3 % of rho_b g = 14700 Pa/m; 6 % is twice that.
TEST(ProgramAnalyses, ForceBalanceClosesOnlyWithTheRightShear) {
  RunFileSpec spec;
  spec.balanced_wall_shear = true;
  const json closed = run_case("balanced", repeats(spec, 2));
  EXPECT_LT(value(closed.at("summary").at("force_balance").at("relative_rms_residual")), 0.06);
  spec.shear_scale = 2.0;
  const json open = run_case("unbalanced", repeats(spec, 2));
  EXPECT_GT(value(open.at("summary").at("force_balance").at("relative_rms_residual")), 0.2);
}

// Bottom and internal stress from the same law agree at matched depth; an internal profile 20 % low does not.
TEST(ProgramAnalyses, BottomAgainstInternalAtMatchedDepth) {
  RunFileSpec spec;
  spec.noise_Pa = 5.0;  // so that the repeats scatter: intervals of a few Pa
  const json same = run_case("same", repeats(spec, 4));
  const json& a = same.at("summary").at("bottom_vs_internal");
  EXPECT_GE(a.at("n_matched").get<int>(), 15);
  EXPECT_GE(a.at("n_agree").get<double>(), 0.8 * a.at("n_matched").get<double>());
  spec.profile_scale = 0.8;
  const json low = run_case("low", repeats(spec, 4));
  const json& b = low.at("summary").at("bottom_vs_internal");
  EXPECT_LE(b.at("n_agree").get<double>(), 0.2 * b.at("n_matched").get<double>());
}

// Three k: with full mobilisation (the default synthetic shear mu_w k_wall sigma), tau_w/(mu_w sigma) equals
// k_wall slab by slab; the Janssen fit of the bottom gives the k of the law, 0.5.
TEST(ProgramAnalyses, ThreeStressRatiosAndTheWall) {
  RunFileSpec spec;
  spec.with_contacts = true;
  const json j = run_case("threek", repeats(spec, 2));
  const json& k = j.at("summary").at("stress_ratios");
  EXPECT_NEAR(value(k.at("k_from_wall_shear")), value(k.at("k_wall_measured")), 1e-9);
  EXPECT_NEAR(value(k.at("k_from_bottom_fit")), spec.silo.janssen_k, 0.01);
  EXPECT_NEAR(value(j.at("summary").at("wall").at("mean_mobilisation")), 1.0, 1e-12);
  EXPECT_NEAR(value(j.at("summary").at("wall").at("coulomb_fraction")), 100.0 / 400.0, 1e-12);
  // Without /contacts the fraction is null, not 0.
  const json none = run_case("nocontacts", repeats(RunFileSpec{}, 2));
  EXPECT_TRUE(none.at("summary").at("wall").at("coulomb_fraction").at("value").is_null());
}

// One repeat: values, but no errors, and the status says why; the tables and macros say "one repeat".
TEST(ProgramAnalyses, OneRepeatHasNoErrorsAndSaysSo) {
  const json j = run_case("single", repeats(RunFileSpec{}, 1));
  const json& sat = j.at("summary").at("bottom").at("janssen").at("saturation_stress_Pa");
  EXPECT_EQ(sat.at("status"), "one repeat");
  EXPECT_TRUE(sat.at("std_error").is_null());
  EXPECT_TRUE(sat.at("ci95").is_null());
  EXPECT_TRUE(sat.at("value").is_number());
}

// --min-profile-depth defaults to 2 d: the top slabs (depth <= 4 mm for d = 2 mm) are left out of the profile
// fits; an explicit 0 keeps them.
TEST(ProgramAnalyses, MinProfileDepthDefaultsToTwoDiameters) {
  RunFileSpec spec;
  const json j = run_case("mindepth", repeats(spec, 1));
  EXPECT_DOUBLE_EQ(j.at("settings").at("min_profile_depth_m").get<double>(), 2.0 * spec.silo.particle_diameter_m);
  // 40 slabs of 6.25 mm, centres at 3.125 mm + k 6.25 mm: only the top one lies within 4 mm of the surface.
  EXPECT_EQ(j.at("repeats")[0].at("fits").at("profile").at("n_points"), 39);
  const json all = run_case("mindepthzero", repeats(spec, 1), {"--min-profile-depth", "0"});
  EXPECT_EQ(all.at("repeats")[0].at("fits").at("profile").at("n_points"), 40);
}

// The floor slab's stress ratios do not enter the k(s) fits. In the engine's profiles the floor slab's k_mean,
// k_rr and k_wall are diluted by about 1 - (d/2)/h (below the first layer's centres only the floor's vertical
// branches cross a plane; run_file.hpp, in_floor_layer), an artefact of the slab height, and as the deepest
// points they pulled k_inf of the small silo down by up to 0.17. Two fills identical but for a floor slab at
// half the law's ratios must give the same k(s) fits, bit for bit (the same points), one point fewer than the
// sigma_zz profile, which keeps the floor slab (its sigma_zz is not diluted); the wall and three-k analyses,
// which already left the floor slab out, agree as well.
TEST(ProgramAnalyses, TheFloorSlabsRatiosDoNotEnterTheKFits) {
  RunFileSpec spec;
  spec.with_contacts = true;
  const json law = run_case("floorlaw", repeats(spec, 1));
  spec.floor_slab_ratio_scale = 0.5;
  const json diluted = run_case("floordiluted", repeats(spec, 1));
  const json& a = law.at("repeats")[0].at("fits");
  const json& b = diluted.at("repeats")[0].at("fits");
  // 40 slabs, the top one above 2 d depth: 39 sigma_zz points, 38 ratio points.
  EXPECT_EQ(b.at("profile").at("n_points"), 39);
  for (const char* ratio : {"k_mean", "k_rr", "k_wall"}) {
    EXPECT_EQ(b.at("stress_ratio").at(ratio).at("statistics").at("n_points"), 38) << ratio;
    for (const char* q : {"k_inf", "k_0", "decay_length_m"})
      EXPECT_EQ(a.at("stress_ratio").at(ratio).at("raw_estimates").at(q).at("value").get<double>(),
                b.at("stress_ratio").at(ratio).at("raw_estimates").at(q).at("value").get<double>())
          << ratio << " " << q;
  }
  for (const char* q : {"k_wall_measured", "k_from_wall_shear"})
    EXPECT_EQ(value(law.at("summary").at("stress_ratios").at(q)), value(diluted.at("summary").at("stress_ratios").at(q))) << q;
  EXPECT_EQ(value(law.at("summary").at("wall").at("mean_mobilisation")),
            value(diluted.at("summary").at("wall").at("mean_mobilisation")));
}

// A centre-assigned slab that holds no particle centre (thin slabs: below the first layer's centres, or between
// layers) has no stress of its own; the engine writes sigma = 0 there. janssen-fit --assignment centre took it
// as a measured sigma_zz = 0 at its depth. Now it is left out: one point fewer than the branch profile, and the
// fit's rms residual is the synthetic noise (2 Pa), where the zero among stresses of ~800 Pa put it near 130 Pa.
// Bound 3 x the noise: the rms of 38 Gaussian residuals of sd 2 Pa lies within 2 +- 0.5 Pa.
TEST(ProgramAnalyses, ACentreSlabWithoutCentresIsNotAMeasuredZero) {
  RunFileSpec spec;
  spec.empty_centre_slab = 20;  // depth 0.12 m = 1.8 lambda: sigma_zz of the law 820 Pa there
  const json j = run_case("emptycentre", repeats(spec, 1), {"--assignment", "centre"});
  const json& profile = j.at("repeats")[0].at("fits").at("profile");
  EXPECT_EQ(profile.at("n_points"), 38);
  EXPECT_LT(profile.at("janssen").at("statistics").at("rms_residual").get<double>(), 3 * spec.noise_Pa);
  EXPECT_EQ(j.at("repeats")[0].at("fits").at("stress_ratio").at("k_wall").at("statistics").at("n_points"), 37);
  // The branch profile of the same file has every slab.
  const json b = run_case("emptycentrebranch", repeats(spec, 1));
  EXPECT_EQ(b.at("repeats")[0].at("fits").at("profile").at("n_points"), 39);
}

// A shallow fill: 5 thick slabs (each deeper than the minimum depth), so sigma_zz has 5 points (the --min-points
// default) and the ratios, without the floor slab, 4. The case is fitted (it was refused, exit 1, "4 usable
// points, at least 5 needed", which stopped the quick profile's 15 d trade fill): the stress fits are kept and
// each k(s) is reported not resolved with the reason, in every repeat, the pooled fit and the summary.
TEST(ProgramAnalyses, AStressRatioCurveTooShortToFitIsNotResolvedAndTheCaseIsKept) {
  RunFileSpec spec;
  spec.n_slabs = 5;
  const json j = run_case("shallowratios", repeats(spec, 2));
  ASSERT_TRUE(j.contains("repeats")) << j.dump();
  for (const json& r : j.at("repeats")) {
    EXPECT_EQ(r.at("fits").at("profile").at("n_points"), 5);
    EXPECT_TRUE(r.at("fits").at("profile").at("janssen").at("solver").at("converged").get<bool>());
    for (const char* ratio : {"k_mean", "k_rr", "k_wall"}) {
      const json& f = r.at("fits").at("stress_ratio").at(ratio);
      EXPECT_EQ(f.at("status"), "not resolved") << ratio;
      EXPECT_NE(f.at("reason").get<std::string>().find("4 usable points"), std::string::npos) << f.dump();
      EXPECT_TRUE(f.at("estimates").at("k_inf").at("value").is_null()) << ratio;
      EXPECT_EQ(f.at("statistics").at("n_points"), 4) << ratio;
    }
  }
  for (const char* ratio : {"k_mean", "k_rr", "k_wall"}) {
    const json& s = j.at("summary").at("stress_ratio").at(ratio);
    EXPECT_EQ(s.at("status"), "not resolved") << ratio;
    EXPECT_EQ(s.at("repeats_usable"), 0) << ratio;
    EXPECT_NE(s.at("k_inf").at("status"), "ok") << s.dump();
  }
}

// The study counts a fill's slabs before it simulates, on the surface its fill height would have at the nominal
// packing fraction (study/rules/common.smk, check_slab_counts: slab i kept where H - (i + 1/2) h > 2 d, at least 5).
// Here 5 slabs of h = H/5 = 50 mm, the study's count on the nominal surface H: the top slab's centre 25 mm below it,
// deeper than 2 d = 4 mm, so 5 kept. The measured surface lies 22 mm lower (a denser packing): the top slab's centre
// is 3 mm below it, and the fitter keeps 4. Their stress fits are not made on 4 points: each model's estimates are
// null, the profile says "not resolved" with the slabs kept (4) and needed (5), the pooled profile likewise, the
// case's profile S are "not resolved" with a reason; the bottom fits and the exit code (0) are untouched. Without
// the check the profile was fitted on 4 points (status "fitted") or, before that, the case refused with exit 1.
RunFileSpec shallow_slabs(double surface_offset_m) {
  RunFileSpec spec;
  spec.n_slabs = 5;
  spec.surface_offset_m = surface_offset_m;
  return spec;
}

void expect_profile_not_fitted(const json& profile, std::size_t kept) {
  EXPECT_EQ(profile.at("status"), "not resolved") << profile.dump();
  EXPECT_EQ(profile.at("slabs_kept"), kept);
  EXPECT_EQ(profile.at("slabs_needed"), 5);
  EXPECT_EQ(profile.at("n_points"), kept);
  for (const char* model : {"janssen", "modified_hydrostatic", "modified_slope"}) {
    const json& m = profile.at(model);
    EXPECT_TRUE(m.at("estimates").at("saturation_stress_Pa").at("value").is_null()) << model;
    EXPECT_TRUE(m.at("estimates").at("lambda_m").at("value").is_null()) << model;
    EXPECT_FALSE(m.at("lambda_usable").get<bool>()) << model;
    EXPECT_FALSE(m.at("hydrostatic_depth_resolved").get<bool>()) << model;
    EXPECT_FALSE(m.at("solver").at("converged").get<bool>()) << model;
    EXPECT_EQ(m.at("solver").at("message").get<std::string>().rfind("not fitted: ", 0), 0u) << m.dump();
  }
  for (const char* model : {"modified_hydrostatic", "modified_slope"})
    EXPECT_FALSE(profile.at("selection").at(model).at("justified").get<bool>()) << model;
}

TEST(ProgramAnalyses, AProfileWhoseSurfaceLiesLowerKeepsTooFewSlabsAndIsNotResolved) {
  // On the nominal surface: 5 slabs kept, fitted.
  const json nominal = run_case("nominalsurface", repeats(shallow_slabs(0.0), 2));
  for (const json& r : nominal.at("repeats")) {
    EXPECT_EQ(r.at("fits").at("profile").at("status"), "fitted");
    EXPECT_EQ(r.at("fits").at("profile").at("slabs_kept"), 5);
    EXPECT_FALSE(r.at("fits").at("profile").contains("reason"));
    EXPECT_TRUE(r.at("fits").at("profile").at("janssen").at("solver").at("converged").get<bool>());
  }
  EXPECT_EQ(nominal.at("pooled").at("fits").at("profile").at("status"), "fitted");
  EXPECT_EQ(nominal.at("summary").at("profile").at("repeats_too_few_slabs"), 0);

  // The measured surface 22 mm lower: 4 kept.
  const json low = run_case("lowsurface", repeats(shallow_slabs(-0.022), 2));
  ASSERT_TRUE(low.contains("repeats")) << low.dump();
  EXPECT_TRUE(low.at("converged").get<bool>());  // a fit not made is not a fit that did not converge
  for (const json& r : low.at("repeats")) {
    const json& profile = r.at("fits").at("profile");
    expect_profile_not_fitted(profile, 4);
    const std::string reason = profile.at("reason");
    EXPECT_NE(reason.find("/profile/branch/sigma_zz_Pa keeps 4 slabs deeper than 0.004 m (--min-profile-depth) below "
                          "its measured surface; at least 5 needed (--min-points)"),
              std::string::npos)
        << reason;
    EXPECT_TRUE(r.at("fits").at("bottom").at("janssen").at("lambda_usable").get<bool>());
  }
  const json& pooled = low.at("pooled").at("fits").at("profile");
  expect_profile_not_fitted(pooled, 8);
  EXPECT_NE(pooled.at("reason").get<std::string>().find("the profile of 2 of 2 repeats"), std::string::npos)
      << pooled.at("reason");
  const json& summary = low.at("summary").at("profile");
  EXPECT_EQ(summary.at("repeats_too_few_slabs"), 2);
  for (const char* model : {"janssen", "modified_hydrostatic", "modified_slope"}) {
    const json& s = summary.at(model).at("saturation_stress_Pa");
    EXPECT_EQ(s.at("status"), "not resolved") << model;
    EXPECT_EQ(s.at("reason"), "2 of 2 repeats keep too few slabs to fit (repeats/<i>/fits/profile/reason)") << model;
  }
  EXPECT_EQ(summary.at("preferred"), "janssen");  // no modified model justified: Janssen, not resolved
  EXPECT_EQ(low.at("summary").at("bottom").at("janssen").at("saturation_stress_Pa").at("status"), "ok");
}

// One repeat of two keeps too few slabs: its profile is not fitted, the other's is; the pooled profile is not (its
// curve would lean on the other repeat's slabs) and the case's profile S are not resolved (a value needs every repeat).
TEST(ProgramAnalyses, OneRepeatWithTooFewSlabsLeavesTheCasesProfileNotResolved) {
  std::vector<RunFileSpec> specs = repeats(shallow_slabs(0.0), 2);
  specs[1].surface_offset_m = -0.022;
  const json j = run_case("onelow", specs);
  EXPECT_EQ(j.at("repeats")[0].at("fits").at("profile").at("status"), "fitted");
  expect_profile_not_fitted(j.at("repeats")[1].at("fits").at("profile"), 4);
  const json& pooled = j.at("pooled").at("fits").at("profile");
  expect_profile_not_fitted(pooled, 9);
  EXPECT_NE(pooled.at("reason").get<std::string>().find("the profile of 1 of 2 repeats ("), std::string::npos)
      << pooled.at("reason");
  EXPECT_NE(pooled.at("reason").get<std::string>().find("repeat1.h5) keeps fewer than 5 slabs"), std::string::npos)
      << pooled.at("reason");
  const json& summary = j.at("summary").at("profile");
  EXPECT_EQ(summary.at("repeats_too_few_slabs"), 1);
  EXPECT_EQ(summary.at("janssen").at("saturation_stress_Pa").at("status"), "not resolved");
  EXPECT_EQ(summary.at("janssen").at("saturation_stress_Pa").at("reason"),
            "1 of 2 repeats keep too few slabs to fit (repeats/<i>/fits/profile/reason)");
}

// A profile of 3 slabs (it was refused, exit 1, "has 3 usable points, at least 5 needed"), and --min-points 6 on the
// nominal 5: not fitted, the case kept, the minimum the one asked for.
TEST(ProgramAnalyses, ThreeSlabsOrAHigherMinimumAreNotResolved) {
  RunFileSpec three;
  three.n_slabs = 3;
  expect_profile_not_fitted(run_case("threeslabs", repeats(three, 2)).at("repeats")[0].at("fits").at("profile"), 3);
  const json six = run_case("minsix", repeats(shallow_slabs(0.0), 2), {"--min-points", "6"});
  const json& profile = six.at("repeats")[0].at("fits").at("profile");
  EXPECT_EQ(profile.at("status"), "not resolved");
  EXPECT_EQ(profile.at("slabs_kept"), 5);
  EXPECT_EQ(profile.at("slabs_needed"), 6);
}

// Repeats whose profiles' surfaces are offset by 0.3 slab (through the program): the pooled k(s) fits keep the
// slab height as the decay bound, and the k_wall decay of the synthetic law (20 mm, 3.2 slabs) is resolved.
TEST(ProgramAnalyses, OffsetSurfaceHeightsKeepTheDecayBound) {
  std::vector<RunFileSpec> specs = repeats(RunFileSpec{}, 2);
  specs[1].surface_offset_m = 0.3 * specs[1].max_fill_m / static_cast<double>(specs[1].n_slabs);
  const json j = run_case("offset", specs);
  const double slab = specs[0].max_fill_m / static_cast<double>(specs[0].n_slabs);
  const json& pooled = j.at("pooled").at("fits").at("stress_ratio").at("k_wall");
  EXPECT_DOUBLE_EQ(pooled.at("decay_length_bound_m").get<double>(), slab);
  EXPECT_EQ(j.at("summary").at("stress_ratio").at("k_wall").at("status"), "resolved");
  EXPECT_EQ(j.at("summary").at("stress_ratio").at("k_wall").at("repeats_resolved"), 2);
}

}  // namespace

// ---- the hydrostatic extent (docs/fit.md "Analyses") ----

// Janssen's own extent: the root of (1 - e^{-x})/x = 1 - band, checked by putting it back into the equation
// (round-off of the Lambert-W form near its branch point: 1e-12), and against the series
// (1 - e^{-x})/x = 1 - x/2 + x^2/6 - ..., whose first term gives x = 2 band for a small band.
TEST(HydrostaticExtent, JanssensOwnExtentSolvesItsEquation) {
  for (double band : {0.01, 0.05, 0.2}) {
    const double x = janssen_hydrostatic_extent_over_lambda(band);
    EXPECT_GT(x, 0.0);
    EXPECT_NEAR((1.0 - std::exp(-x)) / x, 1.0 - band, 1e-12) << band;
  }
  EXPECT_NEAR(janssen_hydrostatic_extent_over_lambda(0.001), 0.002, 2e-6);  // next term: x^2/6 / (1/2) ~ 1e-6
}

// On finely sampled curves: Janssen's law ends its region at x lambda (within one sample), a hydrostatic line
// that turns flat at sigma = gamma L ends it at the last sample <= L / (1 - band) (where gamma L / (gamma s)
// falls below 1 - band), a stress above the line (an overshoot) does not end it, and the two edge cases say so.
TEST(HydrostaticExtent, EndsWhereTheStressLeavesTheBandBelowTheLine) {
  const double gamma = 2.0, lambda = 1.0, step = 1e-3, flat = 0.5;
  std::vector<double> s, janssen, turning, line, low;
  for (int i = 1; i <= 3000; ++i) {
    s.push_back(step * i);
    janssen.push_back(gamma * lambda * (1.0 - std::exp(-s.back() / lambda)));
    turning.push_back(gamma * std::min(s.back(), flat) * (i == 100 ? 1.3 : 1.0));  // an overshoot at s = 0.1
    line.push_back(gamma * s.back());
    low.push_back(0.9 * gamma * s.back());
  }
  // The last sample at or above the root: the region's deepest slab, not the first one out of it.
  const auto last_sample_below = [&](double x) { return step * std::floor(x / step); };
  const HydrostaticExtent j = hydrostatic_extent(s, janssen, gamma);
  EXPECT_EQ(j.status, "resolved");
  EXPECT_NEAR(j.depth_m, last_sample_below(janssen_hydrostatic_extent_over_lambda() * lambda), 1e-12);
  const HydrostaticExtent t = hydrostatic_extent(s, turning, gamma);
  EXPECT_EQ(t.status, "resolved");
  EXPECT_NEAR(t.depth_m, last_sample_below(flat / (1.0 - hydrostatic_band)), 1e-12);
  const HydrostaticExtent all = hydrostatic_extent(s, line, gamma);
  EXPECT_EQ(all.status, "hydrostatic throughout");
  EXPECT_TRUE(std::isnan(all.depth_m));  // a lower bound only: no number
  const HydrostaticExtent none = hydrostatic_extent(s, low, gamma);
  EXPECT_EQ(none.status, "below the first slab");
  EXPECT_TRUE(std::isnan(none.depth_m));
}

// Through the program, on run files of the synthetic law: the case's extent is the law's, to one slab
// (6.25 mm; the noise, 2 Pa on ~700 Pa, moves the crossing by less than a slab), for Janssen's law (x lambda)
// and for a hydrostatic top of depth l (the root of sigma(z) = (1 - band) gamma z beyond l, by bisection);
// the first lies a tenth of lambda deep, the second beyond l, as the modified fits with l close to lambda of
// the paper's cases need.
TEST(ProgramAnalyses, TheHydrostaticExtentIsTheLawsToOneSlab) {
  RunFileSpec spec;
  spec.silo.wall_friction = 0.1;
  spec.silo.janssen_k = 0.2;  // lambda = 0.5 m, so that x lambda = 52 mm spans eight slabs
  const double lambda = spec.silo.lambda(), gamma = spec.silo.gamma(), slab = spec.max_fill_m / static_cast<double>(spec.n_slabs);
  const json janssen = run_case("extentjanssen", repeats(spec, 3));
  const json& hj = janssen.at("summary").at("hydrostatic_extent");
  EXPECT_NEAR(value(hj.at("extent_m")), janssen_hydrostatic_extent_over_lambda() * lambda, slab);
  EXPECT_NEAR(hj.at("janssen_extent_over_lambda").get<double>(), janssen_hydrostatic_extent_over_lambda(), 1e-15);
  spec.hydrostatic_depth_m = 0.15;
  double lo = spec.hydrostatic_depth_m, hi = spec.max_fill_m;  // sigma - 0.95 gamma z: >= 0 at l, < 0 at H
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (synthetic::modified_hydrostatic(mid, gamma, spec.hydrostatic_depth_m, lambda) >= (1.0 - hydrostatic_band) * gamma * mid
         ? lo : hi) = mid;
  }
  const json top = run_case("extenttop", repeats(spec, 3));
  const json& ht = top.at("summary").at("hydrostatic_extent");
  EXPECT_NEAR(value(ht.at("extent_m")), lo, slab);
  EXPECT_GT(value(ht.at("extent_m")), spec.hydrostatic_depth_m - slab);
  EXPECT_EQ(top.at("repeats")[0].at("analyses").at("hydrostatic_extent").at("status"), "resolved");
  // Each repeat places the end between two slabs one slab height apart and reports their midpoint. The case's
  // uncertainty is never below the resolution's, slab/sqrt(12), nor below the repeats' s.e.; where the repeats end
  // in the same slab (here the hydrostatic top's three; Janssen's end in two neighbouring slabs) its 95 % interval
  // covers both slabs of every repeat (docs/fit.md "Quantities read on a grid"), where the repeats' s.e. alone
  // gave an interval a fraction of a slab wide.
  std::size_t single_slab_cases = 0;
  for (const json* c : {&janssen, &top}) {
    const json& summary = c->at("summary").at("hydrostatic_extent").at("extent_m");
    ASSERT_EQ(summary.at("status"), "ok");
    const double low = summary.at("ci95")[0].get<double>(), high = summary.at("ci95")[1].get<double>();
    const double u = summary.at("std_error").get<double>();
    EXPECT_NEAR(summary.at("resolution_std_uncertainty").get<double>(), slab / std::sqrt(12.0), 1e-12);
    EXPECT_GE(u * (1.0 + 1e-12), slab / std::sqrt(12.0));
    EXPECT_GE(u * (1.0 + 1e-12), summary.at("repeat_std_error").get<double>());
    double scatter = 0.0;
    for (const json& r : c->at("repeats")) {
      const json& e = r.at("analyses").at("hydrostatic_extent");
      const double in = e.at("last_in_band_depth_m").get<double>(), below = e.at("first_below_band_depth_m").get<double>();
      EXPECT_NEAR(below - in, slab, 1e-9);
      EXPECT_NEAR(e.at("resolution_m").get<double>(), below - in, 1e-15);
      EXPECT_NEAR(e.at("extent_m").get<double>(), 0.5 * (in + below), 1e-15);
      scatter = std::max(scatter, std::abs(e.at("extent_m").get<double>() - value(summary)));
    }
    if (scatter > 0.25 * slab) continue;  // not one slab in every repeat
    ++single_slab_cases;
    for (const json& r : c->at("repeats")) {
      const json& e = r.at("analyses").at("hydrostatic_extent");
      EXPECT_LE(low, e.at("last_in_band_depth_m").get<double>());
      EXPECT_GE(high, e.at("first_below_band_depth_m").get<double>());
    }
  }
  EXPECT_GE(single_slab_cases, 1u);  // the case this rule is for is exercised
}

// The rule on its own (repeats.hpp resolution_limited_summary_json): repeats that all read the same grid interval
// (no scatter at all) get the resolution's uncertainty, width/sqrt(12), and a 95 % interval of 1.96 of it each
// side, which covers the interval's two ends (0.566 widths > 0.5); the repeats' s.e. alone gives an interval of
// zero width. Where the repeats scatter far more than the grid, the interval is theirs (Student's t with n - 1
// degrees of freedom) to within the resolution's share; in between, Welch-Satterthwaite's degrees of freedom:
// a resolution term equal to the repeats' s.e. makes u^4 / s.e.^4 = 4, so nu_eff = 4 (n - 1).
TEST(QuantitiesOnAGrid, TheIntervalIsNeverNarrowerThanTheGridItIsReadOn) {
  const double h = 0.006, z = 0.05;
  const json same = resolution_limited_summary_json({z + h / 2, z + h / 2, z + h / 2, z + h / 2}, {h, h, h, h});
  ASSERT_EQ(same.at("status"), "ok");
  EXPECT_DOUBLE_EQ(same.at("value").get<double>(), z + h / 2);
  EXPECT_EQ(same.at("repeat_std_error").get<double>(), 0.0);
  EXPECT_NEAR(same.at("std_error").get<double>(), h / std::sqrt(12.0), 1e-15);
  EXPECT_TRUE(same.at("effective_dof").is_null());  // infinite
  EXPECT_NEAR(same.at("t_quantile_95").get<double>(), 1.959964, 1e-6);
  EXPECT_LE(same.at("ci95")[0].get<double>(), z);
  EXPECT_GE(same.at("ci95")[1].get<double>(), z + h);

  std::vector<double> wide{0.0, 0.3, 0.1, 0.2};
  const RepeatSummary alone = summarise_repeats(wide);
  const json scattered = resolution_limited_summary_json(wide, {h, h, h, h});
  EXPECT_NEAR(scattered.at("repeat_std_error").get<double>(), alone.std_error, 1e-15);
  EXPECT_NEAR(scattered.at("std_error").get<double>(), alone.std_error, 1e-3 * alone.std_error);
  EXPECT_NEAR(scattered.at("ci95")[1].get<double>() - scattered.at("value").get<double>(), alone.half_width_95,
              2e-3 * alone.half_width_95);
  EXPECT_LE(scattered.at("ci95")[0].get<double>(), alone.mean - alone.half_width_95);

  // A pair {z, z + 2a} has s.e. a (sd = sqrt(2) a); a width of a sqrt(12) puts the resolution term at a too.
  const double a = 0.01;
  const json matched = resolution_limited_summary_json({z, z + 2 * a}, {a * std::sqrt(12.0), a * std::sqrt(12.0)});
  EXPECT_NEAR(matched.at("repeat_std_error").get<double>(), a, 1e-15);
  EXPECT_NEAR(matched.at("std_error").get<double>(), std::sqrt(2.0) * a, 1e-15);
  EXPECT_EQ(matched.at("effective_dof").get<double>(), 4.0);
  EXPECT_NEAR(matched.at("t_quantile_95").get<double>(), 2.776445, 1e-6);  // t(0.975, 4)

  // One repeat: no scatter to combine with, so no error (the project's rule), but the resolution is kept.
  const json one = resolution_limited_summary_json({z}, {h});
  EXPECT_EQ(one.at("status"), "one repeat");
  EXPECT_TRUE(one.at("ci95").is_null());
  EXPECT_NEAR(one.at("resolution_m").get<double>(), h, 1e-15);
  EXPECT_THROW(resolution_limited_summary_json({z, z}, {h}), std::invalid_argument);
  EXPECT_THROW(resolution_limited_summary_json({z, z}, {h, -h}), std::invalid_argument);
}

// ---- l at a measured depth (docs/fit.md "l at a measured depth") ----

// The rule itself: on a depth, within 1e-6 of the smallest spacing (the spacing of 0 and the depths), or not.
TEST(MeasuredDepth, TheMatchIsWithinAMillionthOfTheSmallestSpacing) {
  const std::vector<double> z{0.04, 0.01, 0.02, 0.03};  // unsorted on purpose; spacing 0.01 (0 to 0.01 included)
  const MeasuredDepthMatch on = measured_depth_match(0.03, z);
  EXPECT_TRUE(on.at_measured_depth);
  EXPECT_EQ(on.nearest_depth_m, 0.03);
  EXPECT_EQ(on.offset_over_spacing, 0.0);
  EXPECT_TRUE(measured_depth_match(0.03 + 0.5e-8, z).at_measured_depth);  // 5e-7 of a spacing
  const MeasuredDepthMatch off = measured_depth_match(0.03 + 2e-8, z);  // 2e-6 of a spacing
  EXPECT_FALSE(off.at_measured_depth);
  EXPECT_NEAR(off.offset_over_spacing, 2e-6, 1e-12);
  EXPECT_FALSE(measured_depth_match(0.025, z).at_measured_depth);
  EXPECT_NEAR(measured_depth_match(0.025, z).offset_over_spacing, 0.5, 1e-12);
  EXPECT_FALSE(measured_depth_match(not_available, z).at_measured_depth);
  EXPECT_TRUE(std::isnan(measured_depth_match(not_available, z).offset_over_spacing));
}

// Repeats of a hydrostatic-top curve sampled at seven depths 0.01 ... 0.07 m (gamma 14000 Pa/m fixed, lambda 0.04 m),
// each with its own 1 Pa noise, fitted with the fitter and summarised as the case file does. `raised`: the point at
// the true l = 0.03 m (a data depth) lies 30 Pa above the line, which a concave model cannot reach: the least cost is
// then the kink at that depth in every repeat (the model's highest value there is gamma z), and the repeats' l agree
// to roundoff whatever their noise. Otherwise l = 0.035 m, between two depths, and the noise moves it.
json measured_depth_repeats(bool raised) {
  const double gamma = 14000.0, lambda = 0.04, l = raised ? 0.028 : 0.035;
  StressFitSettings fs;
  fs.fixed_weight_density_Pa_m = gamma;
  fs.diameter_m = 0.04;
  fs.wall_friction = 0.3;
  json repeats = json::array();
  for (unsigned long seed = 1; seed <= 4; ++seed) {
    synthetic::Rng rng(100 + seed);
    Curve c;
    for (int i = 1; i <= 7; ++i) {
      const double z = 0.01 * i;
      c.depth_m.push_back(z);
      c.value.push_back(synthetic::modified_hydrostatic(z, gamma, l, lambda) + rng.gaussian(1.0) +
                        (raised && i == 3 ? 30.0 : 0.0));
    }
    json r;
    for (StressModel m : all_stress_models()) r["fits"]["bottom"][model_key(m)] = stress_fit_json(fit_stress_model(c, m, fs));
    repeats.push_back(r);
  }
  return repeats;
}

TEST(MeasuredDepth, AnLOnAMeasuredDepthIsReportedWithTheRepeatsProfileIntervalsNotTheirScatter) {
  const json repeats = measured_depth_repeats(true);
  double lowest = HUGE_VAL, highest = -HUGE_VAL;
  std::vector<double> ls;
  for (const json& r : repeats) {
    const json& f = r.at("fits").at("bottom").at("modified_hydrostatic");
    ASSERT_TRUE(f.at("hydrostatic_depth_resolved").get<bool>());
    EXPECT_TRUE(f.at("hydrostatic_depth_at_measured_depth").get<bool>()) << f.dump();
    EXPECT_EQ(f.at("hydrostatic_depth_nearest_measured_depth_m").get<double>(), 0.03);
    ls.push_back(f.at("estimates").at("hydrostatic_depth_m").at("value").get<double>());
    EXPECT_NEAR(ls.back(), 0.03, 1e-12);
    const json& p = f.at("profile_interval_95").at("hydrostatic_depth_m");
    lowest = std::min(lowest, p.at("lower").get<double>());
    highest = std::max(highest, p.at("upper").get<double>());
  }
  const json s = stress_source_summary(repeats, "bottom").at("modified_hydrostatic");
  EXPECT_EQ(s.at("repeats_at_measured_depth"), 4);
  EXPECT_TRUE(s.at("hydrostatic_depth_at_measured_depth").get<bool>());
  EXPECT_EQ(s.at("hydrostatic_depth_status"), "resolved");
  const json& l = s.at("hydrostatic_depth_m");
  EXPECT_EQ(l.at("status"), "at a measured depth");
  EXPECT_NEAR(l.at("value").get<double>(), 0.03, 1e-12);
  EXPECT_TRUE(l.at("std_error").is_null());
  EXPECT_EQ(l.at("ci95")[0].get<double>(), lowest);
  EXPECT_EQ(l.at("ci95")[1].get<double>(), highest);
  EXPECT_EQ(l.at("ci95_ends")[0], "closed");
  // The repeats' own S stays, under its name: an error of roundoff, against a hull of several millimetres.
  const json& scatter = s.at("hydrostatic_depth_repeat_scatter_m");
  EXPECT_EQ(scatter.at("status"), "ok");
  EXPECT_LT(scatter.at("std_error").get<double>(), 1e-9);
  EXPECT_GT(highest - lowest, 1e-3);
}

TEST(MeasuredDepth, AnLBetweenDepthsKeepsTheRepeatsError) {
  const json repeats = measured_depth_repeats(false);
  std::vector<double> ls;
  for (const json& r : repeats) {
    const json& f = r.at("fits").at("bottom").at("modified_hydrostatic");
    ASSERT_TRUE(f.at("hydrostatic_depth_resolved").get<bool>());
    EXPECT_FALSE(f.at("hydrostatic_depth_at_measured_depth").get<bool>()) << f.dump();
    EXPECT_GT(f.at("hydrostatic_depth_offset_over_spacing").get<double>(), 1e-3);
    ls.push_back(f.at("estimates").at("hydrostatic_depth_m").at("value").get<double>());
  }
  const json s = stress_source_summary(repeats, "bottom").at("modified_hydrostatic");
  EXPECT_EQ(s.at("repeats_at_measured_depth"), 0);
  EXPECT_FALSE(s.at("hydrostatic_depth_at_measured_depth").get<bool>());
  EXPECT_FALSE(s.contains("hydrostatic_depth_repeat_scatter_m"));
  const json& l = s.at("hydrostatic_depth_m");
  EXPECT_EQ(l.at("status"), "ok");
  const RepeatSummary expected = summarise_repeats(ls);
  EXPECT_NEAR(l.at("value").get<double>(), expected.mean, 1e-15);
  EXPECT_NEAR(l.at("std_error").get<double>(), expected.std_error, 1e-15);
  EXPECT_GT(expected.std_error, 0.0);
}

// ---- found by the mutation audit of session 28 (H2): each test below failed on a mutant the others let through ----

// A decay not resolved keeps k_inf only where every repeat's decay sat at the slab-height bound (docs/fit.md,
// "Resolved over repeats"): two of three at the bound and one whose decay ran beyond the 0.25 m profile (no plateau
// to speak of there) is no k_inf. The rule with "most" in place of "every" reported the mean of the three.
TEST(CaseSummary, KInfOfAnUnresolvedDecayNeedsEveryRepeatAtTheSlabBound) {
  const json every = json::array({ratio_repeat(false, 0.80, 0.006, 1.5, true), ratio_repeat(false, 0.82, 0.006, 1.5, true),
                                  ratio_repeat(false, 0.81, 0.006, 1.5, true)});
  const json e = stress_ratio_summary(every, "k_wall");
  EXPECT_EQ(e.at("status"), "not resolved");
  EXPECT_NEAR(e.at("k_inf").at("value").get<double>(), 0.81, 1e-12);
  const json most = json::array({ratio_repeat(false, 0.80, 0.006, 1.5, true), ratio_repeat(false, 0.82, 0.006, 1.5, true),
                                 ratio_repeat(false, 0.60, 0.50, 1.0, false)});
  const json m = stress_ratio_summary(most, "k_wall");
  EXPECT_EQ(m.at("repeats_usable"), 0);
  EXPECT_EQ(m.at("status"), "not resolved");
  EXPECT_EQ(m.at("k_inf").at("status"), "not resolved");
  EXPECT_TRUE(m.at("k_inf").at("value").is_null());
}

// Bottom against internal stress (docs/fit.md "Analyses"): a batch agrees when the 95 % interval of the repeats' mean
// difference, mean +- t(0.975, 3) sd/2 over four repeats, contains 0. Worked out by hand: differences {1, 2, 3, 4} Pa
// have mean 2.5 and half-width 3.182446 x 0.645497 = 2.054 Pa, so 0 lies outside (but inside twice the half-width,
// where a rule "within 2 half-widths" let it agree); {-1, 0, 1, 2}: mean 0.5 inside; {10, 11, 12, 13}: outside.
TEST(BottomVsInternal, ABatchAgreesWhenItsIntervalContainsZero) {
  const double diff[4][3] = {{1, -1, 10}, {2, 0, 11}, {3, 1, 12}, {4, 2, 13}};
  json repeats = json::array();
  for (const auto& d : diff) {
    json r;
    r["analyses"]["bottom_vs_internal"] = {{"fill_height_m", {0.1, 0.2, 0.3}},
                                           {"bottom_stress_Pa", {100.0, 100.0, 100.0}},
                                           {"internal_stress_Pa", {100.0 - d[0], 100.0 - d[1], 100.0 - d[2]}},
                                           {"difference_Pa", {d[0], d[1], d[2]}}};
    repeats.push_back(r);
  }
  const json s = bottom_vs_internal_summary(repeats);
  const double hw = 3.182446 * standard_error_of({1, 2, 3, 4});
  ASSERT_GT(2.5, hw);
  ASSERT_LT(2.5, 2.0 * hw);
  EXPECT_NEAR(s.at("difference_Pa").at("half_width_95")[0].get<double>(), hw, 1e-5);
  EXPECT_EQ(s.at("agree"), json::array({false, true, false}));
  EXPECT_EQ(s.at("n_matched"), 3);
  EXPECT_EQ(s.at("n_agree"), 1);
  EXPECT_NEAR(s.at("relative_half_width_95")[1].get<double>(), hw / 100.0, 1e-7);
}

// The extrapolation mark at its margin (fit.hpp extrapolation_margin, 20 %): noise-free Janssen fills to x = z_max/lambda
// give sigma_sat / sigma(z_max) = 1 / (1 - e^{-x}) exactly, 1.30 and 1.25 (x = ln(13/3), ln 5: marked) and 1.15 and
// 1.10 (x = ln(23/3), ln 11: not). The test above (0.5 and 5 lambda: ratios 2.5 and 1.007) let the margin move to 40 %.
TEST(Extrapolation, TheMarkStartsTwentyPercentAboveTheDeepestStress) {
  const Silo silo;
  const double lambda = silo.lambda();
  for (const auto& [ratio, expected] : {std::pair{1.30, true}, std::pair{1.25, true}, std::pair{1.15, false},
                                        std::pair{1.10, false}}) {
    const double x = std::log(ratio / (ratio - 1.0));  // 1 / (1 - e^{-x}) = ratio
    synthetic::Rng unused(1);  // noise 0: the curve is the law
    const Curve c = synthetic::curve(synthetic::depths(40, x * lambda),
                                     [&](double z) { return synthetic::janssen(z, silo.gamma(), lambda); }, 0.0, unused);
    const StressFit f = fit_stress_model(c, StressModel::Janssen, synthetic::settings_for(silo));
    ASSERT_TRUE(f.solver.converged) << f.solver.message;
    EXPECT_NEAR(f.saturation_stress_Pa.value / f.max_measured_stress_Pa, ratio, 1e-6) << "x = " << x;
    EXPECT_EQ(f.extrapolated, expected) << "sigma_sat / deepest stress " << ratio;
  }
}
