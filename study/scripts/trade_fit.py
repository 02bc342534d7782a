"""Fits one case of the speed-accuracy trade (rule trade_fit) and writes its summary JSON.

Inputs: the status files of the simulations the case carries (trade_run.py); params.runs: the run files to
fit (the case's own, copies of the reference runs re-profiled at another slab height, or the reference runs);
params.reprofile_slab_height_m, given only where the study's slab_height_d is not the scene's own slab height
(study/rules/common.smk, RESLAB): the runs measured their final profile at the scene's height, so each is copied
into the job's temporary directory and re-profiled there at this height (`dem profile COPY --slab-height H`,
input.dem) before it is fitted, as rule reslab does for the study's runs. If every run finished, `janssen-fit case` fits them (exit 3, a fit that did not converge, still gives the
case JSON, whose `converged` flag is kept); if any run blew up, nothing is fitted and the case is
"unstable". Summary: {case, status (ok | unstable), runs: [status records], fit: janssen-fit case JSON or null}."""
import json
import os
import shutil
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
            fitted = list(snakemake.params.runs)
            height = getattr(snakemake.params, "reprofile_slab_height_m", None)
            if height is not None:
                os.mkdir(os.path.join(tmp, "reprofiled"))
                # (one case's runs are seed<N>.h5 of one folder: their names do not collide)
                copies = [os.path.join(tmp, "reprofiled", os.path.basename(p)) for p in fitted]
                for run, copy in zip(fitted, copies):
                    shutil.copyfile(run, copy)
                    cmd = [snakemake.input.dem, "profile", copy, "--slab-height", f"{height:.12g}"]
                    log.write(" ".join(cmd) + "\n")
                    log.flush()
                    if subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode != 0:
                        raise SystemExit(f"dem profile failed on a copy of {run} (see {snakemake.log[0]})")
                fitted = copies
            cmd = [snakemake.input.fit, "case", "--name", name, "--out", tmp, *snakemake.params.options, *fitted]
            log.write(" ".join(cmd) + "\n")
            log.flush()
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
            if rc not in (0, 3):
                raise SystemExit(f"janssen-fit exited {rc} (see {snakemake.log[0]})")
            with open(os.path.join(tmp, f"{name}.json")) as f:
                summary["fit"] = json.load(f)
            if height is not None:
                # The copies are gone with the job: each repeat names the run it was copied from, and the height.
                for rep, run in zip(summary["fit"]["repeats"], snakemake.params.runs):
                    rep.update(file=run, reprofiled_slab_height_m=height)
with open(snakemake.output[0], "w") as f:
    json.dump(summary, f, indent=1)
