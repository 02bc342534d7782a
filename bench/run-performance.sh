#!/usr/bin/env bash
# Every benchmark of the performance issue (#9) in one command, in the order they build on each other:
#   1. the whole base case end to end (study/scenes/cylinder.yaml, 2 threads): wall time, CPU, peak memory
#   2. smaller fills of the same silo (5,000 in one batch, 20,000 in 4) and an 80,000-particle packing
#      (the base packing with a copy stacked on top, settled for 0.1 s) for the cost against size
#   3. ours against LIGGGHTS on the settled base packing, 1 and 2 threads/ranks, interleaved repetitions,
#      agreement checks, the ratio ours/LIGGGHTS last (bench/liggghts/compare.sh)
#   4. the cost against size, 1 and 2 threads (bench/liggghts/scaling.sh)
#   5. the kernel micro-benchmarks (bench/run-benchmarks.sh) and the memory/arithmetic rates (bench_stream)
#   6. the study pipeline's quick profile end to end from nothing (Snakemake, 2 cores, into OUT/pipeline):
#      its wall time
#   and last a summary: the CPU's SIMD flags and the level in use, the base case's wall time, the ratio
#   ours/LIGGGHTS on 1 and 2 cores, the contact kernel against its divider floor, the quick profile's wall
#   time.
# Usage: bench/run-performance.sh [--build DIR] [--out DIR] [--particles N --batches B] [--steps S] [--reps R]
#                                 [--profile NAME]
#   defaults: build, /tmp/janssen-performance, the base case (45,000 in 9 batches), 1000 steps, 3 repetitions,
#   the quick profile. A smaller --particles (e.g. 5000 --batches 1) and --profile ci check the whole chain in
#   a few minutes. DEM_SIMD (baseline, avx2, avx512) lowers the SIMD level of every run, as everywhere.
# Needs: a Release build with the benchmarks (make build), liggghts and mpirun (apt-get install liggghts
# openmpi-bin), /usr/bin/python3 with h5py, numpy, yaml (all checked before the first run). 9-10 min on the
# 2-core Zen 5 VM of bench/BENCHMARKS.md (2026-12-24), 16-20 min on the Zen 3 VM before it.
# Figures go to OUT/*.log; copy them, with the machine and the load printed in them, into bench/BENCHMARKS.md.
# The summary's figures are also written, last, to OUT/summary.tsv (one "key<TAB>value" a line: the CPU's SIMD
# flags, the level in use, the base case's size and seconds, the profile and its seconds, and ratios_file, the
# LIGGGHTS comparison's bench/liggghts/report.py ratios.tsv); it exists only once every step has finished
# (bench/issue19-avx2.sh reads it).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/.." && pwd)
build=build; out=/tmp/janssen-performance; particles=45000; batches=9; steps=1000; reps=3; profile=quick
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --particles) particles=$2; shift 2 ;;
    --batches) batches=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    -h|--help) sed -n 2,27p "$0"; exit 0 ;;
    *) echo "run-performance: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
done
build=$(cd "$build" && pwd)
dem="$build/src/app/dem"
for exe in "$dem" "$build/bench/bench_packing" "$build/bench/bench_stream" "$build/bench/bench_kernels" \
           "$build/bench/bench_contact_kernel"; do
  [ -x "$exe" ] || { echo "run-performance: $exe not built (make build)" >&2; exit 1; }
done
# Everything checked before the first run: the LIGGGHTS comparison and the pipeline come minutes after the
# base case, and a missing program or a mistyped option found there costs the whole wait.
positive() { case "$2" in ''|*[!0-9]*|0) echo "run-performance: $1 '$2': expected a positive integer" >&2; exit 1 ;; esac; }
positive --particles "$particles"; positive --batches "$batches"; positive --reps "$reps"; positive --steps "$steps"
[ "$steps" -ge 2 ] || { echo "run-performance: --steps $steps: expected at least 2 (the cost against size runs half of them)" >&2; exit 1; }
[ "$batches" -le "$particles" ] || { echo "run-performance: --batches $batches: expected at most --particles ($particles)" >&2; exit 1; }
for program in liggghts mpirun taskset /usr/bin/time; do
  command -v "$program" > /dev/null ||
    { echo "run-performance: $program not found (apt-get install liggghts openmpi-bin util-linux time)" >&2; exit 1; }
done
/usr/bin/python3 -c "import h5py, numpy, yaml" 2> /dev/null ||
  { echo "run-performance: /usr/bin/python3 lacks h5py, numpy or yaml (apt-get install python3-h5py python3-numpy python3-yaml)" >&2; exit 1; }
/usr/bin/python3 -c "import sys, yaml; sys.exit(sys.argv[1] not in yaml.safe_load(open(sys.argv[2]))['profiles'])" \
  "$profile" "$src/study/config.yaml" ||
  { echo "run-performance: --profile '$profile': expected one of study/config.yaml's profiles ($(/usr/bin/python3 -c \
    "import sys, yaml; print(', '.join(yaml.safe_load(open(sys.argv[1]))['profiles']))" "$src/study/config.yaml"))" >&2; exit 1; }
source "$here/common.sh"
mkdir -p "$out"
rm -f "$out/summary.tsv"  # an earlier invocation's: the file says this one finished
scene="$src/study/scenes/cylinder.yaml"
stamp() { echo "# $(date -u +%H:%M:%S) load $(cut -d' ' -f1-3 /proc/loadavg): $*"; }
fill() {  # fill NAME PARTICLES BATCHES THREADS
  stamp "fill $1: $2 particles in $3 batches, $4 thread(s)"
  /usr/bin/time -v "$dem" run "$scene" --set "feeding.particles=$2" --set "feeding.batches=$3" \
    --out "$out/$1.h5" --threads "$4" > "$out/$1.log" 2>&1
  grep -E "finished|Elapsed|User time|Maximum resident" "$out/$1.log"
}

snakemake_program=$(command -v /usr/bin/snakemake || command -v snakemake || true)
[ -n "$snakemake_program" ] || { echo "run-performance: snakemake not found (scripts/install-deps.sh pipeline)" >&2; exit 1; }
simd_flags=$(machine_simd_flags)
# The level every run below uses: what the program picks (DEM_SIMD if set, else the best the CPU has).
simd_level=$("$dem" check "$scene" 2>/dev/null | awk '/^SIMD level/ {print $3}' || true)
[ -n "$simd_level" ] || simd_level="${DEM_SIMD:-best}"
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%d), commit $(git -C "$src" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "# CPU SIMD flags: $simd_flags; DEM_SIMD=${DEM_SIMD:-unset} (level in use: $simd_level); load at start $(cut -d' ' -f1-3 /proc/loadavg)"
fill base "$particles" "$batches" 2
small=$(( particles < 5000 ? particles : 5000 ))
fill fill-small "$small" 1 2
fill fill-medium $(( 4 * small )) 4 2
stamp "stack the base packing to $(( 16 * small )) particles and settle it for 0.1 s"
/usr/bin/python3 "$here/liggghts/convert.py" "$out/base.h5" "$out/stacked" --stack-to $(( 16 * small )) > /dev/null
"$dem" run "$out/stacked/table1-list.yaml" --set time.duration=0.1 --out "$out/stacked.h5" --threads 2 \
  > "$out/stacked.log" 2>&1
tail -2 "$out/stacked.log"

stamp "ours against LIGGGHTS on the settled base packing"
"$here/liggghts/compare.sh" "$out/base.h5" --build "$build" --steps "$steps" --reps "$reps" --out "$out/compare" \
  | tee "$out/compare.log"
stamp "cost against size"
OUT="$out/scaling" "$here/liggghts/scaling.sh" --build "$build" --steps "$(( steps / 2 ))" --reps 2 \
  "$out/fill-small.h5" "$out/fill-medium.h5" "$out/base.h5" "$out/stacked.h5" | tee "$out/scaling.log"
stamp "kernels"
"$here/run-benchmarks.sh" "$build" | tee "$out/kernels.log"
# The contact kernel at the level in use against the floor its square roots and divisions set on the divider
# (bench/bench_contact_kernel.cpp), for the summary. A lower bound, not what sets the time: on a Zen 5's AVX2
# lanes a third fewer roots and divisions saved a tenth of the kernel's time (bench/BENCHMARKS.md, thirteenth
# session).
kernel_line="contact kernel: no lane level in use ($simd_level), no divider floor measured"
case "$simd_level" in avx2) level_arg=1 ;; avx512) level_arg=2 ;; *) level_arg= ;; esac
if [ -n "$level_arg" ]; then
  taskset -c 0 "$build/bench/bench_contact_kernel" --benchmark_filter="BM_LiggghtsLaw/$level_arg\$" \
    --benchmark_format=csv > "$out/kernel-floor.csv" 2>/dev/null
  kernel_line=$(awk -F, -v level="$simd_level" '
    NR == 1 { for (i = 1; i <= NF; ++i) { gsub(/"/, "", $i); col[$i] = i } }
    NR == 2 { t = $col["ns_per_contact"] * 1e9; f = $col["divider_floor_ns_per_contact"]
              printf "contact kernel at %s, LIGGGHTS'"'"' law, one core: %.2f ns per contact; its square roots and divisions alone (the divider floor) %.2f ns, %.0f %% of it\n", level, t, f, 100 * f / t }' \
    "$out/kernel-floor.csv")
fi
stamp "memory bandwidth and arithmetic rate"
"$build/bench/bench_stream" 256 | tee "$out/stream.log"

stamp "the study pipeline, profile $profile, from nothing, 2 cores"
rm -rf "$out/pipeline"
pipeline_start=$(date +%s.%N)
( cd "$src" && "$snakemake_program" --cores 2 --config profile="$profile" results_dir="$out/pipeline" \
    build_dir="$build" ) > "$out/pipeline.log" 2>&1 || { tail -30 "$out/pipeline.log"; exit 1; }
pipeline_s=$(awk -v a="$pipeline_start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.0f", b - a}')
ls "$out/pipeline/$profile/paper/paper.pdf" > /dev/null  # the pipeline's last product

echo
echo "# summary ($(date -u '+%Y-%m-%d %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg); CPU SIMD flags: $simd_flags;"
echo "#          SIMD level in use: $simd_level)"
echo "base case end to end ($particles particles in $batches batches, 2 threads): $(minsec "$(elapsed_s "$out/base.log")")"
grep -E '^ratio ours/LIGGGHTS' "$out/compare.log" || echo "ratio ours/LIGGGHTS: not in $out/compare.log"
echo "$kernel_line"
echo "study pipeline, profile $profile, end to end on 2 cores: $(minsec "$pipeline_s")"
{ printf 'key\tvalue\n'
  printf 'date\t%s\n' "$(date -u '+%Y-%m-%d %H:%M UTC')"
  printf 'cpu_simd_flags\t%s\n' "$simd_flags"
  printf 'dem_simd\t%s\n' "${DEM_SIMD:-unset}"
  printf 'simd_level\t%s\n' "$simd_level"
  printf 'base_particles\t%s\nbase_batches\t%s\n' "$particles" "$batches"
  printf 'base_case_s\t%s\n' "$(elapsed_s "$out/base.log")"
  printf 'profile\t%s\nprofile_s\t%s\n' "$profile" "$pipeline_s"
  printf 'ratios_file\t%s\n' "$out/compare/ratios.tsv"
} > "$out/summary.tsv.tmp" && mv "$out/summary.tsv.tmp" "$out/summary.tsv"
echo "# all figures in $out (the summary's also in $out/summary.tsv)"
