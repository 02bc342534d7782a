#!/usr/bin/env bash
# The SLURM profile on a real scheduler: bring up a one-node SLURM cluster on this machine
# (scripts/slurm-local-cluster.sh), run the ci profile through it with the repository's profile
# (study/profiles/slurm, Snakemake's --slurm executor), and check that
#   (a) the jobs went through the scheduler: sacct lists one COMPLETED job per Snakemake job, under the
#       test account and partition, none failed, one simulate job per run of the ci profile, each with
#       its SLURM log;
#   (b) the results equal those of a local run (snakemake --cores 2) of the same profile, see same_results;
#   (c) the paper's PDF exists.
# The cluster is stopped on every exit (trap). Run by `make slurm-test`, or by ctest -L slurm in a build
# configured with -DJANSSEN_SLURM_TEST=ON. Needs root (it starts the daemons) and scripts/install-deps.sh slurm.
set -euo pipefail
SOURCE_DIR=${SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
BUILD_DIR=$(realpath -m "${BUILD_DIR:-$SOURCE_DIR/build}")
WORK_DIR=$(realpath -m "${WORK_DIR:-$BUILD_DIR/slurm-test}")
SNAKEMAKE=${SNAKEMAKE:-/usr/bin/snakemake}
PYTHON=/usr/bin/python3   # Debian's, the one with Snakemake's h5py and numpy
cd "$SOURCE_DIR"
t0=$(date +%s)
mkdir -p "$WORK_DIR"
local_out="$WORK_DIR/local-results"
slurm_out="$WORK_DIR/slurm-results"
rm -rf "$local_out" "$slurm_out"
export JANSSEN_SLURM_DIR=${JANSSEN_SLURM_DIR:-$WORK_DIR/cluster}
cluster=scripts/slurm-local-cluster.sh
fail() { echo "slurm test: $*" >&2; exit 1; }

# The local reference first: it also brings the programs up to date, so the SLURM run normally finds them
# built (should src/ change in between, the SLURM run rebuilds them as SLURM jobs, which the profile allows).
"$SNAKEMAKE" --cores 2 --config profile=ci results_dir="$local_out" build_dir="$BUILD_DIR" \
  > "$WORK_DIR/local.log" 2>&1 || { tail -40 "$WORK_DIR/local.log"; fail "the local reference run failed"; }
t1=$(date +%s)

trap '"$cluster" stop || echo "slurm test: stopping the cluster failed" >&2' EXIT
"$cluster" start
eval "$("$cluster" env)"   # SLURM_CONF and USER for sbatch, sacct and Snakemake
nodes_cpus=$(sinfo -h -o %c | head -n1)
since=$(date +%Y-%m-%dT%H:%M:%S)

# The repository's profile as a user runs it, with this site's account and partition. On the command line
# --default-resources replaces the profile's list, so it is given in full. --cores: the rules that use
# "all cores" (the builds, study_info) may ask no more than this node has. --max-status-checks-per-second 1:
# Snakemake's default for SLURM is 0.03 (3 sacct calls per 100 s, a long wait between a job's end and the
# next submission), which would dominate a test of short jobs; 7.21 resets any value above 1 to 0.03.
"$SNAKEMAKE" --profile study/profiles/slurm --cores "$nodes_cpus" \
  --config profile=ci results_dir="$slurm_out" build_dir="$BUILD_DIR" \
  --default-resources slurm_account=janssen slurm_partition=debug runtime=30 mem_mb=1000 \
  --max-status-checks-per-second 1 \
  > "$WORK_DIR/slurm.log" 2>&1 || {
    tail -60 "$WORK_DIR/slurm.log"; "$cluster" status || true; fail "the run through SLURM failed"; }
t2=$(date +%s)
status=0

# (a) The scheduler ran the jobs. sacct (accounting in slurmdbd), one line per job allocation.
sacct -X -n -P -S "$since" --format=JobID,JobName,State,Account,Partition,ExitCode > "$WORK_DIR/sacct.txt"
submitted=$(grep -c "has been submitted with SLURM jobid" "$WORK_DIR/slurm.log" || true)
jobs=$(wc -l < "$WORK_DIR/sacct.txt")
completed=$(awk -F'|' '$3 == "COMPLETED" && $4 == "janssen" && $5 == "debug" && $6 == "0:0"' "$WORK_DIR/sacct.txt" | wc -l)
expected_runs=$(find "$local_out/ci/runs" -name 'seed*.h5' | wc -l)
simulate=$(awk -F'|' '$2 ~ /^snakejob_simulate_/ && $3 == "COMPLETED"' "$WORK_DIR/sacct.txt" | wc -l)
echo "sacct: $jobs jobs, $completed completed (account janssen, partition debug, exit 0), $simulate simulate jobs"
[ "$submitted" -gt 0 ] || { echo "(a) Snakemake submitted no job to SLURM"; status=1; }
[ "$jobs" -eq "$submitted" ] || { echo "(a) sacct lists $jobs jobs, Snakemake submitted $submitted"; status=1; }
[ "$completed" -eq "$jobs" ] || { echo "(a) not every job completed:"; grep -v '|COMPLETED|' "$WORK_DIR/sacct.txt"; status=1; }
[ "$expected_runs" -gt 0 ] && [ "$simulate" -eq "$expected_runs" ] || {
  echo "(a) $simulate completed simulate jobs in sacct for $expected_runs runs of the ci profile"; status=1; }
# Each simulate job left its SLURM log, which names the job's output file.
while IFS='|' read -r id name _; do
  [[ $name == snakejob_simulate_* ]] || continue
  logf=".snakemake/slurm_logs/rule_simulate/$id.log"
  grep -q "$slurm_out/ci/runs/" "$logf" 2>/dev/null || { echo "(a) no SLURM log $logf naming a run of $slurm_out"; status=1; }
done < "$WORK_DIR/sacct.txt"

# (b) The same results as the local run. What "equal" means here:
#   - run files (HDF5): every dataset bitwise equal (same dtype, shape and bytes) and every attribute equal,
#     except wall_time_s (seconds the run took: a measurement of the machine, not a result). A run is
#     reproducible by design: same scene, overrides and seed with the same program give the same numbers,
#     whatever runs it (the kill-loop test relies on the same property).
#   - profile files (HDF5): the same, except source_run (the run file's path, which names the results dir).
#   - fits and the study (JSON): equal after the results directory in path strings is replaced by a
#     placeholder; numbers compared exactly, as they are computed by the same program from equal inputs.
#   - generated LaTeX (study/*.tex macros and tables, generated/*.tex): equal text, except
#     generated/info.tex (the date, the cores Snakemake was given, the runs' wall time) and generated/trade.tex
#     (the speed-accuracy trade's costs are the runs' CPU times).
#   - the trade's run files, where the profile has them (ci/trade/runs), as the run files above.
#   Figures are not compared (their metadata carry paths); they are drawn from the compared numbers.
same_results() {  # reference candidate
  "$PYTHON" - "$1" "$2" <<'EOF'
import json, pathlib, sys
import h5py

ref_root, cand_root = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
ignored_attrs = {"wall_time_s", "source_run"}
measured = {"info.tex", "trade.tex"}   # machine measurements, not results
problems = []

def attrs(obj):
    return {k: (v.tobytes() if hasattr(v, "tobytes") else v) for k, v in obj.attrs.items() if k not in ignored_attrs}

def h5_items(f):
    items = {"/": f}
    f.visititems(lambda name, obj: items.__setitem__(name, obj))
    return items

def compare_h5(rel):
    with h5py.File(ref_root / rel, "r") as a, h5py.File(cand_root / rel, "r") as b:
        ia, ib = h5_items(a), h5_items(b)
        if set(ia) != set(ib):
            problems.append(f"{rel}: objects differ: {sorted(set(ia) ^ set(ib))[:5]}")
            return
        for name, oa in ia.items():
            ob = ib[name]
            if attrs(oa) != attrs(ob):
                problems.append(f"{rel}:{name}: attributes differ")
            if isinstance(oa, h5py.Dataset):
                if oa.dtype != ob.dtype or oa.shape != ob.shape or oa[()].tobytes() != ob[()].tobytes():
                    problems.append(f"{rel}:{name}: data differ")

def normalise(value, root):
    if isinstance(value, dict):
        return {k: normalise(v, root) for k, v in value.items()}
    if isinstance(value, list):
        return [normalise(v, root) for v in value]
    if isinstance(value, str):
        return value.replace(str(root), "<results>")
    return value

def compare_json(rel):
    a = normalise(json.loads((ref_root / rel).read_text()), ref_root)
    b = normalise(json.loads((cand_root / rel).read_text()), cand_root)
    if a != b:
        problems.append(f"{rel}: JSON differs")

def compare_text(rel):
    if (ref_root / rel).read_bytes() != (cand_root / rel).read_bytes():
        problems.append(f"{rel}: text differs")

compared = 0
for kind, pattern, compare, required in [
        ("run", "ci/runs/*/*.h5", compare_h5, True), ("profile", "ci/profiles/*/*.h5", compare_h5, True),
        ("fit", "ci/fits/*.json", compare_json, True), ("study", "ci/study/*.json", compare_json, True),
        ("tex", "ci/study/*.tex", compare_text, True), ("tex", "ci/generated/*.tex", compare_text, True),
        ("trade run", "ci/trade/runs/*/*.h5", compare_h5, False)]:
    files = sorted(p.relative_to(ref_root) for p in ref_root.glob(pattern))
    if not files and required:
        problems.append(f"the reference has no {kind} files ({pattern})")
    for rel in files:
        if rel.name in measured:
            continue
        if not (cand_root / rel).exists():
            problems.append(f"{rel}: missing")
            continue
        compare(rel)
        compared += 1
for p in problems[:20]:
    print("   ", p)
print(f"    {compared} files compared, {len(problems)} differences")
sys.exit(1 if problems else 0)
EOF
}
echo "comparing the SLURM run's results with the local run's:"
same_results "$local_out" "$slurm_out" || { echo "(b) the SLURM run's results differ from the local run's"; status=1; }
# The comparison can fail: a copy of the SLURM results with one number changed must not pass.
control="$WORK_DIR/control"
rm -rf "$control" && cp -r "$slurm_out" "$control"
"$PYTHON" -c "
import h5py, sys
with h5py.File(sys.argv[1], 'r+') as f:
    d = f['particles/position_m']; x = d[()]; x[0, 0] = x[0, 0] + 1e-12; d[...] = x
" "$(find "$control/ci/runs" -name 'seed*.h5' | sort | head -n1)"
# (The copy's JSON names the SLURM results dir, so it differs too: the check is on the run file's line.)
if same_results "$local_out" "$control" > "$WORK_DIR/control.txt" || ! grep -q "particles/position_m: data differ" "$WORK_DIR/control.txt"; then
  echo "(b) the comparison did not notice a changed particle position"; status=1
fi
rm -rf "$control"

# (c) The paper.
pdf="$slurm_out/ci/paper/paper.pdf"
if [ -s "$pdf" ] && pages=$(pdfinfo "$pdf" 2>/dev/null | awk '/^Pages:/ {print $2}') && [ "${pages:-0}" -ge 4 ]; then
  echo "paper: $pdf, $pages pages"
else
  echo "(c) no paper PDF of at least 4 pages at $pdf"; status=1
fi

echo "times: local run $((t1 - t0)) s, cluster start and SLURM run $((t2 - t1)) s, total $(( $(date +%s) - t0 )) s"
[ $status -eq 0 ] && echo "slurm test: $jobs SLURM jobs completed ($simulate simulations); results equal the local run's"
exit $status
