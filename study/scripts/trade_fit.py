"""Fits one case of the speed-accuracy trade (rule trade_fit) and writes its summary JSON.

Inputs: the status files of the simulations the case carries (trade_run.py); params.runs: the run files to
fit (the case's own, copies of the reference runs re-profiled at another slab height, or the reference runs).
If every run finished, `janssen-fit case` fits them (exit 3, a fit that did not converge, still gives the
case JSON, whose `converged` flag is kept); if any run blew up, nothing is fitted and the case is
"unstable". Summary: {case, status (ok | unstable), runs: [status records], fit: janssen-fit case JSON or null}."""
import json
import os
import subprocess
import tempfile

snakemake = globals()["snakemake"]
name = snakemake.wildcards.tcase
runs = [json.load(open(p)) for p in snakemake.input.statuses]
summary = dict(case=name, status="ok", runs=runs, fit=None)
with open(snakemake.log[0], "w") as log:
    if any(r["status"] != "finished" for r in runs):
        summary["status"] = "unstable"
        log.write("not fitted: " + "; ".join(f"seed {r['seed']}: {r['failure']}" for r in runs
                                             if r["status"] != "finished") + "\n")
    else:
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [snakemake.input.fit, "case", "--name", name, "--out", tmp, *snakemake.params.options,
                   *snakemake.params.runs]
            log.write(" ".join(cmd) + "\n")
            log.flush()
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
            if rc not in (0, 3):
                raise SystemExit(f"janssen-fit exited {rc} (see {snakemake.log[0]})")
            with open(os.path.join(tmp, f"{name}.json")) as f:
                summary["fit"] = json.load(f)
with open(snakemake.output[0], "w") as f:
    json.dump(summary, f, indent=1)
