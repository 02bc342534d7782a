#!/usr/bin/env bash
# Paired A/B of two `dem` binaries on a whole run (a fill with its settling, as the pipeline runs it): both
# run the same scene at once, one thread each, one per core (taskset), and swap cores in the next round, as
# bench/ab-paired.sh does for the settled step. On a 2-vCPU VM the two cores' speeds differ by up to a third
# at times; running both at once, then swapped, cancels the core and the moment alike. The pipeline runs its
# simulations the same way (one thread each, two at once), so this is the time a case takes there.
# Checks that both binaries wrote the same final packing (h5diff of /particles; a run that changes results
# is not an A/B of speed) and prints each round and old/new = the geometric mean of the rounds' ratios.
# Usage: bench/ab-runs.sh OLD_DEM NEW_DEM SCENE.yaml|RUN.h5 [--rounds R (even, default 2)] [--out DIR]
#   RUN.h5: a finished run file; its resolved scene (attribute scene_yaml, seed included) is run again,
#   e.g. a paper case: results/paper/runs/periodic/seed11.h5. DEM_SIMD and the like pass through.
set -euo pipefail
usage() { sed -n 2,11p "$0" | sed 's/^# \{0,1\}//'; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
[ $# -ge 3 ] || { usage >&2; exit 1; }
old=$(realpath -m "$1"); new=$(realpath -m "$2"); scene=$3; shift 3
rounds=2; out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "ab-runs: unknown option '$1' (expected --rounds R or --out DIR)" >&2; exit 1 ;;
  esac
done
[ "$(nproc)" -ge 2 ] || { echo "ab-runs: needs two cores, this machine has $(nproc)" >&2; exit 1; }
case "$rounds" in ''|*[!0-9]*) echo "ab-runs: --rounds '$rounds': expected a positive even number" >&2; exit 1 ;; esac
[ "$rounds" -ge 2 ] && [ $((rounds % 2)) = 0 ] || { echo "ab-runs: --rounds $rounds: expected a positive even number" >&2; exit 1; }
for bin in "$old" "$new"; do
  [ -x "$bin" ] || { echo "ab-runs: '$bin' is not an executable dem binary" >&2; exit 1; }
done
[ -f "$scene" ] || { echo "ab-runs: scene or run file '$scene' not found" >&2; exit 1; }
if [ -z "$out" ]; then out=$(mktemp -d); trap 'rm -rf "$out"' EXIT; else mkdir -p "$out"; fi
if [[ "$scene" == *.h5 ]]; then
  /usr/bin/python3 - "$scene" "$out/scene.yaml" <<'EOF'
import sys
import h5py
try:
    with h5py.File(sys.argv[1], "r") as f:
        text = f.attrs.get("scene_yaml")
except OSError as error:
    sys.exit(f"ab-runs: cannot read {sys.argv[1]} as HDF5 ({error}); expected a dem run file")
if text is None:
    sys.exit(f"ab-runs: {sys.argv[1]} has no attribute scene_yaml; expected a dem run file")
open(sys.argv[2], "w").write(text if isinstance(text, str) else text.decode())
EOF
  scene=$out/scene.yaml
fi
source "$(dirname "$0")/common.sh"
echo "$(machine_line "$old") (old binary's level; new: $("$new" check "$(dirname "$0")/../study/scenes/cylinder.yaml" 2>/dev/null | awk '/^SIMD level/ {print $3}'))"
seconds() { /usr/bin/python3 -c "import h5py, sys; print(repr(float(h5py.File(sys.argv[1], 'r').attrs['wall_time_s'])))" "$1"; }
ratios=""
for r in $(seq "$rounds"); do
  if [ $((r % 2)) = 1 ]; then core_old=0; core_new=1; else core_old=1; core_new=0; fi
  rm -f "$out/old-$r.h5"* "$out/new-$r.h5"*
  taskset -c $core_old "$old" run "$scene" -o "$out/old-$r.h5" --threads 1 --quiet &
  pid_old=$!
  taskset -c $core_new "$new" run "$scene" -o "$out/new-$r.h5" --threads 1 --quiet &
  pid_new=$!
  wait $pid_old || { echo "ab-runs: the old binary failed (round $r)" >&2; exit 1; }
  wait $pid_new || { echo "ab-runs: the new binary failed (round $r)" >&2; exit 1; }
  h5diff -q "$out/old-$r.h5" "$out/new-$r.h5" /particles ||
    { echo "ab-runs: the two binaries' final packings differ (round $r): not an A/B of speed" >&2; exit 1; }
  a=$(seconds "$out/old-$r.h5"); b=$(seconds "$out/new-$r.h5")
  ratio=$(awk -v a="$a" -v b="$b" 'BEGIN {printf "%.4f", a / b}')
  awk -v r="$r" -v co=$core_old -v cn=$core_new -v a="$a" -v b="$b" -v q="$ratio" 'BEGIN {
    printf "round %d: old on core %d %.1f s, new on core %d %.1f s, old/new %s (the same final packing)\n", r, co, a, cn, b, q }'
  ratios="$ratios $ratio"
done
awk -v r="$ratios" 'BEGIN { n = split(r, a, " "); p = 1; for (i = 1; i <= n; ++i) p *= a[i]
  printf "old/new, 1 thread each, paired: %.3fx over %d rounds\n", p ^ (1 / n), n }'
