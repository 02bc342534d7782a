#!/usr/bin/env bash
# A stand-in for bench_digest that shows simd_levels.sh failing where it must: it prints a digest that
# depends on DEM_SIMD and FAKE_DIGEST_DIFFERS_AT (a level that gives other bits), and refuses avx512 as
# the program does on a CPU without it.
if [ "${DEM_SIMD:-}" = avx512 ]; then
  echo "terminate called after throwing an instance of 'std::invalid_argument'" >&2
  echo "  what():  DEM_SIMD = 'avx512': this CPU supports at most 'avx2'" >&2
  exit 134
fi
if [ "${DEM_SIMD:-}" = "${FAKE_DIGEST_DIFFERS_AT:-none}" ]; then echo "all 00000000000000bb"; else echo "all 00000000000000aa"; fi
