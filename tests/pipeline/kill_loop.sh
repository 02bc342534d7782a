#!/usr/bin/env bash
# SIGKILL and SIGTERM at several points of a feeding run, in a loop: each interrupted run, resumed with
# --resume (and killed again once during the resume), must end bitwise identical to an uninterrupted run.
# The signals go at checkpoints (the k-th checkpoint of the run, or of its resume, is in place: each one is a
# new file renamed into place, so its inode changes), a little after them, in the middle of the next batch. Fixed
# delays in seconds used to fall after the end of the run on an idle machine, and those trials resumed a
# finished run: they tested nothing. Here every first signal must interrupt the run (5 batches; the last
# signal goes after the 4th checkpoint); each interrupted run must leave nothing at the run file's path, and
# SIGTERM must exit 143 with the unfinished file marked "interrupted".
set -uo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/kill-loop"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
args=(scenes/demo-silo.yaml --threads 1 --quiet --set container.diameter=0.012 --set feeding.particles=500
      --set feeding.batches=5)
"$dem" run "${args[@]}" --out "$dir/reference.h5" || exit 1
status_of() {
  /usr/bin/python3 -c 'import h5py, sys; v = h5py.File(sys.argv[1]).attrs["status"]; print(v.decode() if isinstance(v, bytes) else v)' "$1" 2>/dev/null
}
# Returns once the COUNT-th new checkpoint of RUN is in place while PID runs (1 if PID ends before that), then
# waits 20 ms more. Usage: after_checkpoints PID RUN COUNT
after_checkpoints() {
  local n=0 last ino
  last=$(stat -c %i "$2.ckpt" 2>/dev/null) || last=""
  while kill -0 "$1" 2>/dev/null; do
    ino=$(stat -c %i "$2.ckpt" 2>/dev/null) || ino=""
    if [ -n "$ino" ] && [ "$ino" != "$last" ]; then
      n=$((n + 1)); last=$ino
      [ $n -ge "$3" ] && { sleep 0.02; return 0; }
    fi
    sleep 0.005
  done
  return 1
}
fail=0
trial=0
interrupted=0
# SIGNAL AFTER-CHECKPOINTS [RESUME-KILLED-AFTER-CHECKPOINTS]
for plan in "KILL 1 0" "TERM 2 1" "KILL 3 0" "TERM 4 0" "KILL 1 2"; do
  trial=$((trial + 1))
  read -r signal first second <<<"$plan"
  run="$dir/run$trial.h5"
  "$dem" run "${args[@]}" --out "$run" & pid=$!
  after_checkpoints $pid "$run" "$first"
  kill -$signal $pid 2>/dev/null; wait $pid 2>/dev/null; rc=$?
  if [ $rc -eq 0 ]; then
    echo "trial $trial: the run ended before $signal after checkpoint $first: not interrupted"; fail=1
  else
    interrupted=$((interrupted + 1))
    [ ! -e "$run" ] || { echo "trial $trial: the run killed by $signal left a file at its final path"; fail=1; }
    if [ $signal = TERM ]; then
      [ $rc -eq 143 ] || { echo "trial $trial: exit code $rc after SIGTERM, expected 143"; fail=1; }
      [ "$(status_of "$run.part")" = interrupted ] ||
        { echo "trial $trial: status '$(status_of "$run.part")' after SIGTERM, expected interrupted"; fail=1; }
    fi
  fi
  if [ "$second" != 0 ]; then  # kill the resume too
    "$dem" run "${args[@]}" --out "$run" --resume & pid=$!
    after_checkpoints $pid "$run" "$second" || { echo "trial $trial: the resume ended before its kill"; fail=1; }
    kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
    [ ! -e "$run" ] || { echo "trial $trial: the killed resume left a file at its final path"; fail=1; }
  fi
  "$dem" run "${args[@]}" --out "$run" --resume || { echo "trial $trial: resume failed"; fail=1; continue; }
  [ ! -e "$run.ckpt" ] && [ ! -e "$run.part" ] ||
    { echo "trial $trial: checkpoint or temporary run file left after the resumed run finished"; fail=1; }
  # Every dataset, and the root attributes but the documented per-run ones (wall_time_s, threads, version).
  if ! h5diff --exclude-attribute / "$dir/reference.h5" "$run" > /dev/null 2>&1; then
    echo "trial $trial ($signal after checkpoint $first, resume killed after $second): the datasets differ from the uninterrupted run"
    fail=1
  fi
  for attribute in steps seed scene_yaml status; do
    a=$(/usr/bin/python3 -c 'import h5py, sys; print(h5py.File(sys.argv[1]).attrs[sys.argv[2]])' "$dir/reference.h5" $attribute)
    b=$(/usr/bin/python3 -c 'import h5py, sys; print(h5py.File(sys.argv[1]).attrs[sys.argv[2]])' "$run" $attribute)
    [ "$a" = "$b" ] || { echo "trial $trial: root attribute $attribute differs from the uninterrupted run"; fail=1; }
  done
done
[ $fail -eq 0 ] && echo "kill loop: $interrupted interrupted runs, each resumed bitwise identical"
exit $fail
