"""Do the trade's cases pair with the reference by seed? The per-seed correlation of each case's outputs with the
reference's, from a trade directory (docs/trade.md, "Why the error is not paired").

    /usr/bin/python3 study/scripts/trade_pairing.py results/paper/trade [--json OUT.json]
    /usr/bin/python3 study/scripts/trade_pairing.py --rates     (Welch's rule against a paired one, Monte Carlo)

Reads TRADE/trade.json (the cases' knobs and kinds, and the outputs the reference resolves: judged_outputs) and
TRADE/fits/CASE.json (trade_fit.py's summaries: the seed of each run and janssen-fit's value per repeat, read
with trade_table.repeat_values, the values the verdicts use). Every case is run with the reference's seeds; a
case's repeat is matched to the reference's by its seed (the status record's `seed`, checked against the
`seedN` in the fitted file's name), and for every judged output and every case with at least three matched
seeds it prints Pearson's r between the case's and the reference's values over the seeds.

Cases are grouped by how their runs relate to the reference's:
* fill: the knob acts from the first step (time step, E, fill height, mu_r, damping prefactor): a fill of its
  own, which the same seed need not reproduce;
* settling: the settling criterion or limit: the run is the reference's step for step until a batch's
  settling test decides differently (none may: then the runs are the reference's bitwise);
* same runs: the reference's runs, re-profiled or re-fitted (slab height, assignment).
The repeats knob (a subset of the reference's own repeats) and unstable cases are left out. A case whose values
equal the reference's at every seed (bitwise repeats) has no correlation to estimate and is counted apart; so
is one whose values do not scatter.

Pooled per group and output: the common correlation rho of the group's cases by maximum likelihood on the
exact distribution of a sample correlation of n normal pairs (Fisher 1915, in Hotelling's form),

    f(r | rho, n) = (n-2) Gamma(n-1) (1-rho^2)^((n-1)/2) (1-r^2)^((n-4)/2)
                    / (sqrt(2 pi) Gamma(n-1/2) (1-rho r)^(n-3/2)) * 2F1(1/2, 1/2; n-1/2; (1+rho r)/2),

with the 95 % interval where twice the log-likelihood falls by less than chi^2_1(0.95) = 3.84 (profile
likelihood). Fisher's z (variance 1/(n-3)) would give no weight at all to the three seeds of the quick profile;
the exact density counts them. Under no correlation the cases' r are independent (each case's fill is its own),
so the pooled likelihood is a product; cases of one knob family that resemble each other more than they
resemble the reference would make the pooled interval too narrow, which is why the table gives the families
too."""
import argparse
import glob
import json
import math
import os
import re
import sys

import numpy as np
from scipy import special, stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trade_table import repeat_values, rule, welch_scale  # noqa: E402

GROUPS = {  # knob -> group (the module's docstring)
    "dt_over_rayleigh": "fill", "youngs_modulus_Pa": "fill", "fill_height_d": "fill",
    "rolling_friction_m": "fill", "damping_prefactor": "fill",
    "settle_kinetic_energy": "settling", "settle_max_time_s": "settling",
    "slab_height_d": "same runs", "assignment": "same runs",
}
GROUP_ORDER = ["fill", "settling", "same runs"]
CONFIDENCE = 0.95
CRITICAL = float(stats.chi2.ppf(CONFIDENCE, 1))  # 3.84
RHO_GRID = np.linspace(-1, 1, 4001)[1:-1]  # step 5e-4, the ends (where the likelihood vanishes or diverges) out


def log_density(r, rho, n):
    """log f(r | rho, n), the exact density of Pearson's r from n normal pairs of correlation rho (docstring).
    Vectorised over rho. r = +-1 (two identical orderings at n = 3) is clipped just inside, where the
    density's rho-free factor (1 - r^2)^((n-4)/2) diverges but the likelihood ratio in rho stays finite."""
    r = float(np.clip(r, -1 + 1e-12, 1 - 1e-12))
    rho = np.asarray(rho, float)
    return (math.log(n - 2) + special.gammaln(n - 1) - 0.5 * math.log(2 * math.pi) - special.gammaln(n - 0.5)
            + 0.5 * (n - 1) * np.log1p(-rho ** 2) + 0.5 * (n - 4) * math.log1p(-r * r)
            - (n - 1.5) * np.log1p(-rho * r) + np.log(special.hyp2f1(0.5, 0.5, n - 0.5, (1 + rho * r) / 2)))


def pooled(samples):
    """samples: [(r, n)]. The common rho's maximum-likelihood estimate and its 95 % profile-likelihood interval
    (ends at +-1 where the likelihood does not fall far enough before them). None without samples."""
    if not samples:
        return None
    ll = sum(log_density(r, RHO_GRID, n) for r, n in samples)
    best = int(np.argmax(ll))
    inside = RHO_GRID[ll >= ll[best] - CRITICAL / 2]
    lower = -1.0 if inside[0] == RHO_GRID[0] else float(inside[0])
    upper = 1.0 if inside[-1] == RHO_GRID[-1] else float(inside[-1])
    return dict(rho=float(RHO_GRID[best]), lower=lower, upper=upper, cases=len(samples),
                seeds=int(sum(n for _, n in samples)))


def seeded_values(summary):
    """output -> {seed: value} of a trade_fit.py summary (trade_table.repeat_values, particle diameter 1: r does
    not depend on the unit). The fit's repeats are in the order of the status records; the file names say so."""
    seeds = [run["seed"] for run in summary["runs"]]
    repeats = summary["fit"]["repeats"]
    if len(repeats) != len(seeds):
        raise SystemExit(f"trade_pairing: case {summary['case']}: {len(repeats)} fitted repeats, {len(seeds)} runs")
    for seed, rep in zip(seeds, repeats):
        m = re.search(r"seed(\d+)", os.path.basename(rep.get("file", "")))
        if m and int(m.group(1)) != seed:
            raise SystemExit(f"trade_pairing: case {summary['case']}: repeat file {rep['file']} is not seed {seed}")
    values = repeat_values(summary["fit"], 1.0)
    return {k: dict(zip(seeds, v)) for k, v in values.items()}


def correlation(case, ref):
    """Pearson r over the seeds both have a finite value for: (r, n, note); r None with a note where it is not
    defined (fewer than three seeds, identical values, no scatter)."""
    seeds = [s for s in ref if s in case and math.isfinite(ref[s]) and math.isfinite(case[s])]
    x = np.array([case[s] for s in seeds])
    y = np.array([ref[s] for s in seeds])
    if len(seeds) < 3:
        return None, len(seeds), "fewer than 3 seeds"
    if np.array_equal(x, y):
        return None, len(seeds), "identical"
    if np.ptp(x) == 0 or np.ptp(y) == 0:
        return None, len(seeds), "no scatter"
    return float(np.corrcoef(x, y)[0, 1]), len(seeds), ""


def paired_verdict(case, ref, safe_sigma):
    """What the verdict would be under a paired error, for the table's comparison (the trade does not apply
    it): per-seed differences d, e = |mean d| / s_r as before, scale g = s_d / (sqrt(n) s_r) and n - 1 degrees
    of freedom in trade_table.rule's noncentral t. None where the seeds do not all match or d does not scatter
    (identical runs: no scale)."""
    if sorted(case) != sorted(ref) or len(ref) < 2:
        return None
    d = np.array([case[s] - ref[s] for s in ref])
    y = np.array(list(ref.values()))
    if not np.all(np.isfinite(d)) or np.std(d) == 0:
        return None
    s_r = float(np.std(y, ddof=1))
    e = abs(float(d.mean())) / s_r
    with np.errstate(divide="ignore"):  # boost's noncentral t at a large noncentrality (its value is right)
        return str(rule(e, float(np.std(d, ddof=1)) / math.sqrt(len(d)) / s_r, len(d) - 1, safe_sigma))


def rates(repeats, rho, safe_sigma=2.0, trials=100000, seed=20261224):
    """Welch's rule (the trade's) against the paired one on normal repeats whose case and reference correlate by
    rho seed by seed, equal scatter, by Monte Carlo (fixed seed): P(safe) and P(not safe) at no shift and at a
    shift of exactly safe_sigma. What pairing would buy at the measured correlation."""
    rng = np.random.default_rng(seed)
    out = {}
    for shift in (0.0, safe_sigma):
        r = rng.standard_normal((trials, repeats))
        c = shift + rho * r + math.sqrt(1 - rho ** 2) * rng.standard_normal((trials, repeats))
        s_r = r.std(axis=1, ddof=1)
        e = np.abs(c.mean(axis=1) - r.mean(axis=1)) / s_r
        g, nu = welch_scale(repeats, c.std(axis=1, ddof=1), repeats, s_r)
        g_paired = (c - r).std(axis=1, ddof=1) / math.sqrt(repeats) / s_r
        with np.errstate(divide="ignore"):
            for name, v in (("welch", rule(e, g, nu, safe_sigma)), ("paired", rule(e, g_paired, repeats - 1, safe_sigma))):
                out[(shift, name)] = {k: float(np.mean(v == k)) for k in ("safe", "not safe")}
    return out


def print_rates(out=sys.stdout):
    out.write("Welch against paired, normal repeats, equal scatter, 1e5 trials: P(safe) / P(not safe)\n")
    for repeats in (4, 3):
        for rho in (-0.5, -0.3, 0.0, 0.3, 0.5, 0.9):
            x = rates(repeats, rho)
            out.write(f"  {repeats} repeats, rho {rho:.1f}: " + "; ".join(
                f"shift {shift:g}: Welch {x[(shift, 'welch')]['safe']:.3f} / {x[(shift, 'welch')]['not safe']:.4f}, "
                f"paired {x[(shift, 'paired')]['safe']:.3f} / {x[(shift, 'paired')]['not safe']:.4f}"
                for shift in (0.0, 2.0)) + "\n")


def analyse(trade_dir):
    with open(os.path.join(trade_dir, "trade.json")) as f:
        trade = json.load(f)
    summaries = {}
    for path in glob.glob(os.path.join(trade_dir, "fits", "*.json")):
        with open(path) as f:
            s = json.load(f)
        summaries[s["case"]] = s
    if "ref" not in summaries:
        raise SystemExit(f"trade_pairing: no fits/ref.json under {trade_dir}")
    ref = seeded_values(summaries["ref"])
    outputs = trade["judged_outputs"]
    cases = []
    for name, info in trade["cases"].items():
        group = GROUPS.get(info["knob"])
        if group is None or summaries[name]["status"] != "ok":
            continue  # the reference, the repeats knob, an unstable case
        values = seeded_values(summaries[name])
        cases.append(dict(case=name, knob=info["knob"], group=group,
                          r={k: correlation(values[k], ref[k]) for k in outputs},
                          welch={k: info["outputs"][k]["verdict"] for k in outputs},
                          paired={k: paired_verdict(values[k], ref[k], trade["safe_sigma"]) for k in outputs}))
    pools = {}
    for g in GROUP_ORDER:
        for k in outputs:
            pools[(g, k)] = pooled([c["r"][k][:2] for c in cases if c["group"] == g and c["r"][k][0] is not None])
    knobs = sorted({c["knob"] for c in cases if c["group"] == "fill"}, key=list(GROUPS).index)
    for knob in knobs:
        for k in outputs:
            pools[(knob, k)] = pooled([c["r"][k][:2] for c in cases if c["knob"] == knob and c["r"][k][0] is not None])
    return dict(outputs=outputs, cases=cases, pools=pools, knobs=knobs)


def pool_text(p):
    return "--" if p is None else f"{p['rho']:+.2f} [{p['lower']:+.2f}, {p['upper']:+.2f}] ({p['cases']})"


def print_table(result, out=sys.stdout):
    plain = {"sigma_sat": "sigma_sat", "lambda": "lambda", "k_inf": "k_inf", "phi": "phi", "agreement": "Delta_b/i"}
    outputs = result["outputs"]
    out.write("per case: Pearson r over the seeds matched to the reference's (n seeds)\n")
    out.write(f"{'case':15s} {'group':10s} " + " ".join(f"{plain[k]:>12s}" for k in outputs) + "\n")
    for c in result["cases"]:
        cells = [f"{r:+.2f} ({n})" if r is not None else note for r, n, note in (c["r"][k] for k in outputs)]
        out.write(f"{c['case']:15s} {c['group']:10s} " + " ".join(f"{x:>12s}" for x in cells) + "\n")
    out.write("\npooled rho, 95 % profile-likelihood interval (cases)\n")
    rows = [(g, g) for g in GROUP_ORDER] + [(f"  {knob}", knob) for knob in result["knobs"]]
    for label, key in rows:
        out.write(f"{label:24s} " + " ".join(f"{pool_text(result['pools'][(key, k)]):>26s}" for k in outputs) + "\n")
    changed = [(c["case"], k, c["welch"][k], c["paired"][k]) for c in result["cases"] for k in outputs
               if c["paired"][k] is not None and c["paired"][k] != c["welch"][k]]
    out.write(f"\nverdicts per output that a paired error would change (of "
              f"{sum(c['paired'][k] is not None for c in result['cases'] for k in outputs)} it can judge): "
              f"{len(changed)}\n")
    for name, k, w, p in changed:
        out.write(f"  {name:15s} {plain[k]:10s} Welch {w} -> paired {p}\n")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("trade_dir", nargs="?")
    ap.add_argument("--json", help="also write the table as JSON")
    ap.add_argument("--rates", action="store_true", help="print Welch's against the paired rule's rates instead")
    a = ap.parse_args(argv)
    if a.rates:
        print_rates()
        return
    if not a.trade_dir:
        ap.error("a trade directory (results/PROFILE/trade) is needed")
    result = analyse(a.trade_dir)
    print_table(result)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(outputs=result["outputs"], cases=result["cases"],
                           pools=[dict(group=g, output=k, **(p or {})) for (g, k), p in result["pools"].items()]),
                      f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
