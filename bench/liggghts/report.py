#!/usr/bin/python3
"""Summary of bench/liggghts/compare.sh: reads its results.txt and the logs it names, checks that both codes
simulated the same thing, prints the figures and, last, the ratio ours/LIGGGHTS. Exit code 1 if a check fails.
Also writes ratios.tsv beside RESULTS.txt, the last lines in machine-readable form (bench/issue19-avx2.sh reads
it): a header, then per thread/rank count "threads ours_ns liggghts_ns liggghts_over_ours checks" (tab
separated; ns per particle-step of the lowest repetition; checks: ok or failed, the agreement checks above)."""
import os
import re
import sys


def ours(log):
    v = {}
    for line in open(log):
        m = re.match(r"^(\w+) = (.*)$", line.strip())
        if m:
            v[m.group(1)] = m.group(2)
    return {
        "ns": float(v["ns_per_particle_step"]), "cpu_ns": float(v["cpu_ns_per_particle_step"]),
        "n": int(float(v["particles"])), "floor_N": float(v["floor_force_N"]), "pairs": int(v["pair_contacts"]),
        "floor": int(v["floor_contacts"]), "cyl": int(v["cylinder_contacts"]), "rss_kb": int(v["time_maxrss_kb"]),
        "listed": float(v["listed_pairs_per_particle"]), "rebuilds": int(v["rebuilds"]),
        "cpp": float(v["contacts_per_particle"]), "law": v["law"], "steps": int(v["steps"]),
        "simd": v.get("simd_level", "not printed"),
        "start": (float(v["start_floor_force_N"]), int(v["start_pair_contacts"]), int(v["start_floor_contacts"]),
                  int(v["start_cylinder_contacts"])),
    }


def liggghts(log):
    text = open(log).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        raise SystemExit(f"report: no loop time in {log}")
    loop, procs, steps, n = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$", text, re.M)
    last = [r for r in rows if int(r[0]) == steps][-1]
    first = [r for r in rows if int(r[0]) == 0][0]
    rss = sum(int(k) for k in re.findall(r"time_maxrss_kb = (\d+)", text))
    # CPU time of the loop: the process's user + system time less that of a 0-step run (the setup)
    cpu = sum(float(u) + float(s) for u, s in re.findall(r"time_cpu_s = (\S+) (\S+)", text))
    setup = log.split(".rep")[0].replace("liggghts-", "liggghts-setup-") + ".log"
    try:
        cpu -= sum(float(u) + float(s) for u, s in re.findall(r"time_cpu_s = (\S+) (\S+)", open(setup).read()))
    except OSError:
        cpu = float("nan")
    builds = re.search(r"Neighbor list builds = (\d+)", text)
    neighs = re.search(r"Ave neighs/atom = ([0-9.]+)", text)
    return {
        "ns": 1e9 * loop / (n * steps), "cpu_ns": 1e9 * cpu / (n * steps), "n": n, "floor_N": float(last[3]),
        "start": (float(first[3]), round(float(first[4]) / 2), round(float(first[5])), round(float(first[6]))),
        "pairs": round(float(last[4]) / 2), "floor": round(float(last[5])), "cyl": round(float(last[6])),
        "rss_kb": rss, "rebuilds": int(builds.group(1)) if builds else -1,
        "listed": float(neighs.group(1)) if neighs else float("nan"),
    }


if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
    print(__doc__.strip() + "\n\nUsage: report.py RESULTS.txt   (compare.sh runs it in its output folder)")
    sys.exit(0)
if len(sys.argv) != 2 or sys.argv[1].startswith("-"):
    sys.exit("usage: report.py RESULTS.txt (see --help)")
cases = {}
loads = {}
for line in open(sys.argv[1]):
    _, name, threads, rep, log, load = line.split()
    r = ours(log) if name.startswith("ours") else liggghts(log)
    r["load"] = float(load.split("=")[1])
    cases.setdefault((name, int(threads)), []).append(r)

best = {k: min(v, key=lambda r: r["ns"]) for k, v in cases.items()}
print("\ncase                threads  ns/particle-step (each repetition, load after)   cpu ns   peak RSS   bytes/particle")
for (name, t), runs in cases.items():
    b = best[(name, t)]
    each = ", ".join(f"{r['ns']:.0f} (load {r['load']:.1f})" for r in runs)
    print(f"{name:18s} {t:4d}    {b['ns']:8.1f}   [{each}]   {b['cpu_ns']:7.1f}   {b['rss_kb'] / 1024:6.1f} MB"
          f"   {1024 * b['rss_kb'] / b['n']:8.0f}")
print("(ns: wall time of the timed steps; cpu ns: CPU time of all threads/ranks in them, for LIGGGHTS the process"
      " time less that of a 0-step run; peak RSS: the whole process, summed over ranks for LIGGGHTS; bytes/particle"
      " = peak RSS / N)")

ok = True
ref = cases.get(("ours-matched", 1), [None])[0]
if ref:
    print(f"\nparticles {ref['n']}, law {ref['law']}, SIMD level {ref['simd']}, listed pairs per particle {ref['listed']:.2f}, "
          f"rebuilds in the timed steps {ref['rebuilds']}, contacts per particle {ref['cpp']:.3f}")
    if ("ours-table1", 1) in cases:
        t1 = cases[("ours-table1", 1)][0]
        print(f"Table 1 law: contacts per particle {t1['cpp']:.3f}, rebuilds {t1['rebuilds']}, floor force "
              f"{t1['floor_N']:.6g} N")
    for t in (2,):
        o = cases.get(("ours-matched", t), [None])[0]
        if o and o["floor_N"] != ref["floor_N"]:
            print(f"CHECK FAILED: ours with {t} threads gives floor force {o['floor_N']!r} != {ref['floor_N']!r} (1 thread)")
            ok = False
    lg = cases.get(("liggghts", 1), [None])[0]
    if lg:
        print("\nagreement (ours with 1 thread vs LIGGGHTS with 1 and 2 ranks), loaded packing (step 0) and after the"
              " timed steps:")
        for ranks in (1, 2):
            if ("liggghts", ranks) not in cases:
                continue
            lg = cases[("liggghts", ranks)][0]
            s0, l0 = ref["start"], lg["start"]
            rel0 = abs(s0[0] - l0[0]) / abs(l0[0])
            good0 = rel0 <= 0.01 and s0[1:] == l0[1:]
            rel = abs(ref["floor_N"] - lg["floor_N"]) / abs(lg["floor_N"])
            dc = max(abs(ref[k] - lg[k]) / max(lg[k], 1) for k in ("pairs", "floor", "cyl"))
            good = rel <= 0.01 and dc <= 1e-3
            ok &= good0 and good
            print(f"  {ranks} rank(s), step 0: floor force ours {s0[0]:.10g} N, LIGGGHTS {l0[0]:.10g} N (difference "
                  f"{100 * rel0:.2g} %); contacts pair/floor/cylinder ours {s0[1]}/{s0[2]}/{s0[3]}, LIGGGHTS "
                  f"{l0[1]}/{l0[2]}/{l0[3]}  {'OK' if good0 else 'FAILED'}")
            print(f"  {ranks} rank(s), step {ref.get('steps', 'N')}: floor force ours {ref['floor_N']:.8g} N, LIGGGHTS "
                  f"{lg['floor_N']:.8g} N (difference {100 * rel:.4f} %); contacts ours {ref['pairs']}/{ref['floor']}/"
                  f"{ref['cyl']}, LIGGGHTS {lg['pairs']}/{lg['floor']}/{lg['cyl']} (largest difference "
                  f"{100 * dc:.3f} %)  {'OK' if good else 'FAILED'} (1 % in force, 0.1 % in counts)")
for name in ("ours-matched", "ours-table1", "liggghts"):
    if (name, 1) in best and (name, 2) in best:
        print(f"{name}: 2 vs 1 thread(s)/rank(s): {best[(name, 1)]['ns'] / best[(name, 2)]['ns']:.2f}x faster")
if ("liggghts", 1) in best:
    print("")
    for t in (1, 2):
        if ("ours-matched", t) in best and ("liggghts", t) in best:
            o, lg = best[("ours-matched", t)], best[("liggghts", t)]
            # LIGGGHTS' CPU time is its process time less that of a 0-step run: on a tiny check case (a few
            # hundred particles, 100 steps) the difference can round to 0, so the ratio is then not given.
            cpu_ratio = f"{o['cpu_ns'] / lg['cpu_ns']:.3f}" if lg['cpu_ns'] > 0 else "n/a (timed steps too short)"
            print(f"ratio ours/LIGGGHTS, {t} thread(s)/rank(s): {o['ns']:.1f} / {lg['ns']:.1f} ns per particle-step "
                  f"= {o['ns'] / lg['ns']:.3f}  (LIGGGHTS {lg['ns'] / o['ns']:.2f}x the time; CPU time ratio "
                  f"{cpu_ratio})")
with open(os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), "ratios.tsv"), "w") as f:
    f.write("threads\tours_ns\tliggghts_ns\tliggghts_over_ours\tchecks\n")
    for t in (1, 2):
        if ("ours-matched", t) in best and ("liggghts", t) in best:
            o, lg = best[("ours-matched", t)], best[("liggghts", t)]
            f.write(f"{t}\t{o['ns']:.6g}\t{lg['ns']:.6g}\t{lg['ns'] / o['ns']:.6g}\t{'ok' if ok else 'failed'}\n")
sys.exit(0 if ok else 1)
