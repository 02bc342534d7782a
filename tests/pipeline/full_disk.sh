#!/usr/bin/env bash
# A full disk (simulated with a file-size limit: writes past it fail with EFBIG, as on a full disk) and an
# unwritable path: dem exits 1 with a message that says what happened, and leaves nothing that looks
# finished: no file at the run file's path, no half-written checkpoint.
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
[ $fail -eq 0 ] && echo "full disk and unwritable path: exit 1, clear message, nothing that looks finished"
exit $fail
