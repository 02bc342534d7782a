#!/usr/bin/env bash
# Instruction counts of the engine's kernels under callgrind (repeatable where timings are not: a shared
# machine's load changes the timings, not the instruction counts). One thread; each benchmark runs one
# iteration under valgrind. Usage: bench/callgrind-counts.sh [BUILD_DIR]   (default build)
#   step          : instructions of one System::step() on the 20^3 lattice, per particle
#   step_open     : the same with a skin that lists open pairs (BM_TimeStepOpenPairs), per particle
#   rebuild       : NeighborList::build on the 20^3 lattice, per particle (2 builds: setup + 1 iteration)
#   force         : ForceModel::compute on the 20^3 lattice, per contact (2 calls: setup + 1 iteration)
#   step_column   : one step of BM_TimeStepColumn/16 (8192 particles in a cylinder with a floor), per particle
set -euo pipefail
build=${1:-build}
bin="$build/bench/bench_kernels"
[ -x "$bin" ] || { echo "callgrind-counts: $bin not built" >&2; exit 1; }
count() {  # benchmark, function to collect inside, divisor, label
  local out ir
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
  ir=$(echo "$out" | grep "Collected" | awk '{print $4}' | tr -d ,)
  echo "$4: $((ir / $3)) instructions"
}
count BM_TimeStep/20 'dem::System::step()' 8000 "step per particle"
count BM_TimeStepOpenPairs/20 'dem::System::step()' 8000 "step_open per particle"
count BM_NeighborRebuild/20 'dem::NeighborList::build(dem::Particles const&, dem::Container const&, double)' 16000 \
  "rebuild per particle"
count BM_ForceEvaluation/20 '*CompiledForceModel*::compute(dem::System&*' 48000 "force per contact"
count BM_TimeStepColumn/16 'dem::System::step()' 8192 "step_column (cylinder + floor, gravity) per particle"
