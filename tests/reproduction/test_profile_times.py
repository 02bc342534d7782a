"""bench/paper_profile_times.py, the per-case table of a profile run's time, on run and status files written
here with stated times: the sums, the shares, the batches that ran to the time limit, the order of the cases,
the trade runs that blew up (a status file, no run file), the unfinished run files it must skip, and the
clear error on a folder with no runs.

Run: /usr/bin/python3 -m unittest discover -s tests/reproduction (CTest: reproduction_janssen_rules).
"""
import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "bench"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "study", "scripts"))
import paper_profile_times as ppt  # noqa: E402
import record_reproduction as rr  # noqa: E402


def write_run(results, case, seed, wall_s, settled, spheres, status="finished"):
    path = os.path.join(results, "runs", case, f"seed{seed}.h5")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, "w") as f:
        f.attrs["status"] = status
        f.attrs["wall_time_s"] = wall_s
        f.attrs["threads"] = 1
        f.create_dataset("batches/settled", data=np.array(settled, dtype=np.int8))
        f.create_dataset("batches/n_particles", data=np.linspace(spheres / len(settled), spheres, len(settled)))


def write_status(results, case, seed, wall_s, status="finished", unsettled=()):
    path = os.path.join(results, "trade", "runs", case, f"seed{seed}.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(dict(case=case, seed=seed, status=status, wall_s=wall_s, batches=9 if status == "finished" else 0,
                       unsettled_batches=list(unsettled)), f)


class ProfileTimes(unittest.TestCase):
    def test_sums_shares_order_and_limits(self):
        with tempfile.TemporaryDirectory() as results:
            write_run(results, "D12", 11, 60.0, [1, 1, 1], 16200)
            write_run(results, "D12", 12, 120.0, [1, 1, 1], 16200)
            write_run(results, "D8", 11, 30.0, [1, 1, 1], 7200)
            write_run(results, "periodic", 11, 600.0, [1, 0, 0], 14324)
            write_run(results, "D24", 11, 999.0, [1], 64800, status="running")  # unfinished: not counted
            write_status(results, "dt0.8", 11, 90.0, unsettled=[3, 4])
            write_status(results, "dt1.5", 11, 0.5, status="unstable")
            table, total = ppt.summarise(results)
            # 60 + 120 + 30 + 600 + 90 + 0.5 seconds, every run on one thread.
            self.assertAlmostEqual(total, 900.5)
            self.assertEqual([(p, c) for p, c, *_ in table],
                             [("study", "D8"), ("study", "D12"), ("study", "periodic"),
                              ("trade", "dt0.8"), ("trade", "dt1.5")])
            cpu = {c: s for _, c, _, s in table}
            self.assertAlmostEqual(cpu["D12"], 180.0)
            runs = {c: r for _, c, r, _ in table}
            self.assertEqual([x["at_limit"] for x in runs["periodic"]], [2])
            self.assertEqual([x["at_limit"] for x in runs["dt0.8"]], [2])
            self.assertEqual(runs["periodic"][0]["spheres"], 14324)
            self.assertEqual(runs["dt1.5"][0]["status"], "unstable")
            out = io.StringIO()
            sys.argv = ["paper_profile_times.py", results]
            with contextlib.redirect_stdout(out):
                ppt.main()
            line = next(x for x in out.getvalue().splitlines() if "periodic" in x).split()
            # periodic: 1 run, 14324 spheres, 3 batches, 2 at the limit, 10.0 min, 10.0 CPU min, 600/900.5 = 66.6 %
            self.assertEqual(line[2:9], ["1", "14324", "3", "2", "10.0", "10.0", "66.6"])
            self.assertIn("1 blew up", out.getvalue())

    def test_a_folder_without_runs_is_refused(self):
        with tempfile.TemporaryDirectory() as results:
            with self.assertRaises(SystemExit) as e:
                ppt.summarise(results)
            self.assertIn("no run files or trade status files", str(e.exception))


class PipelineTimesSimdColumn(unittest.TestCase):
    LINES = ("# a comment line\n"
             "2026-12-17 22:18:59 UTC\t2026-12-17 23:38:02 UTC\t4743\t2\t0\n"          # an older line: 5 columns
             "2026-12-18 02:53:47 UTC\t2026-12-18 05:00:00 UTC\t7573\t2\t0\tavx2\n"
             "2026-12-18 06:00:00 UTC\t2026-12-18 07:00:00 UTC\t3600\t2\t1\tbest\n")

    def test_record_and_table_name_the_level_only_where_the_line_has_it(self):
        with tempfile.TemporaryDirectory() as results:
            with open(os.path.join(results, "pipeline-times.tsv"), "w") as f:
                f.write(self.LINES)
            times = rr.pipeline_times(os.path.join(results, "pipeline-times.tsv"))
            self.assertEqual([rr.simd_level_note(t) for t in times],
                             ["", ", SIMD level: DEM_SIMD=avx2", ", SIMD level: the CPU's best"])
            write_run(results, "D8", 11, 30.0, [1], 7200)
            out = io.StringIO()
            sys.argv = ["paper_profile_times.py", results]
            with contextlib.redirect_stdout(out):
                ppt.main()
            lines = [x for x in out.getvalue().splitlines() if " UTC .. " in x]
            self.assertEqual(len(lines), 3)
            self.assertTrue(lines[0].endswith("exit 0"))
            self.assertIn("126.2 min on 2 cores, exit 0, DEM_SIMD avx2", lines[1])  # 7573 s = 126.2 min
            self.assertTrue(lines[2].endswith("exit 1, DEM_SIMD best"))

    def test_json_has_the_tables_figures_and_every_invocation(self):
        with tempfile.TemporaryDirectory() as results:
            with open(os.path.join(results, "pipeline-times.tsv"), "w") as f:
                f.write(self.LINES)
            write_run(results, "D8", 11, 30.0, [1], 7200)
            write_run(results, "D8", 12, 45.0, [1], 7200)
            write_status(results, "dt1.5", 11, 0.5, status="unstable")
            sys.argv = ["paper_profile_times.py", results, "--json", os.path.join(results, "t.json")]
            with contextlib.redirect_stdout(io.StringIO()):
                ppt.main()
            with open(os.path.join(results, "t.json")) as f:
                j = json.load(f)
            self.assertEqual([(c["part"], c["case"], c["runs"], c["blew_up"], c["wall_s"], c["cpu_s"]) for c in j["cases"]],
                             [("study", "D8", 2, 0, [30.0, 45.0], 75.0), ("trade", "dt1.5", 1, 1, [0.5], 0.5)])
            self.assertEqual((j["study_cpu_s"], j["trade_cpu_s"], j["cpu_s"]), (75.0, 0.5, 75.5))
            self.assertEqual([(c["seconds"], c["rc"], c["dem_simd"]) for c in j["invocations"]],
                             [(4743, 0, None), (7573, 0, "avx2"), (3600, 1, "best")])
            self.assertEqual(j["invocations"][1]["start"], "2026-12-18 02:53:47 UTC")


if __name__ == "__main__":
    unittest.main()
