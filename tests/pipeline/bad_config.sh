#!/usr/bin/env bash
# A bad study configuration is refused before anything runs, with a message naming what is wrong and, at its
# front, where the value came from: the --config KEY=VALUE that set it, the --configfile (its path as given), or
# study/config.yaml (study/scripts/config_problems.py, ConfigSources), not study/config.yaml whatever the source.
set -uo pipefail
cd "$SOURCE_DIR"
fail=0
check() {  # $1: description, $2: expected text in the output (grep's pattern), rest: snakemake --config arguments
  local what=$1 expect=$2; shift 2
  out=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" "$@" 2>&1)
  rc=$?
  if [ $rc -eq 0 ] || ! grep -q -- "$expect" <<<"$out"; then
    echo "bad config ($what): rc=$rc, expected a failure mentioning '$expect'"; echo "$out" | tail -5; fail=1
  fi
}
check_yaml() {  # $1: NAME, $2: YAML (printf's escapes) written to $WORK_DIR/NAME.yaml, $3: expected text, in which
  # FILE stands for that path; rest: more --config arguments. Runs profile=ci (a later profile=P replaces it) with
  # the file as a --configfile.
  local name=$1 file="$WORK_DIR/$1.yaml" yaml=$2 expect=$3; shift 3
  printf '%b' "$yaml" > "$file"
  check "$name" "${expect//FILE/$(sed 's/[][\.*^$]/\\&/g' <<<"$file")}" profile=ci "$@" --configfile "$file"
}
# The brief's case: a profile typed on the command line is named as typed, not as study/config.yaml's.
check "unknown profile" "^--config profile=nonsense: profile 'nonsense' is not one of" profile=nonsense
# The schema's refusals name the key path, the value and what the schema expects, one line each (jsonschema's
# own words were "[6] is too short ... Failed validating 'minItems' in schema[...]['diameters_d']").
check "negative threads" "^--config threads_per_run=0: threads_per_run is 0; expected a value at least 1$" threads_per_run=0
check "threads not a number" "^--config threads_per_run=two: threads_per_run is 'two'; expected an integer$" \
  threads_per_run=two
check "unknown key" "^--config colour=blue: colour is not a key of the configuration; expected one of build_dir, .*trade$" \
  colour=blue
check_yaml one-diameter 'profiles:\n  ci:\n    diameters_d: [6]\n' \
  "^FILE: profiles.ci.diameters_d is \[6\], 1 entry; expected at least 2 (the diameter series, two cases at least"
check_yaml repeated-diameter 'profiles:\n  ci:\n    diameters_d: [6, 8, 6]\n' \
  "^FILE: profiles.ci.diameters_d is \[6, 8, 6\], which lists 6 more than once; expected each once (the diameter series"
check_yaml trade-bad 'trade:\n  profiles:\n    ci:\n      repeats: 1\n      knobs:\n        assignment: [branch, corner]\n' \
  "^FILE: trade.profiles.ci.knobs.assignment\[1\] is 'corner'; expected one of 'centre', 'branch'$"
# the schema's description of the rule follows it
check "trade: one repeat" \
  "^$WORK_DIR/trade-bad.yaml: trade.profiles.ci.repeats is 1; expected a value at least 2 (at least two: the error is in units of their scatter)$" \
  profile=ci --configfile "$WORK_DIR/trade-bad.yaml"
# every problem, not only the first, one line each, each after its own source
problems=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" profile=ci threads_per_run=0 \
  --configfile "$WORK_DIR/trade-bad.yaml" 2>&1 | grep -c -e "^--config threads_per_run=0: " -e "^$WORK_DIR/trade-bad.yaml: ")
[ "$problems" -eq 3 ] || { echo "bad config (three problems): $problems lines after their source, expected 3"; fail=1; }
# A frictionless case: the fitter cannot fit Janssen's k with mu_w = 0, so the schema refuses it up front.
check_yaml frictionless 'profiles:\n  ci:\n    frictions: [0, 0.5]\n' "^FILE: profiles.ci.frictions\[0\] is 0; expected a value above 0$"
# d must be the scenes' sphere diameter, or the cases' D/d are not what they are called.
check "d not the scenes'" \
  "^--config particle_diameter_m=3.0e-3: particle_diameter_m is 0.003 m, but study/scenes/cylinder.yaml has particles.diameter: 0.002 m" \
  profile=ci particle_diameter_m=3.0e-3
# A refusal about two keys from two sources names each source with its keys (the list is study/config.yaml's).
check_yaml base-not-listed 'profiles:\n  ci:\n    base_diameter_d: 9\n' \
  "^FILE (profiles.ci.base_diameter_d), study/config.yaml (profiles.ci.diameters_d): profiles.ci.base_diameter_d is 9, which is not one of profiles.ci.diameters_d"
# The friction series holds the base case (the scene's 0.3): a list without it ran it anyway, unlisted.
check_yaml no-base-friction 'profiles:\n  ci:\n    frictions: [0.4, 0.5]\n' \
  "^FILE: profiles.ci.frictions is \[0.4, 0.5\], which does not list the base friction 0.3 (study/scenes/cylinder.yaml: particles.material.sliding_friction)"
# Values the engine would refuse mid-pipeline are refused before any job, naming the key of the config: a
# periodic box too narrow for the minimum image (schema), a fill too shallow for one sphere a batch, and,
# through `dem check` on every case's scene (this build's dem), a settling time below the scene's minimum.
check_yaml narrow-box 'profiles:\n  ci:\n    periodic_box_d: 2.2\n' "^FILE: profiles.ci.periodic_box_d is 2.2; expected a value above 2.4$"
check_yaml shallow 'profiles:\n  ci:\n    fill_height_d: 0.1\n' \
  "^FILE (profiles.ci.fill_height_d), study/config.yaml (.*profiles.ci.batches): profiles.ci.fill_height_d: 0.1, .*profiles.ci.batches: 5 (the settings of case .*) make [0-4] spheres in 5 batches"
[ -x "$BUILD_DIR/src/app/dem" ] || { echo "bad config: $BUILD_DIR/src/app/dem is not built (the dem check needs it)"; fail=1; }
check_yaml short-settle 'profiles:\n  ci:\n    settle_max_time_s: 0.01\n' \
  "^FILE: profiles.ci.settle_max_time_s: 0.01 (the settings of case .*) make a scene that \`dem check\` refuses: .*'feeding.settle.max_time'" \
  build_dir="$BUILD_DIR"
check_yaml short-settle-trade 'trade:\n  profiles:\n    ci:\n      knobs:\n        settle_max_time_s: [0.01]\n' \
  "^FILE: trade.profiles.ci.knobs.settle_max_time_s entry 0.01 (the settings of trade case maxt0.01) make a scene that \`dem check\` refuses" \
  build_dir="$BUILD_DIR"
# A trade knob at the reference's own value is the reference again (it was judged "safe", saving nothing): the ci
# trade's slab-height knob lists 2 d (study/config.yaml's), so slab_height_d=2 for the study makes one; and a fill
# equal to the trade's.
check "trade knob at the reference's slab height" \
  "^study/config.yaml (trade.profiles.ci.knobs.slab_height_d), --config slab_height_d=2 (slab_height_d): trade.profiles.ci.knobs.slab_height_d entry 2 is the reference's own value (slab_height_d: 2); expected values other than the reference's" \
  profile=ci slab_height_d=2
check_yaml trade-knob-at-reference 'trade:\n  profiles:\n    ci:\n      knobs:\n        fill_height_d: [20]\n' \
  "^FILE (trade.profiles.ci.knobs.fill_height_d), study/config.yaml (trade.profiles.ci.fill_height_d): trade.profiles.ci.knobs.fill_height_d entry 20 is the reference's own value (trade.profiles.ci.fill_height_d: 20)"
# A float without a dot (1e0) is a string to YAML 1.1: the schema's "not of type 'number'" gets the spelling it reads.
check_yaml no-dot 'profiles:\n  ci:\n    settle_max_time_s: 1e0\n' \
  "^FILE: profiles.ci.settle_max_time_s: YAML reads 1e0 as a string.*write 1.0e+0"
# A user's new profile without its trade entry: the message said only "trade has no entry for profile 'mine'",
# not what was expected there. A key that is missing is in no file: the message names the files read.
check_yaml no-trade-entry 'profiles:\n  mine:\n    description: "a new profile"\n    repeats: 2\n    base_diameter_d: 5\n    diameters_d: [5, 7]\n    frictions: [0.3, 0.6]\n    fill_height_d: 15\n    deep_fill_height_d: 25\n    periodic_box_d: 5\n    batches: 5\n    deep_batches: 5\n    settle_max_time_s: 0.3\n' \
  "^study/config.yaml, FILE: trade.profiles has no entry for profile 'mine'; expected one (keys diameter_d, fill_height_d, batches, settle_max_time_s, repeats and knobs" \
  profile=mine
# Two entries that the schema tells apart but that print alike in a case's name (D/d and mu with :g) made one case:
# the second replaced the first without a word (one case fewer). A friction that prints as the base's is the base
# case again under another name. A deep fill no deeper than the base case's was run and called deep.
check_yaml diameters-alike 'profiles:\n  ci:\n    diameters_d: [6, 6.0000001, 8]\n' \
  "^FILE: profiles.ci.diameters_d entry 6.0000001 makes case D6, as profiles.ci.diameters_d entry 6 does; expected values that differ in the case's name"
check_yaml frictions-alike 'profiles:\n  ci:\n    frictions: [0.3, 0.4, 0.4000001]\n' \
  "^FILE: profiles.ci.frictions entry 0.4000001 makes case D6_mu0.4, as profiles.ci.frictions entry 0.4 does"
check_yaml friction-as-base 'profiles:\n  ci:\n    frictions: [0.3, 0.3000001, 0.5]\n' \
  "^FILE: profiles.ci.frictions entry 0.3000001 prints as the base friction 0.3 (study/scenes/cylinder.yaml: particles.material.sliding_friction) but is not it"
# Within math.isclose's 1e-9 of the base friction it was taken for the base case without a word (its case ran the
# scene's 0.3): a near-duplicate like any other.
check_yaml friction-near-base 'profiles:\n  ci:\n    frictions: [0.3000000001, 0.5]\n' \
  "^FILE: profiles.ci.frictions entry 0.3000000001 prints as the base friction 0.3 (study/scenes/cylinder.yaml: particles.material.sliding_friction) but is not it"
check_yaml deep-not-deeper 'profiles:\n  ci:\n    deep_fill_height_d: 20\n' \
  "^FILE (profiles.ci.deep_fill_height_d), study/config.yaml (profiles.ci.fill_height_d): profiles.ci.deep_fill_height_d is 20, which makes 648 spheres, no more than the base case's 648 (profiles.ci.fill_height_d: 20); expected a deeper fill"
check_yaml deep-particles-fewer 'profiles:\n  ci:\n    deep_particles: 600\n' \
  "^FILE (profiles.ci.deep_particles), study/config.yaml (profiles.ci.fill_height_d): profiles.ci.deep_particles is 600, no more than the base case's 648"
# A slab height that leaves a fill fewer slabs than janssen-fit fits (5) was run to the end and refused by the fitter
# after every simulation ("has 1 usable points, at least 5 needed"): refused before any job, naming both keys.
check "slabs taller than a fifth of the fill" \
  "^--config slab_height_d=25 (slab_height_d), study/config.yaml (profiles.ci.fill_height_d): slab_height_d: 25 and profiles.ci.fill_height_d: 20 (the settings of the study's cylinder cases) make a fill 0.8 slab heights high, of which 1 slab lies deeper than 2 d below the surface; expected at least 5" \
  profile=ci slab_height_d=25
# The study's slab height reaches no run (only dem profile, after every simulation): a height dem profile refuses
# is refused before any job, as measure.slab_height on the runs was by dem check.
check "slabs thinner than d/100" \
  "^--config slab_height_d=0.005: slab_height_d: 0.005 is below 0.01; expected a slab height of at least 0.01 d" \
  profile=ci slab_height_d=0.005
check_yaml trade-slab-tall 'trade:\n  profiles:\n    ci:\n      knobs:\n        slab_height_d: [5]\n' \
  "^FILE (trade.profiles.ci.knobs.slab_height_d), study/config.yaml (trade.profiles.ci.fill_height_d): trade.profiles.ci.knobs.slab_height_d entry 5 and trade.profiles.ci.fill_height_d: 20 (the settings of trade case slab5d) make a fill 4 slab heights high, of which 4 slabs lie deeper than 2 d below the surface; expected at least 5"
# The count is the fitter's (slab centres deeper than 2 d below the surface the fill is made for), not fill / h: a
# fill of 15.5 d in slabs of 3 d is 5.17 slab heights high and was let through, and its top slab's centre lies
# 2 d deep, so the fitter keeps 4. At 15.6 d that centre lies 2.1 d deep: 5 slabs, accepted.
check_yaml fill-just-over-five-slabs 'profiles:\n  ci:\n    fill_height_d: 15.5\n' \
  "^study/config.yaml (slab_height_d), FILE (profiles.ci.fill_height_d): slab_height_d: 3 and profiles.ci.fill_height_d: 15.5 (the settings of the study's cylinder cases) make a fill 5.17 slab heights high, of which 4 slabs lie deeper than 2 d below the surface; expected at least 5 (janssen-fit fits the stress profile over at least 5 slabs"
printf 'profiles:\n  ci:\n    fill_height_d: 15.6\n' > "$WORK_DIR/fill-five-slabs.yaml"
out=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" profile=ci build_dir="$BUILD_DIR" \
  --configfile "$WORK_DIR/fill-five-slabs.yaml" 2>&1) ||
  { echo "bad config (a fill of 15.6 d, 5 slabs of 3 d kept): refused, expected accepted"; echo "$out" | tail -5; fail=1; }
# More repeats than seeds: the profile ran as many repeats as there were seeds, one fewer than it asked for, without a
# word (the mutation audit, docs/physics.md §13, found the check untested).
check_yaml more-repeats-than-seeds 'profiles:\n  ci:\n    repeats: 5\n' \
  "^FILE (profiles.ci.repeats), study/config.yaml (seeds): profiles.ci.repeats is 5, but only 4 seeds are listed (seeds: \[11, 12, 13, 14\]); expected at most 4"
check_yaml more-trade-repeats-than-seeds 'trade:\n  profiles:\n    ci:\n      repeats: 5\n' \
  "^FILE (trade.profiles.ci.repeats), study/config.yaml (seeds): trade.profiles.ci.repeats is 5, but only 4 seeds are listed (seeds: \[11, 12, 13, 14\]); expected at most 4"
# A whole number with a decimal point where the schema asks for an integer: jsonschema took it, and repeats: 2.0 then
# stopped the workflow with a TypeError traceback ("slice indices must be integers"), batches: 6.0 reached dem check.
check_yaml repeats-float 'profiles:\n  ci:\n    repeats: 2.0\n' \
  "^FILE: profiles.ci.repeats is 2.0, a number with a decimal point; expected an integer: write 2$"
check "threads_per_run=2.0 on the command line" \
  "^--config threads_per_run=2.0: threads_per_run is 2.0, a number with a decimal point; expected an integer: write 2$" \
  profile=ci threads_per_run=2.0
check_yaml one-seed 'seeds: [11]\n' \
  "^study/config.yaml (profiles.ci.repeats), FILE (seeds): profiles.ci.repeats is 2, but only 1 seed is listed (seeds: \[11\]); expected at most 1"
# Two knob values that print alike in a trade case's name (:g) made one case: the second replaced the first without a
# word (dt0.4 ran 0.40000001 and the table had one row), as two diameters did in the study before make_cases refused it.
check_yaml trade-knobs-alike 'trade:\n  profiles:\n    ci:\n      knobs:\n        dt_over_rayleigh: [0.4, 0.40000001]\n' \
  "^FILE: trade.profiles.ci.knobs.dt_over_rayleigh entry 0.40000001 makes trade case dt0.4, as trade.profiles.ci.knobs.dt_over_rayleigh entry 0.4 does; expected values that differ in the case's name"
# The repeats knob at or above the reference's repeats: the message named neither the key path nor what was expected.
check_yaml trade-repeats-knob 'trade:\n  profiles:\n    ci:\n      knobs:\n        repeats: [1, 2]\n' \
  "^FILE (trade.profiles.ci.knobs.repeats), study/config.yaml (trade.profiles.ci.repeats): trade.profiles.ci.knobs.repeats entry 2 is not below trade.profiles.ci.repeats: 2; expected fewer repeats than the reference's"

# --- Where the value came from, when sources overlap (Snakemake merges study/config.yaml, each --configfile in
# turn, then each --config, a mapping key by key, anything else whole). ---
# A list given inside a --config mapping replaces the file's list: the refusal names that --config argument.
check "a list from a --config mapping" \
  "^--config profiles={ci: {frictions: \[\]}}: profiles.ci.frictions is \[\], 0 entries; expected at least 2" \
  profile=ci "profiles={ci: {frictions: []}}"
# --config on top of a --configfile that sets the same key: the --config value is the one refused, and named.
printf 'threads_per_run: 0\n' > "$WORK_DIR/threads-zero.yaml"
check "--config over a --configfile's key" "^--config threads_per_run=-1: threads_per_run is -1; expected a value at least 1$" \
  profile=ci threads_per_run=-1 --configfile "$WORK_DIR/threads-zero.yaml"
# A --config mapping that sets another key of the same profile leaves the file's bad leaf the file's.
check_yaml frictionless-under-config 'profiles:\n  ci:\n    frictions: [0, 0.5]\n' \
  "^FILE: profiles.ci.frictions\[0\] is 0; expected a value above 0$" "profiles={ci: {description: another}}"
# Two --configfiles: each bad leaf is named by the file that set it last (the second's list replaces the first's).
printf 'profiles:\n  ci:\n    periodic_box_d: 2.2\n    frictions: [0.3, 0.5]\n' > "$WORK_DIR/first.yaml"
printf 'profiles:\n  ci:\n    frictions: [0, 0.5]\n' > "$WORK_DIR/second.yaml"
out=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" profile=ci \
  --configfile "$WORK_DIR/first.yaml" "$WORK_DIR/second.yaml" 2>&1)
grep -qx "$WORK_DIR/first.yaml: profiles.ci.periodic_box_d is 2.2; expected a value above 2.4" <<<"$out" &&
  grep -qx "$WORK_DIR/second.yaml: profiles.ci.frictions\[0\] is 0; expected a value above 0" <<<"$out" ||
  { echo "bad config (two --configfiles): each refusal does not name the file that set its value"; echo "$out" | tail -5; fail=1; }
# study/config.yaml itself the source: a copy of the workflow (the Snakefile and study/: the refusal comes while
# study/rules/common.smk is read, before any other file is) whose study/config.yaml has threads_per_run: 0, run with a
# --configfile and a --config of other keys: the refusal names study/config.yaml, not the layers on top of it.
tree="$WORK_DIR/bad-config-tree"
rm -rf "$tree" && mkdir -p "$tree" && cp -r Snakefile study "$tree"/ &&
  sed -i 's/^threads_per_run: .*/threads_per_run: 0/' "$tree/study/config.yaml"
out=$(cd "$tree" && "$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" profile=ci --configfile "$WORK_DIR/fill-five-slabs.yaml" 2>&1)
grep -qx "study/config.yaml: threads_per_run is 0; expected a value at least 1" <<<"$out" ||
  { echo "bad config (study/config.yaml's own value): not named as study/config.yaml's"; echo "$out" | tail -5; fail=1; }
[ $fail -eq 0 ] && echo "bad configurations refused"
exit $fail
