"""study/scripts/resolved_counts.py on case files written here: every status in the summary tree is counted
once, in nested objects and lists, by path; a folder without case files is refused.

Run: /usr/bin/python3 -m unittest discover -s tests/reproduction (CTest: reproduction_janssen_rules).
"""
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "study", "scripts"))
import resolved_counts  # noqa: E402


class ResolvedCounts(unittest.TestCase):
    def test_counts_every_status_by_path(self):
        with tempfile.TemporaryDirectory() as tmp:
            os.mkdir(os.path.join(tmp, "fits"))
            cases = {
                "A": {"bottom": {"lambda_m": {"status": "ok", "value": 1.0},
                                 "k": {"status": "not resolved", "value": None}},
                      "stress_ratio": {"k_wall": {"status": "not resolved", "k_inf": {"status": "not resolved"}}},
                      "list": [{"status": "ok"}, {"status": "resolved"}], "n_repeats": 3},
                "B": {"bottom": {"lambda_m": {"status": "not resolved"}, "k": {"status": "ok"}}},
            }
            for name, summary in cases.items():
                with open(os.path.join(tmp, "fits", name + ".json"), "w") as f:
                    json.dump({"summary": summary, "repeats": [{"status": "ignored: not under summary"}]}, f)
            n, counts, by_path = resolved_counts.record_counts(tmp)
        self.assertEqual(n, 2)
        self.assertEqual(counts, {"ok": 3, "resolved": 1, "not resolved": 4})
        self.assertEqual(by_path[("bottom/lambda_m", "not resolved")], 1)
        self.assertEqual(by_path[("stress_ratio/k_wall/k_inf", "not resolved")], 1)
        self.assertEqual(by_path[("list", "ok")], 1)

    def test_a_folder_without_case_files_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp, self.assertRaises(SystemExit) as e:
            resolved_counts.record_counts(tmp)
        self.assertIn("no case files", str(e.exception))


if __name__ == "__main__":
    unittest.main()
