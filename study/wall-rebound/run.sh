#!/usr/bin/env bash
# The wall-rebound experiments of docs/physics.md §5.8: a D = 3 d cylinder (study/scenes/cylinder.yaml with
# container.diameter = 6 mm) filled with 450 spheres, one run per variant of variants.tsv and seed, each
# through bench/wall_trace (the engine's run loop with a read-only observer: the run file is `dem run`'s).
#   study/wall-rebound/run.sh BUILD_DIR OUT_DIR [SEEDS...]     (default seeds 1 2 3; ~1 min on one core)
# then  /usr/bin/python3 study/wall-rebound/summarise.py OUT_DIR
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR OUT_DIR [SEEDS...]}
out=${2:?usage: run.sh BUILD_DIR OUT_DIR [SEEDS...]}
shift 2
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/../scenes/cylinder.yaml
common=(container.diameter=0.006 feeding.particles=450)
mkdir -p "$out"
while IFS=$'\t' read -r name overrides; do
  case $name in ''|'#'*) continue ;; esac
  for seed in "${seeds[@]}"; do
    args=()
    for kv in "${common[@]}" seed=$seed; do args+=(--set "$kv"); done
    if [ "$overrides" != - ]; then for kv in $overrides; do args+=(--set "$kv"); done; fi
    echo "$name seed $seed: ${args[*]}" >&2
    OMP_NUM_THREADS=1 "$build/bench/wall_trace" "$scene" "${args[@]}" --out "$out/$name-s$seed.h5" --csv "$out/$name-s$seed.csv"
  done
done < "$here/variants.tsv"
