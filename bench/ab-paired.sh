#!/usr/bin/env bash
# Paired one-thread A/B of two bench_packing binaries: both run at the same time, one per core (taskset),
# and swap cores every repetition. On this 2-vCPU machine the two cores' speeds differ by up to 35 % at
# times, and an unpinned one-thread run lands on either, so sequential one-thread timings spread in two
# bands; running both at once on the two cores, then swapped, cancels the core and the moment alike.
# Prints each pair and old/new = sqrt(mean ratio with old on core 0 x mean ratio with old on core 1).
# Usage: bench/ab-paired.sh OLD_BENCH NEW_BENCH PACKING_DIR [--reps R (even, default 6)] [--steps S]
#                           [--scene table1.yaml|matched.yaml]   (see bench/ab-packing.sh for PACKING_DIR)
set -euo pipefail
usage() { sed -n 2,8p "$0" | sed 's/^# \{0,1\}//'; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
[ $# -ge 3 ] || { usage >&2; exit 1; }
old=$1; new=$2; dir=$3; shift 3
reps=6; steps=300; scene=table1.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) reps=${2:-}; shift 2 || shift ;;
    --steps) steps=${2:-}; shift 2 || shift ;;
    --scene) scene=${2:-}; shift 2 || shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "ab-paired: unknown option '$1' (expected --reps R, --steps S or --scene FILE)" >&2; exit 1 ;;
  esac
done
# Each orientation (old on core 0, old on core 1) needs as many pairs as the other, or the mean of one is
# taken over fewer moments than the other's.
case "$reps" in ''|*[!0-9]*) reps_ok=0 ;; *) reps_ok=$(( reps >= 2 && reps % 2 == 0 )) ;; esac
[ "$reps_ok" = 1 ] || { echo "ab-paired: --reps '$reps': expected a positive even number" >&2; exit 1; }
case "$steps" in ''|*[!0-9]*|0) echo "ab-paired: --steps '$steps': expected a positive integer" >&2; exit 1 ;; esac
source "$(dirname "$0")/common.sh"
check_packing_inputs ab-paired "$old" "$new" "$dir" "$scene"
[ "$(nproc)" -ge 2 ] || { echo "ab-paired: needs two cores, this machine has $(nproc)" >&2; exit 1; }
command -v taskset > /dev/null || { echo "ab-paired: taskset not found (apt-get install util-linux)" >&2; exit 1; }
old=$(realpath "$old"); new=$(realpath "$new")
machine_line
cd "$dir"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ns() {  # the run's ns per particle-step, or an error naming the binary
  local v
  v=$(awk '/^ns_per_particle_step = / {print $3}' "$out/$1")
  [ -n "$v" ] || { echo "ab-paired: the $1 binary printed no ns_per_particle_step; its output:" >&2; tail -5 "$out/$1" >&2; exit 1; }
  echo "$v"
}
ratios0=""; ratios1=""
for r in $(seq "$reps"); do
  if [ $((r % 2)) = 1 ]; then core_old=0; core_new=1; else core_old=1; core_new=0; fi
  taskset -c $core_old "$old" "$scene" packing.data --steps "$steps" --threads 1 > "$out/old" 2>&1 &
  pid_old=$!
  taskset -c $core_new "$new" "$scene" packing.data --steps "$steps" --threads 1 > "$out/new" 2>&1 &
  pid_new=$!
  # Each binary's exit status (a plain `wait` returns 0 whatever they did).
  status_old=0; status_new=0
  wait $pid_old || status_old=$?
  wait $pid_new || status_new=$?
  for label in old new; do
    status=$status_old; [ $label = new ] && status=$status_new
    [ "$status" = 0 ] || { echo "ab-paired: the $label binary failed (exit $status, repetition $r):" >&2; tail -5 "$out/$label" >&2; exit 1; }
  done
  a=$(ns old); b=$(ns new)
  if [ "$r" = 1 ]; then
    echo "# SIMD level in use: old $(awk '/^simd_level = / {print $3}' "$out/old"), new $(awk '/^simd_level = / {print $3}' "$out/new")" \
         "(a build without the line prints nothing); $scene, $steps steps, 1 thread each"
  fi
  ratio=$(awk -v a="$a" -v b="$b" 'BEGIN {printf "%.4f", a / b}')
  echo "old on core $core_old: $a ns, new on core $core_new: $b ns, old/new $ratio"
  if [ $core_old = 0 ]; then ratios0="$ratios0 $ratio"; else ratios1="$ratios1 $ratio"; fi
done
awk -v r0="$ratios0" -v r1="$ratios1" 'BEGIN {
  n0 = split(r0, a, " "); n1 = split(r1, b, " "); s0 = 0; s1 = 0
  for (i = 1; i <= n0; ++i) s0 += a[i]; for (i = 1; i <= n1; ++i) s1 += b[i]
  printf "old/new, 1 thread, paired: %.3fx (old on core 0: %.3f, on core 1: %.3f)\n", sqrt(s0 / n0 * s1 / n1), s0 / n0, s1 / n1 }'
