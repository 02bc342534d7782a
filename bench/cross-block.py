#!/usr/bin/python3
"""How many contacts and listed pairs of a packing cross a sweep block boundary (step/forces.cpp).

Usage: /usr/bin/python3 bench/cross-block.py RUN.h5 [--skin-diameters 0.2] [--blocks 2048 5625 8192]

Reads the final particle positions of a run file (in the run's own order, which is the spatial order the
feeding leaves), finds every pair closer than R_i + R_j (a contact) or R_i + R_j + skin (a listed pair) among
particles at most --window places apart (the contacts of a packing in spatial order are far closer than that;
the largest offset found is printed, so a too small window shows), and prints for each block size the share
of pairs whose two particles lie in different blocks: those are the pairs the second pass adds.
"""
import argparse

import h5py
import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run")
parser.add_argument("--skin-diameters", type=float, default=0.2, help="neighbour skin in mean diameters")
parser.add_argument("--blocks", type=int, nargs="+", default=[2048, 5625, 8192])
parser.add_argument("--window", type=int, default=4000, help="largest index offset searched")
args = parser.parse_args()

with h5py.File(args.run, "r") as f:
    x = f["particles/position_m"][:]
    r = f["particles/radius_m"][:]
n = len(x)
skin = args.skin_diameters * 2 * r.mean()
pairs, contacts = [], []
for off in range(1, min(args.window, n)):
    d = np.linalg.norm(x[off:] - x[:-off], axis=1)
    reach = r[off:] + r[:-off]
    i = np.arange(n - off)
    for keep, out in ((d < reach + skin, pairs), (d < reach, contacts)):
        out.append(np.stack([i[keep], i[keep] + off], 1))
P, C = np.concatenate(pairs), np.concatenate(contacts)
print(f"{n} particles: {len(P) / n:.2f} listed pairs and {len(C) / n:.2f} contacts per particle "
      f"(skin {skin:.3g} m), largest index offset of a contact {int((C[:, 1] - C[:, 0]).max())}")
for b in args.blocks:
    print(f"blocks of {b}: {100 * np.mean(P[:, 0] // b != P[:, 1] // b):.1f} % of the listed pairs and "
          f"{100 * np.mean(C[:, 0] // b != C[:, 1] // b):.1f} % of the contacts cross a block boundary")
