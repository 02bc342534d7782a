#!/usr/bin/env bash
# bench/issue19-avx2.sh with stand-ins for `make`, snakemake and pgrep, and fake /proc/cpuinfo files, so that
# nothing depends on this machine's flags and no hour-long step runs (about 20 s in all):
#   refusals: a CPU without avx2, one with avx512f and no --allow-avx512 (nothing run, no output folder),
#     DEM_SIMD=baseline, a results folder with runs the command did not start, a resume on another machine
#     or with another DEM_SIMD, a resume after a kill while a Snakemake runs;
#   the draft's verdicts from the stand-ins' figures: under the goals "met", over them "not met", through the
#     real bench/against_record.py and bench/paper_profile_times.py on stand-in run files;
#   resume: a finished step is not run again; an unfinished one (the paper profile, failed) is, and its
#     pieces are summed; after a kill (a start without an end) `snakemake --unlock` comes first and the draft
#     says the lost piece's time is not known; SIGTERM to the command stops its step's whole process group at
#     once and records the step's end (exit 143), so the rerun sums the two pieces;
#   --allow-avx512 with DEM_SIMD=avx2: every verdict labelled a stand-in.
# Usage: issue19.sh SOURCE_DIR WORK_DIR
set -uo pipefail
src=$1; work=$2
rm -rf "$work" && mkdir -p "$work/bin"
script="$src/bench/issue19-avx2.sh"
fail=0
no() { echo "FAIL: $*"; fail=1; }

base="flags		: fpu vme de pse tsc msr sse sse2 ssse3 fma cx16 sse4_1 sse4_2 popcnt aes xsave avx f16c avx2 bmi1 bmi2"
printf 'processor\t: 0\nmodel name\t: Stand-in AVX2 CPU\n%s\n' "$base" > "$work/cpuinfo-avx2"
printf 'processor\t: 0\nmodel name\t: Stand-in AVX-512 CPU\n%s avx512f avx512dq avx512bw avx512vl\n' "$base" > "$work/cpuinfo-avx512"
printf 'processor\t: 0\nmodel name\t: Stand-in SSE CPU\nflags\t\t: fpu sse sse2 ssse3\n' > "$work/cpuinfo-sse"

# The stand-in make: logs its arguments; `performance` writes the summary and ratios bench/run-performance.sh
# and bench/liggghts/report.py write, with the figures of FAKE_* (fails if FAKE_PERF_FAIL is set); `paper` writes
# stand-in run files and, unless FAKE_PAPER_FAIL is set, the PDF.
cat > "$work/bin/make" <<EOF
#!/usr/bin/env bash
echo "\$*" >> "$work/make-calls"
case "\$1" in
  performance)
    [ -z "\${FAKE_PERF_FAIL:-}" ] || exit 1
    for a in "\$@"; do case "\$a" in PERFORMANCE_OUT=*) o=\${a#PERFORMANCE_OUT=} ;; esac; done
    mkdir -p "\$o/compare"
    printf 'threads\tours_ns\tliggghts_ns\tliggghts_over_ours\tchecks\n1\t50\t%s\t%s\tok\n2\t30\t%s\t%s\tok\n' \
      "\$(awk -v r=\$FAKE_RATIO1 'BEGIN {print 50 * r}')" "\$FAKE_RATIO1" \
      "\$(awk -v r=\$FAKE_RATIO2 'BEGIN {print 30 * r}')" "\$FAKE_RATIO2" > "\$o/compare/ratios.tsv"
    printf 'key\tvalue\ndate\tnow\ncpu_simd_flags\tfma avx2\ndem_simd\t%s\nsimd_level\t%s\nbase_particles\t45000\nbase_batches\t9\nbase_case_s\t%s\nprofile\tquick\nprofile_s\t200\nratios_file\t%s\n' \
      "\${DEM_SIMD:-unset}" "\${FAKE_LEVEL:-avx2}" "\$FAKE_BASE_S" "\$o/compare/ratios.tsv" > "\$o/summary.tsv" ;;
  paper)
    if [ -n "\${FAKE_PAPER_SLEEP:-}" ]; then sleep "\$FAKE_PAPER_SLEEP" & echo \$! > "$work/paper-sleeping"; wait; fi
    if [ -n "\${FAKE_PAPER_FAIL:-}" ]; then
      /usr/bin/python3 "$src/tests/bench/issue19_fake_results.py" "\$ISSUE19_RESULTS" "\$ISSUE19_RECORD"; exit 1
    fi
    /usr/bin/python3 "$src/tests/bench/issue19_fake_results.py" "\$ISSUE19_RESULTS" "\$ISSUE19_RECORD" --finished ;;
esac
EOF
printf '#!/bin/sh\necho "$*" >> "%s/snakemake-calls"\n' "$work" > "$work/bin/snakemake"
printf '#!/bin/sh\n[ -e "%s/snakemake-running" ] && { echo "4242 snakemake --cores 2"; exit 0; }\nexit 1\n' "$work" > "$work/bin/pgrep"
chmod +x "$work/bin/"*
export PATH="$work/bin:$PATH" ISSUE19_MAKE="$work/bin/make" ISSUE19_SNAKEMAKE="$work/bin/snakemake"
export FAKE_RATIO1=4.2 FAKE_RATIO2=4.5 FAKE_BASE_S=140
unset DEM_SIMD

# run NAME CPUINFO [ARGS...]: the script with its own results and record; output in $work/NAME.log, rc in $rc
run() {
  local name=$1 cpu=$2; shift 2
  ISSUE19_CPUINFO="$work/cpuinfo-$cpu" ISSUE19_RESULTS="$work/$name-results" ISSUE19_RECORD="$work/$name-record.csv" \
    bash "$script" --out "$work/$name" "$@" > "$work/$name.log" 2>&1
  rc=$?
}
calls() { grep -c "^$1" "$work/make-calls" 2>/dev/null; }
row() { grep -F "| $2" "$work/$1/BENCHMARKS-draft.md" | head -1; }
expect_row() {  # OUT MEASURE-PREFIX VERDICT
  local r; r=$(row "$1" "$2")
  [[ "$r" == *"| $3 |" ]] || no "$1: the row '$2' should end in '$3': '$r'"
}

# Refusals, before anything runs.
run sse sse; [ $rc = 2 ] && grep -q "lack avx2 or fma" "$work/sse.log" || no "a CPU without avx2: rc $rc, $(cat "$work/sse.log")"
run refused avx512
[ $rc = 2 ] || no "AVX-512 without --allow-avx512 should exit 2, got $rc"
grep -q "avx512f" "$work/refused.log" && grep -q -- "--allow-avx512" "$work/refused.log" &&
  grep -q "DEM_SIMD=avx2" "$work/refused.log" || no "the AVX-512 refusal should name avx512f, --allow-avx512 and DEM_SIMD=avx2: $(cat "$work/refused.log")"
[ ! -e "$work/refused" ] && [ ! -e "$work/make-calls" ] || no "the AVX-512 refusal ran something or made $work/refused"
DEM_SIMD=baseline run lowered avx2
[ $rc = 2 ] && grep -q "DEM_SIMD='baseline'" "$work/lowered.log" || no "DEM_SIMD=baseline should be refused: rc $rc"

# A whole run under the goals: every judged row met, each step run once.
run good avx2
[ $rc = 0 ] || no "good: rc $rc: $(tail -5 "$work/good.log")"
expect_row good "settled base packing" "**met**"
expect_row good "the same, 1 core" "**met**"
expect_row good "base case end to end" "**met**"
expect_row good "quick profile" "reported only"
expect_row good "paper profile" "**met**"
row good "paper profile" | grep -q "in one piece" || no "good: one paper attempt should read 'in one piece': $(row good "paper profile")"
row good "settled base packing" | grep -q "4.50x" || no "good: the 2-core ratio should be the stand-in's 4.50x: $(row good "settled base packing")"
grep -q "stand-in" "$work/good/BENCHMARKS-draft.md" && no "good: an AVX2-only run's draft must not say stand-in"
grep -q "^    study: 2 runs (2 as the record's)" "$work/good/BENCHMARKS-draft.md" || no "good: against_record's output missing from the draft"
grep -q "^| study | D8 | 2 |" "$work/good/BENCHMARKS-draft.md" || no "good: the per-case table missing from the draft"
grep -q "^cpu_flags	fma avx2$" "$work/good/machine.tsv" || no "good: machine.tsv's flags: $(grep cpu_flags "$work/good/machine.tsv")"
[ "$(calls performance)" = 1 ] && [ "$(calls paper)" = 1 ] || no "good: make calls $(cat "$work/make-calls")"

# Given again: nothing is redone; --redo performance redoes that step only.
run good avx2
[ $rc = 0 ] || no "good, again: rc $rc"
[ "$(calls performance)" = 1 ] && [ "$(calls paper)" = 1 ] || no "good, again: a finished step ran again: $(cat "$work/make-calls")"
[ "$(grep -c '^against-record	start' "$work/good/steps.tsv")" = 1 ] || no "good, again: against-record ran again"
grep -q "performance: done before, skipped" "$work/good.log" || no "good, again: the skip is not said"
run good avx2 --redo performance
[ "$(calls performance)" = 2 ] && [ "$(calls paper)" = 1 ] || no "--redo performance: make calls $(cat "$work/make-calls")"
# On another machine, the steps done are not mixed with new ones.
run good avx512 --allow-avx512
[ $rc = 2 ] && grep -q "another machine" "$work/good.log" || no "a resume on another CPU should be refused: rc $rc"
DEM_SIMD=avx2 run good avx2
[ $rc = 2 ] && grep -q "another DEM_SIMD" "$work/good.log" || no "a resume with another DEM_SIMD should be refused: rc $rc"

# Over the goals: not met.
FAKE_RATIO1=3.6 FAKE_RATIO2=3.99 FAKE_BASE_S=151 run slow avx2
expect_row slow "settled base packing" "**not met**"
expect_row slow "the same, 1 core" "**not met**"
expect_row slow "base case end to end" "**not met**"
expect_row slow "paper profile" "**met**"

# A stopped paper profile: the rerun does not redo the performance step, runs the paper step again, and sums
# its pieces.
: > "$work/make-calls"
FAKE_PAPER_FAIL=1 run cut avx2
[ $rc = 1 ] || no "cut: a failed paper step should exit 1, got $rc"
expect_row cut "paper profile" "not measured (the paper step has not finished)"
expect_row cut "base case end to end" "**met**"
grep -q "partial, the paper step has not finished" "$work/cut/BENCHMARKS-draft.md" || no "cut: the partial per-case table is not marked"
run cut avx2
[ $rc = 0 ] || no "cut, resumed: rc $rc: $(tail -5 "$work/cut.log")"
[ "$(calls performance)" = 1 ] && [ "$(calls paper)" = 2 ] || no "cut, resumed: make calls $(cat "$work/make-calls")"
row cut "paper profile" | grep -q "the sum of 2 pieces" || no "cut, resumed: $(row cut "paper profile")"
expect_row cut "paper profile" "**met**"

# Killed during the paper step (a start without an end): with a Snakemake running, refused; without, unlocked
# first, and the lost piece leaves the wall time not resolved.
printf 'paper\tstart\t%s\t%s\t\n' "$(date -u '+%F %T UTC')" "$(date -u +%s)" >> "$work/cut/steps.tsv"
rm -f "$work/cut/done/paper"
touch "$work/snakemake-running"
run cut avx2
[ $rc = 2 ] && grep -q "a Snakemake is running" "$work/cut.log" || no "killed, Snakemake running: rc $rc: $(tail -3 "$work/cut.log")"
rm -f "$work/snakemake-running"
run cut avx2
[ $rc = 0 ] || no "killed, resumed: rc $rc: $(tail -5 "$work/cut.log")"
grep -q -- "--unlock" "$work/snakemake-calls" 2>/dev/null || no "killed, resumed: no snakemake --unlock before the step"
expect_row cut "paper profile" "not resolved (a lost piece's time is not known)"
[ "$(calls paper)" = 3 ] || no "killed, resumed: make paper calls $(calls paper)"

# Stopped by SIGTERM during the paper step: the signal reaches the step's whole process group (the stand-in's
# sleep ends), the step's end is recorded with 143; the rerun unlocks, resumes, and sums the two pieces.
: > "$work/snakemake-calls"
ISSUE19_CPUINFO="$work/cpuinfo-avx2" ISSUE19_RESULTS="$work/stopped-results" ISSUE19_RECORD="$work/stopped-record.csv" \
  FAKE_PAPER_SLEEP=60 bash "$script" --out "$work/stopped" > "$work/stopped.log" 2>&1 &
pid=$!
for _ in $(seq 1 400); do [ -s "$work/paper-sleeping" ] && break; sleep 0.05; done
sleep 0.2
kill -TERM "$pid"
# The stand-in sleeps 60 s: a stop that does not reach it would wait for it.
for _ in $(seq 1 300); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
if kill -0 "$pid" 2>/dev/null; then
  no "stopped: the command still runs 15 s after SIGTERM (the signal did not reach its step)"
  kill -KILL "$pid"; kill "$(cat "$work/paper-sleeping")" 2>/dev/null
fi
wait "$pid"; rc=$?
[ $rc = 143 ] || no "stopped: SIGTERM should give exit 143, got $rc: $(tail -3 "$work/stopped.log")"
[ "$(tail -1 "$work/stopped/steps.tsv" | cut -f1,2,5)" = "paper	end	143" ] ||
  no "stopped: the paper step's end is not recorded: $(tail -1 "$work/stopped/steps.tsv")"
sleeper=$(cat "$work/paper-sleeping" 2>/dev/null)
for _ in $(seq 1 40); do kill -0 "$sleeper" 2>/dev/null || break; sleep 0.05; done
kill -0 "$sleeper" 2>/dev/null && { no "stopped: the step's own process $sleeper outlived the stop"; kill "$sleeper"; }
run stopped avx2
[ $rc = 0 ] || no "stopped, resumed: rc $rc: $(tail -5 "$work/stopped.log")"
grep -q -- "--unlock" "$work/snakemake-calls" || no "stopped, resumed: no snakemake --unlock after a stopped attempt"
row stopped "paper profile" | grep -q "the sum of 2 pieces" || no "stopped, resumed: $(row stopped "paper profile")"
expect_row stopped "paper profile" "**met**"

# Runs in the results folder that the command did not start: refused (the wall time must be from nothing).
mkdir -p "$work/stale-results/runs/D8" && touch "$work/stale-results/runs/D8/seed11.h5"
run stale avx2
[ $rc = 2 ] && grep -q "already holds runs that this command did not start" "$work/stale.log" || no "stale results: rc $rc"

# AVX-512 with --allow-avx512 and DEM_SIMD=avx2: a stand-in, labelled in every verdict.
DEM_SIMD=avx2 run standin avx512 --allow-avx512
[ $rc = 0 ] || no "stand-in: rc $rc: $(tail -5 "$work/standin.log")"
expect_row standin "base case end to end" "**met** (stand-in: AVX2 lanes of an AVX-512 CPU)"
expect_row standin "paper profile" "**met** (stand-in: AVX2 lanes of an AVX-512 CPU)"
grep -q "a stand-in for an AVX2-only machine" "$work/standin/BENCHMARKS-draft.md" || no "stand-in: the draft's text does not say so"

[ $fail = 0 ] && echo "issue19: refusals, verdicts both ways, resume skip and redo, the stand-in label all as expected"
exit $fail
