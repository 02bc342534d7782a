#!/usr/bin/env bash
# A user's own configuration: a copy of study/config.yaml that keeps only the profile it runs (no paper or quick
# profile) still makes Table 1 and the profile statement, which compare with the paper profile only where there is
# one (a KeyError on profiles.paper stopped the pipeline at parse time). A profile of another name with the paper
# profile's sizes is named by its own name; one repeat per case is said in words. Table jobs on a copy of the pipeline's files (about 15 s).
set -uo pipefail
work="$WORK_DIR/own-profile"
rm -rf "$work" && mkdir -p "$work/copy"
cp -r "$SOURCE_DIR/Snakefile" "$SOURCE_DIR/study" "$work/copy/"
# The study's slab count reads janssen-fit's defaults from src/fit/case_analysis.hpp (common.smk, fitter_default).
ln -s "$SOURCE_DIR/src" "$work/copy/src"
fail=0
no() { echo "own profile: $*"; fail=1; }
/usr/bin/python3 - "$work/copy/study/config.yaml" <<'PY' || exit 1
import sys
path = sys.argv[1]
text = open(path).read()
# Keep the ci profile only, in the study and in the trade (the text of the file, so its comments stay).
def drop(text, start, end):
    i, j = text.index(start), text.index(end)
    return text[:i] + text[j:]
text = drop(text, "  paper:\n    description", "  ci:\n    description")
text = drop(text, "    paper:\n      diameter_d", "    ci:\n      diameter_d")
open(path, "w").write(text)
PY
grep -q "^  paper:\|^  quick:" "$work/copy/study/config.yaml" && no "the copy still has the paper or quick profile"
cd "$work/copy"
"$SNAKEMAKE" --cores 1 --config profile=ci results_dir="$work/results" -- "$work/results/ci/generated/profile.tex" \
  > "$work/table1.log" 2>&1 || no "table1 without a paper profile failed: $(grep -m1 -i "error" "$work/table1.log")"
grep -qF 'This report was made with the \emph{ci} profile; the configuration has no paper profile to compare' \
  "$work/results/ci/generated/profile.tex" 2>/dev/null || no "profile.tex: $(grep ProfileScaling "$work/results/ci/generated/profile.tex" 2>&1)"
cd "$SOURCE_DIR"
# The paper profile's sizes under another name: its own name, not "the paper profile".
printf 'profiles:\n  mine:\n    description: "the paper sizes"\n    repeats: 4\n    base_diameter_d: 20\n    diameters_d: [8, 12, 16, 20, 24]\n    frictions: [0.25, 0.3, 0.4, 0.5]\n    fill_height_d: 125\n    deep_fill_height_d: 222\n    deep_particles: 80000\n    periodic_box_d: 10\n    batches: 9\n    deep_batches: 16\n    settle_max_time_s: 2.0\ntrade:\n  profiles:\n    mine:\n      diameter_d: 6\n      fill_height_d: 20\n      batches: 5\n      settle_max_time_s: 0.6\n      repeats: 2\n      knobs:\n        slab_height_d: [2]\n' > "$work/mine.yaml"
"$SNAKEMAKE" --cores 1 --config profile=mine results_dir="$work/results" --configfile "$work/mine.yaml" -- \
  "$work/results/mine/generated/profile.tex" > "$work/mine.log" 2>&1 || no "table1 of profile mine failed: $(grep -m1 -i "error" "$work/mine.log")"
grep -qF 'made with the \emph{mine} profile, which has the sizes and counts of the paper profile' \
  "$work/results/mine/generated/profile.tex" 2>/dev/null || no "profile.tex of mine: $(grep ProfileScaling "$work/results/mine/generated/profile.tex" 2>&1)"
# One repeat per case: the text's phrases on the repeats ("each run 1 times with different seeds", "error bars over
# the 1 repeats of a case") say instead that there is one run per case and no error bars or bands.
printf 'profiles:\n  ci:\n    repeats: 1\n' > "$work/one-repeat.yaml"
"$SNAKEMAKE" --cores 1 --config profile=ci results_dir="$work/results-one" --configfile "$work/one-repeat.yaml" -- \
  "$work/results-one/ci/generated/profile.tex" > "$work/one.log" 2>&1 || no "table1 with one repeat failed: $(grep -m1 -i "error" "$work/one.log")"
for macro in '\newcommand{\ProfileRepeatsTimes}{once}' \
             '\newcommand{\ProfileStandardErrorBars}{One repeat per case in this profile: no error bars.}' \
             '\newcommand{\ProfileDeviationBands}{One repeat per case in this profile: no bands.}'; do
  grep -qF "$macro" "$work/results-one/ci/generated/profile.tex" 2>/dev/null || no "one repeat: no $macro"
done
grep -qF '\newcommand{\ProfileRepeatsTimes}{2 times with different seeds}' "$work/results/ci/generated/profile.tex" ||
  no "two repeats: $(grep ProfileRepeatsTimes "$work/results/ci/generated/profile.tex")"
[ $fail -eq 0 ] && echo "own profile: Table 1 and the profile statement without a paper profile, under another name, with one repeat"
exit $fail
