#!/usr/bin/env bash
# Runs the engine's micro-benchmarks with 1 and 2 threads (and the contact kernel's on one core) and prints
# their figures, with the load average before each (the development machine is shared: figures taken under
# load are not comparable).
# Usage: bench/run-benchmarks.sh [BUILD_DIR] [RUN.h5]   (default build). With RUN.h5 (a finished run of a
# packing in a cylinder, e.g. the base case), also the side-by-side timing against LIGGGHTS on its final
# packing (bench/liggghts/compare.sh; needs liggghts and mpirun). Copy the figures into bench/BENCHMARKS.md.
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,7p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; -*)
  echo "run-benchmarks: unknown option '$1' (usage: bench/run-benchmarks.sh [BUILD_DIR] [RUN.h5])" >&2; exit 1 ;; esac
[ $# -le 2 ] || { echo "run-benchmarks: two arguments at most, BUILD_DIR and RUN.h5 (got $#)" >&2; exit 1; }
build=${1:-build}
bin="$build/bench/bench_kernels"
[ -x "$bin" ] || { echo "run-benchmarks: $bin not built (make build)" >&2; exit 1; }
[ $# -lt 2 ] || [ -f "$2" ] || { echo "run-benchmarks: run file '$2' not found" >&2; exit 1; }
source "$(dirname "$0")/common.sh"
machine_line "$build/src/app/dem"
for threads in 1 2; do
  echo "# OMP_NUM_THREADS=$threads, $(date -u +%H:%M:%S) load average $(cut -d' ' -f1-3 /proc/loadavg)"
  OMP_NUM_THREADS=$threads "$bin" --benchmark_min_time=0.5 --benchmark_counters_tabular=true
done
# The contact kernel alone per contact and SIMD level, beside the divider's floor (one thread, one core)
kernel="$build/bench/bench_contact_kernel"
if [ -x "$kernel" ]; then
  echo "# bench_contact_kernel (taskset -c 0), $(date -u +%H:%M:%S) load average $(cut -d' ' -f1-3 /proc/loadavg)"
  taskset -c 0 "$kernel" --benchmark_min_time=0.5 --benchmark_counters_tabular=true
fi
if [ $# -ge 2 ]; then
  "$(dirname "$0")/liggghts/compare.sh" "$2" --build "$build"
fi
