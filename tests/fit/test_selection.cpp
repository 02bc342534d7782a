// Model selection (AICc margin 2, Burnham & Anderson 2002) and the saturation flag.
#include <gtest/gtest.h>

#include "fit.hpp"
#include "synthetic.hpp"

namespace janssen::fit {
// Readable test names in CTest ("GetParam() = modified_slope").
void PrintTo(StressModel m, std::ostream* os) { *os << model_key(m); }
}  // namespace janssen::fit

namespace {

using namespace janssen::fit;
using synthetic::Silo;
using synthetic::settings_for;

constexpr int trials = 100;
constexpr double selection_threshold = 2.0;

// Counts the seeds for which `model` is justified over Janssen on curves drawn from `truth`.
template <class F>
int count_justified(StressModel model, F truth) {
  const Silo silo;
  const double noise_Pa = 0.01 * silo.gamma() * silo.lambda();
  int justified = 0;
  for (int seed = 1; seed <= trials; ++seed) {
    synthetic::Rng rng(static_cast<unsigned long>(seed));
    const Curve c = synthetic::curve(synthetic::depths(40, 4.0 * silo.lambda()), truth, noise_Pa, rng);
    const StressFit janssen = fit_stress_model(c, StressModel::Janssen, settings_for(silo));
    const StressFit modified = fit_stress_model(c, model, settings_for(silo));
    justified += compare_to_janssen(janssen, modified, Criterion::AICc, selection_threshold).modified_justified ? 1 : 0;
  }
  ::testing::Test::RecordProperty("justified_of_100", justified);
  return justified;
}

class Selection : public ::testing::TestWithParam<StressModel> {};

// Data from the modified model with l = 0.75 D (docs/physics.md §5.2) at 1% noise: the best Janssen curve
// misses it by an RMS of about 3 (hydrostatic variant) and 8 (slope variant) noise widths over 40 points
// (computed separately), a chi^2 excess of hundreds against a penalty of ~2, so the criterion must pick the
// modified model every time; 98/100 allows for nothing but pathological seeds.
TEST_P(Selection, ModifiedDataPrefersModifiedModel) {
  const Silo silo;
  const double l = 0.75 * silo.diameter_m;
  const StressModel model = GetParam();
  const int n = count_justified(model, [&](double z) {
    return model == StressModel::ModifiedHydrostatic ? synthetic::modified_hydrostatic(z, silo.gamma(), l, silo.lambda())
                                                     : synthetic::modified_slope(z, silo.gamma(), l, silo.lambda());
  });
  EXPECT_GE(n, 98) << model_key(model);
}

// Data from Janssen: the modified model nests Janssen (l = 0), so the extra parameter lowers -2 ln L by a
// chi^2_1 variable (or less, with l bounded at 0). A margin of 2 in AICc (penalty ~2.1 at n = 40) needs
// chi^2_1 > ~4.1: probability ~4.3%. Of 100 seeds, Binomial(100, 0.043) exceeds 12 with probability
// < 0.1%; a criterion that ignored the penalty would pick the modified model about half the time.
TEST_P(Selection, JanssenDataDoesNotPreferModifiedModel) {
  const Silo silo;
  const int n = count_justified(GetParam(), [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); });
  EXPECT_LE(n, 12) << model_key(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Models, Selection, ::testing::Values(StressModel::ModifiedHydrostatic, StressModel::ModifiedSlope));

// A fill that stops at 0.3 lambda barely bends away from hydrostatic: lambda is poorly determined.
// The same noise on a fill to 4 lambda determines it well. Compare the relative errors and the flag.
TEST(Saturation, UnsaturatedFillHasLargeLambdaErrorAndIsFlagged) {
  const Silo silo;
  const double noise_Pa = 2.0;
  auto truth = [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); };
  synthetic::Rng rng_deep(7), rng_shallow(7);
  const Curve deep = synthetic::curve(synthetic::depths(20, 4.0 * silo.lambda()), truth, noise_Pa, rng_deep);
  const Curve shallow = synthetic::curve(synthetic::depths(20, 0.3 * silo.lambda()), truth, noise_Pa, rng_shallow);
  const StressFit f_deep = fit_stress_model(deep, StressModel::Janssen, settings_for(silo));
  const StressFit f_shallow = fit_stress_model(shallow, StressModel::Janssen, settings_for(silo));
  ASSERT_TRUE(f_deep.solver.converged);
  ASSERT_TRUE(f_shallow.solver.converged);
  EXPECT_TRUE(f_deep.saturated);
  EXPECT_FALSE(f_shallow.saturated);
  EXPECT_LT(f_shallow.depth_over_lambda, SaturationCriterion{}.min_depth_over_lambda);
  // The error grows by far more than the noise alone explains: at least tenfold in relative terms.
  EXPECT_GT(f_shallow.lambda_relative_error, 10.0 * f_deep.lambda_relative_error);
  // The reported interval still contains the truth (it is large, not confidently wrong).
  EXPECT_LE(std::fabs(f_shallow.lambda_m.value - silo.lambda()), 3.0 * f_shallow.lambda_m.std_error);
}

// The flag also follows the relative-error threshold on its own: noise so large that lambda is uncertain
// even on a deep fill.
TEST(Saturation, LargeRelativeErrorAloneClearsTheFlag) {
  const Silo silo;
  auto truth = [&](double z) { return synthetic::janssen(z, silo.gamma(), silo.lambda()); };
  synthetic::Rng rng(3);
  const Curve noisy = synthetic::curve(synthetic::depths(8, 4.0 * silo.lambda()), truth, 0.5 * silo.gamma() * silo.lambda(), rng);
  const StressFit f = fit_stress_model(noisy, StressModel::Janssen, settings_for(silo));
  ASSERT_TRUE(f.solver.converged);
  EXPECT_GT(f.lambda_relative_error, SaturationCriterion{}.max_lambda_relative_error);
  EXPECT_FALSE(f.saturated);
}

}  // namespace
