#!/usr/bin/env bash
# The speed-accuracy trade's verdicts (study/scripts/trade_table.py) on synthetic case summaries whose
# answers are known: a reference of three repeats with sigma_sat = 100, 102, 104 Pa (mean 102, sd 2), a
# time step whose mean is 105 Pa (1.5 sd: safe at 2 sd), one whose mean is 110 Pa (4 sd: not safe), one that
# blew up (unstable), the repeats knob at r = 1 (cost a third: saved 3x), and a time step within the scatter
# whose batches did not all settle (marked, never counted safe), and a fill height one of whose repeats lost
# sigma_sat (n/a on a judged output: not safe). The other outputs do not scatter in the reference, so they are
# not judged and are named as such; the reference's sigma_sat is an extrapolation (then the text says so, and
# with a reference that reaches its saturation it does not). Checks the errors, the verdicts, the savings, the dt macros and sentences,
# and that a NaN never reaches the JSON.
set -euo pipefail
cd "$SOURCE_DIR"
work="$WORK_DIR/trade-table"
rm -rf "$work" && mkdir -p "$work"
/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
d = 2e-3


def repeat(sigma, phi=0.6, k_inf=0.5, lam=10 * d, profile=None, reach=None):
    est = lambda v: {"value": v, "std_error": 0.1}
    # reach: (depth over lambda, sigma_sat over the largest measured stress) of an extrapolated fit.
    saturation = ({"extrapolated": reach[1] > 1.2, "depth_over_lambda": reach[0],
                   "max_measured_stress_Pa": sigma / reach[1]} if reach else {})
    fits = {"bottom": {"janssen": {"estimates": {"saturation_stress_Pa": est(sigma), "lambda_m": est(lam)},
                                   "saturation": saturation}},
            "profile": {"janssen": {"estimates": {"saturation_stress_Pa": est(profile or sigma)}}},
            "stress_ratio": {"k_wall": {"estimates": {"k_inf": est(k_inf)}}}}
    return {"bulk_packing_fraction": phi, "fits": fits}


def summary(name, sigmas, cpu, status="ok", unsettled=(), folder="", **kw):
    runs = [{"seed": 11 + i, "status": "finished" if status == "ok" else "unstable", "cpu_s": cpu, "steps": 1000,
             "failure": None if status == "ok" else "time step too large",
             "unsettled_batches": list(unsettled) if i == 0 else []} for i in range(len(sigmas))]
    fit = {"converged": True, "repeats": [repeat(s, **kw) for s in sigmas]} if status == "ok" else None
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


fits = [summary("ref", [100, 102, 104], 10.0, profile=None, reach=(1.9, 1.3)),
        summary("dt0.3", [105, 104, 106], 5.0),
        summary("dt0.6", [110, 109, 111], 2.5),
        summary("dt1.5", [0, 0, 0], 1.0, status="unstable"),
        summary("rep1", [100], 10.0),
        summary("dt0.4", [103, 104, 102], 4.0, unsettled=(2, 3)),
        summary("fill30", [None, 103, 104], 5.0)]
info = lambda knob, value, repeats=3: {"knob": knob, "value": value, "kind": "run", "repeats": repeats, "reference": 0.2}
cases = {"ref": {"knob": "reference", "value": "", "kind": "run", "repeats": 3, "reference": ""},
         "dt0.3": info("dt_over_rayleigh", 0.3), "dt0.6": info("dt_over_rayleigh", 0.6),
         "dt1.5": info("dt_over_rayleigh", 1.5), "rep1": info("repeats", 1, 1),
         "dt0.4": info("dt_over_rayleigh", 0.4), "fill30": info("fill_height_d", 30)}
spec = {"fits": fits, "cases": cases, "safe_sigma": 2.0, "seeds": [11, 12, 13], "diameter_d": 6, "particles": 650,
        "particle_diameter_m": d, "reference_dt_over_rayleigh": 0.196}
json.dump(spec, open(os.path.join(work, "spec.json"), "w"))
# The same trade with a reference whose fill reaches its saturation (sigma_sat 5 % above the floor's largest).
spec["fits"][0] = summary("ref", [100, 102, 104], 10.0, folder="saturated", reach=(3.0, 1.05))
json.dump(spec, open(os.path.join(work, "spec-saturated.json"), "w"))
PY
/usr/bin/python3 study/scripts/trade_table.py "$work/spec.json" "$work/trade.tex" "$work/trade.json"
/usr/bin/python3 study/scripts/trade_table.py "$work/spec-saturated.json" "$work/trade-saturated.tex" "$work/trade-saturated.json"
/usr/bin/python3 - "$work" <<'PY'
import json, math, re, sys
work = sys.argv[1]
text = open(f"{work}/trade.json").read()
assert "NaN" not in text, "NaN in trade.json"
t = json.loads(text)
fail = []
def check(what, got, want):
    ok = (abs(got - want) < 1e-9) if isinstance(want, float) else got == want
    if not ok:
        fail.append(f"{what}: got {got!r}, expected {want!r}")
c = t["cases"]
check("reference sd", t["reference"]["sigma_sat"]["sd"], 2.0)
check("dt0.3 error", c["dt0.3"]["outputs"]["sigma_sat"]["error"], 1.5)
check("dt0.3 verdict", c["dt0.3"]["outputs"]["sigma_sat"]["verdict"], "safe")
check("dt0.6 error", c["dt0.6"]["outputs"]["sigma_sat"]["error"], 4.0)
check("dt0.6 verdict", c["dt0.6"]["outputs"]["sigma_sat"]["verdict"], "not safe")
check("dt0.6 safe for all", c["dt0.6"]["safe_for_all"], False)
check("dt1.5 verdict", c["dt1.5"]["outputs"]["sigma_sat"]["verdict"], "unstable")
check("dt0.3 saving", c["dt0.3"]["saving"], 2.0)
check("rep1 saving", c["rep1"]["saving"], 3.0)
check("rep1 error", c["rep1"]["outputs"]["sigma_sat"]["error"], 1.0)
# phi and k_inf are identical in every repeat: sd 0, so their error is undetermined, never "safe".
check("phi verdict", c["dt0.3"]["outputs"]["phi"]["verdict"], "n/a")
check("phi error is null", c["dt0.3"]["outputs"]["phi"]["error"], None)
tex = open(f"{work}/trade.tex").read()
macros = dict(re.findall(r"\\newcommand\{\\(\w+)\}\{([^\n]*)\}\n", tex))
check("largest stable dt", macros.get("TradeLargestStableDt"), "0.6")
check("smallest unstable dt", macros.get("TradeSmallestUnstableDt"), "1.5")
# Only sigma_sat scatters in the reference: lambda, k_inf, phi and the agreement are the same in every repeat
# (sd 0), so they are not judged, and named as not resolved; dt0.3 is safe on the one judged output.
check("judged outputs", t["judged_outputs"], ["sigma_sat"])
check("why lambda is not judged", t["unresolved"].get("lambda"),
      "the same value in every repeat: no scatter to measure errors in")
check("unresolved outputs", macros.get("TradeUnresolvedOutputs"), r"$\lambda$, $k_\infty$, $\phi$, $\Delta_{b/i}$")
check("dt0.3 safe for judged", c["dt0.3"]["safe_for_judged"], True)
check("dt0.3 safe for all (strict)", c["dt0.3"]["safe_for_all"], False)
check("largest safe dt", macros.get("TradeLargestSafeDt"), "0.3")
check("cheapest safe dt sentence", macros.get("TradeCheapestSafeDtSentence"),
      r"the cheapest safe step is $\Delta t/T_R=0.3$, which saves $2.0\times$")
# A shortcut that loses a judged output (a repeat of fill30 without a sigma_sat) is not safe: n/a counts against it.
check("fill30 verdict", c["fill30"]["outputs"]["sigma_sat"]["verdict"], "n/a")
check("fill30 safe for judged", c["fill30"]["safe_for_judged"], False)
check("safe count", macros.get("TradeSafeCount"), "2")
check("safe list", macros.get("TradeSafeList"), r"$\Delta t/T_R$ = 0.3, repeats = 1")
check("not safe list", macros.get("TradeNotSafeList"),
      r"$\Delta t/T_R$ = 0.6, $\Delta t/T_R$ = 1.5, fill height $H/d$ = 30")
check("best saving sentence", macros.get("TradeBestSavingSentence"),
      r"the largest saving among those that run their own simulations is $2.0\times$ ($\Delta t/T_R$ = 0.3)")
check("poor sentence (sigma_sat's sd is 2 % of its mean)", macros.get("TradePoorSentence"), "")
if "so no shortcut is judged on them" not in macros.get("TradeUnresolvedSentence", ""):
    fail.append("TradeUnresolvedSentence does not say that the unresolved outputs are not judged")
check("unstable runs", macros.get("TradeUnstableRuns"), "3")
# dt0.4 is within the scatter (error 0.5) but two batches of one run did not settle: counted, marked, listed.
check("dt0.4 error", c["dt0.4"]["outputs"]["sigma_sat"]["error"], 0.5)
check("dt0.4 unsettled batches", c["dt0.4"]["unsettled_batches"], 2)
check("unsettled list", macros.get("TradeUnsettledList"), r"$\Delta t/T_R$ = 0.4 (2 batches)")
if not re.search(r"& 0\.4\$\^\\ddagger\$ &", tex):
    fail.append("trade.tex: the dt 0.4 row lacks its double dagger")
# The reference's sigma_sat is an extrapolation (its fill reaches 1.9 lambda, sigma_sat 30 % above the floor's
# largest stress): the text says so; with a reference that reaches 3 lambda it says nothing.
check("reference extrapolation sentence", macros.get("TradeRefExtrapolationSentence"),
      r"Its fill reaches only $H=1.9\,\lambda$, so its $\sigma_\mathrm{sat}$ lies 30\,\% above the largest stress "
      r"measured on the floor: on this case $\sigma_\mathrm{sat}$ and $\lambda$ are extrapolations of the Janssen "
      r"fit, and the shortcuts' extrapolations are compared with the reference's.")
saturated = dict(re.findall(r"\\newcommand\{\\(\w+)\}\{([^\n]*)\}\n", open(f"{work}/trade-saturated.tex").read()))
check("no extrapolation sentence for a saturated reference", saturated.get("TradeRefExtrapolationSentence"), "")
for needed in ("\\TradeTable", "not safe", "unstable"):
    if needed not in tex:
        fail.append(f"trade.tex lacks {needed}")
print("\n".join(fail) if fail else "trade table: errors, verdicts, savings and dt macros as expected")
sys.exit(1 if fail else 0)
PY
