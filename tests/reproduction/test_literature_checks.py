"""The literature comparison of study/scripts/literature_checks.py (the reproduction record's README) on
synthetic data: a number whose interval overlaps the expected range is "inside", one whose interval lies
beside it is "outside", and one that cannot decide (no value, no interval, an interval wider than the range)
is "not resolved". Inputs are written here in janssen-fit's repeat-summary shape (docs/fit.md) from stated
truths, never copied from program output.

Run: /usr/bin/python3 -m unittest discover -s tests/reproduction (CTest: reproduction_janssen_rules).
"""
import importlib.util
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location(
    "literature_checks", os.path.join(HERE, "..", "..", "study", "scripts", "literature_checks.py"))
lc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(lc)

D = 2e-3  # particle diameter (m)


def summary(value, half_width, n=4):
    """A repeat summary with a symmetric 95 % interval (janssen-fit: mean +- t95 sd/sqrt(n))."""
    return {"value": value, "ci95": [value - half_width, value + half_width], "n": n, "status": "ok",
            "std_error": half_width / 3.18}


def case(name, diameter_d, friction, depth_d, sigma_sat, lam_d, l_d, k_inf, mobilisation, phi):
    return {"case": name, "particle_diameter_m": D, "diameter_m": diameter_d * D, "wall_friction": friction,
            "bulk_packing_fraction": phi,
            "summary": {"bottom": {"janssen": {"saturation_stress_Pa": sigma_sat, "lambda_m": lam_d}},
                        "profile": {"modified_hydrostatic": {"hydrostatic_depth_m": l_d}},
                        "stress_ratio": {"k_wall": {"k_inf": k_inf, "max_depth_m": {"value": depth_d * D}}},
                        "wall": {"mean_mobilisation": mobilisation}}}


class Judge(unittest.TestCase):
    def test_inside_when_the_interval_overlaps_the_range(self):
        # 1300 +- 150 Pa against 800-1400 Pa: the mean itself is inside.
        self.assertEqual(lc.judge(summary(1300, 150), 800, 1400)[0], lc.INSIDE)
        # 1500 +- 150: the mean is beyond 1400 but the interval reaches 1350, so the data cannot say outside.
        self.assertEqual(lc.judge(summary(1500, 150), 800, 1400)[0], lc.INSIDE)

    def test_outside_when_the_interval_lies_beside_the_range(self):
        self.assertEqual(lc.judge(summary(1600, 150), 800, 1400)[0], lc.OUTSIDE)  # 1450..1750
        self.assertEqual(lc.judge(summary(0.38, 0.09), 0.9, 1.0)[0], lc.OUTSIDE)  # 0.29..0.47

    def test_lengths_are_scaled_to_particle_diameters(self):
        # lambda = 60 mm = 30 d, interval 28..32 d: inside 24-42 d; 100 mm = 50 d is outside.
        self.assertEqual(lc.judge(summary(0.060, 0.004), 24, 42, 1 / D)[0], lc.INSIDE)
        self.assertEqual(lc.judge(summary(0.100, 0.004), 24, 42, 1 / D)[0], lc.OUTSIDE)

    def test_not_resolved_when_the_number_cannot_decide(self):
        self.assertEqual(lc.judge({"value": None, "status": "not resolved"}, 0.4, 0.7)[0], lc.UNRESOLVED)
        self.assertEqual(lc.judge({"value": 0.5, "ci95": None, "status": "one repeat"}, 0.4, 0.7)[0],
                         lc.UNRESOLVED)
        self.assertEqual(lc.judge(None, 0.4, 0.7)[0], lc.UNRESOLVED)
        # 0.55 +- 0.5: an interval of width 1.0 against a range of width 0.3 would overlap whatever the truth.
        self.assertEqual(lc.judge(summary(0.55, 0.5), 0.4, 0.7)[0], lc.UNRESOLVED)

    def test_a_pooled_number_is_judged_on_its_value(self):
        self.assertEqual(lc.judge(0.62, 0.60, 0.64)[0], lc.INSIDE)
        self.assertEqual(lc.judge(0.575, 0.60, 0.64)[0], lc.OUTSIDE)


class Rows(unittest.TestCase):
    def study(self):
        # A D20 case built inside every range, a deep D20 case built outside all of them (it must not be the
        # one compared: the basic case is the shallower fill), and a D8 case.
        base = case("D20", 20, 0.3, 125, summary(1100, 100), summary(0.066, 0.004), summary(0.030, 0.003),
                    summary(0.55, 0.05), summary(0.95, 0.02), 0.62)
        deep = case("D20_deep", 20, 0.3, 222, summary(3000, 100), summary(0.2, 0.004), summary(0.1, 0.004),
                    summary(0.1, 0.05), summary(0.2, 0.02), 0.5)
        small = case("D8", 8, 0.3, 125, summary(500, 50), summary(0.03, 0.004), summary(0.01, 0.004),
                     summary(0.6, 0.05), summary(0.4, 0.02), 0.55)
        return {"cases": [deep, small, base]}

    def test_the_basic_case_is_compared_and_every_row_is_inside(self):
        rows = lc.verdict_rows(self.study())
        self.assertEqual(len(rows), 6)
        for what, _, _, text, verdict in rows:
            self.assertTrue(text.startswith("D20 (D = 20 d):"), text)
            self.assertEqual(verdict, lc.INSIDE, what)

    def test_a_case_outside_every_range_gives_outside(self):
        study = self.study()
        study["cases"] = [c for c in study["cases"] if c["case"] != "D20"]  # only the deep fill is left
        rows = lc.verdict_rows(study)
        self.assertTrue(all(text.startswith("D20_deep (D = 20 d):") for _, _, _, text, _ in rows))
        self.assertEqual([v for *_, v in rows], [lc.OUTSIDE] * 6)

    def test_a_profile_without_the_basic_case_compares_only_the_numbers_without_a_scale(self):
        # The D8 case: sigma_sat and lambda cannot be set beside values for D = 20 d; l/D = 10 mm / 16 mm =
        # 0.625 (inside 0.5-1), k_inf 0.6 (inside), mobilisation 0.4 (outside 0.9-1), phi 0.55 (outside).
        study = {"cases": [c for c in self.study()["cases"] if c["case"] == "D8"]}
        rows = lc.verdict_rows(study)
        self.assertEqual([v for *_, v in rows],
                         [lc.UNRESOLVED, lc.UNRESOLVED, lc.INSIDE, lc.INSIDE, lc.OUTSIDE, lc.OUTSIDE])
        self.assertIn("no case at D = 20 d", rows[0][3])
        self.assertTrue(rows[2][3].startswith("D8 (D = 8 d):"))

    def test_the_packing_fraction_is_judged_on_its_repeat_interval(self):
        # study.json gives phi's repeat summary beside the bare mean: 0.595 +- 0.008 reaches 0.60 (inside), and
        # the text names the interval and the repeats instead of "pooled, no repeat interval".
        study = self.study()
        base = next(c for c in study["cases"] if c["case"] == "D20")
        base["bulk_packing_fraction"] = 0.595
        self.assertEqual(lc.verdict_rows(study)[5][4], lc.OUTSIDE)  # the bare mean alone lies below 0.60
        base["bulk_packing_fraction_over_repeats"] = summary(0.595, 0.008)
        row = lc.verdict_rows(study)[5]
        self.assertEqual(row[4], lc.INSIDE)
        self.assertIn("95 % interval", row[3])
        self.assertIn("(4 repeats)", row[3])

    def test_the_case_closest_to_the_basic_diameter_stands_in(self):
        study = self.study()
        far = case("D12", 12, 0.3, 125, None, None, summary(0.012, 0.001), None, None, 0.6)
        other_friction = case("D20_mu0.5", 20, 0.5, 125, None, None, None, None, None, 0.6)
        study["cases"] = [c for c in study["cases"] if c["case"] == "D8"] + [far, other_friction]
        rows = lc.verdict_rows(study)
        self.assertTrue(rows[2][3].startswith("D12 (D = 12 d):"), rows[2][3])  # 12 d is nearer 20 d than 8 d


if __name__ == "__main__":
    unittest.main()
