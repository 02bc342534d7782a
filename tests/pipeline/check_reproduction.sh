#!/usr/bin/env bash
# The ci profile's fresh results (written by pipeline_ci_profile, a fixture of this test) against the committed
# record reproduction/ci/ (docs/reproduction.md): every key number must be within the record's repeat scatter.
# Then the check must fail on a copy of the same results with one number moved beyond that scatter.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/snakemake_config.sh"  # source_version_config
# Snakemake runs on the snapshot of the tree that made these results, with its version (ci_profile.sh): in the tree
# itself, an edit or a commit since then would rerun jobs (study_info's version, dates) and change the results.
[ -d "$WORK_DIR/ci-source" ] || { echo "no snapshot at $WORK_DIR/ci-source: run the ci profile first (ctest -R pipeline_ci_profile)"; exit 1; }
version=$(cat "$WORK_DIR/ci-source.version")
cd "$WORK_DIR/ci-source"
results="$WORK_DIR/ci-results/ci"
[ -d "$results/fits" ] || { echo "no ci results at $results (pipeline_ci_profile writes them)"; exit 1; }
/usr/bin/python3 study/scripts/check_reproduction.py --record reproduction/ci --results "$results" \
  --report "$WORK_DIR/check-reproduction.txt" || {
  echo "the ci profile's results are not within the record reproduction/ci/: if the change is meant to move"
  echo "the physics or the fit, rewrite the record (make record-reproduction PROFILE=ci) and say so"; exit 1; }
# The same check as the pipeline's job (study/rules/reproduction.smk) on the same results: its report is
# written. (--nolock: other pipeline tests may run Snakemake in this directory at the same time; this job
# writes only its own report.)
rm -f "$results/reproduction/check.txt"
"$SNAKEMAKE" check_reproduction --cores 1 --nolock --config profile=ci results_dir="$WORK_DIR/ci-results" \
  build_dir="$BUILD_DIR" "$(source_version_config "$version")" > "$WORK_DIR/check-reproduction-snakemake.log" 2>&1 || {
  tail -20 "$WORK_DIR/check-reproduction-snakemake.log"; exit 1; }
grep -q " 0 failed" "$results/reproduction/check.txt" || { echo "no passing report from the Snakemake job"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp -r "$results/fits" "$tmp/"
# Move the bottom sigma_sat of the first case by 1.5 times the check's own threshold, in every repeat.
/usr/bin/python3 - "$tmp" <<'PY'
import glob, json, math, os, sys
sys.path.insert(0, "study/scripts")
import check_reproduction as cr
record = cr.read_results("reproduction/ci")
rows = {(r["case"], r["key"]): r for r in cr.compare(record, record)}
key = "sigma_sat_bottom_Pa"
case = next(c for c in sorted(record) if "t" in rows[(c, key)])
path = os.path.join(sys.argv[1], "fits", f"{case}.json")
doc = json.load(open(path))
factor = math.exp(1.5 * rows[(case, key)]["t_crit"] * rows[(case, key)]["std_error"])
for repeat in doc["repeats"]:
    estimate = repeat["fits"]["bottom"]["janssen"]["estimates"]["saturation_stress_Pa"]
    estimate["value"] *= factor
json.dump(doc, open(path, "w"))
print(f"moved {case} {key} by a factor {factor:.3f}")
PY
if /usr/bin/python3 study/scripts/check_reproduction.py --record reproduction/ci --results "$tmp" > "$tmp/out.txt"; then
  echo "the check passed with a number moved beyond the record's scatter"; cat "$tmp/out.txt"; exit 1
fi
grep -q "sigma_sat_bottom_Pa: OUTSIDE" "$tmp/out.txt" || { echo "the check failed without naming the moved number"; cat "$tmp/out.txt"; exit 1; }
# The record writer on the same results: every product present, the CSV holds the run files' numbers
# exactly (read back as the same doubles), and the new record passes the check against the results.
/usr/bin/python3 study/scripts/record_reproduction.py --profile ci --results "$results" --record "$tmp/record" > /dev/null
for f in README.md paper.pdf runs.csv batches.csv study/study.json study/macros.tex generated/claims.tex trade/trade.json; do
  [ -s "$tmp/record/$f" ] || { echo "record-reproduction: no $f in the record"; exit 1; }
done
/usr/bin/python3 - "$results" "$tmp/record" <<'PY'
import csv, glob, os, sys
import h5py
results, record = sys.argv[1:]
rows = list(csv.DictReader(open(os.path.join(record, "batches.csv"))))
runs = sorted(glob.glob(f"{results}/runs/*/seed*.h5")) + sorted(glob.glob(f"{results}/trade/runs/*/seed*.h5"))
expected = 0
for path in runs:
    part = "trade" if "/trade/" in path else "study"
    case = os.path.basename(os.path.dirname(path))
    with h5py.File(path, "r") as f:
        seed = str(int(f.attrs["seed"]))
        mine = [r for r in rows if (r["part"], r["case"], r["seed"]) == (part, case, seed)]
        b = f["batches"]
        expected += len(b["index"])
        assert len(mine) == len(b["index"]), f"{path}: {len(mine)} CSV rows, {len(b['index'])} batches"
        for name in ("bottom_stress_Pa", "fill_height_m", "mass_kg", "n_particles"):
            for row, value in zip(mine, b[name][()]):
                assert float(row[name]) == float(value), f"{path} {name}: CSV {row[name]} != {value}"
assert len(rows) == expected, f"batches.csv has {len(rows)} rows, the run files {expected} batches"
readme = open(os.path.join(record, "README.md")).read()
for needed in ("## Provenance", "## Time taken", "## The seed paper's claims", "## Key numbers", "CPU flags"):
    assert needed in readme, f"README.md has no '{needed}'"
print(f"record: {len(runs)} runs, {len(rows)} batches in batches.csv, exactly the run files' numbers")
PY
/usr/bin/python3 study/scripts/check_reproduction.py --record "$tmp/record" --results "$results" > "$tmp/own.txt" || true
grep -Eq " 0 failed; ([0-9]+) of \1 values identical" "$tmp/own.txt" || {
  echo "a record written from the results does not reproduce them exactly"; tail -3 "$tmp/own.txt"; exit 1; }
echo "check-reproduction: the ci results are within the record; a moved number fails the check; the record writer works"
