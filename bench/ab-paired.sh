#!/usr/bin/env bash
# Paired one-thread A/B of two bench_packing binaries: both run at the same time, one per core (taskset),
# and swap cores every repetition. On this 2-vCPU machine the two cores' speeds differ by up to 35 % at
# times, and an unpinned one-thread run lands on either, so sequential one-thread timings spread in two
# bands; running both at once on the two cores, then swapped, cancels the core and the moment alike.
# Prints each pair and old/new = sqrt(mean ratio with old on core 0 x mean ratio with old on core 1).
# Usage: bench/ab-paired.sh OLD_BENCH NEW_BENCH PACKING_DIR [--reps R (even, default 6)] [--steps S]
#                           [--scene table1.yaml|matched.yaml]   (see bench/ab-packing.sh for PACKING_DIR)
set -euo pipefail
[ $# -ge 3 ] || { sed -n 2,9p "$0"; exit 1; }
old=$(realpath "$1"); new=$(realpath "$2"); dir=$3; shift 3
reps=6; steps=300; scene=table1.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) reps=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    *) echo "ab-paired: unknown option $1" >&2; exit 1 ;;
  esac
done
[ "$(nproc)" -ge 2 ] || { echo "ab-paired: needs two cores" >&2; exit 1; }
cd "$dir"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ns() { awk '/^ns_per_particle_step/ {print $3}' "$1"; }
ratios0=""; ratios1=""
for r in $(seq "$reps"); do
  if [ $((r % 2)) = 1 ]; then core_old=0; core_new=1; else core_old=1; core_new=0; fi
  taskset -c $core_old "$old" "$scene" packing.data --steps "$steps" --threads 1 > "$out/old" &
  taskset -c $core_new "$new" "$scene" packing.data --steps "$steps" --threads 1 > "$out/new" &
  wait
  a=$(ns "$out/old"); b=$(ns "$out/new")
  ratio=$(awk -v a="$a" -v b="$b" 'BEGIN {printf "%.4f", a / b}')
  echo "old on core $core_old: $a ns, new on core $core_new: $b ns, old/new $ratio"
  if [ $core_old = 0 ]; then ratios0="$ratios0 $ratio"; else ratios1="$ratios1 $ratio"; fi
done
awk -v r0="$ratios0" -v r1="$ratios1" 'BEGIN {
  n0 = split(r0, a, " "); n1 = split(r1, b, " "); s0 = 0; s1 = 0
  for (i = 1; i <= n0; ++i) s0 += a[i]; for (i = 1; i <= n1; ++i) s1 += b[i]
  if (n0 == 0 || n1 == 0) { print "ab-paired: give at least 2 repetitions"; exit 1 }
  printf "old/new, 1 thread, paired: %.3fx (old on core 0: %.3f, on core 1: %.3f)\n", sqrt(s0 / n0 * s1 / n1), s0 / n0, s1 / n1 }'
