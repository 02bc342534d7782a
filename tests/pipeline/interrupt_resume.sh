#!/usr/bin/env bash
# The README's promise for an interrupted pipeline (its section "The study pipeline"): stopped by Ctrl-C (SIGINT to
# Snakemake's process group, as a terminal sends it), a rerun of the same command resumes the unfinished run from
# its last checkpointed batch and leaves the finished one as it was; stopped by SIGHUP (a closed terminal: no
# cleanup), the rerun stops with "LockException" until --unlock is given once, and then resumes the same way.
# The ci profile's periodic box, both seeds, one core (about 20 s).
# It runs in a copy of the pipeline's files, so that its lock (and the --unlock that removes every lock of a
# directory) is its own, not that of another test running Snakemake in the tree.
set -uo pipefail
work="$WORK_DIR/interrupt-resume"
copy="$WORK_DIR/interrupt-resume-tree"
rm -rf "$copy" && mkdir -p "$copy"
cp -r "$SOURCE_DIR/Snakefile" "$SOURCE_DIR/study" "$copy/"
for f in src CMakeLists.txt figures paper scripts; do ln -s "$SOURCE_DIR/$f" "$copy/$f"; done
cd "$copy"
fail=0
no() { echo "interrupt: $*"; fail=1; }
runs="$work/results/ci/runs/periodic"
targets=("$runs/seed11.h5" "$runs/seed12.h5")
smk() { "$SNAKEMAKE" --cores 1 --config profile=ci results_dir="$work/results" build_dir="$BUILD_DIR" "$@" -- "${targets[@]}"; }

# $1: the signal. Starts the two runs on one core and sends the signal to Snakemake's process group once one run
# is finished and the other has checkpointed a batch. Sets `done_run` and `cut_run`.
interrupt() {
  rm -rf "$work" && mkdir -p "$work"
  set -m  # the job gets a process group of its own, and SIGINT is not ignored in it
  smk > "$work/first.log" 2>&1 &
  local pid=$!
  set +m
  done_run="" cut_run=""
  for _ in $(seq 1 1200); do
    for s in 11 12; do
      o=$((23 - s))
      if [ -f "$runs/seed$s.h5" ] && [ -f "$runs/seed$o.h5.ckpt" ]; then done_run="$runs/seed$s.h5" cut_run="$runs/seed$o.h5"; fi
    done
    [ -n "$done_run" ] && break
    sleep 0.05
  done
  kill -"$1" -- -"$pid" 2>/dev/null
  wait "$pid"
  local rc=$?
  [ -n "$done_run" ] || { no "$1: no moment with one run finished and the other checkpointed (rc $rc): $(tail -3 "$work/first.log")"; return 1; }
  [ $rc -ne 0 ] || { no "$1: Snakemake exited 0: the signal came too late, nothing was tested"; return 1; }
  [ -f "$cut_run" ] && { no "$1: the interrupted run $cut_run exists as if finished"; return 1; }
  [ -f "$cut_run.ckpt" ] || { no "$1: the interrupted run's checkpoint $cut_run.ckpt is gone"; return 1; }
  sum=$(sha256sum "$done_run" | cut -d' ' -f1)
  return 0
}

# $1: what was done; checks the rerun's log and files.
resumed() {
  local log="$work/results/ci/logs/runs/periodic/$(basename "${cut_run%.h5}").log"
  [ -f "$cut_run" ] || no "$1: the rerun did not finish $cut_run: $(tail -3 "$work/rerun.log")"
  grep -q "^dem: resuming $cut_run after batch [1-9]" "$log" || no "$1: the interrupted run did not resume from its checkpoint: $(head -2 "$log")"
  [ "$(sha256sum "$done_run" | cut -d' ' -f1)" = "$sum" ] || no "$1: the finished run $done_run was rewritten"
  grep -q "output: $done_run\$" "$work/rerun.log" && no "$1: the rerun ran the finished run $done_run again"
}

if interrupt INT; then
  smk > "$work/rerun.log" 2>&1 || no "INT: the rerun failed: $(tail -3 "$work/rerun.log")"
  resumed INT
fi
if interrupt HUP; then
  smk > "$work/rerun.log" 2>&1 && no "HUP: the rerun ran without --unlock (the README says it stops)"
  grep -q "LockException" "$work/rerun.log" || no "HUP: the rerun did not stop with LockException: $(tail -3 "$work/rerun.log")"
  "$SNAKEMAKE" --unlock --cores 1 --config profile=ci results_dir="$work/results" build_dir="$BUILD_DIR" > "$work/unlock.log" 2>&1 ||
    no "HUP: --unlock failed: $(tail -3 "$work/unlock.log")"
  smk > "$work/rerun.log" 2>&1 || no "HUP: the rerun after --unlock failed: $(tail -3 "$work/rerun.log")"
  resumed HUP
fi
[ $fail -eq 0 ] && echo "interrupt: after Ctrl-C, and after a hang-up and --unlock, the rerun resumes the cut run and keeps the finished one"
exit $fail
