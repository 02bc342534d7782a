// The model-free analyses a Janssen study shows beside the fits (Vanel & Clement 1999; Landry et al. 2003;
// Ovarlez et al. 2003), from data every run file holds (docs/run-file.md):
//  * the apparent mass M_app = bottom force / g against the filling mass M_fill, with the screening-mass fit
//    M_app = M_s (1 - exp(-M_fill / M_s)) (Janssen's law written in masses: M_s = gamma lambda S / g) and the
//    overshoot M_app > M_fill at intermediate batches;
//  * model-free saturation: M_app / M_fill after the last batch, and the relative gain of the bottom stress
//    over the last third of the fill;
//  * the wall mobilisation tau_w / (mu_w p_w) against depth, and the fraction of wall contacts at the
//    Coulomb limit;
//  * the per-slab vertical force balance d sigma_zz / ds = rho_p phi g - 4 tau_w / D (a slice of the
//    cylinder: weight, minus the wall's upward shear over the perimeter pi D, per area pi D^2 / 4);
//  * three stress ratios side by side: D / (4 mu_w lambda) of the bottom fit, the measured k_wall = p_w /
//    sigma_zz, and tau_w / (mu_w sigma_zz), which assumes no mobilisation;
//  * the profile scaled for a collapse across diameters: sigma_zz / (rho_b g D) against depth / D;
//  * the bottom-gauged stress against the internal stress at the same depth below the surface;
//  * the hydrostatic extent: how deep the internal sigma_zz stays on the hydrostatic line rho_b g s, against
//    the depth where Janssen's law, fitted to the same profile, leaves it.
// Each function analyses one repeat; the case summary (case_analysis.cpp) averages them over repeats.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit.hpp"
#include "run_file.hpp"

namespace janssen::fit {

// An apparent mass above the filling mass by more than this fraction counts as an overshoot. 1 %: the
// periodic box's bottom force matches its weight to better than that (docs/physics.md validation), so a larger
// excess is the wall pushing down, not measurement noise.
inline constexpr double overshoot_tolerance = 0.01;

// The measured plateau (docs/fit.md "Analyses"): the mean bottom stress over the batches of the last third of the
// fill, which a case reports only where its last-third gain shows the curve to have stopped rising: the upper end of
// the gain's 95 % interval over the repeats (one repeat: its gain) below this. 2 %: on a rising concave curve the
// mean over the last third lies within half the gain of the final stress, and on Janssen's law a gain of 2 %
// (H = 5.6 lambda) puts that mean 1.1 % below gamma lambda, against 8.6 % at the saturation claim's 10 %
// (H = 3 lambda).
inline constexpr double plateau_gain_threshold = 0.02;

struct RepeatAnalysisInput {
  const RunData* run = nullptr;
  double weight_density_Pa_m = 0.0;  // rho_p phi_bulk g of this repeat
  double min_profile_depth_m = 0.0;  // slabs at or above it are left out (as in the profile fits)
  double bottom_fit_lambda_m = not_available;   // Janssen lambda of this repeat's bottom curve
  double profile_fit_lambda_m = not_available;  // and of its internal profile
  int max_iterations = 1000;
};

// The hydrostatic extent uses a one-sided band: a slab counts as hydrostatic while sigma_zz >= (1 - band) rho_b g s.
// 5 %: the slab stresses of the engine's profiles scatter by a few per cent about their trend near the surface
// (docs/fit.md "Analyses"); a stress above the line (an overshoot) does not end the region.
inline constexpr double hydrostatic_band = 0.05;

struct HydrostaticExtent {
  double depth_m = not_available;        // the deepest slab of the region; NaN unless status is "resolved"
  double below_depth_m = not_available;  // the first slab below the band: the region ends between the two
  std::string status;              // "resolved", "hydrostatic throughout" or "below the first slab"
};

// Walking down slabs sorted by depth: the depth of the last slab before the first one whose stress lies more
// than `band` below weight_density * depth. "hydrostatic throughout" when none does (the extent is then only a
// lower bound, so no number), "below the first slab" when the first one already does.
HydrostaticExtent hydrostatic_extent(const std::vector<double>& depth_m, const std::vector<double>& sigma_Pa,
                                     double weight_density_Pa_m, double band = hydrostatic_band);

// Janssen's law sigma = gamma lambda (1 - e^{-s/lambda}) stays within the band down to s = x lambda, x the root
// x > 0 of (1 - e^{-x}) / x = 1 - band: x = (1 + c W0(-e^{-1/c} / c)) / c with c = 1 - band (W0 the principal
// branch of Lambert's W; the other branch gives the trivial root x = 0). 0.1035 for 5 %.
double janssen_hydrostatic_extent_over_lambda(double band = hydrostatic_band);

// JSON of one repeat (docs/fit.md "Analyses"); throws nothing for missing wall data (nulls instead).
nlohmann::json repeat_analyses_json(const RepeatAnalysisInput& in, std::vector<std::string>* unconverged);

// Linear interpolation of y(x) at x0 on points sorted by x; NaN outside [x_front, x_back + extend].
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0, double extend = 0.0);

}  // namespace janssen::fit
