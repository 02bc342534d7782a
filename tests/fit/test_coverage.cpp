// Coverage of the reported uncertainties: over 200 noisy synthetic curves (seeded gsl_rng_mt19937), the true
// value must lie within estimate +- 2 standard errors about 95% of the time, for every fitted parameter.
//
// Tolerance: a correct interval covers with p = 0.954 (normal), or slightly less, ~0.948, with the variance
// estimated from n = 40 points (Student t, 37 dof). The number covered of 200 is then Binomial(200, p):
// mean 190.9, sd 3.0. Accepting 180..198 (90%..99%) leaves about 3.6 sd below and 2.4 sd above, so a
// correct implementation fails with probability < 1% (and the seeds are fixed, so the test is
// deterministic). Standard errors that were too small by a factor 1.5 (2 sigma -> 1.33 sigma, 82%) or too
// large by 1.5 (2 sigma -> 3 sigma, 99.7%) would fall outside the band.
#include <functional>

#include <gtest/gtest.h>

#include "fit.hpp"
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
  int lambda = 0, depth = 0, gamma = 0, converged = 0;
};

CoverageCount count_coverage(StressModel model, DensityMode density, double l,
                             const std::function<double(double)>& truth) {
  const Silo silo;
  const double noise_Pa = 0.01 * silo.gamma() * silo.lambda();  // 1% of sigma_sat, like a settled DEM curve
  CoverageCount count;
  for (int seed = 1; seed <= trials; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(points_per_curve, 4.0 * silo.lambda()), truth, noise_Pa, rng);
    const StressFit f = fit_stress_model(c, model, settings_for(silo, density));
    count.converged += f.solver.converged ? 1 : 0;
    count.lambda += covers(f.lambda_m, silo.lambda()) ? 1 : 0;
    if (has_hydrostatic_depth(model)) count.depth += covers(f.hydrostatic_depth_m, l) ? 1 : 0;
    if (density == DensityMode::Free) count.gamma += covers(f.weight_density_Pa_m, silo.gamma()) ? 1 : 0;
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
