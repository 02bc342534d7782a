#!/usr/bin/env bash
# study/config.yaml's slab_height_d is read only where a profile is: the runs keep their scenes' own
# measure.slab_height (no override on any dem run, of the study or of the trade), and where slab_height_d differs
# from it, rule reslab makes a copy of each study run re-profiled at slab_height_d (dem profile COPY
# --slab-height H), which the fits and the figures read instead of the run; the trade's fits re-profile copies of
# theirs (trade_fit.py, reprofile_slab_height_m; tests/pipeline/trade_scripts.sh). The paper's 3 d, the scenes'
# own, adds no job and changes no command line. Changing slab_height_d on an existing results folder reruns no
# simulation. Table 1's \SlabHeightD says the height; the old list key slab_heights_d is refused by name.
# Dry runs, two ci runs and a few short jobs (about 30 s).
set -uo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/slab-height"
rm -rf "$work" && mkdir -p "$work"
fail=0
no() { echo "slab height: $*"; fail=1; }
res="$work/results/ci"

dry() { "$SNAKEMAKE" -n -p --config profile=ci results_dir="$work/results" "$@" 2>&1; }
# 2 d for the study; the ci trade's slab-height knob (2 d, the reference's own value now) set to the scenes' 3 d.
printf 'slab_height_d: 2\ntrade:\n  profiles:\n    ci:\n      knobs:\n        slab_height_d: [3]\n' > "$work/two.yaml"
default=$(dry)
grep -q "dem run .*--set container.diameter=" <<<"$default" || no "the default dry run lists no dem run: $(tail -3 <<<"$default")"
grep -q "measure.slab_height" <<<"$default" && no "the default (3 d, the scenes' own) adds a measure.slab_height override"
grep -q "^rule reslab:" <<<"$default" && no "the default (3 d, the scenes' own) makes re-profiled copies"
grep -q "janssen-fit case --name D6 --out $res/fits $res/runs/D6/seed11.h5 $res/runs/D6/seed12.h5 " <<<"$default" ||
  no "the default's fit of D6 does not read the run files"
two=$(dry --configfile "$work/two.yaml")
runs=$(grep -c "dem run " <<<"$two")
[ "$runs" -gt 0 ] || no "slab_height_d=2: no dem run listed: $(tail -3 <<<"$two")"
grep -q "dem run .*measure.slab_height" <<<"$two" &&
  no "slab_height_d=2: a dem run sets measure.slab_height: $(grep -m1 "dem run .*measure.slab_height" <<<"$two")"
# Each study run (4 cylinder cases and the periodic box, 2 repeats) is copied and re-profiled at 2 d = 0.004 m.
copies=$(grep -c "^cp $res/runs/\([^/ ]*\)/seed\([0-9]*\)\.h5 $res/reslab/\1/seed\2-h2d\.h5 && .*dem profile $res/reslab/\1/seed\2-h2d\.h5 --slab-height 0\.004 > " <<<"$two")
[ "$copies" -eq 10 ] || no "slab_height_d=2: $copies of 10 study runs copied and re-profiled by dem profile at 0.004 m"
grep -q "janssen-fit case --name D6 --out $res/fits $res/reslab/D6/seed11-h2d.h5 $res/reslab/D6/seed12-h2d.h5 " <<<"$two" ||
  no "slab_height_d=2: the fit of D6 does not read the re-profiled copies: $(grep -m1 "janssen-fit case --name D6 " <<<"$two")"
grep -q "janssen-fit case .*$res/runs/" <<<"$two" &&
  no "slab_height_d=2: a fit reads a run file: $(grep -m1 "janssen-fit case .*$res/runs/" <<<"$two")"
grep -q "dem profile .*--slab-height 0.004 --out $res/profiles/D6/seed11-h2d.h5" <<<"$two" || no "slab_height_d=2: no 2 d profile of D6"
grep -q -- "-h3d" <<<"$two" && no "slab_height_d=2 still makes 3 d profiles"

# The trade's runs are made by a script (its overrides are not on a command line) and so is its fits'
# re-profiling: read both from the pipeline.
cat > "$work/dump.smk" <<DUMP
include: "$SOURCE_DIR/Snakefile"
import json as _json, os as _os, types as _types
with open(_os.environ["DUMP_TO"], "w") as _f:
    _json.dump({"overrides": {n: c["overrides"] for n, c in TRADE_CASES.items() if c["kind"] == "run"},
                "reprofile": {n: trade_reprofile_height(_types.SimpleNamespace(tcase=n)) for n in TRADE_CASES},
                "fit_runs": {n: trade_fit_runs(_types.SimpleNamespace(tcase=n)) for n in TRADE_CASES},
                "kinds": {n: c["kind"] for n, c in TRADE_CASES.items()}}, _f)
DUMP
DUMP_TO="$work/trade-default.json" "$SNAKEMAKE" -s "$work/dump.smk" -d "$SOURCE_DIR" -n --config profile=ci results_dir="$work/results" \
  > "$work/dump-default.log" 2>&1 ||
  no "the trade's cases could not be read (default): $(tail -3 "$work/dump-default.log")"
DUMP_TO="$work/trade-two.json" "$SNAKEMAKE" -s "$work/dump.smk" -d "$SOURCE_DIR" -n --config profile=ci results_dir="$work/results" \
  --configfile "$work/two.yaml" > "$work/dump-two.log" 2>&1 ||
  no "the trade's cases could not be read (slab_height_d=2): $(tail -3 "$work/dump-two.log")"
/usr/bin/python3 - "$work" <<'PY' || fail=1
import json, sys
work = sys.argv[1]
bad = []
for cfg, height in (("default", None), ("two", 0.004)):
    try:
        t = json.load(open(f"{work}/trade-{cfg}.json"))
    except OSError as e:
        bad.append(f"{cfg}: {e}")
        continue
    set_ = {n: o["measure.slab_height"] for n, o in t["overrides"].items() if "measure.slab_height" in o}
    if set_ or not t["overrides"]:
        bad.append(f"{cfg}: trade runs with measure.slab_height: {set_}")
    # The reference, its run cases and its refits are re-profiled at the study's height; the slab-height knob's
    # cases fit their own copies (rule trade_reslab, at the knob's height), re-profiled no further.
    want = {n: (None if k == "reslab" else height) for n, k in t["kinds"].items()}
    if t["reprofile"] != want or "ref" not in want or (cfg == "two" and t["kinds"].get("slab3d") != "reslab"):
        bad.append(f"{cfg}: the trade fits' re-profiling heights are {t['reprofile']}, expected {want}")
    if cfg == "two" and t["fit_runs"].get("slab3d") != [f"{work}/results/ci/trade/reslab/slab3d/seed{s}.h5" for s in (11, 12)]:
        bad.append(f"two: the slab-height knob's case fits {t['fit_runs'].get('slab3d')}")
sys.exit("slab height: " + "; ".join(bad) if bad else 0)
PY
two_trade=$(dry --configfile "$work/two.yaml" -- "$res/trade/fits/slab3d.json")
grep -q "^cp $res/trade/runs/ref/seed11.h5 $res/trade/reslab/slab3d/seed11.h5 && .*dem profile $res/trade/reslab/slab3d/seed11.h5 --slab-height 0.006 " <<<"$two_trade" ||
  no "slab_height_d=2: the trade's 3 d knob case is not re-profiled from the reference's runs at 0.006 m"
# The knob at the study's own height is the reference again: refused, as before.
printf 'slab_height_d: 2\n' > "$work/knob-same.yaml"
out=$(dry --configfile "$work/knob-same.yaml")
grep -q "knobs.slab_height_d entry 2 is the reference's own value (slab_height_d: 2)" <<<"$out" ||
  no "slab_height_d=2 with the knob's 2 d was not refused: $(grep -m1 -i error <<<"$out")"

# An existing results folder: two runs at the default, then slab_height_d 2 re-profiles and refits, simulating
# nothing again (the runs' command lines and params are the default's).
"$SNAKEMAKE" --cores 2 --config profile=ci results_dir="$work/results" build_dir="$BUILD_DIR" -- \
  "$res/runs/D6/seed11.h5" "$res/runs/D6/seed12.h5" > "$work/runs.log" 2>&1 || no "the two runs failed: $(tail -3 "$work/runs.log")"
again=$("$SNAKEMAKE" -n --config profile=ci results_dir="$work/results" build_dir="$BUILD_DIR" --configfile "$work/two.yaml" -- \
  "$res/fits/D6.json" 2>&1)
grep -q "^rule simulate:" <<<"$again" &&
  no "slab_height_d=2 on the default's runs reruns simulate: $(grep -A8 -m1 "^rule simulate:" <<<"$again" | grep reason)"
grep -q "^rule reslab:" <<<"$again" || no "slab_height_d=2 on the default's runs lists no reslab job: $(tail -5 <<<"$again")"
# A copy for real: its profile is at 0.004 m, the run's is still the scene's 0.006 m.
"$SNAKEMAKE" --cores 1 --config profile=ci results_dir="$work/results" build_dir="$BUILD_DIR" --configfile "$work/two.yaml" -- \
  "$res/reslab/D6/seed11-h2d.h5" > "$work/reslab.log" 2>&1 || no "the reslab job failed: $(tail -3 "$work/reslab.log")"
/usr/bin/python3 - "$res" <<'PY' || fail=1
import sys
import h5py
res = sys.argv[1]


def heights(path):
    try:
        with h5py.File(path, "r") as f:
            return {a: float(f["profile"][a].attrs["slab_height_m"]) for a in f["profile"]}
    except (OSError, KeyError) as e:
        return str(e)


got = [heights(f"{res}/reslab/D6/seed11-h2d.h5"), heights(f"{res}/runs/D6/seed11.h5")]
ok = all(isinstance(g, dict) and g and all(abs(v - w) < 1e-12 for v in g.values()) for g, w in zip(got, (0.004, 0.006)))
sys.exit(0 if ok else f"slab height: the copy's and the run's /profile slab heights are {got}, expected 0.004 and 0.006 m")
PY

# Table 1 says the height the runs measure at.
"$SNAKEMAKE" --cores 1 --config profile=ci results_dir="$work/results" --configfile "$work/two.yaml" -- \
  "$work/results/ci/generated/profile.tex" > "$work/table1.log" 2>&1 || no "table1 failed: $(tail -3 "$work/table1.log")"
grep -qF '\newcommand{\SlabHeightD}{2}' "$work/results/ci/generated/profile.tex" 2>/dev/null || no "Table 1 does not say 2 d"
grep -qF 'Slab height of the stress profiles & $h$ & 3 $d$ & -- & 2 $d$ & --' "$work/results/ci/generated/table1.tex" 2>/dev/null ||
  no "Table 1 has no slab-height row with 2 d beside the seed paper's 3 d"
# The text said "2 d high, as in the seed paper", whose slabs are 3 d.
grep -qF "\newcommand{\SlabHeightSeedNote}{ (the seed paper's are 3~\$d\$ high)}" "$work/results/ci/generated/profile.tex" 2>/dev/null ||
  no "the text does not say that the seed paper's slabs are 3 d: $(grep SlabHeightSeedNote "$work/results/ci/generated/profile.tex")"

# A list (the old slab_heights_d, whose entries after the first did nothing) is refused, naming the keys.
printf 'slab_heights_d: [3, 2]\n' > "$work/old-key.yaml"
out=$("$SNAKEMAKE" -n --config profile=ci results_dir="$work/results" --configfile "$work/old-key.yaml" 2>&1) &&
  no "slab_heights_d: [3, 2] was accepted"
grep -q "slab_heights_d (\[3, 2\]) is no longer read; expected slab_height_d, one number in d" <<<"$out" ||
  no "slab_heights_d: [3, 2]: $(grep -m1 -i "error" <<<"$out")"
[ $fail -eq 0 ] && echo "slab height: slab_height_d re-profiles copies of the runs for the fits, simulates nothing again, and reaches Table 1"
exit $fail
