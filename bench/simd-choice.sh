#!/usr/bin/env bash
# Builds and runs bench/simd_choice.cpp (the pair test with Google Highway against xsimd 8.1) against a
# Release build's engine library. Usage: bench/simd-choice.sh BUILD_DIR   (needs libxsimd-dev)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-build}" && pwd)
[ -f /usr/include/xsimd/xsimd.hpp ] || { echo "simd-choice: needs libxsimd-dev (apt-get install libxsimd-dev)" >&2; exit 1; }
exe=$(mktemp -d)/simd_choice
g++ -std=c++20 -O3 -mavx2 -mfma -mbmi2 -ffp-contract=off -fno-math-errno -fno-trapping-math -fopenmp -I"$here/../src/dem" \
  -I"$build/src/dem/generated" -I/usr/include/eigen3 "$here/simd_choice.cpp" -o "$exe" \
  "$build/src/dem/libjanssen_dem.a" "$build/src/h5/libjanssen_h5.a" -lhwy -lyaml-cpp -lgsl -lgslcblas \
  $(pkg-config --libs hdf5-serial 2>/dev/null || echo -lhdf5_serial)
"$exe"
