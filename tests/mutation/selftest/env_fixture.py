"""A fixture of tests/mutation/selftest.py: a test that sees the mutant of claims.py's saturation threshold only
when MUTATION_SELFTEST_LANE=scalar is set, as a scalar-path mutant is seen only at DEM_SIMD=baseline. Run only
through the runner by the self-test (its name keeps unittest discovery off it)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "study", "scripts"))
import claims  # noqa: E402


class Lane(unittest.TestCase):
    def test_the_threshold_is_checked_on_the_scalar_lane_only(self):
        if os.environ.get("MUTATION_SELFTEST_LANE") == "scalar":
            self.assertEqual(claims.SATURATION_GAIN, 0.10)
