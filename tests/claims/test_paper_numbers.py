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

ONE = {"n": 1, "value": 1.2, "std_error": None, "ci95": None, "status": "one repeat"}
TWO = {"n": 2, "value": 1.2, "std_error": 0.05, "ci95": [0.56, 1.84], "status": "ok"}
D = 2.0e-3  # the particle diameter of the scenes, m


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


class OvershootSentence(unittest.TestCase):
    def test_one_repeat_is_named_not_an_error_lost(self):
        text = paper_numbers.overshoot_sentence(["D6"], ["D6", "D8"], "$D = 6\\,d$", ONE)
        self.assertIn("1.20 (one repeat)", text)
        self.assertNotIn("s.e.", text)
        self.assertNotIn("mean over the repeats", text)  # one repeat has no mean over repeats
        self.assertIn("in 1 of 2 cylinder cases", text)

    def test_several_repeats_give_the_error(self):
        text = paper_numbers.overshoot_sentence(["D6"], ["D6", "D8"], "$D = 6\\,d$", TWO)
        self.assertIn("\\pm", text)
        self.assertIn("mean over the repeats of each repeat's largest ratio", text)

    def test_no_overshoot_with_one_repeat(self):
        text = paper_numbers.overshoot_sentence([], ["D6", "D8"], "$D = 6\\,d$", dict(ONE, value=0.9))
        self.assertIn("in its one repeat", text)
        self.assertIn("0.900 (one repeat)", text)


class WeightFraction(unittest.TestCase):
    def test_a_floor_carrying_the_whole_weight_gives_one(self):
        # Bottom force = m g (g = 9.81 m/s^2): the floor carries all the weight, fraction 1, not g or 1/g.
        g = 9.81
        mass = np.array([0.5, 1.0, 2.0])
        run = {"batches": {"bottom_force_z_N": mass * g * np.array([1.0, 0.8, 0.5]), "mass_kg": mass},
               "material": {"gravity_m_s2": g}}
        np.testing.assert_allclose(paper_numbers.weight_fraction(run), [1.0, 0.8, 0.5], rtol=1e-12)


class SlabMeanAndSd(unittest.TestCase):
    def test_the_sd_is_the_sample_standard_deviation(self):
        # k_wall 0.5 and 0.7 in two slabs: mean 0.6, sample sd 0.1 sqrt(2) = 0.14 (the n-denominator sd is 0.1).
        self.assertEqual(paper_numbers.slab_mean_and_sd([0.5, 0.7]), ("0.60", "0.14"))

    def test_too_few_slabs_say_so(self):
        mean, sd = paper_numbers.slab_mean_and_sd([0.5])
        self.assertEqual(mean, "0.50")
        self.assertIn("fewer than two slabs", sd)
        self.assertIn("no slab deeper than D", paper_numbers.slab_mean_and_sd([])[0])


if __name__ == "__main__":
    unittest.main()
