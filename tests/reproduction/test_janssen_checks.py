"""The Janssen rules of study/scripts/janssen_checks.py (the reproduction record's README) on synthetic data:
each rule must hold on data built to satisfy it, fail on data built to violate it, and say "not resolved"
where the data cannot decide. Inputs are written here in janssen-fit's JSON shape (docs/fit.md) from stated
truths, never copied from program output.

Run: /usr/bin/python3 -m unittest discover -s tests/reproduction (CTest: reproduction_janssen_rules).
"""
import importlib.util
import math
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location(
    "janssen_checks", os.path.join(HERE, "..", "..", "study", "scripts", "janssen_checks.py"))
jc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(jc)


def line_fit(points, sigma):
    """Weighted least squares y = a + b x with equal errors sigma (the closed form), in the shape of
    janssen-fit's trend fit: slope and intercept with standard errors."""
    n = len(points)
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    xm, ym = sum(xs) / n, sum(ys) / n
    sxx = sum((x - xm) ** 2 for x in xs)
    b = sum((x - xm) * (y - ym) for x, y in points) / sxx
    a = ym - b * xm
    se_b = sigma / math.sqrt(sxx)
    se_a = sigma * math.sqrt(1 / n + xm ** 2 / sxx)
    return {"fit": {"slope": {"value": b, "std_error": se_b}, "intercept": {"value": a, "std_error": se_a},
                    "n_points": n}}


DIAMETERS = [0.016, 0.024, 0.032, 0.040, 0.048]  # 8-24 d at d = 2 mm, as in the paper profile


class Proportional(unittest.TestCase):
    def test_holds_for_a_line_through_the_origin(self):
        # Janssen at rho_b g = 1.5e4 N/m^3, mu_w = 0.3, k = 0.5: sigma_sat = 1.5e4 D / 0.6; 1 % errors.
        trend = line_fit([(D, 2.5e4 * D) for D in DIAMETERS], sigma=10.0)
        self.assertEqual(jc.proportional(trend)[0], jc.HOLDS)

    def test_fails_for_an_offset_line(self):
        # The same slope plus 500 Pa at D = 0: the intercept is 500 Pa against a standard error of ~16 Pa.
        trend = line_fit([(D, 500 + 2.5e4 * D) for D in DIAMETERS], sigma=10.0)
        verdict, text = jc.proportional(trend)
        self.assertEqual(verdict, jc.FAILS, text)

    def test_fails_for_a_falling_line(self):
        trend = line_fit([(D, 2000 - 2.5e4 * D) for D in DIAMETERS], sigma=10.0)
        self.assertEqual(jc.proportional(trend)[0], jc.FAILS)

    def test_not_resolved_when_the_slope_is_lost_in_the_errors(self):
        # A slope of 2.5e4 Pa/m over 0.032 m of D is 800 Pa; errors of 5000 Pa hide it.
        trend = line_fit([(D, 2.5e4 * D) for D in DIAMETERS], sigma=5000.0)
        self.assertEqual(jc.proportional(trend)[0], jc.UNRESOLVED)

    def test_not_resolved_with_two_cases(self):
        # Two points fix a line exactly: its intercept cannot be tested, even with tiny errors.
        trend = line_fit([(D, 500 + 2.5e4 * D) for D in DIAMETERS[:2]], sigma=1.0)
        self.assertEqual(jc.proportional(trend)[0], jc.UNRESOLVED)

    def test_the_level_is_two_standard_errors_without_a_quantile(self):
        # No quantile_95 in the fit: the level is SIGMAS = 2 s.e. (the docstring's "at least two standard errors").
        # A slope 1.5 s.e. above 0 is not resolved, and an intercept 1.5 s.e. from 0 is 0 at that level: a rule
        # read at 1 s.e. would call the first resolved and the second "does not hold".
        slope = line_fit([(D, 2.5e4 * D) for D in DIAMETERS], sigma=10.0)
        slope["fit"]["slope"]["value"] = 1.5 * slope["fit"]["slope"]["std_error"]
        verdict, text = jc.proportional(slope)
        self.assertEqual(verdict, jc.UNRESOLVED, text)
        self.assertIn("within 2 s.e. of 0", text)
        offset = line_fit([(D, 2.5e4 * D) for D in DIAMETERS], sigma=10.0)
        offset["fit"]["intercept"]["value"] = 1.5 * offset["fit"]["intercept"]["std_error"]
        self.assertEqual(jc.proportional(offset)[0], jc.HOLDS)

    def test_the_fits_quantile_sets_the_level(self):
        # Four cases whose scatter set the errors (nu = 2, t(0.975, 2) = 4.30): a slope 3 s.e. above 0 does not
        # show its sign at 95 %, and an intercept 3 s.e. from 0 is not shown to be off 0. Read at a fixed 2 s.e.,
        # the first was "holds" territory and the second "does not hold".
        t2 = 4.302652729749462
        slope = line_fit([(D, 2.5e4 * D) for D in DIAMETERS[:4]], sigma=10.0)
        slope["fit"]["slope"]["value"] = 3.0 * slope["fit"]["slope"]["std_error"]
        slope["fit"]["slope"]["quantile_95"] = slope["fit"]["intercept"]["quantile_95"] = t2
        self.assertEqual(jc.proportional(slope)[0], jc.UNRESOLVED)
        offset = line_fit([(D, 2.5e4 * D) for D in DIAMETERS[:4]], sigma=10.0)
        offset["fit"]["intercept"]["value"] = 3.0 * offset["fit"]["intercept"]["std_error"]
        offset["fit"]["slope"]["quantile_95"] = offset["fit"]["intercept"]["quantile_95"] = t2
        self.assertEqual(jc.proportional(offset)[0], jc.HOLDS)
        # Without quantiles (an older study.json), 2 s.e.: the same offset does not hold.
        del offset["fit"]["slope"]["quantile_95"], offset["fit"]["intercept"]["quantile_95"]
        self.assertEqual(jc.proportional(offset)[0], jc.FAILS)


def k_summary(value, se, n=4):
    t95 = {2: 12.706, 3: 4.303, 4: 3.182}[n]
    return {"value": value, "std_error": se, "n": n, "t_quantile_95": t95, "status": "ok"}


class ProportionalOnEveryEstimate(unittest.TestCase):
    """(a) and (b) judged on each estimate with a line, as the paper's scalings table judges them: a constant k puts
    Janssen's sigma_sat, the preferred model's and the measured plateau (lambda: Janssen's and the preferred
    model's) through the origin, so one estimate's line off the origin breaks the prediction."""

    def study(self, lines):
        """A study.json with bottom trends at mu_w = 0.3: `lines` maps a relation to its trend fit."""
        return {"trends": [dict(fit, relation=rel, source="bottom", group="0.3") for rel, fit in lines.items()]}

    def through_origin(self):
        return line_fit([(D, 2.5e4 * D) for D in DIAMETERS], sigma=10.0)

    def offset(self):
        # 500 Pa at D = 0 against a standard error of ~16 Pa: off the origin at ~30 s.e.
        return line_fit([(D, 500 + 2.5e4 * D) for D in DIAMETERS], sigma=10.0)

    def test_holds_when_every_estimate_passes_through_the_origin(self):
        study = self.study({"saturation_stress_vs_diameter": self.through_origin(),
                            "preferred_saturation_stress_vs_diameter": self.through_origin(),
                            "plateau_stress_vs_diameter": self.through_origin()})
        verdict, text = jc.proportional_estimates(study, "saturation_stress_vs_diameter", "0.3")
        self.assertEqual(verdict, jc.HOLDS, text)
        self.assertIn("measured plateau:", text)

    def test_fails_when_one_estimate_misses_the_origin(self):
        # Janssen's line alone would hold; the preferred model's, 500 Pa off, breaks the constant k.
        study = self.study({"saturation_stress_vs_diameter": self.through_origin(),
                            "preferred_saturation_stress_vs_diameter": self.offset()})
        verdict, text = jc.proportional_estimates(study, "saturation_stress_vs_diameter", "0.3")
        self.assertEqual(verdict, jc.FAILS, text)
        self.assertIn("no line of the measured plateau", text)
        lam = self.study({"lambda_vs_diameter": self.through_origin(), "preferred_lambda_vs_diameter": self.offset()})
        self.assertEqual(jc.proportional_estimates(lam, "lambda_vs_diameter", "0.3")[0], jc.FAILS)
        rows = jc.verdict_rows(self.study({"saturation_stress_vs_diameter": self.through_origin(),
                                           "preferred_saturation_stress_vs_diameter": self.offset(),
                                           "lambda_vs_diameter": self.through_origin()}))
        self.assertEqual([r[2] for r in rows[:2]], [jc.FAILS, jc.HOLDS])

    def test_not_resolved_when_an_estimate_cannot_decide(self):
        # Janssen's holds, the preferred model's slope is lost in its errors: neither holds nor fails as a whole.
        lost = line_fit([(D, 2.5e4 * D) for D in DIAMETERS], sigma=5000.0)
        study = self.study({"lambda_vs_diameter": self.through_origin(), "preferred_lambda_vs_diameter": lost})
        self.assertEqual(jc.proportional_estimates(study, "lambda_vs_diameter", "0.3")[0], jc.UNRESOLVED)

    def test_janssen_alone_where_the_study_has_no_other_line(self):
        # An older study.json: only Janssen's trend; its verdict is the prediction's, its text unlabelled.
        study = self.study({"saturation_stress_vs_diameter": self.offset()})
        verdict, text = jc.proportional_estimates(study, "saturation_stress_vs_diameter", "0.3")
        self.assertEqual(verdict, jc.FAILS)
        self.assertTrue(text.startswith("slope"), text)
        self.assertEqual(jc.proportional_estimates({"trends": []}, "lambda_vs_diameter", "0.3")[0], jc.UNRESOLVED)


class KAgreement(unittest.TestCase):
    def test_holds_when_the_two_k_agree_within_errors(self):
        # Differences of 0.01 against a combined error of hypot(0.02, 0.02) * 3.18 = 0.09.
        cases = [(f"c{i}", k_summary(0.50 + 0.01, 0.02), k_summary(0.50, 0.02)) for i in range(5)]
        self.assertEqual(jc.k_agreement(cases)[0], jc.HOLDS)

    def test_fails_when_the_fit_k_is_far_from_the_wall_k(self):
        # k_fit 0.2 against k_wall 0.5: 0.3 apart, ten times the combined 95 % half-width of 0.03.
        cases = [(f"c{i}", k_summary(0.2, 0.003), k_summary(0.5, 0.003)) for i in range(5)]
        verdict, text, rows = jc.k_agreement(cases)
        self.assertEqual(verdict, jc.FAILS, text)
        self.assertTrue(all(r[3] is False for r in rows))

    def test_the_majority_decides(self):
        agree = [(f"a{i}", k_summary(0.5, 0.01), k_summary(0.5, 0.01)) for i in range(2)]
        disagree = [(f"d{i}", k_summary(0.2, 0.001), k_summary(0.5, 0.001)) for i in range(3)]
        self.assertEqual(jc.k_agreement(agree + disagree)[0], jc.FAILS)
        self.assertEqual(jc.k_agreement(disagree[:1] + agree)[0], jc.HOLDS)

    def test_a_tie_is_not_resolved(self):
        # Two cases agree, two disagree: neither most agree nor most disagree (the rule's "on a tie").
        agree = [(f"a{i}", k_summary(0.5, 0.01), k_summary(0.5, 0.01)) for i in range(2)]
        disagree = [(f"d{i}", k_summary(0.2, 0.001), k_summary(0.5, 0.001)) for i in range(2)]
        verdict, text, _ = jc.k_agreement(agree + disagree)
        self.assertEqual(verdict, jc.UNRESOLVED, text)
        self.assertIn("agree in 2 of 4 cases", text)
        self.assertIn("(a tie)", text)

    def test_not_resolved_without_errors(self):
        # One repeat per case: no standard errors, so no test; a pair of one repeat (no error) gives none either.
        one = {"value": 0.5, "std_error": None, "n": 1, "status": "one repeat"}
        self.assertEqual(jc.k_agreement([("c", one, one)])[0], jc.UNRESOLVED)
        self.assertEqual(jc.k_agreement([("c", one, one, one)])[0], jc.UNRESOLVED)


def summary_of(values):
    """janssen-fit's repeat summary S of per-repeat values: mean, sd/sqrt(n), t(0.975, n - 1)."""
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return {"value": mean, "std_error": sd / math.sqrt(n), "sd": sd, "n": n,
            "t_quantile_95": {2: 12.706, 3: 4.303, 4: 3.182}[n], "status": "ok"}


def correlated_case(name, offset, own_fit, own_wall):
    """One case of four repeats whose k_fit and k_wall share each fill's shift e_i (a fill that packs differently
    moves lambda and the wall stresses together): k_fit,i = 0.50 + offset + e_i + own_fit[i], k_wall,i = 0.50 + e_i +
    own_wall[i]. Returns (name, S of k_fit, S of k_wall, S of the per-repeat differences)."""
    shifts = (0.06, -0.05, 0.08, -0.09)
    fit = [0.50 + offset + e + o for e, o in zip(shifts, own_fit)]
    wall = [0.50 + e + o for e, o in zip(shifts, own_wall)]
    return name, summary_of(fit), summary_of(wall), summary_of([f - w for f, w in zip(fit, wall)])


class KAgreementPaired(unittest.TestCase):
    """Rule (c) on the difference paired by repeat (summary/paired_differences/k_from_bottom_fit_minus_k_wall_measured):
    the shared shifts (sd ~0.08, se ~0.04 per k) cancel in the pair, whose own noise is ~0.004 per repeat."""

    OWN_FIT, OWN_WALL = (0.002, -0.003, 0.001, 0.0), (-0.001, 0.002, 0.002, -0.002)

    def test_an_offset_the_independent_errors_hide_is_a_disagreement(self):
        # k_fit 0.05 above k_wall in every repeat: hypot(se_fit, se_wall) ~0.059, so t95 * that ~0.19 would call it
        # agreement; the pair's error is ~0.0018 (t95 * se ~0.0057), and 0.05 lies ~9 times beyond it.
        cases = [correlated_case(f"c{i}", 0.05, self.OWN_FIT, self.OWN_WALL) for i in range(3)]
        name, fit, wall, pair = cases[0]
        independent = 3.182 * math.hypot(fit["std_error"], wall["std_error"])
        self.assertLess(abs(fit["value"] - wall["value"]), independent)  # the old rule's "agree"
        self.assertGreater(abs(pair["value"]), 5 * pair["t_quantile_95"] * pair["std_error"])
        self.assertEqual(jc.k_agreement([c[:3] for c in cases])[0], jc.HOLDS)  # without the pair: lenient
        verdict, text, rows = jc.k_agreement(cases)
        self.assertEqual(verdict, jc.FAILS, text)
        self.assertEqual([r[3] for r in rows], [False] * 3)
        self.assertEqual([r[4] for r in rows], [jc.PAIRED] * 3)
        self.assertIn("(paired by repeat)", text)

    def test_a_pair_inside_its_interval_agrees(self):
        # No offset: the per-repeat differences 0.003, -0.005, -0.001, 0.002 (mean -0.00025) are well inside
        # t95 * se ~0.0057 of 0.
        cases = [correlated_case(f"c{i}", 0.0, self.OWN_FIT, self.OWN_WALL) for i in range(3)]
        verdict, text, rows = jc.k_agreement(cases)
        self.assertEqual(verdict, jc.HOLDS, text)
        self.assertEqual([r[3] for r in rows], [True] * 3)
        # The pair's own t95 decides: at |d| = 2.5 se the pair's t(0.975, 3) = 3.18 agrees, the default 1.96 does not.
        pair = {"value": 0.025, "std_error": 0.01, "t_quantile_95": 3.182}
        k = k_summary(0.5, 0.05)
        self.assertEqual(jc.k_agreement([("c", k, k, pair)])[0], jc.HOLDS)
        self.assertEqual(jc.k_agreement([("c", k, k, dict(pair, t_quantile_95=None))])[0], jc.FAILS)

    def test_without_the_pair_the_errors_are_taken_as_independent(self):
        # An older case JSON: no pair (absent, or None from verdict_rows' .get): the quadrature rule and its name.
        cases = [correlated_case(f"c{i}", 0.05, self.OWN_FIT, self.OWN_WALL) for i in range(3)]
        for older in ([c[:3] for c in cases], [c[:3] + (None,) for c in cases]):
            verdict, text, rows = jc.k_agreement(older)
            self.assertEqual(verdict, jc.HOLDS, text)
            self.assertIn("(errors taken as independent)", text)
            self.assertEqual([r[4] for r in rows], [jc.INDEPENDENT] * 3)
        # Mixed: each case on its own error, and the text counts both.
        verdict, text, rows = jc.k_agreement(cases[:1] + [c[:3] for c in cases[1:]])
        self.assertEqual([r[3] for r in rows], [False, True, True])
        self.assertIn("paired by repeat in 1, errors taken as independent in 2", text)

    def test_the_record_table_reads_the_pair_from_the_case_summary(self):
        cases = [correlated_case(f"c{i}", 0.05, self.OWN_FIT, self.OWN_WALL) for i in range(3)]

        def study(with_pair):
            out = []
            for name, fit, wall, pair in cases:
                summary = {"stress_ratios": {"k_from_bottom_fit": fit, "k_wall_measured": wall}}
                if with_pair:
                    summary["paired_differences"] = {"k_from_bottom_fit_minus_k_wall_measured": pair}
                out.append({"case": name, "summary": summary})
            return {"trends": [], "cases": out}

        paired, older = jc.verdict_rows(study(True))[2], jc.verdict_rows(study(False))[2]
        self.assertEqual(paired[2], jc.FAILS, paired[1])
        self.assertIn("paired by repeat", paired[1])
        self.assertEqual(older[2], jc.HOLDS, older[1])
        self.assertIn("errors taken as independent", older[1])


class Table1(unittest.TestCase):
    def test_rows_and_math_survive(self):
        tex = ("\\begin{tabular}{ll}\n\\hline\n & \\multicolumn{1}{c}{x} \\\\\nVariable & value \\\\\n\\hline\n"
               "Number & 45{,}000 \\\\\nModulus & \\ensuremath{1.00\\times10^{7}} Pa \\\\\n\\end{tabular}\n")
        md = jc.tabular_to_markdown(tex, header=["variable", "value"])
        self.assertEqual(md[0], "| variable | value |")
        self.assertEqual(md[2], "| Number | 45,000 |")
        self.assertEqual(md[3], "| Modulus | $1.00\\times10^{7}$ Pa |")


if __name__ == "__main__":
    unittest.main()
