#!/usr/bin/env bash
# Instruction counts of the engine's kernels under callgrind (repeatable where timings are not: a shared
# machine's load changes the timings, not the instruction counts). One thread; each benchmark runs one
# iteration under valgrind. Usage: bench/callgrind-counts.sh [BUILD_DIR]   (default build; needs valgrind)
#   step          : instructions of one System::step() on the 20^3 lattice, per particle
#   step_open     : the same with a skin that lists open pairs (BM_TimeStepOpenPairs), per particle
#   rebuild       : NeighborList::build on the 20^3 lattice, per particle (2 builds: setup + 1 iteration)
#   force         : ForceModel::compute on the 20^3 lattice, per contact (2 calls: setup + 1 iteration)
#   step_column   : one step of BM_TimeStepColumn/16/1 (8192 particles in a cylinder with a floor, the paper's
#                   rolling model), per particle
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,10p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; -*)
  echo "callgrind-counts: unknown option '$1' (usage: bench/callgrind-counts.sh [BUILD_DIR])" >&2; exit 1 ;; esac
[ $# -le 1 ] || { echo "callgrind-counts: one argument at most, the build folder (got $#)" >&2; exit 1; }
build=${1:-build}
bin="$build/bench/bench_kernels"
[ -x "$bin" ] || { echo "callgrind-counts: $bin not built (cmake --build $build --target bench_kernels)" >&2; exit 1; }
command -v valgrind > /dev/null || { echo "callgrind-counts: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
source "$(dirname "$0")/common.sh"
machine_line "$build/src/app/dem"
echo "# $(valgrind --version)"
count() {  # benchmark, function to collect inside, divisor, label
  local out ir listed
  # The filter must name exactly one benchmark: one that matches none runs nothing, and callgrind counts 0.
  listed=$("$bin" --benchmark_list_tests --benchmark_filter="^$1\$" 2>/dev/null | grep -c . || true)
  [ "$listed" = 1 ] || { echo "callgrind-counts: $bin has $listed benchmarks named $1 (expected one)" >&2; exit 1; }
  out=$(OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file=/dev/null --collect-atstart=no \
        "--toggle-collect=$2" "$bin" --benchmark_filter="^$1\$" --benchmark_min_time=0.01 2>&1) || true
  if echo "$out" | grep -q "unhandled instruction bytes: 0xF 0x1 0xF9"; then
    # RDTSCP (0F 01 F9), executed by libhwy.so's start-up (hwy::platform::TimerResolution). Valgrind's VEX
    # decodes it only where CPUID reports rdtscp; some virtual machines hide the flag though the instruction
    # works, and there no program linked with Highway runs under valgrind. Say so instead of printing 0.
    echo "callgrind-counts: valgrind cannot run $bin here: this CPU's CPUID hides rdtscp, which Highway's" \
         "start-up executes (grep -w rdtscp /proc/cpuinfo finds nothing); count on a machine that reports it" >&2
    exit 3
  fi
  ir=$(echo "$out" | grep "Collected" | awk '{print $4}' | tr -d , || true)
  case "$ir" in ''|*[!0-9]*|0) echo "callgrind-counts: callgrind collected no instructions in $2 for $1; its output:" >&2
                               echo "$out" | tail -5 >&2; exit 1 ;; esac
  echo "$4: $((ir / $3)) instructions"
}
count BM_TimeStep/20 'dem::System::step()' 8000 "step per particle"
count BM_TimeStepOpenPairs/20 'dem::System::step()' 8000 "step_open per particle"
count BM_NeighborRebuild/20 'dem::NeighborList::build(dem::Particles const&, dem::Container const&, double)' 16000 \
  "rebuild per particle"
count BM_ForceEvaluation/20 '*CompiledForceModel*::compute(dem::System&*' 48000 "force per contact"
count BM_TimeStepColumn/16/1 'dem::System::step()' 8192 "step_column (cylinder + floor, gravity) per particle"
