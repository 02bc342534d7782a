#!/usr/bin/env bash
# SIGTERM in the middle of a feeding run: dem stops at its next settling check with exit code 143, marks the
# unfinished run file (run.h5.part: nothing is at run.h5 until the run is finished) "interrupted", keeps the
# last checkpoint; --resume then gives the same datasets,
# bitwise, as an uninterrupted run (h5diff without tolerance compares values exactly).
set -euo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/sigterm"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
args=(scenes/demo-silo.yaml --threads 1 --quiet --set container.diameter=0.012 --set feeding.particles=400
      --set feeding.batches=4)
"$dem" run "${args[@]}" --out "$dir/reference.h5"
cp "$dir/reference.h5" "$dir/run.h5"  # an older finished result at the path: the new run must remove it at once
"$dem" run "${args[@]}" --out "$dir/run.h5" & pid=$!
for _ in $(seq 1 600); do [ -f "$dir/run.h5.ckpt" ] && break; sleep 0.05; done
[ -f "$dir/run.h5.ckpt" ] || { echo "no checkpoint appeared"; kill $pid; exit 1; }
kill -TERM $pid
set +e; wait $pid; rc=$?; set -e
if [ $rc -eq 0 ]; then echo "the run finished before SIGTERM arrived: nothing was tested"; exit 1; fi
[ $rc -eq 143 ] || { echo "exit code $rc after SIGTERM, expected 143"; exit 1; }
[ ! -e "$dir/run.h5" ] || { echo "an interrupted run left a file at its final path"; exit 1; }
status=$(/usr/bin/python3 -c 'import h5py, sys; v = h5py.File(sys.argv[1]).attrs["status"]; print(v.decode() if isinstance(v, bytes) else v)' "$dir/run.h5.part")
[ "$status" = interrupted ] || { echo "status '$status' after SIGTERM, expected interrupted"; exit 1; }
[ -f "$dir/run.h5.ckpt" ] || { echo "the checkpoint was not kept"; exit 1; }
"$dem" run "${args[@]}" --out "$dir/run.h5" --resume
for group in /batches /particles /contacts /profile /statistics; do
  h5diff "$dir/reference.h5" "$dir/run.h5" "$group" "$group" > "$dir/diff.txt" || {
    echo "resumed run differs from the uninterrupted one in $group"; head "$dir/diff.txt"; exit 1; }
done
[ ! -f "$dir/run.h5.ckpt" ] || { echo "checkpoint left after the resumed run finished"; exit 1; }
[ ! -f "$dir/run.h5.part" ] || { echo "temporary run file left after the resumed run finished"; exit 1; }
# A kill between the final rename and the checkpoint's removal leaves both: --resume must see the finished
# file, do nothing and drop the stale checkpoint (its content is never read, so an empty file stands for it).
touch "$dir/run.h5.ckpt"
loud=(); for a in "${args[@]}"; do [ "$a" = --quiet ] || loud+=("$a"); done
out=$("$dem" run "${loud[@]}" --out "$dir/run.h5" --resume 2>&1)
grep -q "already finished" <<<"$out" || { echo "resume of a finished run with a stale checkpoint: $out"; exit 1; }
[ ! -f "$dir/run.h5.ckpt" ] || { echo "stale checkpoint of a finished run not removed"; exit 1; }
echo "SIGTERM: exit 143, interrupted, resumed bitwise identical"
