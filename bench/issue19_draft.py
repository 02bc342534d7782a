#!/usr/bin/python3
"""The BENCHMARKS.md draft of bench/issue19-avx2.sh: issue #19's table filled from what OUT holds.

    /usr/bin/python3 bench/issue19_draft.py OUT [--results results/paper] [--scene study/scenes/cylinder.yaml]

Reads OUT/machine.tsv and OUT/steps.tsv (written by bench/issue19-avx2.sh), OUT/done/ (its markers of the
finished steps), OUT/performance/summary.tsv and the ratios.tsv it names (bench/run-performance.sh,
bench/liggghts/report.py), OUT/paper-profile-times.md and .json (bench/paper_profile_times.py) and
OUT/against-record.txt (bench/against_record.py), and writes OUT/BENCHMARKS-draft.md. No figure is parsed from
a log: each comes from one of those machine-readable files.

Each row of the issue's table gets a verdict by a rule that can fail (the goals of issue #19):
  LIGGGHTS' time / ours, 2 cores and 1 core   met if >= 4 (the comparison's agreement checks passed, on the
                                              base packing: the scene's own size)
  base case end to end, 2 threads             met if <= 150 s (2 min 30 s), and only for the scene's own size
  paper profile, 2 cores                      met if the sum of its pieces' wall times <= 7200 s (2 h)
  quick profile                               no goal in the issue: reported only
A figure that is missing says "not measured"; one that cannot be judged (agreement checks failed, a piece of the
paper profile lost without its end time) says "not resolved". On a CPU with AVX-512 (bench/issue19-avx2.sh
--allow-avx512) every verdict is labelled: a stand-in (DEM_SIMD=avx2, the CPU's AVX2 lanes) or AVX-512 figures,
neither the issue's AVX2-only ones. Exit 1 if OUT lacks machine.tsv or steps.tsv.
"""
import argparse
import csv
import datetime
import json
import os
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
GOAL_RATIO = 4.0        # LIGGGHTS' time / ours, on 1 and on 2 cores
GOAL_BASE_S = 150.0     # the base case end to end on 2 threads: 2 min 30 s
GOAL_PAPER_S = 7200.0   # the paper profile on 2 cores: 2 h


def key_values(path):
    """A "key<TAB>value" file with a header line, as a dict ({} if it is not there)."""
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        rows = [line.rstrip("\n").split("\t", 1) for line in f if line.strip()]
    return {r[0]: (r[1] if len(r) > 1 else "") for r in rows[1:]}


def hms(seconds):
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min {s % 60:02d} s"
    return f"{s // 60} min {s % 60:02d} s"


def steps(out):
    path = os.path.join(out, "steps.tsv")
    with open(path) as f:
        return list(csv.DictReader(f, delimiter="\t"))


def pieces(events, step):
    """[(start_epoch, end_epoch or None, rc or None)] of STEP's attempts: an attempt whose next event is another
    start or a "lost" (bench/issue19-avx2.sh resuming after it was killed) has no end."""
    out = []
    for e in events:
        if e["step"] != step:
            continue
        if e["event"] == "start":
            out.append([int(e["epoch_s"]), None, None])
        elif e["event"] == "end" and out and out[-1][1] is None:
            out[-1][1], out[-1][2] = int(e["epoch_s"]), int(e["rc"])
        elif e["event"] == "lost" and out and out[-1][1] is None:
            out[-1][2] = "lost"
    return [tuple(p) for p in out]


def rows(out, scene):
    """The table's rows: [dict(measure, measured, goal, verdict)], and the paragraphs that go above it."""
    machine = key_values(os.path.join(out, "machine.tsv"))
    events = steps(out)
    done = set(os.listdir(os.path.join(out, "done"))) if os.path.isdir(os.path.join(out, "done")) else set()
    perf = key_values(os.path.join(out, "performance", "summary.tsv")) if "performance" in done else {}
    level = perf.get("simd_level")
    label = ""
    if machine.get("kind") == "avx512":
        if level == "avx2" or machine.get("dem_simd") == "avx2":
            label = " (stand-in: AVX2 lanes of an AVX-512 CPU)"
        else:
            label = " (AVX-512 figures, not the issue's AVX2-only ones)"
    elif level not in (None, "avx2"):
        label = f" (SIMD level in use {level}, not avx2)"

    def verdict(good):
        return ("**met**" if good else "**not met**") + label

    with open(scene) as f:
        feeding = yaml.safe_load(f)["feeding"]
    base = (str(feeding["particles"]), str(feeding["batches"]))
    other_size = f"not resolved (not the base case: its scene has {base[0]} in {base[1]} batches)"
    is_base = (perf.get("base_particles"), perf.get("base_batches")) == base
    table = []
    ratios = {}
    if perf.get("ratios_file") and os.path.exists(perf["ratios_file"]):
        with open(perf["ratios_file"]) as f:
            ratios = {int(r["threads"]): r for r in csv.DictReader(f, delimiter="\t")}
    for t, what in ((2, "settled base packing, LIGGGHTS' law, LIGGGHTS' time / ours, 2 cores"),
                    (1, "the same, 1 core")):
        r = ratios.get(t)
        if r is None:
            measured, v = "-", "not measured"
        else:
            x = float(r["liggghts_over_ours"])
            measured = f"{x:.2f}x (ours {float(r['ours_ns']):.1f} ns, LIGGGHTS {float(r['liggghts_ns']):.1f} ns per particle-step)"
            if r["checks"] != "ok":
                v = "not resolved (the agreement checks failed)"
            else:
                v = verdict(x >= GOAL_RATIO) if is_base else other_size.replace("base case", "base packing")
        table.append(dict(measure=what, measured=measured, goal=f">= {GOAL_RATIO:g}x", verdict=v))

    if "base_case_s" not in perf:
        measured, v = "-", "not measured"
    else:
        s = float(perf["base_case_s"])
        measured = hms(s) + f" ({perf['base_particles']} particles in {perf['base_batches']} batches)"
        if not is_base:
            v = other_size
        else:
            v = verdict(s <= GOAL_BASE_S)
    table.append(dict(measure="base case end to end, 2 threads (`make performance`)", measured=measured,
                      goal=f"<= {hms(GOAL_BASE_S)}", verdict=v))
    if "profile_s" not in perf:
        measured = "-"
    else:
        measured = f"{hms(float(perf['profile_s']))} (profile {perf['profile']}, from nothing)"
    table.append(dict(measure="quick profile end to end, 2 cores (`make performance`)", measured=measured,
                      goal="none in the issue", verdict=("not measured" if not perf else "reported only" if
                                                          perf.get("profile") == "quick" else
                                                          f"reported only (profile {perf.get('profile')}, not quick)")))

    paper = pieces(events, "paper")
    snake = ""
    times = os.path.join(out, "paper-profile-times.json")
    if paper and os.path.exists(times):
        with open(times) as f:
            calls = json.load(f)["invocations"]
        first = paper[0][0]
        ours = [c for c in calls if datetime.datetime.strptime(c["start"], "%Y-%m-%d %H:%M:%S UTC").replace(
            tzinfo=datetime.timezone.utc).timestamp() >= first]
        if ours:
            snake = f"; Snakemake alone {hms(sum(c['seconds'] for c in ours))} in {len(ours)} invocation(s), " \
                    f"`pipeline-times.tsv`"
    if "paper" not in done:
        measured = f"{len(paper)} attempt(s), not finished" if paper else "-"
        v = "not measured (the paper step has not finished)"
    elif any(end is None for _, end, _ in paper):
        measured = f"{len(paper)} pieces, {sum(end is None for _, end, _ in paper)} lost without an end time"
        v = "not resolved (a lost piece's time is not known)"
    else:
        total = sum(end - start for start, end, _ in paper)
        where = "in one piece" if len(paper) == 1 else f"the sum of {len(paper)} pieces"
        measured = f"{hms(total)} ({where}, `make paper PROFILE=paper JOBS=2`{snake})"
        v = verdict(total <= GOAL_PAPER_S)
    table.append(dict(measure="paper profile, all study runs and the trade study, 2 cores", measured=measured,
                      goal=f"<= {hms(GOAL_PAPER_S).replace(' 00 min 00 s', '')}", verdict=v))

    notes = []
    flags = machine.get("cpu_flags", "?")
    notes.append(f"**Machine:** {machine.get('model', '?')}, {machine.get('cores', '?')} cores, flags `{flags}` "
                 f"(`grep` of fma, avx2, avx512* in /proc/cpuinfo); DEM_SIMD={machine.get('dem_simd', '?')}, "
                 f"SIMD level in use (as `dem check` reports it) {level or 'not measured'}; commit "
                 f"`{machine.get('commit', '?')}`" + (f", **{machine['changed_files']} changed files: not a fresh "
                                                     f"clone**" if machine.get("changed_files", "0") != "0" else
                                                     ", no changed files"))
    if machine.get("kind") == "avx512":
        notes.append("**Not the issue's machine.** This CPU has AVX-512 (run with `--allow-avx512`): "
                     + ("every figure is its AVX2 lanes (`DEM_SIMD=avx2`), a stand-in for an AVX2-only machine, "
                        "whose own speed only a measurement there gives." if label.startswith(" (stand-in") else
                        "the figures are at AVX-512, not the AVX2-only figures the issue asks for."))
    if machine.get("cores") not in (None, "2"):
        notes.append(f"The goals are for 2 cores; this machine has {machine['cores']} (the paper profile ran with "
                     "JOBS=2, the base case on 2 threads, the build on all).")
    return table, notes, events, done


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="bench/issue19-avx2.sh's output folder")
    ap.add_argument("--results", default=os.path.join(SOURCE, "results", "paper"),
                    help="the paper profile's results folder (default results/paper)")
    ap.add_argument("--scene", default=os.path.join(SOURCE, "study", "scenes", "cylinder.yaml"),
                    help="the base case's scene, for its size (default study/scenes/cylinder.yaml)")
    args = ap.parse_args()
    for name in ("machine.tsv", "steps.tsv"):
        if not os.path.exists(os.path.join(args.out, name)):
            sys.exit(f"issue19_draft: {os.path.join(args.out, name)} not found (expected bench/issue19-avx2.sh's "
                     "output folder)")
    table, notes, events, done = rows(args.out, args.scene)
    lines = [f"## Issue 19's measurements (bench/issue19-avx2.sh): draft of {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC",
             "",
             f"<!-- written by bench/issue19_draft.py from {args.out}: check it, then copy it into bench/BENCHMARKS.md -->",
             ""]
    for n in notes:
        lines += [n, ""]
    lines += ["**Command:** `bench/issue19-avx2.sh` (`make issue19`): `make performance`, then `make paper "
              "PROFILE=paper JOBS=2`, then `/usr/bin/python3 bench/against_record.py results/paper "
              "reproduction/paper/runs.csv` and `/usr/bin/python3 bench/paper_profile_times.py results/paper`.", "",
              "| measure | measured here | goal (issue 19) | verdict |", "|---|---|---|---|"]
    lines += [f"| {r['measure']} | {r['measured']} | {r['goal']} | {r['verdict']} |" for r in table]
    lines += ["", "Verdict rules (bench/issue19_draft.py): the ratios met at >= 4x on the base packing, with the "
              "comparison's agreement checks passed; the base case at <= 2 min 30 s, at its scene's own size; the "
              "paper profile at <= 2 h, the sum of its pieces' `make paper` wall times; \"not measured\" where the step has not finished.",
              "", "### The steps", "", "| step | start | end | wall | exit |", "|---|---|---|---:|---|"]
    starts = {}
    for e in events:
        if e["event"] == "start":
            starts[e["step"]] = e
        elif e["event"] in ("end", "lost") and e["step"] in starts:
            s = starts.pop(e["step"])
            wall = hms(int(e["epoch_s"]) - int(s["epoch_s"])) if e["event"] == "end" else "lost"
            lines.append(f"| {e['step']} | {s['utc']} | {e['utc'] if e['event'] == 'end' else '-'} | {wall} | "
                         f"{e['rc'] if e['event'] == 'end' else 'killed'} |")
    for step, s in starts.items():
        lines.append(f"| {step} | {s['utc']} | - | - | running or killed |")
    md = os.path.join(args.out, "paper-profile-times.md")
    if os.path.exists(md):
        with open(md) as f:
            lines += ["", "### The paper profile per case (`bench/paper_profile_times.py results/paper --markdown`)"
                      + ("" if "profile-times" in done else ": **partial, the paper step has not finished**"), "",
                      f.read().rstrip()]
    txt = os.path.join(args.out, "against-record.txt")
    if os.path.exists(txt):
        rc = [e["rc"] for e in events if e["step"] == "against-record" and e["event"] == "end"]
        meaning = {"0": "every run ends as the record's", "1": "**a run differs from the record**"}
        with open(txt) as f:
            lines += ["", "### Every run against the record (`bench/against_record.py results/paper "
                      "reproduction/paper/runs.csv`)", ""] + ["    " + x for x in f.read().rstrip().splitlines()]
        if rc:
            lines += ["", f"exit {rc[-1]}: {meaning.get(rc[-1], 'the script failed')}"]
    with open(os.path.join(args.out, "BENCHMARKS-draft.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
