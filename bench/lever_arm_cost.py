#!/usr/bin/python3
"""What the slip's lever arm changes in a small silo: contact.tangential.lever_arm = radius (the default, as
LAMMPS) against radius_minus_half_overlap (R - delta_n/2, the middle of the overlap, as LIGGGHTS), over seeds.

    /usr/bin/python3 bench/lever_arm_cost.py [--build build] [--seeds 11-20] [--work DIR]

Runs the ci profile's base case D6 (study/scenes/cylinder.yaml, D = 6 d, 648 spheres in 5 batches, settle max
0.6 s, mu = 0.3: study/config.yaml's ci profile) with each lever arm and each seed (about 2 s a run on one
core), fits each arm's runs with `janssen-fit case`, and prints, mean +- sd over the seeds for each arm: the
final floor stress, the steps, the bottom Janssen fit's k and sigma_sat per seed and the bulk packing fraction,
with the difference in units of the default's sd and Welch's p. The figures of docs/physics.md §2.4 are this
command's output. Runs are kept in --work (default: a temporary folder, removed). Exit 2: a usage error; 3: dem
or janssen-fit failed.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from scipy import stats

from cli_args import seed_list  # bench/cli_args.py, beside this script

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(SOURCE, "study", "scenes", "cylinder.yaml")
ARMS = ("radius", "radius_minus_half_overlap")
# The ci profile's base case (study/config.yaml: base_diameter_d 6, fill_height_d 20 -> 20 * 0.9 * 6^2 = 648,
# batches 5, settle_max_time_s 0.6; the base friction 0.3 of the scene on particles and walls).
CASE = ["container.diameter=0.012", "particles.material.sliding_friction=0.3",
        "walls.material.sliding_friction=0.3", "feeding.particles=648", "feeding.batches=5",
        "feeding.settle.max_time=0.6"]


def run(cmd):
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.stderr.write(f"lever_arm_cost: {' '.join(cmd)} failed (exit {done.returncode}):\n{done.stderr}")
        sys.exit(3)


def measure(build, work, seeds):
    dem, fit = os.path.join(build, "src", "app", "dem"), os.path.join(build, "src", "fit", "janssen-fit")
    out = {}
    for arm in ARMS:
        files = []
        for s in seeds:
            path = os.path.join(work, arm, f"seed{s}.h5")
            os.makedirs(os.path.dirname(path), exist_ok=True)
            sets = [a for kv in CASE + [f"seed={s}", f"contact.tangential.lever_arm={arm}"] for a in ("--set", kv)]
            run([dem, "run", SCENE, "--out", path, "--no-xdmf", "--threads", "1", "--quiet"] + sets)
            files.append(path)
        run([fit, "case", "--name", "D6", "--out", os.path.join(work, f"fit_{arm}")] + files)
        fitted = json.load(open(os.path.join(work, f"fit_{arm}", "D6.json")))

        def per_repeat(*keys, needs_usable_lambda=False):
            """One value per repeat, NaN where null and, for k and sigma_sat of the bottom Janssen fit, where that
            fit's lambda is not usable (janssen-fit's lambda_usable: at a solver bound or not determined by the
            data, so k and sigma_sat are the bound's numbers; docs/fit.md "Usable λ")."""
            values = []
            for r in fitted["repeats"]:
                v = r
                for k in keys:
                    v = v.get(k) if isinstance(v, dict) else None
                if needs_usable_lambda and not r["fits"]["bottom"]["janssen"]["lambda_usable"]:
                    v = None
                values.append(np.nan if v is None else v)
            return np.array(values, float)

        final, steps = [], []
        for path in files:
            with h5py.File(path, "r") as f:
                final.append(f["batches/bottom_stress_Pa"][-1])
                steps.append(f.attrs["steps"])
        janssen = ("fits", "bottom", "janssen", "estimates")
        out[arm] = {"final floor stress (Pa)": np.array(final, float), "steps": np.array(steps, float),
                    "bottom Janssen k": per_repeat(*janssen, "janssen_k", "value", needs_usable_lambda=True),
                    "bottom Janssen sigma_sat (Pa)": per_repeat(*janssen, "saturation_stress_Pa", "value",
                                                                needs_usable_lambda=True),
                    "bulk packing fraction": per_repeat("bulk_packing_fraction")}
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=os.path.join(SOURCE, "build"), help="build folder with dem and janssen-fit")
    p.add_argument("--seeds", type=seed_list, default=list(range(11, 21)), help="seeds, A-B or a,b,c (11-20)")
    p.add_argument("--work", help="folder for the runs and fits (kept); default a temporary one (removed)")
    a = p.parse_args()
    if len(a.seeds) < 2:
        p.error(f"--seeds: got {len(a.seeds)} seed, expected at least 2 (an sd over the seeds)")
    if a.work:
        values = measure(a.build, a.work, a.seeds)
    else:
        with tempfile.TemporaryDirectory() as work:
            values = measure(a.build, work, a.seeds)
    n = len(a.seeds)
    print(f"lever arm, ci base case D6, seeds {a.seeds[0]}..{a.seeds[-1]} ({n}), mean +- sd over the seeds")
    print(f"{'quantity':30s} {ARMS[0]:>22s} {ARMS[1]:>28s}   diff/sd(default)  Welch p")
    for q in values[ARMS[0]]:
        x, y = values[ARMS[0]][q], values[ARMS[1]][q]
        if not (np.isfinite(x).all() and np.isfinite(y).all()):
            print(f"{q:30s} not resolved in every repeat ({int(np.isfinite(x).sum())} and {int(np.isfinite(y).sum())} of {n})")
            continue
        sd = x.std(ddof=1)
        p_value = stats.ttest_ind(x, y, equal_var=False).pvalue
        print(f"{q:30s} {x.mean():12.5g} +- {x.std(ddof=1):7.3g} {y.mean():18.5g} +- {y.std(ddof=1):7.3g}   "
              f"{(y.mean() - x.mean()) / sd:+8.2f}        {p_value:.2f}")
    x, y = values[ARMS[0]]["final floor stress (Pa)"], values[ARMS[1]]["final floor stress (Pa)"]
    F = y.var(ddof=1) / x.var(ddof=1)
    print(f"final floor stress: variance ratio {F:.2f}, two-sided F-test p "
          f"{2 * min(stats.f.sf(F, n - 1, n - 1), stats.f.cdf(F, n - 1, n - 1)):.2f}")


if __name__ == "__main__":
    main()
