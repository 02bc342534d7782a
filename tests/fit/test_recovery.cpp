// Noise-free curves: the fits must return the parameters they were generated with.
// Tolerance 1e-6 relative (the requirement): with exact data the minimum has zero cost, and the
// solver's tolerances (1e-13 on scaled parameters) are far below it, so only a wrong model or a failed
// solve can miss it.
#include <gtest/gtest.h>

#include "fit.hpp"
#include "synthetic.hpp"

namespace janssen::fit {
// Readable test names in CTest.
void PrintTo(DensityMode d, std::ostream* os) { *os << density_key(d); }
}  // namespace janssen::fit

namespace {

using namespace janssen::fit;
using synthetic::Silo;
using synthetic::settings_for;

constexpr double recovery_tolerance = 1e-6;

void expect_relative(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual / expected, 1.0, recovery_tolerance) << what << ": " << actual << " vs " << expected;
}

class NoiseFreeJanssen : public ::testing::TestWithParam<DensityMode> {};

TEST_P(NoiseFreeJanssen, RecoversLambdaSaturationStressAndK) {
  const Silo silo;
  synthetic::Rng rng(1);
  const auto z = synthetic::depths(30, 4.0 * silo.lambda());
  const Curve c = synthetic::curve(z, [&](double x) { return synthetic::janssen(x, silo.gamma(), silo.lambda()); }, 0.0, rng);
  const StressFit f = fit_stress_model(c, StressModel::Janssen, settings_for(silo, GetParam()));
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  expect_relative(f.lambda_m.value, silo.lambda(), "lambda");
  expect_relative(f.weight_density_Pa_m.value, silo.gamma(), "rho_b g");
  // sigma_sat = rho_b g D / (4 mu_w k) and k itself (docs/physics.md §5.1), computed here from the inputs.
  expect_relative(f.saturation_stress_Pa.value, silo.gamma() * silo.diameter_m / (4.0 * silo.wall_friction * silo.janssen_k),
                  "sigma_sat");
  expect_relative(f.janssen_k.value, silo.janssen_k, "k");
  EXPECT_TRUE(f.saturated);
}

INSTANTIATE_TEST_SUITE_P(Density, NoiseFreeJanssen, ::testing::Values(DensityMode::Fixed, DensityMode::Free));

struct ModifiedCase {
  StressModel model;
  DensityMode density;
};

void PrintTo(const ModifiedCase& c, std::ostream* os) { *os << model_key(c.model) << ", " << density_key(c.density); }

class NoiseFreeModified : public ::testing::TestWithParam<ModifiedCase> {};

TEST_P(NoiseFreeModified, RecoversDepthAndLambda) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;  // docs/physics.md §5.2: expect l ~ 0.5-1 D
  const bool hydrostatic = GetParam().model == StressModel::ModifiedHydrostatic;
  auto truth = [&](double x) {
    return hydrostatic ? synthetic::modified_hydrostatic(x, silo.gamma(), l, silo.lambda())
                       : synthetic::modified_slope(x, silo.gamma(), l, silo.lambda());
  };
  synthetic::Rng rng(1);
  const Curve c = synthetic::curve(synthetic::depths(40, 5.0 * silo.lambda()), truth, 0.0, rng);
  const StressFit f = fit_stress_model(c, GetParam().model, settings_for(silo, GetParam().density));
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  expect_relative(f.hydrostatic_depth_m.value, l, "l");
  expect_relative(f.lambda_m.value, silo.lambda(), "lambda");
  expect_relative(f.weight_density_Pa_m.value, silo.gamma(), "rho_b g");
  // The hydrostatic variant keeps the Janssen asymptote gamma lambda; the slope variant shifts it by gamma l.
  const double expected_saturation = hydrostatic ? silo.gamma() * silo.lambda() : silo.gamma() * (l + silo.lambda());
  expect_relative(f.saturation_stress_Pa.value, expected_saturation, "sigma_sat");
}

INSTANTIATE_TEST_SUITE_P(Models, NoiseFreeModified,
                         ::testing::Values(ModifiedCase{StressModel::ModifiedHydrostatic, DensityMode::Fixed},
                                           ModifiedCase{StressModel::ModifiedHydrostatic, DensityMode::Free},
                                           ModifiedCase{StressModel::ModifiedSlope, DensityMode::Fixed},
                                           ModifiedCase{StressModel::ModifiedSlope, DensityMode::Free}));

TEST(NoiseFreeStressRatio, RecoversAsymptoteTopValueAndDecayLength) {
  const double k_inf = 0.45, k_0 = 0.95, ell = 0.03;
  synthetic::Rng rng(1);
  const Curve c = synthetic::curve(synthetic::depths(40, 0.25), [&](double s) { return synthetic::stress_ratio(s, k_inf, k_0, ell); },
                                   0.0, rng);
  const StressRatioFit f = fit_stress_ratio_profile(c);
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  expect_relative(f.k_inf.value, k_inf, "k_inf");
  expect_relative(f.k_0.value, k_0, "k_0");
  expect_relative(f.decay_length_m.value, ell, "ell");
}

TEST(CurveChecks, TooFewPointsIsAnError) {
  Curve c{{0.1, 0.2}, {1.0, 2.0}};
  StressFitSettings s;
  s.fixed_weight_density_Pa_m = 1.0;
  EXPECT_THROW(fit_stress_model(c, StressModel::ModifiedSlope, s), std::invalid_argument);
}

}  // namespace

// A top slab far above the rest (as near a free surface) with a flat profile below: the decay is shorter
// than the depth spacing and cannot be measured. Without the lower bound on ell the fit chases the top point
// with a decay of a quarter spacing (these data) or crawls along the valley k_0 exp(-s_1/ell) = const to its
// iteration limit (a quick-profile silo's profile did, and stopped the pipeline); with it, the fit converges
// at the bound, says the decay is unresolved, and still finds the plateau k_inf.
TEST(StressRatioDecayShorterThanSpacing, ConvergesAtTheBoundAndSaysUnresolved) {
  const double k_inf = 0.8;
  synthetic::Rng rng(3);
  const std::vector<double> depth = synthetic::depths(15, 0.09);  // spacing 6 mm, as 3 d slabs of 2 mm spheres
  Curve c = synthetic::curve(depth, [&](double) { return k_inf; }, 0.02, rng);
  c.value[0] = 1.6;  // the top slab
  const StressRatioFit f = fit_stress_ratio_profile(c);
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  EXPECT_FALSE(f.decay_resolved);
  EXPECT_NEAR(f.decay_length_bound_m, 0.006, 1e-12);  // the spacing of the depths
  EXPECT_NEAR(f.decay_length_m.value, f.decay_length_bound_m, 1e-6 * f.decay_length_bound_m);
  // The plateau: 14 points of noise 0.02 give a standard error ~0.006; 0.03 is 5 of them, and the top point
  // alone (0.8 away) would pull an unconstrained constant by 0.05.
  EXPECT_NEAR(f.k_inf.value, k_inf, 0.03);
}

// The flag is not raised where the decay is resolved (the noise-free case above, ell = 5 spacings).
TEST(StressRatioDecayShorterThanSpacing, ResolvedDecayIsNotFlagged) {
  synthetic::Rng rng(1);
  const Curve c = synthetic::curve(synthetic::depths(40, 0.25),
                                   [&](double s) { return synthetic::stress_ratio(s, 0.45, 0.95, 0.03); }, 0.0, rng);
  const StressRatioFit f = fit_stress_ratio_profile(c);
  ASSERT_TRUE(f.solver.converged) << f.solver.message;
  EXPECT_TRUE(f.decay_resolved);
  EXPECT_GT(f.decay_length_m.value, 2 * f.decay_length_bound_m);
}
