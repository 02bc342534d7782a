#!/usr/bin/python3
"""The selection threshold's study (study/scripts/selection_sensitivity.py) on hand-made case files.

* A profile delta of 3 in every repeat is justified at threshold 2 and not at 4: the case's preferred model flips
  from modified_hydrostatic to janssen and its "hydrostatic" verdict from holds to does not hold; the first
  threshold that moves it is exactly 3 (delta > X is strict: a delta equal to the threshold is not justified).
* The tie rule of case_summary_json (src/fit/case_analysis.cpp): two modified models justified in equally many
  repeats give the first, modified_hydrostatic, whatever their deltas; the one justified in more repeats wins.
* The reproduction check: a case whose recorded preferred model disagrees with the mirror stops the script
  (exit 1, naming the case and key); a mirror that drops the l-resolved condition fails on a case where a model
  is justified but its l is not resolved (the true mirror passes it); and the mirror reproduces every committed
  record (reproduction/<profile>/fits) at its own threshold; a generated/claims.json beside the folder whose
  hydrostatic verdict differs from the recomputed one stops it too.
* A case file without repeats is refused, naming the key.
"""
import contextlib
import glob
import io
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "study", "scripts"))
import selection_sensitivity as ss  # noqa: E402

MH, MS = "modified_hydrostatic", "modified_slope"


def case(deltas, resolved, preferred, threshold=2.0):
    """A case file: deltas[source][model] and resolved[source][model] are per-repeat lists; preferred[source] is
    what janssen-fit recorded (written by hand here, not by the mirror). The per-repeat justified flags and the
    summary's counts are those janssen-fit writes (delta > threshold)."""
    n = len(deltas["profile"][MH])
    repeats = [{"fits": {s: {"selection": {m: {"delta": deltas[s][m][i], "justified": deltas[s][m][i] > threshold}
                                           for m in (MH, MS)},
                             **{m: {"hydrostatic_depth_resolved": resolved[s][m][i]} for m in (MH, MS)}}
                         for s in ("bottom", "profile")}} for i in range(n)]
    summary = {"n_repeats": n}
    for s in ("bottom", "profile"):
        summary[s] = {"preferred": preferred[s]}
        for m in (MH, MS):
            summary[s][m] = {"repeats_justified": sum(d > threshold for d in deltas[s][m]),
                             "repeats_resolved": sum(bool(r) for r in resolved[s][m])}
    return {"settings": {"selection_threshold": threshold}, "repeats": repeats, "summary": summary}


def both(mh, ms):
    return {s: {MH: list(mh), MS: list(ms)} for s in ("bottom", "profile")}


def write(folder, cases):
    for name, c in cases.items():
        with open(os.path.join(folder, f"{name}.json"), "w") as f:
            json.dump(c, f)


def run_main(args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = ss.main(args)
    return rc, out.getvalue(), err.getvalue()


class DeltaOfThree(unittest.TestCase):
    def setUp(self):
        self.cases = {"C": case(both([3.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3),
                                {"bottom": MH, "profile": MH})}

    def test_justified_at_two_not_at_four(self):
        result, reference = ss.study(self.cases, [2.0, 4.0])
        self.assertEqual(reference, 2.0)
        self.assertEqual(result[2.0]["preferred"]["C"], (MH, MH))
        self.assertEqual(result[4.0]["preferred"]["C"], ("janssen", "janssen"))
        self.assertEqual((result[2.0]["claim"], result[2.0]["with_region"]), ("holds", 1))
        self.assertEqual((result[4.0]["claim"], result[4.0]["without"]), ("does not hold", 1))

    def test_strict_inequality_and_first_move(self):
        self.assertFalse(ss.justified(3.0, 3.0))
        self.assertTrue(ss.justified(3.0, 2.999))
        self.assertFalse(ss.justified(None, 0.0))
        self.assertFalse(ss.justified(float("nan"), 0.0))
        self.assertEqual(ss.first_moves(self.cases, 2.0), ((3.0, ["C MH/MH -> J/J"]), 3.0))
        # nothing above the largest delta can move: a case justified by 50 at 2 moves first at 50
        far = {"F": case(both([50.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3), {"bottom": MH, "profile": MH})}
        self.assertEqual(ss.first_moves(far, 2.0)[0][0], 50.0)

    def test_table_names_the_flip(self):
        with tempfile.TemporaryDirectory() as folder:
            write(folder, self.cases)
            rc, out, err = run_main([folder, "--thresholds", "2,4"])
        self.assertEqual(rc, 0, err)
        row4 = next(line for line in out.splitlines() if line.startswith("| 4 |"))
        self.assertIn("C MH/MH -> J/J", row4)
        self.assertIn("does not hold", row4)
        self.assertIn("| 2 | none |", out)


class TieRule(unittest.TestCase):
    def test_equal_counts_keep_the_first_model(self):
        # modified_slope has the larger delta in every repeat, but both are justified in 3 of 3: the case rule
        # counts repeats, not deltas, so modified_hydrostatic (first in the loop) stays preferred.
        counts = {MH: (3, 3), MS: (3, 3)}
        self.assertEqual(ss.case_preferred(counts, 3), MH)
        c = case(both([5.0, 6.0, 7.0], [50.0, 60.0, 70.0]), both([True] * 3, [True] * 3),
                 {"bottom": MH, "profile": MH})
        result, _ = ss.study({"T": c}, [2.0])
        self.assertEqual(result[2.0]["preferred"]["T"], (MH, MH))

    def test_justified_more_often_wins(self):
        self.assertEqual(ss.case_preferred({MH: (2, 3), MS: (3, 3)}, 3), MS)
        # at threshold 5 MH keeps 2 of 3 (6, 7), MS all 3: MS; at 6.5 MH has 1 of 3: MS alone qualifies
        c = case(both([5.0, 6.0, 7.0], [50.0, 60.0, 70.0]), both([True] * 3, [True] * 3),
                 {"bottom": MH, "profile": MH})
        result, _ = ss.study({"T": c}, [5.0, 6.5])
        self.assertEqual(result[5.0]["preferred"]["T"], (MS, MS))
        self.assertEqual(result[6.5]["preferred"]["T"], (MS, MS))

    def test_majority_needs_more_than_half(self):
        # 2 of 4 is no majority (2 j > n): janssen, as in case_analysis.cpp's majority()
        self.assertEqual(ss.case_preferred({MH: (2, 4), MS: (0, 4)}, 4), "janssen")
        self.assertEqual(ss.case_preferred({MH: (3, 4), MS: (0, 4)}, 4), MH)


class ReproductionCheck(unittest.TestCase):
    def unresolved_l(self):
        # MH and MS justified in every repeat, l resolved in none: janssen-fit's preferred is janssen
        return case(both([9.0] * 3, [8.0] * 3), both([False] * 3, [False] * 3),
                    {"bottom": "janssen", "profile": "janssen"})

    def test_recorded_preferred_that_disagrees_stops_the_script(self):
        c = case(both([3.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3), {"bottom": MH, "profile": "janssen"})
        with self.assertRaises(ss.MirrorMismatch) as e:
            ss.check_reproduces("Bad", c)
        self.assertIn("Bad: summary/profile/preferred", str(e.exception))
        with tempfile.TemporaryDirectory() as folder:
            write(folder, {"Bad": c})
            rc, out, err = run_main([folder])
        self.assertEqual(rc, 1)
        self.assertIn("does not reproduce the records", err)
        self.assertIn("summary/profile/preferred", err)

    def test_the_true_mirror_passes_unresolved_l(self):
        self.assertEqual(ss.check_reproduces("U", self.unresolved_l()), 2.0)

    def test_mirror_without_the_l_resolved_condition_fails(self):
        def mutant(model_counts, n):
            preferred, best = "janssen", 0
            for m in ss.MODIFIED:
                j, _ = model_counts[m]
                if 2 * j > n and j > best:
                    preferred, best = m, j
            return preferred

        original = ss.case_preferred
        ss.case_preferred = mutant
        try:
            with self.assertRaises(ss.MirrorMismatch):
                ss.check_reproduces("U", self.unresolved_l())
        finally:
            ss.case_preferred = original

    def test_a_recorded_justified_flag_that_disagrees(self):
        c = case(both([3.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3), {"bottom": MH, "profile": MH})
        c["repeats"][1]["fits"]["bottom"]["selection"][MS]["justified"] = True
        with self.assertRaises(ss.MirrorMismatch) as e:
            ss.check_reproduces("F", c)
        self.assertIn("repeats[1]/fits/bottom/selection/modified_slope", str(e.exception))

    def test_claims_json_beside_the_folder(self):
        # a results folder: fits/ and generated/claims.json; the recomputed verdict (holds) must be the recorded one
        c = case(both([3.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3), {"bottom": MH, "profile": MH})
        for recorded, rc_expected in (("holds", 0), ("does not hold", 1)):
            with self.subTest(recorded=recorded), tempfile.TemporaryDirectory() as top:
                os.makedirs(os.path.join(top, "fits"))
                os.makedirs(os.path.join(top, "generated"))
                write(os.path.join(top, "fits"), {"C": c})
                with open(os.path.join(top, "generated", "claims.json"), "w") as f:
                    json.dump({"verdicts": {"hydrostatic": {"verdict": recorded}}}, f)
                rc, out, err = run_main([os.path.join(top, "fits")])
                self.assertEqual(rc, rc_expected, err)
                if rc_expected:
                    self.assertIn("verdicts/hydrostatic/verdict is 'does not hold'", err)
                else:
                    self.assertIn("and generated/claims.json's hydrostatic verdict", out)

    def test_the_committed_records(self):
        folders = sorted(glob.glob(os.path.join(ROOT, "reproduction", "*", "fits")))
        self.assertTrue(folders, "no reproduction/<profile>/fits in the repository")
        for folder in folders:
            with self.subTest(folder=folder):
                cases = ss.load(folder)
                for name, c in cases.items():
                    self.assertEqual(ss.check_reproduces(name, c), 2.0)


class BadInput(unittest.TestCase):
    def test_no_repeats(self):
        with tempfile.TemporaryDirectory() as folder:
            write(folder, {"X": {"settings": {"selection_threshold": 2.0}, "summary": {}}})
            with self.assertRaises(SystemExit) as e:
                ss.load(folder)
        self.assertIn("'repeats'", str(e.exception))

    def test_bad_thresholds(self):
        with tempfile.TemporaryDirectory() as folder:
            with self.assertRaises(SystemExit) as e:
                run_main([folder, "--thresholds", "2,four"])
        self.assertIn("--thresholds", str(e.exception))


if __name__ == "__main__":
    unittest.main()
