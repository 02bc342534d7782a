#!/usr/bin/python3
"""Where a profile run's time went, per case: the table of BENCHMARKS.md "The paper profile, measured".

    /usr/bin/python3 bench/paper_profile_times.py results/paper [--markdown] [--json FILE]

Reads, from a finished (or partly finished) profile run:
  RESULTS/runs/<case>/seed<s>.h5        the study's run files: wall_time_s, steps, /batches (settled, settle_time_s)
  RESULTS/trade/runs/<case>/seed<s>.json the trade's status files (trade_run.py): wall_s, status; a run that
                                        blew up has no run file but its status file has its time
  RESULTS/pipeline-times.tsv            one line per `make paper` invocation (start, end, seconds, cores, rc[, DEM_SIMD])

and prints, per case: runs, spheres, batches, the batches that ran to settle.max_time (the protocol's limit,
not the settling criterion), minutes of wall time per run (min-max), and the case's CPU minutes and share of
all simulation time. Each run is one thread (config threads_per_run), so its wall time is its CPU time.
The trade's slab-height cases (RESULTS/trade/reslab/) are copies of the reference runs, not simulations,
and are not counted. --json FILE also writes the same figures machine-readable (bench/issue19-avx2.sh reads
them): {"cases": [{"part", "case", "runs", "blew_up", "wall_s": [per run], "cpu_s"}], "study_cpu_s",
"trade_cpu_s", "cpu_s", "invocations": [{"start", "end", "seconds", "cores", "rc", "dem_simd"}]} (dem_simd null
for the lines of older Makefiles that had no sixth column).
"""
import argparse
import glob
import json
import os
import re

import h5py


def natural(name):
    """D8 before D12 and mu0.25 before mu0.4: numbers in a name compare as numbers."""
    return [float(t) if i % 2 else t for i, t in enumerate(re.split(r"(\d+(?:\.\d+)?)", name))]


def study_runs(results):
    rows = {}
    for path in sorted(glob.glob(os.path.join(results, "runs", "*", "seed*.h5"))):
        case = os.path.basename(os.path.dirname(path))
        with h5py.File(path, "r") as f:
            status = f.attrs["status"]
            status = status.decode() if isinstance(status, bytes) else str(status)
            if status != "finished":
                continue
            b = f["batches"]
            settled = b["settled"][()]
            rows.setdefault(case, []).append(dict(
                wall_s=float(f.attrs["wall_time_s"]), threads=int(f.attrs["threads"]),
                spheres=int(b["n_particles"][-1]), batches=len(settled),
                at_limit=int((settled == 0).sum()), status="finished"))
    return rows


def trade_runs(results):
    rows = {}
    for path in sorted(glob.glob(os.path.join(results, "trade", "runs", "*", "seed*.json"))):
        case = os.path.basename(os.path.dirname(path))
        with open(path) as f:
            s = json.load(f)
        rows.setdefault(case, []).append(dict(
            wall_s=float(s["wall_s"]), threads=1, spheres=None,
            batches=s.get("batches") if s["status"] == "finished" else None,
            at_limit=len(s.get("unsettled_batches") or []), status=s["status"]))
    return rows


def minutes(values):
    lo, hi = min(values) / 60, max(values) / 60
    return f"{lo:.1f}" if abs(hi - lo) < 0.05 else f"{lo:.1f}-{hi:.1f}"


def summarise(results):
    """[(part, case, runs, cpu_s)] in table order, and the total simulation CPU seconds."""
    study, trade = study_runs(results), trade_runs(results)
    if not study and not trade:
        raise SystemExit(f"paper_profile_times: no run files or trade status files under {results}")
    table = [("study", c, study[c]) for c in sorted(study, key=natural)]
    table += [("trade", c, trade[c]) for c in sorted(trade, key=natural)]
    table = [(part, case, runs, sum(x["wall_s"] * x["threads"] for x in runs)) for part, case, runs in table]
    return table, sum(cpu for *_, cpu in table)


def invocations(results):
    """The `make paper` invocations of RESULTS/pipeline-times.tsv, oldest first ([] if it has none)."""
    times = os.path.join(results, "pipeline-times.tsv")
    rows = []
    if os.path.exists(times):
        with open(times) as f:
            for line in f:
                if line.strip() and not line.startswith("#"):
                    start, end, seconds, cores, rc, *simd = line.rstrip("\n").split("\t")
                    rows.append(dict(start=start, end=end, seconds=int(seconds), cores=int(cores), rc=int(rc),
                                     dem_simd=simd[0] if simd else None))  # the sixth column of newer Makefiles
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", help="a profile's results folder, e.g. results/paper")
    ap.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    ap.add_argument("--json", metavar="FILE", help="also write the figures to FILE as JSON")
    args = ap.parse_args()

    table, total = summarise(args.results)
    sep = " | " if args.markdown else "  "
    head = ["part", "case", "runs", "spheres", "batches", "at max_time", "min per run", "CPU min", "share"]
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "|".join("---" if i < 2 else "---:" for i in range(len(head))) + "|")
    else:
        print(sep.join(f"{h:>11}" for h in head))
    sums = {"study": 0.0, "trade": 0.0}
    for part, case, runs, cpu in table:
        sums[part] += cpu
        spheres = {x["spheres"] for x in runs if x["spheres"] is not None}
        batches = {x["batches"] for x in runs if x["batches"] is not None}
        unstable = sum(x["status"] != "finished" for x in runs)
        limit = "/".join(str(x["at_limit"]) if x["status"] == "finished" else "-" for x in runs)
        cells = [part, case, f"{len(runs)}" + (f" ({unstable} blew up)" if unstable else ""),
                 ",".join(str(s) for s in sorted(spheres)) or "-", ",".join(str(b) for b in sorted(batches)) or "-",
                 limit, minutes([x["wall_s"] for x in runs]), f"{cpu / 60:.1f}", f"{100 * cpu / total:.1f} %"]
        print(("| " + " | ".join(cells) + " |") if args.markdown else sep.join(f"{c:>11}" for c in cells))
    print(f"\nsimulation CPU time: study {sums['study'] / 60:.1f} min, trade {sums['trade'] / 60:.1f} min, "
          f"all {total / 60:.1f} min (one thread a run)")
    calls = invocations(args.results)
    if calls:
        print(f"\n{os.path.join(args.results, 'pipeline-times.tsv')} (start, end, seconds, cores, exit status):")
        for c in calls:
            simd = f", DEM_SIMD {c['dem_simd']}" if c["dem_simd"] is not None else ""
            print(f"  {c['start']} .. {c['end']}: {c['seconds'] / 60:.1f} min on {c['cores']} cores, exit {c['rc']}{simd}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(cases=[dict(part=part, case=case, runs=len(runs),
                                       blew_up=sum(x["status"] != "finished" for x in runs),
                                       wall_s=[x["wall_s"] for x in runs], cpu_s=cpu) for part, case, runs, cpu in table],
                           study_cpu_s=sums["study"], trade_cpu_s=sums["trade"], cpu_s=total, invocations=calls),
                      f, indent=1)


if __name__ == "__main__":
    main()
