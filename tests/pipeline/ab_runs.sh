#!/usr/bin/env bash
# bench/ab-runs.sh, the paired whole-run A/B: two copies of the same dem binary on a small run file's own
# scene must give a ratio and the same final packing; a "new" binary whose runs use another seed (so another
# packing) must be refused, since a comparison of speed between different results compares nothing; an odd
# number of rounds (the cores would not be swapped evenly) must be refused too.
set -uo pipefail
cd "$SOURCE_DIR"
if [ "$(nproc)" -lt 2 ]; then echo "ab_runs: needs two cores, this machine has $(nproc)"; exit 77; fi
dir="$WORK_DIR/ab-runs"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
"$dem" run scenes/demo-silo.yaml --threads 1 --quiet --set container.diameter=0.012 --set feeding.particles=300 \
  --set feeding.batches=2 --out "$dir/small.h5" || exit 1
fail=0
out=$(bench/ab-runs.sh "$dem" "$dem" "$dir/small.h5" 2>&1); rc=$?
echo "$out"
if [ $rc -ne 0 ] || ! grep -Eq '^old/new, 1 thread each, paired: [0-9]+\.[0-9]+x over 2 rounds$' <<<"$out" ||
   [ "$(grep -c 'the same final packing' <<<"$out")" -ne 2 ]; then
  echo "FAIL: the same binary twice should give two rounds and a ratio (exit $rc)"; fail=1
fi
printf '#!/bin/sh\nexec "%s" "$@" --set seed=4242\n' "$dem" > "$dir/other-seed-dem"
chmod +x "$dir/other-seed-dem"
out=$(bench/ab-runs.sh "$dem" "$dir/other-seed-dem" "$dir/small.h5" 2>&1); rc=$?
echo "$out"
if [ $rc -eq 0 ] || ! grep -q "final packings differ" <<<"$out"; then
  echo "FAIL: runs with another seed (another packing) must be refused (exit $rc)"; fail=1
fi
out=$(bench/ab-runs.sh "$dem" "$dem" "$dir/small.h5" --rounds 3 2>&1); rc=$?
echo "$out"
if [ $rc -eq 0 ] || ! grep -q -- "--rounds 3: expected a positive even number" <<<"$out"; then
  echo "FAIL: an odd number of rounds must be refused (exit $rc)"; fail=1
fi
exit $fail
