#!/usr/bin/env bash
# The whole feeding fill, end to end, by phase (project issue 19; bench/BENCHMARKS.md "The whole fill").
#   bench/fill-profile.sh [--build DIR] [--threads N] [--no-perf] [--checks CHECKS.csv] [--set key=value ...]
# Runs bench/fill_profile (the engine's own run loop, run_feeding, with CPU timers at each protocol phase)
# on the study's cylinder scene at a small size: D = 12 d (0.024 m), 7776 spheres in 9 batches, the paper's
# settling criterion; any --set overrides those. Under `perf record` (sampling, 499 Hz, self time per symbol)
# it also splits the steps into pair loop, neighbour rebuilds, integration, energy checks and overlap/blow-up
# checks by grouping the engine's symbols (the table below). Without perf (or with --no-perf) only the
# timed phases are printed. Writes its run file and perf data in a temporary folder, removed at the end;
# --checks keeps every settling check (batch, time, energy, floor force, weight) in CHECKS.csv.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
threads=1
use_perf=1
checks=()
sets=(--set container.diameter=0.024 --set feeding.particles=7776 --set feeding.batches=9)
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --no-perf) use_perf=0; shift ;;
    --checks) checks=(--checks "$(realpath -m "$2")"); shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h|--help) sed -n 2,10p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fill-profile.sh: unknown argument '$1' (expected --build DIR, --threads N, --no-perf, --checks CSV, --set k=v)" >&2; exit 2 ;;
  esac
done
exe=$build/bench/fill_profile
[ -x "$exe" ] || { echo "fill-profile.sh: $exe not found: cmake --build $build --target fill_profile" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/common.sh"
machine_line "$build/src/app/dem"
cmd=("$exe" "$root/study/scenes/cylinder.yaml" "${sets[@]}" --threads "$threads" --out "$work/run.h5" "${checks[@]}")
if [ "$use_perf" = 1 ] && command -v perf >/dev/null && perf record -q -o "$work/probe.data" -- true 2>/dev/null; then
  perf record -q -F 499 -o "$work/perf.data" -- "${cmd[@]}" | tee "$work/phases.txt"
  total=$(awk '$1 == "total" {print $3}' "$work/phases.txt")
  perf report -i "$work/perf.data" --no-children --sort symbol --stdio -q 2>/dev/null |
    /usr/bin/python3 "$root/bench/fill_profile_symbols.py" "$total"
else
  echo "# (perf not available or not permitted: no split of the steps; apt-get install linux-perf, run as root or with kernel.perf_event_paranoid <= 1)"
  "${cmd[@]}"
fi
