#!/usr/bin/env bash
# Every SIMD level this CPU offers gives the same bits: bench_digest (36 short scenes, every contact model
# and boundary set) at each level forced with DEM_SIMD, on 1 and 2 threads, and on 2 threads with
# System::advance in chunks of 37, must print one digest. Small blocks and no size threshold for threads
# (DEM_SWEEP_BLOCK_PARTICLES=64, DEM_MIN_PARALLEL_PARTICLES=1), so that the small scenes really run threaded
# and span several sweep blocks. A level the CPU lacks is named in the output (the program refuses it);
# with only one level there is nothing to compare: the test says so and exits 77 (CTest reports it skipped).
# Usage: simd_levels.sh DIGEST_PROGRAM [STEPS]   (the test registers bench_digest; default 400 steps)
set -uo pipefail
digest_program=$1
steps=${2:-400}
export DEM_SWEEP_BLOCK_PARTICLES=64 DEM_MIN_PARALLEL_PARTICLES=1
# Threads that wait sleep instead of spinning: on a shared 2-core machine spinning threads slow these
# small scenes down tenfold (the result does not depend on it).
export OMP_WAIT_POLICY=passive
reference=""; reference_run=""; levels_run=0; failed=0
for level in baseline avx2 avx512; do
  for run in "1 thread" "2 threads" "2 threads, chunks of 37"; do
    threads=${run%% *}
    args=("$steps"); [[ $run == *chunks* ]] && args+=(37)
    if ! out=$(DEM_SIMD=$level OMP_NUM_THREADS=$threads "$digest_program" "${args[@]}" 2>&1); then
      if grep -q "supports at most" <<< "$out"; then
        echo "NOTE: SIMD level $level is not on this CPU ($(grep -o "supports at most '[a-z0-9]*'" <<< "$out")): not tested"
        continue 2
      fi
      echo "FAIL: $level, $run: the digest program failed:"; echo "$out"; exit 1
    fi
    digest=$(awk '/^all / {print $2}' <<< "$out")
    [ -n "$digest" ] || { echo "FAIL: $level, $run: no 'all' line in the output:"; echo "$out"; exit 1; }
    echo "$level, $run: $digest"
    if [ -z "$reference" ]; then
      reference=$digest; reference_run="$level, $run"
    elif [ "$digest" != "$reference" ]; then
      echo "FAIL: $level, $run gives $digest, $reference_run gave $reference"; failed=1
    fi
  done
  levels_run=$((levels_run + 1))
done
if [ "$levels_run" -lt 2 ]; then echo "SKIP: only $levels_run SIMD level runs on this CPU: nothing to compare"; exit 77; fi
[ "$failed" = 0 ] && echo "all $levels_run levels give $reference"
exit "$failed"
