#!/usr/bin/python3
"""The numbers the docs quote from the paper record against the record itself.

docs/physics.md §5.7 (its table "What the paper record gives" and the ranges of §9) and docs/fit.md (the case
summary's examples) quote results of reproduction/paper/fits/*.json. A record rewritten (a refit, a new run)
changes them; the docs must follow, or a physicist acts on numbers no run gives. Checked:
* every row of the §5.7 record table: φ_bulk, σ_sat, λ/d, k of the bottom Janssen fit, the mean wall
  mobilisation and k_wall,∞ (mean ± s.e. at the table's decimals), and the estimate column (ρ_p 0.6 g D/(4 μ_w 0.5));
  every case of the record has a row; the ranges the comments below it quote (fitted k, k_wall,∞, mobilisation,
  the fitted k over the mobilisation times k_wall, σ_sat over the estimate);
* §9's ranges of the mobilisation and of the sliding wall contacts over the record's cases;
* §3's trade-study numbers: σ_sat, λ/d and φ at E/10, E×10 and the reference, the shifts in reference standard
  deviations (their integer parts) and the verdict "not safe" (reproduction/paper/trade/trade.json); §10's
  errors and verdicts of the trade's damping prefactor 1 and rolling friction 6 µm;
* docs/trade.md "Why the error is not paired": which settling and same-runs cases are not safe on the paper
  and quick records (reproduction/quick/trade/trade.json beside the paper record), and on which outputs;
* docs/fit.md: how many of D8's repeats resolve k_wall's decay and its ℓ; D12's repeats that resolve it, their
  mean ℓ and that of all four (the value to one significant digit of its standard error).
A statement that is no longer found fails too (name it here anew), so the check cannot pass by missing its text.

Usage: doc_record_numbers.py SOURCE_DIR [RECORD_DIR]   (RECORD_DIR: default SOURCE_DIR/reproduction/paper)
Exit 0 when every statement matches, 1 naming each one that does not.
"""
import glob
import json
import math
import os
import re
import statistics
import sys

source = sys.argv[1]
record = sys.argv[2] if len(sys.argv) > 2 else os.path.join(source, "reproduction", "paper")
errors = []
WORDS = ["none", "one", "two", "three", "four", "five", "six"]


def read(name):
    return open(os.path.join(source, name), encoding="utf-8").read()


cases = {}
for path in sorted(glob.glob(os.path.join(record, "fits", "*.json"))):
    cases[os.path.basename(path)[:-5]] = json.load(open(path, encoding="utf-8"))
if not cases:
    sys.exit(f"FAIL: no case files under {record}/fits")


def pm(v, e, decimals):
    return f"{v:.{decimals}f} ± {e:.{decimals}f}"


def pm_one_digit(values):
    """mean ± s.e. of the values, the s.e. to one significant digit and the mean to the same decimal."""
    mean = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values))
    decimals = max(0, -int(math.floor(math.log10(se))))
    return pm(mean, round(se, decimals), decimals)


def expect(doc, what, found, wanted):
    if found != wanted:
        errors.append(f"{doc}: {what}: the doc says '{found}', the record ({record}) gives '{wanted}'")


# --- docs/physics.md §5.7: the record table.
physics = read("docs/physics.md")
table = re.search(r"\*\*What the paper record gives\*\*.*?\n(\| case \|[^\n]*\n\|[-|]+\|\n((?:\|[^\n]*\n)+))", physics, re.S)
if not table:
    errors.append("docs/physics.md: §5.7's table 'What the paper record gives' not found")
else:
    rows = {}
    for line in table.group(2).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        rows[cells[0]] = cells
    for name, case in cases.items():
        if name not in rows:
            errors.append(f"docs/physics.md: §5.7's record table has no row for the record's case {name}")
            continue
        g, s = case["geometry"], case["summary"]
        d = g["particle_diameter_m"]
        b = s["bottom"]["janssen"]
        wanted = [name, f"{g['diameter_over_particle_diameter']:g}", f"{g['wall_friction']:g}",
                  f"{g['bulk_packing_fraction']['value']:.3f}",
                  pm(b["saturation_stress_Pa"]["value"], b["saturation_stress_Pa"]["std_error"], 0),
                  f"{g['particle_density_kg_m3'] * 0.6 * g['gravity_m_s2'] * g['diameter_m'] / (4 * g['wall_friction'] * 0.5):.0f}",
                  pm(b["lambda_m"]["value"] / d, b["lambda_m"]["std_error"] / d, 1),
                  pm(b["janssen_k"]["value"], b["janssen_k"]["std_error"], 3),
                  pm(s["wall"]["mean_mobilisation"]["value"], s["wall"]["mean_mobilisation"]["std_error"], 3),
                  pm(s["stress_ratio"]["k_wall"]["k_inf"]["value"], s["stress_ratio"]["k_wall"]["k_inf"]["std_error"], 3)]
        header = ["case", "D/d", "mu_w", "phi_bulk", "sigma_sat", "estimate", "lambda/d", "k", "mobilisation", "k_wall_inf"]
        for column, found, want in zip(header, rows[name], wanted):
            expect("docs/physics.md", f"§5.7 record table, {name}, {column}", found, want)
        if len(rows[name]) != len(wanted):
            errors.append(f"docs/physics.md: §5.7 record table, {name}: {len(rows[name])} cells, expected {len(wanted)}")
    for name in rows:
        if name not in cases:
            errors.append(f"docs/physics.md: §5.7's record table has a row {name}, which the record has no case of")

# --- docs/physics.md §5.7: the ranges its comments on the table quote.
section = physics[physics.find("Where the record departs from the estimate:"):physics.find("### 5.8")]
flat57 = " ".join(section.split())
geo = {n: c["geometry"] for n, c in cases.items()}
k_fit = [c["summary"]["bottom"]["janssen"]["janssen_k"]["value"] for c in cases.values()]
k_wall = [c["summary"]["stress_ratio"]["k_wall"]["k_inf"]["value"] for c in cases.values()]
mob = [c["summary"]["wall"]["mean_mobilisation"]["value"] for c in cases.values()]
excess = [100 * (k / (m * w) - 1) for k, m, w in zip(k_fit, mob, k_wall)]
above = [100 * (c["summary"]["bottom"]["janssen"]["saturation_stress_Pa"]["value"] /
                (g["particle_density_kg_m3"] * 0.6 * g["gravity_m_s2"] * g["diameter_m"] / (4 * g["wall_friction"] * 0.5)) - 1)
         for c, g in zip(cases.values(), geo.values())]
for what, pattern, wanted in (
        ("the fitted k's range", r"The fitted k \((\S+)\) is below", f"{min(k_fit):.2f}–{max(k_fit):.2f}"),
        ("k_wall,inf's range", r"stress ratio at the wall\*\* \(k_wall,∞ (\S+)\)", f"{min(k_wall):.2f}–{max(k_wall):.2f}"),
        ("the mobilisation's range", r"mobilised only to (\S+) on average", f"{min(mob):.2f}–{max(mob):.2f}"),
        ("the fitted k over mobilisation x k_wall", r"The fitted k is (\S+) % above the mobilisation times k_wall",
         f"{min(excess):.0f}–{max(excess):.0f}"),
        ("sigma_sat over the estimate", r"So σ_sat is (\S+) % above the estimate",
         f"{min(above):.0f}–{max(above):.0f}")):
    m = re.search(pattern, flat57)
    if not m:
        errors.append(f"docs/physics.md: §5.7's statement of {what} not found")
    else:
        expect("docs/physics.md", f"§5.7 {what}", m.group(1), wanted)

# --- docs/physics.md §9: the ranges over the cases.
mobilisation = [c["summary"]["wall"]["mean_mobilisation"]["value"] for c in cases.values()]
sliding = [100 * c["summary"]["wall"]["coulomb_fraction"]["value"] for c in cases.values()]
m = re.search(r"\*\*Not so in the paper record\*\*: the slab mean of τ_w/\(μ_w p_w\) is (\S+) and (\S+) % of the wall "
              r"contacts slide", physics)
if not m:
    errors.append("docs/physics.md: §9's statement of the record's wall mobilisation not found")
else:
    expect("docs/physics.md", "§9 mobilisation range", m.group(1), f"{min(mobilisation):.2f}–{max(mobilisation):.2f}")
    expect("docs/physics.md", "§9 sliding wall contacts (%)", m.group(2), f"{min(sliding):.2f}–{max(sliding):.2f}")

# --- docs/physics.md §3: the trade study's tenfold changes of E (reproduction/paper/trade/trade.json).
trade_path = os.path.join(record, "trade", "trade.json")
m = re.search(r"E/10 and E×10 give σ_sat (\S+) and (\S+) Pa against (\S+) Pa, λ (\S+) and (\S+) d against (\S+) d, "
              r"and φ (\S+) and (\S+) against (\S+): a softer packing is denser[^.]*\. Each shift is (\S+) of the",
              " ".join(physics.split()))
if not os.path.isfile(trade_path):
    errors.append(f"{trade_path} not found (the trade record §3 quotes)")
elif not m:
    errors.append("docs/physics.md: §3's statement of the trade study's tenfold changes of E not found")
else:
    trade = json.load(open(trade_path, encoding="utf-8"))["cases"]
    soft, ref, stiff = trade["E1e6"], trade["ref"], trade["E1e8"]
    wanted = []
    for key, fmt in (("sigma_sat", "{:.0f}"), ("lambda", "{:.1f}"), ("phi", "{:.3f}")):
        wanted += [fmt.format(c["outputs"][key]["mean"]) for c in (soft, stiff, ref)]
    shifts = [c["outputs"][k]["error"] for c in (soft, stiff) for k in ("sigma_sat", "lambda", "phi")]
    wanted.append(f"{math.floor(min(shifts)):.0f}–{math.floor(max(shifts)):.0f}")
    names = ["sigma_sat E/10", "sigma_sat E*10", "sigma_sat reference", "lambda/d E/10", "lambda/d E*10",
             "lambda/d reference", "phi E/10", "phi E*10", "phi reference", "shifts in reference sd"]
    for name, found, want in zip(names, m.groups(), wanted):
        expect("docs/physics.md", f"§3 trade study, {name}", found, want)
    if not (soft["verdict"] == stiff["verdict"] == "not safe"):
        errors.append(f"docs/physics.md: §3 calls the tenfold changes of E 'not safe'; the trade record's verdicts are "
                      f"{soft['verdict']!r} and {stiff['verdict']!r}")

# --- docs/physics.md §10: the trade study's damping prefactor and rolling friction.
flat = " ".join(physics.split())
m1 = re.search(r"the prefactor 1 instead of 3/2 leaves σ_sat and λ (\w+) \((\S+) and (\S+)\) and moves φ by (\S+) "
               r"\((not resolved|safe|not safe)\)", flat)
m2 = re.search(r"6 µm was run in the trade study: σ_sat and λ move by (\S+) and (\S+) reference standard deviations, "
               r"φ by (\S+), none resolved", flat)
if os.path.isfile(trade_path) and not (m1 and m2):
    errors.append("docs/physics.md: §10's statements of the trade study's prefactor and rolling-friction cases not found")
elif os.path.isfile(trade_path):
    trade = json.load(open(trade_path, encoding="utf-8"))["cases"]
    out = trade["damp1"]["outputs"]
    expect("docs/physics.md", "§10 prefactor 1: verdict of sigma_sat and lambda", m1.group(1),
           out["sigma_sat"]["verdict"] if out["sigma_sat"]["verdict"] == out["lambda"]["verdict"] else "(they differ)")
    expect("docs/physics.md", "§10 prefactor 1: sigma_sat's error", m1.group(2), f"{out['sigma_sat']['error']:.1f}")
    expect("docs/physics.md", "§10 prefactor 1: lambda's error", m1.group(3), f"{out['lambda']['error']:.1f}")
    expect("docs/physics.md", "§10 prefactor 1: phi's error", m1.group(4).rstrip(","), f"{out['phi']['error']:.1f}")
    expect("docs/physics.md", "§10 prefactor 1: phi's verdict", m1.group(5), out["phi"]["verdict"])
    out = trade["mur6e-6"]["outputs"]
    for k, (key, found) in enumerate((("sigma_sat", m2.group(1)), ("lambda", m2.group(2)), ("phi", m2.group(3).rstrip(",")))):
        expect("docs/physics.md", f"§10 rolling friction 6 µm: {key}'s error", found, f"{out[key]['error']:.1f}")
    if any(out[key]["verdict"] != "not resolved" for key in ("sigma_sat", "lambda", "phi")):
        errors.append("docs/physics.md: §10 calls the 6 µm case's sigma_sat, lambda and phi not resolved; the record "
                      f"says {[out[key]['verdict'] for key in ('sigma_sat', 'lambda', 'phi')]}")

# --- docs/fit.md: the case summary's examples.
fit = " ".join(read("docs/fit.md").split())  # one line: the statements wrap
d8, d12 = cases.get("D8"), cases.get("D12")


def repeat_lengths(case, only_resolved):
    d = case["geometry"]["particle_diameter_m"]
    return [r["fits"]["stress_ratio"]["k_wall"]["raw_estimates"]["decay_length_m"]["value"] / d for r in case["repeats"]
            if r["fits"]["stress_ratio"]["k_wall"]["decay_resolved"] or not only_resolved]


m = re.search(r"the paper record's D8 has (\w+) of four, but the four ℓ agree, (\S+ ± \S+) d for k_wall", fit)
if not m or d8 is None:
    errors.append("docs/fit.md: the D8 example of 'Resolved over repeats' (or the record's D8) not found")
else:
    resolved = sum(r["fits"]["stress_ratio"]["k_wall"]["decay_resolved"] for r in d8["repeats"])
    expect("docs/fit.md", "D8's repeats resolving k_wall's decay", m.group(1), WORDS[resolved])
    expect("docs/fit.md", "D8's l of k_wall over the repeats", m.group(2), pm_one_digit(repeat_lengths(d8, False)))
m = re.search(r"the (\w+) of D12's four repeats whose own fits resolve ℓ of k_wall give (\S+ ± \S+) d, what the earlier "
              r"majority rule reported, where all four repeats' estimates give (\S+ ± \S+) d", fit)
if not m or d12 is None:
    errors.append("docs/fit.md: the D12 example of the case summary (or the record's D12) not found")
else:
    expect("docs/fit.md", "D12's repeats resolving k_wall's decay", m.group(1), WORDS[len(repeat_lengths(d12, True))])
    expect("docs/fit.md", "D12's l of k_wall over the resolving repeats", m.group(2), pm_one_digit(repeat_lengths(d12, True)))
    expect("docs/fit.md", "D12's l of k_wall over all repeats", m.group(3), pm_one_digit(repeat_lengths(d12, False)))

# --- docs/trade.md "Why the error is not paired": the settling and same-runs cases' verdicts on both records
# (the trade.json of reproduction/paper and reproduction/quick; the correlations themselves need the runs' fits,
# which the record does not keep).
SHARED_KNOBS = ("settle_kinetic_energy", "settle_max_time_s", "slab_height_d", "assignment")
trade_doc = os.path.join(source, "docs", "trade.md")
quick_path = os.path.join(os.path.dirname(record), "quick", "trade", "trade.json")
if os.path.isfile(trade_doc) and os.path.isfile(trade_path) and os.path.isfile(quick_path):
    flat = " ".join(read("docs/trade.md").split())
    m = re.search(r"every such case is safe on both records except the quick's (\S+) \(not resolved on (\S+), whose r "
                  r"is \S+, and on (\S+)\)", flat)
    if not m:
        errors.append("docs/trade.md: 'Why the error is not paired''s statement of the settling and same-runs "
                      "cases' verdicts not found")
    else:
        symbols = {"φ": "phi", "Δ_b/i": "agreement", "σ_sat": "sigma_sat", "λ": "lambda"}
        for profile, path, wanted in (("paper", trade_path, []), ("quick", quick_path, [m.group(1)])):
            shared = {n: c for n, c in json.load(open(path, encoding="utf-8"))["cases"].items()
                      if c["knob"] in SHARED_KNOBS}
            expect("docs/trade.md", f"the {profile} record's settling and same-runs cases that are not safe",
                   wanted, sorted(n for n, c in shared.items() if c["verdict"] != "safe"))
            if profile == "quick" and m.group(1) in shared:
                outputs = shared[m.group(1)]["outputs"]
                expect("docs/trade.md", f"the quick {m.group(1)}'s outputs that are not resolved",
                       sorted(symbols.get(x.rstrip(","), x) for x in (m.group(2), m.group(3))),
                       sorted(k for k, o in outputs.items() if o["verdict"] == "not resolved"))

for e in errors:
    print("FAIL:", e)
if errors:
    sys.exit(1)
print(f"the numbers docs/physics.md and docs/fit.md quote from the record agree with its {len(cases)} cases")
