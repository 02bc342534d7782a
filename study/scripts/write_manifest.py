#!/usr/bin/python3
"""Writes RESULTS/manifest.json (rule manifest, study/rules/reproduction.smk): the case fits, the study's run files
and the trade's run statuses that the current configuration declares, as paths relative to the results directory.

    {"schema": "janssen-study/manifest/1", "fits": ["fits/D8.json", ...], "runs": ["runs/D8/seed11.h5", ...],
     "trade_runs": ["trade/runs/ref/seed11", ...]}

A trade run is named without its extension: its status file (.json) always exists, its run file (.h5) only if it
did not blow up. record_reproduction.py, export_runs.py and check_reproduction.py read only what is listed.
"""
import json
import os
import sys


def relative(paths, out):
    rel = []
    for p in paths:
        r = os.path.relpath(p, out)
        if r.startswith(".."):
            raise SystemExit(f"write_manifest: {p} is not under the results directory {out}")
        rel.append(r.replace(os.sep, "/"))
    return rel


def manifest(fits, runs, trade_statuses, out):
    return {"schema": "janssen-study/manifest/1", "fits": relative(fits, out), "runs": relative(runs, out),
            "trade_runs": [os.path.splitext(p)[0] for p in relative(trade_statuses, out)]}


if __name__ == "__main__":
    smk = globals().get("snakemake")
    if smk is None:
        sys.exit("write_manifest.py is run by Snakemake (rule manifest)")
    doc = manifest(list(smk.input.fits), list(smk.input.runs), list(smk.input.trade), smk.params.out)
    part = smk.output[0] + ".part"
    with open(part, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(part, smk.output[0])
    with open(smk.log[0], "w") as log:
        log.write(f"{len(doc['fits'])} fits, {len(doc['runs'])} runs, {len(doc['trade_runs'])} trade runs\n")
