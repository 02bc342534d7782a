#!/usr/bin/env bash
# The ci profile end to end: simulate every case and the trade study's, fit, draw the nine figures, write
# the tables and build the paper's PDF, with the programs of this build (no rebuild). Then check what it made.
# The pipeline runs on a snapshot of the source tree taken when the test starts, not on the tree itself: the last
# check (a second run has nothing to do) failed whenever the tree changed during the run's minutes, through no
# fault of the pipeline. A commit, or an edit of any tracked file (even README.md, which no rule reads), changes
# `git describe --dirty` and so rule study_info's param `version` ("Params have changed since last execution":
# study_info, paper); an edit or a mere touch of a rule's input or script dates it after the outputs (a figure
# script: that figure and the paper; a file of src/dem: build_dem and every simulation). The snapshot keeps the
# files' dates, and the version the tree had at the start is given to both runs (--config source_version,
# study/rules/common.smk), so they see the same workflow that the tree held when the test began.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/snakemake_config.sh"  # source_version_config
snapshot="$WORK_DIR/ci-source"
rm -rf "$snapshot" && mkdir -p "$snapshot"
# The version as study/rules/common.smk's git_version() gives it in the tree; kept beside the snapshot for the
# tests that run Snakemake on these results after this one (check_reproduction.sh, paper_checks.sh).
version=$(git -C "$SOURCE_DIR" describe --always --dirty --abbrev=12 2> /dev/null || echo unknown)
echo "$version" > "$snapshot.version"
if git -C "$SOURCE_DIR" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  # Tracked and untracked files, not the ignored ones (build trees, results, .snakemake); a tracked file deleted
  # in the tree is left out (--ignore-failed-read). tar keeps the dates.
  git -C "$SOURCE_DIR" ls-files -z --cached --others --exclude-standard |
    tar -C "$SOURCE_DIR" --null --ignore-failed-read -T - -cf - 2> /dev/null | tar -C "$snapshot" -xf -
else  # not a git checkout (an unpacked archive): everything but the build tree and earlier results
  tar -C "$SOURCE_DIR" --exclude=./.snakemake --exclude=./results --exclude=./build\* \
    --exclude="./$(realpath --relative-to="$SOURCE_DIR" "$BUILD_DIR")" -cf - . | tar -C "$snapshot" -xf -
fi
out="$WORK_DIR/ci-results"
rm -rf "$out"
# The programs are built (or relinked: rule build_fit follows dem) in the tree, by the workflow's own rules, before
# the run: their build tree was configured from the tree, and cmake refuses to configure it from the snapshot. Built
# after the snapshot was taken, they are newer than its sources, so the run on the snapshot does not rebuild them.
(cd "$SOURCE_DIR" && "$SNAKEMAKE" --cores 2 --config profile=ci results_dir="$out" build_dir="$BUILD_DIR" \
  -- "$BUILD_DIR/src/app/dem" "$BUILD_DIR/src/fit/janssen-fit") > "$WORK_DIR/ci-programs.log" 2>&1 || {
  tail -40 "$WORK_DIR/ci-programs.log"; exit 1; }
cd "$snapshot"
"$SNAKEMAKE" --cores 2 --config profile=ci results_dir="$out" build_dir="$BUILD_DIR" "$(source_version_config "$version")" \
  > "$WORK_DIR/ci-profile.log" 2>&1 || {
  tail -40 "$WORK_DIR/ci-profile.log"; exit 1; }
status=0
pdf="$out/ci/paper/paper.pdf"
[ -s "$pdf" ] || { echo "no paper PDF at $pdf"; exit 1; }
for fig in fig1_periodic fig2_bottom_diameter fig3_bottom_vs_internal fig4_bottom_friction fig5_saturation \
           fig6_stress_ratio fig7_contacts fig8_packing fig_trade fig_apparent_mass fig_mobilisation; do
  [ -s "$out/ci/figures/$fig.pdf" ] && [ -s "$out/ci/figures/$fig.png" ] || { echo "missing figure $fig"; status=1; }
done
# The speed-accuracy trade: its table and settling report are generated and in the paper's build.
for gen in trade settling; do
  [ -s "$out/ci/paper/build/generated/$gen.tex" ] || { echo "missing generated/$gen.tex"; status=1; }
done
grep -q '\\newcommand{\\TradeTable}' "$out/ci/generated/trade.tex" || { echo "trade.tex has no table"; status=1; }
# Repeat-level results (two repeats in the ci profile): every verdict is one of the three words, and no
# generated macro or table prints nan.
/usr/bin/python3 - "$out/ci/generated/claims.json" <<'PY' || status=1
import json, sys
verdicts = json.load(open(sys.argv[1]))["verdicts"]
bad = {k: v["verdict"] for k, v in verdicts.items() if v["verdict"] not in ("holds", "does not hold", "not resolved")}
sys.exit(f"claims.json: verdicts outside the three words: {bad}" if bad else 0)
PY
if grep -qiw "nan" "$out/ci/study/macros.tex" "$out"/ci/study/table-*.tex "$out/ci/generated/claims.tex"; then
  echo "a generated macro or table prints nan:"
  grep -iwn "nan" "$out/ci/study/macros.tex" "$out"/ci/study/table-*.tex "$out/ci/generated/claims.tex" | head; status=1
fi
# Every number of the text is generated: the LaTeX log has no undefined control sequence or reference.
log="$out/ci/paper/build/paper.log"
if grep -q "Undefined control sequence\|There were undefined references" "$log"; then
  echo "paper: undefined macros or references"; grep -A2 "Undefined control sequence" "$log" | head; status=1
fi
# The rebuild command of the Reproducibility section names this report's profile (it read "make all (profile
# quick) or snakemake ... profile=paper" in every profile's paper).
rebuild=$(pdftotext "$pdf" - | tr -s ' \n' '  ' | grep -o "Rebuild it with [^)]*)" || true)
grep -q "make paper PROFILE=ci (or snakemake --cores all --config profile=ci)" <<< "$rebuild" || {
  echo "paper: the rebuild command does not name the ci profile: ${rebuild:-no rebuild sentence}"; status=1; }
pages=$(pdfinfo "$pdf" | awk '/^Pages:/ {print $2}')
[ "$pages" -ge 4 ] || { echo "paper has only $pages pages"; status=1; }
# A second run has nothing to do: the pipeline reruns only what is not finished (on the snapshot, whatever was
# edited or committed in the tree meanwhile).
second=$("$SNAKEMAKE" -n --cores 2 --config profile=ci results_dir="$out" build_dir="$BUILD_DIR" "$(source_version_config "$version")" \
  2>&1) || true
grep -q "Nothing to be done" <<< "$second" || {
  echo "a second run would redo work:"; grep -E "^(local)?rule |reason:" <<< "$second" | head -20; status=1; }
[ $status -eq 0 ] && echo "ci profile: paper with $pages pages and eleven figures (the trade's included)"
exit $status
