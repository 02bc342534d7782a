#!/usr/bin/python3
"""Exports the run files of a profile's results (docs/run-file.md, schema version 1) as two CSV tables:

    /usr/bin/python3 study/scripts/export_runs.py RESULTS_DIR OUT_DIR

  OUT_DIR/runs.csv     one row per run: part (study or trade), case, seed, status, program version, wall time,
                       steps, threads, batches, final particles, final bottom stress, bulk packing fraction
  OUT_DIR/batches.csv  one row per batch of every run: part, case, seed, then every /batches dataset (their
                       names carry their units: fill_height_m, bottom_stress_Pa, ...)

Runs are RESULTS_DIR/runs/<case>/seed<s>.h5 (the study's) and RESULTS_DIR/trade/runs/<case>/seed<s>.h5 (the
speed-accuracy trade's; a trade run that blew up has no run file and no row). Only finished run files exist
under these names (a run in progress is RUN.h5.part), and a file whose status is not `finished` is refused.
Where the pipeline wrote RESULTS_DIR/manifest.json (rule manifest), only the runs it lists are exported.
Numbers are written with repr(), which gives back the same double when read.
"""
import csv
import glob
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_reproduction  # noqa: E402  (the manifest's reader)

# The /batches datasets in the order of docs/run-file.md; any other dataset a newer file holds follows them.
BATCH_COLUMNS = ["index", "time_s", "n_particles", "mass_kg", "fill_height_m", "max_top_m", "bottom_force_z_N",
                 "bottom_stress_Pa", "wall_force_z_N", "wall_force_normal_N", "kinetic_energy_J", "settled",
                 "settle_time_s"]
RUN_COLUMNS = ["part", "case", "seed", "status", "program_version", "wall_time_s", "steps", "threads", "n_batches",
               "n_particles", "final_bottom_stress_Pa", "bulk_packing_fraction"]


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def number(value):
    value = value.item() if hasattr(value, "item") else value
    return repr(value) if isinstance(value, float) else str(value)


def run_files(results):
    """(part, case, path) of every run file: those RESULTS/manifest.json lists where the pipeline wrote one (a run
    left from an earlier configuration in the same directory is not this one's), else every file by pattern."""
    manifest_path = os.path.join(results, "manifest.json")
    try:
        manifest = check_reproduction.read_manifest(results)
    except check_reproduction.BadInput as e:
        raise SystemExit(f"export_runs: {e}")
    if manifest is not None:
        study = [os.path.join(results, p) for p in manifest["runs"]]
        missing = [p for p in study if not os.path.exists(p)]
        if missing:
            raise SystemExit(f"export_runs: {manifest_path} lists {', '.join(missing)}, which does not exist")
        # A trade run that blew up has a status and no run file: listed without extension, exported if present.
        trade = [p for p in (os.path.join(results, stem + ".h5") for stem in manifest["trade_runs"]) if os.path.exists(p)]
        listed = [("study", p) for p in sorted(study)] + [("trade", p) for p in sorted(trade)]
        return [(part, os.path.basename(os.path.dirname(p)), p) for part, p in listed]
    found = []
    for part, pattern in (("study", "runs/*/seed*.h5"), ("trade", "trade/runs/*/seed*.h5")):
        for path in sorted(glob.glob(os.path.join(results, pattern))):
            found.append((part, os.path.basename(os.path.dirname(path)), path))
    return found


def export(results, out_dir):
    runs = run_files(results)
    if not any(part == "study" for part, _, _ in runs):
        raise SystemExit(f"export_runs: no run files in {results}/runs/<case>/seed<s>.h5 (a finished profile run)")
    os.makedirs(out_dir, exist_ok=True)
    run_rows, batch_rows, extra_columns = [], [], []
    for part, case, path in runs:
        with h5py.File(path, "r") as f:
            status = text(f.attrs["status"])
            if status != "finished":
                raise SystemExit(f"export_runs: {path}: status is '{status}', expected 'finished'")
            b = f["batches"]
            for name in b:
                if name not in BATCH_COLUMNS and name not in extra_columns:
                    extra_columns.append(name)
            columns = {name: b[name][()] for name in b}
            n = len(columns["index"])
            for i in range(n):
                batch_rows.append(dict(part=part, case=case, seed=int(f.attrs["seed"]),
                                       **{name: number(values[i]) for name, values in columns.items()}))
            profile = f["profile/branch"].attrs if "profile/branch" in f else {}
            run_rows.append(dict(part=part, case=case, seed=int(f.attrs["seed"]), status=status,
                                 program_version=text(f.attrs["program_version"]),
                                 wall_time_s=number(f.attrs["wall_time_s"]), steps=number(f.attrs["steps"]),
                                 threads=number(f.attrs["threads"]), n_batches=n,
                                 n_particles=number(columns["n_particles"][-1]) if n else "",
                                 final_bottom_stress_Pa=number(columns["bottom_stress_Pa"][-1]) if n else "",
                                 bulk_packing_fraction=number(profile.get("bulk_packing_fraction", float("nan")))))
    with open(os.path.join(out_dir, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=RUN_COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(run_rows)
    with open(os.path.join(out_dir, "batches.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["part", "case", "seed"] + BATCH_COLUMNS + extra_columns,
                           lineterminator="\n", restval="")
        w.writeheader()
        w.writerows(batch_rows)
    return run_rows, batch_rows


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    runs, batches = export(sys.argv[1], sys.argv[2])
    print(f"export_runs: {len(runs)} runs, {len(batches)} batches -> {sys.argv[2]}/runs.csv, batches.csv")
