# Sourced by bench/'s scripts (not run).
#   machine_line [DEM_EXE]: the line that goes beside every figure they print, so that a figure copied into
#     bench/BENCHMARKS.md carries the machine it was taken on;
#   elapsed_s LOG: the wall time of a `/usr/bin/time -v` log in seconds; minsec SECONDS: "M min SS.s s";
#   check_packing_inputs NAME OLD NEW DIR SCENE: the A/B scripts' two bench_packing binaries and packing, or exit 1.
#
#   machine_line [DEM_EXE]
# prints "# machine: N cores, CPU model, date UTC, load; CPU SIMD flags: ...; SIMD level in use: L; DEM_SIMD=..".
# The level in use is what DEM_EXE (a `dem` binary) reports for the cylinder scene (`dem check`: DEM_SIMD if
# set, else the best level the CPU has); without DEM_EXE only DEM_SIMD is printed, and the script prints the
# level its program reports.
machine_simd_flags() {
  grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep -E '^(avx2|fma|avx512f|avx512dq|avx512vl|avx512bw)$' |
    tr '\n' ' ' | sed 's/ $//'
}
machine_line() {
  local level="" here
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  if [ -n "${1:-}" ] && [ -x "$1" ]; then
    level=$("$1" check "$here/../study/scenes/cylinder.yaml" 2>/dev/null | awk '/^SIMD level/ {print $3}' || true)
  fi
  echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')," \
       "$(date -u '+%Y-%m-%d %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg); CPU SIMD flags:" \
       "$(machine_simd_flags);${level:+ SIMD level in use: $level;} DEM_SIMD=${DEM_SIMD:-unset}"
}
# /usr/bin/time -v's "Elapsed (wall clock) time (h:mm:ss or m:ss): [H:]M:SS.ss" in seconds.
elapsed_s() {
  awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = 60 * s + p[i]; print s}' "$1"
}
# Seconds as minutes and seconds to a tenth, rounded once (in tenths), so that 119.97 s is 2 min 00.0 s and
# not 1 min 60.0 s.
minsec() {
  awk -v s="$1" 'BEGIN {d = int(s * 10 + 0.5); printf "%d min %02d.%d s", int(d / 600), int((d % 600) / 10), d % 10}'
}
# The A/B scripts' inputs (bench/ab-packing.sh, bench/ab-paired.sh): two executable bench_packing binaries and a
# packing directory with the scene and packing.data; NAME starts each message.
check_packing_inputs() {
  local name=$1 old=$2 new=$3 dir=$4 scene=$5 bin file
  for bin in "$old" "$new"; do
    [ -x "$bin" ] && [ -f "$bin" ] ||
      { echo "$name: '$bin' is not an executable bench_packing (cmake --build BUILD --target bench_packing)" >&2; exit 1; }
  done
  for file in "$scene" packing.data; do
    [ -f "$dir/$file" ] || { echo "$name: $dir/$file not found (write PACKING_DIR with bench/liggghts/convert.py)" >&2; exit 1; }
  done
}
