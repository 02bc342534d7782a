"""The bulk structure the paper quotes for the base case (study/scripts/paper_numbers.py, Fig. 7's text): which
slabs are the bulk, and which coordination number and packing fraction are read there. Apart from
paper_numbers.py so that tests/claims/test_bulk_structure.py can check it without Snakemake.

The coordination number is the profile's `pair_coordination`, contacts with other particles per particle
(docs/run-file.md, /profile): the Z of the granular literature (docs/physics.md §7). The profile's
`coordination` also counts the side wall's contacts, which add 0.43 per particle in the bulk at D = 6 d and
would make Z grow as the container narrows for no change of the packing. The packing fraction is the slabs'
own, over the full cross-section (the wall's depleted layer included): the phi of rho_b = rho_p phi.
"""
import numpy as np

from slab_rules import bulk_slabs  # 2 d clear of floor and surface: the layering, not the dilution


def bulk_coordination_and_phi(profile, surface_height_m, d, source):
    """(Z, phi) of each bulk slab of one run's /profile/branch (a dict of its datasets); `source` names the
    file in the error for a profile written before pair_coordination existed."""
    if "pair_coordination" not in profile:
        raise SystemExit(f"{source}: /profile/branch has no dataset 'pair_coordination' (expected in the files of "
                         "this engine, docs/run-file.md): the file is older; rerun it, or `dem profile` on it")
    bulk = bulk_slabs(profile, surface_height_m, d)
    return np.asarray(profile["pair_coordination"])[bulk], np.asarray(profile["packing_fraction"])[bulk]
