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
check "negative threads" "threads_per_run" threads_per_run=0
check "unknown key" "Additional properties are not allowed" colour=blue
# A frictionless case: the fitter cannot fit Janssen's k with mu_w = 0, so the schema refuses it up front.
printf 'profiles:\n  ci:\n    frictions: [0, 0.5]\n' > "$WORK_DIR/frictionless.yaml"
check "zero friction" "exclusiveMinimum" profile=ci --configfile "$WORK_DIR/frictionless.yaml"
[ $fail -eq 0 ] && echo "bad configurations refused"
exit $fail
