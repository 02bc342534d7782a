"""bench/floor_ringing.py's end_range is the range the settling criterion compares with its tolerance: over
the samples inside the last window plus the newest one at or before the window's start (docs/scene.md;
bench/check_fill_checks.py window_holds). A batch checked every 2 ms up to 0.058 s with a 0.02 s window has its
window start on the check at 0.038 s; in floating point 0.058 - 0.02 = 0.038000000000000006 > 0.038, and the
script's former `t >= t[-1] - window` dropped that check. Here it alone carries a floor force 1 % above the
others (1.01 N against 1.00 N), so the criterion's range is 0.01 N over the mean (10 x 1.00 + 1.01) / 11 N:
0.01 / 1.000909 = 0.00999 (the former figure was 0.00000).
"""
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "bench", "floor_ringing.py")


class EndRange(unittest.TestCase):
    def test_end_range_includes_the_check_on_the_window_start(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "checks.csv")
            with open(path, "w") as f:
                f.write("batch,elapsed_s,energy_per_mgd,floor_force_N,weight_N,accepted\n")
                for k in range(30):
                    t = k * 0.002
                    force = 1.01 if k == 19 else 1.0
                    f.write(f"1,{t!r},1e-6,{force!r},1.0,{int(k == 29)}\n")
            out = subprocess.run(["/usr/bin/python3", SCRIPT, path, "--window", "0.02"], capture_output=True,
                                 text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        header, row = out.stdout.splitlines()[:2]
        cells = dict(zip(header.split(), row.split()))
        self.assertEqual(cells["end_range"], "0.00999", out.stdout)


if __name__ == "__main__":
    unittest.main()
