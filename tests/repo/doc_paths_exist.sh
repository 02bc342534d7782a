#!/usr/bin/env bash
# Fails if README.md, docs/*.md or bench/BENCHMARKS.md name a path of the repository that does not exist, so that a move of
# files (src/dem's sub-folders: scene/, law/, boundary/, protocol/, search/, step/, observe/, io/) cannot leave
# the documentation pointing at files that are gone. Checked: paths under src/dem, src/h5, src/fit, src/app,
# tests/, bench/, scripts/, study/, figures/, scenes/, paper/, reproduction/, docs/ and .ci/ (the project's own
# files). A build output or a generated file is named with its folder (build/bench/bench_digest,
# results/<profile>/figures/...), which is not checked; written as if it were in the source tree
# (bench/bench_digest), it fails. A `*` in a path (`src/dem/law/scales.*`) must match at least one file.
# Usage: doc_paths_exist.sh SOURCE_DIR
set -euo pipefail
root=${1:?usage: doc_paths_exist.sh SOURCE_DIR}
cd "$root"
docs=(README.md docs/*.md)
[ ! -f bench/BENCHMARKS.md ] || docs+=(bench/BENCHMARKS.md)  # its commands and prose name files too
# A path starts at a word boundary (not inside build/tests/..., $WORK_DIR/..., a URL) and ends before
# punctuation that closes a sentence.
paths=$(grep -ohP '(?<![\w/.$-])(?:src/(?:dem|h5|fit|app)|tests|bench|scripts|study|figures|scenes|paper|reproduction|docs|\.ci)/[\w./*-]*' "${docs[@]}" | sed 's/[.,]*$//' | sort -u)
[ -n "$paths" ] || { echo "FAIL: no source path found in ${docs[*]} (is the pattern still right?)" >&2; exit 1; }
missing=0
checked=0
while read -r path; do
  checked=$((checked + 1))
  if ! compgen -G "$path" > /dev/null; then
    echo "FAIL: $(grep -lF -- "$path" "${docs[@]}" | tr '\n' ' ')names $path, which does not exist" >&2
    missing=1
  fi
done <<< "$paths"
[ "$missing" = 0 ] || exit 1
echo "all $checked source paths named in ${docs[*]} exist"
