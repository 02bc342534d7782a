#!/usr/bin/env bash
# A dry run of the paper profile lists every case x repeat of the seed paper: the periodic box, the five
# diameters 8-24 d at mu = 0.3, the friction series 0.25-0.5 at D = 20 d (mu = 0.3 is the D20 case), the
# deep fill to 80,000 particles; four repeats each with the seeds 11-14. 10 cases x 4 repeats = 40 runs.
set -euo pipefail
cd "$SOURCE_DIR"
listing=$("$SNAKEMAKE" -n --config profile=paper results_dir="$WORK_DIR/dry" 2>&1)
status=0
for case in periodic D8 D12 D16 D20 D24 D20_mu0.25 D20_mu0.4 D20_mu0.5 D20_deep; do
  for seed in 11 12 13 14; do
    if ! grep -q "output: $WORK_DIR/dry/paper/runs/$case/seed$seed.h5" <<<"$listing"; then
      echo "paper dry run: missing $case seed $seed"; status=1
    fi
  done
done
runs=$(grep -c "^rule simulate:" <<<"$listing" || true)
[ "$runs" -eq 40 ] || { echo "paper dry run: $runs simulate jobs, expected 40"; status=1; }
grep -q "^rule paper:" <<<"$listing" || { echo "paper dry run: no paper job"; status=1; }
[ $status -eq 0 ] && echo "paper dry run: all 40 case x repeat runs listed"
exit $status
