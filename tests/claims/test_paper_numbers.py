"""The sentences of study/scripts/paper_numbers.py that depend on the study's configuration, on synthetic
janssen-fit summaries (docs/fit.md): a profile with one repeat per case (repeats: 1) must say in words that its
trends and errors are missing and why, not print "n/a (fewer than two cases)" for two cases or "(s.e. n/a)".

Run: /usr/bin/python3 -m unittest discover -s tests/claims (CTest: claims_rules, label unit).
"""
import importlib.util
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "study", "scripts"))  # texnumbers.py, the paper's formatter
spec = importlib.util.spec_from_file_location("paper_numbers",
                                              os.path.join(HERE, "..", "..", "study", "scripts", "paper_numbers.py"))
paper_numbers = importlib.util.module_from_spec(spec)
spec.loader.exec_module(paper_numbers)  # no snakemake global: only the functions are defined

D = 2.0e-3  # the particle diameter of the scenes, m


class RepeatText(unittest.TestCase):
    """A repeat summary in words: with repeats that all gave one value (sd 0) plus_minus printed "0 (s.e.\\ n/a)",
    as if an error had been lost."""

    def test_identical_repeats_are_said_to_be_the_same(self):
        same = {"n": 3, "value": 0.0, "std_error": 0.0, "sd": 0.0, "ci95": [0.0, 0.0], "status": "ok"}
        text = paper_numbers.repeat_text(same)
        self.assertEqual(text, "\\ensuremath{0}~(the same in all 3 repeats)")
        self.assertNotIn("n/a", text)
        spread = dict(same, value=0.4, std_error=0.012, sd=0.02)
        self.assertEqual(paper_numbers.repeat_text(spread), "\\ensuremath{0.400 \\pm 0.012}")
        self.assertEqual(paper_numbers.repeat_text({"n": 1, "value": 0.4, "status": "one repeat"}), "0.400 (one repeat)")


class TrendSentence(unittest.TestCase):
    def test_one_repeat_says_why_there_is_no_trend(self):
        # janssen-fit fits no trend without repeat errors (study.json trends: []): both clauses give the reason.
        text = paper_numbers.trend_sentence(
            paper_numbers.trend_clause("saturation_stress_vs_diameter", None, D, 1),
            paper_numbers.trend_clause("saturation_stress_vs_inverse_wall_friction", None, D, 1))
        self.assertTrue(text.startswith("Against the diameter no trend is fitted"), text)
        self.assertEqual(text.count("one repeat per case gives no standard errors"), 2, text)
        self.assertNotIn("n/a", text)
        self.assertNotIn("fewer than two cases", text)  # there are two or more: the reason was wrong
        self.assertNotIn("Pa", text)  # no unit after a missing number

    def test_several_repeats_without_a_trend_name_the_missing_errors(self):
        text = paper_numbers.trend_clause("saturation_stress_vs_diameter", None, D, 3)
        self.assertIn("fewer than two cases with repeat-level standard errors", text)

    def test_a_fitted_slope_is_per_d(self):
        # study.json's slope against D is per metre: 1.0e5 Pa/m is 200 Pa per d at d = 2 mm, its error 10 Pa per d.
        fit = {"slope": {"value": 1.0e5, "std_error": 5.0e3}, "intercept": {"value": 0.0, "std_error": 1.0},
               "n_points": 4}
        text = paper_numbers.trend_clause("saturation_stress_vs_diameter", fit, D, 2)
        self.assertIn("200", text)
        self.assertIn("10", text)
        self.assertIn("Pa per $d$ (4 cases)", text)
        text = paper_numbers.trend_clause("saturation_stress_vs_inverse_wall_friction", dict(fit, n_points=3), D, 2)
        self.assertIn("~Pa (3 cases)", text)  # against 1/mu: no length in the slope, no conversion


def k_fit(slope, std_error, quantile=3.182):
    """A study.json trend fit (docs/fit.md) with the given slope, its standard error and its 95 % quantile."""
    return {"slope": {"value": slope, "std_error": std_error, "quantile_95": quantile}, "n_points": 5}


class KTrendSentence(unittest.TestCase):
    """Whether the bottom fit's k changes across the cases, from the k trends janssen-fit fits (Eq. (4) takes k
    constant): a slope whose 95 % interval excludes zero changes k, one whose interval contains zero does not."""

    def test_slopes_clear_of_zero_change_k(self):
        # k = 0.27 + 3 D (D in m): 0.006 per d of 2 mm; s.e. 0.6 per m, interval +- 1.9 per m, clear of zero.
        text = paper_numbers.k_trend_sentence(k_fit(3.0, 0.6), k_fit(-0.62, 0.04), D)
        self.assertIn("changes with the diameter (slope \\ensuremath{0.0060 \\pm 0.0012}~per $d$", text)
        self.assertIn("changes with the friction", text)
        self.assertIn("against the diameter and against the friction is not that of a constant $k$", text)

    def test_a_slope_within_its_interval_does_not_change_k(self):
        # 0.006 per d with s.e. 0.0033 per d (the quick record's): 3.18 s.e. = 0.0105 reaches past zero.
        text = paper_numbers.k_trend_sentence(k_fit(3.0, 1.65), k_fit(-0.23, 0.048), D)
        self.assertIn("does not change with the diameter within its 95", text)
        self.assertIn("against the friction is not that of a constant", text)
        self.assertNotIn("against the diameter and", text)
        # the origin is judged in the scalings' table, not in the claims table (where it stood until they parted)
        self.assertIn("passes through the origin (Table~\\ref{tab:scalings}", text)

    def test_no_change_names_no_consequence(self):
        text = paper_numbers.k_trend_sentence(k_fit(0.5, 1.0), k_fit(0.01, 0.05), D)
        self.assertNotIn("not that of a constant", text)
        self.assertNotIn("changes with", text)

    def test_no_trend_says_so(self):
        text = paper_numbers.k_trend_sentence(None, None, D)
        self.assertEqual(text.count("no trend of it is fitted"), 2, text)
        self.assertNotIn("n/a", text)


class SatAgainstMeasured(unittest.TestCase):
    """The Janssen sigma_sat against the largest bottom stress measured, in per cent of the latter."""

    def test_a_fit_above_the_data(self):
        # 1210 Pa against 1050 Pa (the paper record's base case): 15.2 % above.
        janssen = {"saturation_stress_Pa": {"value": 1210.0}, "max_measured_stress_Pa": {"value": 1050.0}}
        self.assertEqual(paper_numbers.sat_against_measured(janssen), "15\\,\\% above")

    def test_a_fit_below_the_data(self):
        # an overshooting floor: the largest stress, 1100 Pa, above the saturation 1067 Pa: 3.0 % below.
        janssen = {"saturation_stress_Pa": {"value": 1067.0}, "max_measured_stress_Pa": {"value": 1100.0}}
        self.assertEqual(paper_numbers.sat_against_measured(janssen), "3.0\\,\\% below")

    def test_no_fit_says_so(self):
        text = paper_numbers.sat_against_measured({"saturation_stress_Pa": {"value": None},
                                                   "max_measured_stress_Pa": {"value": 1050.0}})
        self.assertIn("n/a", text)
        self.assertNotIn("nan", text)


class SatClauses(unittest.TestCase):
    """The base and deep cases' Janssen sigma_sat in the abstract and the Results: its value in Pa where the repeats
    give one, and words where they do not. The ci profile at a fill of 18 d and base diameter 8 d read "a saturation
    stress of not resolved Pa (an extrapolation of the fit)", "sigma_sat = not resolved Pa" and "its sigma_sat lies
    n/a (no Janssen fit or no measured stress) the largest bottom stress measured in the case"."""
    RESOLVED = {"saturation_stress_Pa": {"value": 1210.0, "std_error": 11.0, "n": 4},
                "max_measured_stress_Pa": {"value": 1050.0, "std_error": 5.0, "n": 4}}
    UNRESOLVED = {"saturation_stress_Pa": {"value": None, "status": "not resolved", "n": 3},
                  "max_measured_stress_Pa": {"value": 463.5, "std_error": 8.6, "n": 3}}

    def test_resolved_gives_the_value_in_pascal_and_its_distance_from_the_data(self):
        for lam in (True, False):
            c = paper_numbers.sat_clauses(self.RESOLVED, self.RESOLVED, lam)
            self.assertIn("\\BaseBottomJanssenSatStressPM{}~Pa", c["BaseSatOf"])
            self.assertIn("\\BaseBottomJanssenSatStressPM{}~Pa", c["BaseSatFit"])
            self.assertIn("lies \\BaseSatAgainstMeasured{} the largest bottom stress measured", c["BaseSatFit"])
            self.assertIn("\\DeepBottomJanssenSatStressPM{}~Pa", c["DeepSatIs"])
        self.assertIn("\\BaseFillOverLambda", paper_numbers.sat_clauses(self.RESOLVED, self.RESOLVED, True)["BaseSatFit"])
        self.assertIn("a Janssen length that the data do not resolve",
                      paper_numbers.sat_clauses(self.RESOLVED, self.RESOLVED, False)["BaseSatFit"])

    def test_not_resolved_says_so_with_no_unit_and_no_comparison(self):
        c = paper_numbers.sat_clauses(self.UNRESOLVED, self.UNRESOLVED, False)
        for key, text in c.items():
            self.assertIn("do not resolve", text, key)
            self.assertNotIn("SatStressPM", text, key)
            self.assertNotIn("SatAgainstMeasured", text, key)
            self.assertNotIn("n/a", text, key)
        self.assertNotIn("Pa", c["BaseSatOf"])
        self.assertNotIn("Pa", c["DeepSatIs"])
        # the data's own largest stress stands instead of the fit's distance from it
        self.assertIn("largest bottom stress measured in the case is \\ensuremath{463.5 \\pm 8.6}~Pa", c["BaseSatFit"])

    def test_one_repeat_puts_the_unit_before_its_note(self):
        # repeats: 1 read "a saturation stress of 1840 (one repeat) Pa" and "a Janssen length of 68.6 (one repeat) d"
        one = {"saturation_stress_Pa": {"value": 1840.0, "status": "one repeat", "n": 1},
               "lambda_m": {"value": 0.137, "status": "one repeat", "n": 1},
               "max_measured_stress_Pa": {"value": 600.0, "status": "one repeat", "n": 1}}
        c = paper_numbers.sat_clauses(one, one, True)
        self.assertIn("\\BaseBottomJanssenSatStress{}~Pa (one repeat)", c["BaseSatOf"])
        self.assertIn("\\BaseBottomJanssenSatStress{}~Pa (one repeat)", c["BaseSatFit"])
        self.assertIn("\\BaseBottomJanssenLambda{}~$d$ (one repeat)", c["BaseSatFit"])
        self.assertIn("\\DeepBottomJanssenSatStress{}~Pa (one repeat)", c["DeepSatIs"])
        for text in c.values():
            self.assertNotIn("PM", text)
        lam = paper_numbers.lambda_clauses(True, one=True)
        self.assertIn("\\BaseBottomJanssenLambda{}~$d$ (one repeat)", lam["BaseLambdaOf"])
        self.assertNotIn("PM", lam["BaseLambdaConclusion"])

    def test_the_deep_case_is_judged_on_its_own(self):
        c = paper_numbers.sat_clauses(self.RESOLVED, self.UNRESOLVED, True)
        self.assertIn("\\BaseBottomJanssenSatStressPM", c["BaseSatOf"])
        self.assertNotIn("SatStressPM", c["DeepSatIs"])


class LambdaClauses(unittest.TestCase):
    """The base case's Janssen length in the abstract, the Results and the conclusions: its value where resolved,
    never "n/a (no Janssen length) Janssen lengths" or "a Janssen length of not resolved d" (the ci record)."""

    def test_resolved_gives_the_value_and_the_reach(self):
        c = paper_numbers.lambda_clauses(True)
        self.assertIn("\\BaseBottomJanssenLambdaPM", c["BaseLambdaOf"])
        self.assertIn("\\BaseFillOverLambda", c["BaseLambdaConclusion"])

    def test_not_resolved_says_so_without_a_number(self):
        for key, text in paper_numbers.lambda_clauses(False).items():
            self.assertIn("do not resolve", text, key)
            self.assertNotIn("\\Base", text, key)


class OvershootSentence(unittest.TestCase):
    """The abstract's overshoot sentence is one short statement of the verdicts' counts; the numbers (largest ratio,
    the line, how it is averaged) are the Results' (\\ClaimOvershootCountsText), stated there once."""

    def test_detected_cases_are_counted_without_the_results_numbers(self):
        text = paper_numbers.overshoot_sentence(["D6"], ["D6", "D8"])
        self.assertIn("(an overshoot) in 1 of 2 cylinder cases.", text)
        for number in ("largest ratio", "mean over the repeats", "\\pm", "1.01"):
            self.assertNotIn(number, text)

    def test_one_repeat_names_why_a_case_is_not_resolved(self):
        text = paper_numbers.overshoot_sentence([], ["D6", "D8"], ["D6", "D8"], one_repeat=True)
        self.assertIn("one repeat gives no interval", text)
        several = paper_numbers.overshoot_sentence([], ["D6", "D8"], ["D6", "D8"])
        self.assertNotIn("one repeat", several)


class OvershootSentenceThirdState(unittest.TestCase):
    """The overshoot verdict has three states (janssen-fit: the 95 % interval of the largest M_app/M_fill above
    1 + tolerance, below it, or reaching it): a case not resolved is not counted as an overshoot."""

    def test_only_unresolved_cases_claim_no_overshoot_and_no_absence(self):
        text = paper_numbers.overshoot_sentence([], ["D8", "D12", "D16"], ["D8", "D12"])
        self.assertIn("No case's overshoot", text)
        self.assertIn("in 2 of 3 cylinder cases the repeats do not resolve it", text)
        self.assertNotIn("No case showed", text)
        self.assertNotIn("carried more than the weight (an overshoot) in", text)

    def test_detected_and_unresolved_are_both_counted(self):
        text = paper_numbers.overshoot_sentence(["D12"], ["D8", "D12", "D16"], ["D8"])
        self.assertIn("in 1 of 3 cylinder cases", text)
        self.assertIn("in 1 more the repeats do not resolve", text)

    def test_none_detected_none_unresolved(self):
        text = paper_numbers.overshoot_sentence([], ["D8", "D12"], [])
        self.assertEqual(text, "No case showed an overshoot of the floor force above the weight.")


class WeightFraction(unittest.TestCase):
    def test_a_floor_carrying_the_whole_weight_gives_one(self):
        # Bottom force = m g (g = 9.81 m/s^2): the floor carries all the weight, fraction 1, not g or 1/g.
        g = 9.81
        mass = np.array([0.5, 1.0, 2.0])
        run = {"batches": {"bottom_force_z_N": mass * g * np.array([1.0, 0.8, 0.5]), "mass_kg": mass},
               "material": {"gravity_m_s2": g}}
        np.testing.assert_allclose(paper_numbers.weight_fraction(run), [1.0, 0.8, 0.5], rtol=1e-12)


class DeepKWallClauses(unittest.TestCase):
    """k_wall deeper than one container diameter, in the abstract and the Results: the base case's mean and sd over
    slabs in math only where both are numbers, the range across cases only over two or more. The text set
    "$\\BaseKWallDeep\\pm\\BaseKWallDeepSd$" in math whatever they were ("0.66 +- n/a (fewer than two slabs)", its
    spaces lost in math mode) and "between \\KWallDeepMin{} and \\KWallDeepMax{}" for one case or none."""
    TWO = [("D6", [0.6, 0.7, 0.8]), ("D8", [0.5, 0.55])]

    def test_the_usual_study(self):
        c = paper_numbers.deep_k_wall_clauses([0.6, 0.7, 0.8], self.TWO)
        self.assertIn("$0.70\\pm0.10$ (mean and sd over slabs) in the base case", c["KWallDeepResults"])
        self.assertIn("between 0.53 and 0.70 across cases", c["KWallDeepResults"])
        self.assertIn("averages between 0.53 and 0.70 across cases", c["KWallDeepAbstract"])

    def test_one_base_slab_is_no_sd_in_math(self):
        c = paper_numbers.deep_k_wall_clauses([0.66], self.TWO)
        self.assertNotIn("\\pm", c["KWallDeepResults"])
        self.assertNotIn("n/a", c["KWallDeepResults"])
        self.assertIn("0.66 (one slab) in the base case", c["KWallDeepResults"])

    def test_one_case_is_no_range(self):
        c = paper_numbers.deep_k_wall_clauses([0.6, 0.7, 0.8], [("D6", [0.6, 0.7, 0.8]), ("D8", [])])
        for text in c.values():
            self.assertNotIn("between", text)
        self.assertIn("the only case with slabs that deep (\\texttt{D6})", c["KWallDeepAbstract"])
        self.assertNotIn("\t", "".join(c.values()))  # "\texttt" in a plain string is a tab and "exttt"
        named = paper_numbers.deep_k_wall_clauses([0.6], [("D6_deep", [0.6]), ("D8", [])])
        self.assertIn("(\\texttt{D6\\_deep})", named["KWallDeepAbstract"])
        self.assertIn("$k_\\mathrm{wall}$ averages", named["KWallDeepAbstract"])

    def test_no_case_deep_enough(self):
        c = paper_numbers.deep_k_wall_clauses([], [("D6", []), ("D8", [])])
        for text in c.values():
            self.assertNotIn("between", text)
            self.assertNotIn("n/a", text)
            self.assertIn("no case has a slab deeper than", text.lower())


class SlabMeanAndSd(unittest.TestCase):
    def test_the_sd_is_the_sample_standard_deviation(self):
        # k_wall 0.5 and 0.7 in two slabs: mean 0.6, sample sd 0.1 sqrt(2) = 0.14 (the n-denominator sd is 0.1).
        self.assertEqual(paper_numbers.slab_mean_and_sd([0.5, 0.7]), ("0.60", "0.14"))

    def test_the_mean_has_the_digits_of_the_sd(self):
        # The paper record's base case: mean 0.6600, sd 0.052. Both to two significant digits printed
        # "0.66 +- 0.052", the mean one digit short of its error; the mean goes to the sd's last digit.
        values = 0.66 + 0.052 * np.array([-1.0, 0.0, 1.0])  # sample sd exactly 0.052
        self.assertEqual(paper_numbers.slab_mean_and_sd(values), ("0.660", "0.052"))
        # A large sd: the mean is not given finer than the sd allows.
        self.assertEqual(paper_numbers.slab_mean_and_sd([0.5, 0.9]), ("0.70", "0.28"))

    def test_too_few_slabs_say_so(self):
        mean, sd = paper_numbers.slab_mean_and_sd([0.5])
        self.assertEqual(mean, "0.50")
        self.assertIn("fewer than two slabs", sd)
        self.assertIn("no slab deeper than D", paper_numbers.slab_mean_and_sd([])[0])


class DeepSharedBatches(unittest.TestCase):
    """Whether the deep fill is a sample of its own: in the paper record its first nine batches are bitwise the
    base case's (same seeds, same batch size), in the quick record none are (other batch sizes)."""
    BASE = [[400.7, 789.7, 996.7], [400.4, 770.0, 982.5]]

    def test_batches_equal_in_every_repeat_are_counted(self):
        deep = [r + [1100.0, 1150.0] for r in self.BASE]
        self.assertEqual(paper_numbers.shared_leading_batches(self.BASE, deep), 3)
        self.assertIn("not independent", paper_numbers.deep_shared_sentence(3, 3))

    def test_the_repeat_that_departs_first_decides(self):
        deep = [self.BASE[0] + [1100.0], [400.4, 771.0, 982.5, 1090.0]]  # second repeat departs at batch 2
        self.assertEqual(paper_numbers.shared_leading_batches(self.BASE, deep), 1)
        self.assertIn("its first batch is", paper_numbers.deep_shared_sentence(1, 3))
        self.assertIn("its first 2 batches are", paper_numbers.deep_shared_sentence(2, 3))

    def test_a_deep_fill_holding_the_whole_base_fill_says_so(self):
        # Shared batches as many as the base case has (the paper record's deep fill continues the base fill): the
        # sentence says the deep fill holds the base case's whole fill, not "its first 3 batches" (the mutation
        # audit, docs/physics.md §13: ">" for ">=" went unseen, the tests giving the count below the base's only).
        whole = paper_numbers.deep_shared_sentence(3, 3)
        self.assertIn("the base case's whole fill", whole)
        self.assertNotIn("first 3 batches", whole)
        self.assertNotIn("whole fill", paper_numbers.deep_shared_sentence(2, 3))

    def test_other_batches_share_none(self):
        deep = [[300.0, 600.0, 800.0, 900.0], [301.0, 602.0, 790.0, 905.0]]
        self.assertEqual(paper_numbers.shared_leading_batches(self.BASE, deep), 0)
        self.assertIn("separate fills", paper_numbers.deep_shared_sentence(0, 3))


class GivenValues(unittest.TestCase):
    """texnumbers.given, the form of a configured value (Table 1, the feeding protocol's thresholds): the digits
    the value has, no more. significant(x, 3) printed the seed paper's E = 10^7 Pa as 1.00e7 and the settling
    threshold 1e-4 as "0.000100"."""

    def test_configured_values_keep_only_their_digits(self):
        from texnumbers import given
        self.assertEqual(given(1e-4), "0.0001")
        self.assertEqual(given(0.001), "0.001")
        self.assertEqual(given(1.0e7), "\\ensuremath{10^{7}}")
        self.assertEqual(given(2.0e-5), "\\ensuremath{2\\times10^{-5}}")
        self.assertEqual(given(1.69e-5), "\\ensuremath{1.69\\times10^{-5}}")
        self.assertEqual(given(45000), "45{,}000")
        self.assertEqual(given(0.29), "0.29")
        self.assertEqual(given(0.0), "0")
        self.assertEqual(given(float("nan")), "n/a")


if __name__ == "__main__":
    unittest.main()
