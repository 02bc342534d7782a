#!/usr/bin/env bash
# bench/liggghts/compare.sh with paths that contain spaces (the run, --scene-from, --build, --out): each reaches
# convert.py as one argument. compare.sh runs here beside stand-ins (a convert.py that records its arguments
# and writes the files compare.sh reads, a bench_packing and a report.py that print a line), so that no
# packing, build or LIGGGHTS is needed (--no-liggghts); --scene-from "$2" was split at the spaces into
# several arguments, and convert.py refused them.
# Usage: compare_paths.sh SOURCE_DIR WORK_DIR
set -uo pipefail
src=$1; work=$2
rm -rf "$work" && mkdir -p "$work/bench copy/liggghts" "$work/build dir/bench" "$work/runs dir"
cp "$src/bench/liggghts/compare.sh" "$work/bench copy/liggghts/"
cp "$src/bench/common.sh" "$work/bench copy/"
cat > "$work/bench copy/liggghts/convert.py" <<'PY'
import json, os, sys
out = sys.argv[2]
os.makedirs(out, exist_ok=True)
json.dump(sys.argv[1:], open(os.path.join(out, "convert-args.json"), "w"))
for name in ("packing.data", "matched.yaml", "table1.yaml"):
    open(os.path.join(out, name), "w").close()
PY
printf 'print("report: stand-in")\n' > "$work/bench copy/liggghts/report.py"
printf '#!/bin/sh\necho "ns_per_particle_step = 1"\n' > "$work/build dir/bench/bench_packing"
chmod +x "$work/build dir/bench/bench_packing"
: > "$work/runs dir/run 1.h5.ckpt"
out=$(bash "$work/bench copy/liggghts/compare.sh" "$work/runs dir/run 1.h5.ckpt" --no-liggghts --steps 3 \
  --build "$work/build dir" --out "$work/out dir" --scene-from "$work/runs dir/run 1.h5.part" --sort 2>&1)
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: compare.sh exited $rc:"; echo "$out"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
got = json.load(open(f"{work}/out dir/convert-args.json"))
want = [f"{work}/runs dir/run 1.h5.ckpt", f"{work}/out dir", "--steps", "3",
        "--scene-from", f"{work}/runs dir/run 1.h5.part", "--sort"]
if got != want:
    sys.exit(f"FAIL: convert.py got {got}, expected {want}")
print("compare.sh: the paths with spaces reach convert.py whole")
PY
