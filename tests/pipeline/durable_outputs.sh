#!/usr/bin/env bash
# Every finished output is flushed to the disk before it takes its final name, and the name after
# (durable::sync_and_rename, src/h5/durable_rename.hpp): the run file, each checkpoint, the ParaView
# description, a `dem profile --out` file and janssen-fit's case file. A rename without them survives a kill
# but not a machine crash, after which the final name may hold an empty file that the pipeline takes as done.
# strace (Debian package, scripts/install-deps.sh pipeline) records the calls; the check reads their order:
# fsync(FROM), rename(FROM, TO), fsync(directory of TO), with no other rename or write target between, FROM not TO.
set -uo pipefail
cd "$SOURCE_DIR"
command -v strace > /dev/null || { echo "strace is missing: scripts/install-deps.sh pipeline installs it"; exit 1; }
dir="$WORK_DIR/durable-outputs"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
fit="$BUILD_DIR/src/fit/janssen-fit"
trace=(strace -f -y -qq -e trace=fsync,fdatasync,rename,renameat,renameat2)
"${trace[@]}" -o "$dir/run.trace" "$dem" run scenes/demo-silo.yaml --threads 1 --quiet \
  --set container.diameter=0.012 --set feeding.particles=600 --set feeding.batches=6 --out "$dir/run.h5" \
  || { echo "dem run failed"; exit 1; }
"${trace[@]}" -o "$dir/profile.trace" "$dem" profile "$dir/run.h5" --out "$dir/profile.h5" -q \
  || { echo "dem profile failed"; exit 1; }
"${trace[@]}" -o "$dir/fit.trace" "$fit" case --name small --out "$dir" "$dir/run.h5" > /dev/null \
  || { echo "janssen-fit case failed"; exit 1; }
/usr/bin/python3 - "$dir" <<'PY'
import os, re, sys
d = sys.argv[1]
call = re.compile(r'^\d+\s+(fsync|fdatasync|rename|renameat2?)\((.*)\)\s+=\s+(-?\d+)')
def calls(name):
    out = []
    for line in open(os.path.join(d, name)):
        m = call.match(line)
        if m:  # (calls split across threads show as "unfinished"/"resumed" and do not match: none are expected)
            args = m.group(2)
            if m.group(1).startswith("rename"):
                paths = re.findall(r'"([^"]*)"', args)
                out.append(("rename", paths[0], paths[-1], int(m.group(3))))
            else:
                out.append(("fsync", re.search(r'<([^>]*)>', args).group(1), None, int(m.group(3))))
    return out
def check(name, expected):
    seq, fail, seen = calls(name), [], set()
    for i, (kind, a, b, rc) in enumerate(seq):
        if kind != "rename":
            continue
        seen.add(os.path.basename(b))
        # A rename onto itself is a file written in place, under its final name, that a kill leaves there half
        # written (the mutation audit, docs/physics.md §13: `dem profile --out` writing OUT, not OUT.part).
        if a == b:
            fail.append(f"{name}: {b} renamed onto itself: written under its final name, not as a temporary "
                        "file renamed into place when complete")
        before = seq[i - 1] if i > 0 else None
        after = seq[i + 1] if i + 1 < len(seq) else None
        if not (before and before[0] == "fsync" and before[1] == a and before[3] == 0):
            fail.append(f"{name}: {a} renamed to {b} without an fsync of it first (before: {before})")
        if not (after and after[0] == "fsync" and after[1] == os.path.dirname(b)):
            fail.append(f"{name}: the directory of {b} not flushed after the rename (after: {after})")
    for e in expected:
        if e not in seen:
            fail.append(f"{name}: no rename to {e} (renames: {sorted(seen)})")
    return fail
fail = (check("run.trace", ["run.h5", "run.h5.ckpt", "run.xdmf"]) + check("profile.trace", ["profile.h5"])
        + check("fit.trace", ["small.json"]))
n = sum(1 for f in ("run.trace", "profile.trace", "fit.trace") for c in calls(f) if c[0] == "rename")
print("\n".join(fail) if fail else f"durable outputs: {n} renames, each after an fsync of the file and before one of its directory")
sys.exit(1 if fail else 0)
PY
