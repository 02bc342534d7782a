#!/usr/bin/env bash
# Checks of the paper the ci profile built (tests/pipeline/ci_profile.sh leaves it in $WORK_DIR/ci-results):
# the LaTeX log, non-finite numbers in the generated files, numbers typed into the prose, figures referenced
# from the text (paper_checks.py), and a byte-identical PDF when the paper is rebuilt from the same results
# (the build takes SOURCE_DATE_EPOCH from the data, study/rules/paper.smk).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/snakemake_config.sh"  # source_version_config
# Snakemake runs on the snapshot of the tree that made these results, with its version (ci_profile.sh): in the tree
# itself, an edit or a commit since then would rerun jobs (study_info's version, dates) and change the results.
[ -d "$WORK_DIR/ci-source" ] || { echo "no snapshot at $WORK_DIR/ci-source: run the ci profile first (ctest -R pipeline_ci_profile)"; exit 1; }
version=$(cat "$WORK_DIR/ci-source.version")
cd "$WORK_DIR/ci-source"
out="$WORK_DIR/ci-results"
pdf="$out/ci/paper/paper.pdf"
[ -s "$pdf" ] || { echo "no paper at $pdf: run the ci profile first (ctest -R pipeline_ci_profile)"; exit 1; }
status=0
/usr/bin/python3 tests/pipeline/paper_checks.py "$out/ci/paper/build" "$out/ci/figures" \
  tests/pipeline/prose_numbers_allow.txt || status=1
before=$(sha256sum "$pdf" | cut -d' ' -f1)
sleep 1  # a rebuild in another second: a PDF that embedded the time of the build would differ
"$SNAKEMAKE" --cores 1 --forcerun paper --config profile=ci results_dir="$out" build_dir="$BUILD_DIR" "$(source_version_config "$version")" \
  > "$WORK_DIR/paper-rebuild.log" 2>&1 || { tail -20 "$WORK_DIR/paper-rebuild.log"; exit 1; }
after=$(sha256sum "$pdf" | cut -d' ' -f1)
if [ "$before" != "$after" ]; then
  echo "the PDF rebuilt from the same results differs ($before, then $after)"; status=1
fi
[ $status -eq 0 ] && echo "paper checks pass; the rebuilt PDF is byte-identical ($after)"
exit $status
