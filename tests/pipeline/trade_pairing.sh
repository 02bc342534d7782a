#!/usr/bin/env bash
# The trade's per-seed correlation table (study/scripts/trade_pairing.py; docs/trade.md "Why the error is not
# paired") on synthetic trade directories whose correlation is known:
# * the exact density of Pearson's r that the pooling uses integrates to 1 and has the mean of simulated r
#   (a density with a wrong exponent or argument fails one or the other);
# * twelve "fill" cases of four seeds correlated with the reference at rho = 0.8: the pooled interval contains
#   lies above 0.3, its estimate within 0.2 of 0.8; the same cases independent of the reference: the interval
#   contains 0; the pooled interval covers rho = 0 in about 95 % of simulated trades that share one reference
#   draw, and rho = 0.5 where each case has its own, for four seeds and for three; with a shared reference it
#   covers rho = 0.8 in clearly less than 95 % (the limit docs/trade.md states);
# * pairing is by seed: a case whose runs are listed in another order than the reference's gives the r of its
#   seed-matched values (positional pairing would give another), and a repeat whose file names another seed
#   than its run record is refused, naming the case;
# * a case identical to the reference is "identical" (no r), the repeats knob and an unstable case are left out;
# * the paired verdict it prints for comparison: a case that tracks the reference seed by seed within a small
#   fraction of its scatter is safe paired;
# * the rates of Welch's rule against the paired one (--rates) are the figures docs/trade.md quotes.
set -euo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/trade-pairing"
rm -rf "$work" && mkdir -p "$work"
/usr/bin/python3 - "$work" <<'PY'
import json, math, os, subprocess, sys
sys.path.insert(0, "study/scripts")
import numpy as np
from scipy import integrate
import trade_pairing as tp
work = sys.argv[1]
fail = []


def check(what, ok):
    if not ok:
        fail.append(what)


# --- The exact density of r. ---
rng = np.random.default_rng(20261224)
for n in (3, 4, 6):
    for rho in (-0.7, 0.0, 0.8):
        f = lambda r: math.exp(float(tp.log_density(r, rho, n)))
        total = integrate.quad(f, -1, 1, limit=200)[0]
        check(f"density n={n} rho={rho} integrates to {total}, not 1", abs(total - 1) < 1e-6)
        m = integrate.quad(lambda r: r * f(r), -1, 1, limit=200)[0]
        x = rng.standard_normal((200000, n))
        y = rho * x + math.sqrt(1 - rho ** 2) * rng.standard_normal((200000, n))
        xc, yc = x - x.mean(1, keepdims=True), y - y.mean(1, keepdims=True)
        r = (xc * yc).sum(1) / np.sqrt((xc ** 2).sum(1) * (yc ** 2).sum(1))
        check(f"density n={n} rho={rho}: mean {m:.4f}, simulated {r.mean():.4f}",
              abs(m - r.mean()) < 4 * r.std() / math.sqrt(len(r)))


# --- Synthetic trade directories. ---
def repeat(seed, v, phi, folder):
    est = lambda x: {"value": x}
    return {"file": f"results/x/runs/{folder}/seed{seed}.h5", "bulk_packing_fraction": phi,
            "fits": {"bottom": {"janssen": {"estimates": {"saturation_stress_Pa": est(v), "lambda_m": est(v / 30)},
                                            "lambda_usable": True}},
                     "profile": {"janssen": {"estimates": {"saturation_stress_Pa": est(1.05 * v)}, "lambda_usable": True}},
                     "stress_ratio": {"k_wall": {"estimates": {"k_inf": est(0.5)}}}}}


def write_trade(folder, cases, seeds, ref_values):
    """cases: name -> (knob, {seed: (sigma_sat, phi)} in the order its runs are listed, status)."""
    os.makedirs(f"{folder}/fits", exist_ok=True)
    everything = dict(ref=("reference", ref_values, "ok"), **cases)
    trade = {"safe_sigma": 2.0, "judged_outputs": ["sigma_sat", "phi"], "cases": {}}
    for name, (knob, values, status) in everything.items():
        runs = [{"seed": s} for s in values]
        fit = {"repeats": [repeat(s, v, phi, name) for s, (v, phi) in values.items()]} if status == "ok" else None
        json.dump({"case": name, "status": status, "runs": runs, "fit": fit}, open(f"{folder}/fits/{name}.json", "w"))
        trade["cases"][name] = {"knob": knob, "kind": "run", "outputs": {
            k: {"verdict": "not resolved"} for k in trade["judged_outputs"]}}
    json.dump(trade, open(f"{folder}/trade.json", "w"))


def run(folder):
    p = subprocess.run([sys.executable, "study/scripts/trade_pairing.py", folder, "--json", f"{folder}/table.json"],
                       capture_output=True, text=True)
    return p, (json.load(open(f"{folder}/table.json")) if p.returncode == 0 else None)


def pool(table, group, output):
    return next(p for p in table["pools"] if p["group"] == group and p["output"] == output)


seeds = [11, 12, 13, 14]
ref_sigma = 900 + 20 * rng.standard_normal(4)
ref_phi = 0.576 + 0.001 * rng.standard_normal(4)
ref_values = {s: (a, b) for s, a, b in zip(seeds, ref_sigma, ref_phi)}
for rho, name in ((0.8, "correlated"), (0.0, "independent")):
    cases = {}
    for i in range(12):
        e1, e2 = rng.standard_normal(4), rng.standard_normal(4)
        # Bivariate normal with the reference: rho times the reference's draws (in units of its population
        # scatter) plus the case's own.
        u1 = (ref_sigma - 900) / 20
        u2 = (ref_phi - 0.576) / 0.001
        sig = 950 + 20 * (rho * u1 + math.sqrt(1 - rho ** 2) * e1)
        phi = 0.58 + 0.001 * (rho * u2 + math.sqrt(1 - rho ** 2) * e2)
        cases[f"dt{i}"] = ("dt_over_rayleigh", {s: (a, b) for s, a, b in zip(seeds, sig, phi)}, "ok")
    cases["rep2"] = ("repeats", {11: ref_values[11], 12: ref_values[12]}, "ok")
    cases["dt9.9"] = ("dt_over_rayleigh", ref_values, "unstable")
    cases["maxt9"] = ("settle_max_time_s", ref_values, "ok")
    write_trade(f"{work}/{name}", cases, seeds, ref_values)
    p, table = run(f"{work}/{name}")
    check(f"{name}: exit {p.returncode}: {p.stderr}", p.returncode == 0)
    if table is None:
        continue
    listed = {c["case"] for c in table["cases"]}
    check(f"{name}: the repeats knob and the unstable case left out: {sorted(listed)}",
          "rep2" not in listed and "dt9.9" not in listed and "ref" not in listed and len(listed) == 13)
    maxt = next(c for c in table["cases"] if c["case"] == "maxt9")
    check(f"{name}: a case identical to the reference is 'identical': {maxt['r']}",
          all(v[0] is None and v[2] == "identical" for v in maxt["r"].values()))
    for output in ("sigma_sat", "phi"):
        q = pool(table, "fill", output)
        check(f"{name} {output}: 12 cases, 48 seeds pooled: {q}", q["cases"] == 12 and q["seeds"] == 48)
        # The twelve cases share one reference draw, so away from 0 their r lean together (the interval is a
        # test of no correlation, docs/trade.md): near the truth here, not inside a 95 % interval of it.
        check(f"{name} {output}: pooled rho {q['rho']:.2f} within 0.2 of {rho}", abs(q["rho"] - rho) < 0.2)
        if rho > 0:
            check(f"{name} {output}: interval {q['lower']:.2f}.. lies above 0.3", q["lower"] > 0.3)
        else:
            check(f"{name} {output}: interval {q['lower']:.2f}..{q['upper']:.2f} contains 0", q["lower"] < 0 < q["upper"])

# Coverage of the pooled interval, 95 % nominal (profile likelihood), on 300 simulated trades each: of rho = 0.5
# where every case has a reference draw of its own (the likelihood is right), and of 0 where all cases share one
# reference draw, as in a trade (the test the decision rests on: under no correlation the cases' r are
# independent whatever the reference drew).
for n, k in ((4, 12), (3, 8)):
    for rho, shared in ((0.5, False), (0.0, True)):
        covered = 0
        for trial in range(300):
            rs, y = [], rng.standard_normal(n)
            for _ in range(k):
                y = y if shared else rng.standard_normal(n)
                x = rho * y + math.sqrt(1 - rho ** 2) * rng.standard_normal(n)
                rs.append((float(np.corrcoef(x, y)[0, 1]), n))
            q = tp.pooled(rs)
            covered += q["lower"] <= rho <= q["upper"]
        check(f"coverage of rho={rho}, n={n}, {k} cases, shared reference {shared}: {covered}/300 (95 % nominal)",
              0.91 * 300 <= covered <= 0.99 * 300)

# The limit docs/trade.md states: away from 0 the cases' shared reference draw makes the interval too narrow
# (about 70 % coverage at rho = 0.8, twelve cases of four seeds); a pooling that counted it would fail here.
covered = 0
for trial in range(300):
    y = rng.standard_normal(4)
    q = tp.pooled([(float(np.corrcoef(0.8 * y + 0.6 * rng.standard_normal(4), y)[0, 1]), 4) for _ in range(12)])
    covered += q["lower"] <= 0.8 <= q["upper"]
check(f"shared reference, rho 0.8: coverage {covered}/300, documented as about 70 %", 0.55 * 300 <= covered <= 0.85 * 300)

# --- Pairing by seed. ---
case_sigma = {14: 904.0, 11: 901.0, 13: 903.5, 12: 901.5}  # listed out of order, increasing with the seed
ref_line = {11: (900.0, 0.576), 12: (901.0, 0.577), 13: (902.0, 0.575), 14: (903.0, 0.578)}
write_trade(f"{work}/order", {"dt1": ("dt_over_rayleigh", {s: (v, 0.576 + 0.001 * s) for s, v in case_sigma.items()},
                                      "ok")}, seeds, ref_line)
p, table = run(f"{work}/order")
check(f"order: exit {p.returncode}: {p.stderr}", p.returncode == 0)
if table:
    r = table["cases"][0]["r"]["sigma_sat"][0]
    by_seed = float(np.corrcoef([case_sigma[s] for s in seeds], [ref_line[s][0] for s in seeds])[0, 1])
    by_position = float(np.corrcoef(list(case_sigma.values()), [ref_line[s][0] for s in seeds])[0, 1])
    check(f"order: r {r} is the seed-matched {by_seed}, not the positional {by_position}",
          abs(r - by_seed) < 1e-12 and abs(by_seed - by_position) > 0.5)
# A repeat whose file is another seed's than its run record: refused, naming the case.
bad = json.load(open(f"{work}/order/fits/dt1.json"))
bad["fit"]["repeats"][0]["file"] = "results/x/runs/dt1/seed12.h5"
json.dump(bad, open(f"{work}/order/fits/dt1.json", "w"))
p, _ = run(f"{work}/order")
check(f"mismatched seed: exit {p.returncode}, stderr {p.stderr!r}", p.returncode != 0 and "dt1" in p.stderr
      and "seed12" in p.stderr and "seed 14" in p.stderr)

# --- The paired verdict printed for comparison. ---
ref = {11: 100.0, 12: 102.0, 13: 104.0, 14: 106.0}
tracking = {s: v + d for (s, v), d in zip(ref.items(), (0.1, -0.1, 0.05, -0.05))}
check("tracking case: paired safe", tp.paired_verdict(tracking, ref, 2.0) == "safe")
shifted = {s: v + 20 + d for (s, v), d in zip(ref.items(), (0.1, -0.1, 0.05, -0.05))}
check("shifted tracking case: paired not safe", tp.paired_verdict(shifted, ref, 2.0) == "not safe")
check("identical runs: no paired verdict", tp.paired_verdict(dict(ref), ref, 2.0) is None)
check("other seeds: no paired verdict", tp.paired_verdict({11: 1.0, 12: 2.0}, ref, 2.0) is None)

# --- Welch's rule against the paired one (--rates; docs/trade.md quotes these, fixed seed). ---
quoted = {  # (repeats, rho, shift, rule, outcome): the figure docs/trade.md gives, to its decimals
    (4, 0.0, 0.0, "paired", "safe"): 0.473, (4, 0.0, 0.0, "welch", "safe"): 0.475,
    (4, 0.0, 2.0, "paired", "safe"): 0.045, (4, 0.0, 2.0, "welch", "safe"): 0.039,
    (4, -0.5, 2.0, "welch", "safe"): 0.060, (4, -0.5, 2.0, "paired", "safe"): 0.035,
    (4, -0.3, 2.0, "welch", "safe"): 0.053, (4, 0.3, 2.0, "welch", "safe"): 0.023}
table = {rho: tp.rates(4, rho) for rho in (-0.5, -0.3, 0.0, 0.3)}
for (n, rho, shift, which, outcome), want in quoted.items():
    got = table[rho][(shift, which)][outcome]
    check(f"rates: {which} P({outcome}) at rho {rho}, shift {shift}: {got:.4f}, docs/trade.md says {want}",
          abs(got - want) <= 0.0005)
# What the figures mean: a negative correlation makes Welch's boundary rate exceed 5 %, never the paired one's.
check("rates: Welch's boundary 'safe' above 5 % at rho -0.5", table[-0.5][(2.0, "welch")]["safe"] > 0.05)
check("rates: the paired boundary 'safe' below 5 % at every rho",
      all(table[rho][(2.0, "paired")]["safe"] < 0.05 for rho in table))

if fail:
    print("trade_pairing FAILED:\n  " + "\n  ".join(fail))
    sys.exit(1)
print("trade_pairing OK")
PY
