#!/usr/bin/env bash
# bench/common.sh, the helpers behind bench/run-performance.sh's summary and every script's machine line, on
# inputs worked out by hand:
#   elapsed_s: /usr/bin/time -v's "m:ss.ss" 1:15.23 is 75.23 s, "h:mm:ss" 1:02:03.46 is 3723.46 s;
#   minsec: 75.23 s is 1 min 15.2 s, 3723.46 s is 62 min 03.5 s, and 119.97 s is 2 min 00.0 s (the summary
#   used to round the seconds alone and print 1 min 60.0 s);
#   machine_line: the CPU's SIMD flags as /proc/cpuinfo lists them, and the level a dem binary reports.
# Usage: common_sh.sh SOURCE_DIR WORK_DIR
set -uo pipefail
src=$1; work=$2
rm -rf "$work" && mkdir -p "$work"
source "$src/bench/common.sh" || exit 1
fail=0
check() { [ "$2" = "$3" ] || { echo "FAIL: $1: got '$2', expected '$3'"; fail=1; }; }
printf '\tCommand being timed: "dem run"\n\tElapsed (wall clock) time (h:mm:ss or m:ss): 1:15.23\n\tMaximum resident set size (kbytes): 1\n' > "$work/short.log"
printf '\tElapsed (wall clock) time (h:mm:ss or m:ss): 1:02:03.46\n' > "$work/long.log"
check "elapsed_s of 1:15.23" "$(elapsed_s "$work/short.log")" 75.23
check "elapsed_s of 1:02:03.46" "$(elapsed_s "$work/long.log")" 3723.46
check "minsec 75.23" "$(minsec 75.23)" "1 min 15.2 s"
check "minsec 3723.46" "$(minsec 3723.46)" "62 min 03.5 s"
check "minsec 119.97" "$(minsec 119.97)" "2 min 00.0 s"
check "minsec 5" "$(minsec 5)" "0 min 05.0 s"
printf '#!/bin/sh\necho "x.yaml: valid scene"\necho "SIMD level                   stand-in (this CPU: up to stand-in; DEM_SIMD lowers it)"\n' > "$work/dem"
chmod +x "$work/dem"
line=$(DEM_SIMD=stand-in machine_line "$work/dem")
echo "$line"
flags=$(grep -m1 '^flags' /proc/cpuinfo | grep -ow -E 'avx2|fma|avx512f|avx512dq|avx512vl|avx512bw' | sort | tr '\n' ' ')
got=$(sed 's/.*CPU SIMD flags: \([^;]*\);.*/\1/' <<<"$line" | tr ' ' '\n' | grep . | sort | tr '\n' ' ')
check "the SIMD flags in the machine line" "$got" "$flags"
grep -q "; SIMD level in use: stand-in; DEM_SIMD=stand-in$" <<<"$line" ||
  { echo "FAIL: the machine line must give the level the dem binary reports and DEM_SIMD"; fail=1; }
grep -q "^# machine: $(nproc) cores, " <<<"$line" || { echo "FAIL: the machine line must give the cores"; fail=1; }
exit $fail
