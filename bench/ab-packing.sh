#!/usr/bin/env bash
# A/B timing of two bench_packing binaries (e.g. the previous commit's and this one's) on one packing,
# alternated so that the machine's drift hits both alike; prints every run and the lowest of each.
# Usage: bench/ab-packing.sh OLD_BENCH NEW_BENCH PACKING_DIR [--reps R] [--steps S] [--threads "1 2"]
#                            [--scene table1.yaml|matched.yaml]   (Table 1's law, default, or LIGGGHTS')
#   PACKING_DIR: a folder written by bench/liggghts/convert.py (table1.yaml and packing.data; compare.sh --out DIR
#   also writes matched.yaml there), e.g.
#     /usr/bin/python3 bench/liggghts/convert.py RUN.h5 /tmp/pk --steps 300
#   Build OLD_BENCH from the previous commit in a worktree (cmake --build DIR --target bench_packing).
set -euo pipefail
usage() { sed -n 2,9p "$0" | sed 's/^# \{0,1\}//'; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
[ $# -ge 3 ] || { usage >&2; exit 1; }
old=$1; new=$2; dir=$3; shift 3
reps=6; steps=300; threads="1"; scene=table1.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) reps=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "ab-packing: unknown option '$1' (expected --reps R, --steps S, --threads \"T ...\" or --scene FILE)" >&2; exit 1 ;;
  esac
done
case "$reps" in ''|*[!0-9]*|0) echo "ab-packing: --reps '$reps': expected a positive integer" >&2; exit 1 ;; esac
case "$steps" in ''|*[!0-9]*|0) echo "ab-packing: --steps '$steps': expected a positive integer" >&2; exit 1 ;; esac
source "$(dirname "$0")/common.sh"
check_packing_inputs ab-packing "$old" "$new" "$dir" "$scene"
old=$(realpath "$old"); new=$(realpath "$new")
machine_line
cd "$dir"
declare -A all best
for r in $(seq "$reps"); do
  for t in $threads; do
    for label in old new; do
      bin=$old; [ "$label" = new ] && bin=$new
      log=$("$bin" "$scene" packing.data --steps "$steps" --threads "$t") ||
        { echo "ab-packing: the $label binary failed ($t thread(s), repetition $r)" >&2; exit 1; }
      ns=$(awk '/^ns_per_particle_step = / {print $3}' <<<"$log")
      [ -n "$ns" ] || { echo "ab-packing: the $label binary printed no ns_per_particle_step" >&2; exit 1; }
      [ "$r" = 1 ] && echo "# $label, $t thread(s): SIMD level in use $(awk '/^simd_level = / {print $3}' <<<"$log")"
      key="$label t=$t"
      all[$key]="${all[$key]:-} $ns"
      if [ -z "${best[$key]:-}" ] || awk -v a="$ns" -v b="${best[$key]}" 'BEGIN {exit !(a < b)}'; then best[$key]=$ns; fi
    done
  done
done
for t in $threads; do
  for label in old new; do echo "$label, $t thread(s): ns per particle-step${all[$label t=$t]}  (lowest ${best[$label t=$t]})"; done
  awk -v a="${best[old t=$t]}" -v b="${best[new t=$t]}" -v t="$t" 'BEGIN {printf "old/new, %s thread(s), lowest against lowest: %.3fx\n", t, a / b}'
done
