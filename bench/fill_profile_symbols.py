#!/usr/bin/python3
"""Groups a `perf report --no-children --sort symbol --stdio -q` listing (stdin) into the phases of a step.

Usage: perf report ... | python3 fill_profile_symbols.py TOTAL_CPU_S
Prints, per group, the share of all samples and that share of the run's CPU time (TOTAL_CPU_S, from
fill_profile's table). Sampled self time: a function inlined into another counts to the one it was inlined
into, and the first matching rule below wins (so CompiledForceModel::kick_particles is integration, not the
pair loop). The unclassified symbols above 0.3 % are listed so that a missing rule shows.
"""
import re
import sys

# (group, kind, pattern on the symbol); first match wins.
RULES = [
    ("integration (kicks, drift)", "physics", r"KickDrift|kick_particles|System::drift|half_kick"),
    ("neighbour rebuilds", "physics", r"NeighborList::|update_neighbors|bin_particles|refresh_equal_spheres|"
                                      r"resize_pair_buffers|System::reorder"),
    ("overlap / blow-up checks", "protocol", r"check_overlaps|check_state"),
    ("energy checks", "protocol", r"elastic_energy_J|potential_energy_J|check_energy_growth|kinetic_energy_J|"
                                  r"translational_energy_J"),
    ("pair loop (law, sweep, flush)", "physics", r"evaluate_batch|::flush|sweep_block|SweepPairs|::passes<|"
                                                 r"finish_block|CompiledForceModel|Contact|RollingTorque"),
    ("insertion", "protocol", r"insert_batch|gsl_"),
    ("HDF5 output", "protocol", r"^H5|hdf5|deflate|inflate|adler|crc32"),
    ("measurements", "protocol", r"take_snapshot|boundary_forces|packing_measurements|record_batch|particle_stress"),
]


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return
    try:
        total = float(sys.argv[1]) if len(sys.argv) == 2 else None
    except ValueError:
        total = None
    if total is None:
        sys.exit("usage: perf report ... | fill_profile_symbols.py TOTAL_CPU_S (see --help)")
    groups = {name: 0.0 for name, _, _ in RULES}
    kinds = {name: kind for name, kind, _ in RULES}
    kernel = other = 0.0
    unclassified = []
    for line in sys.stdin:
        m = re.match(r"\s*([0-9.]+)%\s+\[(.)\]\s+(.*?)\s*(?:-\s+-\s*)?$", line)
        if not m:
            continue
        share, space, symbol = float(m.group(1)), m.group(2), m.group(3)
        if space == "k":
            kernel += share
            continue
        for name, _, pattern in RULES:
            if re.search(pattern, symbol):
                groups[name] += share
                break
        else:
            other += share
            if share >= 0.3:
                unclassified.append((share, symbol))
    print("\n# the same run sampled by perf (499 Hz, self time by symbol); cpu_s = share x total CPU time")
    print(f"{'symbol group':<32} {'kind':<9} {'share':>8} {'cpu_s':>9}")
    rows = sorted(groups.items(), key=lambda kv: -kv[1])
    for name, share in rows:
        print(f"{name:<32} {kinds[name]:<9} {share:7.2f}% {share / 100 * total:9.2f}")
    print(f"{'kernel (page faults, timers)':<32} {'-':<9} {kernel:7.2f}% {kernel / 100 * total:9.2f}")
    print(f"{'other (libc, loader, unnamed)':<32} {'-':<9} {other:7.2f}% {other / 100 * total:9.2f}")
    for share, symbol in unclassified:
        print(f"#   unclassified {share:5.2f}%  {symbol[:100]}")


if __name__ == "__main__":
    main()
