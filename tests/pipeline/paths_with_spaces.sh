#!/usr/bin/env bash
# A results_dir or build_dir with a space in it: every shell rule quotes its paths. Unquoted, the paper rule's
# first command, rm -rf {params.build}, was "rm -rf /x/my results/ci/paper/build": it removed the directory
# /x/my (and ./results/ci/paper/build) instead of the paper's build directory, and every other shell rule
# failed on split arguments. (The script rules pass their paths through Python, not a shell.)
# 1. The dry run's shell commands, split as bash splits them, keep each spaced path in one word (all ten shell
#    rules: the builds need a build_dir without the programs, so build_dir is spaced too).
# 2. Three of them run for real (dem run, dem profile, janssen-fit case; cp and dem profile of the trade's
#    slab-height copies): about 30 s on 2 cores.
set -uo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/paths with spaces"
rm -rf "$work" && mkdir -p "$work/my"
results="$work/my results"
fail=0
no() { echo "paths with spaces: $*"; fail=1; }

"$SNAKEMAKE" -n -p --config profile=ci results_dir="$results" build_dir="$work/my build" > "$work/dry.log" 2>&1 ||
  { echo "the dry run failed: $(tail -3 "$work/dry.log")"; exit 1; }
/usr/bin/python3 - "$work/dry.log" <<'PY' || fail=1
import shlex, sys
# A job's command is the first unindented line after "rule NAME:" and its indented fields (one line each
# here); localrule all has none.
rules, bad, in_job = set(), [], None
for line in open(sys.argv[1]).read().splitlines():
    if line.startswith(("rule ", "localrule ")):
        in_job = line.split()[1].rstrip(":")
        in_job = None if in_job == "all" else in_job
    elif line.startswith("["):
        in_job = None
    elif in_job and line.strip() and not line.startswith(" "):
        rules.add(in_job)
        try:
            words = shlex.split(line)
        except ValueError as error:
            words = []
            bad.append(f"{in_job}: {error}: {line[:160]}")
        for marker in ("my results", "my build"):
            if words and not any(b.startswith(in_job + ":") for b in bad) and line.count(marker) != sum(w.count(marker) for w in words):
                bad.append(f"{in_job}: a path with '{marker}' is split: {line[:160]}")
                break
        in_job = None
expected = {"build_dem", "build_fit", "simulate", "profile", "fit_case", "fit_study", "trade_reslab", "paper"}
if not expected <= rules:
    bad.append(f"shell commands seen for {sorted(rules)}, expected at least {sorted(expected)}")
if bad:
    print("\n".join(bad))
sys.exit(1 if bad else 0)
PY

"$SNAKEMAKE" --cores 2 --config profile=ci results_dir="$results" build_dir="$BUILD_DIR" -- \
  "$results/ci/fits/D6.json" "$results/ci/profiles/D6/seed11-h3d.h5" "$results/ci/trade/reslab/slab2d/seed11.h5" \
  > "$work/run.log" 2>&1 || no "the jobs failed: $(grep -m3 -i "error\|exited" "$work/run.log")"
for f in fits/D6.json profiles/D6/seed11-h3d.h5 trade/reslab/slab2d/seed11.h5; do
  [ -s "$results/ci/$f" ] || no "no $f under '$results'"
done
[ -d "$work/my" ] || no "a command removed '$work/my' (a path cut at its space)"
[ $fail -eq 0 ] && echo "paths with spaces: every shell rule keeps its paths whole"
exit $fail
