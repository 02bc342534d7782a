#!/usr/bin/python3
"""Tables of the wall-rebound experiments (docs/physics.md §5.8) from the runs of run.sh.

    /usr/bin/python3 study/wall-rebound/summarise.py OUT_DIR

Per variant (mean and sample standard deviation over its seeds):
  wall/W at N   the side wall's upward force on the grains over their weight, at acceptance of the batch that
                brings the fill to N spheres (/batches wall_force_z_N; N = 50, 100, 450), and the fill height H
  floor/W 450   the apparent mass over the filling mass of the full column
  Then, over the batches after the first (from the traces of bench/wall_trace), for the packing already in
  place before the batch ("old"):
  d(wall_old)/W the change of the wall's force on it from the batch's insertion to its acceptance
  rebound       its mean rise after its lowest point in the batch, max(0, dz_end - min dz), in units of d
  up-slip share the fraction of those batches whose old wall contacts last slipped upwards before acceptance
                (the mean contact-point velocity of the last check with |slip| > 1e-4 m/s is > 0)
Then, pooled over the batches after the first of every run with wall friction and several batches: the old
packing's rise from its lowest point to acceptance (um) against the change of the wall's force on it over the
same time (in W), as a Spearman correlation and in classes of the rise. The conjecture of docs/physics.md §5.8
(the rise after an impact reverses the wall friction) predicts a negative change that grows with the rise.
"""
import csv
import glob
import os
import sys
from collections import defaultdict

import h5py
import numpy as np


def batches(path):
    with h5py.File(path, "r") as f:
        b = f["batches"]
        g = f["material"].attrs["gravity_m_s2"]
        d = f["material"].attrs["particle_diameter_m"]
        return {int(n): (b["wall_force_z_N"][k] / (b["mass_kg"][k] * g), b["bottom_force_z_N"][k] / (b["mass_kg"][k] * g),
                         b["fill_height_m"][k] / d) for k, n in enumerate(b["n_particles"][:])}, d


def trace(path, d):
    rows = defaultdict(list)
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[int(r["batch"])].append(r)
    dwall, rebound, up = [], [], []
    for b, rs in rows.items():
        if b == 1:
            continue
        W = float(rs[0]["weight_N"])
        dwall.append((float(rs[-1]["wall_old_N"]) - float(rs[0]["wall_old_N"])) / W)
        dz = np.array([float(r["dz_old"]) for r in rs])
        rebound.append(max(0.0, dz[-1] - dz.min()) / d)
        moving = [float(r["slip_z_old_wall"]) for r in rs if abs(float(r["slip_z_old_wall"])) > 1e-4]
        up.append(1.0 if moving and moving[-1] > 0 else 0.0)
    return dwall, rebound, up


def rise_and_change(path):
    """Per batch after the first: the old packing's rise after its lowest point (um), the change of the
    wall's force on it from that check to acceptance (in W), and that force at acceptance (in W)."""
    rows = defaultdict(list)
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[int(r["batch"])].append(r)
    out = []
    for b, rs in rows.items():
        if b == 1:
            continue
        W = float(rs[0]["weight_N"])
        dz = np.array([float(r["dz_old"]) for r in rs])
        wo = np.array([float(r["wall_old_N"]) for r in rs]) / W
        k = int(dz.argmin())
        out.append(((dz[-1] - dz[k]) * 1e6, wo[-1] - wo[k], wo[-1]))
    return out


def ms(values, fmt="{:+.3f}"):
    v = np.array(values, dtype=float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return "-"
    return (fmt.format(v.mean()) + " ± " + fmt.format(v.std(ddof=1)).lstrip("+")) if len(v) > 1 else fmt.format(v[0])


def main():
    out = sys.argv[1]
    runs = defaultdict(list)
    for p in sorted(glob.glob(os.path.join(out, "*-s*.h5"))):
        runs[os.path.basename(p).rsplit("-s", 1)[0]].append(p)
    print("| variant | seeds | wall/W at 50 (H/d) | wall/W at 100 (H/d) | wall/W at 450 (H/d) | floor/W 450 | "
          "d(wall_old)/W per batch | rebound (d) | up-slip share |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, paths in runs.items():
        cols = defaultdict(list)
        dw, rb, up = [], [], []
        for p in paths:
            bt, d = batches(p)
            for n in (50, 100, 450):
                w, fl, h = bt.get(n, (np.nan, np.nan, np.nan))
                cols[n].append(w)
                cols[f"h{n}"].append(h)
            cols["floor"].append(bt[max(bt)][1])
            csvp = p[:-3] + ".csv"
            if os.path.exists(csvp):
                a, b, c = trace(csvp, d)
                dw += a
                rb += b
                up += c
        cells = [f"{ms(cols[n])} ({ms(cols[f'h{n}'], '{:.0f}')})" for n in (50, 100, 450)]
        print(f"| {name} | {len(paths)} | " + " | ".join(cells) + f" | {ms(cols['floor'])} | {ms(dw)} | "
              f"{ms(rb, '{:.4f}')} | {ms(up, '{:.2f}')} |")

    pooled = []
    for name, paths in runs.items():
        if name in ("mu_w0", "one_batch"):
            continue
        for p in paths:
            if os.path.exists(p[:-3] + ".csv"):
                pooled += rise_and_change(p[:-3] + ".csv")
    if pooled:
        from scipy.stats import spearmanr
        a = np.array(pooled)
        rho = spearmanr(a[:, 0], a[:, 1])
        print(f"\n{len(a)} batches: Spearman rank correlation of the rise with the change of the wall force "
              f"{rho.statistic:+.2f} (p {rho.pvalue:.1e})\n")
        print("| rise after the lowest point (um) | batches | change of wall force on old packing / W (mean, median) | "
              "share with a decrease | wall force on old packing at acceptance / W |")
        print("|---|---|---|---|---|")
        for lo, hi in ((0, 0.05), (0.05, 0.5), (0.5, 2), (2, np.inf)):
            m = (a[:, 0] >= lo) & (a[:, 0] < hi)
            if m.any():
                print(f"| {lo:g} - {hi:g} | {m.sum()} | {a[m, 1].mean():+.3f}, {np.median(a[m, 1]):+.3f} | "
                      f"{(a[m, 1] < 0).mean():.2f} | {a[m, 2].mean():+.3f} |")


if __name__ == "__main__":
    main()
