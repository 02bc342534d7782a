// The trend fits of `janssen-fit study` (src/fit/study.cpp weighted_line_json, docs/fit.md "Trends") on synthetic
// cases: the coverage of the 95 % intervals the claims read (coefficient +- quantile_95 x std_error), and that a
// case without an error (not resolved, one repeat) is left out and named, never fitted as a 0.
#include <cmath>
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
  // One resolved case: no line, and every other case is named.
  const json none = weighted_line_json({all[0], all[1], all[3]});
  EXPECT_FALSE(none.contains("slope"));
  EXPECT_EQ(none.at("cases_left_out").size(), 2u);
}

}  // namespace
