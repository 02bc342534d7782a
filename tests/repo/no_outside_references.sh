#!/usr/bin/env bash
# Fails if a tracked file refers to a file outside the repository: the physics specification lives in
# docs/physics.md, and a user's clone has nothing beside it (no folder beside it). Also checks that the
# specification the comments cite exists. Usage: no_outside_references.sh SOURCE_DIR
set -euo pipefail
root=${1:?usage: no_outside_references.sh SOURCE_DIR}
cd "$root"
[ -s docs/physics.md ] || { echo "FAIL: docs/physics.md is missing or empty" >&2; exit 1; }
# The patterns are assembled so that this file does not match itself.
dots='..'
outside="${dots}/shared"
bare_spec="shared"/"physics"
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  files() { git ls-files -z; }
else  # an exported tree without .git: every file but build outputs
  files() { find . -type f -not -path './build*' -not -path './.git/*' -not -path './results/*' -print0; }
fi
hits=$(files | xargs -0 grep -I -n -F -e "$outside" -e "$bare_spec" -- 2> /dev/null || true)
if [ -n "$hits" ]; then
  echo "FAIL: these lines refer to files outside the repository (cite docs/physics.md instead):" >&2
  echo "$hits" >&2
  exit 1
fi
echo "no tracked file refers to ${outside} or ${bare_spec}"
