#!/usr/bin/env bash
# Side-by-side timing of our engine and LIGGGHTS-PUBLIC 3.8 on one settled packing, at rest, same walls, dt, skin.
#
# Usage: bench/liggghts/compare.sh RUN.h5 [--steps N] [--reps R] [--build DIR] [--out DIR] [--scene-from RUN2.h5]
#                                   [--no-liggghts] [--no-table1] [--sort]
#   RUN.h5   a finished run (or checkpoint) of a packing in a cylinder with a floor, e.g. the base case:
#            build/src/app/dem run study/scenes/cylinder.yaml --out base.h5 --threads 2
#   --steps  timed steps (default 2000); --reps: repetitions of the whole sequence (default 1; the lowest time
#            of each case is reported, every repetition is printed)
#
# Runs, in this order, R times: ours (LIGGGHTS-compatible law) with 1 and 2 threads, LIGGGHTS with 1 and 2 MPI
# ranks, ours with Table 1's law with 1 and 2 threads. Then checks that both codes simulate the same thing
# (floor force within 1 %, the same numbers of pair, floor and cylinder contacts with overlap > 0 after the
# timed steps) and prints ns per particle-step, peak memory, and the ratio ours/LIGGGHTS LAST.
# Needs: liggghts and mpirun (Debian: apt-get install liggghts openmpi-bin), /usr/bin/python3 with h5py,
# numpy and yaml, /usr/bin/time, and bench_packing (built with the benchmarks).
# The machine may be shared: `uptime` is printed before every timed run; compare figures of one invocation only.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# Options passed on to convert.py are arrays, so that a path with spaces stays one argument.
run=""; steps=2000; reps=1; build=build; out=""; scene_from=(); liggghts=1; table1=1; sort=()
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --scene-from) scene_from=(--scene-from "$2"); shift 2 ;;
    --no-liggghts) liggghts=0; shift ;;
    --no-table1) table1=0; shift ;;
    --sort) sort=(--sort); shift ;;
    -h|--help) sed -n 2,18p "$0"; exit 0 ;;
    -*) echo "compare: unknown option '$1' (see --help)" >&2; exit 1 ;;
    *) [ -z "$run" ] || { echo "compare: one run file only, got '$run' and '$1' (see --help)" >&2; exit 1; }
       run=$1; shift ;;
  esac
done
[ -n "$run" ] || { echo "compare: give the run file of a packing (see --help)" >&2; exit 1; }
[ -f "$run" ] || { echo "compare: run file '$run' not found" >&2; exit 1; }
for n in "$steps" "$reps"; do
  case "$n" in ''|*[!0-9]*|0) echo "compare: --steps '$steps', --reps '$reps': expected positive integers" >&2; exit 1 ;; esac
done
bench="$(cd "$build" && pwd)/bench/bench_packing"
[ -x "$bench" ] || { echo "compare: $bench not built (cmake --build $build --target bench_packing)" >&2; exit 1; }
if [ "$liggghts" = 1 ]; then
  command -v liggghts > /dev/null && command -v mpirun > /dev/null ||
    { echo "compare: liggghts or mpirun missing (apt-get install liggghts openmpi-bin), or give --no-liggghts" >&2; exit 1; }
fi
out=${out:-$(mktemp -d /tmp/dem-vs-liggghts.XXXXXX)}
mkdir -p "$out"
/usr/bin/python3 "$here/convert.py" "$run" "$out" --steps "$steps" "${scene_from[@]}" "${sort[@]}"
cd "$out"
results=results.txt
: > "$results"
source "$here/../common.sh"
machine_line "$(dirname "$bench")/../src/app/dem"
ours() {  # label scene threads
  local log="ours-$1-$3.rep$rep.log"
  echo "# $(date -u +%H:%M:%S) load $(cut -d' ' -f1-3 /proc/loadavg): ours $1, $3 thread(s)"
  /usr/bin/time -f "time_maxrss_kb = %M" "$bench" "$2" packing.data --steps "$steps" --threads "$3" > "$log" 2>&1 ||
    { cat "$log"; exit 1; }
  echo "case ours-$1 $3 rep$rep $log load=$(cut -d' ' -f1 /proc/loadavg)" >> "$results"
}
lig() {  # ranks
  local log="liggghts-$1.rep$rep.log"
  echo "# $(date -u +%H:%M:%S) load $(cut -d' ' -f1-3 /proc/loadavg): LIGGGHTS, $1 MPI rank(s)"
  # Each rank's /usr/bin/time line is appended to a file of its own (one write each) and copied into the
  # log afterwards: through mpirun's forwarded stderr the two ranks' lines could interleave mid-line.
  rm -f "$log.time"
  OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --allow-run-as-root --oversubscribe -np "$1" \
    /usr/bin/time -a -o "$log.time" -f "time_maxrss_kb = %M time_cpu_s = %U %S" liggghts -in in.packing \
    -var steps "$steps" -echo none -log none > "$log" 2>&1 || { tail -20 "$log"; exit 1; }
  cat "$log.time" >> "$log" && rm -f "$log.time"
  echo "case liggghts $1 rep$rep $log load=$(cut -d' ' -f1 /proc/loadavg)" >> "$results"
}
if [ "$liggghts" = 1 ]; then  # CPU time of LIGGGHTS' setup (read_data, first neighbour list), not timed by ours
  for ranks in 1 2; do
    setup_log=liggghts-setup-$ranks.log
    rm -f "$setup_log.time"
    OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --allow-run-as-root --oversubscribe -np $ranks \
      /usr/bin/time -a -o "$setup_log.time" -f "time_maxrss_kb = %M time_cpu_s = %U %S" liggghts -in in.packing \
      -var steps 0 -echo none -log none > "$setup_log" 2>&1 || { tail -20 "$setup_log"; exit 1; }
    cat "$setup_log.time" >> "$setup_log" && rm -f "$setup_log.time"
  done
fi
for rep in $(seq 1 "$reps"); do
  ours matched matched.yaml 1
  ours matched matched.yaml 2
  if [ "$liggghts" = 1 ]; then lig 1; lig 2; fi
  if [ "$table1" = 1 ]; then ours table1 table1.yaml 1; ours table1 table1.yaml 2; fi
done
/usr/bin/python3 "$here/report.py" "$results"
echo "# logs and inputs in $out"
