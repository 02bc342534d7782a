#!/usr/bin/env bash
# snakemake --lint must report nothing but the advice to add conda environments or containers: this
# project's software comes from Debian packages (scripts/install-deps.sh), and no conda channel or
# container registry is reachable from its machines, so that one lint cannot be acted on.
set -euo pipefail
cd "$SOURCE_DIR"
# (snakemake exits 1 whenever it has any lint to report; the check below decides)
out=$("$SNAKEMAKE" --lint json --config profile=ci results_dir="$WORK_DIR/lint" 2>/dev/null || true)
/usr/bin/python3 - "$out" <<'PY'
import json, sys
lints = json.loads(sys.argv[1])
allowed = "Specify a conda environment or container for each rule."
bad = []
for key in ("snakefiles", "rules"):
    for entry in lints.get(key, []):
        where = entry.get("for", {}).get("rule") or entry.get("for", {}).get("snakefile") or key
        bad += [(where, lint["title"]) for lint in entry.get("lints", []) if lint["title"] != allowed]
for where, title in bad:
    print(f"lint: {where}: {title}")
sys.exit(1 if bad else 0)
PY
echo "pipeline lint: clean apart from the conda/container advice"
