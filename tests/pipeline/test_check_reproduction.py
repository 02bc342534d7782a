"""Tests of study/scripts/check_reproduction.py (the reproduction check, docs/reproduction.md).

Run: SOURCE_DIR=. /usr/bin/python3 -m unittest tests/pipeline/test_check_reproduction.py

1. The rule's calibration on synthetic studies: two samples of the same physics (the same Gaussian per case)
   fail the check in about alpha = 5 % of studies at most; one number moved far outside the scatter fails
   it nearly always.
2. The committed ci record (reproduction/ci/): against itself the check passes with every value identical;
   with a recorded number moved beyond the detection threshold it fails and names that number; moved
   within the threshold it passes; a resolved number that becomes "not resolved" fails as a changed status, and
   so does a Janssen lambda (and sigma_sat) whose lambda_usable flag changes, the numbers unchanged;
   bad input exits 2 with the file and key named.
"""
import glob
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE_DIR = os.environ.get("SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE_DIR, "study", "scripts", "check_reproduction.py")
RECORD = os.path.join(SOURCE_DIR, "reproduction", "ci")
sys.path.insert(0, os.path.dirname(SCRIPT))
import check_reproduction as cr  # noqa: E402


def synthetic_study(rng, cases, repeats, means, sds, shift=None):
    """{case: {key: [values]}} drawn as mean * exp(N(0, sd)) on log keys and mean + N(0, sd) on linear ones;
    shift = (case, key, amount on the key's scale) moves one true mean."""
    out = {}
    for c in cases:
        out[c] = {}
        for key, spec in cr.KEY_NUMBERS.items():
            centre = means[key][c] + (shift[2] if shift and shift[:2] == (c, key) else 0.0)
            draws = [rng.gauss(centre, sds[key]) for _ in range(repeats)]
            out[c][key] = [math.exp(x) for x in draws] if spec["scale"] == "log" else draws
    return out


class RuleCalibration(unittest.TestCase):
    """The rule's false-alarm and detection rates, measured on synthetic studies of known truth."""
    cases = ["A", "B", "C", "D"]      # as many cylinder cases as the ci profile has
    repeats = 2                       # the ci profile's repeats
    # True values (log of the value on log keys) and repeat scatter, of the order of the ci profile's.
    sds = {k: (0.05 if s["scale"] == "log" else 0.01) for k, s in cr.KEY_NUMBERS.items()}

    def means(self, rng):
        return {k: {c: rng.uniform(0, 5) for c in self.cases} for k in cr.KEY_NUMBERS}

    def failure_rate(self, studies, shift_in_sd=None, seed=1, new_sd_factor=1.0):
        """The fraction of synthetic studies the check fails: all numbers (no shift), or the shifted number."""
        rng = random.Random(seed)
        failed = 0
        new_sds = {k: v * new_sd_factor for k, v in self.sds.items()}
        for _ in range(studies):
            means = self.means(rng)
            shift = None
            if shift_in_sd is not None:
                shift = ("B", "lambda_bottom_m", shift_in_sd * self.sds["lambda_bottom_m"])
            record = synthetic_study(rng, self.cases, self.repeats, means, self.sds)
            new = synthetic_study(rng, self.cases, self.repeats, means, new_sds, shift)
            rows = cr.compare(record, new)
            if shift is None:
                failed += any(r["failed"] for r in rows)
            else:
                failed += any(r["failed"] and (r["case"], r["key"]) == shift[:2] for r in rows)
        return failed / studies

    def test_same_physics_fails_at_most_alpha(self):
        # 1000 studies of 32 values and 8 scatters each. Bonferroni bounds the family-wise rate by
        # alpha = 0.05 (4.0 % measured with this seed); 3 binomial s.e. at p = 0.05 and n = 1000 is 0.021.
        # The lower bound shows the threshold is not so wide that nothing could ever fail.
        rate = self.failure_rate(1000, seed=11)
        self.assertLessEqual(rate, 0.05 + 0.021)
        self.assertGreaterEqual(rate, 0.005)

    def test_moved_number_is_detected(self):
        # A true move of 60 sd of the repeat scatter. The variance is pooled over the 4 cases of both runs
        # (nu = 8) and M = 40 comparisons, so t_crit = 4.86 and the threshold is 4.86 s sqrt(1/2 + 1/2) = 4.86 s.
        # The move (less the sampling noise of the two means, sd 1) is missed only if the estimated s exceeds
        # about 11 sd: P(chi2_8 > 8 x 11^2) < 1e-180. So every study must fail. (Measured: a move of 5 sd is
        # caught in 62 % of studies, 8 sd in 98 %.)
        self.assertEqual(self.failure_rate(200, shift_in_sd=60, seed=12), 1.0)

    def test_move_below_threshold_is_accepted(self):
        # A true move of 1 sd with the same numbers: expected |t| ~ 1 against t_crit 4.86; the number itself
        # is flagged in well under 5 % of studies (the same Bonferroni bound applies to it alone).
        self.assertLessEqual(self.failure_rate(300, shift_in_sd=1, seed=13), 0.05)

    def test_larger_scatter_is_detected(self):
        # The new run's repeats scatter 30 times more (a broken settling, say): F ~ 900 against the upper limit
        # F(4, 4) at 1 - 0.05/80 = 68, missed only when the F(4, 4) sampling factor falls below 0.08 for
        # every one of the 8 keys at once, which happens in far under 1 % of studies (measured: none of 200).
        self.assertGreaterEqual(self.failure_rate(200, seed=15, new_sd_factor=30), 0.99)

    def test_identical_repeats_are_detected(self):
        # Repeats that all give the same numbers (seeds not applied): no scatter is no longer the same physics.
        rng = random.Random(16)
        means = self.means(rng)
        record = synthetic_study(rng, self.cases, self.repeats, means, self.sds)
        new = {c: {k: [v[0]] * len(v) for k, v in keys.items()} for c, keys in record.items()}
        self.assertTrue(any(r["failed"] and "SCATTER" in r["verdict"] for r in cr.compare(record, new)))


class Statuses(unittest.TestCase):
    def study(self, k_inf_values):
        base = {k: [1.0, 1.1] for k in cr.KEY_NUMBERS}
        return {"A": dict(base, k_inf_wall=k_inf_values), "B": dict(base)}

    def verdict(self, record, new):
        rows = cr.compare(record, new)
        return next(r for r in rows if (r["case"], r["key"]) == ("A", "k_inf_wall"))

    def test_not_resolved_kept_passes(self):
        row = self.verdict(self.study([None, None]), self.study([None, None]))
        self.assertFalse(row["failed"])
        self.assertIn("status kept", row["verdict"])

    def test_not_resolved_becoming_a_number_fails(self):
        row = self.verdict(self.study([None, None]), self.study([0.4, 0.41]))
        self.assertTrue(row["failed"])
        self.assertIn("status changed", row["verdict"])

    def test_partly_resolved_compared_as_status(self):
        self.assertFalse(self.verdict(self.study([None, 0.4]), self.study([0.3, None]))["failed"])
        self.assertTrue(self.verdict(self.study([None, 0.4]), self.study([None, None]))["failed"])

    def test_lambda_not_usable_is_a_status_not_a_number(self):
        # A repeat whose Janssen lambda is not usable (janssen-fit's lambda_usable false) is not resolved: usable in
        # every repeat of the record and not in one of the new run's is a changed status, and the report says why.
        usable = self.study([0.4, 0.41])
        lost = self.study([0.4, 0.41])
        lost["A"]["lambda_bottom_m"] = [1.0, cr.NOT_USABLE]
        row = next(r for r in cr.compare(usable, lost) if (r["case"], r["key"]) == ("A", "lambda_bottom_m"))
        self.assertTrue(row["failed"])
        self.assertEqual(row["verdict"], "status changed: resolved -> resolved in 1 of 2 repeats: lambda not usable in 1")
        # Not usable in every repeat of both: the status is kept, with its reason.
        none = self.study([0.4, 0.41])
        none["A"]["lambda_bottom_m"] = [cr.NOT_USABLE, cr.NOT_USABLE]
        row = next(r for r in cr.compare(none, none) if (r["case"], r["key"]) == ("A", "lambda_bottom_m"))
        self.assertFalse(row["failed"])
        self.assertEqual(row["verdict"], "status kept (not resolved: lambda not usable in 2 of 2 repeats)")
        text, _ = cr.report(cr.compare(none, none))
        self.assertIn("compared as statuses, not numbers, because a Janssen lambda is not usable in some repeat", text)
        self.assertIn("A lambda_bottom_m", text)

    def test_missing_case_fails(self):
        record = self.study([1.0, 1.1])
        new = {"A": record["A"]}
        self.assertTrue(any(r["failed"] and r["case"] == "B" for r in cr.compare(record, new)))

    def test_record_without_scatter_is_bad_input(self):
        one = {"A": {k: [1.0] for k in cr.KEY_NUMBERS}}
        with self.assertRaises(cr.BadInput):
            cr.compare(one, one)


def set_path(document, path, value):
    node = document
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


class CommittedRecord(unittest.TestCase):
    """The check on the committed ci record, with numbers moved in a copy of its case JSON files."""

    def setUp(self):
        self.assertTrue(glob.glob(os.path.join(RECORD, "fits", "*.json")), f"no record at {RECORD}/fits")
        self.tmp = tempfile.mkdtemp(prefix="check-reproduction-")
        self.moved = os.path.join(self.tmp, "moved")
        shutil.copytree(os.path.join(RECORD, "fits"), os.path.join(self.moved, "fits"))
        self.record = cr.read_results(RECORD)
        self.rows = {(r["case"], r["key"]): r for r in cr.compare(self.record, self.record)}

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def run_check(self, results):
        return subprocess.run([sys.executable, SCRIPT, "--record", RECORD, "--results", results],
                              capture_output=True, text=True)

    def move(self, case, key, amount):
        """Moves one key number of one case by `amount` on its scale, in every repeat of the copy."""
        spec = cr.KEY_NUMBERS[key]
        path = os.path.join(self.moved, "fits", f"{case}.json")
        with open(path) as f:
            doc = json.load(f)
        for repeat in doc["repeats"]:
            old = cr.lookup(repeat, spec["path"], path)
            set_path(repeat, spec["path"], old * math.exp(amount) if spec["scale"] == "log" else old + amount)
        with open(path, "w") as f:
            json.dump(doc, f)

    def threshold(self, case, key):
        """The smallest move of the mean on the key's scale that the check flags (both sides this record's n)."""
        r = self.rows[(case, key)]
        return r["t_crit"] * r["std_error"]

    def resolved_case(self, key):
        return next(c for c in sorted(self.record) if "t" in self.rows[(c, key)])

    def test_unmoved_record_passes_identical(self):
        result = self.run_check(RECORD)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertTrue(all(r["identical"] for r in self.rows.values() if "t" in r))
        self.assertFalse(any(r["failed"] for r in self.rows.values()))

    def test_number_moved_beyond_scatter_fails_and_is_named(self):
        key = "sigma_sat_bottom_Pa"
        case = self.resolved_case(key)
        self.move(case, key, 1.5 * self.threshold(case, key))
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
        failed = [(r["case"], r["key"]) for r in cr.compare(self.record, cr.read_results(self.moved)) if r["failed"]]
        self.assertIn((case, key), failed)
        # Only that case moved (its bottom-internal agreement may move with it, being derived from it).
        self.assertEqual({c for c, _ in failed}, {case})
        self.assertIn(f"{case} {key}: OUTSIDE", result.stdout)

    def test_number_moved_downwards_fails(self):
        key = "phi_bulk"
        case = self.resolved_case(key)
        self.move(case, key, -1.5 * self.threshold(case, key))
        self.assertEqual(self.run_check(self.moved).returncode, 1)

    def test_number_moved_within_scatter_passes(self):
        key = "lambda_bottom_m"     # no other key number is derived from it
        case = self.resolved_case(key)
        self.move(case, key, 0.5 * self.threshold(case, key))
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        row = next(r for r in cr.compare(self.record, cr.read_results(self.moved)) if (r["case"], r["key"]) == (case, key))
        self.assertEqual(row["verdict"], "within the record's scatter")

    def test_changed_status_fails(self):
        # k_inf: where the record resolves it, the copy loses it (null); where the record says "not
        # resolved", the copy gets a number. Either way the status changed, and the check must say so.
        key = "k_inf_wall"
        spec = cr.KEY_NUMBERS[key]
        case = sorted(self.record)[0]
        resolved = cr.status(self.record[case][key]) == "resolved"
        path = os.path.join(self.moved, "fits", f"{case}.json")
        with open(path) as f:
            doc = json.load(f)
        for repeat in doc["repeats"]:
            set_path(repeat, spec["path"], None if resolved else 0.4)
        with open(path, "w") as f:
            json.dump(doc, f)
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 1, result.stdout)
        self.assertIn(f"{case} {key}: status changed", result.stdout)

    def set_usable(self, case, source, flags):
        """Sets the Janssen fit's lambda_usable of one source in the copy's repeats of one case."""
        path = os.path.join(self.moved, "fits", f"{case}.json")
        with open(path) as f:
            doc = json.load(f)
        for repeat, flag in zip(doc["repeats"], flags):
            repeat["fits"][source]["janssen"]["lambda_usable"] = flag
        with open(path, "w") as f:
            json.dump(doc, f)

    def test_lambda_that_loses_its_usable_flag_fails(self):
        # The copy's numbers are the record's, but one repeat's bottom lambda is not usable in it (a lambda at its
        # solver bound, say): sigma_sat and lambda of the bottom fit lost a resolution. The former check compared
        # the numbers and called them identical.
        key = "lambda_bottom_m"
        case = self.resolved_case(key)
        self.set_usable(case, "bottom", [True, False])
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 1, result.stdout)
        for lost in ("sigma_sat_bottom_Pa", "lambda_bottom_m"):
            self.assertIn(f"{case} {lost}: status changed: resolved -> resolved in 1 of 2 repeats: lambda not usable "
                          "in 1", result.stdout)

    def test_lambda_that_gains_its_usable_flag_fails(self):
        # The other way: a case whose internal lambda the record does not resolve in any repeat (not usable: the ci
        # record's D8, within 10 % of the hydrostatic line) and the copy calls usable. The former check compared
        # the unusable numbers and called them identical.
        case = next((c for c in sorted(self.record) if all(v is cr.NOT_USABLE for v in self.record[c]["lambda_internal_m"])),
                    None)
        self.assertIsNotNone(case, "the ci record has no case whose internal lambda is not usable in every repeat")
        self.assertIn("not resolved: lambda not usable in", self.rows[(case, "lambda_internal_m")]["verdict"])
        self.set_usable(case, "profile", [True] * len(self.record[case]["lambda_internal_m"]))
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 1, result.stdout)
        self.assertIn(f"{case} lambda_internal_m: status changed: not resolved: lambda not usable", result.stdout)

    def test_missing_usable_flag_is_bad_input(self):
        path = sorted(glob.glob(os.path.join(self.moved, "fits", "*.json")))[0]
        with open(path) as f:
            doc = json.load(f)
        del doc["repeats"][0]["fits"]["bottom"]["janssen"]["lambda_usable"]
        with open(path, "w") as f:
            json.dump(doc, f)
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 2)
        self.assertIn("fits.bottom.janssen.lambda_usable", result.stderr)

    def test_missing_key_is_bad_input(self):
        path = sorted(glob.glob(os.path.join(self.moved, "fits", "*.json")))[0]
        with open(path) as f:
            doc = json.load(f)
        del doc["repeats"][0]["bulk_packing_fraction"]
        with open(path, "w") as f:
            json.dump(doc, f)
        result = self.run_check(self.moved)
        self.assertEqual(result.returncode, 2)
        self.assertIn("bulk_packing_fraction", result.stderr)
        self.assertIn(os.path.basename(path), result.stderr)

    def test_missing_record_is_bad_input(self):
        result = subprocess.run([sys.executable, SCRIPT, "--record", os.path.join(self.tmp, "none"),
                                 "--results", RECORD], capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("no such directory", result.stderr)


class Manifest(unittest.TestCase):
    """A results directory holds what its configuration made (manifest.json, rule manifest) and may hold more: a
    case or a repeat left from an earlier configuration. The check and the record read only the listed ones."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="check-reproduction-manifest-")
        self.results = os.path.join(self.tmp, "results")
        shutil.copytree(os.path.join(RECORD, "fits"), os.path.join(self.results, "fits"))
        self.listed = sorted(os.path.relpath(p, self.results)
                             for p in glob.glob(os.path.join(self.results, "fits", "*.json")))
        # A fit of a case the configuration no longer has, its numbers far off the record's.
        stale = json.load(open(os.path.join(self.results, self.listed[0])))
        stale["case"] = "D99_old"
        for repeat in stale["repeats"]:
            repeat["bulk_packing_fraction"] = 0.1
        json.dump(stale, open(os.path.join(self.results, "fits", "D99_old.json"), "w"))

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write_manifest(self, fits):
        with open(os.path.join(self.results, "manifest.json"), "w") as f:
            json.dump({"schema": "janssen-study/manifest/1", "fits": fits, "runs": [], "trade_runs": []}, f)

    def run_check(self):
        return subprocess.run([sys.executable, SCRIPT, "--record", RECORD, "--results", self.results],
                              capture_output=True, text=True)

    def test_without_a_manifest_every_fit_counts(self):
        # The old behaviour, kept for results without a manifest: the stale case is compared and fails the check.
        self.assertIn("D99_old", cr.read_results(self.results))
        self.assertNotEqual(self.run_check().returncode, 0)

    def test_a_fit_the_manifest_does_not_list_is_ignored(self):
        self.write_manifest(self.listed)
        self.assertNotIn("D99_old", cr.read_results(self.results))
        result = self.run_check()
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)

    def test_a_listed_fit_that_is_missing_is_bad_input(self):
        self.write_manifest(self.listed + ["fits/D77.json"])
        result = self.run_check()
        self.assertEqual(result.returncode, 2)
        self.assertIn("fits/D77.json", result.stderr)

    def test_a_manifest_of_another_schema_is_bad_input(self):
        with open(os.path.join(self.results, "manifest.json"), "w") as f:
            json.dump({"schema": "other/1", "fits": self.listed}, f)
        result = self.run_check()
        self.assertEqual(result.returncode, 2)
        self.assertIn("janssen-study/manifest/1", result.stderr)


if __name__ == "__main__":
    unittest.main()
