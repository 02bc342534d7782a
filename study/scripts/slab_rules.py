"""Which slabs of a run's profile the paper's numbers average over (study/scripts/paper_numbers.py).

Two rules, for two different artefacts of the floor:
* in_floor_layer: the slabs whose stress ratios the slab height dilutes. Below the first layer's centres
  (z < d/2) a horizontal plane is crossed only by the floor contacts' vertical branches, so a slab reaching
  there has its horizontal stresses, wall pressure and ratios k diluted by about 1 - (d/2)/h, its sigma_zz not
  (docs/run-file.md, /profile; measured: bench/floor_slab_dilution.py). The fitter leaves out exactly the slabs
  whose bottom lies less than d above the floor (in_floor_layer, src/fit/run_file.cpp), and fig6 draws those
  open; the paper's "deep k_wall" mean uses the same rule, so that its slabs are the fitted ones (it kept
  z_bottom > 2 d before, which at h = 1 d or 2 d dropped undiluted slabs the fit uses; at the paper's h = 3 d
  the two rules select the same slabs, z_bottom = 3 d, 6 d, ..., so no paper number changed).
* bulk_slabs: the bulk *structure* (packing fraction, coordination). The floor and the free surface order the
  packing into layers for a few d, whatever the slab height, so the bulk is kept 2 d from each: the margin of
  the run file's bulk_packing_fraction (bins whose bottom lies at least 2 d above the floor, docs/run-file.md).
Each takes NumPy arrays of one profile (/profile/<assignment>: z_bottom_m, z_top_m, depth_m, k_wall) and
returns a boolean mask.
"""
import numpy as np


def in_floor_layer(z_bottom_m, d):
    """src/fit/run_file.cpp's in_floor_layer: bottom less than d above the floor (a NaN bottom counts as in it)."""
    return ~(np.asarray(z_bottom_m, dtype=float) >= d)


def deep_k_wall_slabs(profile, D, d):
    """The slabs of the paper's deep k_wall: deeper than D, not in the floor layer, k_wall finite."""
    return ((np.asarray(profile["depth_m"]) > D) & ~in_floor_layer(profile["z_bottom_m"], d)
            & np.isfinite(np.asarray(profile["k_wall"], dtype=float)))


def bulk_slabs(profile, surface_height_m, d):
    """The slabs of the bulk structure: 2 d clear of the floor and of the free surface."""
    return (np.asarray(profile["z_top_m"]) < surface_height_m - 2 * d) & (np.asarray(profile["z_bottom_m"]) > 2 * d)
