// Known answers and coverages the mutation testing of session 21 (H3) found missing: each test here failed on
// an edit of src/fit that the other tests let through (a residual variance SSR/n, AICc without its correction,
// a repeat interval with t(0.95) or with n degrees of freedom, errors of sigma_sat and k that no test checked).
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "fit.hpp"
#include "repeats.hpp"
#include "synthetic.hpp"

namespace {

using namespace janssen::fit;
using synthetic::Silo;
using synthetic::settings_for;
// The information criteria and the residual variance from residuals with a known sum of squares, against the
// formulas of Burnham & Anderson (2002) §2.2 and §2.4 for least squares with Gaussian errors, written out here:
// K = p + 1 (the variance is a parameter), AIC = n ln(SSR/n) + 2K, AICc = AIC + 2K(K+1)/(n-K-1),
// BIC = n ln(SSR/n) + K ln n, and the unbiased variance SSR/(n - p). Exact arithmetic on small integers, so the
// tolerance is rounding only.
TEST(FitStatistics, KnownResidualsGiveTheTextbookCriteria) {
  const std::vector<double> residuals{1.0, -2.0, 2.0, -1.0, 0.0, 1.0};  // SSR = 11, n = 6
  const double n = 6.0, ssr = 11.0, p = 2.0, k = p + 1.0;
  const FitStatistics s = statistics_of_residuals(residuals, 2);
  EXPECT_EQ(s.n_points, 6u);
  EXPECT_DOUBLE_EQ(s.sum_squared_residuals, ssr);
  EXPECT_DOUBLE_EQ(s.residual_variance, ssr / (n - p));
  EXPECT_DOUBLE_EQ(s.rms_residual, std::sqrt(ssr / n));
  const double aic = n * std::log(ssr / n) + 2.0 * k;
  EXPECT_NEAR(s.aic, aic, 1e-12);
  EXPECT_NEAR(s.aicc, aic + 2.0 * k * (k + 1.0) / (n - k - 1.0), 1e-12);
  EXPECT_NEAR(s.bic, n * std::log(ssr / n) + k * std::log(n), 1e-12);
}

// AICc's small-sample term on its own, worked out by hand (no formula shared with the code): with K = p + 1,
// 2K(K+1)/(n-K-1) is 2*2*3/3 = 4 for n = 6, p = 1; 2*3*4/1 = 24 for n = 5, p = 2; 2*4*5/4 = 10 for n = 9, p = 3.
// At n = K + 1 it divides by 0: AICc is not available (NaN), though AIC is. The correction taken over n - K (3,
// 12 and 8 here) survived every test but the one above.
TEST(FitStatistics, AICcAddsTheSmallSampleTermWorkedOutByHand) {
  struct Case {
    std::size_t n, p;
    double term;
  };
  for (const Case c : {Case{6, 1, 4.0}, Case{5, 2, 24.0}, Case{9, 3, 10.0}}) {
    std::vector<double> residuals(c.n, 0.5);
    residuals[0] = -1.5;  // SSR > 0, else no criterion at all
    const FitStatistics s = statistics_of_residuals(residuals, c.p);
    EXPECT_NEAR(s.aicc - s.aic, c.term, 1e-12) << "n = " << c.n << ", p = " << c.p;
  }
  const FitStatistics at_the_edge = statistics_of_residuals({1.0, -1.0, 0.5, 2.0}, 2);  // n = 4 = K + 1
  EXPECT_TRUE(std::isfinite(at_the_edge.aic));
  EXPECT_TRUE(std::isnan(at_the_edge.aicc));
}

// The fitted residual variance is unbiased: over many noisy Janssen curves of 4 points with noise sd sigma, the
// mean of SSR/(n - p) is sigma^2 (SSR/n would be low by p/n = 1/4 with p = 1, fixed density). Its spread: for a
// linear(ised) model (n - p) s^2 / sigma^2 is chi^2 with n - p = 3 dof, so s^2/sigma^2 has sd sqrt(2/3) = 0.82
// per curve and 0.82/sqrt(800) = 0.029 for the mean of 800: the band 1 +- 0.09 is 3 sd, and SSR/n (mean 0.75)
// lies 5.5 sd below its edge.
TEST(FitStatistics, ResidualVarianceIsUnbiasedOverManyCurves) {
  const Silo silo;
  const double noise_Pa = 0.01 * silo.gamma() * silo.lambda();
  constexpr int curves = 800;
  double sum = 0.0;
  for (int seed = 1; seed <= curves; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(4, 4.0 * silo.lambda()),
                                     [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); },
                                     noise_Pa, rng);
    const StressFit f = fit_stress_model(c, StressModel::Janssen, settings_for(silo));
    ASSERT_TRUE(f.solver.converged) << f.solver.message;
    sum += f.statistics.residual_variance / (noise_Pa * noise_Pa);
  }
  EXPECT_NEAR(sum / curves, 1.0, 0.09);
}

// Four repeats 1, 2, 3, 4: mean 2.5, sd sqrt(5/3) = 1.29099 (n - 1), standard error sd/2 = 0.645497, and the
// 95 % half-width t(0.975, 3) sd/2 with t(0.975, 3) = 3.182446 (Student's t tables, e.g. Abramowitz & Stegun
// 26.7): 2.054260. Only rounding is tolerated.
TEST(RepeatSummary, FourRepeatsGiveStudentsIntervalWithThreeDegreesOfFreedom) {
  const RepeatSummary s = summarise_repeats({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.std_error, std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  EXPECT_NEAR(s.t_quantile, 3.182446, 1e-6);
  EXPECT_NEAR(s.half_width_95, 3.182446 * std::sqrt(5.0 / 3.0) / 2.0, 1e-5);
  // Two repeats: t(0.975, 1) = 12.706205.
  EXPECT_NEAR(summarise_repeats({1.0, 2.0}).t_quantile, 12.706205, 1e-5);
}

// "Significantly above/below a threshold" is the whole 95 % interval on that side (the rule for lambda and for
// k(s)'s decay length against 0, case_analysis.cpp), not the mean alone: found by the mutation audit
// (tests/mutation/fit.yaml, F12), whose mean-only mutant no test saw. Repeats {1, 3}: mean 2, s.e. 1, half-width
// 12.706, so the interval (-10.7, 14.7) reaches across 0 and across 4; {1.9, 2.0, 2.1}: half-width 4.303 x 0.0577
// = 0.248, the interval (1.75, 2.25) above 1 and below 3. One repeat has no interval: neither.
TEST(RepeatSummary, SignificantlyAboveOrBelowNeedsTheWholeIntervalOnThatSide) {
  const RepeatSummary wide = summarise_repeats({1.0, 3.0});
  EXPECT_FALSE(significantly_above(wide, 0.0));
  EXPECT_FALSE(significantly_below(wide, 4.0));
  const RepeatSummary narrow = summarise_repeats({1.9, 2.0, 2.1});
  EXPECT_TRUE(significantly_above(narrow, 1.0));
  EXPECT_TRUE(significantly_below(narrow, 3.0));
  EXPECT_FALSE(significantly_above(narrow, 1.8));
  EXPECT_FALSE(significantly_below(narrow, 2.2));
  EXPECT_FALSE(significantly_above(summarise_repeats({5.0}), 0.0));
  EXPECT_FALSE(significantly_below(summarise_repeats({5.0}), 10.0));
}

// The interval mean +- t(0.975, n - 1) sd/sqrt(n) of n normal values covers their true mean with probability 0.95
// exactly, for every n (Student 1908). 4000 samples for each n = 2, 3, 4: covered ~ Binomial(4000, 0.95), sd
// 0.34 %; the band 93.8 %..96.2 % is 3.5 sd each side. A t with n degrees of freedom instead of n - 1 covers
// 85.5 %, 91.4 %, 93.1 % at n = 2, 3, 4, and the 0.95 quantile 90 % at every n: both fall outside the band.
TEST(RepeatSummary, TheIntervalCoversTheMeanOfNormalRepeats95PercentOfTheTime) {
  constexpr int samples = 4000;
  for (std::size_t n : {2u, 3u, 4u}) {
    synthetic::Rng rng(7 + n);
    int covered = 0;
    for (int i = 0; i < samples; ++i) {
      std::vector<double> v;
      for (std::size_t r = 0; r < n; ++r) v.push_back(10.0 + rng.gaussian(1.0));
      const RepeatSummary s = summarise_repeats(v);
      covered += std::fabs(s.mean - 10.0) <= s.half_width_95 ? 1 : 0;
    }
    const double fraction = static_cast<double>(covered) / samples;
    EXPECT_GE(fraction, 0.938) << n << " repeats";
    EXPECT_LE(fraction, 0.962) << n << " repeats";
  }
}

// Coverage of the derived quantities' standard errors, sigma_sat and k = D / (4 mu_w lambda), which
// tests/fit/test_coverage.cpp does not count: 200 noisy curves of 40 points to 4 lambda, noise 1 % of sigma_sat
// (as there), the truth within +- 2 standard errors in 180..198 of them (test_coverage.cpp's binomial band:
// a correct first-order error covers ~95 %, 1.5 times too small or too large an error falls outside).
struct DerivedCoverage {
  int sat = 0, k = 0;
};

DerivedCoverage derived_coverage(StressModel model, DensityMode density, double true_sat,
                                 const std::function<double(double)>& truth) {
  const Silo silo;
  const double noise_Pa = 0.01 * silo.gamma() * silo.lambda();
  DerivedCoverage count;
  const auto covers = [](const Estimate& e, double t) { return std::fabs(e.value - t) <= 2.0 * e.std_error; };
  for (int seed = 1; seed <= 200; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(40, 4.0 * silo.lambda()), truth, noise_Pa, rng);
    const StressFit f = fit_stress_model(c, model, settings_for(silo, density));
    count.sat += covers(f.saturation_stress_Pa, true_sat) ? 1 : 0;
    count.k += covers(f.janssen_k, silo.janssen_k) ? 1 : 0;
  }
  return count;
}

void expect_covers(int covered, const char* what) {
  EXPECT_GE(covered, 180) << what << " covered " << covered << "/200";
  EXPECT_LE(covered, 198) << what << " covered " << covered << "/200";
}

TEST(DerivedCoverage, JanssenFreeDensity) {
  const Silo silo;
  const auto n = derived_coverage(StressModel::Janssen, DensityMode::Free, silo.gamma() * silo.lambda(),
                                  [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); });
  expect_covers(n.sat, "sigma_sat");
  expect_covers(n.k, "k");
}

// sigma_sat = gamma lambda (docs/physics.md §5.2 first form), lambda = l + e in the solver; with the measured
// (fixed) rho_b g, as the case fits use it. With --density free this variant's lambda and k cover only about
// 173/200 here (sigma_sat 185): the linearised covariance misses the step of the estimates when l crosses a data
// depth, a limit of first-order errors and not a defect (docs/fit.md, Standard errors; test_coverage.cpp,
// Coverage.ModifiedHydrostaticFreeDensity*).
TEST(DerivedCoverage, ModifiedHydrostatic) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = derived_coverage(StressModel::ModifiedHydrostatic, DensityMode::Fixed, silo.gamma() * silo.lambda(),
                                  [&](double z) { return synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda()); });
  expect_covers(n.sat, "sigma_sat");
  expect_covers(n.k, "k");
}

// sigma_sat = gamma (l + lambda) (docs/physics.md §5.2, continuous slope).
TEST(DerivedCoverage, ModifiedSlope) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = derived_coverage(StressModel::ModifiedSlope, DensityMode::Free, silo.gamma() * (l + silo.lambda()),
                                  [&](double z) { return synthetic::modified_slope(z, silo.gamma(), l, silo.lambda()); });
  expect_covers(n.sat, "sigma_sat");
  expect_covers(n.k, "k");
}

// l is resolved only when it lies deeper than the first data point and l = 0 lies outside its 95 % profile interval
// (the lower end closes above 0; docs/fit.md "Resolved l"; the rule of the paper's hydrostatic claim). The earlier,
// linearised rule (l > 2 s.e.) is kept as hydrostatic_depth_beyond_two_se. Noisy, sparse curves with l between the
// first two depths (12 points to 4 lambda, l = 0.75 D, noise 10 % of sigma_sat) give fits whose l is more than
// 2 s.e. from 0 while their profile interval reaches 0 (branch switching and few degrees of freedom, as on the
// DEM curves): none of those may be called resolved, and the test needs some of them (else it checks nothing).
// Under the old rule (mutant: resolved = beyond_two_se) each of them is resolved and this test fails.
TEST(HydrostaticDepth, BeyondTwoStandardErrorsButZeroInsideTheProfileIntervalIsNotResolved) {
  const Silo silo;
  const double lambda = silo.lambda(), l = 0.75 * silo.diameter_m;
  int beyond_two_se_but_open = 0, resolved = 0;
  for (int seed = 1; seed <= 60; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(500 + seed));
    const Curve c = synthetic::curve(synthetic::depths(12, 4.0 * lambda),
                                     [&](double x) { return synthetic::modified_hydrostatic(x, silo.gamma(), l, lambda); },
                                     0.10 * silo.gamma() * lambda, rng);
    for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope}) {
      const StressFit f = fit_stress_model(c, m, settings_for(silo));
      const Estimate& ld = f.hydrostatic_depth_m;
      const ProfileInterval& p = f.hydrostatic_depth_profile;
      ASSERT_TRUE(p.computed) << model_key(m) << " seed " << seed;
      const bool zero_inside = p.lower_status != "closed" || !(p.lower > 0.0);
      EXPECT_EQ(f.hydrostatic_depth_beyond_two_se, ld.value > f.first_depth_m && ld.value > 2.0 * ld.std_error);
      if (f.hydrostatic_depth_beyond_two_se && zero_inside) {
        ++beyond_two_se_but_open;
        EXPECT_FALSE(f.hydrostatic_depth_resolved) << model_key(m) << " seed " << seed << ": l = " << ld.value << " +- "
                                                   << ld.std_error << ", profile lower end " << p.lower_status;
      }
      if (ld.value <= f.first_depth_m || zero_inside) {
        EXPECT_FALSE(f.hydrostatic_depth_resolved) << model_key(m) << " seed " << seed;
      } else {
        EXPECT_TRUE(f.hydrostatic_depth_resolved) << model_key(m) << " seed " << seed;
        ++resolved;
      }
    }
  }
  ::testing::Test::RecordProperty("beyond 2 s.e. but zero inside the profile interval", beyond_two_se_but_open);
  ::testing::Test::RecordProperty("resolved", resolved);
  EXPECT_GT(beyond_two_se_but_open, 0);
}

// The rule itself, on intervals built by hand: l deeper than the first depth and a lower end closed above 0.
TEST(HydrostaticDepth, ResolvedRuleReadsTheProfileIntervalsLowerEnd) {
  ProfileInterval p;
  p.computed = true;
  p.lower_status = "closed";
  p.lower = 0.01;
  p.upper_status = "closed";
  p.upper = 0.05;
  EXPECT_TRUE(hydrostatic_depth_resolved(0.03, 0.02, p));
  EXPECT_FALSE(hydrostatic_depth_resolved(0.015, 0.02, p));  // above the first depth: no point on the hydrostatic line
  EXPECT_FALSE(hydrostatic_depth_resolved(not_available, 0.02, p));
  ProfileInterval at_zero = p;
  at_zero.lower = 0.0;  // l = 0 on the interval's edge: not excluded
  EXPECT_FALSE(hydrostatic_depth_resolved(0.03, 0.02, at_zero));
  ProfileInterval open = p;
  open.lower_status = "reaches the bound";
  open.lower = not_available;
  EXPECT_FALSE(hydrostatic_depth_resolved(0.03, 0.02, open));
  ProfileInterval bracket_failed = p;
  bracket_failed.lower_status = "not resolved";
  bracket_failed.lower = not_available;
  EXPECT_FALSE(hydrostatic_depth_resolved(0.03, 0.02, bracket_failed));
  ProfileInterval not_computed;
  not_computed.status = "fit not converged";
  EXPECT_FALSE(hydrostatic_depth_resolved(0.03, 0.02, not_computed));
  ProfileInterval upper_open = p;  // an open upper end (l beyond the data) does not matter
  upper_open.upper_status = "reaches the bound";
  upper_open.upper = not_available;
  EXPECT_TRUE(hydrostatic_depth_resolved(0.03, 0.02, upper_open));
}

// A clear hydrostatic top (40 points to 4 lambda, l = 0.75 D: 7 points on the hydrostatic line, noise 0.3 % of
// sigma_sat, where se(l) is a thirtieth of the point spacing) is resolved by both models with either density.
TEST(HydrostaticDepth, AClearHydrostaticTopIsResolved) {
  const Silo silo;
  const double lambda = silo.lambda(), l = 0.75 * silo.diameter_m;
  for (int seed = 1; seed <= 5; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(900 + seed));
    for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope}) {
      const Curve c = synthetic::curve(synthetic::depths(40, 4.0 * lambda),
                                       [&](double x) {
                                         return m == StressModel::ModifiedSlope ? synthetic::modified_slope(x, silo.gamma(), l, lambda)
                                                                                : synthetic::modified_hydrostatic(x, silo.gamma(), l, lambda);
                                       },
                                       0.003 * silo.gamma() * lambda, rng);
      for (DensityMode d : {DensityMode::Fixed, DensityMode::Free}) {
        const StressFit f = fit_stress_model(c, m, settings_for(silo, d));
        const ProfileInterval& p = f.hydrostatic_depth_profile;
        EXPECT_TRUE(f.hydrostatic_depth_resolved) << model_key(m) << " " << density_key(d) << " seed " << seed
                                                  << ": lower end " << p.lower_status << " " << p.lower;
        EXPECT_GT(p.lower, 0.5 * l) << model_key(m) << " " << density_key(d) << " seed " << seed;
      }
    }
  }
}

// A lambda on its solver bound is the bound, not an estimate, so it is not usable (and the case reports lambda
// and k not resolved): a curve flat from its first point at half of gamma x the smallest lambda the solver allows
// (lambda_lower_bound_over_depth x the deepest point) puts the fixed-density Janssen fit's lambda on that bound,
// where its solver converges and its covariance is computed as anywhere else.
TEST(LambdaUsable, ALambdaOnItsLowerBoundIsNotUsable) {
  const Silo silo;
  synthetic::Rng rng(3);
  const double z_max = 4.0 * silo.lambda();
  const double plateau = 0.5 * silo.gamma() * lambda_lower_bound_over_depth * z_max;
  const Curve c = synthetic::curve(synthetic::depths(20, z_max), [&](double) { return plateau; }, 0.001 * plateau, rng);
  const StressFit f = fit_stress_model(c, StressModel::Janssen, settings_for(silo));
  ASSERT_TRUE(f.solver.converged && f.solver.covariance_ok) << f.solver.message;
  EXPECT_LE(f.lambda_m.value, (1 + 1e-6) * lambda_lower_bound_over_depth * z_max);
  EXPECT_FALSE(f.lambda_usable);
}


// ---- found by the mutation audit of session 28 (H2): each test below failed on a mutant the others let through ----

// The selection rule (docs/fit.md "Command line", --selection-threshold): a modified model is justified when its
// criterion is lower than Janssen's by more than X, so a delta of exactly X is not more than X. Criteria of small integers (exact in binary), so the edge is met exactly; each
// criterion is read from its own field. A rule with >= justified the modified model at delta = X.
TEST(ModelSelection, ADeltaEqualToTheThresholdIsNotMoreThanIt) {
  StressFit janssen_fit, modified;
  janssen_fit.statistics.aic = 20.0;
  janssen_fit.statistics.aicc = 10.0;
  janssen_fit.statistics.bic = 30.0;
  modified.statistics.aic = 21.0;   // AIC: delta -1, Janssen better
  modified.statistics.aicc = 8.0;   // AICc: delta 2, exactly the threshold
  modified.statistics.bic = 25.0;   // BIC: delta 5
  const Selection at_edge = compare_to_janssen(janssen_fit, modified, Criterion::AICc, 2.0);
  EXPECT_EQ(at_edge.delta, 2.0);
  EXPECT_FALSE(at_edge.modified_justified);
  modified.statistics.aicc = 7.75;  // delta 2.25
  EXPECT_TRUE(compare_to_janssen(janssen_fit, modified, Criterion::AICc, 2.0).modified_justified);
  const Selection aic = compare_to_janssen(janssen_fit, modified, Criterion::AIC, 2.0);
  EXPECT_EQ(aic.delta, -1.0);
  EXPECT_FALSE(aic.modified_justified);
  const Selection bic = compare_to_janssen(janssen_fit, modified, Criterion::BIC, 2.0);
  EXPECT_EQ(bic.delta, 5.0);
  EXPECT_TRUE(bic.modified_justified);
  EXPECT_FALSE(compare_to_janssen(janssen_fit, modified, Criterion::BIC, 5.0).modified_justified);
  modified.statistics.aicc = not_available;  // no criterion (n = K + 1): never justified
  EXPECT_FALSE(compare_to_janssen(janssen_fit, modified, Criterion::AICc, 2.0).modified_justified);
}

// k(s)'s decay is resolved only more than 2 standard errors from 0 (fit.hpp StressRatioFit::decay_resolved): a small
// drop k_0 - k_inf = 0.08 under noise 0.02 on 20 points leaves ell poorly determined, and the 100 seeded fits land on
// both sides of 2 s.e. (of the fits off their bounds, 51 between 1 and 2 s.e. and 17 beyond 2, in these seeds); each
// must be resolved exactly when ell > 2 se(ell), and at least 10 must lie on either side for the rule's factor to be
// tested (the rule with 1 s.e. survived every other test; the other tests' decays are many s.e. from 0 or at a bound).
TEST(StressRatioResolved, ADecayIsResolvedOnlyBeyondTwoStandardErrors) {
  const double k_inf = 0.5, k_0 = 0.58, ell = 0.03, noise = 0.02, depth = 0.25;
  int between = 0, beyond = 0;
  for (int seed = 1; seed <= 100; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(20, depth),
                                     [&](double s) { return synthetic::stress_ratio(s, k_inf, k_0, ell); }, noise, rng);
    const StressRatioFit f = fit_stress_ratio_profile(c, depth / 40.0);
    const double e = f.decay_length_m.value, se = f.decay_length_m.std_error;
    if (!f.solver.covariance_ok || f.decay_at_lower_bound || !(e < depth)) continue;
    EXPECT_EQ(f.decay_resolved, e > 2.0 * se) << "seed " << seed << ": ell " << e << " +- " << se;
    between += e > se && e <= 2.0 * se ? 1 : 0;
    beyond += e > 2.0 * se ? 1 : 0;
  }
  EXPECT_GE(between, 10);
  EXPECT_GE(beyond, 10);
}

}  // namespace
