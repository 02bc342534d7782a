"""Every test that runs Snakemake jobs (not a dry run) with build_dir="$BUILD_DIR" either runs alone (RUN_SERIAL)
or requires the fixture pipeline_programs (programs.sh), which makes dem and janssen-fit current there first.
Otherwise the workflow's build rules can rerun beside other tests (rule build_fit follows dem's mtime) and
Snakemake deletes the program before the job: janssen-fit was missing for about 3 s while the fitter's tests ran.
Usage: shared_tree_builds.py BUILD_DIR (reads the tests' properties from ctest --show-only=json-v1)."""
import json
import re
import subprocess
import sys

build = sys.argv[1]
doc = json.loads(subprocess.run(["ctest", "--test-dir", build, "--show-only=json-v1"], check=True,
                                capture_output=True, text=True).stdout)
bad, seen = [], 0
for test in doc["tests"]:
    command = test.get("command") or []
    scripts = [c for c in command if c.endswith(".sh") and "/tests/pipeline/" in c]
    if not scripts or scripts[0].endswith("/programs.sh"):
        continue
    text = open(scripts[0]).read().replace("\\\n", " ")  # one line per command
    runs = [line for line in text.splitlines() if '"$SNAKEMAKE"' in line and 'build_dir="$BUILD_DIR"' in line
            and not re.search(r"\s(-n|--dry-run|--lint|--summary)\b", line)]
    if not runs:
        continue
    seen += 1
    props = {p["name"]: p["value"] for p in test.get("properties", [])}
    serial = props.get("RUN_SERIAL") in (True, "TRUE", "ON", "1")
    fixtures = props.get("FIXTURES_REQUIRED") or []
    if not serial and "pipeline_programs" not in fixtures:
        bad.append(f"{test['name']}: runs Snakemake jobs in {build} beside other tests without the fixture "
                   f"pipeline_programs: {runs[0].strip()[:100]}")
if seen == 0:
    bad.append("no test runs Snakemake jobs with build_dir=\"$BUILD_DIR\": the check found nothing to check")
print("\n".join(bad) if bad else f"{seen} tests run Snakemake jobs in the shared build tree: each alone or after the fixture")
sys.exit(1 if bad else 0)
