#!/usr/bin/env bash
# Table 1 and the profile statement (generated/profile.tex) state the configuration the pipeline runs with:
# study/config.yaml with a --configfile on top (Snakemake merges it key by key) is what makes the cases, so it
# is what the text must say. table1.py used to reopen study/config.yaml itself, so an override changed the runs
# but not the text (three repeats run, "2 repeats, 10 runs" printed), and no override made it rerun.
# Two table jobs and a dry run (about 15 s), no simulation.
set -uo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/effective-config"
rm -rf "$work" && mkdir -p "$work"
fail=0
no() { echo "effective config: $*"; fail=1; }
profile="$work/results/ci/generated/profile.tex"
table() { "$SNAKEMAKE" --cores 1 --config profile=ci results_dir="$work/results" "$@" -- "$profile" > "$work/table.log" 2>&1 ||
  no "the table job failed: $(tail -3 "$work/table.log")"; }
table
grep -qF '\newcommand{\ProfileRepeats}{2}' "$profile" || no "study/config.yaml's ci profile (2 repeats) is not in $profile"
# Three repeats and another description for ci, and another batch count for the paper profile (ci's is
# compared with it in \ProfileScaling).
printf 'profiles:\n  ci:\n    repeats: 3\n    description: "ci with a third repeat"\n  paper:\n    batches: 11\n' \
  > "$work/override.yaml"
dry=$("$SNAKEMAKE" -n --config profile=ci results_dir="$work/results" --configfile "$work/override.yaml" -- "$profile" 2>&1)
grep -q "^rule table1:" <<<"$dry" || no "an override of the profile does not rerun table1: $(tail -2 <<<"$dry")"
table --configfile "$work/override.yaml"
# The ci profile has five cases (the periodic box, D = 6 and 8 d, mu = 0.5 at 6 d, the deep fill): 15 runs.
for macro in '\newcommand{\ProfileRepeats}{3}' '\newcommand{\ProfileRuns}{15}' \
             '\newcommand{\ProfileDescription}{ci with a third repeat}' 'batches per fill: 5 instead of 11'; do
  grep -qF "$macro" "$profile" || no "with the override, $profile lacks $macro"
done
grep -q "Repeats per case & -- & 4 & -- & 3 & --" "$work/results/ci/generated/table1.tex" ||
  no "with the override, Table 1 does not give 3 repeats per case"
# deep_particles fixes the deep fill's N over deep_fill_height_d (the paper profile's 80,000): the text's "the deep
# fill to H d" printed deep_fill_height_d whatever N was (ci at deep_particles 1296, a fill of 40 d, read 30 d).
printf 'profiles:\n  ci:\n    deep_particles: 1296\n' > "$work/deep-n.yaml"
table --configfile "$work/deep-n.yaml"
grep -qF '\newcommand{\ProfileDeepFillHeight}{40}' "$profile" ||
  no "with deep_particles 1296 (N = 0.9 (6)^2 x 40), $profile does not give the deep fill 40 d: $(grep DeepFill "$profile")"
[ $fail -eq 0 ] && echo "effective config: Table 1 and the profile statement follow a --configfile override"
exit $fail
