#!/usr/bin/env bash
# The trade's job scripts on their own, with stand-ins for the programs they call:
# * study/scripts/trade_run.py with a stub `dem`: exit 0 and a finished run file -> status "finished" (steps,
#   unsettled batches, and `resumed` only where a checkpoint was there and dem says it resumed from it); exit 2 -> status "unstable" with dem's message, and the job succeeds; exit 0 with a run file that did
#   not finish -> the job fails, no status; any other exit -> the job fails, no status; a time step in Rayleigh
#   times is resolved with the engine's T_R (`dem check --json`).
# * study/scripts/trade_fit.py with a stub `janssen-fit`: a case one of whose runs blew up is not fitted (the
#   fitter is never called) and is "unstable"; a case whose runs all finished is fitted, a fit that did not
#   converge (exit 3) kept; any other exit of the fitter fails the job; at a study slab height other than the
#   scene's own (params.reprofile_slab_height_m) it fits copies re-profiled by a stub `dem profile`, not the runs.
set -euo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/trade-scripts"
rm -rf "$work" && mkdir -p "$work"
py=/usr/bin/python3

# The stand-in `snakemake` object: the rule's input, output, params, log, threads and wildcards from a JSON
# file; input and output are lists whose entries are also attributes (output.status, output[0]).
cat > "$work/run_script.py" <<'PY'
import json, runpy, sys, types


class Named(list):
    def __init__(self, d):
        super().__init__(d.values())
        self.__dict__.update(d)


spec = json.load(open(sys.argv[2]))
sm = types.SimpleNamespace(input=Named(spec["input"]), output=Named(spec["output"]), params=Named(spec["params"]),
                           log=[spec["log"]], threads=1, wildcards=types.SimpleNamespace(**spec["wildcards"]))
runpy.run_path(sys.argv[1], init_globals={"snakemake": sm}, run_name="__snakemake__")
PY

# The stub engine: `check --json` prints fixed scales; `run` does what STUB_DEM says and logs its arguments.
cat > "$work/dem" <<'PY'
#!/usr/bin/python3
import json, os, sys
import h5py
args = sys.argv[1:]
if args[0] == "check":
    print(json.dumps({"dt_over_rayleigh": 0.2, "rayleigh_time_s": 1e-4}))
    sys.exit(0)
with open(os.environ["STUB_ARGS"], "w") as f:
    json.dump(args, f)
out = args[args.index("--out") + 1]
mode = os.environ["STUB_DEM"]
if mode == "refused":
    print("dem: scene: time.step: must be positive", file=sys.stderr)
    sys.exit(1)
if mode == "unstable":
    print("dem: simulation failed: blow-up at step 1234 (particle 7 left the container)", file=sys.stderr)
    sys.exit(2)
if mode.startswith("resumed"):
    print(f"dem: resuming {out} after batch 1 of 3", file=sys.stderr)  # the engine's words (src/dem/protocol/feeding.cpp)
with h5py.File(out, "w") as f:
    f.attrs["status"] = "finished" if mode in ("finished", "resumed", "resumed-short") else "interrupted"
    f.attrs["steps"] = 5000
    f.attrs["wall_time_s"] = 100.0 if mode == "resumed" else 0.01  # the engine's: every segment of the run
    f.attrs["scene_yaml"] = "time:\n  step: 4.0e-05\n"
    f.create_group("batches").create_dataset("settled", data=[1, 0, 1])
sys.exit(0)
PY
chmod +x "$work/dem"

cat > "$work/janssen-fit" <<'PY'
#!/usr/bin/python3
import json, os, sys
args = sys.argv[1:]
open(os.environ["STUB_FIT_CALLED"], "w").write(" ".join(args))
mode = os.environ["STUB_FIT"]
name, out = args[args.index("--name") + 1], args[args.index("--out") + 1]
# "broken" writes a case file too before its exit 1: the job must fail on the exit code, not only for want of
# the file (trade_fit.py accepting exit 1 passed while the stub wrote nothing).
json.dump({"case": name, "converged": mode == "ok", "repeats": []}, open(os.path.join(out, name + ".json"), "w"))
sys.exit({"ok": 0, "broken": 1}.get(mode, 3))
PY
chmod +x "$work/janssen-fit"

$py - "$work" <<'PY'
import json, os, subprocess, sys
work = sys.argv[1]
fail = []


def check(what, got, want):
    if got != want:
        fail.append(f"{what}: got {got!r}, expected {want!r}")


def trade_run(name, mode, checkpoint=False, overrides=("feeding.particles=100",)):
    d = os.path.join(work, name)
    os.makedirs(d)
    run = os.path.join(d, "seed11.h5")
    if checkpoint:
        open(run + ".ckpt", "w").close()
    spec = {"input": {"dem": os.path.join(work, "dem"), "scene": "study/scenes/cylinder.yaml"},
            "output": {"status": os.path.join(d, "seed11.json")},
            "params": {"overrides": list(overrides), "run": run}, "log": os.path.join(d, "seed11.log"),
            "wildcards": {"tcase": name, "seed": "11"}}
    json.dump(spec, open(os.path.join(d, "spec.json"), "w"))
    env = dict(os.environ, STUB_DEM=mode, STUB_ARGS=os.path.join(d, "args.json"))
    p = subprocess.run(["/usr/bin/python3", os.path.join(work, "run_script.py"), "study/scripts/trade_run.py",
                        os.path.join(d, "spec.json")], env=env, capture_output=True, text=True)
    status = json.load(open(spec["output"]["status"])) if os.path.exists(spec["output"]["status"]) else None
    args = json.load(open(env["STUB_ARGS"])) if os.path.exists(env["STUB_ARGS"]) else None
    return p, status, args


p, s, args = trade_run("finished", "finished", overrides=("feeding.particles=100", "time.step=0.4*rayleigh"))
check("finished: exit", p.returncode, 0)
if s:
    check("finished: status", s["status"], "finished")
    check("finished: steps", s["steps"], 5000)
    check("finished: unsettled batches", s["unsettled_batches"], [1])
    check("finished: resumed", s["resumed"], False)
check("finished: dt/T_R 0.4 resolved with the engine's T_R", "time.step=4e-05" in (args or []), True)
# As rule simulate's: no ParaView description beside the run, a file that no rule declares.
check("finished: dem run --no-xdmf", "--no-xdmf" in (args or []), True)
p, s, _ = trade_run("resumed", "resumed", checkpoint=True)
check("resumed: exit", p.returncode, 0)
check("resumed: flagged", s and s["resumed"], True)
# A resume whose earlier segment was short (the ci profile's trade runs take about a second): the engine's wall time
# then exceeds the job's by less than the half second the flag once required, and a run resumed after 2 of 5
# batches was recorded "resumed": false, its CPU time that of its last 3 batches only (seen in a killed ci run).
p, s, _ = trade_run("resumed-short", "resumed-short", checkpoint=True)
check("resumed after a short segment: flagged", s and s["resumed"], True)
# A checkpoint that --restart-if-changed threw away: the engine's wall time is the job's, not resumed.
p, s, _ = trade_run("restarted", "finished", checkpoint=True)
check("restarted afresh: not flagged", s and s["resumed"], False)
p, s, _ = trade_run("unstable", "unstable")
check("unstable: exit (the job succeeds)", p.returncode, 0)
if s:
    check("unstable: status", s["status"], "unstable")
    check("unstable: exit code kept", s["exit_code"], 2)
    check("unstable: dem's message", s["failure"], "blow-up at step 1234 (particle 7 left the container)")
    check("unstable: no steps", s["steps"], None)
p, s, _ = trade_run("unfinished", "unfinished")
check("exit 0, unfinished run file: the job fails", p.returncode != 0, True)
check("exit 0, unfinished run file: no status", s, None)
check("exit 0, unfinished run file: says why", "status is 'interrupted'" in p.stderr, True)
p, s, _ = trade_run("refused", "refused")
check("exit 1: the job fails", p.returncode != 0, True)
check("exit 1: no status", s, None)
check("exit 1: says so", "dem run exited 1" in p.stderr, True)


def trade_fit(name, statuses, mode):
    d = os.path.join(work, "fit-" + name)
    os.makedirs(d)
    paths = []
    for i, st in enumerate(statuses):
        paths.append(os.path.join(d, f"seed{11 + i}.json"))
        json.dump({"seed": 11 + i, "status": st, "failure": None if st == "finished" else "blow-up",
                   "cpu_s": 1.0, "steps": 10 if st == "finished" else None}, open(paths[-1], "w"))
    called = os.path.join(d, "called")
    spec = {"input": {"fit": os.path.join(work, "janssen-fit"), "statuses": paths},
            "output": {"summary": os.path.join(d, "summary.json")},
            "params": {"runs": [p.replace(".json", ".h5") for p in paths], "options": []},
            "log": os.path.join(d, "fit.log"), "wildcards": {"tcase": name}}
    json.dump(spec, open(os.path.join(d, "spec.json"), "w"))
    env = dict(os.environ, STUB_FIT=mode, STUB_FIT_CALLED=called)
    p = subprocess.run(["/usr/bin/python3", os.path.join(work, "run_script.py"), "study/scripts/trade_fit.py",
                        os.path.join(d, "spec.json")], env=env, capture_output=True, text=True)
    summary = json.load(open(spec["output"]["summary"])) if os.path.exists(spec["output"]["summary"]) else None
    return p, summary, os.path.exists(called)


p, s, called = trade_fit("partly", ["finished", "unstable", "finished"], "ok")
check("partly unstable: exit", p.returncode, 0)
check("partly unstable: the fitter is not called", called, False)
check("partly unstable: status", s and s["status"], "unstable")
check("partly unstable: no fit", s and s["fit"], None)
p, s, called = trade_fit("finished", ["finished", "finished"], "ok")
check("all finished: fitted", called and s and s["status"] == "ok" and s["fit"]["converged"], True)
p, s, called = trade_fit("unconverged", ["finished", "finished"], "unconverged")
check("exit 3: the fit is kept, not converged", (p.returncode, s and s["fit"]["converged"]), (0, False))
p, s, called = trade_fit("broken", ["finished", "finished"], "broken")
check("fitter exit 1: the job fails", p.returncode != 0 and s is None, True)

# At a study slab height other than the scene's own (params.reprofile_slab_height_m, common.smk's RESLAB), each run
# is copied and the copy re-profiled by `dem profile COPY --slab-height H` before the fit, which reads the copies;
# the run files themselves are left as they were, and the summary's repeats name the runs, not the gone copies.
d = os.path.join(work, "fit-reprofiled")
os.makedirs(d)
runs = [os.path.join(d, f"seed{s}.h5") for s in (11, 12)]
for r in runs:
    open(r, "w").write("run\n")
json.dump([], open(os.path.join(d, "profiled.json"), "w"))
with open(os.path.join(d, "dem"), "w") as f:
    f.write("#!/usr/bin/python3\nimport json, sys\nlog = sys.argv[0] + '.calls'\ntry:\n    calls = json.load(open(log))\n"
            "except OSError:\n    calls = []\ncalls.append(sys.argv[1:])\njson.dump(calls, open(log, 'w'))\n"
            "open(sys.argv[2], 'a').write('reprofiled\\n')\n")
os.chmod(os.path.join(d, "dem"), 0o755)
with open(os.path.join(d, "janssen-fit"), "w") as f:
    f.write("#!/usr/bin/python3\nimport json, os, sys\na = sys.argv[1:]\nname, out = a[a.index('--name') + 1], a[a.index('--out') + 1]\n"
            "runs = a[a.index('--out') + 2:]\njson.dump({'case': name, 'converged': True, 'repeats': [{'file': r, "
            "'content': open(r).read()} for r in runs]}, open(os.path.join(out, name + '.json'), 'w'))\n")
os.chmod(os.path.join(d, "janssen-fit"), 0o755)
statuses = []
for s_ in (11, 12):
    statuses.append(os.path.join(d, f"seed{s_}.json"))
    json.dump({"seed": s_, "status": "finished", "failure": None, "cpu_s": 1.0, "steps": 10}, open(statuses[-1], "w"))
spec = {"input": {"fit": os.path.join(d, "janssen-fit"), "statuses": statuses, "dem": os.path.join(d, "dem")},
        "output": {"summary": os.path.join(d, "summary.json")},
        "params": {"runs": runs, "options": [], "reprofile_slab_height_m": 0.004},
        "log": os.path.join(d, "fit.log"), "wildcards": {"tcase": "ref"}}
json.dump(spec, open(os.path.join(d, "spec.json"), "w"))
p = subprocess.run(["/usr/bin/python3", os.path.join(work, "run_script.py"), "study/scripts/trade_fit.py",
                    os.path.join(d, "spec.json")], capture_output=True, text=True)
check("re-profiled: exit", (p.returncode, p.stderr[-300:]), (0, ""))
calls = json.load(open(os.path.join(d, "dem.calls"))) if os.path.exists(os.path.join(d, "dem.calls")) else []
check("re-profiled: dem profile on a copy of each run at 0.004 m",
      [(c[0], os.path.basename(c[1]), c[2:]) for c in calls],
      [("profile", "seed11.h5", ["--slab-height", "0.004"]), ("profile", "seed12.h5", ["--slab-height", "0.004"])])
check("re-profiled: the copies are not the runs", any(c[1] in runs for c in calls), False)
check("re-profiled: the runs are left as they were", [open(r).read() for r in runs], ["run\n", "run\n"])
s = json.load(open(spec["output"]["summary"])) if os.path.exists(spec["output"]["summary"]) else None
reps = s["fit"]["repeats"] if s and s["fit"] else []
check("re-profiled: the fitter read the re-profiled copies", [r["content"] for r in reps], ["run\nreprofiled\n"] * 2)
check("re-profiled: the repeats name the runs and the height",
      [(r["file"], r["reprofiled_slab_height_m"]) for r in reps], [(r, 0.004) for r in runs])
print("\n".join(fail) if fail else "trade scripts: trade_run.py's exits and trade_fit.py's unstable rule as expected")
sys.exit(1 if fail else 0)
PY
