#!/usr/bin/python3
"""The selection threshold's study (study/scripts/selection_sensitivity.py) on hand-made case files.

* A profile delta of 3 in every repeat is justified at threshold 2 and not at 4: the case's preferred model flips
  from modified_hydrostatic to janssen and its "hydrostatic" verdict from holds to does not hold; the first
  threshold that moves it is exactly 3 (delta > X is strict: a delta equal to the threshold is not justified).
* The tie rule of preferred_over_repeats (src/fit/case_analysis.cpp): of two modified models justified in equally
  many repeats the one with the larger mean delta over the case's repeats (not the one larger in most repeats); the
  one justified in more repeats wins whatever the means; an exactly equal mean, or a missing one, keeps
  modified_hydrostatic. A mirror with the old fixed tie (modified_hydrostatic at equal counts) fails the
  reproduction check on a case file whose preferred model the mean delta decided.
* The reproduction check: a case whose recorded preferred model disagrees with the mirror stops the script
  (exit 1, naming the case and key), as does a recorded mean_delta that is not the repeats' mean; a mirror that
  drops the l-resolved condition fails on a case where a model is justified but its l is not resolved (the true
  mirror passes it); and the mirror reproduces every committed record (reproduction/<profile>/fits) at its own
  threshold (a record written before the tie rule, without mean_delta, is skipped until it is refitted); a
  generated/claims.json beside the folder whose hydrostatic verdict differs from the recomputed one stops it too.
* A case file without repeats, or without the summary's mean_delta (written before the tie rule), is refused,
  naming the key.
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
                             "repeats_resolved": sum(bool(r) for r in resolved[s][m]),
                             "mean_delta": sum(deltas[s][m]) / n}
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
    def test_equal_counts_the_larger_mean_delta_decides(self):
        # both justified in 3 of 3: the mean delta (6 against 60) decides, not the order of the models
        self.assertEqual(ss.case_preferred({MH: (3, 3), MS: (3, 3)}, 3, {MH: 6.0, MS: 60.0}), MS)
        c = case(both([5.0, 6.0, 7.0], [50.0, 60.0, 70.0]), both([True] * 3, [True] * 3),
                 {"bottom": MS, "profile": MS})
        self.assertEqual(ss.mean_deltas(c, "bottom"), {MH: 6.0, MS: 60.0})
        self.assertEqual(ss.check_reproduces("T", c), 2.0)
        result, _ = ss.study({"T": c}, [2.0])
        self.assertEqual(result[2.0]["preferred"]["T"], (MS, MS))

    def test_the_mean_not_the_repeats_majority(self):
        # MS has the larger delta in two repeats of three, MH the larger mean (20 against 12): MH
        c = case(both([10.0, 10.0, 40.0], [12.0, 12.0, 12.0]), both([True] * 3, [True] * 3),
                 {"bottom": MH, "profile": MH})
        self.assertEqual(ss.check_reproduces("H", c), 2.0)
        self.assertEqual(ss.study({"H": c}, [2.0])[0][2.0]["preferred"]["H"], (MH, MH))

    def test_a_higher_count_wins_over_a_larger_mean(self):
        self.assertEqual(ss.case_preferred({MH: (2, 3), MS: (3, 3)}, 3, {MH: 90.0, MS: 3.0}), MS)
        self.assertEqual(ss.case_preferred({MH: (3, 3), MS: (2, 3)}, 3, {MH: 3.0, MS: 90.0}), MH)
        # at threshold 5 MH keeps 2 of 3 (6, 7), MS all 3: MS; at 6.5 MH has 1 of 3: MS alone qualifies
        c = case(both([5.0, 6.0, 7.0], [50.0, 60.0, 70.0]), both([True] * 3, [True] * 3),
                 {"bottom": MS, "profile": MS})
        result, _ = ss.study({"T": c}, [5.0, 6.5])
        self.assertEqual(result[5.0]["preferred"]["T"], (MS, MS))
        self.assertEqual(result[6.5]["preferred"]["T"], (MS, MS))
        # MS's mean 43.7 from one delta below the threshold: justified in 2 of 3 against MH's 3 of 3, MH
        c = case(both([5.0, 6.0, 7.0], [1.0, 60.0, 70.0]), both([True] * 3, [True] * 3),
                 {"bottom": MH, "profile": MH})
        self.assertEqual(ss.check_reproduces("C", c), 2.0)

    def test_an_exact_tie_or_no_mean_keeps_the_hydrostatic_top(self):
        self.assertEqual(ss.case_preferred({MH: (3, 3), MS: (3, 3)}, 3, {MH: 11.0, MS: 11.0}), MH)
        self.assertEqual(ss.case_preferred({MH: (3, 3), MS: (3, 3)}, 3, {MH: 11.0, MS: None}), MH)
        self.assertEqual(ss.case_preferred({MH: (3, 3), MS: (3, 3)}, 3, {MH: None, MS: 11.0}), MH)
        c = case(both([10.0, 14.0, 9.0], [12.0, 11.0, 10.0]), both([True] * 3, [True] * 3),
                 {"bottom": MH, "profile": MH})
        self.assertEqual(ss.check_reproduces("E", c), 2.0)
        # a null delta leaves that model's mean None (what janssen-fit writes as null)
        c["repeats"][0]["fits"]["bottom"]["selection"][MS] = {"delta": None, "justified": False}
        self.assertIsNone(ss.mean_deltas(c, "bottom")[MS])

    def test_a_mirror_with_the_old_fixed_tie_fails_the_reproduction_check(self):
        def old_rule(model_counts, n, mean_delta):
            preferred, best = "janssen", 0
            for m in ss.MODIFIED:
                j, r = model_counts[m]
                if 2 * j > n and 2 * r > n and j > best:
                    preferred, best = m, j
            return preferred

        c = case(both([5.0, 6.0, 7.0], [50.0, 60.0, 70.0]), both([True] * 3, [True] * 3),
                 {"bottom": MS, "profile": MS})
        original = ss.case_preferred
        ss.case_preferred = old_rule
        try:
            with self.assertRaises(ss.MirrorMismatch) as e:
                ss.check_reproduces("T", c)
        finally:
            ss.case_preferred = original
        self.assertIn("summary/bottom/preferred", str(e.exception))

    def test_majority_needs_more_than_half(self):
        # 2 of 4 is no majority (2 j > n): janssen, as in case_analysis.cpp's majority()
        none = {MH: None, MS: None}
        self.assertEqual(ss.case_preferred({MH: (2, 4), MS: (0, 4)}, 4, none), "janssen")
        self.assertEqual(ss.case_preferred({MH: (3, 4), MS: (0, 4)}, 4, none), MH)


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
        def mutant(model_counts, n, mean_delta):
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

    def test_a_recorded_mean_delta_that_disagrees(self):
        c = case(both([3.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3), {"bottom": MH, "profile": MH})
        c["summary"]["profile"][MS]["mean_delta"] = 4.0
        with self.assertRaises(ss.MirrorMismatch) as e:
            ss.check_reproduces("M", c)
        self.assertIn("summary/profile/modified_slope/mean_delta", str(e.exception))
        c["summary"]["profile"][MS]["mean_delta"] = None  # null where every delta is finite: wrong too
        with self.assertRaises(ss.MirrorMismatch):
            ss.check_reproduces("M", c)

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
                # A record written before the tie rule has no mean_delta and its `preferred` is the old rule's:
                # a stale record, which fails here (it must be refitted), not a reason to skip.
                old = [p for p in glob.glob(os.path.join(folder, "*.json")) if not has_mean_delta(p)]
                self.assertEqual(old, [], f"case file(s) in {folder} without summary/<source>/<model>/mean_delta: "
                                          f"written before the tie rule, to be refitted")
                cases = ss.load(folder)
                for name, c in cases.items():
                    self.assertEqual(ss.check_reproduces(name, c), 2.0)


def has_mean_delta(path):
    with open(path) as f:
        summary = json.load(f).get("summary", {})
    return all("mean_delta" in summary.get(s, {}).get(m, {}) for s in ("bottom", "profile") for m in (MH, MS))


class BadInput(unittest.TestCase):
    def test_no_repeats(self):
        with tempfile.TemporaryDirectory() as folder:
            write(folder, {"X": {"settings": {"selection_threshold": 2.0}, "summary": {}}})
            with self.assertRaises(SystemExit) as e:
                ss.load(folder)
        self.assertIn("'repeats'", str(e.exception))

    def test_no_mean_delta(self):
        c = case(both([3.0] * 3, [-1.0] * 3), both([True] * 3, [True] * 3), {"bottom": MH, "profile": MH})
        del c["summary"]["bottom"][MS]["mean_delta"]
        with tempfile.TemporaryDirectory() as folder:
            write(folder, {"Old": c})
            with self.assertRaises(SystemExit) as e:
                ss.load(folder)
        self.assertIn("'summary/bottom/modified_slope/mean_delta' is missing", str(e.exception))
        self.assertIn("refit", str(e.exception))

    def test_bad_thresholds(self):
        with tempfile.TemporaryDirectory() as folder:
            with self.assertRaises(SystemExit) as e:
                run_main([folder, "--thresholds", "2,four"])
        self.assertIn("--thresholds", str(e.exception))


if __name__ == "__main__":
    unittest.main()
