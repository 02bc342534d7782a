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

// The profile interval covers when each end is either closed on the far side of the truth or reaches its bound
// (then the interval extends to the bound, which the truth lies inside).
bool covers(const ProfileInterval& p, double truth) {
  if (!p.computed) return false;
  const bool lower_ok = p.lower_status == "reaches the bound" ? true : p.lower <= truth;  // false if NaN
  const bool upper_ok = p.upper_status == "reaches the bound" ? true : p.upper >= truth;
  return lower_ok && upper_ok;
}

struct CoverageCount {
  int lambda = 0, depth = 0, gamma = 0, sat = 0, k = 0, converged = 0;
  // Fits whose l lies in the same interval between data depths as the true l (no point on the other branch),
  // and how many of those cover lambda and rho_b g.
  int l_in_true_interval = 0, lambda_in_true_interval = 0, gamma_in_true_interval = 0;
  // The profile-likelihood interval of l (modified_hydrostatic only): covers, both ends closed, connected.
  int profile_depth = 0, profile_closed = 0, profile_connected = 0, profile_unconverged = 0;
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
      const ProfileInterval& p = f.hydrostatic_depth_profile;
      count.profile_depth += covers(p, l) ? 1 : 0;
      count.profile_closed += p.lower_status == "closed" && p.upper_status == "closed" ? 1 : 0;
      count.profile_connected += p.connected ? 1 : 0;
      count.profile_unconverged += p.unconverged_solves;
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
  expect_in_band(n.profile_depth, "l profile interval");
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
  expect_in_band(n.profile_depth, "l profile interval");
}

// The 200 curves at 1 % noise with free density, fitted once per process for the two tests that read them (ctest
// runs each test in a process of its own, so there each fits them).
const CoverageCount& free_density_one_percent() {
  static const CoverageCount count = [] {
    const Silo silo;
    const double l = 0.75 * silo.diameter_m;
    return count_coverage(StressModel::ModifiedHydrostatic, DensityMode::Free, l,
                          [&](double z) { return synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda()); });
  }();
  return count;
}

// At 1 % noise the limit shows: lambda and rho_b g cover fewer than the band's 180 of 200 (docs/fit.md gives the
// measured counts). What holds: the fits whose l stays in the true interval cover at the nominal rate. Of
// m ~ 175 such fits a correct interval covers Binomial(m, 0.95): sd 2.9, and 0.89 m lies 3.5 sd below the mean.
// Counting the crossings: a fit in another interval has |l - l_true| >= half the spacing = 2.06 se(l) (Fisher
// se at the truth, 1.62e-3 m, from the Jacobian), which a normal estimate of that se reaches in 4 % of fits
// (8 of 200, binomial sd 2.7); more than 20 crossings (4.4 sd above 8) is the branch switching the covariance
// misses.
TEST(Coverage, ModifiedHydrostaticFreeDensityMissesOnlyWhereLCrossesADataDepth) {
  const auto& n = free_density_one_percent();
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

// The profile-likelihood interval of l (fit.hpp ProfileInterval, docs/fit.md "Profile-likelihood interval of l") on
// the same 200 curves: where the linearised +-2 s.e. covers l 173 times (held below the band here, as lambda and
// rho_b g are in the test above), the profile interval covers in the band 180..198 (190). The band is the one above: a correct 95 % interval covers Binomial(200, 0.95)
// times, mean 190, sd 3.1, and 180..198 leaves a correct one outside with probability < 1 %. The profile-t interval
// is exact for a linear model only, so it is held to the same band as the linearised errors, no tighter.
// Mutants, run: a threshold of 1.0 instead of F(1, 37; 0.95) = 4.1 covers 134 (fixed density: 116); dropping n - p from
// (n - p)(SSR_p/SSR_min - 1) (so SSR_p may reach 5 SSR_min) covers 200: both fall outside the band, and both fail
// ProfileInterval's EndsSitOnTheThreshold below, which checks the ends' cost ratio directly.
TEST(Coverage, ModifiedHydrostaticFreeDensityProfileIntervalOfLCovers) {
  const auto& n = free_density_one_percent();
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.profile_depth, "l profile interval");
  EXPECT_LT(n.depth, min_covered) << "the linearised l covers in the band now: update docs/fit.md and this test";
  // Every curve's l is identified by the data (true l = 0.75 D, between the fourth and fifth depths): both ends close.
  EXPECT_EQ(n.profile_closed, trials);
  ::testing::Test::RecordProperty("l linearised", n.depth);
  ::testing::Test::RecordProperty("l profile connected", n.profile_connected);
  // Every profile solve (about 90 per curve) converged: no end rests on a cost that is only an upper bound.
  EXPECT_EQ(n.profile_unconverged, 0);
}

TEST(Coverage, ModifiedSlope) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = count_coverage(StressModel::ModifiedSlope, DensityMode::Fixed, l,
                                [&](double z) { return synthetic::modified_slope(z, silo.gamma(), l, silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.lambda, "lambda");
  expect_in_band(n.depth, "l");
  // The slope variant's profile interval of l (the same machinery as the hydrostatic variant's), on the same curves.
  expect_in_band(n.profile_depth, "l profile interval");
  EXPECT_EQ(n.profile_unconverged, 0);
}

// With free density too (the slope variant's linearised errors cover in the band there, docs/fit.md), the profile
// interval of l covers in the band, and every end closes (true l = 0.75 D lies between the fourth and fifth depths).
TEST(Coverage, ModifiedSlopeFreeDensityProfileIntervalOfLCovers) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const auto n = count_coverage(StressModel::ModifiedSlope, DensityMode::Free, l,
                                [&](double z) { return synthetic::modified_slope(z, silo.gamma(), l, silo.lambda()); });
  EXPECT_EQ(n.converged, trials);
  expect_in_band(n.profile_depth, "l profile interval");
  EXPECT_EQ(n.profile_closed, trials);
  EXPECT_EQ(n.profile_unconverged, 0);
  ::testing::Test::RecordProperty("l linearised", n.depth);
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


// ---- the profile-likelihood interval of l on single curves (fit.hpp ProfileInterval) ----
namespace {

// The profile of l by brute force, written apart from the fitter: for l held, the cost minimised over lambda on a
// log grid of 3000 points refined by golden section, gamma by linear least squares at each lambda (free density).
// The hydrostatic variant's lambda = l + e with e in [1e-4 z_max, 1e4 z_max] (the fitter's bounds on the excess),
// the slope variant's lambda itself in those bounds (lambda_lower/upper_bound_over_depth).
double brute_force_profile(const Curve& c, double l, StressModel model = StressModel::ModifiedHydrostatic) {
  const double z_max = c.depth_m.back();
  const bool slope = model == StressModel::ModifiedSlope;
  const double offset = slope ? 0.0 : l;  // lambda = offset + e
  auto ssr_at = [&](double lambda) {
    double ff = 0.0, fy = 0.0, yy = 0.0;
    for (std::size_t k = 0; k < c.depth_m.size(); ++k) {
      const double f = slope ? synthetic::modified_slope(c.depth_m[k], 1.0, l, lambda)
                             : synthetic::modified_hydrostatic(c.depth_m[k], 1.0, l, lambda);
      ff += f * f;
      fy += f * c.value[k];
      yy += c.value[k] * c.value[k];
    }
    return yy - fy * fy / ff;
  };
  const double e_low = 1e-4 * z_max, e_high = 1e4 * z_max;
  const int n = 3000;
  int best = 0;
  double best_ssr = HUGE_VAL;
  auto e_at = [&](double i) { return e_low * std::pow(e_high / e_low, i / (n - 1)); };
  for (int i = 0; i < n; ++i) {
    const double v = ssr_at(offset + e_at(i));
    if (v < best_ssr) best_ssr = v, best = i;
  }
  double a = std::log(e_at(std::max(best - 1, 0))), b = std::log(e_at(std::min(best + 1, n - 1)));
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (ssr_at(offset + std::exp(x1)) < ssr_at(offset + std::exp(x2))) b = x2; else a = x1;
  }
  return std::min(best_ssr, ssr_at(offset + std::exp(0.5 * (a + b))));
}

Curve noisy_modified_curve(unsigned long seed, double l, double noise_fraction = 0.01,
                           StressModel model = StressModel::ModifiedHydrostatic) {
  const Silo silo;
  synthetic::Rng rng(seed);
  return synthetic::curve(synthetic::depths(points_per_curve, 4.0 * silo.lambda()),
                          [&](double z) {
                            return model == StressModel::ModifiedSlope
                                       ? synthetic::modified_slope(z, silo.gamma(), l, silo.lambda())
                                       : synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda());
                          },
                          noise_fraction * silo.gamma() * silo.lambda(), rng);
}

// The ends are where (n - p)(SSR_p(l)/SSR_min - 1) = F(1, n - p; 0.95) (gsl_cdf_fdist_Pinv; 4.105 for n = 40, p = 3),
// with SSR_p from the brute force above and SSR_min the fit's. Tolerance 0.01 on 4.105: the brute force minimises to
// ~1e-9 relative, so the statistic is off by ~1e-7; a threshold of 1.0 or a ratio without n - p (SSR_p/SSR_min - 1 =
// 4.1, statistic 152) is off by ~3 or ~150. The fitter's own profile there (profile_ssr) agrees with the brute force
// to 1e-6 relative.
// Both modified models: the slope variant's profile is the same machinery, checked against its own brute force.
TEST(ProfileInterval, EndsSitOnTheThreshold) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const double f_quantile = 4.105456;  // F(1, 37; 0.95), from scipy.stats.f.ppf(0.95, 1, 37) = 4.1054559
  EXPECT_NEAR(profile_threshold_95(40, 3), f_quantile, 1e-5);
  for (StressModel model : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope})
  for (unsigned long seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(model_key(model));
    const Curve c = noisy_modified_curve(seed, l, 0.01, model);
    const StressFit f = fit_stress_model(c, model, settings_for(silo, DensityMode::Free));
    const ProfileInterval& p = f.hydrostatic_depth_profile;
    ASSERT_TRUE(p.computed) << seed;
    ASSERT_EQ(p.lower_status, "closed") << seed;
    ASSERT_EQ(p.upper_status, "closed") << seed;
    EXPECT_LT(p.lower, f.hydrostatic_depth_m.value) << seed;
    EXPECT_GT(p.upper, f.hydrostatic_depth_m.value) << seed;
    ASSERT_EQ(c.depth_m.size(), 40u);
    ASSERT_EQ(f.statistics.n_free_parameters, 3u);
    const double ssr_min = f.statistics.sum_squared_residuals;
    for (double end : {p.lower, p.upper}) {
      const double brute = brute_force_profile(c, end, model);
      EXPECT_NEAR(37.0 * (brute / ssr_min - 1.0), f_quantile, 0.01) << "seed " << seed << ", end " << end;
      EXPECT_NEAR(profile_ssr(c, model, settings_for(silo, DensityMode::Free), end) / brute,
                  1.0, 1e-6) << "seed " << seed << ", end " << end;
    }
  }
}

// Without noise the profile's minimum is ~0 and any other l costs more by a finite amount, so the interval shrinks
// onto the true l: within 1e-6 of the point spacing (0.1 lambda), where the noisy curves' intervals span about
// half of it.
TEST(ProfileInterval, ShrinksOntoLForANoiselessCurve) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m, spacing = 0.1 * silo.lambda();
  for (DensityMode d : {DensityMode::Free, DensityMode::Fixed}) {
    const StressFit f = fit_stress_model(noisy_modified_curve(1, l, 0.0), StressModel::ModifiedHydrostatic, settings_for(silo, d));
    const ProfileInterval& p = f.hydrostatic_depth_profile;
    ASSERT_TRUE(p.computed);
    ASSERT_EQ(p.lower_status, "closed");
    ASSERT_EQ(p.upper_status, "closed");
    EXPECT_LE(p.lower, l);
    EXPECT_GE(p.upper, l);
    EXPECT_LT(l - p.lower, 1e-6 * spacing) << density_key(d);
    EXPECT_LT(p.upper - l, 1e-6 * spacing) << density_key(d);
  }
}

// Where l is not identified the interval does not close, and the open end is null with its reason, never a number:
// Janssen's law (l = 0) leaves the lower end at the bound 0; a curve hydrostatic to its deepest point (true l beyond
// z_max) fits equally well with any l once lambda is large, so both ends reach the bounds [0, z_max].
// Both modified models (their l has the same role): Janssen data are the l = 0 member of either.
TEST(ProfileInterval, OpenEndsWhereLIsNotIdentified) {
  for (StressModel model : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope}) {
  SCOPED_TRACE(model_key(model));
  const Silo silo;
  synthetic::Rng rng(7);
  const double z_max = 4.0 * silo.lambda(), noise = 0.01 * silo.gamma() * silo.lambda();
  const Curve janssen_curve = synthetic::curve(synthetic::depths(points_per_curve, z_max),
                                               [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); }, noise, rng);
  const StressFit f = fit_stress_model(janssen_curve, model, settings_for(silo, DensityMode::Free));
  EXPECT_FALSE(f.hydrostatic_depth_resolved);  // l = 0 inside the interval
  const ProfileInterval& p = f.hydrostatic_depth_profile;
  ASSERT_TRUE(p.computed);
  EXPECT_EQ(p.lower_status, "reaches the bound");
  EXPECT_TRUE(std::isnan(p.lower));
  EXPECT_EQ(p.lower_bound, 0.0);
  EXPECT_EQ(p.upper_status, "closed");
  EXPECT_GT(p.upper, 0.0);
  EXPECT_LT(p.upper, 0.25 * z_max);

  const Curve line = synthetic::curve(synthetic::depths(points_per_curve, z_max),
                                      [&](double z) { return silo.gamma() * z; }, noise, rng);
  const StressFit g = fit_stress_model(line, model, settings_for(silo, DensityMode::Free));
  const ProfileInterval& q = g.hydrostatic_depth_profile;
  ASSERT_TRUE(q.computed);
  EXPECT_EQ(q.upper_status, "reaches the bound");
  EXPECT_TRUE(std::isnan(q.upper));
  EXPECT_DOUBLE_EQ(q.upper_bound, z_max);
  EXPECT_EQ(q.lower_status, "reaches the bound");
  EXPECT_TRUE(std::isnan(q.lower));
  EXPECT_FALSE(g.hydrostatic_depth_resolved);
  }
}

// The two modified models have one; Janssen (no l) says so by computed = false.
TEST(ProfileInterval, ComputedForTheModifiedModelsOnly) {
  const Silo silo;
  const Curve c = noisy_modified_curve(1, 0.75 * silo.diameter_m);
  EXPECT_FALSE(fit_stress_model(c, StressModel::Janssen, settings_for(silo, DensityMode::Free)).hydrostatic_depth_profile.computed);
  for (StressModel m : {StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope})
    for (DensityMode d : {DensityMode::Free, DensityMode::Fixed})
      EXPECT_TRUE(fit_stress_model(c, m, settings_for(silo, d)).hydrostatic_depth_profile.computed) << model_key(m);
}

}  // namespace
