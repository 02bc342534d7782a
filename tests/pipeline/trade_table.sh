#!/usr/bin/env bash
# The speed-accuracy trade's verdicts (study/scripts/trade_table.py) on synthetic case summaries whose answers
# are known. The reference has three repeats with sigma_sat = 100, 102, 104 Pa (mean 102, sd 2); the error of a
# case is |mean - 102| / 2 with a 95 % interval (Welch's statistic, noncentral t), and the verdict is three-way:
# * dt0.3: mean 102 with a small scatter: error 0, interval [0, 1.1]: safe (and half the particle-steps);
# * dt0.6: mean 120: error 9, interval [2.2, 16]: not safe;
# * dt0.5: mean 105: error 1.5, which the former point rule (error < 2) called safe, interval [0, 3.2]: not
#   resolved; dt0.2: mean 106, an error of exactly 2 (the threshold): not resolved, neither safe nor not safe;
# * dt1.5 blew up: unstable, listed apart (not "not safe"), no steps, no saving;
# * rep1, rep2 (the first repeats of the reference): not judged (bounded by construction), their precision loss;
# * dt0.4: within the scatter but two batches did not settle: "unsettled", marked, never safe;
# * fill30: one repeat lost sigma_sat (n/a on a judged output): not resolved;
# * fill90 (deeper than the reference, more particles: costlier) and mur6e-6 (a physical parameter, whose fits did
#   not all converge: marked with a dagger);
# * ke0.01: safe and one percent fewer particle-steps, but a CPU saving within the CPU scatter: no gain;
# * maxt0.5: a run resumed from a checkpoint (its status says so) and maxt1 one whose engine wall time
#   exceeds the job's (an older status file): both flagged, no CPU saving.
# The reference's lambda does not scatter ("the same value in every repeat") and its k_inf is missing in one
# repeat ("no value in 1 of its 3 repeats"): neither is judged. The reference's sigma_sat is an extrapolation
# (then the text says so and calls the deeper fill a test of the reference's bias; with a reference that
# reaches its saturation it says neither). Also the rule's error rates by Monte Carlo, and that a NaN never
# reaches the JSON.
set -euo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/trade-table"
rm -rf "$work" && mkdir -p "$work"
/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
d = 2e-3


def repeat(sigma, phi=0.6, k_inf=0.5, lam=10 * d, reach=None, usable=(True, True)):
    est = lambda v: {"value": v, "std_error": 0.1}
    # reach: (depth over lambda, sigma_sat over the largest measured stress) of an extrapolated fit.
    saturation = ({"extrapolated": reach[1] > 1.2, "depth_over_lambda": reach[0],
                   "max_measured_stress_Pa": sigma / reach[1]} if reach else {})
    # usable: janssen-fit's lambda_usable of the bottom and the profile fit (false: lambda at a solver bound).
    fits = {"bottom": {"janssen": {"estimates": {"saturation_stress_Pa": est(sigma), "lambda_m": est(lam)},
                                   "saturation": saturation, "lambda_usable": usable[0]}},
            "profile": {"janssen": {"estimates": {"saturation_stress_Pa": est(sigma)}, "lambda_usable": usable[1]}},
            "stress_ratio": {"k_wall": {"estimates": {"k_inf": est(k_inf) if k_inf is not None else None}}}}
    return {"bulk_packing_fraction": phi, "fits": fits}


def summary(name, sigmas, cpu=(9.0, 10.0, 11.0), steps=1000, status="ok", unsettled=(), folder="", k_infs=None,
            extra=None, usable=None, lams=None, converged=True, **kw):
    n = len(sigmas)
    runs = [{"seed": 11 + i, "status": "finished" if status == "ok" else "unstable", "cpu_s": cpu[i % len(cpu)],
             "wall_s": cpu[i % len(cpu)], "run_wall_time_s": cpu[i % len(cpu)],
             "steps": steps if status == "ok" else None, "resumed": False,
             "failure": None if status == "ok" else "time step too large",
             "unsettled_batches": list(unsettled) if i == 0 else []} for i in range(n)]
    for i, e in (extra or {}).items():
        runs[i].update(e)
        runs[i] = {k: v for k, v in runs[i].items() if v != "drop"}
    k_infs = k_infs or [0.5] * n
    usable = usable or [(True, True)] * n
    lams = lams or [10 * d] * n
    fit = ({"converged": converged, "repeats": [repeat(s, k_inf=k, usable=u, lam=lam, **kw)
                                           for s, k, u, lam in zip(sigmas, k_infs, usable, lams)]}
           if status == "ok" else None)
    reach = kw.get("reach")
    if fit and reach and None not in sigmas:  # janssen-fit's case summary of the bottom Janssen fit
        mean_sigma = sum(sigmas) / len(sigmas)
        fit["summary"] = {"bottom": {"janssen": {"extrapolated": reach[1] > 1.2,
                                                 "saturation_stress_Pa": {"value": mean_sigma},
                                                 "max_measured_stress_Pa": {"value": mean_sigma / reach[1]}}}}
    os.makedirs(os.path.join(work, folder), exist_ok=True)
    path = os.path.join(work, folder, name + ".json")
    json.dump({"case": name, "status": status, "runs": runs, "fit": fit}, open(path, "w"))
    return path


ref_k = [None, 0.5, 0.52]  # k_inf missing in one repeat: not resolved by the reference
fits = [summary("ref", [100, 102, 104], reach=(1.9, 1.3), k_infs=ref_k),
        summary("dt0.3", [101.8, 102, 102.2], cpu=(4.5, 5.0, 5.5), steps=500),
        summary("dt0.6", [119, 120, 121], cpu=(2.25, 2.5, 2.75), steps=250),
        summary("dt0.5", [104, 105, 106], cpu=(3.6, 4.0, 4.4), steps=400),
        summary("dt0.2", [104, 106, 108], cpu=(18, 20, 22), steps=2000),
        summary("dt1.5", [0, 0, 0], cpu=(1.0,), status="unstable"),
        summary("rep1", [100], cpu=(9.0,)),
        summary("rep2", [100, 102], cpu=(9.0, 10.0)),
        summary("dt0.4", [101.9, 102, 102.1], cpu=(3.6, 4.0, 4.4), steps=400, unsettled=(2, 3)),
        summary("fill30", [None, 102, 102.1], cpu=(4.5, 5.0, 5.5), steps=1000),
        summary("fill90", [110, 111, 112], cpu=(13.5, 15, 16.5), steps=1000),
        summary("mur6e-6", [101.9, 102, 102.1], steps=1100, cpu=(9.9, 11, 12.1), converged=False),
        summary("ke0.01", [101.9, 102, 102.1], steps=990, cpu=(8.91, 9.9, 10.89)),
        summary("maxt0.5", [101.9, 102, 102.1], steps=800, cpu=(7.2, 8.0, 8.8), extra={0: {"resumed": True}}),
        summary("maxt1", [101.9, 102, 102.1], steps=800, cpu=(7.2, 8.0, 8.8),
                extra={1: {"resumed": "drop", "wall_s": 8.0, "run_wall_time_s": 30.0}})]
info = lambda knob, value, repeats=3, kind="run", particles=650, ref=0.2: {
    "knob": knob, "value": value, "kind": kind, "repeats": repeats, "reference": ref, "particles": particles}
cases = {"ref": {"knob": "reference", "value": "", "kind": "run", "repeats": 3, "reference": "", "particles": 650},
         "dt0.3": info("dt_over_rayleigh", 0.3), "dt0.6": info("dt_over_rayleigh", 0.6),
         "dt0.5": info("dt_over_rayleigh", 0.5), "dt0.2": info("dt_over_rayleigh", 0.2),
         "dt1.5": info("dt_over_rayleigh", 1.5),
         "rep1": info("repeats", 1, 1, kind="refit", ref=3), "rep2": info("repeats", 2, 2, kind="refit", ref=3),
         "dt0.4": info("dt_over_rayleigh", 0.4), "fill30": info("fill_height_d", 30, particles=325, ref=60),
         "fill90": info("fill_height_d", 90, particles=975, ref=60),
         "mur6e-6": info("rolling_friction_m", 6e-6, ref=0), "ke0.01": info("settle_kinetic_energy", 0.01, ref=0.001),
         "maxt0.5": info("settle_max_time_s", 0.5, ref=2), "maxt1": info("settle_max_time_s", 1, ref=2)}
spec = {"fits": fits, "cases": cases, "safe_sigma": 2.0, "seeds": [11, 12, 13], "diameter_d": 6, "fill_height_d": 60,
        "particles": 650,
        "particle_diameter_m": d, "reference_dt_over_rayleigh": 0.196}
json.dump(spec, open(os.path.join(work, "spec.json"), "w"))
# The same trade with a reference whose fill reaches its saturation (sigma_sat 5 % above the floor's largest).
spec["fits"][0] = summary("ref", [100, 102, 104], folder="saturated", reach=(3.0, 1.05), k_infs=ref_k)
json.dump(spec, open(os.path.join(work, "spec-saturated.json"), "w"))
# A trade whose configuration has no time-step knob: the reference and one slab height only.
spec_slab = dict(spec, fits=[spec["fits"][0], summary("slab2d", [101, 102, 103], folder="slab")],
                 cases={"ref": cases["ref"], "slab2d": info("slab_height_d", 2, kind="reslab", ref=3)})
json.dump(spec_slab, open(os.path.join(work, "spec-slab.json"), "w"))
# Janssen lambdas that are not usable (janssen-fit's lambda_usable false: at a solver bound, or not determined by
# the data). The reference's profile fit is not usable in its second repeat: its agreement is not resolved, so no
# case is judged on it. damp1: no repeat's bottom lambda is determined by the data (a curve within 10 % of the
# hydrostatic line: lambda and sigma_sat three times the reference's): the former reader called it "not safe" on
# those numbers, a verdict built on what the data do not fix (on a lambda at the bound 10^4 z_max, sigma_sat
# 3.5e6 Pa, the former reader aborted in scipy's noncentral t with an error of 1.7e6 sd). mur6e-6:
# one repeat's bottom lambda is not usable while its numbers look like the reference's: the former reader called
# sigma_sat and lambda safe and the case safe.
ok, bottom_off, profile_off = (True, True), (False, True), (True, False)
spec_bound = dict(spec, fits=[summary("ref", [100, 102, 104], folder="bound", k_infs=[0.5, 0.51, 0.52],
                                      lams=[9 * d, 10 * d, 11 * d], usable=[ok, profile_off, ok]),
                              summary("damp1", [300, 310, 320], folder="bound", lams=[30 * d, 31 * d, 32 * d], k_infs=[0.5, 0.51, 0.52],
                                      usable=[bottom_off] * 3),
                              summary("mur6e-6", [101.9, 102, 102.1], folder="bound", k_infs=[0.5, 0.51, 0.52],
                                      lams=[9.9 * d, 10 * d, 10.1 * d], usable=[ok, bottom_off, ok])],
                  cases={"ref": cases["ref"], "damp1": info("damping_prefactor", 1, ref=0.5),
                         "mur6e-6": info("rolling_friction_m", 6e-6, ref=0)})
json.dump(spec_bound, open(os.path.join(work, "spec-bound.json"), "w"))
# A case JSON without lambda_usable is not janssen-fit's: refused, naming the key.
spec_bad = dict(spec_bound, fits=[spec_bound["fits"][0], summary("damp1", [102] * 3, folder="bad")],
                cases={"ref": cases["ref"], "damp1": info("damping_prefactor", 1, ref=0.5)})
bad = json.load(open(spec_bad["fits"][1]))
del bad["fit"]["repeats"][1]["fits"]["bottom"]["janssen"]["lambda_usable"]
json.dump(bad, open(spec_bad["fits"][1], "w"))
json.dump(spec_bad, open(os.path.join(work, "spec-bad.json"), "w"))
PY
/usr/bin/python3 study/scripts/trade_table.py "$work/spec.json" "$work/trade.tex" "$work/trade.json"
/usr/bin/python3 study/scripts/trade_table.py "$work/spec-saturated.json" "$work/trade-saturated.tex" "$work/trade-saturated.json"
/usr/bin/python3 study/scripts/trade_table.py "$work/spec-slab.json" "$work/trade-slab.tex" "$work/trade-slab.json"
/usr/bin/python3 study/scripts/trade_table.py "$work/spec-bound.json" "$work/trade-bound.tex" "$work/trade-bound.json"
if /usr/bin/python3 study/scripts/trade_table.py "$work/spec-bad.json" "$work/trade-bad.tex" "$work/trade-bad.json" \
    2>"$work/bad.err"; then
  echo "trade_table.py accepted a repeat without lambda_usable"; exit 1
fi
grep -q "fits/bottom/janssen/lambda_usable is None, expected true or false" "$work/bad.err" \
  || { echo "trade_table.py: no clear error for a missing lambda_usable:"; cat "$work/bad.err"; exit 1; }
# A spec without the reference's fill height (Section 5 states it from there): refused, naming the key.
/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); del s["fill_height_d"]; json.dump(s, open(sys.argv[2], "w"))' \
  "$work/spec.json" "$work/spec-nofill.json"
if /usr/bin/python3 study/scripts/trade_table.py "$work/spec-nofill.json" "$work/trade-nofill.tex" "$work/trade-nofill.json" \
    2>"$work/nofill.err"; then
  echo "trade_table.py accepted a spec without fill_height_d"; exit 1
fi
grep -q "fill_height_d is None, expected the reference's fill height in d" "$work/nofill.err" \
  || { echo "trade_table.py: no clear error for a missing fill_height_d:"; cat "$work/nofill.err"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import json, math, re, sys
sys.path.insert(0, "study/scripts")
import numpy as np
import trade_table
work = sys.argv[1]
text = open(f"{work}/trade.json").read()
assert "NaN" not in text, "NaN in trade.json"
t = json.loads(text)
fail = []


def check(what, got, want, tol=1e-9):
    ok = (got is not None and abs(got - want) < tol) if isinstance(want, float) else got == want
    if not ok:
        fail.append(f"{what}: got {got!r}, expected {want!r}")


c = t["cases"]
out = lambda name, key="sigma_sat": c[name]["outputs"][key]
check("reference sd", t["reference"]["sigma_sat"]["sd"], 2.0)
check("dt0.3 error", out("dt0.3")["error"], 0.0)
check("dt0.3 interval's upper end", out("dt0.3")["upper"], 1.137, tol=5e-3)
check("dt0.3 verdict", out("dt0.3")["verdict"], "safe")
check("dt0.6 error", out("dt0.6")["error"], 9.0)
check("dt0.6 interval's lower end", out("dt0.6")["lower"], 2.211, tol=5e-3)
check("dt0.6 verdict", out("dt0.6")["verdict"], "not safe")
check("dt0.6 case", c["dt0.6"]["verdict"], "not safe")
# The former point rule's safe (1.5 < 2) is not resolved: its interval reaches 3.2.
check("dt0.5 error", out("dt0.5")["error"], 1.5)
check("dt0.5 verdict", out("dt0.5")["verdict"], "not resolved")
check("dt0.5 case", c["dt0.5"]["verdict"], "not resolved")
# The equality case: an error of exactly safe_sigma is neither safe nor not safe.
check("dt0.2 error (the threshold)", out("dt0.2")["error"], 2.0)
check("dt0.2 verdict", out("dt0.2")["verdict"], "not resolved")
check("dt1.5 verdict", out("dt1.5")["verdict"], "unstable")
check("dt1.5 case", c["dt1.5"]["verdict"], "unstable")
check("dt1.5 saving (none: it blew up)", c["dt1.5"]["saving"], None)
check("dt1.5 particle-steps", c["dt1.5"]["particle_steps"], None)
check("dt0.3 saving (particle-steps)", c["dt0.3"]["saving"], 2.0)
check("dt0.3 CPU saving", c["dt0.3"]["cpu_saving"], 2.0)
check("dt0.3 CPU gain", c["dt0.3"]["cpu_gain"], "gain")
# Every case scatters by 10 % per run but the two with a resumed run, whose other runs scatter by 5 %.
check("CPU scatter per step (pooled over the repeats)", t["cpu_noise"], 0.1, tol=0.01)
check("rep1 saving", c["rep1"]["saving"], 3.0)
check("rep1 error", out("rep1")["error"], 1.0)
check("rep1 verdict", out("rep1")["verdict"], "not judged")
check("rep1 case", c["rep1"]["verdict"], "not judged")
check("rep1 precision loss", c["rep1"]["precision_loss"], math.sqrt(3.0))
check("fill90 saving (more particles)", c["fill90"]["saving"], 2 / 3)
# lambda is the same in every repeat, k_inf is missing in one: neither is judged, each with its reason.
check("why lambda is not judged", t["unresolved"].get("lambda"),
      "the same value in every repeat: no scatter to measure errors in")
check("why k_inf is not judged", t["unresolved"].get("k_inf"), "no value in 1 of its 3 repeats")
check("phi verdict (no scatter in the reference)", out("dt0.3", "phi")["verdict"], "n/a")
check("phi error is null", out("dt0.3", "phi")["error"], None)
check("dt0.3 safe for judged", c["dt0.3"]["safe_for_judged"], True)
check("dt0.3 safe for all (strict)", c["dt0.3"]["safe_for_all"], False)
# A repeat without a value: not resolved with its reason, no number (it was "n/a" without one).
check("fill30 verdict (a repeat lost sigma_sat)", out("fill30")["verdict"], "not resolved")
check("fill30 reason", out("fill30").get("reason"), "no value in 1 of 3 repeats")
check("fill30 mean (none: a selection of the repeats)", out("fill30")["mean"], None)
check("fill30 case", c["fill30"]["verdict"], "not resolved")
check("dt0.4 case", c["dt0.4"]["verdict"], "unsettled")
check("dt0.4 unsettled batches", c["dt0.4"]["unsettled_batches"], 2)
check("ke0.01 safe", c["ke0.01"]["verdict"], "safe")
check("ke0.01 CPU saving within the scatter", c["ke0.01"]["cpu_gain"], "within noise")
check("maxt0.5 resumed runs", c["maxt0.5"]["resumed_runs"], 1)
check("maxt1 resumed (engine wall time above the job's)", c["maxt1"]["resumed_runs"], 1)
check("maxt0.5 no CPU saving", c["maxt0.5"]["cpu_saving"], None)
tex = open(f"{work}/trade.tex").read()
macros = dict(re.findall(r"\\newcommand\{\\(\w+)\}\{([^\n]*)\}\n", tex))
check("largest stable dt", macros.get("TradeLargestStableDt"), "0.6")
check("the reference's fill height (the spec's fill_height_d, which the fill knob's ref = 60 names)",
      macros.get("TradeCaseFillHeight"), "60")
check("smallest unstable dt", macros.get("TradeSmallestUnstableDt"), "1.5")
check("largest safe dt", macros.get("TradeLargestSafeDt"), "0.3")
check("cheapest safe dt sentence", macros.get("TradeCheapestSafeDtSentence"),
      r"the cheapest safe step is $\Delta t/T_R=0.3$, which saves $2.0\times$ in particle-steps (CPU time $2.0\times$)")
check("variations", macros.get("TradeVariations"), "14")
check("safe count", macros.get("TradeSafeCount"), "5")
check("safe list", macros.get("TradeSafeList"),
      r"$\Delta t/T_R$ = 0.3, $\mu_r$ ($\mu$m) = 6, settling $E_k/(mgd)$ = 0.01, settling $t_\mathrm{max}$ (s) = 0.5, "
      r"settling $t_\mathrm{max}$ (s) = 1")
check("not safe count", macros.get("TradeNotSafeCount"), "1")
check("not resolved count", macros.get("TradeNotResolvedCount"), "4")
# The abstract's counts add up to every setting: safe, not safe, not resolved and the rest (TradeOtherAbstract).
others = sum(int(n) for n in re.findall(r"; (\d+) ", macros.get("TradeOtherAbstract", "")))
check("abstract counts add up", str(int(macros["TradeSafeCount"]) + int(macros["TradeNotSafeCount"])
                                    + int(macros["TradeNotResolvedCount"]) + others), macros.get("TradeVariations"))
check("not safe list (no unstable case in it)", macros.get("TradeNotSafeList"), r"$\Delta t/T_R$ = 0.6")
check("unstable list", macros.get("TradeUnstableList"), r"$\Delta t/T_R$ = 1.5")
check("not resolved list", macros.get("TradeNotResolvedList"),
      r"$\Delta t/T_R$ = 0.5, $\Delta t/T_R$ = 0.2, fill height $H/d$ = 30, fill height $H/d$ = 90")
check("costlier list", macros.get("TradeCostlierList"), r"$\Delta t/T_R$ = 0.2, fill height $H/d$ = 90")
check("physical list", macros.get("TradePhysicalList"), r"$\mu_r$ ($\mu$m) = 6")
check("resumed list", macros.get("TradeResumedList"),
      r"settling $t_\mathrm{max}$ (s) = 0.5 (1 run), settling $t_\mathrm{max}$ (s) = 1 (1 run)")
# ke0.01 is safe and saves particle-steps, but its CPU saving is within the scatter: not the best saving.
check("best saving sentence", macros.get("TradeBestSavingSentence"),
      r"the largest measured saving among the safe settings that run their own simulations is that of "
      r"$\Delta t/T_R$ = 0.3, which saves $2.0\times$ in particle-steps (CPU time $2.0\times$)")
if "so no setting is judged on them" not in macros.get("TradeUnresolvedSentence", ""):
    fail.append("TradeUnresolvedSentence does not say that the unresolved outputs are not judged")
if r"$r=1$: $1.7\times$ wider, $r=2$: $1.2\times$ wider" not in macros.get("TradeRepeatsSentence", ""):
    fail.append(f"TradeRepeatsSentence lacks the precision loss: {macros.get('TradeRepeatsSentence')!r}")
check("unstable runs", macros.get("TradeUnstableRuns"), "3")
check("unsettled list", macros.get("TradeUnsettledList"), r"$\Delta t/T_R$ = 0.4 (2 batches)")
if not re.search(r"& 0\.4\$\^\\ddagger\$ &", tex):
    fail.append("trade.tex: the dt 0.4 row lacks its double dagger")
# A case whose fits did not all converge (janssen-fit's fit/converged false: mur6e-6) carries the dagger, and only
# it (the mutation audit, docs/physics.md §13: the mark dropped went unseen, every synthetic case converging).
daggered = re.findall(r"\n[^\n]*& ([^&]*)\$\^\\dagger\$ &", tex)
if daggered != ["6"]:
    fail.append(f"trade.tex: the single dagger marks the values {daggered}, expected the unconverged mur6e-6's alone (6)")
# Each judged cell's word is its verdict's: as many "] n.r." cells (an interval, not resolved) as verdicts "not
# resolved" with a number, as many "] safe" as "safe" (the mutation audit: "not resolved" printed " safe" went
# unseen, the table's n.r. being found in the lost outputs' cells too).
verdicts = [o for name, case in c.items() if case["knob"] != "reference" for o in case["outputs"].values()]
for word, verdict in (("] n.r.", "not resolved"), ("] safe", "safe"), (r"] \textbf{not safe}", "not safe")):
    want = sum(1 for o in verdicts if o["verdict"] == verdict and not (verdict == "not resolved" and o.get("reason")))
    if tex.count(word) != want or want == 0:
        fail.append(f"trade.tex: {tex.count(word)} cells read '{word}', expected {want} (the verdicts '{verdict}')")
# The unstable row: no particle-steps, no saving (--), its CPU time as measured.
if not re.search(r"\n & 1\.5 & -- & -- & 3\.00 & -- & unstable", tex):
    fail.append("trade.tex: the dt 1.5 row does not read '-- & -- & 3.00 & --'")
if not re.search(r"& 0\.5 & [^&]+& [^&]+& 24\.0\$\^\\S\$ & -- &", tex):
    fail.append("trade.tex: the resumed maxt0.5 row lacks its section mark or shows a CPU saving")
check("reference extrapolation sentence", macros.get("TradeRefExtrapolationSentence"),
      r"Its fill reaches only $H=1.9\,\lambda$, so its $\sigma_\mathrm{sat}$ lies 30\,\% above the largest stress "
      r"measured on the floor: on this case $\sigma_\mathrm{sat}$ and $\lambda$ are extrapolations of the Janssen "
      r"fit, and the settings' extrapolations are compared with the reference's.")
if "measures the reference's own bias" not in macros.get("TradeDeeperFillSentence", ""):
    fail.append(f"TradeDeeperFillSentence: {macros.get('TradeDeeperFillSentence')!r}")
saturated = dict(re.findall(r"\\newcommand\{\\(\w+)\}\{([^\n]*)\}\n", open(f"{work}/trade-saturated.tex").read()))
check("no extrapolation sentence for a saturated reference", saturated.get("TradeRefExtrapolationSentence"), "")
check("no bias sentence for a saturated reference", saturated.get("TradeDeeperFillSentence"), "")
# The text names the knobs this trade moved (it listed all ten, whatever the configuration), and without a
# time-step knob it says so (it read "tried at dt/T_R = none ...: the largest step that ran is dt/T_R = --").
check("knobs text", macros.get("TradeKnobsText"),
      "numerical settings: the time step, the settling energy threshold, the maximum settling time and the fill "
      "height; a physical parameter of the contact model: $\\mu_r$; a choice of the analysis: fewer repeats")
if not macros.get("TradeDtSentence", "").startswith(r"The time step was tried at $\Delta t/T_R=$ 0.2, 0.3, 0.4, 0.5, 0.6, 1.5"):
    fail.append(f"TradeDtSentence: {macros.get('TradeDtSentence')!r}")
slab = dict(re.findall(r"\\newcommand\{\\(\w+)\}\{([^\n]*)\}\n", open(f"{work}/trade-slab.tex").read()))
check("knobs text of a slab-only trade", slab.get("TradeKnobsText"), "a choice of the analysis: the slab height")
# The sentence on the knobs that need no new run names only those the trade has (it named the slab height, the
# assignment and the repeats knob in every profile: the ci profile's trade has the slab height alone).
# The reference's values: "+- sd" only where there is an sd (its lambda and phi are the same in every repeat here:
# the text set "$\lambda=10.0\pm n/a\,d$" in math).
check("reference values", macros.get("TradeRefValues"),
      r"$\sigma_\mathrm{sat}=102.0\pm2.0$~Pa, $\lambda=10.0$\,d (the same in every repeat) and "
      r"$\phi=0.600$ (the same in every repeat)")
check("no-run sentence with the repeats knob alone", macros.get("TradeNoRunSentence"),
      "The repeats knob uses the first repeats of the reference.")
check("no-run sentence of a slab-only trade", slab.get("TradeNoRunSentence"),
      "The slab height of the profile needs no new simulation (the reference runs are re-profiled).")
check("dt sentence of a trade without the time-step knob", slab.get("TradeDtSentence"),
      r"The time step is not among this trade's knobs: every case runs the reference's $\Delta t/T_R=0.196$.")
for needed in ("\\TradeTable", "not safe", "unstable", "n.r.", "n.j."):
    if needed not in tex:
        fail.append(f"trade.tex lacks {needed}")
# The rule's error rates (Monte Carlo, 2 x 10^4 trials of normal repeats): with four repeats each and no
# effect, "not safe" (the false alarm) well below 1 % where the former point rule gave 6.6 %; a true shift of
# exactly 2 sd is rarely called safe; and the rule does fail on data that violate it (a shift of 6 sd with
# twenty repeats each is called not safe nearly always).
rates = trade_table.error_rates(4, 2.0, trials=20000, seed=7)
if not rates["no_effect"]["not safe"] < 0.003:
    fail.append(f"false alarm at n = 4: {rates['no_effect']['not safe']}")
if not 0.055 < rates["no_effect"]["point_rule_not_safe"] < 0.078:
    fail.append(f"point rule's false alarm at n = 4: {rates['no_effect']['point_rule_not_safe']}")
if not 0.40 < rates["no_effect"]["safe"] < 0.55:
    fail.append(f"safe under no effect at n = 4: {rates['no_effect']['safe']}")
if not rates["at_threshold"]["safe"] < 0.055:
    fail.append(f"safe at a shift of exactly 2 sd: {rates['at_threshold']['safe']}")
rng = np.random.default_rng(3)
r, x = rng.standard_normal((2000, 20)), 6 + rng.standard_normal((2000, 20))
s_r = r.std(axis=1, ddof=1)
g, nu = trade_table.welch_scale(20, x.std(axis=1, ddof=1), 20, s_r)
far = trade_table.rule(np.abs(x.mean(axis=1) - r.mean(axis=1)) / s_r, g, nu, 2.0)
if not np.mean(far == "not safe") > 0.99:
    fail.append(f"a 6 sd shift at 20 repeats: not safe in only {np.mean(far == 'not safe')}")
check("TradeFalseAlarm at this trade's three repeats", macros.get("TradeFalseAlarm"),
      trade_table.percent(trade_table.error_rates(3, 2.0)["no_effect"]["not safe"]))
# A negative number in a text cell is set with a minus, not a hyphen (the reference's Delta_b/i, -0.085 in the
# paper profile, printed "-0.085" with a hyphen).
check("a negative cell", trade_table.number_cell("-0.085"), r"\ensuremath{-0.085}")
check("a positive cell", trade_table.number_cell("0.085"), "0.085")
# Lambdas that are not usable (spec-bound): no value, never a verdict built on the bound.
b = json.load(open(f"{work}/trade-bound.json"))
bc = b["cases"]
check("reference: the agreement is not judged", "agreement" in b["judged_outputs"], False)
check("why the agreement is not judged", b["unresolved"].get("agreement"), "lambda not usable in 1 of its 3 repeats")
check("reference: sigma_sat is judged (every bottom fit usable)", "sigma_sat" in b["judged_outputs"], True)
for key in ("sigma_sat", "lambda"):
    check(f"damp1 {key} (no bottom lambda usable)", bc["damp1"]["outputs"][key]["verdict"], "not resolved")
    check(f"damp1 {key} reason", bc["damp1"]["outputs"][key].get("reason"), "lambda not usable in 3 of 3 repeats")
    check(f"damp1 {key} mean (none)", bc["damp1"]["outputs"][key]["mean"], None)
    check(f"mur6e-6 {key} (one repeat's lambda not usable)", bc["mur6e-6"]["outputs"][key]["verdict"], "not resolved")
    check(f"mur6e-6 {key} reason", bc["mur6e-6"]["outputs"][key].get("reason"), "lambda not usable in 1 of 3 repeats")
check("damp1 k_inf still judged", bc["damp1"]["outputs"]["k_inf"]["verdict"], "safe")
check("damp1 case (not 'not safe' on numbers the data do not fix)", bc["damp1"]["verdict"], "not resolved")
check("mur6e-6 case (not safe for every judged output)", bc["mur6e-6"]["verdict"], "not resolved")
bound_tex = open(f"{work}/trade-bound.tex").read()
LOST = r"n.r.$^\P$"
if bound_tex.count(LOST) != 4:
    fail.append(f"trade-bound.tex: {bound_tex.count(LOST)} marked n.r. cells, expected 4")
for row in (r"\multicolumn{11}{l}{$^\P$\,damping prefactor $p$ = 1: no error, $\sigma_\mathrm{sat}$, $\lambda$: "
            r"$\lambda$ not usable in 3 of 3 repeats} \\",
            r"\multicolumn{11}{l}{$^\P$\,$\mu_r$ ($\mu$m) = 6: no error, $\sigma_\mathrm{sat}$, $\lambda$: "
            r"$\lambda$ not usable in 1 of 3 repeats} \\"):
    if row not in bound_tex:
        fail.append(f"trade-bound.tex: no footnote row {row!r}")
if r"\multicolumn{11}{l}{$^\P$\,fill height $H/d$ = 30: no error, $\sigma_\mathrm{sat}$: no value in 1 of 3 repeats} \\" not in tex:
    fail.append("trade.tex: no pilcrow footnote for fill30's lost sigma_sat")
bound_macros = dict(re.findall(r"\\newcommand\{\\(\w+)\}\{([^\n]*)\}\n", bound_tex))
if r"$\Delta_{b/i}$ ($\lambda$ not usable in 1 of its 3 repeats)" not in bound_macros.get("TradeUnresolvedSentence", ""):
    fail.append(f"TradeUnresolvedSentence lacks the agreement's reason: {bound_macros.get('TradeUnresolvedSentence')!r}")
print("\n".join(fail) if fail else "trade table: errors, intervals, verdicts, costs and macros as expected")
sys.exit(1 if fail else 0)
PY
