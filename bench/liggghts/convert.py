#!/usr/bin/python3
"""Turns the final packing of a `dem run` into the inputs of a side-by-side timing against LIGGGHTS.

Usage: bench/liggghts/convert.py RUN.h5 OUTDIR [--steps N] [--scene-from RUN2.h5] [--stack-to N]
  RUN.h5 may also be a checkpoint (RUN.h5.ckpt, written after each batch; give --scene-from with the run file
  that holds the scene, e.g. the RUN.h5.part of the running run).
  --stack-to N : add copies of the packing's lowest particles on top of it, 0.05 d above its highest top,
                 until it holds N particles (NOT settled: run OUTDIR/table1-list.yaml with dem run first,
                 then convert that run's final packing).

Needs Debian's /usr/bin/python3 with python3-h5py, python3-numpy and python3-yaml.
Writes, all at rest (velocities and angular velocities set to zero, no tangential history):
  OUTDIR/packing.data   the packing as a LIGGGHTS data file (atom_style granular: id type diameter density x y z),
                        positions printed with 17 significant digits, so both codes load the same doubles;
                        bench_packing reads this same file
  OUTDIR/in.packing     the LIGGGHTS input: the same container (primitive zplane floor at z = 0 and zcylinder
                        of radius D/2), dt, skin, gravity, and the LIGGGHTS-compatible law
                        (model hertz, tangential history, rolling_friction cdt)
  OUTDIR/matched.yaml   our scene with the LIGGGHTS-compatible law (restitution + linear_spring + relative_omega),
                        no particles: bench_packing adds those of packing.data
  OUTDIR/table1.yaml    our scene with the run's own law (Table 1: viscoelastic + Mindlin-Deresiewicz + own omega)
  OUTDIR/table1-list.yaml  the same with the particles listed (for dem run; time.duration from --duration)
  OUTDIR/params.txt     the matched constants (restitution, damping ratio, rolling coefficients) and how they follow
"""
import argparse
import math
import os
import sys

import h5py
import numpy as np
import yaml


def restitution_viscoelastic(v, A, p, e_star, r_star, m_star):
    """Normal restitution of the viscoelastic Hertz law f = k (d^1.5 + p A sqrt(d) d'), f >= 0, for a head-on
    impact at speed v: integrated numerically (RK4 at 1/2000 of the collision time)."""
    k = 4.0 / 3.0 * e_star * math.sqrt(r_star)
    tc = 3.2145 * (m_star / k) ** 0.4 * v ** -0.2
    h = tc / 2000.0

    def acc(d, dd):
        if d <= 0:
            return 0.0
        return -max(0.0, k * (d ** 1.5 + p * A * math.sqrt(d) * dd)) / m_star

    d, dd = 0.0, v
    for _ in range(200000):
        k1v, k1a = dd, acc(d, dd)
        k2v, k2a = dd + 0.5 * h * k1a, acc(d + 0.5 * h * k1v, dd + 0.5 * h * k1a)
        k3v, k3a = dd + 0.5 * h * k2a, acc(d + 0.5 * h * k2v, dd + 0.5 * h * k2a)
        k4v, k4a = dd + h * k3a, acc(d + h * k3v, dd + h * k3a)
        d += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        dd += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        if d <= 0 and dd < 0:
            return -dd / v
    raise RuntimeError("collision did not end")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("outdir")
    ap.add_argument("--steps", type=int, default=2000, help="steps of the timed run (default 2000)")
    ap.add_argument("--impact-speed", type=float, default=None,
                    help="speed at which the restitution is matched (default: the scene's check.impact_speed)")
    ap.add_argument("--scene-from", help="take the scene from this run file (for a checkpoint)")
    ap.add_argument("--stack-to", type=int, default=0, help="stack copies of the packing up to this many particles")
    ap.add_argument("--sort", action="store_true",
                    help="write the particles in spatial order (cells of one diameter, z then y then x), as LIGGGHTS "
                         "keeps them (atom_modify sort); default: the run's order (insertion order)")
    ap.add_argument("--duration", type=float, default=0.05, help="time.duration of table1-list.yaml (s)")
    a = ap.parse_args()

    with h5py.File(a.run, "r") as f:
        if "particles/position_m" in f:  # a run file
            status = f.attrs["status"]
            if (status.decode() if isinstance(status, bytes) else status) != "finished":
                sys.exit(f"convert: {a.run} is not a finished run")
            x = f["particles/position_m"][...]
            r = f["particles/radius_m"][...]
        else:  # a checkpoint
            x = f["particles/position"][...]
            r = f["particles/radius"][...]
        scene_file = a.scene_from or a.run
    with h5py.File(scene_file, "r") as f:
        text = f.attrs["scene_yaml"]
        scene = yaml.safe_load(text.decode() if isinstance(text, bytes) else text)
    side = scene["container"]["side"]
    if a.stack_to > len(r):
        order = np.argsort(x[:, 2])
        d0 = float(scene["particles"]["diameter"])
        xs, rs = [x], [r]
        total = len(r)
        while total < a.stack_to:
            shift = float(np.max(np.concatenate(xs)[:, 2] + np.concatenate(rs))) + 0.05 * d0
            take = order[:min(len(r), a.stack_to - total)]
            base = float(np.min(x[take, 2] - r[take]))
            xs.append(x[take] + np.array([0.0, 0.0, shift - base]))
            rs.append(r[take])
            total += len(take)
        x, r = np.concatenate(xs), np.concatenate(rs)
    if a.sort:
        d0 = float(scene["particles"]["diameter"])
        cell = np.floor((x - x.min(axis=0)) / d0).astype(np.int64)
        order = np.lexsort((cell[:, 0], cell[:, 1], cell[:, 2]))
        x, r = x[order], r[order]
    if side != "cylinder" or not scene["container"]["floor"]:
        sys.exit("convert: needs a packing in a cylinder with a floor")

    D = float(scene["container"]["diameter"])
    Rc = 0.5 * D
    dt = float(scene["time"]["step"])
    skin = float(scene["neighbor"]["skin"])
    rho = float(scene["particles"]["density"])
    g = np.array(scene["gravity"], dtype=float)
    pm = scene["particles"]["material"]
    wm = scene["walls"]["material"]
    E, nu, mu, mur = (float(pm[k]) for k in ("youngs_modulus", "poisson_ratio", "sliding_friction", "rolling_friction"))
    Ew, nuw, muw, murw = (float(wm[k]) for k in ("youngs_modulus", "poisson_ratio", "sliding_friction",
                                                 "rolling_friction"))
    n = len(r)
    d_nominal = float(scene["particles"]["diameter"])

    # Restitution that matches the viscoelastic law at the reference impact speed (pair of nominal particles).
    normal = scene["contact"]["normal"]
    v_ref = a.impact_speed or float(scene["check"]["impact_speed"])
    e_star = 1.0 / (2 * (1 - nu * nu) / E)
    r_pair = 0.25 * d_nominal
    m_pair = 0.5 * rho * math.pi / 6 * d_nominal ** 3
    if normal["model"] == "viscoelastic":
        e = restitution_viscoelastic(v_ref, float(normal["dissipation_time"]), float(normal["damping_prefactor"]),
                                     e_star, r_pair, m_pair)
        e_low = restitution_viscoelastic(0.1, float(normal["dissipation_time"]), float(normal["damping_prefactor"]),
                                         e_star, r_pair, m_pair)
    else:
        e = e_low = float(normal["restitution"])
    beta = abs(math.log(e)) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    gamma_t = math.sqrt(5.0 / 6.0) * beta
    # LIGGGHTS cdt: |M| = mu_cdt |F_n| R*, dimensionless; ours: mu_r |F_n| with mu_r a length. R* = R/2 for a pair
    # of equal spheres, R for a wall contact.
    R = 0.5 * d_nominal
    if np.ptp(r) > 1e-12 * R:
        print("convert: warning: polydisperse packing; the rolling coefficients match the nominal radius only")
    mu_cdt_pp = mur / (0.5 * R)
    mu_cdt_pw = murw / R

    os.makedirs(a.outdir, exist_ok=True)
    top = float(np.max(x[:, 2] + r))
    margin = 2 * d_nominal
    with open(os.path.join(a.outdir, "packing.data"), "w") as out:
        out.write(f"LIGGGHTS data file: final packing of {a.run} ({n} spheres), at rest\n\n")
        out.write(f"{n} atoms\n2 atom types\n\n")
        out.write(f"{-Rc - margin:.9g} {Rc + margin:.9g} xlo xhi\n{-Rc - margin:.9g} {Rc + margin:.9g} ylo yhi\n")
        out.write(f"{-margin:.9g} {top + 4 * margin:.9g} zlo zhi\n\nAtoms\n\n")
        for i in range(n):
            out.write(f"{i + 1} 1 {2 * r[i]:.17g} {rho:.17g} {x[i, 0]:.17g} {x[i, 1]:.17g} {x[i, 2]:.17g}\n")

    gnorm = float(np.linalg.norm(g))
    gdir = g / gnorm
    with open(os.path.join(a.outdir, "in.packing"), "w") as out:
        out.write(f"""# LIGGGHTS-PUBLIC 3.8 input written by bench/liggghts/convert.py from {a.run}
# The settled packing at rest in a cylinder D = {D} m with a floor at z = 0; {a.steps} timed steps.
# Run: liggghts -in in.packing -var steps N   (or mpirun -np 2 liggghts -in in.packing -var steps N)
variable steps index {a.steps}
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
processors * * *
read_data packing.data
neighbor {skin!r} bin
neigh_modify delay 0
# type 1: particles, type 2: the walls (same elastic constants as the run's wall material)
fix m1 all property/global youngsModulus peratomtype {E!r} {Ew!r}
fix m2 all property/global poissonsRatio peratomtype {nu!r} {nuw!r}
fix m3 all property/global coefficientRestitution peratomtypepair 2 {e!r} {e!r} {e!r} {e!r}
fix m4 all property/global coefficientFriction peratomtypepair 2 {mu!r} {muw!r} {muw!r} {muw!r}
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {mu_cdt_pp!r} {mu_cdt_pw!r} {mu_cdt_pw!r} {mu_cdt_pw!r}
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
timestep {dt!r}
fix gravi all gravity {gnorm!r} vector {gdir[0]!r} {gdir[1]!r} {gdir[2]!r}
fix floor all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0.0 store_force yes
fix side all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zcylinder {Rc!r} 0.0 0.0 store_force yes
fix integr all nve/sphere
# checks: floor force (sum of F_z on the particles), pair contacts (overlap > 0, each counted by both
# particles), floor and cylinder contacts (overlap > 0)
compute fb all reduce sum f_force_floor[3]
compute ca all contact/atom
compute nca all reduce sum c_ca
compute rad all property/atom radius
variable flc atom "(z-c_rad)<0"
variable cyc atom "(sqrt(x*x+y*y)+c_rad)>{Rc!r}"
compute nfl all reduce sum v_flc
compute ncy all reduce sum v_cyc
thermo_style custom step atoms ke c_fb c_nca c_nfl c_ncy
thermo_modify norm no lost error
thermo_modify format float %.10g
thermo ${{steps}}
run ${{steps}}
""")

    law_matched = {
        "normal": {"model": "restitution", "restitution": e},
        "tangential": {"model": "linear_spring", "damping_ratio": gamma_t},
        "rolling": {"model": "relative_omega"},
    }
    for name, law in (("matched.yaml", law_matched), ("table1.yaml", scene["contact"])):
        s = {
            "seed": 1,
            "time": {"step": dt, "duration": 0.0},
            "gravity": [float(v) for v in g],
            "particles": {"density": rho, "diameter": d_nominal, "material": scene["particles"]["material"]},
            "walls": {"material": scene["walls"]["material"]},
            "neighbor": {"skin": skin},
            "container": {"floor": True, "side": "cylinder", "diameter": D},
            "contact": law,
        }
        if name == "matched.yaml":  # LIGGGHTS' mu_cdt R* as our length: the same lengths as the run's
            s["particles"]["material"] = dict(s["particles"]["material"], rolling_friction=mu_cdt_pp * 0.5 * R)
            s["walls"]["material"] = dict(s["walls"]["material"], rolling_friction=mu_cdt_pw * R)
        with open(os.path.join(a.outdir, name), "w") as out:
            out.write(f"# written by bench/liggghts/convert.py from {a.run}; particles come from packing.data\n")
            yaml.safe_dump(s, out, sort_keys=False)

    s_list = dict(s, time={"step": dt, "duration": a.duration})
    s_list["contact"] = scene["contact"]
    s_list["particles"] = dict(s["particles"], material=scene["particles"]["material"],
                               list=[{"position": [float(v) for v in x[i]], "radius": float(r[i])} for i in range(n)])
    s_list["walls"] = {"material": scene["walls"]["material"]}
    with open(os.path.join(a.outdir, "table1-list.yaml"), "w") as out:
        out.write(f"# written by bench/liggghts/convert.py from {a.run}: the packing with Table 1's law\n")
        yaml.safe_dump(s_list, out, sort_keys=False, default_flow_style=None)

    with open(os.path.join(a.outdir, "params.txt"), "w") as out:
        out.write(f"particles {n}\nsteps {a.steps}\ndt {dt!r}\nskin {skin!r}\ncylinder_radius {Rc!r}\n")
        out.write(f"restitution {e!r}  # viscoelastic law (A, p of the run) at {v_ref} m/s; at 0.1 m/s: {e_low:.4f}\n")
        out.write(f"beta {beta!r}\ntangential_damping_ratio {gamma_t!r}  # sqrt(5/6) beta, LIGGGHTS' default\n")
        out.write(f"rolling_cdt_pair {mu_cdt_pp!r}  # mu_r / R* with R* = R/2\nrolling_cdt_wall {mu_cdt_pw!r}  # mu_r / R\n")
        out.write(f"weight_N {n * rho * math.pi / 6 * d_nominal ** 3 * gnorm!r}\n")
    print(f"convert: {n} particles, D = {D} m, top {top:.4f} m, e = {e:.4f} (at {v_ref} m/s), "
          f"gamma_t = {gamma_t:.4f}, mu_cdt = {mu_cdt_pp:.4g} (pairs), {mu_cdt_pw:.4g} (walls) -> {a.outdir}")


if __name__ == "__main__":
    main()
