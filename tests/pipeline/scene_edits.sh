#!/usr/bin/env bash
# Edits of the base scenes that the pipeline would silently undo are refused before any job, naming the scene key:
# a wall friction of the cylinder scene's own, apart from the particles' (every cylinder case sets both to the case's
# friction, so 0.5 on the wall ran 0.3). An edit it keeps (the rolling friction) passes. Dry runs on a copy of the
# pipeline's files (a few seconds).
set -uo pipefail
work="$WORK_DIR/scene-edits"
rm -rf "$work" && mkdir -p "$work/copy"
cp -r "$SOURCE_DIR/Snakefile" "$SOURCE_DIR/study" "$work/copy/"
# The study's slab count reads janssen-fit's defaults from src/fit/case_analysis.hpp (common.smk, fitter_default).
ln -s "$SOURCE_DIR/src" "$work/copy/src"
fail=0
no() { echo "scene edits: $*"; fail=1; }
edit() {  # $1: the scene's section (particles: or walls:), $2: the line to replace after it, $3: its replacement
  /usr/bin/python3 - "$work/copy/study/scenes/cylinder.yaml" "$@" <<'PY'
import sys
path, section, old, new = sys.argv[1:]
text = open(path).read()
i = text.index(section)
j = text.index(old, i)
open(path, "w").write(text[:j] + new + text[j + len(old):])
PY
}
cd "$work/copy"
cp study/scenes/cylinder.yaml "$work/cylinder.yaml"
edit "walls:" "sliding_friction: 0.3" "sliding_friction: 0.5"
out=$("$SNAKEMAKE" -n --cores 1 --config profile=ci results_dir="$work/results" -- "$work/results/ci/generated/profile.tex" 2>&1) && no "a wall friction of 0.5 beside the particles' 0.3 was accepted"
grep -qF "study/scenes/cylinder.yaml: walls.material.sliding_friction is 0.5, but particles.material.sliding_friction is 0.3; expected the same" <<<"$out" ||
  no "wall friction: $(tail -3 <<<"$out")"
cp "$work/cylinder.yaml" study/scenes/cylinder.yaml
edit "walls:" "rolling_friction: 3.0e-6" "rolling_friction: 6.0e-6"
out=$("$SNAKEMAKE" -n --cores 1 --config profile=ci results_dir="$work/results" -- "$work/results/ci/generated/profile.tex" 2>&1) || no "a wall rolling friction of its own was refused: $(tail -3 <<<"$out")"
# A time step above the stability limit (dem check, on every case's scene with this build's dem) is the scene's own
# key: the message names the scene and its key, not the keys of study/config.yaml that made the case (it blamed
# "profiles.ci.diameters_d entry 6, profiles.ci.fill_height_d: 20, ..."). dem check needs dem current against its
# sources: the copy sees the tree's.
cp "$work/cylinder.yaml" study/scenes/cylinder.yaml
ln -s "$SOURCE_DIR/CMakeLists.txt" .
edit "time:" "step: 1.69e-5" "step: 1.0e-3"
out=$("$SNAKEMAKE" -n --cores 1 --config profile=ci results_dir="$work/results" build_dir="$BUILD_DIR" -- "$work/results/ci/generated/profile.tex" 2>&1) &&
  no "a time step above the stability limit was accepted"
grep -q "^study/scenes/cylinder.yaml: scene key 'time.step': got 0.001 s, expected a step below the stability limit.*(the base scene of case [^ ]* and of every case made from it; no key of study/config.yaml sets time.step: change it in study/scenes/cylinder.yaml)$" <<<"$out" ||
  no "time step: $(grep -m1 "time.step" <<<"$out")"
grep -q "profiles.ci.diameters_d entry" <<<"$out" && no "the scene's time step was blamed on the configuration's keys"
[ $fail -eq 0 ] && echo "scene edits: a wall friction the cases would override is refused, a rolling friction kept, the scene's own time step named"
exit $fail
