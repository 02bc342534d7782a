"""One simulation of the speed-accuracy trade (rule trade_simulate): runs `dem run` like rule simulate does,
measures its CPU time, and writes a status file beside the run file.

A run that blows up (dem exits 2, docs/scene.md "Blow-up detection") is a result of the trade study, not an
error of the workflow: the status file says "unstable" with the engine's message and the job succeeds. Any
other exit code (a refused scene, a write error) fails the job as usual. The status file is the rule's
output; the run file, which exists only for a finished run, is named in it (`run`) and read from there.

Status file (JSON): case, seed, exit_code, status (finished | unstable), failure (dem's message), cpu_s
(user + system of the child, from getrusage), wall_s, steps, dt_s, batches, unsettled_batches (indices of
the batches whose settling criterion was not met: they ended at feeding.settle.max_time), run,
run_wall_time_s (the run file's wall_time_s), resumed.

cpu_s and wall_s time this job's `dem run` only. A job that resumes an interrupted run (--resume, from the
checkpoint an earlier job left) measures only the last segment, while the run file's wall_time_s counts every
segment (docs/run-file.md): such a run is flagged `resumed` (a checkpoint was there when the job started, and
dem's log says it resumed from it, or the run blew up), and study/scripts/trade_table.py gives its case
no CPU saving. The getrusage counters of earlier jobs are gone with them, so the CPU time cannot be summed.

Outside Snakemake (tests/pipeline/trade_scripts.sh) the script runs under runpy with a stand-in `snakemake`
object carrying the same input, output, params, log, threads and wildcards."""
import json
import os
import resource
import subprocess
import time

import h5py
import yaml

snakemake = globals()["snakemake"]
out_run, out_status = snakemake.params.run, snakemake.output.status


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


# The job runs because its status is missing or out of date: a run file that ended (finished or failed)
# belongs to an earlier version of the case and is not resumed; one that was interrupted is (--resume), unless
# its checkpoint was made with another scene (an edited case): --restart-if-changed then starts it afresh.
if os.path.exists(out_run):
    with h5py.File(out_run, "r") as f:
        ended = text(f.attrs.get("status", "")) in ("finished", "failed")
    if ended:
        os.remove(out_run)
checkpoint_at_start = os.path.exists(out_run + ".ckpt")  # the run file's checkpoint (docs/run-file.md)


def engine_scales(overrides):
    """`dem check --json` of the scene with these overrides: the engine's derived scales (the Rayleigh time is
    computed only there, docs/physics.md §3). allow_unstable: the scales are wanted even for a refused step."""
    check = [snakemake.input.dem, "check", "--json", snakemake.input.scene, "--set", "time.allow_unstable=true"]
    for kv in overrides:
        check += ["--set", kv]
    return json.loads(subprocess.run(check, capture_output=True, text=True, check=True).stdout)


def resolved(overrides):
    """Overrides with a time step in Rayleigh times ("X*rayleigh", or "reference*rayleigh" for the base
    scene's dt/T_R; study/rules/common.smk) turned into seconds with the engine's T_R for this case."""
    plain = [kv for kv in overrides if not kv.endswith("*rayleigh")]
    out = list(plain)
    for kv in overrides:
        if kv.endswith("*rayleigh"):
            key, value = kv.split("=", 1)
            factor = value[: -len("*rayleigh")]
            ratio = engine_scales([])["dt_over_rayleigh"] if factor == "reference" else float(factor)
            out.append(f"{key}={ratio * engine_scales(plain)['rayleigh_time_s']:.6g}")
    return out


overrides = resolved(list(snakemake.params.overrides))
# --no-xdmf as rule simulate: no ParaView description beside the run, a file no rule would know.
cmd = [snakemake.input.dem, "run", snakemake.input.scene, "--out", out_run, "--resume",
       "--restart-if-changed", "--no-xdmf", "--threads", str(snakemake.threads)]
for kv in overrides:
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
record = dict(case=snakemake.wildcards.tcase, seed=int(snakemake.wildcards.seed), exit_code=rc,
              status="finished" if rc == 0 else "unstable", failure=None,
              cpu_s=usage.ru_utime + usage.ru_stime, wall_s=wall, steps=None, dt_s=None, batches=0,
              unsettled_batches=[], run=out_run, resumed=checkpoint_at_start)
if rc == 0:
    with h5py.File(out_run, "r") as f:
        if text(f.attrs["status"]) != "finished":
            raise SystemExit(f"{out_run}: dem exited 0 but the run file's status is '{text(f.attrs['status'])}'")
        settled = f["batches"]["settled"][()]
        record.update(steps=int(f.attrs["steps"]), run_wall_time_s=float(f.attrs["wall_time_s"]),
                      dt_s=float(yaml.safe_load(text(f.attrs["scene_yaml"]))["time"]["step"]),
                      batches=len(settled), unsettled_batches=[i for i, s in enumerate(settled) if not s])
        # --restart-if-changed may have discarded the checkpoint and run afresh: then the job timed it all. Whether
        # it resumed is dem's word in the log ("dem: resuming RUN after batch k of n", src/dem/protocol/feeding.cpp),
        # not a comparison of wall times: the engine's exceeding the job's by half a second missed every resume
        # whose earlier segment was shorter than that (the ci profile's runs take about a second).
        with open(snakemake.log[0]) as log:
            said_resuming = any(line.startswith(f"dem: resuming {out_run} ") for line in log)
        record["resumed"] = checkpoint_at_start and said_resuming
else:
    with open(snakemake.log[0]) as log:
        messages = [line.strip() for line in log if line.startswith("dem: simulation failed")]
    record["failure"] = messages[-1].removeprefix("dem: simulation failed: ") if messages else "exit code 2"
with open(out_status, "w") as f:
    json.dump(record, f, indent=1)
