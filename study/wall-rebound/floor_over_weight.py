#!/usr/bin/python3
"""Floor force over weight at given fill heights, over the seeds of one variant (docs/physics.md §5.8, D = 8 d).

    /usr/bin/python3 study/wall-rebound/floor_over_weight.py RUN.h5 [RUN.h5 ...] [--heights 7 14 21]

Per run: floor/W = /batches/bottom_force_z_N / (/batches/mass_kg g), interpolated linearly in fill_height_m
(in units of the run's particle diameter) at each height; also its largest value over the batches and its
value after the last batch. Prints, per quantity, the runs' mean and standard error (sd / sqrt(n)).
"""
import argparse
import math
import sys

import h5py
import numpy as np


def floor_over_weight(path, heights_d):
    with h5py.File(path, "r") as f:
        b = f["batches"]
        d = float(f["material"].attrs["particle_diameter_m"])
        g = float(np.linalg.norm(f["material"].attrs["gravity_m_s2"]))
        h = b["fill_height_m"][:] / d
        ratio = b["bottom_force_z_N"][:] / (b["mass_kg"][:] * g)
    if max(heights_d) > h[-1]:
        raise SystemExit(f"floor_over_weight: {path} is filled to {h[-1]:.1f} d, below the height {max(heights_d)} d asked")
    return [float(np.interp(H, h, ratio)) for H in heights_d] + [float(ratio.max()), float(ratio[-1]), float(h[-1])]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="run files of one variant, one per seed")
    p.add_argument("--heights", nargs="+", type=float, default=[7, 14, 21], help="fill heights in d")
    a = p.parse_args(argv)
    rows = np.array([floor_over_weight(r, a.heights) for r in a.runs])
    names = [f"floor/W at {H:g} d" for H in a.heights] + ["largest floor/W", "floor/W at the end", "final height (d)"]
    n = len(a.runs)
    for k, name in enumerate(names):
        col = rows[:, k]
        se = col.std(ddof=1) / math.sqrt(n) if n > 1 else float("nan")
        print(f"{name:22s} {col.mean():.3f} +- {se:.3f}   (runs: {', '.join(f'{v:.3f}' for v in col)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
