#!/usr/bin/python3
"""Stand-in for a paper profile's results, for tests/bench/issue19.sh: writes under RESULTS the files that
bench/against_record.py and bench/paper_profile_times.py read (two finished study runs of case D8, one trade
status file), a pipeline-times.tsv line as the Makefile writes it, and, with --finished, the paper's PDF; and
RECORD, a runs.csv with the record's rows for those runs.

    issue19_fake_results.py RESULTS RECORD [--finished] [--snakemake-s S]
"""
import argparse
import datetime
import json
import os

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("results")
ap.add_argument("record")
ap.add_argument("--finished", action="store_true")
ap.add_argument("--snakemake-s", type=int, default=1)
args = ap.parse_args()

rows = ["part,case,seed,status,program_version,wall_time_s,steps,threads,n_batches,n_particles,"
        "final_bottom_stress_Pa,bulk_packing_fraction"]
for seed, wall in ((11, 60.0), (12, 90.0)):
    path = os.path.join(args.results, "runs", "D8", f"seed{seed}.h5")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, "w") as f:
        f.attrs["status"] = "finished"
        f.attrs["wall_time_s"] = wall
        f.attrs["threads"] = 1
        f.attrs["steps"] = 1000 + seed
        f.create_dataset("batches/settled", data=np.array([1, 1, 0], dtype=np.int8))
        f.create_dataset("batches/n_particles", data=np.array([2400.0, 4800.0, 7200.0]))
        f.create_dataset("batches/bottom_stress_Pa", data=np.array([100.0, 200.0, 300.0 + seed]))
    rows.append(f"study,D8,{seed},finished,v,{2 * wall},{1000 + seed},1,3,7200,{300.0 + seed},0.58")
trade = os.path.join(args.results, "trade", "runs", "dt0.8", "seed11.json")
os.makedirs(os.path.dirname(trade), exist_ok=True)
with open(trade, "w") as f:
    json.dump(dict(case="dt0.8", seed=11, status="finished", wall_s=30.0, steps=500, batches=9,
                   unsettled_batches=[]), f)
rows.append("trade,dt0.8,11,finished,v,60.0,500,1,9,5000,1.0,0.58")
with open(args.record, "w") as f:
    f.write("\n".join(rows) + "\n")
start = datetime.datetime.now(datetime.timezone.utc)  # not before the step's start: the draft counts it
now = start + datetime.timedelta(seconds=args.snakemake_s)
with open(os.path.join(args.results, "pipeline-times.tsv"), "a") as f:
    f.write(f"{start:%Y-%m-%d %H:%M:%S} UTC\t{now:%Y-%m-%d %H:%M:%S} UTC\t{args.snakemake_s}\t2\t"
            f"{0 if args.finished else 1}\tbest\n")
if args.finished:
    os.makedirs(os.path.join(args.results, "paper"), exist_ok=True)
    with open(os.path.join(args.results, "paper", "paper.pdf"), "w") as f:
        f.write("%PDF-1.5 stand-in\n")
