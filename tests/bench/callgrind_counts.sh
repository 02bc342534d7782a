#!/usr/bin/env bash
# bench/callgrind-counts.sh with a stand-in valgrind (on PATH) that "collects" 81,920,000 instructions for each
# benchmark the filter makes bench_kernels run, and none where it runs nothing (as callgrind then reports
# Collected : 0). Every count must be non-zero and divided by its own divisor: 81,920,000 / 8000 = 10240 per
# particle of the 20^3 lattice, / 16000 = 5120 per particle for the two rebuilds, / 48000 = 1706 per contact
# (3 contacts a particle, 2 calls), / 8192 = 10000 per particle of the column. The step_column filter named
# BM_TimeStepColumn/16, which matched no benchmark once the column took the rolling model as a second argument
# (BM_TimeStepColumn/16/1): it printed 0 instructions. Usage: callgrind_counts.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -uo pipefail
src=$1; build=$2; work=$3
rm -rf "$work" && mkdir -p "$work/bin"
cat > "$work/bin/valgrind" <<'STUB'
#!/bin/bash
[ "${1:-}" = --version ] && { echo valgrind-stand-in; exit 0; }
while [ $# -gt 0 ] && [[ "$1" == --* ]]; do shift; done
exe=$1; shift
filter=$(printf '%s\n' "$@" | sed -n 's/^--benchmark_filter=//p')
runs=$("$exe" --benchmark_list_tests --benchmark_filter="$filter" 2>/dev/null | grep -c .)
echo "==1== Collected : $((runs * 81920000))" >&2
STUB
chmod +x "$work/bin/valgrind"
out=$(PATH="$work/bin:$PATH" bash "$src/bench/callgrind-counts.sh" "$build" 2>&1); rc=$?
echo "$out"
fail=0
expected="step per particle: 10240 instructions
step_open per particle: 10240 instructions
rebuild per particle: 5120 instructions
force per contact: 1706 instructions
step_column (cylinder + floor, gravity) per particle: 10000 instructions"
[ $rc = 0 ] && [ "$(grep instructions <<<"$out")" = "$expected" ] ||
  { echo "FAIL: expected exit 0 and the five counts"; echo "$expected"; fail=1; }
grep -q "CPU SIMD flags" <<<"$out" || { echo "FAIL: the CPU's SIMD flags must be printed beside the counts"; fail=1; }
exit $fail
