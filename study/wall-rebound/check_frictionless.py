#!/usr/bin/python3
"""A physical law on a fill with a frictionless side wall (walls.material.sliding_friction = 0):

  1. the cylinder's contact normal is horizontal (radial), so without friction the side wall exerts no
     vertical force on the grains: wall_N = 0 at every settling check of bench/wall_trace's trace, falling or
     at rest, and wall_force_z_N = 0 in every row of /batches (exactly: the normal's z component is 0.0 and the
     tangential force is capped at mu_w F_n = 0, so a tolerance of 1e-12 W only admits round-off);
  2. at acceptance the floor then carries the whole weight: |floor/W - 1| <= 0.02. Why 0.02: the settling
     criterion bounds the kinetic energy per particle by e_k = 1e-4 m g d (feeding.settle.kinetic_energy) and
     the floor force's range over the window t_w = 0.02 s by 1e-3 of its mean; a steady imbalance eps W of
     floor and weight would change the centre of mass's velocity by eps g t_w over the window, while the energy
     bound keeps that velocity below v = sqrt(2 e_k g d) = 2.0e-3 m/s at d = 2 mm, so eps <= 2 v / (g t_w)
     = 0.020. The ringing of the packing (docs/physics.md §4) is inside that bound (0.9885 ... 1.0055 seen in
     three seeds of 450 spheres, docs/physics.md §5.8).

    /usr/bin/python3 study/wall-rebound/check_frictionless.py RUN.h5 TRACE.csv
"""
import csv
import sys

import h5py


def main():
    run, trace = sys.argv[1], sys.argv[2]
    failures = []
    with h5py.File(run, "r") as f:
        status = f.attrs["status"]
        status = status.decode() if isinstance(status, bytes) else str(status)
        if status != "finished":
            sys.exit(f"{run}: status {status}, expected finished")
        b = f["batches"]
        g = f["material"].attrs["gravity_m_s2"]
        mu_w = f["material"].attrs["wall_sliding_friction"]
        if mu_w != 0:  # reported, and the law still checked: a run with friction must fail it (the CTest)
            failures.append(f"{run}: wall_sliding_friction {mu_w}, expected 0")
        for k in range(len(b["index"])):
            W = b["mass_kg"][k] * g
            if abs(b["wall_force_z_N"][k]) > 1e-12 * W:
                failures.append(f"batch {k}: wall_force_z_N {b['wall_force_z_N'][k]:.3e} N, expected 0 (W {W:.3e} N)")
            if abs(b["bottom_force_z_N"][k] / W - 1) > 0.02:
                failures.append(f"batch {k}: floor/W {b['bottom_force_z_N'][k] / W:.4f}, expected 1 within 0.02")
    checks = 0
    with open(trace) as f:
        for r in csv.DictReader(f):
            checks += 1
            if abs(float(r["wall_N"])) > 1e-12 * float(r["weight_N"]):
                failures.append(f"batch {r['batch']} at {r['elapsed_s']} s: wall_N {r['wall_N']}, expected 0")
    if checks == 0:
        failures.append(f"{trace}: no settling checks")
    for line in failures[:10]:
        print("FAIL:", line)
    if failures:
        sys.exit(1)
    print(f"ok: every batch and {checks} checks: no vertical wall force, floor = weight within 0.02")


if __name__ == "__main__":
    main()
