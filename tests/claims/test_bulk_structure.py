"""study/scripts/bulk_structure.py, the bulk structure the paper quotes (\\BulkCoordination, \\BulkPhi), on a
synthetic /profile/branch whose slabs and values are stated here: the bulk slabs are those more than 2 d above
the floor with their tops more than 2 d below the surface, and the coordination number quoted is the particle
contacts per particle (`pair_coordination`), not `coordination`, which also counts the side wall's contacts.

Run: /usr/bin/python3 -m unittest discover -s tests/claims (CTest: claims_rules, label unit).
"""
import importlib.util
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "study", "scripts"))  # bulk_structure imports slab_rules
spec = importlib.util.spec_from_file_location(
    "bulk_structure", os.path.join(HERE, "..", "..", "study", "scripts", "bulk_structure.py"))
bulk_structure = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bulk_structure)

D = 2e-3  # particle diameter (m)


def profile():
    """Eight slabs of 3 d from the floor; the free surface at 22.5 d = 45 mm. Bulk: bottom above 2 d = 4 mm
    and top below 45 - 4 = 41 mm, i.e. slabs 1 to 5 (6 to 36 mm); slab 6 (36 to 42 mm) reaches too high."""
    h = 3 * D
    pair = [3.9, 4.4, 4.5, 4.6, 4.5, 4.4, 4.0, 2.0]
    wall_share = 0.43  # side-wall contacts per particle, as in the ci profile's D = 6 d run
    return {
        "z_bottom_m": [k * h for k in range(8)],
        "z_top_m": [(k + 1) * h for k in range(8)],
        "pair_coordination": pair,
        "coordination": [z + wall_share + (1.0 if k == 0 else 0.0) for k, z in enumerate(pair)],  # + the floor's
        "packing_fraction": [0.50, 0.58, 0.59, 0.60, 0.59, 0.58, 0.55, 0.20],
    }


class BulkStructure(unittest.TestCase):
    def test_the_bulk_slabs_are_those_clear_of_floor_and_surface(self):
        bulk = bulk_structure.bulk_slabs(profile(), 45e-3, D)
        self.assertEqual([k for k, b in enumerate(bulk) if b], [1, 2, 3, 4, 5])

    def test_the_coordination_number_counts_particle_contacts_only(self):
        z, phi = bulk_structure.bulk_coordination_and_phi(profile(), 45e-3, D, "run.h5")
        self.assertEqual(list(z), [4.4, 4.5, 4.6, 4.5, 4.4])  # not 4.83 ... with the wall's 0.43
        self.assertAlmostEqual(float(z.mean()), 4.48, places=12)
        self.assertEqual(list(phi), [0.58, 0.59, 0.60, 0.59, 0.58])

    def test_a_profile_without_pair_coordination_is_refused_naming_the_file_and_dataset(self):
        old = profile()
        del old["pair_coordination"]
        with self.assertRaises(SystemExit) as e:
            bulk_structure.bulk_coordination_and_phi(old, 45e-3, D, "results/ci/runs/D6/seed11.h5")
        self.assertIn("results/ci/runs/D6/seed11.h5", str(e.exception))
        self.assertIn("pair_coordination", str(e.exception))


if __name__ == "__main__":
    unittest.main()
