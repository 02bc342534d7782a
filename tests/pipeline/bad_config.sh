#!/usr/bin/env bash
# A bad study configuration is refused before anything runs, with a message naming what is wrong.
set -uo pipefail
cd "$SOURCE_DIR"
fail=0
check() {  # $1: description, $2: expected text in the output, rest: snakemake --config arguments
  local what=$1 expect=$2; shift 2
  out=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" "$@" 2>&1)
  rc=$?
  if [ $rc -eq 0 ] || ! grep -q -- "$expect" <<<"$out"; then
    echo "bad config ($what): rc=$rc, expected a failure mentioning '$expect'"; echo "$out" | tail -5; fail=1
  fi
}
check "unknown profile" "profile 'nonsense' is not one of" profile=nonsense
# The schema's refusals name the key path, the value and what the schema expects, one line each (jsonschema's
# own words were "[6] is too short ... Failed validating 'minItems' in schema[...]['diameters_d']").
check "negative threads" "study/config.yaml: threads_per_run is 0; expected a value at least 1$" threads_per_run=0
check "threads not a number" "study/config.yaml: threads_per_run is 'two'; expected an integer$" threads_per_run=two
check "unknown key" "study/config.yaml: colour is not a key of the configuration; expected one of build_dir, .*trade$" \
  colour=blue
printf 'profiles:\n  ci:\n    diameters_d: [6]\n' > "$WORK_DIR/one-diameter.yaml"
check "a single diameter" "study/config.yaml: profiles.ci.diameters_d is \[6\], 1 entry; expected at least 2 (the diameter series, two cases at least" \
  profile=ci --configfile "$WORK_DIR/one-diameter.yaml"
printf 'profiles:\n  ci:\n    diameters_d: [6, 8, 6]\n' > "$WORK_DIR/repeated-diameter.yaml"
check "a diameter twice" \
  "study/config.yaml: profiles.ci.diameters_d is \[6, 8, 6\], which lists 6 more than once; expected each once (the diameter series" \
  profile=ci --configfile "$WORK_DIR/repeated-diameter.yaml"
printf 'trade:\n  profiles:\n    ci:\n      repeats: 1\n      knobs:\n        assignment: [branch, corner]\n' \
  > "$WORK_DIR/trade-bad.yaml"
check "trade: not an assignment" \
  "study/config.yaml: trade.profiles.ci.knobs.assignment\[1\] is 'corner'; expected one of 'centre', 'branch'$" \
  profile=ci --configfile "$WORK_DIR/trade-bad.yaml"
# the schema's description of the rule follows it
check "trade: one repeat" \
  "study/config.yaml: trade.profiles.ci.repeats is 1; expected a value at least 2 (at least two: the error is in units of their scatter)$" \
  profile=ci --configfile "$WORK_DIR/trade-bad.yaml"
# every problem, not only the first, one line each
problems=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" profile=ci threads_per_run=0 \
  --configfile "$WORK_DIR/trade-bad.yaml" 2>&1 | grep -c "^study/config.yaml: ")
[ "$problems" -eq 3 ] || { echo "bad config (three problems): $problems lines of 'study/config.yaml: ', expected 3"; fail=1; }
# A frictionless case: the fitter cannot fit Janssen's k with mu_w = 0, so the schema refuses it up front.
printf 'profiles:\n  ci:\n    frictions: [0, 0.5]\n' > "$WORK_DIR/frictionless.yaml"
check "zero friction" "study/config.yaml: profiles.ci.frictions\[0\] is 0; expected a value above 0$" profile=ci --configfile "$WORK_DIR/frictionless.yaml"
# d must be the scenes' sphere diameter, or the cases' D/d are not what they are called.
check "d not the scenes'" "particle_diameter_m is 0.003 m, but study/scenes/cylinder.yaml has particles.diameter: 0.002 m" \
  profile=ci particle_diameter_m=3.0e-3
printf 'profiles:\n  ci:\n    base_diameter_d: 9\n' > "$WORK_DIR/base-not-listed.yaml"
check "base diameter not in the series" "profiles.ci.base_diameter_d is 9, which is not one of profiles.ci.diameters_d" \
  profile=ci --configfile "$WORK_DIR/base-not-listed.yaml"
# The friction series holds the base case (the scene's 0.3): a list without it ran it anyway, unlisted.
printf 'profiles:\n  ci:\n    frictions: [0.4, 0.5]\n' > "$WORK_DIR/no-base-friction.yaml"
check "base friction not in the series" \
  "profiles.ci.frictions is \[0.4, 0.5\], which does not list the base friction 0.3 (study/scenes/cylinder.yaml: particles.material.sliding_friction)" \
  profile=ci --configfile "$WORK_DIR/no-base-friction.yaml"
# Values the engine would refuse mid-pipeline are refused before any job, naming the key of the config: a
# periodic box too narrow for the minimum image (schema), a fill too shallow for one sphere a batch, and,
# through `dem check` on every case's scene (this build's dem), a settling time below the scene's minimum.
printf 'profiles:\n  ci:\n    periodic_box_d: 2.2\n' > "$WORK_DIR/narrow-box.yaml"
check "box too narrow" "study/config.yaml: profiles.ci.periodic_box_d is 2.2; expected a value above 2.4$" profile=ci \
  --configfile "$WORK_DIR/narrow-box.yaml"
printf 'profiles:\n  ci:\n    fill_height_d: 0.1\n' > "$WORK_DIR/shallow.yaml"
check "fill too shallow" "profiles.ci.fill_height_d: 0.1, .*profiles.ci.batches: 5 (the settings of case .*) make [0-4] spheres in 5 batches" \
  profile=ci --configfile "$WORK_DIR/shallow.yaml"
[ -x "$BUILD_DIR/src/app/dem" ] || { echo "bad config: $BUILD_DIR/src/app/dem is not built (the dem check needs it)"; fail=1; }
printf 'profiles:\n  ci:\n    settle_max_time_s: 0.01\n' > "$WORK_DIR/short-settle.yaml"
check "settling time below the minimum" \
  "profiles.ci.settle_max_time_s: 0.01 (the settings of case .*) make a scene that \`dem check\` refuses: .*'feeding.settle.max_time'" \
  profile=ci build_dir="$BUILD_DIR" --configfile "$WORK_DIR/short-settle.yaml"
printf 'trade:\n  profiles:\n    ci:\n      knobs:\n        settle_max_time_s: [0.01]\n' > "$WORK_DIR/short-settle-trade.yaml"
check "trade knob below the minimum" \
  "trade.profiles.ci.knobs.settle_max_time_s entry 0.01 (the settings of trade case maxt0.01) make a scene that \`dem check\` refuses" \
  profile=ci build_dir="$BUILD_DIR" --configfile "$WORK_DIR/short-settle-trade.yaml"
# A trade knob at the reference's own value is the reference again (it was judged "safe", saving nothing): the ci
# trade's slab-height knob lists 2 d, so slab_height_d: 2 for the study makes one; and a fill equal to the trade's.
check "trade knob at the reference's slab height" \
  "trade.profiles.ci.knobs.slab_height_d entry 2 is the reference's own value (slab_height_d: 2); expected values other than the reference's" \
  profile=ci slab_height_d=2
printf 'trade:\n  profiles:\n    ci:\n      knobs:\n        fill_height_d: [20]\n' > "$WORK_DIR/trade-knob-at-reference.yaml"
check "trade knob at the reference's fill" \
  "trade.profiles.ci.knobs.fill_height_d entry 20 is the reference's own value (trade.profiles.ci.fill_height_d: 20)" \
  profile=ci --configfile "$WORK_DIR/trade-knob-at-reference.yaml"
# A float without a dot (1e0) is a string to YAML 1.1: the schema's "not of type 'number'" gets the spelling it reads.
printf 'profiles:\n  ci:\n    settle_max_time_s: 1e0\n' > "$WORK_DIR/no-dot.yaml"
check "float without a dot" "profiles.ci.settle_max_time_s: YAML reads 1e0 as a string.*write 1.0e+0" profile=ci \
  --configfile "$WORK_DIR/no-dot.yaml"
# A user's new profile without its trade entry: the message said only "trade has no entry for profile 'mine'",
# not what was expected there.
printf 'profiles:\n  mine:\n    description: "a new profile"\n    repeats: 2\n    base_diameter_d: 5\n    diameters_d: [5, 7]\n    frictions: [0.3, 0.6]\n    fill_height_d: 15\n    deep_fill_height_d: 25\n    periodic_box_d: 5\n    batches: 5\n    deep_batches: 5\n    settle_max_time_s: 0.3\n' \
  > "$WORK_DIR/no-trade-entry.yaml"
check "a new profile without its trade entry" \
  "study/config.yaml: trade.profiles has no entry for profile 'mine'; expected one (keys diameter_d, fill_height_d, batches, settle_max_time_s, repeats and knobs" \
  profile=mine --configfile "$WORK_DIR/no-trade-entry.yaml"
# Two entries that the schema tells apart but that print alike in a case's name (D/d and mu with :g) made one case:
# the second replaced the first without a word (one case fewer). A friction that prints as the base's is the base
# case again under another name. A deep fill no deeper than the base case's was run and called deep.
printf 'profiles:\n  ci:\n    diameters_d: [6, 6.0000001, 8]\n' > "$WORK_DIR/diameters-alike.yaml"
check "two diameters with one case name" \
  "study/config.yaml: profiles.ci.diameters_d entry 6.0000001 makes case D6, as profiles.ci.diameters_d entry 6 does; expected values that differ in the case's name" \
  profile=ci --configfile "$WORK_DIR/diameters-alike.yaml"
printf 'profiles:\n  ci:\n    frictions: [0.3, 0.4, 0.4000001]\n' > "$WORK_DIR/frictions-alike.yaml"
check "two frictions with one case name" \
  "study/config.yaml: profiles.ci.frictions entry 0.4000001 makes case D6_mu0.4, as profiles.ci.frictions entry 0.4 does" \
  profile=ci --configfile "$WORK_DIR/frictions-alike.yaml"
printf 'profiles:\n  ci:\n    frictions: [0.3, 0.3000001, 0.5]\n' > "$WORK_DIR/friction-as-base.yaml"
check "a friction printed as the base's" \
  "study/config.yaml: profiles.ci.frictions entry 0.3000001 prints as the base friction 0.3 (study/scenes/cylinder.yaml: particles.material.sliding_friction) but is not it" \
  profile=ci --configfile "$WORK_DIR/friction-as-base.yaml"
# Within math.isclose's 1e-9 of the base friction it was taken for the base case without a word (its case ran the
# scene's 0.3): a near-duplicate like any other.
printf 'profiles:\n  ci:\n    frictions: [0.3000000001, 0.5]\n' > "$WORK_DIR/friction-near-base.yaml"
check "a friction within 1e-9 of the base's" \
  "study/config.yaml: profiles.ci.frictions entry 0.3000000001 prints as the base friction 0.3 (study/scenes/cylinder.yaml: particles.material.sliding_friction) but is not it" \
  profile=ci --configfile "$WORK_DIR/friction-near-base.yaml"
printf 'profiles:\n  ci:\n    deep_fill_height_d: 20\n' > "$WORK_DIR/deep-not-deeper.yaml"
check "a deep fill as deep as the base case" \
  "study/config.yaml: profiles.ci.deep_fill_height_d is 20, which makes 648 spheres, no more than the base case's 648 (profiles.ci.fill_height_d: 20); expected a deeper fill" \
  profile=ci --configfile "$WORK_DIR/deep-not-deeper.yaml"
printf 'profiles:\n  ci:\n    deep_particles: 600\n' > "$WORK_DIR/deep-particles-fewer.yaml"
check "deep_particles below the base case's" \
  "study/config.yaml: profiles.ci.deep_particles is 600, no more than the base case's 648" \
  profile=ci --configfile "$WORK_DIR/deep-particles-fewer.yaml"
# A slab height that leaves a fill fewer slabs than janssen-fit fits (5) was run to the end and refused by the fitter
# after every simulation ("has 1 usable points, at least 5 needed"): refused before any job, naming both keys.
check "slabs taller than a fifth of the fill" \
  "study/config.yaml: slab_height_d: 25 and profiles.ci.fill_height_d: 20 (the settings of the study's cylinder cases) make a fill 0.8 slab heights high, of which 1 slab lies deeper than 2 d below the surface; expected at least 5" \
  profile=ci slab_height_d=25
# The study's slab height reaches no run (only dem profile, after every simulation): a height dem profile refuses
# is refused before any job, as measure.slab_height on the runs was by dem check.
check "slabs thinner than d/100" \
  "study/config.yaml: slab_height_d: 0.005 is below 0.01; expected a slab height of at least 0.01 d" \
  profile=ci slab_height_d=0.005
printf 'trade:\n  profiles:\n    ci:\n      knobs:\n        slab_height_d: [5]\n' > "$WORK_DIR/trade-slab-tall.yaml"
check "a trade slab height too tall for its fill" \
  "study/config.yaml: trade.profiles.ci.knobs.slab_height_d entry 5 and trade.profiles.ci.fill_height_d: 20 (the settings of trade case slab5d) make a fill 4 slab heights high, of which 4 slabs lie deeper than 2 d below the surface; expected at least 5" \
  profile=ci --configfile "$WORK_DIR/trade-slab-tall.yaml"
# The count is the fitter's (slab centres deeper than 2 d below the surface the fill is made for), not fill / h: a
# fill of 15.5 d in slabs of 3 d is 5.17 slab heights high and was let through, and its top slab's centre lies
# 2 d deep, so the fitter keeps 4. At 15.6 d that centre lies 2.1 d deep: 5 slabs, accepted.
printf 'profiles:\n  ci:\n    fill_height_d: 15.5\n' > "$WORK_DIR/fill-just-over-five-slabs.yaml"
check "a fill just over 5 slab heights that the fitter keeps 4 of" \
  "study/config.yaml: slab_height_d: 3 and profiles.ci.fill_height_d: 15.5 (the settings of the study's cylinder cases) make a fill 5.17 slab heights high, of which 4 slabs lie deeper than 2 d below the surface; expected at least 5 (janssen-fit fits the stress profile over at least 5 slabs" \
  profile=ci --configfile "$WORK_DIR/fill-just-over-five-slabs.yaml"
printf 'profiles:\n  ci:\n    fill_height_d: 15.6\n' > "$WORK_DIR/fill-five-slabs.yaml"
out=$("$SNAKEMAKE" -n --config results_dir="$WORK_DIR/bad" profile=ci build_dir="$BUILD_DIR" \
  --configfile "$WORK_DIR/fill-five-slabs.yaml" 2>&1) ||
  { echo "bad config (a fill of 15.6 d, 5 slabs of 3 d kept): refused, expected accepted"; echo "$out" | tail -5; fail=1; }
# More repeats than seeds: the profile ran as many repeats as there were seeds, one fewer than it asked for, without a
# word (the mutation audit, docs/physics.md §13, found the check untested).
printf 'profiles:\n  ci:\n    repeats: 5\n' > "$WORK_DIR/more-repeats-than-seeds.yaml"
check "more repeats than seeds" "study/config.yaml: profiles.ci.repeats is 5, but only 4 seeds are listed (seeds: \[11, 12, 13, 14\]); expected at most 4" \
  profile=ci --configfile "$WORK_DIR/more-repeats-than-seeds.yaml"
printf 'trade:\n  profiles:\n    ci:\n      repeats: 5\n' > "$WORK_DIR/more-trade-repeats-than-seeds.yaml"
check "more trade repeats than seeds" "study/config.yaml: trade.profiles.ci.repeats is 5, but only 4 seeds are listed (seeds: \[11, 12, 13, 14\]); expected at most 4" \
  profile=ci --configfile "$WORK_DIR/more-trade-repeats-than-seeds.yaml"
# A whole number with a decimal point where the schema asks for an integer: jsonschema took it, and repeats: 2.0 then
# stopped the workflow with a TypeError traceback ("slice indices must be integers"), batches: 6.0 reached dem check.
printf 'profiles:\n  ci:\n    repeats: 2.0\n' > "$WORK_DIR/repeats-float.yaml"
check "repeats written 2.0" \
  "study/config.yaml: profiles.ci.repeats is 2.0, a number with a decimal point; expected an integer: write 2$" \
  profile=ci --configfile "$WORK_DIR/repeats-float.yaml"
check "threads_per_run=2.0 on the command line" \
  "study/config.yaml: threads_per_run is 2.0, a number with a decimal point; expected an integer: write 2$" \
  profile=ci threads_per_run=2.0
printf 'seeds: [11]\n' > "$WORK_DIR/one-seed.yaml"
check "one seed for two repeats" "study/config.yaml: profiles.ci.repeats is 2, but only 1 seed is listed (seeds: \[11\]); expected at most 1" \
  profile=ci --configfile "$WORK_DIR/one-seed.yaml"
# Two knob values that print alike in a trade case's name (:g) made one case: the second replaced the first without a
# word (dt0.4 ran 0.40000001 and the table had one row), as two diameters did in the study before make_cases refused it.
printf 'trade:\n  profiles:\n    ci:\n      knobs:\n        dt_over_rayleigh: [0.4, 0.40000001]\n' > "$WORK_DIR/trade-knobs-alike.yaml"
check "two trade knob values with one case name" \
  "study/config.yaml: trade.profiles.ci.knobs.dt_over_rayleigh entry 0.40000001 makes trade case dt0.4, as trade.profiles.ci.knobs.dt_over_rayleigh entry 0.4 does; expected values that differ in the case's name" \
  profile=ci --configfile "$WORK_DIR/trade-knobs-alike.yaml"
# The repeats knob at or above the reference's repeats: the message named neither the key path nor what was expected.
printf 'trade:\n  profiles:\n    ci:\n      knobs:\n        repeats: [1, 2]\n' > "$WORK_DIR/trade-repeats-knob.yaml"
check "a repeats knob not below the reference's" \
  "study/config.yaml: trade.profiles.ci.knobs.repeats entry 2 is not below trade.profiles.ci.repeats: 2; expected fewer repeats than the reference's" \
  profile=ci --configfile "$WORK_DIR/trade-repeats-knob.yaml"
[ $fail -eq 0 ] && echo "bad configurations refused"
exit $fail
