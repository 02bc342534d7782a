#!/usr/bin/env bash
# Every file the pipeline writes under results/ is an output Snakemake knows, so that --delete-all-output
# removes it and a rerun replaces it: dem run's ParaView description (RUN.xdmf) is not written by the
# pipeline's runs (rule simulate passes --no-xdmf) and is rule xdmf's output, made on request
# (docs/run-file.md, "RUN.xdmf"). A dry run, no simulation.
set -uo pipefail
cd "$SOURCE_DIR"
dry="$WORK_DIR/xdmf_rule"
fail=0
listing=$("$SNAKEMAKE" -n -p --config profile=ci results_dir="$dry" 2>&1) ||
  { echo "dry run failed: $(tail -3 <<<"$listing")"; exit 1; }
jobs=$(grep -c "^rule simulate:" <<<"$listing" || true)
commands=$(grep -E "/dem run .*--out $dry/ci/runs/" <<<"$listing" || true)
[ "$jobs" -gt 0 ] && [ "$(grep -c . <<<"$commands")" -eq "$jobs" ] ||
  { echo "$jobs simulate jobs, but $(grep -c . <<<"$commands") dem run commands in the dry run"; exit 1; }
without=$(grep -v -- " --no-xdmf " <<<"$commands" || true)
[ -z "$without" ] || { echo "simulate jobs that write RUN.xdmf beside the run, a file no rule declares:"; echo "$without"; fail=1; }
! grep -q "^rule xdmf:" <<<"$listing" || { echo "the default target makes ParaView descriptions (no figure reads them)"; fail=1; }
# The description of one run on request: rule xdmf, from that run.
run=$(grep -oE "output: $dry/ci/runs/[^/]+/seed[0-9]+\.h5" <<<"$listing" | head -1 | sed 's/^output: //')
target=${run%.h5}.xdmf
one=$("$SNAKEMAKE" -n -p "$target" --config profile=ci results_dir="$dry" 2>&1) ||
  { echo "dry run of $target failed: $(tail -3 <<<"$one")"; exit 1; }
grep -q "^rule xdmf:" <<<"$one" && grep -q "output: $target\$" <<<"$one" &&
  grep -qE "/dem xdmf $run( |\$)" <<<"$one" ||
  { echo "no rule xdmf job writing $target with dem xdmf $run:"; echo "$one" | head -30; fail=1; }
[ $fail -eq 0 ] && echo "xdmf rule: $jobs simulate jobs with --no-xdmf; $target is rule xdmf's"
exit $fail
