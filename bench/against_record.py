#!/usr/bin/python3
"""A partly run profile against the record's times, run by run (bench/BENCHMARKS.md, seventh session).

    /usr/bin/python3 bench/against_record.py RESULTS/paper reproduction/paper/runs.csv

For every finished study run (RESULTS/runs/<case>/seed<s>.h5) and trade status file
(RESULTS/trade/runs/<case>/seed<s>.json) that the record also has: whether it ends as the record's (study:
steps and final bottom stress, exactly; trade: steps and status), and the sum of its wall times against the
record's, per part. Then the whole part's CPU-minutes in the record scaled by that ratio: the estimate of the
part on this machine. Exits 1 if a run differs from the record.
"""
import csv
import glob
import json
import os
import sys

import h5py


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(sys.argv) != 3 or sys.argv[1].startswith("-"):
        sys.exit("usage: against_record.py RESULTS/PROFILE RUNS.csv (see --help)")
    results, runs_csv = sys.argv[1:]
    for path, what in ((results, "a profile's results folder"), (runs_csv, "a record's runs.csv")):
        if not os.path.exists(path):
            sys.exit(f"against_record: {path} not found (expected {what})")
    record = {(r["part"], r["case"], r["seed"]): r for r in csv.DictReader(open(runs_csv))}
    sums = {"study": [0.0, 0.0, 0, 0], "trade": [0.0, 0.0, 0, 0]}  # here s, record s, runs, matching
    for path in sorted(glob.glob(os.path.join(results, "runs", "*", "seed*.h5"))):
        case, seed = os.path.basename(os.path.dirname(path)), os.path.basename(path)[4:-3]
        r = record.get(("study", case, seed))
        with h5py.File(path, "r") as f:
            if r is None or f.attrs["status"] not in (b"finished", "finished"):
                continue
            same = int(r["steps"]) == int(f.attrs["steps"]) and \
                float(r["final_bottom_stress_Pa"]) == float(f["batches/bottom_stress_Pa"][-1])
            s = sums["study"]
            s[0] += float(f.attrs["wall_time_s"]); s[1] += float(r["wall_time_s"]); s[2] += 1; s[3] += same
    for path in sorted(glob.glob(os.path.join(results, "trade", "runs", "*", "seed*.json"))):
        case, seed = os.path.basename(os.path.dirname(path)), os.path.basename(path)[4:-5]
        r = record.get(("trade", case, seed))
        if r is None:
            continue  # a run that blew up at once has no row in the record
        j = json.load(open(path))
        same = str(j.get("steps")) == r["steps"] and j.get("status") == r["status"]
        s = sums["trade"]
        s[0] += float(j["wall_s"]); s[1] += float(r["wall_time_s"] or 0); s[2] += 1; s[3] += same
    bad = False
    for part, (here, there, n, same) in sums.items():
        whole = sum(float(r["wall_time_s"] or 0) for (p, _, _), r in record.items() if p == part) / 60
        if n == 0:
            print(f"{part}: no runs")
            continue
        ratio = here / there
        print(f"{part}: {n} runs ({same} as the record's), {here / 60:.1f} against {there / 60:.1f} CPU-minutes, "
              f"ratio {ratio:.3f}; the whole part, {whole:.1f} in the record, here about {whole * ratio:.0f}")
        bad |= same != n
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
