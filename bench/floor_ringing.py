#!/usr/bin/python3
"""How the floor force of a fill approaches the weight, batch by batch, from `fill_profile --checks`
(bench/BENCHMARKS.md, "The periodic box's floor force"; issue 19).

    /usr/bin/python3 bench/floor_ringing.py CHECKS.csv [--energy 1e-4] [--tolerance 1e-3] [--window 0.02]
                                            [--min-time 0.05]

Per batch:
  at_rest_s   the elapsed time from which the kinetic energy stays below the threshold;
  max_dev     the largest |F/W - 1| after that (F the floor force, W the weight of all particles);
  end_dev     F/W - 1 at the batch's last check;
  end_range   the floor force's range over the last window, over its mean (what the criterion compares
              with the tolerance);
  ring_Hz     half the sign changes of F - W per second after at_rest_s (the ringing's frequency; a check
              every 2 ms resolves up to 250 Hz);
  accepted_s  when the run accepted the batch (- : at max_time).
Then when other criteria would have accepted each batch, replayed on the same checks (exact for the first
batch only: later batches would start from another packing) and how far the floor force was from the weight
at that moment:
  range x3, range x10   the run's criterion with 3 and 10 times the tolerance;
  window mean           the mean floor force of the last window against that of the window before, within the
                        tolerance (insensitive to a ringing shorter than the window);
  energy only           the energy test and min_time alone (no floor-force test at all).
"""
import argparse
import csv
import math
import sys
from collections import defaultdict

import numpy as np

from check_fill_checks import WINDOW_SLACK_S, window_holds  # the run's range test (src/dem/protocol/settling.cpp)


def load(path):
    batches = defaultdict(list)
    with open(path) as f:
        for r in csv.DictReader(f):
            batches[int(r["batch"])].append(
                [float(r[k]) for k in ("elapsed_s", "energy_per_mgd", "floor_force_N", "weight_N", "accepted")])
    return {b: np.array(rows) for b, rows in sorted(batches.items())}


def first(times, ok):
    idx = np.flatnonzero(ok)
    return int(idx[0]) if len(idx) else None


def mean_test(t, f, k, window, tolerance):
    cur = (t > t[k] - window) & (t <= t[k])
    prev = (t > t[k] - 2 * window) & (t <= t[k] - window)
    if t[k] - 2 * window < t[0] or not prev.any():
        return False
    return abs(f[cur].mean() - f[prev].mean()) <= tolerance * abs(f[cur].mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checks")
    ap.add_argument("--energy", type=float, default=1e-4)
    ap.add_argument("--tolerance", type=float, default=1e-3)
    ap.add_argument("--window", type=float, default=0.02)
    ap.add_argument("--min-time", type=float, default=0.05)
    a = ap.parse_args()
    data = load(a.checks)
    print(f"{'batch':>5} {'at_rest_s':>9} {'max_dev':>8} {'end_dev':>9} {'end_range':>9} {'ring_Hz':>7} {'accepted_s':>10}")
    for b, rows in data.items():
        t, e, f, w, acc = rows.T
        moving = np.flatnonzero(e >= a.energy)
        k0 = int(moving[-1]) + 1 if len(moving) else 0
        dev = f / w - 1
        after = dev[k0:]
        # The criterion's window (check_fill_checks.window_holds): the samples inside it plus the newest one at
        # or before its start. `t >= t[-1] - window` lost that one whenever the subtraction rounded above the
        # check that lies on the start (checks 2 ms apart, 0.058 - 0.02 > 0.038), so the range was not the one
        # the criterion compared.
        start = t[-1] - a.window + WINDOW_SLACK_S
        begin = max((j for j in range(len(t)) if t[j] <= start), default=0)
        win = f[begin:]
        end_range = (win.max() - win.min()) / win.mean()
        span = t[-1] - t[k0] if k0 < len(t) else 0
        ring = np.sum(np.diff(np.sign(after)) != 0) / span / 2 if span > 0 and len(after) > 2 else math.nan
        print(f"{b:5d} {t[min(k0, len(t) - 1)]:9.3f} {np.abs(after).max() if len(after) else math.nan:8.4f} "
              f"{dev[-1]:+9.5f} {end_range:9.5f} {ring:7.1f} {(f'{t[-1]:.3f}' if acc[-1] else '-'):>10}")
    variants = {
        "range x3": lambda t, e, f, k: window_holds(t, f, k, a.window, 3 * a.tolerance),
        "range x10": lambda t, e, f, k: window_holds(t, f, k, a.window, 10 * a.tolerance),
        "window mean": lambda t, e, f, k: mean_test(t, f, k, a.window, a.tolerance),
        "energy only": lambda t, e, f, k: True,
    }
    print("\nreplayed acceptance: time s (|F/W - 1| then); - : not within the run's checks")
    print(f"{'batch':>5} " + " ".join(f"{v:>20}" for v in variants))
    for b, rows in data.items():
        t, e, f, w, _ = rows.T
        cells = []
        for test in variants.values():
            k = first(t, [(e[j] < a.energy and t[j] >= a.min_time and test(t, e, f, j)) for j in range(len(t))])
            cells.append(f"{t[k]:.3f} ({abs(f[k] / w[k] - 1):.4f})" if k is not None else "-")
        print(f"{b:5d} " + " ".join(f"{c:>20}" for c in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
