#!/usr/bin/env bash
# Fails if README.md or docs/*.md name a source path of the project that does not exist, so that a move of
# files (src/dem's sub-folders: scene/, law/, boundary/, protocol/, search/, step/, observe/, io/) cannot leave
# the documentation pointing at files that are gone. Checked: paths under src/dem, src/h5, src/fit, src/app
# and tests/ (the project's own sources; other paths in the docs name build outputs, generated figures or
# files of other codes). A `*` in a path (`src/dem/law/scales.*`) must match at least one file.
# Usage: doc_paths_exist.sh SOURCE_DIR
set -euo pipefail
root=${1:?usage: doc_paths_exist.sh SOURCE_DIR}
cd "$root"
docs=(README.md docs/*.md)
# A path starts at a word boundary (not inside build/tests/..., $WORK_DIR/..., a URL) and ends before
# punctuation that closes a sentence.
paths=$(grep -ohP '(?<![\w/.$-])(?:src/(?:dem|h5|fit|app)|tests)/[\w./*-]*' "${docs[@]}" | sed 's/[.,]*$//' | sort -u)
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
