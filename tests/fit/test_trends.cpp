// The trend fits of `janssen-fit study` (src/fit/study.cpp weighted_line_json, docs/fit.md "Trends") on synthetic
// cases: the coverage of the 95 % intervals the claims read (coefficient +- quantile_95 x std_error), and that a
// case without an error (not resolved, one repeat) is left out and named, never fitted as a 0.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "repeats.hpp"
#include "study.hpp"
#include "synthetic.hpp"

namespace {

using janssen::fit::Estimate;
using janssen::fit::TrendPoint;
using janssen::fit::weighted_line_json;
using nlohmann::json;

// Coverage of the slope's and the intercept's 95 % intervals over 1000 synthetic studies of `cases` cases at
// x = 6, 8, 10, ... (D/d) with y = 3 + 0.7 x, each case the mean of `repeats` repeats with Gaussian scatter of
// sd 1 + 0.5 i (case i: the cases differ in their scatter, as the narrow and wide silos do), its error
// sd/sqrt(n) from its own repeats, as the case summary gives it.
//
// Band: a correct 95 % interval covers Binomial(1000, 0.95) times, mean 950, sd 6.9; the Welch-Satterthwaite t
// is conservative for the fewest repeats (97.7 % for two cases of two repeats in 4000 trials of the same
// scheme in numpy), mean 977, sd 4.7. Accepting 930..992 of 1000 leaves > 2.8 sd on each side of both. The
// normal quantile (1.96) that treated the repeats' errors as known covered 81 %, 86 %, 90 % and 93 % in the
// four set-ups (the numpy trials): outside the band in at least three.
struct Coverage {
  int slope = 0, intercept = 0;
};

Coverage coverage(std::size_t cases, std::size_t repeats, unsigned long seed) {
  synthetic::Rng rng(seed);
  constexpr double c0 = 3.0, c1 = 0.7;
  Coverage count;
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<TrendPoint> points;
    for (std::size_t i = 0; i < cases; ++i) {
      const double x = 6.0 + 2.0 * static_cast<double>(i), sd = 1.0 + 0.5 * static_cast<double>(i);
      std::vector<double> values;
      for (std::size_t r = 0; r < repeats; ++r) values.push_back(c0 + c1 * x + rng.gaussian(sd));
      const janssen::fit::RepeatSummary s = janssen::fit::summarise_repeats(values);
      points.push_back({"case" + std::to_string(i), x, Estimate{s.mean, s.std_error}, repeats, "ok"});
    }
    const json fit = weighted_line_json(points);
    auto covers = [](const json& e, double truth) {
      return std::fabs(e.at("value").get<double>() - truth) <=
             e.at("quantile_95").get<double>() * e.at("std_error").get<double>();
    };
    count.slope += covers(fit.at("slope"), c1) ? 1 : 0;
    count.intercept += covers(fit.at("intercept"), c0) ? 1 : 0;
  }
  return count;
}

TEST(TrendCoverage, IntervalsCoverWithTheRepeatsDegreesOfFreedom) {
  // The ci profile (two diameters, two repeats), three cases of two, the quick profile (four of three) and the
  // paper profile (five of four).
  const std::vector<std::pair<std::size_t, std::size_t>> setups{{2, 2}, {3, 2}, {4, 3}, {5, 4}};
  unsigned long seed = 2026;
  for (const auto& [cases, repeats] : setups) {
    const Coverage c = coverage(cases, repeats, seed++);
    EXPECT_GE(c.slope, 930) << cases << " cases of " << repeats << " repeats: slope";
    EXPECT_LE(c.slope, 992) << cases << " cases of " << repeats << " repeats: slope";
    EXPECT_GE(c.intercept, 930) << cases << " cases of " << repeats << " repeats: intercept";
    EXPECT_LE(c.intercept, 992) << cases << " cases of " << repeats << " repeats: intercept";
  }
}

// Two cases of two repeats, errors from the repeats (no degree of freedom left for chi^2): slope =
// (y2 - y1)/(x2 - x1), a_i = -+1/(x2 - x1), so nu = (se1^2 + se2^2)^2 / (se1^4 + se2^4) (one degree of freedom per
// case's error) and the quantile is t(0.975, nu): 12.71 at nu = 1 (one error dominates) to 4.30 at nu = 2
// (equal errors). Here equal errors: nu = 2.
TEST(TrendCoverage, TwoCasesOfTwoRepeatsTakeStudentsTWithTwoDegreesOfFreedom) {
  const json fit = weighted_line_json({{"a", 6.0, {10.0, 1.0}, 2, "ok"}, {"b", 8.0, {16.0, 1.0}, 2, "ok"}});
  EXPECT_NEAR(fit.at("slope").at("value").get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(fit.at("slope").at("std_error").get<double>(), std::sqrt(2.0) / 2.0, 1e-12);
  EXPECT_NEAR(fit.at("slope").at("quantile_95").get<double>(), 4.302652729749462, 1e-9);  // t(0.975, 2)
  // slope / se = 4.24 < 4.30: at 95 % this slope's sign is not shown, though it lies 4 s.e. from 0.
}

// Three cases that scatter far more than their errors: the covariance is scaled by chi^2/nu with nu = points - 2
// = 1, and the quantile is Student's t with that one degree of freedom (found by the mutation audit,
// tests/mutation/fit.yaml, F17: nu = points - 1 passed every test, the program's scaling test reading the scale
// it checks from the output). Points (0, 0), (1, 1), (2, 0) with errors 0.1: the line y = 1/3, residuals
// -1/3, 2/3, -1/3, chi^2 = (6/9)/0.01 = 200/3; the scaled slope error is then the unweighted least-squares one,
// sqrt(SSR/(n - 2) / Sxx) = sqrt((2/3)/2) = sqrt(1/3); t(0.975, 1) = 12.706204736. Tolerances: rounding.
TEST(TrendCoverage, ThreeScatteredCasesLeaveOneDegreeOfFreedom) {
  const json fit = weighted_line_json({{"a", 0.0, {0.0, 0.1}, 3, "ok"}, {"b", 1.0, {1.0, 0.1}, 3, "ok"},
                                       {"c", 2.0, {0.0, 0.1}, 3, "ok"}});
  EXPECT_EQ(fit.at("dof").get<int>(), 1);
  EXPECT_NEAR(fit.at("chi2").get<double>(), 200.0 / 3.0, 1e-9);
  EXPECT_NEAR(fit.at("reduced_chi2").get<double>(), 200.0 / 3.0, 1e-9);
  EXPECT_NEAR(fit.at("slope").at("value").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(fit.at("slope").at("std_error").get<double>(), std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_NEAR(fit.at("slope").at("quantile_95").get<double>(), 12.706204736174705, 1e-9);  // t(0.975, 1)
}

// A case whose value is not resolved (null, as the case summary writes it) is left out, named with its reason;
// the line through the others is the one without it, not one through a 0.
TEST(TrendLeftOut, NotResolvedAndOneRepeatCasesAreNamedAndNotFitted) {
  const double nan = janssen::fit::not_available;
  const std::vector<TrendPoint> all{{"D6", 6.0, {10.0, 0.5}, 3, "ok"},
                                    {"D8", 8.0, {nan, nan}, 3, "not resolved"},
                                    {"D10", 10.0, {18.0, 0.5}, 3, "ok"},
                                    {"D12", 12.0, {22.0, nan}, 1, "one repeat"},
                                    {"D14", 14.0, {26.0, 0.5}, 3, "ok"}};
  const json fit = weighted_line_json(all);
  EXPECT_EQ(fit.at("n_points"), 3);
  EXPECT_EQ(fit.at("cases"), json({"D6", "D10", "D14"}));
  const json left_out = json::array({{{"case", "D8"}, {"reason", "not resolved"}},
                                     {{"case", "D12"}, {"reason", "one repeat (no error)"}}});
  EXPECT_EQ(fit.at("cases_left_out"), left_out);
  // y = 2 x - 2 through the three resolved cases exactly: a 0 at D8 would pull the slope away.
  EXPECT_NEAR(fit.at("slope").at("value").get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(fit.at("intercept").at("value").get<double>(), -2.0, 1e-12);
  // An error of 0 (repeats that agree exactly) or a summary without its repeat count is no weight either.
  const json odd = weighted_line_json({all[0], {"D8", 8.0, {14.0, 0.0}, 3, "ok"}, {"D9", 9.0, {16.0, 0.5}, 0, "ok"}});
  EXPECT_EQ(odd.at("cases_left_out").at(0).at("reason"), "no scatter over the repeats (error 0)");
  EXPECT_EQ(odd.at("cases_left_out").at(1).at("reason"), "fewer than two repeats");
  // One resolved case: no line, and every other case is named.
  const json none = weighted_line_json({all[0], all[1], all[3]});
  EXPECT_FALSE(none.contains("slope"));
  EXPECT_EQ(none.at("cases_left_out").size(), 2u);
}

}  // namespace

namespace {

// From run files to the paper's verdict: synthetic cases at D = 16, 20, 24 d (mu_w = 0.3, three repeats each)
// through `janssen-fit case` and `study`, then the trend rule of study/scripts/claims.py (rule_trend, the
// claims "sigma_sat and lambda grow with D") on the study's bottom trends. Janssen's law at one k must make
// both claims hold; data that violate it, a lambda that falls with D (40, 32, 24 d: k = D/(4 mu_w lambda) =
// 0.33, 0.52, 0.83), and so a sigma_sat = gamma lambda that falls too, must make both fail. The verdicts come
// from the rule, not from the program: the test feeds the fit janssen-fit wrote to the rule as the pipeline does.
// With `estimates`, the verdict of the claim on lambda's two estimates (rule_trend_estimates with LAMBDA_ESTIMATES:
// the relation's trend and the preferred model's, preferred_<relation>), as claims.py judges lambda's trends.
std::string verdict_of(const std::string& study_json, const std::string& relation, const std::string& dir,
                       bool estimates = false) {
  const std::string script = dir + "/verdict.py", out = dir + "/verdict.txt";
  std::ofstream(script) << "import importlib.util, json, sys\n"
                           "spec = importlib.util.spec_from_file_location('claims', sys.argv[1])\n"
                           "claims = importlib.util.module_from_spec(spec)\n"
                           "spec.loader.exec_module(claims)\n"
                           "study = json.load(open(sys.argv[2]))\n"
                           "def trend(relation):\n"
                           "    fits = [t for t in study['trends'] if t['relation'] == relation and t['source'] == 'bottom']\n"
                           "    return max(fits, key=lambda t: t['fit']['n_points'])['fit'] if fits else None\n"
                           "fit = trend(sys.argv[3])\n"
                           "verdict = (claims.rule_trend_estimates({'janssen': fit, 'preferred': trend('preferred_' + sys.argv[3])},\n"
                           "                                       +1, claims.LAMBDA_ESTIMATES)[0] if sys.argv[5] == '1'\n"
                           "           else claims.rule_trend(fit, +1)[0])\n"
                           "open(sys.argv[4], 'w').write(verdict)\n";
  const std::string command = "/usr/bin/python3 '" + script + "' '" + JANSSEN_CLAIMS_PY + "' '" + study_json + "' '" +
                              relation + "' '" + out + "' " + (estimates ? "1" : "0");
  if (std::system(command.c_str()) != 0) return "python failed: " + command;
  std::ifstream in(out);
  std::string verdict;
  std::getline(in, verdict);
  return verdict;
}

// l_over_d > 0: the modified (hydrostatic-top) law with l = that many d in every case, filled to l + 7 lambda (the
// AICc then prefers the modified model in most repeats, tests/fit/test_analyses.cpp), its lambda the given one.
std::string study_of(const std::string& dir, const std::string& label, const std::vector<double>& lambda_over_d,
                     double l_over_d = 0.0) {
  std::vector<std::string> study{"study", "--out", dir + "/" + label};
  const int diameters[] = {16, 20, 24};
  for (std::size_t c = 0; c < 3; ++c) {
    synthetic::RunFileSpec s;
    s.silo.diameter_m = diameters[c] * s.silo.particle_diameter_m;
    s.silo.janssen_k = s.silo.diameter_m / (4.0 * s.silo.wall_friction * lambda_over_d[c] * s.silo.particle_diameter_m);
    s.hydrostatic_depth_m = l_over_d * s.silo.particle_diameter_m;
    s.max_fill_m = l_over_d > 0.0 ? s.hydrostatic_depth_m + 7.0 * s.silo.lambda() : 5.0 * s.silo.lambda();
    const std::string name = label + "_D" + std::to_string(diameters[c]);
    std::vector<std::string> args{"case", "--name", name, "--out", dir + "/cases"};
    for (unsigned long r = 1; r <= 3; ++r) {
      s.seed = 100 * (c + 1) + r + (label == "janssen" ? 0 : 50) + (l_over_d > 0.0 ? 20 : 0);
      const std::string path = dir + "/" + name + "_" + std::to_string(r) + ".h5";
      synthetic::write_run_file(path, s);
      args.push_back(path);
    }
    const auto r = synthetic::run_program(args);
    EXPECT_EQ(r.exit_code, 0) << r.standard_error;
    study.push_back(dir + "/cases/" + name + ".json");
  }
  const auto r = synthetic::run_program(study);
  EXPECT_EQ(r.exit_code, 0) << r.standard_error;
  return dir + "/" + label + "/study.json";
}

TEST(TrendVerdict, JanssenDataHoldAndDataThatViolateItFail) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 (the pipeline's interpreter)";
  const std::string dir = synthetic::temporary_directory("trend-verdict");
  // Janssen at k = 0.5: lambda = D / (4 mu_w k) = D/0.6, 26.7, 33.3, 40 d.
  const std::string obeys = study_of(dir, "janssen", {16 / 0.6, 20 / 0.6, 24 / 0.6});
  EXPECT_EQ(verdict_of(obeys, "saturation_stress_vs_diameter", dir), "holds");
  EXPECT_EQ(verdict_of(obeys, "lambda_vs_diameter", dir), "holds");
  const std::string violates = study_of(dir, "falling", {40.0, 32.0, 24.0});
  EXPECT_EQ(verdict_of(violates, "saturation_stress_vs_diameter", dir), "does not hold");
  EXPECT_EQ(verdict_of(violates, "lambda_vs_diameter", dir), "does not hold");
}

// The preferred model's lambda judged like Janssen's: cases of the hydrostatic-top law (l = 20 d in each) at D = 16,
// 20, 24 d, whose exponential's decay length lambda = D/(4 mu_w k) grows with D at k = 0.5 (26.7, 33.3, 40 d), and
// cases whose lambda falls with D (40, 32, 24 d). The AICc prefers the modified model in every case; the preferred
// lambda's line (preferred_lambda_vs_diameter, bottom data) is the law's, slope 1/(4 mu_w k) = 1/0.6 and intercept
// 0 within its errors, and its cases' values are the modified model's lambda; its verdict, and the claim's on both
// estimates, hold on the first and do not hold on the second.
TEST(TrendVerdict, ThePreferredModelsLambdaHasItsOwnTrend) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 (the pipeline's interpreter)";
  const std::string dir = synthetic::temporary_directory("trend-preferred-lambda");
  const std::string grows = study_of(dir, "janssen", {16 / 0.6, 20 / 0.6, 24 / 0.6}, 20.0);
  std::ifstream in(grows);
  const json study = json::parse(in);
  for (const json& c : study.at("cases")) {
    const json& bottom = c.at("summary").at("bottom");
    ASSERT_EQ(bottom.at("preferred"), "modified_hydrostatic") << c.at("case");
    EXPECT_EQ(bottom.at("preferred_lambda_m").at("model"), "modified_hydrostatic");
    EXPECT_EQ(bottom.at("preferred_lambda_m").at("value"), bottom.at("modified_hydrostatic").at("lambda_m").at("value"));
    EXPECT_EQ(bottom.at("preferred_lambda_m").at("status"), "ok") << c.at("case");
  }
  bool seen = false;
  for (const json& t : study.at("trends")) {
    if (t.at("relation") != "preferred_lambda_vs_diameter") continue;
    EXPECT_EQ(t.at("source"), "bottom");  // the preferred model's trends are the claims', of the bottom data
    seen = true;
    const json& slope = t.at("fit").at("slope");
    const double q = slope.at("quantile_95").get<double>(), se = slope.at("std_error").get<double>();
    EXPECT_NEAR(slope.at("value").get<double>(), 1.0 / 0.6, std::max(q, 2.0) * se) << t.dump();
    EXPECT_LT(se, 0.1 / 0.6);  // a line that resolves the slope, not one wide enough to hold anything
    const json& c0 = t.at("fit").at("intercept");
    EXPECT_NEAR(c0.at("value").get<double>(), 0.0,
                std::max(c0.at("quantile_95").get<double>(), 2.0) * c0.at("std_error").get<double>()) << t.dump();
    EXPECT_EQ(t.at("fit").at("n_points"), 3);
  }
  EXPECT_TRUE(seen);
  EXPECT_EQ(verdict_of(grows, "preferred_lambda_vs_diameter", dir), "holds");
  EXPECT_EQ(verdict_of(grows, "lambda_vs_diameter", dir, true), "holds");
  const std::string falls = study_of(dir, "falling", {40.0, 32.0, 24.0}, 20.0);
  EXPECT_EQ(verdict_of(falls, "preferred_lambda_vs_diameter", dir), "does not hold");
  EXPECT_EQ(verdict_of(falls, "lambda_vs_diameter", dir, true), "does not hold");
}

}  // namespace

namespace {

// A case whose sigma_sat is not resolved (a fill that stays hydrostatic: k = 1e-4 puts lambda = D/(4 mu_w k) at
// 1300 fill heights, beyond the 1e3 z_max where a fitted lambda is usable, docs/fit.md) has words, not numbers,
// in every macro of that quantity: \BottomJanssenSatStressRepMeanCase... printed the mean of the repeats'
// solver-bound sigma_sat (gamma lambda at lambda ~ 1e4 z_max) where the summary says "not resolved".
TEST(TrendLeftOut, AnUnresolvedSaturationStressIsWordsInItsMacros) {
  const std::string dir = synthetic::temporary_directory("unresolved-macros");
  synthetic::RunFileSpec s;
  s.silo.janssen_k = 1e-4;
  std::vector<std::string> args{"case", "--name", "Hydro", "--out", dir + "/cases"};
  for (unsigned long r = 1; r <= 2; ++r) {
    s.seed = r;
    args.push_back(dir + "/hydro" + std::to_string(r) + ".h5");
    synthetic::write_run_file(args.back(), s);
  }
  auto r = synthetic::run_program(args);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.standard_error;  // 3: a bound-hugging fit may not converge
  std::ifstream case_in(dir + "/cases/Hydro.json");
  const json c = json::parse(case_in);
  ASSERT_EQ(c.at("summary").at("bottom").at("janssen").at("saturation_stress_Pa").at("status"), "not resolved");
  // A Janssen case at D = 16 d beside it (k = 0.5): the mu_w = 0.3 diameter series has one case with an error
  // in sigma_sat, no line, and says why in trends_not_fitted.
  synthetic::RunFileSpec j;
  j.silo.diameter_m = 16 * j.silo.particle_diameter_m;
  std::vector<std::string> janssen_args{"case", "--name", "Janssen", "--out", dir + "/cases"};
  for (unsigned long k = 1; k <= 2; ++k) {
    j.seed = 10 + k;
    janssen_args.push_back(dir + "/janssen" + std::to_string(k) + ".h5");
    synthetic::write_run_file(janssen_args.back(), j);
  }
  ASSERT_EQ(synthetic::run_program(janssen_args).exit_code, 0);
  r = synthetic::run_program({"study", "--out", dir + "/study", dir + "/cases/Hydro.json", dir + "/cases/Janssen.json"});
  ASSERT_EQ(r.exit_code, 0) << r.standard_error;
  std::ifstream study_in(dir + "/study/study.json");
  const json study = json::parse(study_in);
  for (const json& t : study.at("trends"))
    EXPECT_FALSE(t.at("source") == "bottom" && t.at("relation") == "saturation_stress_vs_diameter") << t.dump();
  bool named = false;
  for (const json& t : study.at("trends_not_fitted"))
    if (t.at("source") == "bottom" && t.at("relation") == "saturation_stress_vs_diameter" && t.at("group") == "0.3") {
      named = true;
      EXPECT_EQ(t.at("fit").at("cases"), json::array({"Janssen"}));
      EXPECT_EQ(t.at("fit").at("cases_left_out"), json::array({{{"case", "Hydro"}, {"reason", "not resolved"}}}));
      EXPECT_FALSE(t.at("fit").contains("slope"));
    }
  EXPECT_TRUE(named) << study.at("trends_not_fitted").dump();
  std::ifstream macros_in(dir + "/study/macros.tex");
  std::stringstream macros;
  macros << macros_in.rdbuf();
  const std::string text = macros.str();
  for (const char* name : {"BottomJanssenSatStressCaseHydro", "BottomJanssenSatStressPMCaseHydro",
                           "BottomJanssenSatStressRepMeanCaseHydro", "BottomJanssenSatStressRepSdCaseHydro"}) {
    const std::string key = std::string("\\newcommand{\\") + name + "}{";
    const std::size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << name;
    const std::string value = text.substr(at + key.size(), text.find('}', at + key.size()) - at - key.size());
    EXPECT_EQ(value.find_first_of("0123456789"), std::string::npos) << name << " = " << value;
  }
}

}  // namespace

namespace {

// The cases of a study share the particle diameter d, the unit of its lengths: a case of another d is refused,
// naming both files and both values (the trends reported every group in the first case's d).
TEST(TrendLeftOut, CasesOfAnotherParticleDiameterAreRefused) {
  const std::string dir = synthetic::temporary_directory("mixed-d");
  std::vector<std::string> files;
  for (const double d : {2e-3, 3e-3}) {
    synthetic::RunFileSpec s;
    s.silo.particle_diameter_m = d;
    const std::string name = d < 2.5e-3 ? "Dtwo" : "Dthree";
    std::vector<std::string> args{"case", "--name", name, "--out", dir + "/cases"};
    for (unsigned long r = 1; r <= 2; ++r) {
      s.seed = r;
      args.push_back(dir + "/" + name + std::to_string(r) + ".h5");
      synthetic::write_run_file(args.back(), s);
    }
    const auto r = synthetic::run_program(args);
    ASSERT_EQ(r.exit_code, 0) << r.standard_error;
    files.push_back(dir + "/cases/" + name + ".json");
  }
  const auto r = synthetic::run_program({"study", "--out", dir + "/study", files[0], files[1]});
  EXPECT_EQ(r.exit_code, 1) << r.standard_error;
  EXPECT_NE(r.standard_error.find(files[1] + ": '/geometry/particle_diameter_m' is 0.003 m, but 0.002 m in " + files[0]),
            std::string::npos)
      << r.standard_error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/study/study.json"));
}

}  // namespace

namespace {

// A case file given twice, under any spelling, is refused as such (it was refused for a clash of its macro
// letters with itself, a message that sent one looking for two cases of one name).
TEST(TrendLeftOut, ACaseFileGivenTwiceIsNamedAsSuch) {
  const std::string dir = synthetic::temporary_directory("case-twice");
  synthetic::RunFileSpec s;
  std::vector<std::string> args{"case", "--name", "Once", "--out", dir};
  for (unsigned long r = 1; r <= 2; ++r) {
    s.seed = r;
    args.push_back(dir + "/once" + std::to_string(r) + ".h5");
    synthetic::write_run_file(args.back(), s);
  }
  ASSERT_EQ(synthetic::run_program(args).exit_code, 0);
  const std::string file = dir + "/Once.json";
  for (const std::string& again : {file, dir + "/./Once.json"}) {
    const auto r = synthetic::run_program({"study", "--out", dir + "/study", file, again});
    EXPECT_EQ(r.exit_code, 1) << r.standard_error;
    EXPECT_NE(r.standard_error.find(again + ": given twice (case files 1 and 2 are " + file + ")"), std::string::npos)
        << r.standard_error;
    EXPECT_FALSE(std::filesystem::exists(dir + "/study/study.json"));
  }
}

}  // namespace
