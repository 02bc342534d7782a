#!/usr/bin/env bash
# SIGKILL and SIGTERM at several points of a feeding run, in a loop: each interrupted run, resumed with
# --resume (and killed again once during the resume), must end bitwise identical to an uninterrupted run.
# The kill times are spread over the run (fixed list, so the test is repeatable in intent; where exactly
# the signal lands depends on the machine's speed, which is the point).
set -uo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/kill-loop"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
args=(scenes/demo-silo.yaml --threads 1 --quiet --set container.diameter=0.012 --set feeding.particles=500
      --set feeding.batches=5)
"$dem" run "${args[@]}" --out "$dir/reference.h5" || exit 1
fail=0
trial=0
for delays in "0.3 0.0" "1.0 0.5" "2.0 0.0" "0.6 1.2"; do
  trial=$((trial + 1))
  read -r first second <<<"$delays"
  signal=KILL; [ $((trial % 2)) -eq 0 ] && signal=TERM
  run="$dir/run$trial.h5"
  "$dem" run "${args[@]}" --out "$run" & pid=$!
  sleep "$first"; kill -$signal $pid 2>/dev/null; wait $pid 2>/dev/null
  if [ "$second" != 0.0 ]; then  # kill the resume too
    "$dem" run "${args[@]}" --out "$run" --resume & pid=$!
    sleep "$second"; kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
  fi
  "$dem" run "${args[@]}" --out "$run" --resume || { echo "trial $trial: resume failed"; fail=1; continue; }
  for group in /batches /particles /contacts /profile /statistics; do
    if ! h5diff "$dir/reference.h5" "$run" "$group" "$group" > /dev/null 2>&1; then
      echo "trial $trial ($signal after ${first}s, then ${second}s): $group differs from the uninterrupted run"; fail=1
    fi
  done
done
[ $fail -eq 0 ] && echo "kill loop: $trial interrupted runs resumed bitwise identical"
exit $fail
