"""study/wall-rebound/floor_over_weight.py on run files written here with hand-worked floor/W values.

Two runs, d = 2 mm, g = 10 m/s^2, batches at 10 and 20 d with floor/W 1.2 and 0.8 (run a) and 1.0 and 0.6
(run b): at 15 d each is the midpoint, 1.0 and 0.8, so the mean is 0.9 and the standard error
sd/sqrt(2) = 0.1; a height above the fill is refused.
"""
import os
import subprocess
import sys
import tempfile
import unittest

import h5py

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "study", "wall-rebound", "floor_over_weight.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import floor_over_weight as fw  # noqa: E402


def write(path, ratios):
    with h5py.File(path, "w") as f:
        f.create_group("material").attrs.update(particle_diameter_m=0.002, gravity_m_s2=[0.0, 0.0, -10.0])
        b = f.create_group("batches")
        b["fill_height_m"] = [0.02, 0.04]
        b["mass_kg"] = [1.0, 2.0]
        b["bottom_force_z_N"] = [ratios[0] * 10.0, ratios[1] * 20.0]


class FloorOverWeight(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="floor-over-weight-")
        self.a, self.b = os.path.join(self.dir, "a.h5"), os.path.join(self.dir, "b.h5")
        write(self.a, [1.2, 0.8])
        write(self.b, [1.0, 0.6])

    def test_interpolated_largest_and_final_values(self):
        self.assertEqual([round(v, 12) for v in fw.floor_over_weight(self.a, [15])], [1.0, 1.2, 0.8, 20.0])

    def test_mean_and_standard_error_over_the_runs(self):
        out = subprocess.run(["/usr/bin/python3", SCRIPT, self.a, self.b, "--heights", "15"],
                             capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertRegex(out.stdout, r"floor/W at 15 d +0\.900 \+- 0\.100")

    def test_a_height_above_the_fill_is_refused(self):
        out = subprocess.run(["/usr/bin/python3", SCRIPT, self.a, "--heights", "25"], capture_output=True, text=True)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("25", out.stderr)


if __name__ == "__main__":
    unittest.main()
