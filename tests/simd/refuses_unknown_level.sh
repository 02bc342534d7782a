#!/usr/bin/env bash
# A program that reads DEM_SIMD (step/contact_batch.cpp: baseline, avx2 or avx512) refuses a value that is none of
# them as dem does: exit 1 and a message naming DEM_SIMD, the value and the expected values; not an uncaught
# exception (bench_digest and bench_kernels terminated with a core dump, exit 134).
# Usage: refuses_unknown_level.sh PROGRAM [ARGS...]
set -uo pipefail
[ $# -ge 1 ] || { echo "usage: $0 PROGRAM [ARGS...]"; exit 2; }
err=$(DEM_SIMD=scalar "$@" 2>&1 >/dev/null)
rc=$?
fail=0
[ $rc -eq 1 ] || { echo "FAIL: $1 with DEM_SIMD=scalar exits $rc, expected 1"; fail=1; }
grep -qF "DEM_SIMD = 'scalar': expected baseline, avx2 or avx512" <<<"$err" ||
  { echo "FAIL: $1 does not name DEM_SIMD, the value and the expected values"; fail=1; }
grep -q "terminate called" <<<"$err" && { echo "FAIL: $1 terminated on an uncaught exception"; fail=1; }
[ $fail -eq 0 ] && echo "$(basename "$1") refuses DEM_SIMD=scalar: $err"
[ $fail -eq 0 ] || echo "its error output: $err"
exit $fail
