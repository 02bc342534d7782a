"""The README's comparison of two records (study/scripts/record_reproduction.py, compare_records): each
statement of one record is set beside the same statement of the other, "same" says whether the verdicts are
equal, and a statement the other record lacks is named as such. The records are written here from stated
verdicts, in the shape claims.py gives generated/claims.tex.

Run: /usr/bin/python3 -m unittest discover -s tests/reproduction (CTest: reproduction_janssen_rules).
"""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "study", "scripts"))
import record_reproduction as rr  # noqa: E402


def write_record(root, claims):
    """A record with only generated/claims.tex: claims is [(claim, verdict)]."""
    os.makedirs(os.path.join(root, "generated"))
    rows = "".join(f"{c} & measured & \\textbf{{{v}}} & rule \\\\\n" for c, v in claims)
    with open(os.path.join(root, "generated", "claims.tex"), "w") as f:
        f.write("\\newcommand{\\ClaimsTable}{%\n\\begin{tabular}{llll}\n\\hline\n"
                "claim & this reproduction & verdict & rule \\\\\n\\hline\n" + rows + "\\hline\n\\end{tabular}}\n")


class CompareRecords(unittest.TestCase):
    def test_same_changed_and_missing_statements(self):
        with tempfile.TemporaryDirectory() as tmp:
            paper, quick = os.path.join(tmp, "paper"), os.path.join(tmp, "quick")
            write_record(paper, [("The stress saturates", "holds"), ("k decreases with depth", "holds"),
                                 ("A new claim", "does not hold")])
            write_record(quick, [("The stress saturates", "holds"), ("k decreases with depth", "not resolved")])
            lines = rr.compare_records(paper, quick, "quick")
        self.assertEqual(lines[0], "1 of 3 verdicts are the same in both records.")
        rows = {line.split(" | ")[1]: line for line in lines if line.startswith("| seed paper's claim")}
        self.assertTrue(rows["The stress saturates"].endswith("| **holds** | holds | yes |"))
        self.assertTrue(rows["k decreases with depth"].endswith("| **holds** | not resolved | no |"))
        self.assertTrue(rows["A new claim"].endswith("| (not in that record) | no |"))

    def test_a_record_without_verdicts_is_named(self):
        with tempfile.TemporaryDirectory() as tmp:
            paper = os.path.join(tmp, "paper")
            write_record(paper, [("The stress saturates", "holds")])
            empty = os.path.join(tmp, "empty")
            os.makedirs(empty)
            self.assertEqual(rr.compare_records(paper, empty, "empty"), [f"(no verdicts in {empty})"])


class LatexToMarkdown(unittest.TestCase):
    """A record's README copies the claims' cells into Markdown: no TeX reference may survive, and a number
    beside a symbol must not become "$$", which Markdown reads as display math."""

    def test_references_become_labels(self):
        text = rr.latex_to_markdown(r"through the origin, Eq.~\eqref{eq:janssen}; Table~\ref{tab:trends}, "
                                    r"Fig.~\ref{fig:saturation}")
        self.assertNotIn("\\", text)
        self.assertIn("Eq. `janssen`", text)
        self.assertIn("Table `trends`", text)
        self.assertIn("Fig. `saturation`", text)

    def test_an_intercept_cell_keeps_its_maths_apart(self):
        # claims.py writes the intercept as $c_0$\,=\,\ensuremath{...}
        text = rr.latex_to_markdown(r"$c_0$\,=\,\ensuremath{150 \pm 110}~Pa, 95\,\% interval")
        self.assertEqual(text, r"$c_0$ = $150 \pm 110$ Pa, 95 % interval")
        self.assertNotIn("$$", text)


if __name__ == "__main__":
    unittest.main()


class JanssenComparisons(unittest.TestCase):
    """The record's trend lines beside its Janssen table: Janssen's sigma_sat(D) and lambda(D) and the preferred
    model's, on which the claims judge the same trends (study.json trends)."""

    def test_the_preferred_models_lines_are_listed_beside_janssens(self):
        import json
        line = {"slope": {"value": 2.0, "std_error": 0.1}, "intercept": {"value": 0.01, "std_error": 0.002},
                "reduced_chi2": 1.2, "n_points": 4}
        study = {"cases": [{"case": "D8", "diameter_m": 0.016, "wall_friction": 0.3, "particle_diameter_m": 0.002,
                            "summary": {"bottom": {"janssen": {}}, "profile": {"janssen": {}}}}],
                 "trends": [{"source": "bottom", "relation": r, "group": "0.3", "fit": line}
                            for r in ("lambda_vs_diameter", "preferred_lambda_vs_diameter",
                                      "preferred_saturation_stress_vs_diameter", "janssen_k_vs_diameter")]}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "study.json")
            with open(path, "w") as f:
                json.dump(study, f)
            lines = rr.janssen_comparisons(path)
        rows = [l for l in lines if l.startswith("| bottom |")]
        relations = [r.split(" | ")[1] for r in rows]
        self.assertEqual(relations, ["lambda_vs_diameter", "preferred_lambda_vs_diameter",
                                     "preferred_saturation_stress_vs_diameter"])  # k is not a Janssen line here
        self.assertIn(" m |", rows[1])  # lambda's intercept in m
