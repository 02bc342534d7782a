#!/usr/bin/env bash
# The fixture of the tests that run Snakemake jobs with build_dir=$BUILD_DIR (the tree every other test runs the
# programs from): the workflow's own build rules bring dem and janssen-fit up to date there first, alone
# (RUN_SERIAL). Snakemake deletes a job's output before the job, and rule build_fit follows dem's mtime (an
# engine-only rebuild leaves janssen-fit older than dem), so run beside the other tests it removed janssen-fit
# for about 3 s (measured: pipeline_paths_with_spaces after `touch src/dem/...; cmake --build build --target
# dem`), and the fitter's tests running then failed. After this, those runs find both programs current.
set -euo pipefail
cd "$SOURCE_DIR"
"$SNAKEMAKE" --cores 2 --config profile=ci results_dir="$WORK_DIR/programs" build_dir="$BUILD_DIR" \
  -- "$BUILD_DIR/src/app/dem" "$BUILD_DIR/src/fit/janssen-fit" > "$WORK_DIR/programs.log" 2>&1 || {
  tail -40 "$WORK_DIR/programs.log"; exit 1; }
# Nothing left for a later run to rebuild (the same call, dry: no job).
left=$("$SNAKEMAKE" -n --cores 2 --config profile=ci results_dir="$WORK_DIR/programs" build_dir="$BUILD_DIR" \
  -- "$BUILD_DIR/src/app/dem" "$BUILD_DIR/src/fit/janssen-fit" 2>&1)
grep -q "^rule build_" <<<"$left" && { echo "the build rules would still run: $left"; exit 1; }
echo "dem and janssen-fit are current in $BUILD_DIR for the workflow's rules"
