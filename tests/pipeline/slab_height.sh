#!/usr/bin/env bash
# study/config.yaml's slab_height_d reaches what reads a profile: every run of the study and of the trade
# (dem run measures the final profile there, and the fits read it from the run file), the recomputed profiles
# of the figures, and Table 1's \SlabHeightD. The paper's 3 d, the scenes' own measure.slab_height, adds no
# override, so the runs' command lines stay as they were. The old list key slab_heights_d is refused by name.
# Dry runs and one table job only (about 20 s).
set -uo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/slab-height"
rm -rf "$work" && mkdir -p "$work"
fail=0
no() { echo "slab height: $*"; fail=1; }

dry() { "$SNAKEMAKE" -n -p --config profile=ci results_dir="$work/results" "$@" 2>&1; }
# 2 d for the study; the ci trade's slab-height knob (2 d, the reference's own value now) set to the scenes' 3 d.
printf 'slab_height_d: 2\ntrade:\n  profiles:\n    ci:\n      knobs:\n        slab_height_d: [3]\n' > "$work/two.yaml"
default=$(dry)
grep -q "dem run .*--set container.diameter=" <<<"$default" || no "the default dry run lists no dem run: $(tail -3 <<<"$default")"
grep -q "measure.slab_height" <<<"$default" && no "the default (3 d, the scenes' own) adds a measure.slab_height override"
two=$(dry --configfile "$work/two.yaml")
runs=$(grep -c "dem run " <<<"$two"); set2=$(grep -c "dem run .*--set measure.slab_height=0.004 " <<<"$two")
[ "$runs" -gt 0 ] && [ "$runs" -eq "$set2" ] || no "slab_height_d=2: $set2 of $runs dem run commands set measure.slab_height=0.004"
grep -q "dem profile .*--slab-height 0.004 --out $work/results/ci/profiles/D6/seed11-h2d.h5" <<<"$two" || no "slab_height_d=2: no 2 d profile of D6"
grep -q -- "-h3d" <<<"$two" && no "slab_height_d=2 still makes 3 d profiles"

# The trade's runs are made by a script (its overrides are not on a command line): read them from the pipeline.
cat > "$work/dump.smk" <<EOF
include: "$SOURCE_DIR/Snakefile"
import json as _json
with open("$work/trade.json", "w") as _f:
    _json.dump({n: c["overrides"] for n, c in TRADE_CASES.items() if c["kind"] == "run"}, _f)
EOF
"$SNAKEMAKE" -s "$work/dump.smk" -d "$SOURCE_DIR" -n --config profile=ci results_dir="$work/results" --configfile "$work/two.yaml" \
  > "$work/dump.log" 2>&1 || no "the trade's cases could not be read: $(tail -3 "$work/dump.log")"
/usr/bin/python3 - "$work/trade.json" <<'PY' || fail=1
import json, sys
cases = json.load(open(sys.argv[1]))
bad = {n: o.get("measure.slab_height") for n, o in cases.items() if o.get("measure.slab_height") != "0.004"}
sys.exit(f"slab height: trade runs without measure.slab_height=0.004: {bad}" if bad or not cases else 0)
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
[ $fail -eq 0 ] && echo "slab height: slab_height_d reaches the runs, the trade's runs, the profiles and Table 1"
exit $fail
