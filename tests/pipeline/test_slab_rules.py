#!/usr/bin/python3
"""The slab rules of the paper's numbers (study/scripts/slab_rules.py), on hand-made profiles.

The paper's deep k_wall (\\BaseKWallDeep, \\KWallDeepMin/Max) averages the slabs janssen-fit fits: it leaves out
the floor layer exactly as src/fit/run_file.cpp's in_floor_layer does (bottom less than d above the floor),
where it used to keep only z_bottom > 2 d and so dropped, at h = 1 d, two undiluted slabs the fit uses. The bulk
structure (\\BulkPhi, \\BulkCoordination) keeps its 2 d from the floor: the layering, not the dilution.
"""
import os
import re
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "study", "scripts")
sys.path.insert(0, SCRIPTS)
from slab_rules import bulk_slabs, deep_k_wall_slabs, in_floor_layer  # noqa: E402

d = 2e-3
D = 8 * d


def profile(h, n, surface):
    """n slabs of height h from the floor, every k_wall finite, depth below the surface surface."""
    z_bottom = h * np.arange(n)
    return {"z_bottom_m": z_bottom, "z_top_m": z_bottom + h, "depth_m": surface - (z_bottom + h / 2),
            "k_wall": np.full(n, 0.6)}


class FloorLayer(unittest.TestCase):
    def test_the_fitters_rule(self):
        # in_floor_layer(p, i, d) = !(z_bottom >= d): a bottom exactly d above the floor is out of the floor layer,
        # one a hair below it is in, and a NaN bottom counts as in it.
        z = np.array([0.0, 0.5 * d, d * (1 - 1e-12), d, 2 * d, np.nan])
        self.assertEqual(in_floor_layer(z, d).tolist(), [True, True, True, False, False, True])


class DeepKWall(unittest.TestCase):
    def test_at_one_d_only_the_floor_slab_is_left_out(self):
        # Every slab deeper than D (surface at 40 d, slabs up to 20 d): only the floor slab is dropped, not the
        # slabs at d and 2 d, which the fit uses (the former z_bottom > 2 d dropped them too).
        p = profile(d, 20, 40 * d)
        self.assertEqual(np.flatnonzero(~deep_k_wall_slabs(p, D, d)).tolist(), [0])

    def test_at_the_papers_three_d_the_same_slabs_as_before(self):
        # h = 3 d (study/config.yaml slab_height_d): bottoms 0, 3 d, 6 d, ...; the floor rule and the former
        # z_bottom > 2 d select the same slabs, so the paper's numbers did not change.
        p = profile(3 * d, 12, 40 * d)
        former = (p["depth_m"] > D) & (p["z_bottom_m"] > 2 * d) & np.isfinite(p["k_wall"])
        self.assertEqual(deep_k_wall_slabs(p, D, d).tolist(), former.tolist())

    def test_shallow_and_undefined_slabs_are_left_out(self):
        p = profile(d, 20, 20 * d)
        p["k_wall"][5] = np.nan
        keep = deep_k_wall_slabs(p, D, d)
        self.assertFalse(keep[5])
        self.assertEqual(keep.tolist(), [0 < i != 5 and p["depth_m"][i] > D for i in range(20)])


class Bulk(unittest.TestCase):
    def test_two_d_clear_of_floor_and_surface(self):
        # h = d, surface at 20 d: the bulk is the slabs with bottom > 2 d and top < 18 d: bottoms 3 d ... 16 d.
        p = profile(d, 20, 20 * d)
        self.assertEqual(np.flatnonzero(bulk_slabs(p, 20 * d, d)).tolist(), list(range(3, 17)))


class PaperNumbersUsesThem(unittest.TestCase):
    def test_no_slab_rule_of_its_own(self):
        # paper_numbers.py selects slabs only through slab_rules.py: a second copy of a rule there could drift.
        source = open(os.path.join(SCRIPTS, "paper_numbers.py"), encoding="utf-8").read()
        self.assertIn("from slab_rules import", source)
        self.assertEqual(re.findall(r'\["z_(?:bottom|top)_m"\]', source), [])


class StudyCountUsesTheFittersNumbers(unittest.TestCase):
    def test_one_definition_in_the_fitters_header(self):
        # study/rules/common.smk counts a fill's slabs (check_slab_counts) with janssen-fit's --min-points default
        # and --min-profile-depth default (in d), read from src/fit/case_analysis.hpp, not numbers of its own: the
        # fitter checks the same count again on the measured surface (docs/fit.md "Too few slabs").
        smk = open(os.path.join(HERE, "..", "..", "study", "rules", "common.smk"), encoding="utf-8").read()
        self.assertIn('MIN_PROFILE_SLABS = int(fitter_default("default_min_points"))', smk)
        self.assertIn('FIT_MIN_PROFILE_DEPTH_D = fitter_default("default_min_profile_depth_d")', smk)
        header = open(os.path.join(HERE, "..", "..", "src", "fit", "case_analysis.hpp"), encoding="utf-8").read()
        pattern = re.search(r'rf"(inline constexpr [^"]+)"', smk).group(1)
        for name, value in (("default_min_points", 5.0), ("default_min_profile_depth_d", 2.0)):
            found = re.search(pattern.replace("{name}", name), header)
            self.assertIsNotNone(found, name)
            self.assertEqual(float(found.group(1)), value, name)
        self.assertIn("min_points = default_min_points", header)


if __name__ == "__main__":
    unittest.main()
