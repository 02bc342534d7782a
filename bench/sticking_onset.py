#!/usr/bin/python3
"""Where a settled packing stops being at rest as the time step grows: the onset of the sticking tangential
springs' chatter (docs/physics.md §3), against the stability limit `dem check` gives.

    /usr/bin/python3 bench/sticking_onset.py [--build build] [--seeds 11-13] [--fractions 0.196,0.6,...]
                                             [--locked] [--work DIR]

Pours the ci profile's base case D6 (study/scenes/cylinder.yaml, D = 6 d, 648 spheres in 5 batches, settle max
0.6 s, mu = 0.3: study/config.yaml's ci profile; about 2 s a run on one core) at the scene's step, then runs each
settled packing on for 0.2 s at each time step dt = fraction x T_R with nothing fed: the scene's material and
law, the particles of the run file's final state as particles.list (positions, velocities, angular velocities;
the tangential springs start empty and reload under gravity) and time.allow_unstable, so that the engine's
blow-up checks decide. Prints, for each fraction, over the seeds: how many runs finished, the mean kinetic
energy per particle at the end (in m g d, the settling criterion's unit), the fractions of sliding pair and
wall contacts and the median displacement since the pour (in d); and the limit `dem check --json` gives
(critical_dt_s / rayleigh_time_s). --locked sets the rolling friction of particles and walls to the radius,
R: model A's rolling limit (§2.5) then holds each sphere's rotation while R |F_t| < R F_n, which takes the
rotation out of the sticking springs' mode. The figures of docs/physics.md §3 are this command's output.
Runs are kept in --work (default: a temporary folder, removed). Exit 2: a usage error; 3: dem failed where
it should not (the pour or dem check).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import yaml

from cli_args import seed_list  # bench/cli_args.py, beside this script

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(SOURCE, "study", "scenes", "cylinder.yaml")
# The ci profile's base case (as bench/lever_arm_cost.py: study/config.yaml's ci profile).
CASE = ["container.diameter=0.012", "particles.material.sliding_friction=0.3",
        "walls.material.sliding_friction=0.3", "feeding.particles=648", "feeding.batches=5",
        "feeding.settle.max_time=0.6"]
DURATION_S = 0.2
FRACTIONS = [0.196, 0.6, 0.7, 0.8, 0.85, 0.9, 1.0, 1.1, 1.2]


def fraction_list(text):
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--fractions: got '{text}', expected a comma list of numbers > 0")
    if not all(v > 0 for v in values):
        raise argparse.ArgumentTypeError(f"--fractions: got '{text}', expected a comma list of numbers > 0")
    return values


def run(cmd, must_pass=True):
    done = subprocess.run(cmd, capture_output=True, text=True)
    if must_pass and done.returncode != 0:
        sys.stderr.write(f"sticking_onset: {' '.join(cmd)} failed (exit {done.returncode}):\n{done.stderr}")
        sys.exit(3)
    return done


def restart_scene(poured, fraction, rayleigh_time_s, locked):
    """The scene of a poured run file's final state, stepped at fraction x T_R, nothing fed."""
    with h5py.File(poured, "r") as f:
        scene = yaml.safe_load(f.attrs["scene_yaml"])
        p = f["particles"]
        x, v, w = p["position_m"][:], p["velocity_m_s"][:], p["angular_velocity_rad_s"][:]
    del scene["feeding"]
    scene.pop("seed", None)  # a plain run refuses a seed (it draws nothing)
    scene["time"] = {"step": fraction * rayleigh_time_s, "duration": DURATION_S, "allow_unstable": True}
    scene["output"] = {"sample_interval": 0, "sample_times": []}
    if locked:
        for side in ("particles", "walls"):
            scene[side]["material"]["rolling_friction"] = 0.5 * scene["particles"]["diameter"]
    scene["particles"]["list"] = [{"position": [float(a) for a in x[k]], "velocity": [float(a) for a in v[k]],
                                   "angular_velocity": [float(a) for a in w[k]]} for k in range(len(x))]
    return scene


def measure(build, work, seeds, fractions, locked):
    dem = os.path.join(build, "src", "app", "dem")
    check = json.loads(run([dem, "check", SCENE, "--json"] + [a for kv in CASE for a in ("--set", kv)]).stdout)
    rayleigh = check["rayleigh_time_s"]
    rows = {f: [] for f in fractions}
    for s in seeds:
        poured = os.path.join(work, f"poured{s}.h5")
        run([dem, "run", SCENE, "--out", poured, "--no-xdmf", "--threads", "1", "--quiet"] +
            [a for kv in CASE + [f"seed={s}"] for a in ("--set", kv)])
        with h5py.File(poured, "r") as f:
            x0 = f["particles/position_m"][:]
            d = f["material"].attrs["particle_diameter_m"]
        for fraction in fractions:
            scene = restart_scene(poured, fraction, rayleigh, locked)
            path = os.path.join(work, f"seed{s}_dt{fraction}")
            with open(path + ".yaml", "w") as out:
                yaml.safe_dump(scene, out)
            done = run([dem, "run", path + ".yaml", "--out", path + ".h5", "--no-xdmf", "--threads", "1",
                        "--quiet"], must_pass=False)
            if done.returncode != 0:
                rows[fraction].append(None)
                continue
            with h5py.File(path + ".h5", "r") as f:
                p, c = f["particles"], f["contacts"]
                m, r = p["mass_kg"][:], p["radius_m"][:]
                kinetic = 0.5 * m * (p["velocity_m_s"][:] ** 2).sum(1) + \
                    0.2 * m * r * r * (p["angular_velocity_rad_s"][:] ** 2).sum(1)
                g = float(np.linalg.norm(scene["gravity"]))
                pair = c["j"][:] >= 0
                sliding = c["sliding"][:].astype(bool)
                moved = np.linalg.norm(p["position_m"][:] - x0, axis=1)
                rows[fraction].append({"energy": kinetic.mean() / (m.mean() * g * d),
                                       "pairs": sliding[pair].mean(), "walls": sliding[~pair].mean(),
                                       "moved": np.median(moved) / d})
    return check, rows


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=os.path.join(SOURCE, "build"), help="build folder with dem")
    p.add_argument("--seeds", type=seed_list, default=[11, 12, 13], help="seeds, A-B or a,b,c (11-13)")
    p.add_argument("--fractions", type=fraction_list, default=FRACTIONS,
                   help="time steps in Rayleigh times, a comma list (" + ",".join(map(str, FRACTIONS)) + ")")
    p.add_argument("--locked", action="store_true", help="rolling friction = R: the rotation held (see above)")
    p.add_argument("--work", help="folder for the runs (kept); default a temporary one (removed)")
    a = p.parse_args()
    if a.work:
        os.makedirs(a.work, exist_ok=True)
        check, rows = measure(a.build, a.work, a.seeds, a.fractions, a.locked)
    else:
        with tempfile.TemporaryDirectory() as work:
            check, rows = measure(a.build, work, a.seeds, a.fractions, a.locked)
    print(f"settled ci base case D6, seeds {','.join(map(str, a.seeds))}, run on {DURATION_S} s at each step"
          f"{', rotation held (rolling friction R)' if a.locked else ''}; dem check's limit: "
          f"{check['critical_dt_s'] / check['rayleigh_time_s']:.3f} T_R; means over the finished runs")
    print(f"{'dt/T_R':>7s} {'finished':>9s} {'E_kin/(N m g d)':>16s} {'sliding pairs':>14s} {'sliding walls':>14s}"
          f" {'median moved (d)':>17s}")
    for fraction in a.fractions:
        done = [r for r in rows[fraction] if r is not None]
        line = f"{fraction:7.3g} {len(done):4d} of {len(rows[fraction]):<2d}"
        if done:
            mean = {k: np.mean([r[k] for r in done]) for k in done[0]}
            line += f" {mean['energy']:16.2g} {mean['pairs']:14.3f} {mean['walls']:14.3f} {mean['moved']:17.2g}"
        print(line)


if __name__ == "__main__":
    main()
