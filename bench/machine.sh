# Sourced by bench/'s scripts (not run): the line that goes beside every figure they print, so that a figure
# copied into bench/BENCHMARKS.md carries the machine it was taken on.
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
