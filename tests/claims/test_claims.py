"""The rules of study/scripts/claims.py on synthetic data: for each rule, data on which it must hold and data
on which it must fail (and, where the rule has one, data it must call "not resolved"). The synthetic inputs
are built here in the shape janssen-fit writes (docs/fit.md), from stated truths, not from program output.

Run: /usr/bin/python3 -m unittest discover -s tests/claims (CTest: claims_rules, label unit).
"""
import importlib.util
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "study", "scripts"))  # texnumbers.py, the paper's formatter
spec = importlib.util.spec_from_file_location("claims", os.path.join(HERE, "..", "..", "study", "scripts", "claims.py"))
claims = importlib.util.module_from_spec(spec)
spec.loader.exec_module(claims)  # no snakemake global: only the rules are defined

HOLDS, FAILS, UNRESOLVED = claims.HOLDS, claims.FAILS, claims.UNRESOLVED
T95 = {2: 12.706, 3: 4.303, 4: 3.182}  # t(0.975, n - 1)


def summary(values):
    """A repeat summary as janssen-fit writes it, from the repeats' values."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return {"n": n, "value": mean, "std_error": None, "ci95": None, "status": "one repeat"}
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    se = sd / math.sqrt(n)
    hw = T95[n] * se
    return {"n": n, "value": mean, "std_error": se, "sd": sd, "ci95": [mean - hw, mean + hw], "status": "ok"}


def two_brackets_in_a_row(text, values):
    """The rendered text of a generated sentence, its macros replaced by the given texts (a one-repeat value reads
    "0.12 (one repeat)"), searched for a closing bracket followed by an opening one: "(...) (...)"."""
    import re
    for macro, value in values.items():
        text = text.replace(macro + "{}", value).replace(macro, value)
    return re.search(r"\)\s*\(", text)


def bottom_vs_internal(bottom, internal_by_repeat):
    """bottom[r][b], internal[r][b] per repeat r and batch b -> the case summary's bottom_vs_internal."""
    n_batches = len(bottom[0])
    agree, width = [], []
    for b in range(n_batches):
        s = summary([bottom[r][b] - internal_by_repeat[r][b] for r in range(len(bottom))])
        sb = sum(bottom[r][b] for r in range(len(bottom))) / len(bottom)
        hw = s["ci95"][1] - s["value"] if s["ci95"] else None
        agree.append(None if hw is None else abs(s["value"]) <= hw)
        width.append(None if hw is None else hw / sb)
    return {"agree": agree, "relative_half_width_95": width}


def janssen(z, gamma=15000.0, lam=0.05):
    return gamma * lam * (1 - math.exp(-z / lam))


class Agreement(unittest.TestCase):
    depths = [0.02 * (b + 1) for b in range(10)]
    # Repeat scatter of a few per cent, different in each repeat and depth (fixed numbers: reproducible).
    jitter = [[0.01, -0.02, 0.015, -0.01, 0.02, -0.015, 0.01, -0.005, 0.02, -0.01],
              [-0.015, 0.01, -0.02, 0.02, -0.01, 0.005, -0.02, 0.015, -0.01, 0.01],
              [0.005, 0.015, 0.01, -0.015, -0.005, 0.01, 0.015, -0.01, -0.015, 0.005]]

    def curves(self, bias):
        bottom = [[janssen(z) * (1 + j[b]) for b, z in enumerate(self.depths)] for j in self.jitter]
        internal = [[janssen(z) * (1 + bias) * (1 - j[(b + 3) % 10]) for b, z in enumerate(self.depths)]
                    for j in self.jitter]
        return bottom, internal

    def test_same_curve_within_scatter_holds(self):
        verdict, d = claims.rule_agreement([bottom_vs_internal(*self.curves(0.0))])
        self.assertEqual(verdict, HOLDS, d)

    def test_internal_twenty_percent_low_fails(self):
        verdict, d = claims.rule_agreement([bottom_vs_internal(*self.curves(-0.2))])
        self.assertEqual(verdict, FAILS, d)

    def test_uninformative_intervals_are_not_resolved(self):
        # Two repeats scattering by +-30 %: the intervals (t = 12.7) contain any difference.
        bottom = [[janssen(z) * 1.3 for z in self.depths], [janssen(z) * 0.7 for z in self.depths]]
        internal = [[janssen(z) * 0.8 for z in self.depths]] * 2
        verdict, _ = claims.rule_agreement([bottom_vs_internal(bottom, internal)])
        self.assertEqual(verdict, UNRESOLVED)

    @staticmethod
    def matched(agree):
        """A bottom_vs_internal object with informative intervals (5 % of the stress) at every depth."""
        return {"agree": agree, "relative_half_width_95": [0.05] * len(agree)}

    def test_eighty_percent_agreeing_holds_and_fewer_fail(self):
        # The rule's ">= 80 %": 8 of 10 matched depths agree holds; 7 of 10 does not.
        self.assertEqual(claims.rule_agreement([self.matched([True] * 8 + [False] * 2)])[0], HOLDS)
        self.assertEqual(claims.rule_agreement([self.matched([True] * 7 + [False] * 3)])[0], FAILS)

    def test_intervals_wider_than_twenty_percent_are_not_resolved(self):
        # The informative-width limit itself: a median half-width of 25 % of the stress is too wide to call any
        # count of agreeing depths agreement (the test above used +-100 %, which a limit moved to 40 % still
        # caught); 15 % is informative and the count decides (mutation audit, session 28).
        wide = {"agree": [True] * 10, "relative_half_width_95": [0.25] * 10}
        self.assertEqual(claims.rule_agreement([wide])[0], UNRESOLVED)
        narrow = {"agree": [True] * 10, "relative_half_width_95": [0.15] * 10}
        self.assertEqual(claims.rule_agreement([narrow])[0], HOLDS)

    def test_fewer_than_three_matched_depths_are_not_resolved(self):
        self.assertEqual(claims.rule_agreement([self.matched([True, True])])[0], UNRESOLVED)
        self.assertEqual(claims.rule_agreement([self.matched([True, True, True])])[0], HOLDS)


class Saturation(unittest.TestCase):
    @staticmethod
    def gain(h_over_lambda):
        """Janssen's gain over the last third of a fill of depth H: (e^{-2x/3} - e^{-x}) / (1 - e^{-x})."""
        x = h_over_lambda
        return (math.exp(-2 * x / 3) - math.exp(-x)) / (1 - math.exp(-x))

    def cases(self, h_over_lambda):
        return [summary([self.gain(h_over_lambda) * f for f in (0.95, 1.0, 1.05)]) for _ in range(5)]

    def test_deep_fills_hold(self):  # H = 6 lambda: gain 1.4 %
        self.assertEqual(claims.rule_saturation(self.cases(6.0))[0], HOLDS)

    def test_shallow_fills_fail(self):  # H = lambda: gain 29 %
        self.assertEqual(claims.rule_saturation(self.cases(1.0))[0], FAILS)

    def test_one_saturated_case_of_five_is_not_a_majority(self):
        cases = self.cases(1.0)
        cases[0] = self.cases(6.0)[0]
        self.assertEqual(claims.rule_saturation(cases)[0], FAILS)

    def test_two_saturated_cases_of_four_are_not_a_majority(self):
        # A tie over an even number of cases (the paper's series have four) through a rule: two of four
        # saturated is no majority. With the other two not saturated the claim does not hold (counting no
        # unresolved case as holding, 2 of 4 is still no majority: docs/fit.md, Claims); with them unresolved it
        # might, so it is not resolved; three of four hold. (A mutant counting half as most, 2 holding >= n, was
        # seen only by Majority.test_half_is_not_a_majority.)
        deep, shallow = self.cases(6.0)[0], self.cases(1.0)[0]
        across = summary([self.gain(2.4) * f for f in (0.65, 1.0, 1.35)])
        self.assertEqual(claims.rule_saturation([deep, deep, shallow, shallow])[0], FAILS)
        self.assertEqual(claims.rule_saturation([deep, shallow, deep, across])[0], UNRESOLVED)
        self.assertEqual(claims.rule_saturation([deep, deep, across, across])[0], UNRESOLVED)
        self.assertEqual(claims.rule_saturation([deep, deep, deep, shallow])[0], HOLDS)

    def test_one_repeat_is_not_resolved(self):
        self.assertEqual(claims.rule_saturation([summary([0.01])] * 3)[0], UNRESOLVED)

    def test_an_interval_across_ten_percent_is_not_resolved(self):
        # H = 2.4 lambda: Janssen's gain 12 %, repeats 8 % to 17 %: the interval (t = 4.30) spans 10 % on both
        # sides, so neither "saturated" nor "not saturated" is shown; nor when the mean lies below 10 %.
        across = summary([self.gain(2.4) * f for f in (0.65, 1.0, 1.35)])
        self.assertLess(across["ci95"][0], claims.SATURATION_GAIN)
        self.assertGreater(across["ci95"][1], claims.SATURATION_GAIN)
        self.assertEqual(claims.case_saturated(across), UNRESOLVED)
        below = summary([0.095 * f for f in (0.65, 1.0, 1.35)])
        self.assertLess(below["value"], claims.SATURATION_GAIN)
        self.assertEqual(claims.case_saturated(below), UNRESOLVED)


class Hydrostatic(unittest.TestCase):
    @staticmethod
    def profile(justified, resolved):
        return {m: {"repeats_justified": justified, "repeats_resolved": resolved}
                for m in ("modified_hydrostatic", "modified_slope")}

    def test_justified_and_resolved_in_most_repeats_holds(self):
        self.assertEqual(claims.rule_hydrostatic([(self.profile(3, 3), 4)] * 3)[0], HOLDS)

    def test_janssen_preferred_fails(self):
        self.assertEqual(claims.rule_hydrostatic([(self.profile(1, 4), 4)] * 3)[0], FAILS)

    def test_justified_but_l_unresolved_is_not_resolved(self):
        # The case the issue names: a modified model wins by a misfit while l lies above the first data point.
        self.assertEqual(claims.rule_hydrostatic([(self.profile(4, 0), 4)] * 3)[0], UNRESOLVED)

    def test_half_the_repeats_are_not_most(self):
        # "In most repeats" is more than half: two of four repeats justified is Janssen's case (no model justified),
        # and a model justified in all four with l resolved in two has no resolved region. A rule that let half
        # count (>= for >) called both cases a hydrostatic region (mutation audit, session 28).
        self.assertEqual(claims.case_hydrostatic(self.profile(2, 2), 4), FAILS)
        self.assertEqual(claims.case_hydrostatic(self.profile(4, 2), 4), UNRESOLVED)
        self.assertEqual(claims.case_hydrostatic(self.profile(3, 3), 4), HOLDS)

    def test_one_repeat_is_not_resolved(self):
        # One repeat justified and resolved is no majority of repeats to speak of: the rule asks for 2 or more.
        self.assertEqual(claims.case_hydrostatic(self.profile(1, 1), 1), UNRESOLVED)
        self.assertEqual(claims.rule_hydrostatic([(self.profile(1, 1), 1)] * 3)[0], UNRESOLVED)


class KDecrease(unittest.TestCase):
    @staticmethod
    def k_wall(ell, k0, kinf, status="resolved", better=4, z_max=0.2):
        drops = [k0 - kinf + e for e in (-0.01, 0.0, 0.01, 0.005)]
        return {"status": status, "decay_length_m": summary([ell] * 4), "max_depth_m": summary([z_max] * 4),
                "k_drop": summary(drops), "repeats_exponential_better_than_line": better}

    def test_short_decay_to_a_plateau_holds(self):
        self.assertEqual(claims.rule_k_decrease([(self.k_wall(0.02, 0.9, 0.5), 4)] * 3)[0], HOLDS)

    def test_increasing_k_fails(self):
        self.assertEqual(claims.rule_k_decrease([(self.k_wall(0.02, 0.4, 0.6), 4)] * 3)[0], FAILS)

    def test_decay_as_long_as_the_profile_fails(self):
        # ell = z_max / 2: a curvature, not an approach to a constant inside the data.
        self.assertEqual(claims.rule_k_decrease([(self.k_wall(0.1, 0.9, 0.5), 4)] * 3)[0], FAILS)

    def test_a_line_that_fits_better_fails(self):
        self.assertEqual(claims.rule_k_decrease([(self.k_wall(0.02, 0.9, 0.5, better=1), 4)] * 3)[0], FAILS)

    def test_a_drop_whose_interval_reaches_below_zero_does_not_hold(self):
        # k_0 - k_inf = 0.01 with repeats 0.00 to 0.02 (t = 3.18): the interval includes 0, no decrease shown.
        k = self.k_wall(0.02, 0.51, 0.5)
        self.assertLess(k["k_drop"]["ci95"][0], 0)
        self.assertGreater(k["k_drop"]["ci95"][1], 0)
        self.assertEqual(claims.case_k_decrease(k, 4), FAILS)

    def test_a_decay_longer_than_a_third_of_the_profile_fails(self):
        # ell = 0.4 z_max: the profile spans 2.5 decay lengths, k is still 8 % of its drop above k_inf at the bottom.
        self.assertEqual(claims.case_k_decrease(self.k_wall(0.08, 0.9, 0.5), 4), FAILS)
        self.assertEqual(claims.case_k_decrease(self.k_wall(0.06, 0.9, 0.5), 4), HOLDS)

    def test_half_the_repeats_better_than_a_line_is_not_most(self):
        self.assertEqual(claims.case_k_decrease(self.k_wall(0.02, 0.9, 0.5, better=2), 4), FAILS)
        self.assertEqual(claims.case_k_decrease(self.k_wall(0.02, 0.9, 0.5, better=3), 4), HOLDS)

    def test_unresolved_decay_is_not_resolved(self):
        self.assertEqual(claims.rule_k_decrease([(self.k_wall(0.02, 0.9, 0.5, status="not resolved"), 4)] * 3)[0],
                         UNRESOLVED)


class Trend(unittest.TestCase):
    @staticmethod
    def fit(slope, se):
        return {"slope": {"value": slope, "std_error": se}, "n_points": 4}

    def test_positive_slope_at_three_se_holds(self):
        self.assertEqual(claims.rule_trend(self.fit(3.0, 1.0), +1)[0], HOLDS)

    def test_negative_slope_at_three_se_fails(self):
        self.assertEqual(claims.rule_trend(self.fit(-3.0, 1.0), +1)[0], FAILS)

    def test_slope_below_two_se_is_not_resolved_not_weakly(self):
        self.assertEqual(claims.rule_trend(self.fit(1.5, 1.0), +1)[0], UNRESOLVED)
        self.assertEqual(claims.rule_trend(None, +1)[0], UNRESOLVED)

    def test_an_error_estimated_from_few_points_needs_its_t_quantile(self):
        # Four cases whose scatter set the error (nu = 2): 3 se is inside t(0.975, 2) = 4.30 se, so neither the
        # sign nor its opposite is shown; 5 se is.
        few = self.fit(3.0, 1.0)
        few["slope"]["quantile_95"] = 4.302652729749462
        self.assertEqual(claims.rule_trend(few, +1)[0], UNRESOLVED)
        self.assertEqual(claims.rule_trend(few, -1)[0], UNRESOLVED)
        few["slope"]["value"] = 5.0
        self.assertEqual(claims.rule_trend(few, +1)[0], HOLDS)
        self.assertEqual(claims.rule_trend(few, -1)[0], FAILS)
        # The normal quantile (1.96) never lowers the rule's floor of 2 se.
        normal = self.fit(1.98, 1.0)
        normal["slope"]["quantile_95"] = 1.959963984540054
        self.assertEqual(claims.rule_trend(normal, +1)[0], UNRESOLVED)


def weighted_line(x, y, se, repeats=4):
    """A trend fit as janssen-fit writes it (docs/fit.md "Trends"): the weighted straight line y = c0 + c1 x with
    weights 1/se^2 and the weights' covariance (the errors are right here, so it is not scaled), and quantile_95
    Student's t with the Welch-Satterthwaite degrees of freedom of each coefficient (equal repeats per case)."""
    from scipy import stats
    w = [1 / e ** 2 for e in se]
    s, sx = sum(w), sum(wi * xi for wi, xi in zip(w, x))
    xbar = sx / s
    sxx = sum(wi * (xi - xbar) ** 2 for wi, xi in zip(w, x))
    a_slope = [wi * (xi - xbar) / sxx for wi, xi in zip(w, x)]
    a_int = [wi / s - xbar * a for wi, a in zip(w, a_slope)]

    def coefficient(a):
        value = sum(ai * yi for ai, yi in zip(a, y))
        v = [ai ** 2 * e ** 2 for ai, e in zip(a, se)]
        nu = sum(v) ** 2 / sum(vi ** 2 / (repeats - 1) for vi in v)
        return {"value": value, "std_error": math.sqrt(sum(v)), "quantile_95": float(stats.t.ppf(0.975, nu))}

    return {"intercept": coefficient(a_int), "slope": coefficient(a_slope), "n_points": len(x)}


class Proportional(unittest.TestCase):
    """Janssen's law with a constant k: sigma_sat and lambda proportional to D and to 1/mu_w, lines through the
    origin. The rule tests the intercept's 95 % interval."""
    X = [0.016, 0.024, 0.032, 0.040, 0.048]  # D (m), the paper's diameter series at d = 2 mm
    SE = [15.0, 18.0, 20.0, 25.0, 30.0]      # repeat-level standard errors (Pa)

    def test_proportional_data_holds(self):
        # sigma_sat = 30000 D exactly (Pa, D in m), and scattered by +-1 s.e. around it: the line passes through 0.
        for wiggle in ((0, 0, 0, 0, 0), (1, -1, 1, -1, 1), (-1, 1, -1, 1, -1)):
            y = [3.0e4 * x + w * e for x, e, w in zip(self.X, self.SE, wiggle)]
            verdict, d = claims.rule_proportional(weighted_line(self.X, y, self.SE), min(y))
            self.assertEqual(verdict, HOLDS, d)
            self.assertLess(d["low"], 0.0)
            self.assertGreater(d["high"], 0.0)

    def test_offset_data_fails(self):
        # The paper record's kind: an intercept of 260 Pa, with errors of 15-30 Pa; the slope is positive, so the
        # trend's sign rule holds, and proportionality does not.
        y = [260.0 + 2.0e4 * x for x in self.X]
        fit = weighted_line(self.X, y, self.SE)
        self.assertEqual(claims.rule_trend(fit, +1)[0], HOLDS)
        verdict, d = claims.rule_proportional(fit)
        self.assertEqual(verdict, FAILS)
        self.assertAlmostEqual(d["value"], 260.0, places=6)
        self.assertGreater(d["low"], 0.0)
        # a negative offset fails as well
        self.assertEqual(claims.rule_proportional(weighted_line(self.X, [-260.0 + 4.0e4 * x for x in self.X],
                                                                self.SE))[0], FAILS)

    def test_one_point_or_no_error_is_not_resolved(self):
        self.assertEqual(claims.rule_proportional(None)[0], UNRESOLVED)  # one case: no line (trends_not_fitted)
        self.assertEqual(claims.rule_proportional({"n_points": 1})[0], UNRESOLVED)
        no_error = {"intercept": {"value": 260.0, "std_error": None, "quantile_95": None}, "n_points": 2}
        self.assertEqual(claims.rule_proportional(no_error)[0], UNRESOLVED)
        zero_error = {"intercept": {"value": 260.0, "std_error": 0.0, "quantile_95": 4.3}, "n_points": 2}
        self.assertEqual(claims.rule_proportional(zero_error)[0], UNRESOLVED)

    def test_the_interval_uses_the_quantile(self):
        # 260 +- 40 Pa is 6.5 s.e. from 0: excluded at t = 4.3 (two cases of two repeats), not at t = 12.7.
        fit = {"intercept": {"value": 260.0, "std_error": 40.0, "quantile_95": 4.3}, "n_points": 2}
        self.assertEqual(claims.rule_proportional(fit)[0], FAILS)
        fit["intercept"]["quantile_95"] = 12.7
        self.assertEqual(claims.rule_proportional(fit)[0], HOLDS)

    def test_an_interval_as_wide_as_the_data_is_not_resolved(self):
        # The ci profile's kind: two cases, c0 = 0 +- 1400 Pa at t = 4.3 beside stresses of 600-1200 Pa: the
        # interval holds 0 and lines whose intercept is the whole of the smallest case's stress.
        fit = {"intercept": {"value": 0.0, "std_error": 1400.0, "quantile_95": 4.3}, "n_points": 2}
        self.assertEqual(claims.rule_proportional(fit, 600.0)[0], UNRESOLVED)
        self.assertEqual(claims.rule_proportional(fit)[0], HOLDS)  # without the data's scale, the interval alone
        tight = {"intercept": {"value": 5.0, "std_error": 10.0, "quantile_95": 4.3}, "n_points": 5}
        self.assertEqual(claims.rule_proportional(tight, 600.0)[0], HOLDS)
        offset = {"intercept": {"value": 5000.0, "std_error": 1000.0, "quantile_95": 4.3}, "n_points": 5}
        self.assertEqual(claims.rule_proportional(offset, 600.0)[0], FAILS)  # excluding 0 fails, however wide

    def test_sentence_names_what_a_nonzero_intercept_means(self):
        c = "$c_0={}$260 \\pm 20~Pa"
        text = claims.proportional_sentence([("$\\sigma_\\mathrm{sat}$ against $D$", FAILS, c, +1),
                                             ("$\\sigma_\\mathrm{sat}$ against $1/\\mu$", HOLDS, "$c_0={}$5 \\pm 9~Pa", +1),
                                             ("$\\lambda$ against $D$", FAILS, "$c_0={}$10.4 \\pm 0.8~$d$", +1),
                                             ("$\\lambda$ against $1/\\mu$", UNRESOLVED, "not resolved", -1)])
        self.assertIn("Of the 4 lines, 2 do not pass through it", text)
        self.assertIn("tab:scalings", text)
        self.assertNotIn("\r", text)  # a "\ref" in a plain string was a carriage return
        self.assertIn("grow along the line", text)
        self.assertIn("do not share one $k$", text)
        self.assertIn("passes through the origin within its 95", text)
        self.assertIn("is not resolved", text)
        held = claims.proportional_sentence([("x", HOLDS, "c", +1)] * 4)
        self.assertNotIn("do not share", held)
        self.assertNotIn("not pass", held)
        negative = claims.proportional_sentence([("x", FAILS, "c", -1)])
        self.assertIn("fall along the line", negative)

    # The paper record's ten lines (session 29): every one misses the origin, the preferred model's lambda(D) alone
    # below it. (what, verdict, intercept with its interval, sign, c0, value, quantity)
    PAPER = [(w, FAILS, f"{c0}, 95 % interval [{v - 1:g}, {v + 1:g}]", 1 if v > 0 else -1, c0, v, q)
             for w, c0, v, q in (("Janssen's S against D", "c0 = 260 +- 20 Pa", 260.0, "sat"),
                                 ("the preferred model's S against D", "c0 = 356.0 +- 8.2 Pa", 356.0, "sat"),
                                 ("the measured plateau against D", "c0 = 360.6 +- 7.9 Pa", 360.6, "sat"),
                                 ("Janssen's S against 1/mu", "c0 = 643 +- 22 Pa", 643.0, "sat"),
                                 ("the preferred model's S against 1/mu", "c0 = 661 +- 15 Pa", 661.0, "sat"),
                                 ("the measured plateau against 1/mu", "c0 = 657 +- 15 Pa", 657.0, "sat"),
                                 ("Janssen's L against D", "c0 = 10.44 +- 0.76 d", 10.44, "lambda"),
                                 ("the preferred model's L against D", "c0 = -3.37 +- 0.67 d", -3.37, "lambda"),
                                 ("Janssen's L against 1/mu", "c0 = 23.83 +- 0.75 d", 23.83, "lambda"),
                                 ("the preferred model's L against 1/mu", "c0 = 11.49 +- 0.37 d", 11.49, "lambda"))]

    def test_the_intercepts_are_summed_up_not_listed(self):
        # The Results listed all ten intercepts with their intervals beside Table 4, which gives them: the sentence
        # now gives each quantity's range, the one of the other sign, and points to the table.
        text = claims.proportional_sentence(self.PAPER)
        self.assertIn("None of the 10 lines passes through it", text)
        self.assertIn("tab:scalings", text)
        self.assertIn("lie between c0 = 260 +- 20 Pa (Janssen's S against D) and c0 = 661 +- 15 Pa", text)
        self.assertIn("between c0 = -3.37 +- 0.67 d (the preferred model's L against D) and c0 = 23.83", text)
        self.assertIn("all positive but that of the preferred model's L against D", text)
        for middle in ("356.0", "360.6", "643", "657", "10.44", "11.49", "interval ["):
            self.assertNotIn(middle, text)  # neither the inner intercepts nor any interval: Table 4 gives them
        self.assertIn("change along the line", text)

    def test_one_sign_has_no_odd_one_out(self):
        same = [r for r in self.PAPER if r[3] > 0]
        text = claims.proportional_sentence(same)
        self.assertNotIn("all positive but", text)
        self.assertIn("None of the 9 lines", text)
        self.assertIn("grow along the line", text)


class SlopeSizes(unittest.TestCase):
    """A sigma_sat trend whose estimates agree in sign but not in size says so (slope_sizes_text)."""

    @staticmethod
    def fit(v, se, q=4.30):
        return {"slope": {"value": v, "std_error": se, "quantile_95": q}, "n_points": 4}

    def test_the_quick_records_slopes_differ(self):
        # Janssen 88 +- 12, preferred 33.6 +- 3.5, plateau 16.3 +- 8.8 Pa per d: Janssen against the plateau is
        # the pair furthest apart (71.7 / 14.9 = 4.8 s.e. > 4.30).
        text = claims.slope_sizes_text({"janssen": self.fit(88.0, 12.0), "preferred": self.fit(33.6, 3.5),
                                        "plateau": self.fit(16.3, 8.8)})
        self.assertTrue(text.startswith("Janssen's slope is 5.4 times the measured plateau's"), text)
        self.assertIn("not the size", text)

    def test_slopes_within_their_errors_say_nothing(self):
        self.assertEqual(claims.slope_sizes_text({"janssen": self.fit(88.0, 12.0), "preferred": self.fit(60.0, 10.0),
                                                  "plateau": None}), "")
        self.assertEqual(claims.slope_sizes_text({"janssen": self.fit(88.0, 12.0)}), "")
        # the threshold is the larger quantile: 4.8 s.e. apart is not enough at t = 12.7
        self.assertEqual(claims.slope_sizes_text({"janssen": self.fit(88.0, 12.0), "plateau": self.fit(16.3, 8.8, 12.7)}),
                         "")


def repeat_summary(values):
    """(mean, sd/sqrt(n)) of a case's repeats, as janssen-fit's case summary S."""
    n = len(values)
    m = sum(values) / n
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1) / n)


def correlated_study(shared_sd=20.0, own_sd=1.0, slope_a=40.0, slope_b=37.0, seed=5):
    """Four cases (x = 16..28 d) of four repeats in which Janssen's and the preferred model's sigma_sat share each
    fill's noise (shared_sd: a fill that packs looser raises both) on top of their own (own_sd): the two estimates'
    lines, and the line of their paired difference a_i - b_i per repeat, each as janssen-fit fits them
    (weighted_line, weights 1/se^2 from the repeats)."""
    import random
    rng = random.Random(seed)
    x = [16.0, 20.0, 24.0, 28.0]
    a, b, d = [], [], []
    for xi in x:
        shared = [rng.gauss(0.0, shared_sd) for _ in range(4)]
        ar = [slope_a * xi + s + rng.gauss(0.0, own_sd) for s in shared]
        br = [slope_b * xi + s + rng.gauss(0.0, own_sd) for s in shared]
        a.append(repeat_summary(ar))
        b.append(repeat_summary(br))
        d.append(repeat_summary([u - v for u, v in zip(ar, br)]))
    return tuple(weighted_line(x, [m for m, _ in s], [e for _, e in s]) for s in (a, b, d))


class PairedSlopeSizes(unittest.TestCase):
    """slope_sizes_text with the paired differences' lines (docs/fit.md "Paired differences"): the pair's own error
    where the study has it, the independent one only without."""

    @staticmethod
    def fit(v, se, q=4.30, cases=None):
        f = {"slope": {"value": v, "std_error": se, "quantile_95": q}, "n_points": 4}
        if cases is not None:
            f["cases"] = list(cases)
        return f

    def test_the_paired_rule_finds_a_difference_of_correlated_estimates_the_independent_rule_misses(self):
        fa, fb, fd = correlated_study()
        # the slopes 40 and 37 Pa per d, each with an error of about 1.7 from the shared noise: independent, the
        # difference is about 1 s.e.; paired, the shared noise cancels and it is many.
        independent = abs(fa["slope"]["value"] - fb["slope"]["value"]) / math.hypot(fa["slope"]["std_error"],
                                                                                  fb["slope"]["std_error"])
        self.assertLess(independent, 2.0)
        self.assertLess(fd["slope"]["std_error"], 0.2 * math.hypot(fa["slope"]["std_error"], fb["slope"]["std_error"]))
        self.assertAlmostEqual(fd["slope"]["value"], fa["slope"]["value"] - fb["slope"]["value"], delta=0.5)
        fits = {"janssen": fa, "preferred": fb}
        self.assertEqual(claims.slope_sizes_text(fits), "")  # no paired line: the independent rule, which misses it
        text = claims.slope_sizes_text(fits, paired={("janssen", "preferred"): fd})
        self.assertTrue(text.startswith("Janssen's slope is 1.1 times the preferred model's (their difference "), text)
        self.assertIn("s.e., paired by repeat): the verdict is on the sign, not the size", text)
        z = abs(fd["slope"]["value"]) / fd["slope"]["std_error"]
        self.assertGreater(z, max(2.0, fd["slope"]["quantile_95"]))

    def test_a_paired_slope_inside_its_interval_reports_none(self):
        # 88 +- 3 against 60 +- 3: 6.6 s.e. apart taken as independent (> 4.30); the paired difference, 28 +- 8
        # (estimates that correlate negatively), is 3.5 s.e. (< 4.30): no difference shown.
        fits = {"janssen": self.fit(88.0, 3.0), "preferred": self.fit(60.0, 3.0)}
        self.assertIn("errors taken as independent", claims.slope_sizes_text(fits))
        self.assertEqual(claims.slope_sizes_text(fits, paired={("janssen", "preferred"): self.fit(28.0, 8.0)}), "")
        # the paired line's own quantile is the threshold: 28 +- 5 is 5.6 s.e., beyond t = 4.30, inside t = 12.7
        self.assertIn("paired by repeat",
                      claims.slope_sizes_text(fits, paired={("janssen", "preferred"): self.fit(28.0, 5.0)}))
        self.assertEqual(claims.slope_sizes_text(fits, paired={("janssen", "preferred"): self.fit(28.0, 5.0, 12.7)}), "")

    def test_without_paired_lines_the_independent_rule_stands(self):
        fits = {"janssen": self.fit(88.0, 12.0), "preferred": self.fit(33.6, 3.5), "plateau": self.fit(16.3, 8.8)}
        old = claims.slope_sizes_text(fits)
        self.assertTrue(old.startswith("Janssen's slope is 5.4 times the measured plateau's (their difference 4.8 s.e., "
                                       "errors taken as independent)"), old)
        # an older study.json: paired_fits finds no paired relation and gives None for every pair
        self.assertEqual(claims.slope_sizes_text(fits, paired={("janssen", "preferred"): None,
                                                               ("janssen", "plateau"): None,
                                                               ("preferred", "plateau"): None}), old)
        # a paired line over other cases than the estimates' lines is not their difference: the independent rule
        fits = {"janssen": self.fit(88.0, 3.0, cases="ABCD"), "preferred": self.fit(60.0, 3.0, cases="ABCD")}
        self.assertIn("errors taken as independent",
                      claims.slope_sizes_text(fits, paired={("janssen", "preferred"): self.fit(28.0, 8.0, cases="ABC")}))
        self.assertEqual(claims.slope_sizes_text(fits, paired={("janssen", "preferred"): self.fit(28.0, 8.0, cases="DCBA")}),
                         "")

    def test_the_ratio_is_the_estimates_own_slopes(self):
        # paired slope 20 +- 2 (10 s.e.); the own slopes 90 and 60: "1.5 times", not anything of the paired line
        text = claims.slope_sizes_text({"janssen": self.fit(90.0, 3.0), "preferred": self.fit(60.0, 3.0)},
                                       paired={("janssen", "preferred"): self.fit(20.0, 2.0)})
        self.assertTrue(text.startswith("Janssen's slope is 1.5 times the preferred model's (their difference 10 s.e., "
                                        "paired by repeat)"), text)

    def test_paired_fits_reads_the_pairs_lines_of_the_estimates_series(self):
        def entry(relation, group, slope, n=4):
            return {"source": "bottom", "relation": relation, "group": group,
                    "fit": {"slope": {"value": slope, "std_error": 1.0, "quantile_95": 4.3}, "n_points": n}}
        study = {"trends": [entry("saturation_stress_vs_diameter", "0.3", 88.0),
                            entry("preferred_saturation_stress_vs_diameter", "0.3", 60.0),
                            entry("plateau_stress_vs_diameter", "0.3", 50.0),
                            entry("saturation_stress_vs_diameter", "0.5", 70.0, 2),
                            entry("saturation_stress_janssen_minus_preferred_vs_diameter", "0.5", -1.0, 2),
                            entry("saturation_stress_janssen_minus_preferred_vs_diameter", "0.3", 28.0),
                            entry("saturation_stress_preferred_minus_plateau_vs_diameter", "0.3", 10.0),
                            dict(entry("saturation_stress_janssen_minus_plateau_vs_diameter", "0.3", 38.0),
                                 source="profile")]}
        relations = {"janssen": "saturation_stress_vs_diameter", "preferred": "preferred_saturation_stress_vs_diameter",
                     "plateau": "plateau_stress_vs_diameter"}
        paired = claims.paired_fits(study, relations, claims.SAT_ESTIMATES)
        self.assertEqual(set(paired), {("janssen", "preferred"), ("janssen", "plateau"), ("preferred", "plateau")})
        self.assertEqual(paired[("janssen", "preferred")]["slope"]["value"], 28.0)  # the series of the most cases
        self.assertIsNone(paired[("janssen", "plateau")])  # the bottom data's only
        self.assertEqual(paired[("preferred", "plateau")]["slope"]["value"], 10.0)
        self.assertEqual(claims.paired_relation("preferred_lambda_vs_inverse_wall_friction", "janssen", "preferred"),
                         "lambda_janssen_minus_preferred_vs_inverse_wall_friction")
        self.assertEqual(claims.paired_relation("plateau_stress_vs_diameter", "preferred", "plateau"),
                         "saturation_stress_preferred_minus_plateau_vs_diameter")
        self.assertEqual(claims.paired_fits({"trends": study["trends"][:3]}, relations, claims.SAT_ESTIMATES),
                         {("janssen", "preferred"): None, ("janssen", "plateau"): None, ("preferred", "plateau"): None})


class OvershootCounts(unittest.TestCase):
    """The Results' overshoot clause: each count with the largest ratio of its own cases (the quick record quoted
    D6's 1.161 +- 0.055, not resolved, beside "detected in 4")."""

    @staticmethod
    def am(state, value, se=0.03):
        return {"overshoot": state, "max_apparent_over_fill_mass": {"value": value, "std_error": se, "n": 3,
                                                                    "status": "ok"}}

    def test_each_count_has_its_own_largest(self):
        over = [("D6", self.am("not resolved", 1.161, 0.055)), ("D8", self.am("detected", 1.106)),
                ("D8_mu0.25", self.am("detected", 1.135)), ("D8_mu0.4", self.am("not resolved", 1.052))]
        text = claims.overshoot_counts_text(over, 4)
        detected, unresolved = text.split(" and not resolved in ")
        self.assertIn("detected in 2 of 4 cylinder cases", detected)
        self.assertIn("D8\\_mu0.25", detected)
        self.assertNotIn("D6", detected)
        self.assertTrue(unresolved.startswith("2 (largest "), unresolved)
        self.assertIn("1.161", unresolved)
        self.assertIn("D6", unresolved)

    def test_an_empty_group_quotes_nothing(self):
        text = claims.overshoot_counts_text([("D8", self.am("not detected", 0.98))], 1)
        self.assertEqual(text, "detected in 0 of 1 cylinder cases and not resolved in 0")


class ProportionalEstimates(unittest.TestCase):
    """Janssen's scaling of sigma_sat judged on its three estimates, as its trend is (rule_proportional_estimates).
    The quick record's kind: Janssen's extrapolated sigma_sat(D) has c0 = 150 +- 108 Pa (t = 4.30: its interval
    holds 0), the preferred model's c0 = 299 +- 36 Pa and the plateau's 405 +- 62 Pa exclude 0."""

    @staticmethod
    def fit(c0, se, q=4.30):
        return {"intercept": {"value": c0, "std_error": se, "quantile_95": q}, "n_points": 4}

    def test_one_estimate_off_the_origin_makes_the_scaling_fail(self):
        fits = {"janssen": self.fit(150.0, 108.0), "preferred": self.fit(299.0, 36.0), "plateau": self.fit(405.0, 62.0)}
        smallest = {"janssen": 716.0, "preferred": 503.0, "plateau": 502.0}
        verdict, d = claims.rule_proportional_estimates(fits, smallest)
        self.assertEqual(verdict, FAILS)
        self.assertEqual(d["per_estimate"]["janssen"]["verdict"], HOLDS)  # Janssen's alone would have held
        self.assertEqual(d["per_estimate"]["preferred"]["verdict"], FAILS)
        self.assertFalse(d["same"])
        self.assertIn("depends on the estimate", claims.trend_estimates_text(d))

    def test_all_through_the_origin_hold_and_a_missing_line_is_left_out(self):
        fits = {"janssen": self.fit(5.0, 10.0), "preferred": self.fit(-3.0, 8.0), "plateau": None}
        verdict, d = claims.rule_proportional_estimates(fits, {"janssen": 700.0, "preferred": 500.0})
        self.assertEqual(verdict, HOLDS)
        self.assertEqual(d["left_out"], ["plateau"])
        # an estimate whose interval is as wide as its data is not resolved, and so is the scaling
        fits["preferred"] = self.fit(0.0, 200.0)
        self.assertEqual(claims.rule_proportional_estimates(fits, {"janssen": 700.0, "preferred": 500.0})[0],
                         UNRESOLVED)
        self.assertEqual(claims.rule_proportional_estimates({"janssen": None}, {})[0], UNRESOLVED)

    def test_the_rule_text_says_what_the_code_compares(self):
        # rule_proportional compares the half-width q*se with the smallest case's value, not the full interval.
        self.assertIn("half-width", claims.RULES["proportional"])
        self.assertIn("$\\sigma_\\mathrm{sat}$ on its three", claims.RULES["proportional"])
        self.assertIn("$\\lambda$ on its two", claims.RULES["proportional"])
        fit = {"intercept": {"value": 0.0, "std_error": 100.0, "quantile_95": 4.0}, "n_points": 4}
        self.assertEqual(claims.rule_proportional(fit, 500.0)[0], HOLDS)   # full width 800 > 500, half 400 < 500
        self.assertEqual(claims.rule_proportional(fit, 400.0)[0], UNRESOLVED)


class TrendEstimates(unittest.TestCase):
    """A saturation-stress trend judged on Janssen's sigma_sat, the preferred model's and the measured plateau."""

    @staticmethod
    def fit(slope, se=1.0):
        return {"slope": {"value": slope, "std_error": se}, "n_points": 4}

    def test_three_estimates_that_agree_hold_and_say_so(self):
        verdict, d = claims.rule_trend_estimates(
            {"janssen": self.fit(6.0), "preferred": self.fit(4.0), "plateau": self.fit(3.5)}, +1)
        self.assertEqual(verdict, HOLDS)
        self.assertTrue(d["same"])
        self.assertEqual(claims.trend_estimates_text(d), "the verdict is the same for all three estimates")

    def test_one_estimate_of_the_wrong_sign_fails_the_claim(self):
        # Janssen's and the preferred model's slopes hold at 6 and 4 s.e.; the plateau's is -5 s.e.
        verdict, d = claims.rule_trend_estimates(
            {"janssen": self.fit(6.0), "preferred": self.fit(4.0), "plateau": self.fit(-5.0)}, +1)
        self.assertEqual(verdict, FAILS)
        self.assertFalse(d["same"])
        self.assertEqual(d["per_estimate"]["plateau"]["verdict"], FAILS)
        text = claims.trend_estimates_text(d)
        self.assertIn("depends on the estimate", text)
        self.assertIn("measured plateau: does not hold", text)
        self.assertIn("Janssen: holds", text)

    def test_an_estimate_without_a_trend_is_left_out(self):
        # The plateau resolved in too few cases for a line (study.json trends_not_fitted): the other two decide.
        verdict, d = claims.rule_trend_estimates({"janssen": self.fit(6.0), "preferred": self.fit(4.0), "plateau": None}, +1)
        self.assertEqual(verdict, HOLDS)
        self.assertFalse(d["same"])
        self.assertEqual(d["left_out"], ["plateau"])
        text = claims.trend_estimates_text(d)
        self.assertIn("the same for the estimates with a fitted trend, Janssen and preferred model", text)
        self.assertNotIn("(", text)  # given in brackets by the Discussion: no brackets of its own
        self.assertIn("no trend fitted: measured plateau", text)
        self.assertNotIn("depends", text)

    def test_a_fitted_slope_inside_its_interval_leaves_the_claim_not_resolved(self):
        verdict, d = claims.rule_trend_estimates(
            {"janssen": self.fit(6.0), "preferred": self.fit(1.5), "plateau": self.fit(4.0)}, +1)
        self.assertEqual(verdict, UNRESOLVED)
        self.assertFalse(d["same"])

    def test_no_estimate_fitted_is_not_resolved(self):
        self.assertEqual(claims.rule_trend_estimates({"janssen": None, "preferred": None, "plateau": None}, +1)[0],
                         UNRESOLVED)

    def test_three_slopes_of_the_wrong_sign_fail_alike(self):
        verdict, d = claims.rule_trend_estimates(
            {"janssen": self.fit(-6.0), "preferred": self.fit(-4.0), "plateau": self.fit(-3.0)}, +1)
        self.assertEqual(verdict, FAILS)
        self.assertTrue(d["same"])


class LambdaEstimates(unittest.TestCase):
    """The Janssen length's trends and scalings judged on its two estimates, Janssen's lambda and the AICc-preferred
    model's (its exponential's decay length, summary/bottom/preferred_lambda_m), combined as sigma_sat's three are
    (rule_trend_estimates, rule_proportional_estimates with LAMBDA_ESTIMATES)."""

    @staticmethod
    def fit(slope, se=1.0, q=4.30, c0=0.0, c0_se=1.0):
        return {"slope": {"value": slope, "std_error": se, "quantile_95": q},
                "intercept": {"value": c0, "std_error": c0_se, "quantile_95": q}, "n_points": 4}

    def test_both_estimates_holding_hold_and_say_so(self):
        verdict, d = claims.rule_trend_estimates({"janssen": self.fit(6.0), "preferred": self.fit(5.0)}, +1,
                                                 claims.LAMBDA_ESTIMATES)
        self.assertEqual(verdict, HOLDS)
        self.assertTrue(d["same"])  # two of two: with the three of sigma_sat it would read "plateau left out"
        self.assertEqual(d["left_out"], [])
        self.assertEqual(claims.trend_estimates_text(d), "the verdict is the same for both estimates")
        # a plateau handed in is no estimate of lambda: it neither votes nor counts as left out
        verdict, d = claims.rule_trend_estimates({"janssen": self.fit(6.0), "preferred": self.fit(5.0),
                                                  "plateau": self.fit(-9.0)}, +1, claims.LAMBDA_ESTIMATES)
        self.assertEqual(verdict, HOLDS)
        self.assertNotIn("plateau", d["per_estimate"])

    def test_a_preferred_slope_of_the_wrong_sign_fails_though_janssens_holds(self):
        # Janssen's lambda grows with D at 6 s.e. (> 4.30), the preferred model's falls at 5 s.e.
        fits = {"janssen": self.fit(6.0), "preferred": self.fit(-5.0)}
        self.assertEqual(claims.rule_trend(fits["janssen"], +1)[0], HOLDS)  # Janssen's alone held
        verdict, d = claims.rule_trend_estimates(fits, +1, claims.LAMBDA_ESTIMATES)
        self.assertEqual(verdict, FAILS)
        self.assertEqual(d["per_estimate"]["preferred"]["verdict"], FAILS)
        text = claims.trend_estimates_text(d)
        self.assertIn("depends on the estimate", text)
        self.assertIn("Janssen: holds", text)
        self.assertIn("preferred model: does not hold", text)
        self.assertNotIn("(", text)  # given in brackets by the Discussion: no brackets of its own
        self.assertNotIn("plateau", text)
        # inside its interval (-3 s.e. against 4.30) it does not fail the claim, it leaves it not resolved
        self.assertEqual(claims.rule_trend_estimates({"janssen": self.fit(6.0), "preferred": self.fit(-3.0)}, +1,
                                                     claims.LAMBDA_ESTIMATES)[0], UNRESOLVED)

    def test_one_fitted_estimate_inside_its_interval_is_not_resolved(self):
        # The preferred model's lambda not resolved in enough cases for a line (trends_not_fitted); Janssen's slope
        # at 3 s.e. is inside its 95 % interval (t = 4.30).
        verdict, d = claims.rule_trend_estimates({"janssen": self.fit(3.0), "preferred": None}, +1,
                                                 claims.LAMBDA_ESTIMATES)
        self.assertEqual(verdict, UNRESOLVED)
        self.assertEqual(d["left_out"], ["preferred"])
        self.assertFalse(d["same"])
        self.assertIn("no trend fitted: preferred model", claims.trend_estimates_text(d))
        # the one fitted estimate beyond its interval decides alone (as a missing plateau leaves sigma_sat's)
        self.assertEqual(claims.rule_trend_estimates({"janssen": self.fit(6.0), "preferred": None}, +1,
                                                     claims.LAMBDA_ESTIMATES)[0], HOLDS)
        self.assertEqual(claims.rule_trend_estimates({"janssen": None, "preferred": None}, +1,
                                                     claims.LAMBDA_ESTIMATES)[0], UNRESOLVED)

    def test_the_scaling_fails_where_the_preferred_line_misses_the_origin(self):
        # Janssen's lambda(D): c0 = 3 +- 2 d (interval holds 0 at t = 4.30); the preferred model's: 8 +- 1 d.
        fits = {"janssen": self.fit(2.9, 0.2, c0=3.0, c0_se=2.0), "preferred": self.fit(2.1, 0.2, c0=8.0, c0_se=1.0)}
        smallest = {"janssen": 40.0, "preferred": 30.0}
        self.assertEqual(claims.rule_proportional(fits["janssen"], smallest["janssen"])[0], HOLDS)
        verdict, d = claims.rule_proportional_estimates(fits, smallest, claims.LAMBDA_ESTIMATES)
        self.assertEqual(verdict, FAILS)
        self.assertEqual(d["per_estimate"]["janssen"]["verdict"], HOLDS)
        self.assertEqual(d["per_estimate"]["preferred"]["verdict"], FAILS)
        # both through the origin: holds
        fits["preferred"] = self.fit(2.1, 0.2, c0=1.0, c0_se=1.0)
        verdict, d = claims.rule_proportional_estimates(fits, smallest, claims.LAMBDA_ESTIMATES)
        self.assertEqual(verdict, HOLDS)
        self.assertEqual(claims.trend_estimates_text(d), "the verdict is the same for both estimates")

    def test_the_slope_sizes_note_compares_lambdas_estimates(self):
        # Janssen's 2.9 +- 0.1 against the preferred model's 2.0 +- 0.1 per d: 6.4 s.e. apart (> 4.30)
        text = claims.slope_sizes_text({"janssen": self.fit(2.9, 0.1), "preferred": self.fit(2.0, 0.1)},
                                       claims.LAMBDA_ESTIMATES)
        self.assertTrue(text.startswith("Janssen's slope is 1.5 times the preferred model's"), text)  # 1.45
        # a plateau's slope is no estimate of lambda's and is not compared
        self.assertEqual(claims.slope_sizes_text({"janssen": self.fit(2.9, 0.1), "preferred": self.fit(2.85, 0.1),
                                                  "plateau": self.fit(0.5, 0.1)}, claims.LAMBDA_ESTIMATES), "")


def estimates(preferred="modified_hydrostatic", janssen=None, pref=None, resolved=True, gain_upper=0.005):
    """A case summary's saturation_estimates (docs/fit.md "The measured plateau") from the repeats' values of
    sigma_sat / plateau - 1."""
    plateau = {"value": 1050.0 if resolved else None, "status": "ok" if resolved else "not resolved",
               "resolved": resolved, "gain_threshold": 0.02, "gain_upper": gain_upper}
    unresolved = {"value": None, "status": "not resolved"}
    return {"preferred_model": preferred, "plateau_stress_Pa": plateau,
            "janssen_over_plateau": summary(janssen) if resolved and janssen else unresolved,
            "preferred_over_plateau": summary(pref) if resolved and pref else unresolved}


class SaturationEstimatesClause(unittest.TestCase):
    """The abstract's short form: the preferred model and how far the two fits lie from the plateau, without the
    values the Results give (the abstract repeated the Results' whole sentence)."""
    base = estimates(janssen=[0.14, 0.15, 0.16, 0.15], pref=[0.010, 0.012, 0.014, 0.012])

    def test_states_the_comparison_without_the_results_values(self):
        text = claims.saturation_estimates_clause(self.base)
        self.assertIn(r"prefers the \BaseBottomPreferred{} model", text)
        self.assertIn(r"Janssen's $\sigma_\mathrm{sat}$ lies \ensuremath{15.00 \pm 0.41}\,\% above it", text)
        self.assertIn(r"the preferred model's lies \ensuremath{1.200 \pm 0.082}\,\% above it", text)
        for results in (r"\BaseBottomPreferredSatStressPM", r"\BasePlateauStressPM", "furthest", "texttt"):
            self.assertNotIn(results, text)
        self.assertLess(len(text), len(claims.saturation_estimates_sentence(self.base, [("D20", self.base)])) * 0.8)

    def test_janssen_preferred_and_plateau_not_resolved(self):
        text = claims.saturation_estimates_clause(estimates(preferred="janssen", resolved=False))
        self.assertIn("Janssen's model itself", text)
        self.assertIn("plateau is not resolved", text)
        self.assertNotIn("preferred model's", text)


class SaturationEstimatesSentence(unittest.TestCase):
    # The paper record's shape: Janssen 15 % above the plateau in the base case, 19 % in D24; the preferred
    # (hydrostatic-top) model's within about 1 %.
    base = estimates(janssen=[0.14, 0.15, 0.16, 0.15], pref=[0.010, 0.012, 0.014, 0.012])
    d24 = estimates(janssen=[0.18, 0.19, 0.20, 0.19], pref=[0.03, 0.03, 0.032, 0.028])

    def test_the_base_case_gives_all_three_and_how_far_apart(self):
        text = claims.saturation_estimates_sentence(self.base, [("D20", self.base), ("D24", self.d24)])
        self.assertIn(r"\BaseBottomPreferred{}", text)
        self.assertIn(r"\BaseBottomPreferredSatStressPM{}~Pa", text)
        self.assertIn(r"\BasePlateauStressPM{}~Pa", text)
        self.assertIn(r"Janssen's $\sigma_\mathrm{sat}$ lies \ensuremath{15.00 \pm 0.41}\,\% above it", text)
        self.assertIn(r"the preferred model's lies \ensuremath{1.200 \pm 0.082}\,\% above it", text)
        self.assertIn(r"(of the 2 of 2 cases that resolve their plateau)", text)
        self.assertIn(r"furthest from the measured plateau in \texttt{D24}, \ensuremath{19.00 \pm 0.41}\,\% above it", text)
        self.assertNotIn("nan", text)

    def test_a_difference_whose_interval_reaches_zero_is_not_told_apart(self):
        base = estimates(janssen=[0.14, 0.15, 0.16, 0.15], pref=[0.02, -0.01, 0.015, -0.02])
        text = claims.saturation_estimates_sentence(base, [("D20", base)])
        self.assertIn("the preferred model's is not told apart from it", text)
        self.assertIn("measured plateau in \\texttt{D20}", text)
        self.assertIn("(the only case)", text)

    def test_a_plateau_not_resolved_is_said_to_be_and_not_compared(self):
        base = estimates(resolved=False, gain_upper=0.031)
        text = claims.saturation_estimates_sentence(base, [("D20", base), ("D24", self.d24)])
        self.assertIn("measured plateau (its mean stress over the last third of the fill) is not resolved", text)
        self.assertIn("2\\,\\% or more", text)
        self.assertNotIn(r"\BasePlateauStressPM", text)
        self.assertNotIn("above it", text.split(";")[1])  # the base case's own clause compares nothing
        self.assertIn("(the only one of the 2 cases that resolves its plateau)", text)

    def test_janssen_preferred_names_no_second_model(self):
        base = estimates(preferred="janssen", janssen=[0.01, 0.02, 0.0, 0.01], pref=[0.01, 0.02, 0.0, 0.01])
        text = claims.saturation_estimates_sentence(base, [("D20", base)])
        self.assertIn("prefers Janssen's model itself", text)
        self.assertNotIn("preferred model's", text)

    def test_no_case_resolving_its_plateau_says_so(self):
        base = estimates(resolved=False)
        text = claims.saturation_estimates_sentence(base, [("D6", base), ("D8", base)])
        self.assertIn("none of the 2 cases resolves its plateau", text)

    def test_one_repeat_is_said_to_be_one(self):
        base = estimates(janssen=[0.15], pref=[0.01])
        text = claims.saturation_estimates_sentence(base, [("D20", base)])
        self.assertIn("lies 15\\,\\% above it (one repeat)", text)

    def test_one_repeat_puts_no_bracket_after_its_own(self):
        # The ci profile at repeats 1 read "in D6 deep, 94 % above it (one repeat) (the only one of the 4 cases that
        # resolves its plateau)": one bracket now, "(one repeat; the only one ...)".
        base = estimates(janssen=[0.94], pref=[0.01])
        off = estimates(resolved=False)
        text = claims.saturation_estimates_sentence(off, [("D6", off), ("D6_deep", base)])
        self.assertIn("94\\,\\% above it (one repeat; the only one of the 2 cases that resolves its plateau)", text)
        self.assertIsNone(two_brackets_in_a_row(text, {}), text)
        # and with repeats it is as it was
        two = claims.saturation_estimates_sentence(self.base, [("D20", self.base), ("D24", self.d24)])
        self.assertIn("above it (of the 2 of 2 cases that resolve their plateau)", two)


class TrendNotFitted(unittest.TestCase):
    def test_the_cases_left_out_are_named_with_their_reason(self):
        # A diameter series of two cases, one of whose lambda is not resolved: janssen-fit fits no line and lists
        # the series under trends_not_fitted (docs/fit.md "Trends"); the claim's text names the case and why.
        study = {"trends": [], "trends_not_fitted": [
            {"source": "bottom", "relation": "lambda_vs_diameter", "group": "0.3",
             "fit": {"cases": ["D8"], "n_points": 1,
                     "cases_left_out": [{"case": "D6_mu0.3", "reason": "not resolved"}]}}]}
        text = claims.not_fitted_text(study, "lambda_vs_diameter")
        self.assertIn("D6\\_mu0.3 not resolved", text)
        self.assertIn("1 case(s) with repeat errors", text)
        self.assertIn("fewer than two cases", claims.not_fitted_text({"trends": []}, "lambda_vs_diameter"))


def force_bands(per_repeat, depth_tops, count=28000):
    """Interior depth bands of the base case's repeats: per_repeat[r][k] the fraction below the mean force of
    band k (deepest first) in repeat r; depth_tops[k] its shallowest depth below the surface (m)."""
    return [[{"fraction": f, "count": count, "depth_top_m": z} for f, z in zip(fractions, depth_tops)]
            for fractions in per_repeat]


# Four bands as the paper profile's base case has them: 2 d below the surface down to 2 d above the floor.
DEPTH_TOPS = (0.19, 0.127, 0.066, 0.004)
HYDROSTATIC_UPPER = 0.063  # the top band (from 0.004 m) reaches into the hydrostatic region, the others do not


class ContactForces(unittest.TestCase):
    def test_bands_beyond_the_hydrostatic_depth_alone_decide(self):
        # The three deep bands agree to 0.005 in every repeat; the top band, which reaches into the hydrostatic
        # region, differs by 0.08. Beyond the hydrostatic depth the distribution is the same: holds.
        data = force_bands([(0.580, 0.582, 0.577, 0.66), (0.581, 0.581, 0.578, 0.66),
                            (0.580, 0.582, 0.578, 0.66), (0.579, 0.577, 0.580, 0.66)], DEPTH_TOPS)
        verdict, d = claims.rule_contact_forces(data, HYDROSTATIC_UPPER)
        self.assertEqual(verdict, HOLDS)
        self.assertEqual(d["bands_beyond"], 3)
        self.assertAlmostEqual(d["above"], 0.66)
        # With no hydrostatic region (Janssen preferred) every band counts, and the top one breaks the claim.
        self.assertEqual(claims.rule_contact_forces(data, 0.0)[0], FAILS)

    def test_bands_that_differ_in_every_repeat_fail(self):
        # 0.50 against 0.60 in each of three repeats, scatter 0.005: the interval of the difference is far above 0.05.
        data = force_bands([(0.50, 0.60, 0.55), (0.505, 0.595, 0.55), (0.495, 0.60, 0.55)], DEPTH_TOPS[:3])
        verdict, d = claims.rule_contact_forces(data, 0.0)
        self.assertEqual(verdict, FAILS)
        self.assertGreater(d["ci95"][0], claims.FORCE_FRACTION_SPREAD)

    def test_a_difference_within_the_repeats_scatter_is_not_resolved(self):
        # The band means differ by 0.04 < 0.05, but from repeat to repeat the difference runs from 0.00 to 0.08:
        # the interval reaches above 0.05, so "holds" cannot be told from "does not hold".
        data = force_bands([(0.56, 0.56), (0.56, 0.64), (0.60, 0.60), (0.56, 0.64)], DEPTH_TOPS[:2])
        verdict, d = claims.rule_contact_forces(data, 0.0)
        self.assertEqual(verdict, UNRESOLVED)
        self.assertAlmostEqual(d["spread"], 0.04)
        self.assertGreater(d["ci95"][1], claims.FORCE_FRACTION_SPREAD)

    def test_the_interval_is_students_t_over_the_repeats(self):
        # Differences 0.02, 0.03, 0.04 between the two bands: mean 0.03, sd 0.01, t_{0.975, 2} = 4.303 (tables):
        # half-width 4.303 * 0.01 / sqrt(3) = 0.02484.
        data = force_bands([(0.50, 0.52), (0.50, 0.53), (0.50, 0.54)], DEPTH_TOPS[:2])
        verdict, d = claims.rule_contact_forces(data, 0.0)
        self.assertAlmostEqual(d["spread"], 0.03)
        self.assertAlmostEqual(d["ci95"][1], 0.03 + 0.02484, delta=2e-5)
        self.assertEqual(verdict, UNRESOLVED)  # 0.0548 > 0.05

    def test_too_little_to_judge_is_not_resolved(self):
        two_bands = force_bands([(0.58, 0.58)], DEPTH_TOPS[:2])
        self.assertEqual(claims.rule_contact_forces(two_bands, 0.0)[0], UNRESOLVED)  # one repeat: no scatter
        four = force_bands([(0.58, 0.58, 0.58, 0.6)] * 3, DEPTH_TOPS)
        self.assertEqual(claims.rule_contact_forces(four, 0.15)[0], UNRESOLVED)  # one band below 0.15 m
        self.assertEqual(claims.rule_contact_forces(four, math.nan)[0], UNRESOLVED)  # depth not resolved
        self.assertEqual(claims.rule_contact_forces([], 0.0)[0], UNRESOLVED)
        # An empty band in one repeat is left out of the comparison.
        empty = force_bands([(0.58, 0.58, 0.58)] * 3, DEPTH_TOPS[:3])
        for r in empty:
            r[1]["count"] = 0
        self.assertEqual(claims.rule_contact_forces(empty, 0.0)[1]["bands_beyond"], 2)

    def test_student_t_matches_tables(self):
        # t_{0.975}: 12.706 (1 dof), 3.182 (3 dof) (standard tables).
        self.assertAlmostEqual(claims.student_t_95(1), 12.706, delta=1e-3)
        self.assertAlmostEqual(claims.student_t_95(3), 3.182, delta=1e-3)

    def test_hydrostatic_depth_bound_of_the_preferred_model(self):
        resolved = {"preferred": "modified_hydrostatic",
                    "modified_hydrostatic": {"hydrostatic_depth_status": "resolved",
                                             "hydrostatic_depth_m": {"value": 0.061, "ci95": [0.059, 0.063]}}}
        self.assertEqual(claims.hydrostatic_depth_bound(resolved), 0.063)
        self.assertEqual(claims.hydrostatic_depth_bound({"preferred": "janssen"}), 0.0)
        resolved["modified_hydrostatic"]["hydrostatic_depth_status"] = "not resolved"
        self.assertTrue(math.isnan(claims.hydrostatic_depth_bound(resolved)))
        one_repeat = {"preferred": "modified_slope",
                      "modified_slope": {"hydrostatic_depth_status": "resolved",
                                         "hydrostatic_depth_m": {"value": 0.05, "ci95": None}}}
        self.assertTrue(math.isnan(claims.hydrostatic_depth_bound(one_repeat)))


class Validations(unittest.TestCase):
    def test_hydrostatic_box_holds(self):
        self.assertEqual(claims.rule_periodic(1.01, 1.002)[0], HOLDS)

    def test_screened_box_fails(self):
        self.assertEqual(claims.rule_periodic(0.8, 0.9)[0], FAILS)

    def test_periodic_tolerances_are_five_and_one_percent(self):
        # Each tolerance on its own: a slope 4 % off with the bottom force on its weight holds, 6 % off fails; a
        # bottom force 3 % off the weight fails though the slope is right (a 5 % tolerance on it let that hold).
        self.assertEqual(claims.rule_periodic(1.04, 1.005)[0], HOLDS)
        self.assertEqual(claims.rule_periodic(1.06, 1.005)[0], FAILS)
        self.assertEqual(claims.rule_periodic(1.0, 1.03)[0], FAILS)
        self.assertEqual(claims.rule_periodic(1.0, 0.97)[0], FAILS)

    def test_force_balance_closes(self):
        self.assertEqual(claims.rule_force_balance([summary([0.02, 0.025, 0.03]), summary([0.04, 0.045, 0.05])])[0],
                         HOLDS)

    def test_force_balance_open(self):
        self.assertEqual(claims.rule_force_balance([summary([0.02, 0.025, 0.03]), summary([0.3, 0.32, 0.34])])[0],
                         FAILS)

    def test_force_balance_across_the_tolerance_is_not_resolved(self):
        # The quick record's D6 with three repeats: mean 0.1000, 95 % interval about 0.04 to 0.16. Neither side of
        # 10 % is shown; the mean-only rule called it "does not hold" (and 0.0999 would have held).
        across = summary([0.075, 0.10, 0.125])
        self.assertLess(across["ci95"][0], 0.10)
        self.assertGreater(across["ci95"][1], 0.10)
        self.assertEqual(claims.rule_force_balance([summary([0.02, 0.025, 0.03]), across])[0], UNRESOLVED)
        below = summary([0.0999, 0.0999 + 1e-6, 0.0999 - 1e-6])  # the same mean-only verdict, resolved below
        self.assertEqual(claims.rule_force_balance([summary([0.02, 0.025, 0.03]), below])[0], HOLDS)
        above = summary([0.08, 0.11, 0.14])  # mean above 10 %, interval about 0.04 to 0.18: still not resolved
        self.assertLess(above["ci95"][0], 0.10)
        self.assertEqual(claims.rule_force_balance([summary([0.02, 0.025, 0.03]), above])[0], UNRESOLVED)

    def test_force_balance_one_failing_case_outweighs_unresolved_ones(self):
        self.assertEqual(claims.rule_force_balance([summary([0.075, 0.10, 0.125]), summary([0.3, 0.31, 0.32])])[0],
                         FAILS)

    def test_force_balance_of_one_repeat_is_not_resolved(self):
        # One repeat has no interval: a residual of 0.05 may hide a scatter that reaches 10 %.
        self.assertEqual(claims.rule_force_balance([summary([0.05])])[0], UNRESOLVED)


class DecaySentence(unittest.TestCase):
    """The text's sentence on the base case's k_wall(s): numbers only where the decay is resolved."""

    def test_resolved_gives_both_ends(self):
        ratio = {"status": "resolved", "repeats_resolved": 4, "k_0": summary([0.98, 1.0, 1.0, 1.02]),
                 "k_inf": summary([0.62, 0.63, 0.64, 0.63])}
        text = claims.decay_sentence(ratio, 4, "in the base case")
        self.assertIn("runs from", text)
        self.assertIn("1.000", text)  # k_0's mean 1.0 to its error's second digit
        self.assertIn("0.6300", text)

    def test_unresolved_says_so_without_numbers(self):
        # One repeat of four gave a usable fit: the case's k_0 and k_inf are not resolved (janssen-fit's rule).
        unresolved = {"status": "not resolved", "n": 4, "value": None, "std_error": None, "ci95": None}
        ratio = {"status": "not resolved", "repeats_resolved": 1, "repeats_usable": 1, "k_0": unresolved,
                 "k_inf": unresolved}
        text = claims.decay_sentence(ratio, 4, "in the base case")
        self.assertIn("not resolved in the base case", text)
        self.assertIn("only 1 of its 4 repeats gives", text)
        self.assertNotIn("runs from", text)
        self.assertNotIn("k_0=", text)

    def test_usable_repeats_that_do_not_determine_the_decay_say_why(self):
        unresolved = {"status": "not resolved", "n": 3, "value": None, "std_error": None, "ci95": None}
        ratio = {"status": "not resolved", "repeats_resolved": 0, "repeats_usable": 3, "k_0": unresolved,
                 "k_inf": unresolved}
        text = claims.decay_sentence(ratio, 3, "in the base case")
        self.assertIn("3 of its 3 repeats give a usable fit", text)
        self.assertIn("do not exclude 0", text)


    def test_one_repeat_gives_no_interval_and_says_so(self):
        # A one-repeat profile (repeats: 1): janssen-fit calls the decay not resolved because there is no scatter
        # to judge it on; the sentence must not speak of an interval that excludes or includes 0.
        unresolved = {"status": "not resolved", "n": 1, "value": None, "std_error": None, "ci95": None}
        ratio = {"status": "not resolved", "repeats_resolved": 0, "repeats_usable": 1, "k_0": unresolved,
                 "k_inf": unresolved}
        text = claims.decay_sentence(ratio, 1, "in the base case")
        self.assertIn("not resolved in the base case", text)
        self.assertIn("one repeat gives no interval", text)
        self.assertNotIn("95", text)
        self.assertNotIn("1 of its 1 repeats", text)

class IdenticalRepeatsAndUnresolvedK(unittest.TestCase):
    """Numbers that cannot be given as v +- e are said in words: repeats that all gave one value (sd 0; fmt and
    _percent printed "0 (s.e.\\ n/a)") and a k = D/(4 mu_w lambda) whose lambda the repeats do not resolve (the
    abstract read "D/(4 mu_w lambda) = n/a (no estimate)")."""
    SAME = {"n": 2, "value": 0.0, "std_error": 0.0, "sd": 0.0, "ci95": [0.0, 0.0], "status": "ok"}

    def test_identical_repeats(self):
        self.assertEqual(claims.fmt(self.SAME), "\\ensuremath{0}~(the same in all 2 repeats)")
        self.assertEqual(claims._percent(dict(self.SAME, value=0.5)), ("50", " (the same in all 2 repeats)"))
        self.assertEqual(claims.fmt(summary([0.4, 0.5])), "\\ensuremath{0.450 \\pm 0.050}")

    def test_k_from_the_bottom_fit(self):
        resolved = claims.k_bottom_and_wall_clause(summary([0.52, 0.54]))
        self.assertEqual(resolved, r"inferred from the bottom fit, $D/(4\mu_w\lambda)={}$\BaseKFromBottomFitPM, "
                                   r"compares with \BaseKWallMeasuredPM{} measured at the wall")
        unresolved = claims.k_bottom_and_wall_clause({"n": 2, "value": None, "status": "not resolved"})
        self.assertNotIn("={}", unresolved)
        self.assertNotIn("KFromBottomFitPM", unresolved)
        self.assertIn(r"$D/(4\mu_w\lambda)$, is not resolved", unresolved)
        self.assertIn(r"\BaseKWallMeasuredPM", unresolved)
        # the paper's sentence takes the clause whole
        tex = open(os.path.join(HERE, "..", "..", "paper", "paper.tex")).read()
        self.assertIn(r"In the base case the Janssen coefficient" + "\n" + r"\BaseKBottomAndWallClause, where", tex)
        self.assertNotIn(r"$D/(4\mu_w\lambda)={}$\BaseKFromBottomFitPM", tex)


class ExtrapolationNote(unittest.TestCase):
    """The abstract's note after the base case's sigma_sat: only where the fit extrapolates in most repeats."""

    def test_an_extrapolated_saturation_is_said_to_be_one(self):
        note = claims.extrapolation_note({"extrapolated": True, "repeats_extrapolated": 2,
                                          "lambda_m": {"value": 0.058, "status": "ok"}})
        self.assertIn("an extrapolation of the fit", note)
        self.assertIn("\\BaseFillOverLambda", note)

    def test_no_janssen_length_counts_no_lengths(self):
        # The ci record's base case: lambda not resolved; the note read "the fill reaches only n/a (no Janssen
        # length) Janssen lengths".
        note = claims.extrapolation_note({"extrapolated": True, "lambda_m": {"value": None, "status": "not resolved"}})
        self.assertIn("an extrapolation of the fit", note)
        self.assertNotIn("BaseFillOverLambda", note)

    def test_no_saturation_stress_gets_no_note(self):
        # A base case whose sigma_sat the repeats do not resolve (the ci profile at base_diameter_d 8, fill 18 d):
        # the abstract read "a saturation stress of not resolved Pa (an extrapolation of the fit)".
        note = claims.extrapolation_note({"extrapolated": True, "repeats_extrapolated": 3,
                                          "saturation_stress_Pa": {"value": None, "status": "not resolved"},
                                          "lambda_m": {"value": None, "status": "not resolved"}})
        self.assertEqual(note, "")

    def test_a_measured_saturation_gets_no_note(self):
        self.assertEqual(claims.extrapolation_note({"extrapolated": False, "repeats_extrapolated": 1}), "")

    def test_one_repeat_makes_the_note_a_clause(self):
        # The ci profile at repeats 1: the abstract read "a saturation stress of 1840 Pa (one repeat) (an
        # extrapolation of the fit: the fill reaches only 0.32 Janssen lengths)".
        one = {"extrapolated": True, "saturation_stress_Pa": {"n": 1, "value": 1840.0, "status": "one repeat"},
               "lambda_m": {"n": 1, "value": 0.137, "status": "one repeat"}}
        note = claims.extrapolation_note(one)
        self.assertTrue(note.startswith(", which is an extrapolation of the fit ("), note)
        self.assertIn("\\BaseFillOverLambda", note)
        abstract = r"the Janssen fit gives \BaseSatOf" + note + r" and \BaseLambdaOf{}."
        values = {r"\BaseSatOf": "a saturation stress of 1840 Pa (one repeat)", r"\BaseFillOverLambda": "0.32",
                  r"\BaseLambdaOf": "a Janssen length of 68.6 d (one repeat)"}
        self.assertIsNone(two_brackets_in_a_row(abstract, values), abstract)
        self.assertIsNotNone(two_brackets_in_a_row(r"\BaseSatOf (an extrapolation of the fit)", values))  # the check
        no_lambda = dict(one, lambda_m={"value": None, "status": "not resolved"})
        self.assertEqual(claims.extrapolation_note(no_lambda), ", which is an extrapolation of the fit,")
        # with repeats the note stays a bracket after "X Pa"
        two = dict(one, saturation_stress_Pa={"n": 2, "value": 1840.0, "std_error": 10.0, "status": "ok"})
        self.assertTrue(claims.extrapolation_note(two).startswith(" (an extrapolation of the fit: "))


class PeriodicSentences(unittest.TestCase):
    """The abstract's, Results' and Conclusions' statements on the periodic box follow its validation verdict.
    The text said "the stress is hydrostatic", "the box validates the stress measurement" and "the periodic box is
    hydrostatic, as it must be" whatever rule_periodic found."""

    def sentences(self, slope_ratio, bottom_ratio):
        verdict, _ = claims.rule_periodic(slope_ratio, bottom_ratio)
        return verdict, claims.periodic_sentences(verdict)

    def test_the_paper_profile_box_is_said_to_be_hydrostatic(self):
        # reproduction/paper: slope 1.005, floor force 1.0041 of the weight (within 5 % and 1 %).
        verdict, text = self.sentences(1.005, 1.0041)
        self.assertEqual(verdict, HOLDS)
        self.assertIn("the stress is hydrostatic", text["abstract"])
        self.assertIn("validates the stress measurement", text["results"])
        self.assertIn("is hydrostatic, as it must be", text["conclusion"])

    def test_a_screened_box_is_not_said_to_be_hydrostatic(self):
        # A box whose internal slope is 8 % below rho_p phi g (a wall-like screening) fails the 5 % rule.
        verdict, text = self.sentences(0.92, 1.0)
        self.assertEqual(verdict, FAILS)
        self.assertNotIn("the stress is hydrostatic", text["abstract"])
        self.assertIn("it is not", text["abstract"])
        self.assertIn("\\ClaimPeriodicBottomRatio", text["abstract"])  # both numbers the rule judged
        self.assertIn("not hydrostatic", text["results"])
        self.assertNotIn("which validates", text["results"])
        self.assertNotIn("is hydrostatic, as it must be", text["conclusion"])
        self.assertIn("not validated", text["conclusion"])

    def test_a_box_without_numbers_is_not_resolved(self):
        verdict, text = self.sentences(math.nan, 1.0)
        self.assertEqual(verdict, UNRESOLVED)
        for where in ("abstract", "results", "conclusion"):
            self.assertIn("not resolve", text[where])
        self.assertNotIn("which validates", text["results"])


class AgreementConclusion(unittest.TestCase):
    """The Conclusions' sentence on whether the bottom stress predicts the inside follows the agreement verdict
    and the overshoot count. The text said that the overshoot "limits how well a bottom measurement predicts the
    inside" whatever either was."""

    def test_both_profiles_records_do_not_agree(self):
        # reproduction/paper: 14 of 45 depths agree (does not hold), overshoot in 1 of 9 cases;
        # reproduction/quick: 24 of 32 (does not hold), overshoot in 8 of 8.
        for over in (1, 8):
            text = claims.agreement_conclusion(FAILS, over)
            self.assertIn("do not agree", text)
            self.assertIn("does not predict the inside", text)
            self.assertIn("\\citet{vanel1999}", text)

    def test_an_agreement_that_holds_is_not_called_limited(self):
        text = claims.agreement_conclusion(HOLDS, 1)
        self.assertIn("agree at matched depth", text)
        self.assertNotIn("do not agree", text)
        self.assertNotIn("limits how well", text)
        self.assertIn("predicts the inside", text)
        self.assertNotIn("does not predict", text)
        self.assertIn("even where the floor force overshoots", text)

    def test_no_overshoot_names_no_overshoot(self):
        for verdict in (HOLDS, FAILS):
            text = claims.agreement_conclusion(verdict, 0)
            self.assertNotIn("overshoot", text)
            self.assertNotIn("vanel1999", text)

    def test_an_overshoot_not_resolved_is_never_a_cause_nor_said_twice(self):
        # The paper record under the interval rule: no case detected, three not resolved (D8, D12, D20_mu0.4). The
        # sentence said so again ("detected in no case and not resolved in some") right after \OvershootSentence.
        text = claims.agreement_conclusion(FAILS, 0)
        self.assertNotIn("overshoot", text)
        self.assertNotIn("vanel1999", text)
        self.assertNotIn("even where", claims.agreement_conclusion(HOLDS, 0))

    def test_the_numbers_are_the_results_not_the_conclusions(self):
        for verdict in (HOLDS, FAILS, UNRESOLVED):
            text = claims.agreement_conclusion(verdict, 1)
            self.assertNotIn("BottomInternalMedianDiff", text)
            self.assertIn("Section~\\ref{sec:bottom-internal}", text)

    def test_unresolved_agreement_claims_neither(self):
        text = claims.agreement_conclusion(UNRESOLVED, 8)
        self.assertIn("not resolved", text)
        self.assertNotIn("predicts", text)
        self.assertNotIn("predict the inside", text)


class OvershootCases(unittest.TestCase):
    def test_three_states_are_counted_apart(self):
        over = [("D8", {"overshoot": "not resolved"}), ("D12", {"overshoot": "detected"}),
                ("D16", {"overshoot": "not detected"}), ("D20", {"overshoot": "not resolved"})]
        self.assertEqual(claims.overshoot_cases(over), (["D12"], ["D8", "D20"]))


class ThreeKSentence(unittest.TestCase):
    """The Conclusions' sentence on the three k: it says whether the bottom fit's k differs from k_wall, by their
    95 % intervals, instead of "unless the three agree"."""

    # Stated truths, four repeats each: a fitted k near 0.40, k_wall near 0.70 and the wall-shear k near 0.37,
    # each with a repeat scatter of 0.005 (intervals about +- 0.008, far apart); and a k_wall equal to the fit.
    FIT = summary([0.395, 0.400, 0.405, 0.398])
    WALL = summary([0.690, 0.695, 0.700, 0.693])
    SHEAR = summary([0.365, 0.370, 0.375, 0.368])

    def test_separated_measures_are_called_different(self):
        text = claims.three_k_sentence(self.FIT, self.WALL, self.SHEAR)
        self.assertIn("lies outside the 95", text)
        self.assertIn("effective value", text)
        self.assertNotIn("unless", text)
        # 0.40 is nearer 0.37 than 0.70: the gap to k_wall is the wall's mobilisation; and 0.37's interval,
        # about +- 0.008, excludes 0.40 too.
        self.assertIn("lies nearer", text)
        self.assertIn("outside that interval too", text)

    def test_shear_measure_between_is_not_named_when_farther(self):
        far_shear = summary([0.100, 0.105, 0.110, 0.103])  # farther from 0.40 than 0.70 is
        text = claims.three_k_sentence(self.FIT, self.WALL, far_shear)
        self.assertIn("lies outside the 95", text)
        self.assertNotIn("lies nearer", text)

    def test_overlapping_measures_are_not_called_different(self):
        text = claims.three_k_sentence(self.FIT, summary([0.396, 0.401, 0.404, 0.399]), self.SHEAR)
        self.assertIn("not told apart", text)
        self.assertNotIn("effective value", text)

    def test_one_repeat_is_not_resolved(self):
        text = claims.three_k_sentence(summary([0.40]), summary([0.70]), summary([0.37]))
        self.assertIn("not resolved", text)
        self.assertNotIn("effective value", text)


class ThreeKSentencePaired(unittest.TestCase):
    """With the case's paired difference k_fit - k_wall (docs/fit.md "Paired differences") the sentence decides on
    its 95 % interval, not on whether the two k's own intervals overlap: the two k share each fill's noise."""

    # Four repeats whose fits and wall ratios move together (each fill shifts both by the same e_i, sd 0.05) while
    # the fit sits 0.03 below the wall: each k's own interval (+- 3.18 * 0.05 / 2 = +- 0.08) overlaps the other's,
    # but the per-repeat differences are -0.030 +- 0.002, whose interval (+- 0.003) excludes 0 by far.
    SHIFTS = [-0.06, -0.01, 0.02, 0.05]
    FIT = summary([0.40 + e for e in SHIFTS])
    WALL = summary([0.43 + e + d for e, d in zip(SHIFTS, [0.001, -0.002, 0.002, -0.001])])
    SHEAR = summary([0.10, 0.11, 0.12, 0.11])  # far from both: no "lies nearer" clause

    def pair(self, fit_values, wall_values):
        return summary([f - w for f, w in zip(fit_values, wall_values)])

    def test_correlated_ks_are_told_apart_by_their_pair(self):
        self.assertFalse(claims._disjoint(claims.interval(self.FIT), claims.interval(self.WALL)),
                         "the construction needs overlapping own intervals")
        unpaired = claims.three_k_sentence(self.FIT, self.WALL, self.SHEAR)
        self.assertIn("not told apart", unpaired)
        fit_values = [0.40 + e for e in self.SHIFTS]
        wall_values = [0.43 + e + d for e, d in zip(self.SHIFTS, [0.001, -0.002, 0.002, -0.001])]
        paired = claims.three_k_sentence(self.FIT, self.WALL, self.SHEAR, self.pair(fit_values, wall_values))
        self.assertIn("differs from", paired)
        self.assertIn("paired by", paired)
        self.assertIn("effective value", paired)

    def test_a_pair_whose_interval_holds_zero_is_not_told_apart(self):
        # The same k's with differences that scatter about 0 (+-0.02, mean 0): far apart own means do not decide.
        fit = summary([0.40, 0.42, 0.41, 0.39])
        wall = summary([0.41, 0.40, 0.43, 0.38])
        text = claims.three_k_sentence(fit, wall, self.SHEAR, self.pair([0.40, 0.42, 0.41, 0.39],
                                                                        [0.41, 0.40, 0.43, 0.38]))
        self.assertIn("not told apart", text)
        self.assertIn("contains zero", text)
        self.assertNotIn("effective value", text)

    def test_separated_intervals_with_a_pair_still_differ(self):
        text = claims.three_k_sentence(ThreeKSentence.FIT, ThreeKSentence.WALL, ThreeKSentence.SHEAR,
                                       self.pair([0.395, 0.400, 0.405, 0.398], [0.690, 0.695, 0.700, 0.693]))
        self.assertIn("differs from", text)
        self.assertIn("lies nearer", text)  # 0.40 is nearer the shear k 0.37 than k_wall 0.70

    def test_an_unresolved_pair_is_not_resolved_and_names_no_key(self):
        unresolved = {"n": 4, "value": None, "std_error": None, "ci95": None, "status": "not resolved",
                      "reason": "stress_ratios/k_wall_measured is not resolved"}
        text = claims.three_k_sentence(self.FIT, self.WALL, self.SHEAR, unresolved)
        self.assertIn("not resolved", text)
        self.assertNotIn("stress_ratios", text)  # the sentence goes into TeX: no JSON key with its underscores
        one = claims.three_k_sentence(summary([0.4]), summary([0.7]), self.SHEAR, summary([-0.3]))
        self.assertIn("one repeat gives no interval", one)


class HydrostaticExtentSentence(unittest.TestCase):
    """The sentence on the hydrostatic extent s_h/lambda against Janssen's own x = 0.1035: "deeper than the
    exponential allows" only for cases whose 95 % interval lies above x (the ci profile's base case, 0.13 +- 0.02
    over two repeats, has an interval reaching x: the old fixed prose said "far deeper" there)."""
    X = 0.1035
    DEEP = summary([0.64, 0.66, 0.67, 0.65])  # the paper record's base case: far above x
    NEAR = summary([0.11, 0.14])  # two repeats: t = 12.7, the interval reaches down below x

    def test_every_case_above_is_said_deeper(self):
        text = claims.hydrostatic_extent_sentence([self.DEEP, summary([0.90, 0.91, 0.92, 0.89])], self.X)
        self.assertIn("In each case the stress thus stays hydrostatic deeper", text)

    def test_a_case_whose_interval_reaches_janssens_value_is_not_said_deeper(self):
        text = claims.hydrostatic_extent_sentence([self.NEAR], self.X)
        self.assertIn("no case is told apart", text)
        self.assertNotIn("stays hydrostatic deeper", text)
        # an interval wholly above 0 but reaching x: the comparison is with Janssen's value, not with zero
        text = claims.hydrostatic_extent_sentence([summary([0.09, 0.10, 0.11, 0.10])], self.X)
        self.assertIn("no case is told apart", text)

    def test_a_mixed_study_counts_the_cases(self):
        text = claims.hydrostatic_extent_sentence([self.DEEP, self.NEAR, summary([0.5])], self.X)
        self.assertIn("In 1 of these 3 cases", text)  # one repeat gives no interval: not counted as deeper

    def test_no_case_resolved(self):
        self.assertIn("No cylinder case", claims.hydrostatic_extent_sentence([], self.X))


class HydrostaticExtentClauses(unittest.TestCase):
    """The text around s_h and s_h/lambda: the base case's depth and its ratio to the Janssen length where the
    repeats give them, words where not (the ci record read "which is not resolved times the Janssen length"); the
    range over the cases that resolve it as a range only over two or more (the ci profile at base 8 d, fill 18 d:
    "Over the 1 cylinder cases ..., lies between 0.387 +- 0.016 (D8 deep) and 0.387 +- 0.016 (D8 deep"; with none:
    "between not resolved (none) and not resolved (none")."""
    OK = {"value": 0.029, "std_error": 0.0001, "n": 2, "status": "ok"}
    GONE = {"value": None, "status": "not resolved", "n": 2}

    def test_the_base_case_with_both(self):
        text = claims.base_hydrostatic_extent_clause({"extent_m": self.OK, "extent_over_janssen_lambda": self.OK})
        self.assertIn("$s_h={}$\\BaseHydrostaticExtentPM~$d$", text)
        self.assertIn("which is \\BaseHydrostaticExtentOverLambdaPM{} times the Janssen length", text)

    def test_the_base_case_without_a_ratio_prints_no_times(self):
        text = claims.base_hydrostatic_extent_clause({"extent_m": self.OK, "extent_over_janssen_lambda": self.GONE})
        self.assertIn("\\BaseHydrostaticExtentPM~$d$", text)
        self.assertNotIn("OverLambdaPM", text)
        self.assertNotIn("times the Janssen length", text)
        self.assertIn("not resolved", text)
        none = claims.base_hydrostatic_extent_clause({"extent_m": self.GONE, "extent_over_janssen_lambda": self.GONE})
        self.assertNotIn("PM", none)
        self.assertNotIn("~$d$", none)
        self.assertIn("do not resolve", none)

    def test_a_range_needs_two_cases(self):
        self.assertEqual(claims.hydrostatic_extent_range_sentence(0), "")
        one = claims.hydrostatic_extent_range_sentence(1)
        self.assertNotIn("between", one)
        self.assertNotIn("Max", one)
        self.assertIn("\\ClaimHydrostaticExtentOverLambdaMinCase", one)
        self.assertIn("tab:analyses", one)
        two = claims.hydrostatic_extent_range_sentence(2)
        self.assertIn("lies between \\ClaimHydrostaticExtentOverLambdaMin{}", two)
        self.assertIn("\\ClaimHydrostaticExtentOverLambdaMax{}", two)

    def test_one_repeat_values_take_their_cases_without_a_second_bracket(self):
        # The ci profile at repeats 1: "lies between 0.12 (one repeat) (D6 mu0.5) and 0.45 (one repeat) (D6 deep;
        # Table 13)". The values' own "(one repeat)" is followed by "in" and the case.
        values = {"\\ClaimHydrostaticExtentCases": "2", "\\ClaimHydrostaticExtentOverLambdaMinCase": "D6 mu0.5",
                  "\\ClaimHydrostaticExtentOverLambdaMaxCase": "D6 deep",
                  "\\ClaimHydrostaticExtentOverLambdaMin": "0.12 (one repeat)",
                  "\\ClaimHydrostaticExtentOverLambdaMax": "0.45 (one repeat)"}
        self.assertIsNotNone(two_brackets_in_a_row(claims.hydrostatic_extent_range_sentence(2), values))  # as it was
        for n in (1, 2):
            text = claims.hydrostatic_extent_range_sentence(n, one_repeat=True)
            self.assertIsNone(two_brackets_in_a_row(text, values), text)
            self.assertIn("tab:analyses", text)
        self.assertIn("\\ClaimHydrostaticExtentOverLambdaMin{} in \\ClaimHydrostaticExtentOverLambdaMinCase{} and",
                      claims.hydrostatic_extent_range_sentence(2, one_repeat=True))


class LandryWallClause(unittest.TestCase):
    def test_wall_far_below_failure_is_said_to_differ(self):
        # the paper record's base case: mean mobilisation 0.56 +- 0.004 (s.e.), far below one
        text = claims.landry_wall_clause(summary([0.555, 0.560, 0.565, 0.572]))
        self.assertIn("unlike their walls", text)

    def test_wall_at_failure_is_not_said_to_differ(self):
        text = claims.landry_wall_clause(summary([0.97, 1.00, 1.02, 0.99]))
        self.assertIn("like their walls", text)
        self.assertNotIn("unlike", text)

    def test_one_repeat_is_not_resolved(self):
        self.assertIn("not resolved", claims.landry_wall_clause(summary([0.56])))


class PaperProse(unittest.TestCase):
    """paper/paper.tex states an outcome only through the macro that depends on it: none of the fixed wordings
    that assumed one (each contradicted a generated verdict or number of the paper or the quick record) is left."""

    @classmethod
    def setUpClass(cls):
        import re
        tex = open(os.path.join(HERE, "..", "..", "paper", "paper.tex")).read()
        body = tex[tex.index("\\begin{document}"):]
        body = re.sub(r"(?<!\\)%[^\n]*", "", body)
        cls.prose = re.sub(r"\s+", " ", body)

    def test_no_fixed_outcome_wording(self):
        for old in ("In a laterally periodic box the stress is hydrostatic",
                    "The box validates the stress measurement",
                    "The hydrostatic periodic box is reproduced",
                    "periodic box is hydrostatic, as it must be",
                    "which limits how well a bottom measurement predicts the inside",
                    "is fitted by Janssen's law",
                    "The cheapest settings that leave the results unchanged",
                    "$k_\\mathrm{wall}$ settles",
                    "the floor can carry more than the weight:",
                    "leaves the weight line as the column grows",
                    "still rose by a fraction",
                    "the mobilisation scatters about zero",
                    # beside a force-balance validation that is "not resolved" in both records
                    "the force balance of a slab exact;",
                    # the quick record's largest safe step is the reference's own (no tried step is safe)
                    "and the largest safe is $\\Delta t/T_R=\\TradeLargestSafeDt$",
                    # counts with a verb of fixed number ("1 do", "1 are safe": the quick record has 1 not safe)
                    "\\TradeNotSafeCount{} do", "\\TradeSafeCount{} are safe", "\\TradeSafeCount{} change",
                    # a hedge beside three measures of k that settle it (0.40, 0.69, 0.37 in the paper record)
                    "unless the three agree",
                    # Landry et al.'s walls set beside ours without saying whether they differ
                    "to be compared with their walls close to incipient failure",
                    # one fill's largest ratio beside the repeats' mean of the largest ratios, both "largest ratio"
                    "The largest ratio of floor force to weight in our fills is",
                    "The largest ratio of floor force to weight at any batch is",
                    # "one diameter" in a paper whose lengths are in particle diameters: the slabs are deeper
                    # than one container diameter D
                    "below one diameter of depth", "Deeper than one diameter",
                    # read as "assumes the wall is not fully mobilised"
                    "which assumes no full mobilisation"):
            with self.subTest(old=old):
                self.assertNotIn(old, self.prose)

    def test_outcome_sentences_are_the_generated_ones(self):
        for macro in ("\\PeriodicAbstractSentence", "\\PeriodicResultsSentence", "\\PeriodicConclusionSentence",
                      "\\AgreementConclusionSentence", "\\ClaimPeriodicVerdict", "\\ClaimBalanceVerdict",
                      "\\ThreeKConclusionSentence", "\\LandryWallClause", "\\TrendKSentence"):
            with self.subTest(macro=macro):
                self.assertIn(macro, self.prose)


class Majority(unittest.TestCase):
    def test_counts(self):
        self.assertEqual(claims.majority([HOLDS, HOLDS, FAILS]), HOLDS)
        self.assertEqual(claims.majority([HOLDS, FAILS, FAILS]), FAILS)
        self.assertEqual(claims.majority([HOLDS, UNRESOLVED, FAILS]), UNRESOLVED)
        self.assertEqual(claims.majority([]), UNRESOLVED)

    def test_half_is_not_a_majority(self):
        # Even numbers of cases (the paper's diameter and friction series): 2 of 4 is no majority either way.
        self.assertEqual(claims.majority([HOLDS, HOLDS, FAILS, FAILS]), FAILS)
        self.assertEqual(claims.majority([HOLDS, HOLDS, UNRESOLVED, FAILS]), UNRESOLVED)
        self.assertEqual(claims.majority([HOLDS, UNRESOLVED, FAILS, FAILS]), FAILS)
        self.assertEqual(claims.majority([HOLDS, HOLDS, HOLDS, FAILS]), HOLDS)


class FrictionCarrier(unittest.TestCase):
    """friction_carrier_sentence: where the preferred model puts the wall friction, l or lambda. Slopes in m per unit
    of 1/mu, d = 1 mm (to_d = 1000); two cases of two repeats (quantile 4.30)."""
    D = 1e3
    SLOPE = ("modified_slope",)

    @staticmethod
    def fit(slope, se, q=4.30, cases=("D20_mu0.25", "D20_mu0.5")):
        return {"slope": {"value": slope, "std_error": se, "quantile_95": q}, "n_points": len(cases), "cases": list(cases)}

    def sentence(self, l_fit, lam_fit, models=SLOPE):
        return claims.friction_carrier_sentence(l_fit, lam_fit, models, self.D)

    def test_lines_over_different_cases_are_named(self):
        # The quick record's shape: l resolved in all four friction cases, lambda in three (one case's lambda not
        # resolved, so left out of its line): the sentence must say the slopes are not of one series, and which.
        four = ("D8", "D8_mu0.25", "D8_mu0.4", "D8_mu0.5")
        s = self.sentence(self.fit(2.5e-3, 3.6e-4, cases=four), self.fit(-8e-4, 2.3e-4, cases=four[:2] + four[3:]))
        self.assertIn("The two lines rest on different cases (4 for $l$, 3 for $\\lambda$;", s)
        self.assertIn("\\texttt{D8\\_mu0.4} only in $l$'s", s)
        self.assertNotIn("only in $\\lambda$'s", s)

    def test_lines_over_the_same_cases_have_no_case_note(self):
        s = self.sentence(self.fit(3e-3, 2e-4), self.fit(1e-5, 3e-4))
        self.assertNotIn("different cases", s)

    def test_l_carries_the_friction_and_lambda_is_constant(self):
        # l = 15 d + 3 d / mu (slope 3 +- 0.2 d), lambda = 11 d at every mu (slope 0 +- 0.3 d).
        s = self.sentence(self.fit(3e-3, 2e-4), self.fit(1e-5, 3e-4))
        self.assertIn("sets the depth of the hydrostatic region", s)
        self.assertIn("not the decay length", s)
        self.assertIn("falls with the friction through $l$.", s)
        self.assertIn("3.00 \\pm 0.20", s)  # the slope in d, from the fit (to_d applied)
        self.assertIn("not resolved", s)

    def test_lambda_carries_the_friction(self):
        s = self.sentence(self.fit(1e-5, 3e-4), self.fit(3e-3, 2e-4))
        self.assertNotIn("through $l$", s)
        self.assertIn("sets the decay length", s)
        self.assertIn("and not the depth of the hydrostatic region", s)

    def test_an_unresolved_l_is_not_claimed(self):
        # l's slope inside its interval (1 +- 0.5 d, q 4.30), lambda's too.
        s = self.sentence(self.fit(1e-3, 5e-4), self.fit(1e-5, 3e-4))
        self.assertNotIn("through $l$", s)
        self.assertNotIn("sets", s)
        self.assertIn("resolves no trend", s)
        # No line for l at all (every case's l left out): not claimed either.
        s = self.sentence({"n_points": 1, "cases": ["D20_mu0.3"]}, self.fit(1e-5, 3e-4))
        self.assertIn("no line", s)
        self.assertNotIn("through $l$", s)

    def test_both_resolved_is_through_both(self):
        s = self.sentence(self.fit(3e-3, 2e-4), self.fit(2e-3, 2e-4))
        self.assertIn("moves both", s)
        self.assertIn("through both", s)
        self.assertNotIn("through $l$", s)

    def test_a_mutant_that_ignores_lambdas_resolution_fails(self):
        # The mutant judges l and takes lambda as not resolved whatever its slope: on data where lambda carries a
        # resolved share of the friction it would say "through l", which test_both_resolved_is_through_both rejects.
        real = claims.rule_trend

        def mutant(fit, sign):
            if fit is not None and fit.get("mutant_lambda"):
                return UNRESOLVED, {"z": math.nan}
            return real(fit, sign)
        lam = dict(self.fit(2e-3, 2e-4), mutant_lambda=True)
        claims.rule_trend = mutant
        try:
            s = self.sentence(self.fit(3e-3, 2e-4), lam)
        finally:
            claims.rule_trend = real
        self.assertIn("through $l$.", s)  # what the mutant says ...
        self.assertNotIn("through $l$.", self.sentence(self.fit(3e-3, 2e-4), lam))  # ... and the rule does not

    def test_a_much_smaller_resolved_lambda_is_chiefly_l(self):
        # lambda's slope 0.1 +- 0.01 d: its interval's far end 0.14 d, below a tenth of l's near end (3 - 0.43 d).
        s = self.sentence(self.fit(3e-3, 1e-4), self.fit(1e-4, 1e-5))
        self.assertIn("chiefly through $l$", s)
        # The same lambda beside a smaller l (near end 1 - 0.43 d: a tenth is 0.057 d, below lambda's 0.14): both.
        s = self.sentence(self.fit(1e-3, 1e-4), self.fit(1e-4, 1e-5))
        self.assertIn("through both", s)
        self.assertNotIn("chiefly", s)

    def test_a_lambda_of_the_other_sign(self):
        s = self.sentence(self.fit(3e-3, 2e-4), self.fit(-2e-3, 2e-4))
        self.assertIn("grows with the friction", s)
        self.assertIn("of the other sign", s)
        self.assertIn("pull against each other", s)  # no direction of sigma_sat claimed: the sum is not judged
        self.assertNotIn("through", s)

    def test_other_preferred_models(self):
        l_fit, lam_fit = self.fit(3e-3, 2e-4), self.fit(1e-5, 3e-4)
        # Janssen's model preferred in every case: it has no l, and its lambda is the claim's own.
        self.assertEqual(self.sentence(None, lam_fit, ["janssen"] * 4), "")
        self.assertEqual(self.sentence(None, None, []), "")
        # The hydrostatic-top model: sigma_sat = rho_b g lambda has no l, so never "through l".
        s = self.sentence(l_fit, lam_fit, ["modified_hydrostatic"] * 4)
        self.assertIn("does not contain $l$", s)
        self.assertNotIn("through $l$", s)
        # Different models in one series: no attribution.
        s = self.sentence(l_fit, lam_fit, ["modified_slope", "modified_slope", "janssen"])
        self.assertIn("prefer different models", s)
        self.assertNotIn("through $l$", s)

    def test_from_a_study(self):
        cases = ["D20_mu0.25", "D20_mu0.3", "D20_mu0.5"]
        study = {"cases": [{"case": c, "summary": {"bottom": {"preferred": "modified_slope"}}} for c in cases],
                 "trends": [{"source": "bottom", "relation": "preferred_lambda_vs_inverse_wall_friction", "group": "20",
                             "fit": self.fit(1e-5, 3e-4, cases=cases)},
                            {"source": "bottom", "relation": "preferred_depth_vs_inverse_wall_friction", "group": "20",
                             "fit": self.fit(3e-3, 2e-4, cases=cases)},
                            # another group's l line is not the friction series'
                            {"source": "bottom", "relation": "preferred_depth_vs_inverse_wall_friction", "group": "8",
                             "fit": self.fit(-3e-3, 2e-4, cases=cases + ["x"])}]}
        self.assertIn("through $l$.", claims.friction_carrier_from_study(study, self.D))
        study["cases"][1]["summary"]["bottom"]["preferred"] = "janssen"
        self.assertIn("prefer different models", claims.friction_carrier_from_study(study, self.D))


if __name__ == "__main__":
    unittest.main()
