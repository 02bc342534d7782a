#!/usr/bin/python3
"""Gaps of the listed pairs of a settled packing: how many pairs lie within d + skin, how many touch, and
what share has a gap above a few thresholds (bench/BENCHMARKS.md, thirteenth session, "an inner list of
the near pairs").

    /usr/bin/python3 bench/pair_gaps.py PACKING.data [--skin-d 0.2]

PACKING.data is a LIGGGHTS data file as bench/liggghts/convert.py writes it (equal spheres: id type
diameter density x y z). Pairs are found on a cubic grid of cells of width d + skin, each pair once.
"""
import argparse
import itertools

import numpy as np


def read_packing(path):
    lines = open(path).read().splitlines()
    start = lines.index("Atoms") + 2
    rows = [l.split() for l in lines[start:] if l.strip()]
    data = np.array([[float(v) for v in r[:7]] for r in rows])
    diameters = np.unique(data[:, 2])
    if len(diameters) != 1:
        raise SystemExit(f"pair_gaps: expected equal spheres, found {len(diameters)} diameters")
    return data[:, 4:7], diameters[0]


def listed_pairs(x, cutoff):
    cell = np.floor((x - x.min(axis=0)) / cutoff).astype(np.int64)
    dims = cell.max(axis=0) + 3
    key = lambda c: (c[:, 0] * dims[1] + c[:, 1]) * dims[2] + c[:, 2]
    order = np.argsort(key(cell + 1), kind="stable")
    sorted_keys = key(cell + 1)[order]
    gaps = []
    for offset in itertools.product((-1, 0, 1), repeat=3):
        k = key(cell + 1 + np.array(offset))
        lo = np.searchsorted(sorted_keys, k, side="left")
        hi = np.searchsorted(sorted_keys, k, side="right")
        for i in np.nonzero(hi > lo)[0]:
            j = order[lo[i]:hi[i]]
            j = j[j > i]
            r = np.linalg.norm(x[j] - x[i], axis=1)
            gaps.append(r[r < cutoff])
    return np.concatenate(gaps)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("packing")
    ap.add_argument("--skin-d", type=float, default=0.2, help="neighbour skin in diameters (default 0.2)")
    a = ap.parse_args()
    x, d = read_packing(a.packing)
    distance = listed_pairs(x, d * (1 + a.skin_d))
    gap = distance - d
    n = len(x)
    print(f"{n} spheres of d = {d} m, skin {a.skin_d} d: {len(gap) / n:.2f} listed pairs and "
          f"{np.count_nonzero(gap < 0) / n:.2f} contacts per particle")
    for t in (0.01, 0.025, 0.05, 0.1):
        print(f"gap above {t} d: {100 * np.count_nonzero(gap > t * d) / len(gap):.1f} % of the listed pairs")


if __name__ == "__main__":
    main()
