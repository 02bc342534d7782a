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


if __name__ == "__main__":
    unittest.main()
