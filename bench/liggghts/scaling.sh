#!/usr/bin/env bash
# Cost against size: our engine (Table 1's law) on settled packings of several sizes, 1 and 2 threads.
# Usage: bench/liggghts/scaling.sh [--steps N] [--build DIR] [--reps R] [--sort] RUN1.h5 [RUN2.h5 ...]
#   --sort: the packings in spatial order (convert.py --sort) instead of the runs' insertion order
#   each RUN is a finished run or checkpoint of a packing in a cylinder with a floor (for a checkpoint set
#   SCENE_FROM=run-file-with-the-scene); prints ns per particle-step (wall and CPU), contacts and listed pairs
#   per particle and the rebuilds in the timed steps. Packings are written to $OUT (default a temporary folder).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
steps=1000; build=build; reps=1; runs=(); sort=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --sort) sort=--sort; shift ;;
    -h|--help) sed -n 2,7p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "scaling: unknown option '$1' (expected --steps N, --build DIR, --reps R, --sort; see --help)" >&2; exit 1 ;;
    *) runs+=("$1"); shift ;;
  esac
done
[ ${#runs[@]} -gt 0 ] || { echo "scaling: give one run file or more (see --help)" >&2; exit 1; }
for run in "${runs[@]}"; do [ -f "$run" ] || { echo "scaling: run file '$run' not found" >&2; exit 1; }; done
for n in "$steps" "$reps"; do
  case "$n" in ''|*[!0-9]*|0) echo "scaling: --steps '$steps', --reps '$reps': expected positive integers" >&2; exit 1 ;; esac
done
[ -d "$build" ] || { echo "scaling: build folder '$build' not found (--build DIR)" >&2; exit 1; }
bench="$(cd "$build" && pwd)/bench/bench_packing"
[ -x "$bench" ] || { echo "scaling: $bench not built (cmake --build $build --target bench_packing)" >&2; exit 1; }
out=${OUT:-$(mktemp -d /tmp/dem-scaling.XXXXXX)}
source "$here/../common.sh"
machine_line "$(dirname "$bench")/../src/app/dem"
printf "%-28s %8s %7s %9s %9s %8s %8s %8s\n" packing N threads wall_ns cpu_ns contacts pairs rebuilds
for run in "${runs[@]}"; do
  dir="$out/$(basename "$run" .h5)"
  /usr/bin/python3 "$here/convert.py" "$run" "$dir" --steps "$steps" $sort ${SCENE_FROM:+--scene-from "$SCENE_FROM"} > /dev/null
  for rep in $(seq 1 "$reps"); do
    for threads in 1 2; do
      load=$(cut -d' ' -f1 /proc/loadavg)
      "$bench" "$dir/table1.yaml" "$dir/packing.data" --steps "$steps" --threads "$threads" > "$dir/t$threads.rep$rep.log"
      v() { grep "^$1 = " "$dir/t$threads.rep$rep.log" | cut -d' ' -f3; }
      printf "%-28s %8s %7s %9s %9s %8s %8s %8s  load %s\n" "$(basename "$run")" "$(v particles)" "$threads" \
        "$(v ns_per_particle_step)" "$(v cpu_ns_per_particle_step)" "$(v contacts_per_particle)" \
        "$(v listed_pairs_per_particle)" "$(v rebuilds)" "$load"
    done
  done
done
