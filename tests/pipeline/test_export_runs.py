"""Tests of study/scripts/export_runs.py (the records' runs.csv and batches.csv, docs/reproduction.md).

Run: /usr/bin/python3 tests/pipeline/test_export_runs.py -v

Run files are written here with h5py in the layout of docs/run-file.md (only what the export reads). A results
directory can hold run files that its configuration no longer makes (a repeat or a case of an earlier one):
with the pipeline's manifest.json only the listed runs are exported; a trade run listed without a run file (it
blew up) has no row; without a manifest every file by pattern is, as before.
"""
import csv
import json
import os
import shutil
import sys
import tempfile
import unittest

import h5py

SOURCE_DIR = os.environ.get("SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "study", "scripts"))
import export_runs  # noqa: E402


def write_run(path, seed, status="finished"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, "w") as f:
        f.attrs.update(status=status, seed=seed, program_version="test", wall_time_s=1.5, steps=100, threads=1)
        b = f.create_group("batches")
        b["index"] = [0, 1]
        b["n_particles"] = [10, 20]
        b["bottom_stress_Pa"] = [1.0, 2.0]


class Export(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="export-runs-")
        self.results = os.path.join(self.tmp, "results")
        self.out = os.path.join(self.tmp, "out")
        for rel, seed in (("runs/D8/seed11.h5", 11), ("runs/D8/seed12.h5", 12), ("runs/D99_old/seed11.h5", 11),
                          ("trade/runs/ref/seed11.h5", 11), ("trade/runs/old_knob/seed11.h5", 11)):
            write_run(os.path.join(self.results, rel), seed)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def exported(self):
        export_runs.export(self.results, self.out)
        with open(os.path.join(self.out, "runs.csv")) as f:
            return sorted((r["part"], r["case"], r["seed"]) for r in csv.DictReader(f))

    def test_without_a_manifest_every_run_file_is_exported(self):
        self.assertEqual(self.exported(), [("study", "D8", "11"), ("study", "D8", "12"), ("study", "D99_old", "11"),
                                           ("trade", "old_knob", "11"), ("trade", "ref", "11")])

    def test_only_the_manifests_runs_are_exported(self):
        with open(os.path.join(self.results, "manifest.json"), "w") as f:
            json.dump({"schema": "janssen-study/manifest/1", "fits": [], "runs": ["runs/D8/seed11.h5"],
                       "trade_runs": ["trade/runs/ref/seed11", "trade/runs/blew_up/seed11"]}, f)
        self.assertEqual(self.exported(), [("study", "D8", "11"), ("trade", "ref", "11")])
        with open(os.path.join(self.out, "batches.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 4)   # two batches of each of the two runs

    def test_a_listed_study_run_that_is_missing_is_refused(self):
        with open(os.path.join(self.results, "manifest.json"), "w") as f:
            json.dump({"schema": "janssen-study/manifest/1", "fits": [], "runs": ["runs/D8/seed13.h5"],
                       "trade_runs": []}, f)
        with self.assertRaises(SystemExit) as e:
            export_runs.export(self.results, self.out)
        self.assertIn("runs/D8/seed13.h5", str(e.exception))

    def test_an_unfinished_run_is_refused(self):
        write_run(os.path.join(self.results, "runs/D8/seed12.h5"), 12, status="running")
        with self.assertRaises(SystemExit) as e:
            export_runs.export(self.results, self.out)
        self.assertIn("running", str(e.exception))


if __name__ == "__main__":
    unittest.main()
