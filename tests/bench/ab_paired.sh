#!/usr/bin/env bash
# bench/ab-paired.sh on stand-in bench_packing programs whose time per particle-step depends only on the core
# they run on, so that the figures the script prints can be worked out by hand:
#   old: 60 ns on core 0, 90 ns on core 1;  new: 50 ns on core 0, 60 ns on core 1.
# With --reps 4, repetitions 1 and 3 put old on core 0 and new on core 1 (old/new = 60/60 = 1.0000), 2 and 4
# the other way round (90/50 = 1.8000): mean ratio with old on core 0 1.000, on core 1 1.800, and
# old/new = sqrt(1.000 x 1.800) = 1.342. Then: a binary that fails, or prints no time, is an error naming it
# (the script used to wait for neither and print old/new 0.0000 for an old binary that crashed); an odd
# --reps is refused (the two orientations would not be equally sampled); --help exits 0.
# Usage: ab_paired.sh SOURCE_DIR WORK_DIR
set -uo pipefail
src=$1; work=$2
if [ "$(nproc)" -lt 2 ] || ! command -v taskset > /dev/null; then echo "ab_paired: needs two cores and taskset"; exit 77; fi
rm -rf "$work" && mkdir -p "$work/pk"
touch "$work/pk/table1.yaml" "$work/pk/packing.data"
stub() {  # NAME NS_ON_CORE0 NS_ON_CORE1 [EXIT]
  cat > "$work/$1" <<STUB
#!/bin/bash
core=\$(awk '/^Cpus_allowed_list/ {print \$2}' /proc/\$\$/status)
[ -f "\$1" ] && [ -f "\$2" ] && [ "\$3 \$5 \$6" = "--steps --threads 1" ] || { echo "bad arguments: \$*" >&2; exit 9; }
echo "law = stand-in"
echo "simd_level = stand-in-level"
[ "${4:-0}" = 0 ] || { echo "stand-in crash" >&2; exit ${4:-0}; }
case \$core in 0) echo "ns_per_particle_step = $2" ;; 1) echo "ns_per_particle_step = $3" ;; *) echo "core \$core?" >&2; exit 8 ;; esac
STUB
  chmod +x "$work/$1"
}
stub old 60 90; stub new 50 60; stub crash 60 90 3
printf '#!/bin/sh\necho "law = mute"\n' > "$work/mute"; chmod +x "$work/mute"
fail=0
expect() {  # DESCRIPTION WANTED_RC(0 or nonzero) REGEX -- COMMAND...
  local what=$1 want=$2 regex=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  echo "--- $what (exit $rc)"; echo "$out"
  if { [ "$want" = 0 ] && [ $rc -ne 0 ]; } || { [ "$want" != 0 ] && [ $rc -eq 0 ]; } || ! grep -Eq -- "$regex" <<<"$out"; then
    echo "FAIL: $what: expected exit ${want/nonzero/non-zero} and output matching /$regex/"; fail=1
  fi
  if [ "$want" != 0 ] && grep -q "^old/new" <<<"$out"; then echo "FAIL: $what: printed a ratio"; fail=1; fi
}
ab="$src/bench/ab-paired.sh"
expect "the worked-out ratio" 0 'old/new, 1 thread, paired: 1\.342x \(old on core 0: 1\.000, on core 1: 1\.800\)' -- \
  bash "$ab" "$work/old" "$work/new" "$work/pk" --reps 4 --steps 10
out=$(bash "$ab" "$work/old" "$work/new" "$work/pk" --reps 4 --steps 10 2>&1)
[ "$(grep -c 'old/new 1.0000$' <<<"$out")" = 2 ] && [ "$(grep -c 'old/new 1.8000$' <<<"$out")" = 2 ] ||
  { echo "FAIL: expected two pairs at 1.0000 and two at 1.8000"; fail=1; }
grep -q "CPU SIMD flags" <<<"$out" && grep -q "SIMD level in use: old stand-in-level, new stand-in-level" <<<"$out" ||
  { echo "FAIL: the CPU flags and the SIMD level in use must be printed beside the figures"; fail=1; }
expect "an old binary that crashes" nonzero "the old binary failed \(exit 3" -- \
  bash "$ab" "$work/crash" "$work/new" "$work/pk" --reps 2 --steps 10
expect "a new binary that crashes" nonzero "the new binary failed \(exit 3" -- \
  bash "$ab" "$work/old" "$work/crash" "$work/pk" --reps 2 --steps 10
expect "a binary that prints no time" nonzero "the new binary printed no ns_per_particle_step" -- \
  bash "$ab" "$work/old" "$work/mute" "$work/pk" --reps 2 --steps 10
expect "an odd number of repetitions" nonzero "--reps '3': expected a positive even number" -- \
  bash "$ab" "$work/old" "$work/new" "$work/pk" --reps 3
expect "a missing packing" nonzero "nothing/table1.yaml not found" -- \
  bash "$ab" "$work/old" "$work/new" "$work/nothing"
expect "--help" 0 "^Usage: bench/ab-paired.sh OLD_BENCH NEW_BENCH PACKING_DIR" -- bash "$ab" --help
exit $fail
