#!/usr/bin/env bash
# Issue #19's measurements on an AVX2-only machine (fma and avx2, no avx512f), in one unattended command that a
# rerun resumes. From a fresh clone, in this order:
#   performance     `make performance` (the build, then bench/run-performance.sh into OUT/performance): the base
#                   case end to end, ours against LIGGGHTS on 1 and 2 cores, the quick profile from nothing. 16-20
#                   min on the 2-core Zen 3 VM of bench/BENCHMARKS.md (9-10 min on the Zen 5 VM), plus the build
#                   (a few minutes with a warm compiler cache, more from a cold one).
#   paper           `make paper PROFILE=paper JOBS=2` (results/paper): the paper profile in one piece. About
#                   2 h 33 min projected for that Zen 3 (2 h 11 min - 3 h 05 min; BENCHMARKS.md, fourteenth
#                   session), 1 h 13 min - 1 h 16 min measured at AVX-512.
#   against-record  /usr/bin/python3 bench/against_record.py results/paper reproduction/paper/runs.csv: every
#                   run against the record's (seconds; its exit 1, a run that differs, is a result, not a failure).
#   profile-times   /usr/bin/python3 bench/paper_profile_times.py results/paper --markdown --json ...: the
#                   per-case times (seconds).
#   draft           OUT/BENCHMARKS-draft.md (bench/issue19_draft.py): the issue's table filled from the figures,
#                   each row met / not met against its goal; written anew at every invocation (seconds).
# A whole run: about 2 h 50 min on that Zen 3, inside a 3-hour session only if started at once.
# OUT holds everything: machine.tsv (CPU model, nproc, the fma/avx2/avx512* flags, DEM_SIMD, commit, changed
# files), steps.tsv (each step's start and end, UTC and epoch seconds, with its exit status), one log per step,
# the analyses' outputs and the draft. The SIMD level in use, as the program reports it, is in
# OUT/performance/summary.tsv and the draft.
# Resumable: a step that finished is not run again when the command is given again after a stop (performance:
# OUT/performance/summary.tsv, written last; paper: results/paper/paper/paper.pdf after an exit 0; the two
# analyses: their outputs, made after the paper step finished). An unfinished paper profile resumes through
# Snakemake's targets as `make paper` does (finished runs kept, an unfinished one from its last checkpointed
# batch). Stopped by SIGINT, SIGTERM or SIGHUP, this command passes the signal to the whole step (make,
# Snakemake, the simulations: each step runs in a process group of its own) and records the step's end with
# exit 128 + the signal, so that the paper profile's wall time is the sum of its pieces (the draft says how
# many). Killed outright (SIGKILL, a lost machine) it records no end: the draft then calls the wall time not
# resolved, and the rerun refuses while a Snakemake still runs. Before a paper attempt that follows one that did
# not end with exit 0, it gives `snakemake --unlock` for a lock a dead Snakemake left, if no Snakemake runs
# (pgrep -x snakemake; README, "The study pipeline"). A failed step is recorded and the next ones still run (the
# paper profile does not need the performance figures); the exit status is then 1.
# Usage: bench/issue19-avx2.sh [--out DIR] [--build DIR] [--allow-avx512] [--redo STEP] [--dry]
#   --out DIR       the output folder (default results/issue19)
#   --build DIR     the build folder (default build)
#   --allow-avx512  run on a CPU with AVX-512 as well; refused without it, since the issue asks for AVX2-only
#                   figures. The draft then labels every verdict: with DEM_SIMD=avx2 a stand-in (this CPU's AVX2
#                   lanes), without it AVX-512 figures
#   --redo STEP     run STEP again though it is done (performance, paper, against-record, profile-times; the
#                   paper step reruns only what Snakemake finds out of date); may be given more than once
#   --dry           print each step, whether it is done and the command it would run; run nothing
# Refused before any step (exit 2): a CPU without avx2 and fma; avx512f without --allow-avx512; DEM_SIMD other
# than unset or avx2; results/paper holding runs that this command did not start (the issue's wall time is
# from nothing: move them away); a resume on another machine than the one of the steps done (model, cores,
# flags) or with another DEM_SIMD; a resume while a Snakemake runs after this command was killed during the paper step.
# For tests (tests/bench/issue19.sh) ISSUE19_CPUINFO (default /proc/cpuinfo), ISSUE19_MAKE (make),
# ISSUE19_SNAKEMAKE (snakemake), ISSUE19_RESULTS (results/paper) and ISSUE19_RECORD
# (reproduction/paper/runs.csv) replace the file, the programs and the folders it uses.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/.." && pwd)
out="$src/results/issue19"; build=build; allow_avx512=0; dry=0; redo=" "
steps_all="performance paper against-record profile-times"
while [ $# -gt 0 ]; do
  case "$1" in
    --out) [ $# -ge 2 ] || { echo "issue19: --out needs a folder" >&2; exit 2; }; out=$2; shift 2 ;;
    --build) [ $# -ge 2 ] || { echo "issue19: --build needs a folder" >&2; exit 2; }; build=$2; shift 2 ;;
    --allow-avx512) allow_avx512=1; shift ;;
    --redo)
      case " $steps_all " in
        *" ${2:-} "*) redo="$redo$2 "; shift 2 ;;
        *) echo "issue19: --redo '${2:-}': expected one of: $steps_all" >&2; exit 2 ;;
      esac ;;
    --dry) dry=1; shift ;;
    -h|--help) sed -n '2,/^set -uo pipefail/p' "$0" | sed '$d'; exit 0 ;;
    *) echo "issue19: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
out=$(realpath -m "$out"); build=$(cd "$src" && realpath -m "$build")
cpuinfo=${ISSUE19_CPUINFO:-/proc/cpuinfo}
make_program=${ISSUE19_MAKE:-make}
snakemake_program=${ISSUE19_SNAKEMAKE:-snakemake}
results=$(realpath -m "${ISSUE19_RESULTS:-$src/results/paper}")
record=$(realpath -m "${ISSUE19_RECORD:-$src/reproduction/paper/runs.csv}")
py=/usr/bin/python3

# --- the machine, and whether it is the one the issue asks for
[ -r "$cpuinfo" ] || { echo "issue19: $cpuinfo not readable (expected the CPU's /proc/cpuinfo)" >&2; exit 2; }
flag_line=$(grep -m1 '^flags' "$cpuinfo" || true)
flags=$(tr ' \t' '\n\n' <<<"${flag_line#*:}" | grep -E '^(fma|avx2|avx512[a-z0-9_]*)$' | tr '\n' ' ' | sed 's/ $//')
model=$(grep -m1 '^model name' "$cpuinfo" | cut -d: -f2- | sed 's/^ //')
cores=$(nproc)
has() { case " $flags " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
if ! has avx2 || ! has fma; then
  echo "issue19: this CPU's flags ($cpuinfo: '${flags:-none of fma, avx2, avx512*}') lack avx2 or fma: issue #19 asks for figures of an AVX2 + FMA machine; nothing run" >&2
  exit 2
fi
kind=avx2-only
if has avx512f; then
  kind=avx512
  if [ "$allow_avx512" != 1 ]; then
    { echo "issue19: this CPU has AVX-512 ($cpuinfo lists avx512f), and issue #19 asks for figures of an AVX2-only machine"
      echo "  (avx2 + fma, no avx512f), which no setting can turn this one into; nothing run."
      echo "  --allow-avx512 runs it here anyway, the draft labelling every verdict: add DEM_SIMD=avx2 for this CPU's"
      echo "  AVX2 lanes as a stand-in (DEM_SIMD=avx2 bench/issue19-avx2.sh --allow-avx512), or leave it unset for"
      echo "  AVX-512 figures."; } >&2
    exit 2
  fi
fi
case "${DEM_SIMD:-}" in
  ''|avx2) ;;
  *) echo "issue19: DEM_SIMD='$DEM_SIMD': expected unset or avx2 (the issue measures the AVX2 level; any other lowers or names another)" >&2; exit 2 ;;
esac

steps_tsv="$out/steps.tsv"; machine_tsv="$out/machine.tsv"
signature="$model | $cores cores | $flags | DEM_SIMD=${DEM_SIMD:-unset}"
if [ -f "$machine_tsv" ]; then
  was=$(awk -F'\t' '$1 == "signature" {print $2}' "$machine_tsv")
  if [ "$was" != "$signature" ] && ls "$out/done/"* > /dev/null 2>&1; then
    echo "issue19: $out holds steps done on another machine or with another DEM_SIMD ('$was'; now: '$signature'): give another --out, or move it away" >&2
    exit 2
  fi
fi
commit=$(git -C "$src" rev-parse --short HEAD 2>/dev/null || echo unknown)
changed=$(git -C "$src" status --porcelain 2>/dev/null | wc -l)
write_machine() {
  { printf 'key\tvalue\n'
    printf 'signature\t%s\n' "$signature"
    printf 'model\t%s\ncores\t%s\ncpu_flags\t%s\nkind\t%s\n' "$model" "$cores" "$flags" "$kind"
    printf 'dem_simd\t%s\nallow_avx512\t%s\n' "${DEM_SIMD:-unset}" "$allow_avx512"
    printf 'commit\t%s\nchanged_files\t%s\n' "$commit" "$changed"
    printf 'written\t%s\n' "$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
  } > "$machine_tsv"
}

# --- the steps' states
# done STEP: its marker is there and so is its complete result (an analysis also only after the paper step).
result_of() {
  case "$1" in
    performance) echo "$out/performance/summary.tsv" ;;
    paper) echo "$results/paper/paper.pdf" ;;
    against-record) echo "$out/against-record.txt" ;;
    profile-times) echo "$out/paper-profile-times.json" ;;
  esac
}
is_done() {
  [ -f "$out/done/$1" ] && [ -s "$(result_of "$1")" ] || return 1
  case "$1" in against-record|profile-times) [ "$out/done/$1" -nt "$out/done/paper" ] || return 1 ;; esac
  return 0
}
wanted() { case "$redo" in *" $1 "*) return 0 ;; esac; ! is_done "$1"; }
# The last event of STEP in steps.tsv (start or end), empty if none.
last_event() { [ -f "$steps_tsv" ] && awk -F'\t' -v s="$1" '$1 == s {e = $2} END {print e}' "$steps_tsv"; }
# The exit status of STEP's last attempt, or "none" if it has no end (the command was killed).
last_end_rc() { awk -F'\t' -v s="$1" '$1 == s {e = $2; r = $5} END {print (e == "end" ? r : "none")}' "$steps_tsv"; }
event() {  # STEP EVENT [RC]
  printf '%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$(date -u '+%Y-%m-%d %H:%M:%S UTC')" "$(date -u +%s)" "${3:-}" >> "$steps_tsv"
}
say() { echo "# issue19 $(date -u +%H:%M:%S): $*"; }
command_of() {
  case "$1" in
    performance) echo "$make_program performance BUILD=$build PERFORMANCE_OUT=$out/performance" ;;
    paper) echo "$make_program paper PROFILE=paper JOBS=2 BUILD=$build" ;;
    against-record) echo "$py $here/against_record.py $results $record" ;;
    profile-times) echo "$py $here/paper_profile_times.py $results --markdown --json $out/paper-profile-times.json" ;;
  esac
}

if [ "$dry" = 1 ]; then
  echo "# issue19 --dry: CPU '$model', $cores cores, flags '$flags' ($kind), DEM_SIMD=${DEM_SIMD:-unset}; output $out"
  for step in $steps_all; do
    if wanted "$step"; then state="to run"; else state="done, skipped"; fi
    printf '%-15s %-14s %s\n' "$step" "$state" "$(command_of "$step")"
  done
  printf '%-15s %-14s %s\n' draft "always" "$py $here/issue19_draft.py $out"
  exit 0
fi

# The paper profile's wall time is from nothing: runs already in results/paper that this command did not
# start would shorten it.
has_runs() { [ -n "$(ls -A "$results/runs" 2>/dev/null)" ] || [ -n "$(ls -A "$results/trade/runs" 2>/dev/null)" ]; }
if wanted paper && [ -z "$(last_event paper)" ] && has_runs; then
  echo "issue19: $results already holds runs that this command did not start (its steps.tsv, $steps_tsv, has no paper step): the issue's wall time is from nothing; move $results away (or give --out of the command that started it)" >&2
  exit 2
fi
if wanted paper && [ "$(last_event paper)" = start ] && pgrep -x snakemake > /dev/null; then
  echo "issue19: this command was stopped during the paper step, and a Snakemake is running (pgrep -a snakemake: $(pgrep -a snakemake | head -3 | tr '\n' ';')): wait for it to end, or stop it, then give the command again" >&2
  exit 2
fi
mkdir -p "$out/done" || { echo "issue19: cannot make the output folder $out" >&2; exit 2; }
[ -f "$steps_tsv" ] || printf 'step\tevent\tutc\tepoch_s\trc\n' > "$steps_tsv"
write_machine
say "CPU '$model', $cores cores, flags '$flags' ($kind), DEM_SIMD=${DEM_SIMD:-unset}, commit $commit ($changed changed files); output $out"

failed=0
exec_step() {  # STEP: the step's command; the long steps' output appended to their logs, the analyses' to their files
  case "$1" in
    performance) exec "$make_program" performance BUILD="$build" PERFORMANCE_OUT="$out/performance" >> "$out/performance.log" 2>&1 ;;
    paper) exec "$make_program" paper PROFILE=paper JOBS=2 BUILD="$build" >> "$out/paper.log" 2>&1 ;;
    against-record) exec "$py" "$here/against_record.py" "$results" "$record" > "$out/against-record.txt" 2>> "$out/against-record.log" ;;
    profile-times) exec "$py" "$here/paper_profile_times.py" "$results" --markdown --json "$out/paper-profile-times.json" \
                     > "$out/paper-profile-times.md" 2>> "$out/profile-times.log" ;;
  esac
}
# Each step runs in a process group of its own, so that a stop (SIGINT, SIGTERM, SIGHUP to this command) reaches
# all of it, make, Snakemake and the simulations, which then stop as they do on Ctrl-C (dem at its next settling
# check, keeping its checkpoint); the step's end is recorded with 128 + the signal, and its time counts.
child=""; current=""
on_signal() {  # NAME NUMBER
  trap - INT TERM HUP
  if [ -n "$child" ]; then kill -"$1" -- -"$child" 2>/dev/null; wait "$child" 2>/dev/null; fi
  [ -n "$current" ] && event "$current" end $((128 + $2))
  say "stopped by SIG$1${current:+ during the $current step}: give the same command again to resume"
  exit $((128 + $2))
}
trap 'on_signal INT 2' INT; trap 'on_signal TERM 15' TERM; trap 'on_signal HUP 1' HUP
run_step() {  # STEP: runs it from the source folder and records its start and end; returns its exit status
  local step=$1 rc log
  log="$out/$step.log"
  say "$step: $(command_of "$step") (log: $log)"
  echo "# $(date -u '+%Y-%m-%d %H:%M:%S UTC') $(command_of "$step")" >> "$log"
  event "$step" start
  rm -f "$out/done/$step"
  current=$step
  set -m; ( cd "$src" && exec_step "$step" ) & child=$!; set +m
  wait "$child"; rc=$?
  child=""
  event "$step" end "$rc"
  current=""
  return $rc
}
finish() {  # STEP RC ACCEPTED...: marks STEP done if RC is one of ACCEPTED and its result is there
  local step=$1 rc=$2 ok=1 a; shift 2
  for a in "$@"; do [ "$rc" = "$a" ] && ok=0; done
  if [ $ok = 0 ] && [ -s "$(result_of "$step")" ]; then
    touch "$out/done/$step"; say "$step: done (exit $rc)"
  else
    failed=1
    say "$step: FAILED (exit $rc; $(result_of "$step") $([ -s "$(result_of "$step")" ] && echo there || echo missing)); see $out/$step.log"
  fi
}

if wanted performance; then
  run_step performance; finish performance $? 0
else say "performance: done before, skipped ($(result_of performance))"; fi

if wanted paper; then
  # A Snakemake that did not clean up (killed, or hung up) leaves its lock, and `make paper` would stop with
  # LockException: after an attempt that did not end with exit 0, unlock first (no Snakemake runs: checked above).
  if [ -n "$(last_event paper)" ] && [ "$(last_end_rc paper)" != 0 ]; then
    if pgrep -x snakemake > /dev/null; then
      say "paper: the last attempt did not finish (exit $(last_end_rc paper)); a Snakemake runs, so no --unlock"
    else
      say "paper: the last attempt did not finish (exit $(last_end_rc paper)): $snakemake_program --unlock"
      ( cd "$src" && "$snakemake_program" --unlock --cores 1 --config profile=paper build_dir="$build" ) >> "$out/paper.log" 2>&1 ||
        say "paper: --unlock failed (see $out/paper.log); trying the step all the same"
    fi
    [ "$(last_event paper)" = start ] && event paper lost
  fi
  run_step paper; finish paper $? 0
else say "paper: done before, skipped ($(result_of paper))"; fi

# The analyses read whatever runs there are (both handle a partly run profile), but count as done only after
# the paper step: a resumed profile makes them again.
if has_runs; then
  for step in against-record profile-times; do
    if wanted "$step"; then
      run_step "$step"; rc=$?
      if [ -f "$out/done/paper" ]; then
        case $step in against-record) finish "$step" "$rc" 0 1 ;; *) finish "$step" "$rc" 0 ;; esac
      else
        say "$step: made on the runs there so far (exit $rc); made again after the paper step"
      fi
    else say "$step: done before, skipped"; fi
  done
else
  say "against-record, profile-times: no runs in $results yet"
fi

"$py" "$here/issue19_draft.py" "$out" --results "$results" || { failed=1; say "draft: FAILED"; }
say "draft: $out/BENCHMARKS-draft.md"
is_done paper || failed=1
exit $failed
