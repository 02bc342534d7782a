"""One simulation of the speed-accuracy trade (rule trade_simulate): runs `dem run` like rule simulate does,
measures its CPU time, and writes a status file beside the run file.

A run that blows up (dem exits 2, run file status `failed`, docs/scene.md "Blow-up detection") is a result of
the trade study, not an error of the workflow: the status file says "unstable" with the engine's message and
the job succeeds. Any other exit code (a refused scene, a write error) fails the job as usual.

Status file (JSON): case, seed, exit_code, status (finished | unstable), failure, cpu_s (user + system of the
child, from getrusage), wall_s, steps, dt_s, batches, unsettled_batches (indices whose settling criterion
was not met: they ended at feeding.settle.max_time), run (the run file)."""
import json
import resource
import subprocess
import time

import h5py
import yaml

snakemake = globals()["snakemake"]
out_run, out_status = snakemake.output.run, snakemake.output.status
cmd = [snakemake.input.dem, "run", snakemake.input.scene, "--out", out_run, "--resume",
       "--threads", str(snakemake.threads)]
for kv in snakemake.params.overrides:
    cmd += ["--set", kv]
start = time.monotonic()
with open(snakemake.log[0], "w") as log:
    log.write(" ".join(cmd) + "\n")
    log.flush()
    rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
wall = time.monotonic() - start
usage = resource.getrusage(resource.RUSAGE_CHILDREN)
if rc not in (0, 2):
    raise SystemExit(f"dem run exited {rc} (see {snakemake.log[0]})")


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


with h5py.File(out_run, "r") as f:
    status = text(f.attrs["status"])
    if (rc == 0) != (status == "finished"):
        raise SystemExit(f"{out_run}: exit code {rc} but run file status '{status}'")
    settled = f["batches"]["settled"][()] if "batches" in f and "settled" in f["batches"] else []
    record = dict(
        case=snakemake.wildcards.tcase, seed=int(snakemake.wildcards.seed), exit_code=rc,
        status="finished" if rc == 0 else "unstable",
        failure=text(f.attrs["failure"]) if "failure" in f.attrs else None,
        cpu_s=usage.ru_utime + usage.ru_stime, wall_s=wall, run_wall_time_s=float(f.attrs["wall_time_s"]),
        steps=int(f.attrs.get("steps", 0)),
        dt_s=float(yaml.safe_load(text(f.attrs["scene_yaml"]))["time"]["step"]), batches=len(settled),
        unsettled_batches=[i for i, s in enumerate(settled) if not s], run=out_run)
with open(out_status, "w") as f:
    json.dump(record, f, indent=1)
