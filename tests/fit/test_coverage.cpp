// Coverage of the reported uncertainties: over 200 noisy synthetic curves (seeded gsl_rng_mt19937), the true
// value must lie within estimate +- 2 standard errors about 95% of the time, for every fitted parameter.
//
// Tolerance: a correct interval covers with p = 0.954 (normal), or slightly less, ~0.948, with the variance
// estimated from n = 40 points (Student t, 37 dof). The number covered of 200 is then Binomial(200, p):
// mean 190.9, sd 3.0. Accepting 180..198 (90%..99%) leaves about 3.6 sd below and 2.4 sd above, so a
// correct implementation fails with probability < 1% (and the seeds are fixed, so the test is
// deterministic). Standard errors that were too small by a factor 1.5 (2 sigma -> 1.33 sigma, 82%) or too
// large by 1.5 (2 sigma -> 3 sigma, 99.7%) would fall outside the band.
#include <cmath>
#include <functional>
#include <iostream>

#include <gtest/gtest.h>

#include "fit.hpp"
#include "repeats.hpp"
#include "synthetic.hpp"

namespace {

using namespace janssen::fit;
using synthetic::Silo;
using synthetic::settings_for;

constexpr int trials = 200;
constexpr int min_covered = 180;
constexpr int max_covered = 198;
constexpr std::size_t points_per_curve = 40;

bool covers(const Estimate& e, double truth) { return std::fabs(e.value - truth) <= 2.0 * e.std_error; }

struct CoverageCount {
  int lambda = 0, depth = 0, gamma = 0, sat = 0, k = 0, converged = 0;
  // Fits whose l lies in the same interval between data depths as the true l (no point on the other branch),
  // and how many of those cover lambda and rho_b g.
  int l_in_true_interval = 0, lambda_in_true_interval = 0, gamma_in_true_interval = 0;
};

// noise_fraction: the noise sd as a fraction of sigma_sat = gamma lambda (1 %, like a settled DEM curve, unless
// said otherwise); true_sat: the model's sigma_sat (gamma lambda, or gamma (l + lambda) for the slope variant).
CoverageCount count_coverage(StressModel model, DensityMode density, double l,
                             const std::function<double(double)>& truth, double noise_fraction = 0.01,
                             double true_sat = HUGE_VAL) {
  const Silo silo;
  const double noise_Pa = noise_fraction * silo.gamma() * silo.lambda();
  const double max_depth = 4.0 * silo.lambda();
  const double spacing = max_depth / static_cast<double>(points_per_curve);  // synthetic::depths: i * spacing
  const double true_interval = std::floor(l / spacing);
  CoverageCount count;
  for (int seed = 1; seed <= trials; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(points_per_curve, max_depth), truth, noise_Pa, rng);
    const StressFit f = fit_stress_model(c, model, settings_for(silo, density));
    count.converged += f.solver.converged ? 1 : 0;
    const bool lambda_covered = covers(f.lambda_m, silo.lambda());
    const bool gamma_covered = covers(f.weight_density_Pa_m, silo.gamma());
    count.lambda += lambda_covered ? 1 : 0;
    count.k += covers(f.janssen_k, silo.janssen_k) ? 1 : 0;
    if (std::isfinite(true_sat)) count.sat += covers(f.saturation_stress_Pa, true_sat) ? 1 : 0;
    if (has_hydrostatic_depth(model)) {
      count.depth += covers(f.hydrostatic_depth_m, l) ? 1 : 0;
      if (std::floor(f.hydrostatic_depth_m.value / spacing) == true_interval) {
        ++count.l_in_true_interval;
        count.lambda_in_true_interval += lambda_covered ? 1 : 0;
        count.gamma_in_true_interval += gamma_covered ? 1 : 0;
      }
    }
    if (density == DensityMode::Free) count.gamma += gamma_covered ? 1 : 0;
  }
  return count;
}

void expect_in_band(int covered, const char* what) {
  ::testing::Test::RecordProperty(what, covered);
  EXPECT_GE(covered, min_covered) << what << " covered " << covered << "/" << trials;
  EXPECT_LE(covered, max_covered) << what << " covered " << covered << "/" << trials;
}

TEST(Coverage, JanssenFixedDensity) {
  const Silo silo;
  const auto n = count_coverage(StressModel::Janssen, DensityMode::Fixed, 0.0,
                                [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.lambda, "lambda");
}

TEST(Coverage, JanssenFreeDensity) {
  const Silo silo;
  const auto n = count_coverage(StressModel::Janssen, DensityMode::Free, 0.0,
                                [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.lambda, "lambda");
  expect_in_band(n.gamma, "rho_b g");
}

TEST(Coverage, ModifiedHydrostatic) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = count_coverage(StressModel::ModifiedHydrostatic, DensityMode::Fixed, l,
                                [&](double z) { return synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.lambda, "lambda");
  expect_in_band(n.depth, "l");
}

// With --density free the hydrostatic variant's first-order errors hold only while the fitted l stays between the
// same two data depths as the true l. The model's slope in z jumps at z = l (from gamma to gamma (1 - l/lambda)),
// so when l crosses a data depth that point changes branch and gamma, l, lambda move together by a discrete step
// that the linearised covariance (the Jacobian within one interval) does not see. With fixed density se(l) is a
// tenth of the point spacing and l seldom crosses; with gamma free se(l) is a quarter of it (l = 0.75 D sits
// midway between two depths, 2 s.e. from each), and at 1 % noise 26 of 200 fits cross. docs/fit.md (--density free).
//
// Where the linearisation holds (noise 0.1 % of sigma_sat: se(l) is a fortieth of the spacing) every reported error
// covers in the band: the covariance, its scaling and the propagation to lambda = l + e, sigma_sat = gamma lambda
// and k are right to first order (a dropped term or a wrong gradient moves a count out of the band).
TEST(Coverage, ModifiedHydrostaticFreeDensityWhereTheLinearisationHolds) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = count_coverage(StressModel::ModifiedHydrostatic, DensityMode::Free, l,
                                [&](double z) { return synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda()); },
                                0.001, silo.gamma() * silo.lambda());
  EXPECT_EQ(n.converged, trials);
  EXPECT_EQ(n.l_in_true_interval, trials);
  expect_in_band(n.lambda, "lambda");
  expect_in_band(n.depth, "l");
  expect_in_band(n.gamma, "rho_b g");
  expect_in_band(n.sat, "sigma_sat");
  expect_in_band(n.k, "k");
}

// At 1 % noise the limit shows: lambda and rho_b g cover fewer than the band's 180 of 200 (docs/fit.md gives the
// measured counts). What holds: the fits whose l stays in the true interval cover at the nominal rate. Of
// m ~ 175 such fits a correct interval covers Binomial(m, 0.95): sd 2.9, and 0.89 m lies 3.5 sd below the mean.
// Counting the crossings: a fit in another interval has |l - l_true| >= half the spacing = 2.06 se(l) (Fisher
// se at the truth, 1.62e-3 m, from the Jacobian), which a normal estimate of that se reaches in 4 % of fits
// (8 of 200, binomial sd 2.7); more than 20 crossings (4.4 sd above 8) is the branch switching the covariance
// misses.
TEST(Coverage, ModifiedHydrostaticFreeDensityMissesOnlyWhereLCrossesADataDepth) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = count_coverage(StressModel::ModifiedHydrostatic, DensityMode::Free, l,
                                [&](double z) { return synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  ::testing::Test::RecordProperty("lambda", n.lambda);
  ::testing::Test::RecordProperty("rho_b g", n.gamma);
  ::testing::Test::RecordProperty("l in the true interval", n.l_in_true_interval);
  EXPECT_LT(n.lambda, min_covered) << "lambda covers in the band now: update docs/fit.md (--density free) and this test";
  EXPECT_LT(n.gamma, min_covered) << "rho_b g covers in the band now: update docs/fit.md (--density free) and this test";
  EXPECT_GT(trials - n.l_in_true_interval, 20);
  const double in = n.l_in_true_interval;
  EXPECT_GE(n.lambda_in_true_interval, 0.89 * in) << n.lambda_in_true_interval << " of " << in;
  EXPECT_GE(n.gamma_in_true_interval, 0.89 * in) << n.gamma_in_true_interval << " of " << in;
}

TEST(Coverage, ModifiedSlope) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = count_coverage(StressModel::ModifiedSlope, DensityMode::Fixed, l,
                                [&](double z) { return synthetic::modified_slope(z, silo.gamma(), l, silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.lambda, "lambda");
  expect_in_band(n.depth, "l");
}

TEST(Coverage, StressRatioProfile) {
  const double k_inf = 0.5, k_0 = 0.9, ell = 0.03, noise = 0.02;
  int converged = 0, c_inf = 0, c_0 = 0, c_ell = 0;
  for (int seed = 1; seed <= trials; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(points_per_curve, 0.25),
                                     [&](double s) { return synthetic::stress_ratio(s, k_inf, k_0, ell); }, noise, rng);
    const StressRatioFit f = fit_stress_ratio_profile(c, 0.25 / points_per_curve);
    converged += f.solver.converged ? 1 : 0;
    c_inf += covers(f.k_inf, k_inf) ? 1 : 0;
    c_0 += covers(f.k_0, k_0) ? 1 : 0;
    c_ell += covers(f.decay_length_m, ell) ? 1 : 0;
  }
  EXPECT_EQ(converged, trials);
  expect_in_band(c_inf, "k_inf");
  expect_in_band(c_0, "k_0");
  expect_in_band(c_ell, "decay length");
}

}  // namespace

// ---- repeat-level intervals on fills with correlated noise ----
//
// A real fill is one packing loaded batch after batch: a rearrangement at batch b shifts every later bottom
// stress, so the deviations from the law accumulate along the fill like a random walk, and they differ from
// repeat to repeat. 200 synthetic studies, each of 4 repeats (the paper profile's) of 9 batches to H = 3 lambda;
// each repeat has its own measured packing fraction (sd 0.5 %, so its own fixed gamma) and its own random walk
// (steps of 1 % of sigma_sat per batch; 3 % after nine batches). Truth: sigma_sat = gamma lambda, lambda.
//
// The reported interval (repeats.hpp) is the mean of the four repeats' own fits +- t(0.975, 3) sd/sqrt(4). It
// covers with probability 0.95 when the repeats' estimates are independent and about normal, so the same
// binomial band as above applies (180..198 of 200). The old scheme, one fit of the four repeats joined end to
// end with +- 2 of its own standard errors, treats 36 correlated points as independent: its interval is far too
// narrow and must cover fewer than 180 (it covers about half, in these data).
namespace {

constexpr std::size_t repeats_per_study = 4, batches_per_fill = 9;

struct StudyCoverage {
  int repeat_sat = 0, repeat_lambda = 0, pooled_sat = 0, pooled_lambda = 0, converged = 0;
};

StudyCoverage repeat_level_coverage() {
  const Silo silo;
  const double lambda = silo.lambda(), sat = silo.gamma() * lambda;
  const double step_sd = 0.01 * sat, gamma_relative_sd = 0.005;
  const std::vector<double> depth = synthetic::depths(batches_per_fill, 3.0 * lambda);
  StudyCoverage count;
  for (int study = 1; study <= trials; ++study) {
    synthetic::Rng rng(static_cast<unsigned long>(1000 + study));
    std::vector<double> sat_r, lambda_r, gammas;
    Curve pooled;
    for (std::size_t r = 0; r < repeats_per_study; ++r) {
      const double gamma_r = silo.gamma() * (1.0 + rng.gaussian(gamma_relative_sd));
      Curve c;
      double walk = 0.0;
      for (double z : depth) {
        walk += rng.gaussian(step_sd);
        c.depth_m.push_back(z);
        c.value.push_back(synthetic::janssen(z, gamma_r, lambda) + walk);
      }
      StressFitSettings s = settings_for(silo);
      s.fixed_weight_density_Pa_m = gamma_r;
      const StressFit f = fit_stress_model(c, StressModel::Janssen, s);
      count.converged += f.solver.converged ? 1 : 0;
      sat_r.push_back(f.saturation_stress_Pa.value);
      lambda_r.push_back(f.lambda_m.value);
      gammas.push_back(gamma_r);
      pooled.depth_m.insert(pooled.depth_m.end(), c.depth_m.begin(), c.depth_m.end());
      pooled.value.insert(pooled.value.end(), c.value.begin(), c.value.end());
    }
    const auto in_interval = [](const RepeatSummary& s, double truth) {
      return std::fabs(s.mean - truth) <= s.half_width_95;
    };
    count.repeat_sat += in_interval(summarise_repeats(sat_r), sat) ? 1 : 0;
    count.repeat_lambda += in_interval(summarise_repeats(lambda_r), lambda) ? 1 : 0;
    // The old pooled scheme: one fit, mean gamma, its own +- 2 standard errors.
    StressFitSettings s = settings_for(silo);
    s.fixed_weight_density_Pa_m = summarise_repeats(gammas).mean;
    const StressFit p = fit_stress_model(pooled, StressModel::Janssen, s);
    count.pooled_sat += covers(p.saturation_stress_Pa, sat) ? 1 : 0;
    count.pooled_lambda += covers(p.lambda_m, lambda) ? 1 : 0;
  }
  return count;
}

TEST(RepeatCoverage, RepeatLevelIntervalsCoverOnCorrelatedFillsAndPooledOnesDoNot) {
  const StudyCoverage n = repeat_level_coverage();
  EXPECT_EQ(n.converged, trials * static_cast<int>(repeats_per_study));
  expect_in_band(n.repeat_sat, "repeat-level sigma_sat");
  expect_in_band(n.repeat_lambda, "repeat-level lambda");
  ::testing::Test::RecordProperty("pooled sigma_sat", n.pooled_sat);
  ::testing::Test::RecordProperty("pooled lambda", n.pooled_lambda);
  EXPECT_LT(n.pooled_sat, min_covered) << "the pooled scheme covered " << n.pooled_sat << "/" << trials;
  EXPECT_LT(n.pooled_lambda, min_covered) << "the pooled scheme covered " << n.pooled_lambda << "/" << trials;
  std::cout << "coverage of 200 studies: repeat-level sigma_sat " << n.repeat_sat << ", lambda " << n.repeat_lambda
            << "; pooled sigma_sat " << n.pooled_sat << ", lambda " << n.pooled_lambda << '\n';
}

}  // namespace
