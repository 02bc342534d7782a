#!/usr/bin/env bash
# The engine's version string (src/dem's generated version.hpp, written into every run file) names the last
# commit that changed the engine's sources: a commit elsewhere must leave it, and the file, untouched (so that
# `dem` is not relinked and Snakemake keeps finished simulations), and a commit to src/dem must change it.
# Works on a scratch clone of the repository's committed HEAD, configured only (no build).
set -euo pipefail
: "${SOURCE_DIR:?}" "${WORK_DIR:?}"
work="$WORK_DIR/engine-version"
rm -rf "$work"
git -C "$SOURCE_DIR" rev-parse --git-dir > /dev/null 2>&1 || {
  echo "engine_version: $SOURCE_DIR is not a git checkout, so there is no commit to name" >&2; exit 1; }
git clone -q "$SOURCE_DIR" "$work/src"
cd "$work/src"
git config user.email test@example.invalid
git config user.name "engine version test"
header="$work/build/src/dem/generated/version.hpp"
configure() { cmake -S . -B "$work/build" -DJANSSEN_BUILD_TESTS=OFF -DJANSSEN_BUILD_BENCHMARKS=OFF > "$work/cmake.log" 2>&1; }
configure
first=$(cat "$header")
stamp=$(stat -c %Y "$header")
engine=$(git log -1 --format=%H -- src/dem src/h5 src/app CMakeLists.txt | cut -c1-12)
grep -q "+$engine\"" "$header" || { echo "FAIL: version.hpp does not name the engine's last commit $engine:"; cat "$header"; exit 1; }

sleep 1
echo "a note" >> README.md && git commit -qam "docs only"
configure
[ "$(cat "$header")" = "$first" ] || { echo "FAIL: a docs-only commit changed the engine version:"; cat "$header"; exit 1; }
[ "$(stat -c %Y "$header")" = "$stamp" ] || { echo "FAIL: a docs-only commit rewrote version.hpp"; exit 1; }

echo "// a comment" >> src/dem/law/scales.cpp
configure
grep -q -- "-dirty\"" "$header" || { echo "FAIL: an uncommitted engine change is not marked dirty:"; cat "$header"; exit 1; }
git commit -qam "engine change"
configure
now=$(git rev-parse HEAD | cut -c1-12)
grep -q "+$now\"" "$header" || { echo "FAIL: an engine commit did not move the version to $now:"; cat "$header"; exit 1; }
echo "engine_version: docs-only commits keep the engine version; engine changes move it"
