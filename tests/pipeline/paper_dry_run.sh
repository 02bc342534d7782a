#!/usr/bin/env bash
# A dry run of the paper profile lists every case x repeat of the seed paper: the periodic box, the five
# diameters 8-24 d at mu = 0.3, the friction series 0.25-0.5 at D = 20 d (mu = 0.3 is the D20 case), the
# deep fill to 80,000 particles; four repeats each with the seeds 11-14. 10 cases x 4 repeats = 40 runs.
# Then the speed-accuracy trade's runs, as many as study/config.yaml's trade entry for the paper asks for.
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
# The speed-accuracy trade (study/rules/trade.smk): the reference and every knob value that needs its own
# simulation, each with the trade's repeats, counted from study/config.yaml (slab height, assignment and
# repeats reuse the reference runs).
expected_trade=$(/usr/bin/python3 - <<'PY'
import yaml
t = yaml.safe_load(open("study/config.yaml"))["trade"]["profiles"]["paper"]
reuse = {"slab_height_d", "assignment", "repeats"}
print((1 + sum(len(v) for k, v in t["knobs"].items() if k not in reuse)) * t["repeats"])
PY
)
trade_runs=$(grep -c "^rule trade_simulate:" <<<"$listing" || true)
[ "$trade_runs" -eq "$expected_trade" ] || { echo "paper dry run: $trade_runs trade_simulate jobs, expected $expected_trade"; status=1; }
for seed in 11 12 13 14; do
  grep -q "output: $WORK_DIR/dry/paper/trade/runs/ref/seed$seed.json" <<<"$listing" || {
    echo "paper dry run: missing the trade reference, seed $seed"; status=1; }
done
grep -q "^rule fig_trade:" <<<"$listing" || { echo "paper dry run: no trade figure job"; status=1; }
[ $status -eq 0 ] && echo "paper dry run: all 40 case x repeat runs and $expected_trade trade runs listed"
exit $status
