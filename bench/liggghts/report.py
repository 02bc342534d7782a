#!/usr/bin/python3
"""Summary of bench/liggghts/compare.sh: reads its results.txt and the logs it names, checks that both codes
simulated the same thing, prints the figures and, last, the ratio ours/LIGGGHTS. Exit code 1 if a check fails."""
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
        "cpp": float(v["contacts_per_particle"]), "law": v["law"],
    }


def liggghts(log):
    text = open(log).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        raise SystemExit(f"report: no loop time in {log}")
    loop, procs, steps, n = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$", text, re.M)
    last = [r for r in rows if int(r[0]) == steps][-1]
    rss = sum(int(k) for k in re.findall(r"time_maxrss_kb = (\d+)", text))
    builds = re.search(r"Neighbor list builds = (\d+)", text)
    neighs = re.search(r"Ave neighs/atom = ([0-9.]+)", text)
    return {
        "ns": 1e9 * loop / (n * steps), "cpu_ns": float("nan"), "n": n, "floor_N": float(last[3]),
        "pairs": round(float(last[4]) / 2), "floor": round(float(last[5])), "cyl": round(float(last[6])),
        "rss_kb": rss, "rebuilds": int(builds.group(1)) if builds else -1,
        "listed": float(neighs.group(1)) if neighs else float("nan"),
    }


cases = {}
loads = {}
for line in open(sys.argv[1]):
    _, name, threads, rep, log, load = line.split()
    r = ours(log) if name.startswith("ours") else liggghts(log)
    r["load"] = float(load.split("=")[1])
    cases.setdefault((name, int(threads)), []).append(r)

best = {k: min(v, key=lambda r: r["ns"]) for k, v in cases.items()}
print("\ncase                threads  ns/particle-step (each repetition)        cpu ns   peak RSS   bytes/particle")
for (name, t), runs in cases.items():
    b = best[(name, t)]
    each = ", ".join(f"{r['ns']:.0f} (load {r['load']:.1f})" for r in runs)
    print(f"{name:18s} {t:4d}    {b['ns']:8.1f}   [{each}]   {b['cpu_ns']:7.1f}   {b['rss_kb'] / 1024:6.1f} MB"
          f"   {1024 * b['rss_kb'] / b['n']:8.0f}")
print("(peak RSS: the whole process, sum over ranks for LIGGGHTS; bytes/particle = peak RSS / N)")

ok = True
ref = cases.get(("ours-matched", 1), [None])[0]
if ref:
    print(f"\nparticles {ref['n']}, law {ref['law']}, listed pairs per particle {ref['listed']:.2f}, "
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
        print("\nagreement after the timed steps (ours with 1 thread vs LIGGGHTS with 1 and 2 ranks):")
        for ranks in (1, 2):
            if ("liggghts", ranks) not in cases:
                continue
            lg = cases[("liggghts", ranks)][0]
            rel = abs(ref["floor_N"] - lg["floor_N"]) / abs(lg["floor_N"])
            good = rel <= 0.01 and (ref["pairs"], ref["floor"], ref["cyl"]) == (lg["pairs"], lg["floor"], lg["cyl"])
            ok &= good
            print(f"  {ranks} rank(s): floor force ours {ref['floor_N']:.8g} N, LIGGGHTS {lg['floor_N']:.8g} N "
                  f"(difference {100 * rel:.4f} %); contacts pair/floor/cylinder ours {ref['pairs']}/{ref['floor']}/"
                  f"{ref['cyl']}, LIGGGHTS {lg['pairs']}/{lg['floor']}/{lg['cyl']}  {'OK' if good else 'FAILED'}")
for name in ("ours-matched", "ours-table1", "liggghts"):
    if (name, 1) in best and (name, 2) in best:
        print(f"{name}: 2 vs 1 thread(s)/rank(s): {best[(name, 1)]['ns'] / best[(name, 2)]['ns']:.2f}x faster")
if ("liggghts", 1) in best:
    print("")
    for t in (1, 2):
        if ("ours-matched", t) in best and ("liggghts", t) in best:
            o, lg = best[("ours-matched", t)], best[("liggghts", t)]
            print(f"ratio ours/LIGGGHTS, {t} thread(s)/rank(s): {o['ns']:.1f} / {lg['ns']:.1f} ns per particle-step "
                  f"= {o['ns'] / lg['ns']:.3f}  (LIGGGHTS {lg['ns'] / o['ns']:.2f}x slower)")
sys.exit(0 if ok else 1)
