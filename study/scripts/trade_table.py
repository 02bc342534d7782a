"""The speed-accuracy trade's verdicts (rule trade_table): which shortcut is safe for which result, and what
it saves. Reads the trade cases' summaries (study/scripts/trade_fit.py) and writes

* trade.tex: macros for the text and the table \\TradeTable (knob, value, CPU seconds, cost saved, and per
  output the error in units of the reference's repeat scatter with its verdict);
* trade.json: the same numbers for figures/fig_trade.py.

The rule, stated once: an output of a trade case is the mean over its repeats; its error is
|mean - reference mean| / sd, with sd the standard deviation (n - 1) of the reference's repeats; the
shortcut is *safe* for that output when the error is below safe_sigma (study/config.yaml, trade.safe_sigma),
*not safe* otherwise, *unstable* when a run of the case blew up, and n/a when the fitter gave no value. An
output is *judged* only where the reference resolves it: a finite mean and a positive, finite repeat scatter
(an output the reference's fits leave unresolved in some repeat, or whose repeats do not scatter at all, has no
scale to measure errors in, so no shortcut is judged on it, and the text names it as not resolved). A case is
*safe for every judged output* only if it is safe for each of them (n/a there, a value the shortcut lost,
counts against it) and every batch of its runs met the settling criterion: a batch that ran to the maximum
settling time was measured before it came to rest, whatever the numbers say (such cases are marked with a
double dagger in the table). *safe_for_all* (in trade.json) is the stricter test over all five outputs.
Cost is the CPU time (user + system) of the case's simulations, summed over its repeats; the saving is the
reference's cost over the case's. Where most of the reference's repeats put sigma_sat more than 20 % above the
largest measured floor stress (janssen-fit's extrapolation mark), the text says how far its fill reaches
(H/lambda) and that sigma_sat and lambda are extrapolations there. Cases that reuse the reference runs (slab height, assignment) cost what the
reference costs; the repeats knob costs the first r of them.

Also runs outside Snakemake, for tests: trade_table.py SPEC.json OUT.tex OUT.json, where SPEC holds
{"fits": [summary paths], "cases": {...}, "safe_sigma": x, "seeds": [...], "diameter_d": D,
"particles": N, "particle_diameter_m": d,
"reference_dt_over_rayleigh": x}, as the rule's params."""
import json
import math
import os
import subprocess
import sys

# texnumbers.py (the paper's number formatter) lies beside this script; under Snakemake the script runs from a
# copy, so its directory is Snakemake's scriptdir.
sys.path.insert(0, globals()["snakemake"].scriptdir if "snakemake" in globals() else os.path.dirname(os.path.abspath(__file__)))
from texnumbers import integer, rounded, significant  # noqa: E402

OUTPUTS = [  # key, table heading, figure label
    ("sigma_sat", r"$\sigma_\mathrm{sat}$", r"saturation stress $\sigma_\mathrm{sat}$ (bottom)"),
    ("lambda", r"$\lambda$", r"Janssen length $\lambda$ (bottom)"),
    ("k_inf", r"$k_\infty$", r"deep wall ratio $k_{\mathrm{wall},\infty}$"),
    ("phi", r"$\phi$", r"bulk packing fraction $\phi$"),
    ("agreement", r"$\Delta_{b/i}$", r"bottom vs internal $\sigma_\mathrm{sat}$, $\Delta_{b/i}$"),
]
KNOB_LABELS = {
    "reference": "reference", "dt_over_rayleigh": r"$\Delta t/T_R$", "youngs_modulus_Pa": r"$E$ (Pa)",
    "settle_kinetic_energy": r"settling $E_k/(mgd)$", "settle_max_time_s": r"settling $t_\mathrm{max}$ (s)",
    "fill_height_d": r"fill height $H/d$", "rolling_friction_m": r"$\mu_r$ ($\mu$m)",
    "damping_prefactor": r"damping prefactor $p$", "slab_height_d": r"slab height $h/d$",
    "assignment": "slab assignment", "repeats": "repeats",
}
KNOB_SHORT = {
    "dt_over_rayleigh": r"$\Delta t/T_R$", "youngs_modulus_Pa": "$E$", "settle_kinetic_energy": "$E_k$",
    "settle_max_time_s": r"$t_\mathrm{max}$", "fill_height_d": "$H/d$", "rolling_friction_m": r"$\mu_r$",
    "damping_prefactor": "$p$", "slab_height_d": "$h/d$",
    "assignment": "assign.", "repeats": "repeats", "reference": "reference",
}


def number(x):
    return math.nan if x is None else float(x)


def estimate(fits, *path):
    e = fits
    for key in path:
        if not isinstance(e, dict) or key not in e or e[key] is None:
            return math.nan
        e = e[key]
    return number(e.get("value")) if isinstance(e, dict) else number(e)


def repeat_values(fit, particle_diameter):
    """Per repeat of a janssen-fit case JSON: the five outputs (NaN where the fitter wrote null)."""
    out = {k: [] for k, _, _ in OUTPUTS}
    for rep in fit["repeats"]:
        f = rep["fits"]
        bottom = estimate(f, "bottom", "janssen", "estimates", "saturation_stress_Pa")
        profile = estimate(f, "profile", "janssen", "estimates", "saturation_stress_Pa")
        out["sigma_sat"].append(bottom)
        out["lambda"].append(estimate(f, "bottom", "janssen", "estimates", "lambda_m") / particle_diameter)
        out["k_inf"].append(estimate(f, "stress_ratio", "k_wall", "estimates", "k_inf"))
        out["phi"].append(number(rep.get("bulk_packing_fraction")))
        out["agreement"].append((profile - bottom) / bottom if bottom else math.nan)
    return out


def reference_extrapolation(fit):
    """How far the reference's bottom Janssen fit reaches beyond its data, from janssen-fit's case summary (the
    fitter's rule, not a second one here): its extrapolation mark (sigma_sat more than 20 % above the largest
    measured stress in most repeats), sigma_sat over that stress, and the fill height over lambda (mean over the
    repeats, which the summary does not carry). NaN where absent."""
    janssen = ((fit.get("summary") or {}).get("bottom") or {}).get("janssen") or {}
    sat = number((janssen.get("saturation_stress_Pa") or {}).get("value"))
    measured = number((janssen.get("max_measured_stress_Pa") or {}).get("value"))
    reach = [number((((rep["fits"].get("bottom") or {}).get("janssen") or {}).get("saturation") or {})
                    .get("depth_over_lambda")) for rep in fit["repeats"]]
    return dict(extrapolated=bool(janssen.get("extrapolated")), depth_over_lambda=mean(reach),
                sat_over_measured=sat / measured if measured > 0 else math.nan)


def mean(xs):
    return sum(xs) / len(xs) if xs and all(math.isfinite(x) for x in xs) else math.nan


def sd(xs):
    if len(xs) < 2 or not all(math.isfinite(x) for x in xs):
        return math.nan
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


def verdict(error, safe_sigma):
    if not math.isfinite(error):
        return "n/a"
    return "safe" if error < safe_sigma else "not safe"


def judged(ref_output):
    """Whether the reference resolves an output well enough to judge shortcuts on it: a finite mean and a
    positive, finite repeat scatter, the unit of every error."""
    return math.isfinite(ref_output["mean"]) and math.isfinite(ref_output["sd"]) and ref_output["sd"] > 0


def unresolved_reason(values):
    """Why the reference's repeats do not resolve an output (judged() is false), for the text and the figure."""
    missing = sum(1 for v in values if not math.isfinite(v))
    if missing:
        return f"no value in {missing} of its {len(values)} repeats"
    if len(values) < 2:
        return "one repeat: no scatter"
    return "the same value in every repeat: no scatter to measure errors in"


def analyse(summaries, cases, safe_sigma, particle_diameter):
    """summaries: case name -> trade_fit.py summary; cases: case name -> {knob, value, kind, repeats, reference}.
    Returns the reference's statistics and, per case, cost, saving, and per output mean, error and verdict."""
    ref = summaries["ref"]
    if ref["status"] != "ok":
        raise SystemExit("trade: the reference case did not run to the end: " +
                         "; ".join(str(r.get("failure")) for r in ref["runs"]))
    ref_values = repeat_values(ref["fit"], particle_diameter)
    reference = {k: dict(mean=mean(v), sd=sd(v), values=v) for k, v in ref_values.items()}
    ref_cost = sum(r["cpu_s"] for r in ref["runs"])
    judged_keys = [k for k, _, _ in OUTPUTS if judged(reference[k])]
    result = dict(safe_sigma=safe_sigma, reference=reference, reference_cpu_s=ref_cost,
                  reference_steps=sum(r["steps"] or 0 for r in ref["runs"]), judged_outputs=judged_keys,
                  reference_extrapolation=reference_extrapolation(ref["fit"]),
                  unresolved={k: unresolved_reason(reference[k]["values"]) for k, _, _ in OUTPUTS
                              if k not in judged_keys},
                  cases={})
    for name, info in cases.items():
        s = summaries[name]
        cost = sum(r["cpu_s"] for r in s["runs"])
        c = dict(info, status=s["status"], cpu_s=cost, steps=sum(r["steps"] or 0 for r in s["runs"]),
                 saving=ref_cost / cost if cost > 0 else math.nan,
                 unstable_runs=sum(1 for r in s["runs"] if r["status"] != "finished"),
                 unsettled_batches=sum(len(r.get("unsettled_batches") or []) for r in s["runs"]),
                 failure=next((r["failure"] for r in s["runs"] if r["status"] != "finished"), None),
                 converged=bool(s["fit"]["converged"]) if s["fit"] else None, outputs={})
        values = repeat_values(s["fit"], particle_diameter) if s["status"] == "ok" else None
        for key, _, _ in OUTPUTS:
            if values is None:
                c["outputs"][key] = dict(mean=math.nan, error=math.nan, verdict="unstable")
                continue
            m = mean(values[key])
            r = reference[key]
            err = abs(m - r["mean"]) / r["sd"] if r["sd"] > 0 else math.nan
            c["outputs"][key] = dict(mean=m, error=err, verdict=verdict(err, safe_sigma))
        verdicts = [o["verdict"] for o in c["outputs"].values()]
        c["safe_for_all"] = all(v == "safe" for v in verdicts) and c["unsettled_batches"] == 0
        c["safe_for_judged"] = (bool(judged_keys) and c["unsettled_batches"] == 0 and
                                all(c["outputs"][k]["verdict"] == "safe" for k in judged_keys))
        result["cases"][name] = c
    return result


def parameter(v):
    """A knob's setting, printed as the configuration gives it (three significant digits at most): an input,
    not a measurement, so it is not rounded by the paper's formatter."""
    return f"{float(v):.3g}"


# Measured numbers (CPU seconds, savings, errors in units of the repeat scatter) go through the paper's
# formatter, texnumbers.significant (the twin of janssen-fit's), with these significant digits; counts through
# texnumbers.integer.
RATIO_DIGITS = 2
CPU_DIGITS = 3


def fmt_value(knob, v):
    if knob == "reference":
        return "--"
    if knob == "youngs_modulus_Pa":
        return rf"$10^{{{math.log10(float(v)):.3g}}}$"
    if knob == "rolling_friction_m":
        return f"{1e6 * float(v):g}"
    if isinstance(v, str):
        return v
    return parameter(v)


def cell(o):
    if o["verdict"] == "unstable":
        return "unstable"
    if o["verdict"] == "n/a":
        return "n/a"
    text = significant(o["error"], RATIO_DIGITS)
    return text + (" safe" if o["verdict"] == "safe" else r" \textbf{not safe}")


def poorly_determined(key, ref):
    """The reference's repeats scatter by more than half the output's scale (|mean|; 1 for the agreement,
    itself a fraction): there the verdicts are weak, since a large sd makes every shortcut look safe."""
    scale = 1.0 if key == "agreement" else abs(ref["mean"])
    return not math.isfinite(ref["sd"]) or ref["sd"] > 0.5 * scale


def dt_macros(result, ref_dt):
    dts = sorted((c for c in result["cases"].values() if c["knob"] == "dt_over_rayleigh"), key=lambda c: c["value"])
    m = {"TradeReferenceDt": parameter(ref_dt)}
    if not dts:
        return {**m, "TradeLargestSafeDt": "--", "TradeLargestStableDt": "--", "TradeSmallestUnstableDt": "none",
                "TradeDtValues": "none", "TradeCheapestSafeDtSentence": "no other step was tested"}
    points = [(float(ref_dt), True, True)] + [(float(c["value"]), c["status"] == "ok", c["safe_for_judged"]) for c in dts]
    m["TradeLargestSafeDt"] = parameter(max(v for v, ok, safe in points if ok and safe))
    m["TradeLargestStableDt"] = parameter(max(v for v, ok, safe in points if ok))
    unstable = [v for v, ok, _ in points if not ok]
    m["TradeSmallestUnstableDt"] = parameter(min(unstable)) if unstable else "none of those tested"
    m["TradeDtValues"] = ", ".join(f"{float(c['value']):g}" for c in dts)
    # The cheapest safe step (a larger step is not always cheaper: it may stop settling within max_time).
    safe = [c for c in dts if c["status"] == "ok" and c["safe_for_judged"]]
    cheapest = min(safe, key=lambda c: c["cpu_s"]) if safe else None
    if cheapest is None or cheapest["saving"] <= 1:
        m["TradeCheapestSafeDtSentence"] = "no step tested is both safe and cheaper than the reference's"
    else:
        m["TradeCheapestSafeDtSentence"] = (rf"the cheapest safe step is $\Delta t/T_R={parameter(cheapest['value'])}$, "
                                            rf"which saves ${significant(cheapest['saving'], RATIO_DIGITS)}\times$")
    return m


def macros(result, params):
    cases = result["cases"]
    shortcuts = {n: c for n, c in cases.items() if c["knob"] != "reference"}
    safe = {n: c for n, c in shortcuts.items() if c["safe_for_judged"]}
    heading = {key: head for key, head, _ in OUTPUTS}
    judged_keys = result["judged_outputs"]
    unresolved = [heading[k] for k in result["unresolved"]]
    unresolved_why = [f"{heading[k]} ({why})" for k, why in result["unresolved"].items()]
    # The repeats knob is left out: its repeats are a subset of the reference's, so it is near by construction.
    saving = {n: c for n, c in safe.items()
              if c["knob"] != "repeats" and math.isfinite(c["saving"]) and c["saving"] > 1.05}
    best = max(saving, key=lambda n: saving[n]["saving"]) if saving else None
    sims = [c for c in cases.values() if c["kind"] == "run"]
    m = {
        "TradeSafeSigma": f"{result['safe_sigma']:g}",
        "TradeCaseDiameter": f"{params['diameter_d']:g}",
        "TradeCaseParticles": integer(params["particles"]),
        "TradeRepeats": integer(len(params["seeds"])),
        "TradeSeeds": ", ".join(str(s) for s in params["seeds"]),
        "TradeReferenceCpu": significant(result["reference_cpu_s"], CPU_DIGITS),
        "TradeShortcuts": integer(len(shortcuts)),
        "TradeSafeCount": integer(len(safe)),
        "TradeSafeList": ", ".join(f"{KNOB_LABELS[c['knob']]} = {fmt_value(c['knob'], c['value'])}" for c in safe.values()) or "none",
        "TradeNotSafeList": ", ".join(f"{KNOB_LABELS[c['knob']]} = {fmt_value(c['knob'], c['value'])}"
                                      for c in shortcuts.values()
                                      if any(c["outputs"][k]["verdict"] != "safe" for k in judged_keys)) or "none",
        "TradeUnresolvedOutputs": ", ".join(unresolved) or "none",
        # Said where it applies, and only there: an output nobody can be judged on is named, not counted as a failure.
        "TradeUnresolvedSentence": (
            f"The reference does not resolve {'; '.join(unresolved_why)} on this case (n/a in the table), so no "
            f"shortcut is judged on {'it' if len(unresolved) == 1 else 'them'}: safe here means safe for every "
            f"other output ({', '.join(heading[k] for k in judged_keys) or 'none'})." if unresolved else ""),
        "TradeUnresolvedAbstract": (f" ({', '.join(unresolved)}, which the reference does not resolve, not judged)"
                                    if unresolved else ""),
        "TradeUnsettledList": ", ".join(f"{KNOB_LABELS[c['knob']]} = {fmt_value(c['knob'], c['value'])}"
                                        f" ({c['unsettled_batches']} batches)"
                                        for c in shortcuts.values() if c["unsettled_batches"]) or "none",
        "TradeBestSavingSentence": (
            rf"the largest saving among those that run their own simulations is "
            rf"${significant(saving[best]['saving'], RATIO_DIGITS)}\times$ "
            f"({KNOB_LABELS[saving[best]['knob']]} = {fmt_value(saving[best]['knob'], saving[best]['value'])})"
            if best else "none of those that run their own simulations saves more than 5 \\%"),
        "TradeSimulations": integer(sum(c["repeats"] for c in sims)),
        "TradeUnstableRuns": integer(sum(c["unstable_runs"] for c in sims)),
        "TradeCpuMinutes": significant(sum(c["cpu_s"] for c in sims) / 60, CPU_DIGITS),
    }
    for key, _, _ in OUTPUTS:
        name = {"sigma_sat": "SatStress", "lambda": "Lambda", "k_inf": "KInf", "phi": "Phi", "agreement": "Agreement"}[key]
        r = result["reference"][key]
        # The sd keeps two significant digits and the mean the same decimals: the paper's formatter
        # (texnumbers.rounded, the twin of janssen-fit's).
        m[f"TradeRef{name}"], m[f"TradeRef{name}Sd"] = rounded(r["mean"], r["sd"])
    # A small case's fill may not reach the saturation: then its sigma_sat is the fit's extrapolation, and the
    # text says so (the main cases reach about 3 lambda; Table 7 marks theirs the same way).
    x = result["reference_extrapolation"]
    m["TradeRefExtrapolationSentence"] = (
        f"Its fill reaches only $H={significant(x['depth_over_lambda'], 2)}\\,\\lambda$, so its $\\sigma_\\mathrm{{sat}}$ "
        f"lies {significant(100 * (x['sat_over_measured'] - 1), 2)}\\,\\% above the largest stress measured on "
        r"the floor: on this case $\sigma_\mathrm{sat}$ and $\lambda$ are extrapolations of the Janssen fit, and the "
        r"shortcuts' extrapolations are compared with the reference's."
        if x["extrapolated"] and math.isfinite(x["depth_over_lambda"]) and math.isfinite(x["sat_over_measured"]) else "")
    # Among the judged outputs only: an unresolved one is said to be unresolved (above), not weak.
    poor = [head for key, head, _ in OUTPUTS
            if key in judged_keys and poorly_determined(key, result["reference"][key])]
    m["TradePoorSentence"] = (
        f"On this small case the reference's own scatter exceeds half the output's size for {', '.join(poor)}, "
        r"whose verdicts are therefore weak: a large $\sigma$ makes every shortcut look safe." if poor else "")
    m.update(dt_macros(result, float(params["reference_dt_over_rayleigh"])))
    return m


def table(result):
    heads = " & ".join(h for _, h, _ in OUTPUTS)
    lines = [r"\begin{tabular}{llrrr" + "l" * len(OUTPUTS) + "}", r"\hline",
             rf"knob & value & CPU s & steps & saved $\times$ & {heads} \\", r"\hline"]
    ref = result["reference"]
    lines.append(r"reference & -- & " + f"{significant(result['reference_cpu_s'], CPU_DIGITS)} & "
                 f"{integer(result['reference_steps'])} & 1 & " +
                 " & ".join(rounded(ref[k]['mean'], ref[k]['sd'])[0] for k, _, _ in OUTPUTS) + r" \\")
    lines.append(r"repeat scatter $\sigma$ & & & & & " +
                 " & ".join(rounded(ref[k]['mean'], ref[k]['sd'])[1] for k, _, _ in OUTPUTS) + r" \\")
    lines.append(r"\hline")
    last = None
    for c in result["cases"].values():
        if c["knob"] == "reference":
            continue
        knob = KNOB_LABELS[c["knob"]] if c["knob"] != last else ""
        last = c["knob"]
        saving = significant(c["saving"], RATIO_DIGITS) if math.isfinite(c["saving"]) and c["status"] == "ok" else "--"
        mark = "" if c["converged"] in (True, None) else r"$^\dagger$"
        mark += r"$^\ddagger$" if c["unsettled_batches"] else ""
        steps = integer(c["steps"])
        lines.append(f"{knob} & {fmt_value(c['knob'], c['value'])}{mark} & {significant(c['cpu_s'], CPU_DIGITS)} & {steps} & {saving} & " +
                     " & ".join(cell(c["outputs"][k]) for k, _, _ in OUTPUTS) + r" \\")
    lines += [r"\hline", r"\end{tabular}"]
    return "\n".join(lines)


def finite_or_null(x):
    """JSON has no NaN: undetermined numbers become null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: finite_or_null(v) for k, v in x.items()}
    if isinstance(x, list):
        return [finite_or_null(v) for v in x]
    return x


def write(result, params, tex_path, json_path):
    with open(tex_path, "w") as f:
        f.write("% Generated by study/scripts/trade_table.py from the trade cases' fits.\n")
        for k, v in macros(result, params).items():
            f.write(f"\\newcommand{{\\{k}}}{{{v}}}\n")
        f.write("\\newcommand{\\TradeTable}{%\n" + table(result) + "}\n")
    with open(json_path, "w") as f:
        json.dump(finite_or_null(dict(result, outputs=[dict(key=k, label=l) for k, _, l in OUTPUTS],
                                      knob_labels=KNOB_SHORT)), f, indent=1, allow_nan=False)


def main(fit_paths, cases, params, tex_path, json_path):
    summaries = {}
    for p in fit_paths:
        with open(p) as f:
            s = json.load(f)
        summaries[s["case"]] = s
    result = analyse(summaries, cases, float(params["safe_sigma"]), float(params["particle_diameter_m"]))
    write(result, params, tex_path, json_path)


def engine_scales(dem, scene, overrides=()):
    """The derived scales the engine computes for a scene (`dem check --json`; the Rayleigh time is computed
    only there, docs/physics.md §3). allow_unstable: the scales of any step are wanted, not its refusal."""
    cmd = [dem, "check", "--json", scene, "--set", "time.allow_unstable=true"]
    for kv in overrides:
        cmd += ["--set", kv]
    return json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)


if "snakemake" in globals():
    sm = globals()["snakemake"]
    reference_dt_over_rayleigh = engine_scales(sm.input.dem, sm.input.scene)["dt_over_rayleigh"]
    main(list(sm.input.fits), dict(sm.params.cases),
         dict(safe_sigma=sm.params.safe_sigma, seeds=list(sm.params.seeds), diameter_d=sm.params.diameter_d,
              particles=sm.params.particles, particle_diameter_m=sm.params.particle_diameter_m,
              reference_dt_over_rayleigh=reference_dt_over_rayleigh),
         sm.output.tex, sm.output.json)
    with open(sm.log[0], "w") as log:
        log.write("inputs:\n" + "".join(f"  {p}\n" for p in sm.input.fits))
elif __name__ == "__main__":
    with open(sys.argv[1]) as f:
        spec = json.load(f)
    main(spec["fits"], spec["cases"], spec, sys.argv[2], sys.argv[3])
