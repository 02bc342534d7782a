#!/usr/bin/env bash
# Runs the engine's micro-benchmarks with 1 and 2 threads and prints their figures.
# Usage: bench/run-benchmarks.sh [BUILD_DIR]   (default build). Copy the figures into bench/BENCHMARKS.md.
set -euo pipefail
build=${1:-build}
bin="$build/bench/bench_kernels"
[ -x "$bin" ] || { echo "run-benchmarks: $bin not built (make build)" >&2; exit 1; }
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%d)"
for threads in 1 2; do
  echo "# OMP_NUM_THREADS=$threads"
  OMP_NUM_THREADS=$threads "$bin" --benchmark_min_time=0.5 --benchmark_counters_tabular=true
done
