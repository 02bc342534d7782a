#!/usr/bin/env bash
# The version a pipeline test gives Snakemake (--config source_version, the version the paper prints) must reach
# the workflow as the string it is. Snakemake tries a --config value as an int, then a float, before YAML, so the
# commit hash 9702963e0848 once became the float inf and the ci profile's run failed its configuration check;
# the tests now pass it quoted, through source_version_config (snakemake_config.sh). Checked here:
#  1. what Snakemake's own --config parsing makes of source_version_config's argument, in a workflow that only
#     prints it, for hashes that read as a float (one e between digits), an int (digits only, a leading zero),
#     git describe's other forms and a quote: each must arrive as the same string;
#  2. the workflow's configuration check accepts the float-like hash given that way (a dry run), and refuses it
#     unquoted, naming the key (what this test guards against);
#  3. every pipeline test that passes source_version passes it through source_version_config.
# Two dry runs of the workflow and eight parses: about 20 s, a minute on a busy 2-core machine.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/snakemake_config.sh"
work="$WORK_DIR/source-version"
rm -rf "$work" && mkdir -p "$work"
fail=0
no() { echo "source_version: $*"; fail=1; }

# 1. Snakemake's parsing, in a workflow of its own (the value's Python type and text).
printf '%s\n' 'print("source_version", type(config["source_version"]).__name__, config["source_version"])' \
  'rule nothing:' '    run:' '        pass' > "$work/Snakefile"
parsed() { "$SNAKEMAKE" -n -s "$work/Snakefile" -d "$work" --config "$1" 2>&1 | sed -n 's/^source_version //p'; }
for version in 9702963e0848 31415926e123 123456789012 000123456789 1e10abcd 9702963e0848-dirty \
               v1.0-3-g9702963e0848 "it's"; do
  got=$(parsed "$(source_version_config "$version")")
  [ "$got" = "str $version" ] || no "source_version_config '$version' reaches Snakemake as '${got:-nothing}', expected 'str $version'"
done

# 2. The workflow itself (its configuration check wants a string): a dry run of the paper's version macros.
target="$work/results/ci/generated/info.tex"
dry() { (cd "$SOURCE_DIR" && "$SNAKEMAKE" -n --config profile=ci results_dir="$work/results" "$1" -- "$target" 2>&1); }
out=$(dry "$(source_version_config 9702963e0848)") ||
  no "the workflow refuses $(source_version_config 9702963e0848): $(grep -m3 -i "error\|expected" <<< "$out")"
if out=$(dry source_version=9702963e0848); then
  no "the workflow took source_version=9702963e0848 unquoted (Snakemake reads inf): expected its configuration check to refuse it"
else
  grep -q "source_version is inf; expected a string" <<< "$out" ||
    no "unquoted, the workflow failed without naming source_version and the value: $(tail -3 <<< "$out")"
fi

# 3. The tests that give the pipeline a version give it this way.
while IFS= read -r line; do
  grep -qF '"$(source_version_config ' <<< "${line#*:}" ||
    no "$line: passes source_version without source_version_config (snakemake_config.sh)"
done < <(cd "$here" && grep -n 'source_version=' -- *.sh | grep -v '^snakemake_config\.sh:\|^source_version\.sh:')
users=$(cd "$here" && grep -l 'source_version_config "' -- *.sh | grep -vc '^snakemake_config\.sh$\|^source_version\.sh$')
[ "$users" -ge 3 ] || no "only $users pipeline tests give source_version through source_version_config, expected ci_profile.sh, check_reproduction.sh and paper_checks.sh"

[ $fail -eq 0 ] && echo "source_version: every hash reaches Snakemake as its string; the workflow refuses the unquoted float"
exit $fail
