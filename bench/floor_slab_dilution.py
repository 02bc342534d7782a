#!/usr/bin/python3
"""How much the floor slab dilutes the stress ratios, and what keeping it would do to k(s)'s k_inf.

    /usr/bin/python3 bench/floor_slab_dilution.py [--build build] [--run RUN.h5] [--heights 1,2,3] [--check]

Runs the small silo of tests/protocol (study/scenes/cylinder.yaml with D = 8 d, 2400 spheres in 5 batches,
settled to rest: tests/protocol/protocol_support.hpp, cylinder_overrides; about 30 s of CPU on one core), or
takes a finished run file with --run, and for each slab height h (in particle diameters d) recomputes the
profile of a copy with `dem profile --slab-height` and prints, for the `branch` profile:
  * the floor slab's k_mean, k_rr and k_wall (the slab whose bottom lies less than d above the floor, which
    janssen-fit leaves out of k(s): in_floor_layer, src/fit/run_file.cpp), against the mean and sd of the
    slabs above it that janssen-fit fits (depth > 2 d, its default --min-profile-depth);
  * k_inf of janssen-fit's k(s) fit (raw_estimates, one repeat) without the floor slab, as janssen-fit does,
    and with it: in a second copy the floor slab's z_bottom_m is set to d, so that in_floor_layer no longer
    selects it; nothing else the fit reads changes.
The floor slab is diluted because below the first layer's centres (z < d/2) a horizontal plane is crossed only
by the floor contacts' vertical branches (docs/run-file.md, /profile): its horizontal stresses are the grains'
times about 1 - (d/2)/h, its sigma_zz is not.

With --check, exits 1 unless at every h, for each ratio, the floor slab's value lies below every slab above it
and below their mean by more than their sd, and k_inf with the floor slab lies below k_inf without it (the
statements docs/run-file.md, docs/fit.md and src/fit/case_analysis.cpp make); exits 0 after printing the table
otherwise. (Were the floor slab one more slab like the others, it would be the lowest of the n + 1 with
probability 1/(n + 1), at most 1/14 here, and at every h and ratio together far less; the slabs' own spread, up
to 0.2, comes from the shallow slabs, whose ratios scatter.) Exit 2: a usage error; 3: dem or janssen-fit failed.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(SOURCE, "study", "scenes", "cylinder.yaml")
# tests/protocol/protocol_support.hpp: cylinder_overrides() and at_rest_settle().
SMALL_SILO = ["container.diameter=0.016", "feeding.particles=2400", "feeding.batches=5",
              "feeding.settle.kinetic_energy=1e-8", "feeding.settle.force_tolerance=1e-4",
              "feeding.settle.window=0.0169"]
RATIOS = ("k_mean", "k_rr", "k_wall")


def run(command, what):
    out = subprocess.run(command, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if out.returncode != 0:
        sys.stderr.write(f"floor_slab_dilution.py: {what} failed (exit {out.returncode}): {' '.join(command)}\n"
                         f"{out.stderr.strip()[-2000:]}\n")
        sys.exit(3)
    return out


def k_inf(janssen_fit, run_file, work, name):
    """janssen-fit case on one run file: {ratio: (raw k_inf, status)}."""
    run([janssen_fit, "case", "--name", name, "--out", work, run_file], f"janssen-fit case {name}")
    with open(os.path.join(work, name + ".json"), encoding="utf-8") as f:
        fits = json.load(f)["repeats"][0]["fits"]["stress_ratio"]
    return {k: (fits[k]["raw_estimates"]["k_inf"]["value"], fits[k]["status"]) for k in RATIOS}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(SOURCE, "build"),
                        help="build directory holding src/app/dem and src/fit/janssen-fit (default: build)")
    parser.add_argument("--run", metavar="RUN.h5", help="a finished run file of a silo, instead of simulating "
                        "the small silo")
    parser.add_argument("--heights", default="1,2,3", help="slab heights in d, comma-separated (default 1,2,3)")
    parser.add_argument("--check", action="store_true",
                        help="exit 1 unless the floor slab's ratios lie below every slab above it and keeping it lowers k_inf")
    args = parser.parse_args()
    try:
        heights = [float(h) for h in args.heights.split(",")]
    except ValueError:
        parser.error(f"--heights: expected slab heights in d separated by commas, got {args.heights!r}")
    if not heights or not all(np.isfinite(h) and h >= 1 for h in heights):
        # Below d the floor layer holds more than one slab, and there is no single floor slab to compare.
        parser.error(f"--heights: expected slab heights of at least 1 d (the floor slab alone in the floor layer), "
                     f"got {args.heights!r}")
    dem = os.path.join(args.build, "src", "app", "dem")
    janssen_fit = os.path.join(args.build, "src", "fit", "janssen-fit")
    for program in (dem, janssen_fit):
        if not os.access(program, os.X_OK):
            parser.error(f"--build: {program} is not built (expected an executable; cmake --build {args.build})")
    if args.run is not None and not os.path.isfile(args.run):
        parser.error(f"--run: no such file {args.run!r} (expected a finished run file)")

    failures = []
    with tempfile.TemporaryDirectory() as work:
        source_run = args.run
        if source_run is None:
            source_run = os.path.join(work, "small-silo.h5")
            command = [dem, "run", SCENE, "--out", source_run, "--threads", "1", "--quiet"]
            for s in SMALL_SILO:
                command += ["--set", s]
            run(command, "dem run of the small silo")
        with h5py.File(source_run, "r") as f:
            d = float(f["material"].attrs["particle_diameter_m"])
            D = float(f["container"].attrs["diameter_m"])
        print(f"{source_run if args.run else 'the small silo of tests/protocol'}: D = {D / d:g} d; "
              f"profile 'branch'; above = the slabs janssen-fit fits (z_bottom >= d, depth > 2 d), mean +- sd")
        print(f"{'h/d':>4} {'ratio':>7} {'floor slab':>10} {'above':>14} {'n':>3}  "
              f"{'k_inf without':>13} {'k_inf with':>10} {'shift':>6}")
        for h in heights:
            copy = os.path.join(work, f"h{h:g}.h5")
            shutil.copyfile(source_run, copy)
            run([dem, "profile", copy, "--slab-height", repr(h * d), "--quiet"], f"dem profile --slab-height {h} d")
            with h5py.File(copy, "r") as f:
                p = {k: f["profile/branch"][k][()] for k in ("z_bottom_m", "depth_m") + RATIOS}
            floor = ~(p["z_bottom_m"] >= d)  # in_floor_layer, src/fit/run_file.cpp
            if floor.sum() != 1 or not floor[0]:
                sys.stderr.write(f"floor_slab_dilution.py: at h = {h:g} d, {floor.sum()} slabs lie in the floor "
                                 "layer (expected the bottom slab alone: h >= d)\n")
                sys.exit(2)
            fitted = ~floor & (p["depth_m"] > 2 * d)
            without = k_inf(janssen_fit, copy, work, f"without-h{h:g}")
            with h5py.File(copy, "r+") as f:
                z = f["profile/branch/z_bottom_m"]
                z[0] = d
            with_floor = k_inf(janssen_fit, copy, work, f"with-h{h:g}")
            for ratio in RATIOS:
                above = p[ratio][fitted & np.isfinite(p[ratio])]
                mean, sd = above.mean(), above.std(ddof=1)
                (k0, s0), (k1, s1) = without[ratio], with_floor[ratio]
                print(f"{h:4g} {ratio:>7} {p[ratio][0]:10.3f} {mean:8.3f} +- {sd:4.3f} {above.size:3d}  "
                      f"{k0:13.3f} {k1:10.3f} {k1 - k0:+6.3f}")
                if not (p[ratio][0] < above.min() and p[ratio][0] < mean - sd):
                    failures.append(f"h = {h:g} d: the floor slab's {ratio} {p[ratio][0]:.3f} is not below every "
                                    f"slab above it (lowest {above.min():.3f}) and their mean by more than their "
                                    f"sd ({mean:.3f} +- {sd:.3f})")
                if not k1 < k0:
                    failures.append(f"h = {h:g} d: {ratio}'s k_inf with the floor slab, {k1:.3f}, is not below "
                                    f"k_inf without it, {k0:.3f}")
    print("k_inf: janssen-fit's raw estimate (one repeat); 'with': the floor slab counted as a slab of the bulk")
    if args.check:
        for f in failures:
            print("FAIL:", f)
        if failures:
            sys.exit(1)
        print("check: at every h the floor slab's ratios lie below every slab above it and below their mean by "
              "more than their sd, and keeping the floor slab lowers each k_inf")


if __name__ == "__main__":
    main()
