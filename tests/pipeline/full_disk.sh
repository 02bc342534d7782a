#!/usr/bin/env bash
# A full disk (simulated with a file-size limit: writes past it fail with EFBIG, as on a full disk) and an
# unwritable path: dem exits 1 (janssen-fit 4) with a message that says what happened, and leaves nothing that
# looks finished: no file at the run file's path, no half-written checkpoint, description or case file. A
# finished run whose ParaView description cannot be written still succeeds.
set -uo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/full-disk"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
args=(scenes/demo-silo.yaml --threads 1 --quiet --set container.diameter=0.012 --set feeding.particles=300
      --set feeding.batches=2)
fail=0
out=$( (ulimit -f 60; trap '' XFSZ; "$dem" run "${args[@]}" --out "$dir/run.h5") 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "full disk: exit code $rc, expected 1: $out"; fail=1; }
grep -q "cannot write" <<<"$out" || { echo "full disk: message does not say the write failed: $out"; fail=1; }
ls "$dir"/*.tmp > /dev/null 2>&1 && { echo "full disk: a temporary file was left: $(ls "$dir")"; fail=1; }
# The run file is written as run.h5.part and renamed only once finished: a failed run leaves no run.h5.
[ ! -e "$dir/run.h5" ] || { echo "full disk: a file was left at the run file's final path"; fail=1; }
status=$(/usr/bin/python3 -c 'import h5py, sys
try:
    v = h5py.File(sys.argv[1]).attrs["status"]; print(v.decode() if isinstance(v, bytes) else v)
except Exception:
    print("unreadable")' "$dir/run.h5.part" 2>/dev/null)
[ "$status" != finished ] || { echo "full disk: the temporary run file says finished"; fail=1; }
out=$("$dem" run "${args[@]}" --out "$dir/no/such/directory/run.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "unwritable path: exit code $rc, expected 1"; fail=1; }
grep -q "cannot create file $dir/no/such/directory/run.h5" <<<"$out" || { echo "unwritable path: message: $out"; fail=1; }

# The ParaView description is written after the run is finished and in place (its checkpoint removed): if it
# cannot be written, the run must still succeed (exit 0, a warning), or Snakemake would delete the finished run
# as the output of a failed job and start it again from the beginning. Unwritable here: a directory stands where
# RUN.xdmf.tmp (the write) or RUN.xdmf (the rename) goes.
for blocked in xdmf-tmp:blocked.xdmf.tmp xdmf:blocked.xdmf; do
  what=${blocked%%:*}; rm -rf "$dir/blocked"*; mkdir -p "$dir/${blocked#*:}/sub"
  out=$("$dem" run "${args[@]}" --out "$dir/blocked.h5" 2>&1); rc=$?
  [ $rc -eq 0 ] || { echo "$what blocked: exit code $rc, expected 0 (the run is finished): $out"; fail=1; }
  grep -q "is finished, but its ParaView description was not written" <<<"$out" ||
    { echo "$what blocked: no warning naming the unwritten description: $out"; fail=1; }
  [ -f "$dir/blocked.h5" ] && [ ! -e "$dir/blocked.h5.ckpt" ] ||
    { echo "$what blocked: the finished run is not in place: $(ls "$dir")"; fail=1; }
done
rm -rf "$dir/blocked"*
# dem xdmf on a full disk: exit 1 with the reason, the older description kept, no RUN.xdmf.tmp left behind.
"$dem" run tests/scenes/v4_static_overlap.yaml --threads 1 --quiet --out "$dir/rest.h5" || fail=1
echo older > "$dir/rest.xdmf"
out=$( (ulimit -f 0; trap '' XFSZ; "$dem" xdmf "$dir/rest.h5") 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "dem xdmf on a full disk: exit code $rc, expected 1: $out"; fail=1; }
grep -q "cannot write $dir/rest.xdmf.tmp" <<<"$out" || { echo "dem xdmf on a full disk: message: $out"; fail=1; }
[ ! -e "$dir/rest.xdmf.tmp" ] || { echo "dem xdmf on a full disk left rest.xdmf.tmp"; fail=1; }
[ "$(cat "$dir/rest.xdmf")" = older ] || { echo "dem xdmf on a full disk replaced the older rest.xdmf"; fail=1; }
# --out naming a directory that is not empty: a clear error and exit 1 (not an abort), the directory kept.
mkdir -p "$dir/taken.h5/sub"
out=$("$dem" run "${args[@]}" --out "$dir/taken.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "--out a directory: exit code $rc, expected 1: $out"; fail=1; }
grep -q "^dem: error: .*taken.h5" <<<"$out" || { echo "--out a directory: message: $out"; fail=1; }
[ -d "$dir/taken.h5/sub" ] || { echo "--out a directory: the directory was removed"; fail=1; }
# janssen-fit on a full disk: exit 4 with the reason, and no truncated case file under its final name (an older
# one is kept), no NAME.json.part. Two repeats of 5 batches, profiles in slabs of 1 d (enough points to fit).
fit="$BUILD_DIR/src/fit/janssen-fit"
if [ -x "$fit" ]; then
  for seed in 1 2; do
    "$dem" run scenes/demo-silo.yaml --threads 1 --quiet --set container.diameter=0.012 --set feeding.particles=400 \
      --set feeding.batches=5 --set measure.slab_height=0.002 --set seed=$seed --out "$dir/fit$seed.h5" || fail=1
  done
  mkdir -p "$dir/fit"; echo older > "$dir/fit/small.json"
  # 16 KiB: the case file is about 100 KiB, so the write fails part-way.
  out=$( (ulimit -f 16; trap '' XFSZ; "$fit" case --name small --out "$dir/fit" "$dir/fit1.h5" "$dir/fit2.h5") 2>&1); rc=$?
  [ $rc -eq 4 ] || { echo "janssen-fit on a full disk: exit code $rc, expected 4: $out"; fail=1; }
  grep -q "cannot write $dir/fit/small.json" <<<"$out" || { echo "janssen-fit on a full disk: message: $out"; fail=1; }
  [ "$(cat "$dir/fit/small.json")" = older ] ||
    { echo "janssen-fit on a full disk left a truncated small.json ($(wc -c < "$dir/fit/small.json") bytes)"; fail=1; }
  [ ! -e "$dir/fit/small.json.part" ] || { echo "janssen-fit on a full disk left small.json.part"; fail=1; }
  "$fit" case --name small --out "$dir/fit" "$dir/fit1.h5" "$dir/fit2.h5" > /dev/null ||
    { echo "janssen-fit with room to write failed"; fail=1; }
  /usr/bin/python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$dir/fit/small.json" ||
    { echo "janssen-fit: small.json is not complete JSON"; fail=1; }
fi
[ $fail -eq 0 ] && echo "full disk and unwritable path: exit 1, clear message, nothing that looks finished"
exit $fail
