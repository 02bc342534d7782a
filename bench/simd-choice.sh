#!/usr/bin/env bash
# Builds and runs bench/simd_choice.cpp (the pair test with Google Highway against xsimd 8.1) against a
# Release build's engine library. Usage: bench/simd-choice.sh BUILD_DIR   (needs libxsimd-dev)
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,3p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; -*)
  echo "simd-choice: unknown option '$1' (usage: bench/simd-choice.sh BUILD_DIR)" >&2; exit 1 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
[ -d "${1:-build}" ] || { echo "simd-choice: build folder '${1:-build}' not found (a Release build: make build)" >&2; exit 1; }
build=$(cd "${1:-build}" && pwd)
for lib in src/dem/libjanssen_dem.a src/h5/libjanssen_h5.a; do
  [ -f "$build/$lib" ] || { echo "simd-choice: $build/$lib not built (make build)" >&2; exit 1; }
done
[ -f /usr/include/xsimd/xsimd.hpp ] || { echo "simd-choice: needs libxsimd-dev (apt-get install libxsimd-dev)" >&2; exit 1; }
exe=$(mktemp -d)/simd_choice
g++ -std=c++20 -O3 -mavx2 -mfma -mbmi2 -ffp-contract=off -fno-math-errno -fno-trapping-math -fopenmp -I"$here/../src/dem" \
  -I"$build/src/dem/generated" -I/usr/include/eigen3 "$here/simd_choice.cpp" -o "$exe" \
  "$build/src/dem/libjanssen_dem.a" "$build/src/h5/libjanssen_h5.a" -lhwy -lyaml-cpp -lgsl -lgslcblas \
  $(pkg-config --libs hdf5-serial 2>/dev/null || echo -lhdf5_serial)
source "$here/common.sh"
machine_line "$build/src/app/dem"
"$exe"
