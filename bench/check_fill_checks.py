#!/usr/bin/python3
"""Checks the settling checks that `fill_profile --checks` wrote against the run file of the same fill.

    check_fill_checks.py CHECKS.csv RUN.h5 KINETIC_ENERGY FORCE_TOLERANCE WINDOW_S MIN_TIME_S

The CSV is what BENCHMARKS.md reads the periodic box's floor force from, so it must carry the values that
the criterion saw. Asserted, each from something the CSV does not copy:
  * the last check of every batch has the floor force that the run file records for that batch
    (/batches/bottom_force_z_N, measured on the same state after settling), to 1e-12 relatively;
  * the weight column is the run file's /batches/mass_kg times its g (/material gravity_m_s2);
  * a batch is flagged accepted at its last check only, and exactly when the run file says it settled;
  * a batch ends at the first check at which the criterion of docs/scene.md holds on the CSV's own
    columns, and a batch that did not settle at none: energy below the threshold, at least min_time
    elapsed, and the floor force's range over the last window (the samples inside it plus the newest one
    at or before its start) within the tolerance of their mean.
Exits 1 with the first violation; prints what it checked.
"""
import csv
import sys

import h5py


def fail(why):
    print(f"check_fill_checks: {why}", file=sys.stderr)
    sys.exit(1)


# slack: the engine opens the window half a time step early (src/dem/protocol/settling.cpp) so that a check
# that lands on its start but for rounding counts. Any slack between the rounding of the times (1e-16 s) and
# half a step (8e-6 s in the study's scenes) picks the same first sample unless a check lies within half a
# step of the window's start; 1e-9 s is in that range.
WINDOW_SLACK_S = 1e-9


def window_holds(times, forces, k, window_s, tolerance):
    """The floor-force steadiness test at check k of a batch (its checks' times and floor forces), re-derived
    from its definition (docs/scene.md): the range of the samples inside the window plus the newest one at or
    before its start, within the tolerance of their mean. Also used by floor_ringing.py."""
    start = times[k] - window_s + WINDOW_SLACK_S
    first = next((j for j in range(k, -1, -1) if times[j] <= start), None)
    if first is None:
        return False  # the batch has not yet lasted a window
    window = list(forces[first:k + 1])
    mean = sum(window) / len(window)
    return max(window) - min(window) <= tolerance * abs(mean)


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return
    if len(sys.argv) != 7:
        fail("usage: check_fill_checks.py CHECKS.csv RUN.h5 KINETIC_ENERGY FORCE_TOLERANCE WINDOW_S MIN_TIME_S")
    checks_path, run_path = sys.argv[1], sys.argv[2]
    energy_max, tolerance, window_s, min_time_s = (float(v) for v in sys.argv[3:7])
    batches = {}
    with open(checks_path) as f:
        for r in csv.DictReader(f):
            row = {k: float(v) for k, v in r.items()}
            batches.setdefault(int(row["batch"]), []).append(row)
    with h5py.File(run_path, "r") as h5:
        bottom = h5["batches/bottom_force_z_N"][:]
        mass = h5["batches/mass_kg"][:]
        settled = h5["batches/settled"][:]
        g = float(h5["material"].attrs["gravity_m_s2"])
    if sorted(batches) != list(range(1, len(bottom) + 1)):
        fail(f"the CSV has batches {sorted(batches)}, the run file {len(bottom)}")
    for b, rows in sorted(batches.items()):
        i = b - 1
        last = rows[-1]
        if abs(last["floor_force_N"] - bottom[i]) > 1e-12 * abs(bottom[i]):
            fail(f"batch {b}: last check's floor force {last['floor_force_N']!r} N, run file {bottom[i]!r} N")
        weight = mass[i] * g
        if abs(last["weight_N"] - weight) > 1e-12 * weight:
            fail(f"batch {b}: weight {last['weight_N']!r} N, run file's mass x g {weight!r} N")
        flags = [int(r["accepted"]) for r in rows]
        if any(flags[:-1]):
            fail(f"batch {b}: a check before the last is flagged accepted")
        if flags[-1] != int(settled[i]):
            fail(f"batch {b}: last check accepted={flags[-1]}, run file settled={int(settled[i])}")
        times = [r["elapsed_s"] for r in rows]
        forces = [r["floor_force_N"] for r in rows]

        def holds(k):
            r = rows[k]
            return (r["energy_per_mgd"] < energy_max and r["elapsed_s"] >= min_time_s and
                    window_holds(times, forces, k, window_s, tolerance))

        early = next((k for k in range(len(rows) - 1) if holds(k)), None)
        if early is not None:
            fail(f"batch {b}: the criterion holds at {rows[early]['elapsed_s']} s, but the batch went on")
        if flags[-1] and not holds(len(rows) - 1):
            fail(f"batch {b}: accepted at {last['elapsed_s']} s, but the criterion does not hold on the CSV")
        if not flags[-1] and holds(len(rows) - 1):
            fail(f"batch {b}: not accepted, but the criterion holds at its last check")
    print(f"check_fill_checks: {len(batches)} batches, {sum(map(len, batches.values()))} checks agree with {run_path}")


if __name__ == "__main__":
    main()
