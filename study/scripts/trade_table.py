"""The speed-accuracy trade's verdicts (rule trade_table): which setting is safe for which result, and what
it saves. Reads the trade cases' summaries (study/scripts/trade_fit.py) and writes

* trade.tex: macros for the text and the table \\TradeTable (knob, value, cost in particle-steps and its
  saving, CPU seconds and their saving, and per output the error in units of the reference's repeat scatter
  with its 95 % interval and its verdict);
* trade.json: the same numbers for figures/fig_trade.py.

The rule, stated once (docs/trade.md has its derivation and its error rates). An output of a case is the mean
over its repeats; its *error* is e = |mean - reference mean| / s_r, with s_r the standard deviation (n - 1) of
the reference's repeats. The error is itself measured from a few repeats, so it comes with a 95 % interval:
the difference of the means is Welch's (both cases' repeats: standard error sqrt(s_c^2/n_c + s_r^2/n_r),
Welch-Satterthwaite degrees of freedom nu), and the interval on the true shift in units of the reference's
true scatter inverts the noncentral t distribution of Welch's statistic e/g (g = that standard error over
s_r; noncentrality delta/g), so that the scatter of s_r itself is counted too. A setting is *safe* for an
output when the interval's upper end lies below safe_sigma (study/config.yaml, trade.safe_sigma), *not safe*
when its lower end lies above it, and *not resolved* otherwise (an error equal to safe_sigma is never
resolved); *unstable* when a run of the case blew up; *not resolved*, with no number and its reason (the
table's pilcrow), when the case lost the output in a repeat: the fitter wrote null there, or the Janssen
lambda the output is made of (sigma_sat, lambda: the bottom fit's; the agreement: both fits') is not usable
there (janssen-fit's lambda_usable: at a solver bound or not determined by the data, whose sigma_sat and
lambda are the bound's numbers, not estimates); n/a when the case has fewer than two repeats. With four repeats each and no effect, the rule says "not safe" in 0.05 % of trials
(the former point rule, not safe when e >= safe_sigma, in 6.6 %) and "safe" in 48 %; a true shift of exactly
safe_sigma is called safe in 4.0 % and not safe in 3.0 % (Monte Carlo, normal repeats of equal scatter, 4 x 10^5
trials; the macros TradeFalseAlarm, TradeNoEffectSafe and TradeBoundarySafe recompute them for the profile's
repeats, and tests/pipeline/trade_table.sh checks them).

An output is *judged* only where the reference resolves it: a finite mean and a positive, finite repeat
scatter (an output the reference's fits leave unresolved in some repeat, or whose repeats do not scatter at
all, has no scale to measure errors in, so no case is judged on it, and the text names it as not resolved).
A case's verdict: *unstable* (a run blew up: no outputs), *not judged* (the repeats knob: the first r of the
reference's own repeats, whose mean lies within sqrt((n-1)(n-r)/(nr)) s_r of the full mean by construction,
so no verdict on it could fail; the text gives instead the precision it loses, sqrt(n/r)), *not safe* (not
safe for a judged output), *unsettled* (batches of its runs ran to the maximum settling time: measured before
they came to rest, never counted safe, whatever the numbers say; marked with a double dagger), *safe* (safe
for every judged output), or *not resolved* (any other: an interval that straddles safe_sigma, or a judged
output the case lost). *safe_for_all* (in trade.json) is the stricter test over all five outputs.

Cost is deterministic: particle-steps, the steps of the case's runs (status files) times its particle count,
summed over its repeats; the saving is the reference's over the case's (null for a case that blew up). CPU time
(user + system, summed over the repeats) is the measured second column: identical work scatters by the
repeats' pooled CPU-per-step scatter (TradeCpuNoise), so a CPU saving counts as a measured gain only where its
95 % interval from that scatter lies above 1. A run resumed from a checkpoint (status file's `resumed`, or an
engine wall time that exceeds the job's) measured only its last segment's CPU: it is marked, its case has no
CPU saving, and it is left out of the scatter. Where most of the reference's repeats put sigma_sat more than
20 % above the largest measured floor stress (janssen-fit's extrapolation mark), the text says how far its fill
reaches (H/lambda) and that sigma_sat and lambda are extrapolations there; a deeper fill then measures the
reference's bias, not a setting's error. Cases that reuse the reference runs (slab height, assignment) cost
what the reference costs; the repeats knob costs the first r of them.

Also runs outside Snakemake, for tests: trade_table.py SPEC.json OUT.tex OUT.json, where SPEC holds
{"fits": [summary paths], "cases": {...}, "safe_sigma": x, "seeds": [...], "diameter_d": D,
"particles": N, "particle_diameter_m": d,
"reference_dt_over_rayleigh": x}, as the rule's params (a case's "particles" defaults to N)."""
import json
import math
import os
import subprocess
import sys

import numpy as np
from scipy import optimize, stats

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


# The outputs made of a Janssen fit's lambda, and the sources whose fits they need: sigma_sat = gamma lambda and
# lambda of the bottom curve, and the agreement from both curves' sigma_sat.
LAMBDA_SOURCES = {"sigma_sat": ("bottom",), "lambda": ("bottom",), "agreement": ("bottom", "profile")}
NOT_USABLE = "lambda not usable"  # the reason's words (janssen-fit's lambda_usable false)


def lambda_usable(f, source):
    """janssen-fit's verdict on a repeat's Janssen fit of one source (lambda_usable, docs/fit.md "Usable λ"):
    converged with a covariance, lambda off its solver bounds and determined by the data. Where it is false the
    estimates are the solver's numbers at (or near) a bound, not estimates: a hydrostatic curve's lambda is
    10^4 z_max and its sigma_sat gamma times that. A fit without the flag is not janssen-fit's case JSON."""
    fit = (f.get(source) or {}).get("janssen")
    if not isinstance(fit, dict):
        return True  # no fit at all: its estimates are missing (NaN), which says so by itself
    if not isinstance(fit.get("lambda_usable"), bool):
        raise SystemExit(f"trade: fits/{source}/janssen/lambda_usable is {fit.get('lambda_usable')!r}, expected true "
                         "or false (janssen-fit's case JSON, docs/fit.md)")
    return fit["lambda_usable"]


def repeat_values(fit, particle_diameter):
    """Per repeat of a janssen-fit case JSON: the five outputs, NaN where the fitter wrote null and, for the
    outputs made of a Janssen lambda (LAMBDA_SOURCES), where that repeat's lambda is not usable (the fitter's
    own rule: its case summary reports sigma_sat, lambda and k only where every repeat's is)."""
    out = {k: [] for k, _, _ in OUTPUTS}
    for rep in fit["repeats"]:
        f = rep["fits"]
        usable = {source: lambda_usable(f, source) for source in ("bottom", "profile")}
        bottom = estimate(f, "bottom", "janssen", "estimates", "saturation_stress_Pa")
        profile = estimate(f, "profile", "janssen", "estimates", "saturation_stress_Pa")
        out["sigma_sat"].append(bottom)
        out["lambda"].append(estimate(f, "bottom", "janssen", "estimates", "lambda_m") / particle_diameter)
        out["k_inf"].append(estimate(f, "stress_ratio", "k_wall", "estimates", "k_inf"))
        out["phi"].append(number(rep.get("bulk_packing_fraction")))
        out["agreement"].append((profile - bottom) / bottom if bottom else math.nan)
        for key, sources in LAMBDA_SOURCES.items():
            if not all(usable[s] for s in sources):
                out[key][-1] = math.nan
    return out


def not_usable_counts(fit):
    """Per output: how many repeats lost it because a Janssen lambda it is made of is not usable."""
    counts = {k: 0 for k, _, _ in OUTPUTS}
    for rep in fit["repeats"]:
        for key, sources in LAMBDA_SOURCES.items():
            counts[key] += 0 if all(lambda_usable(rep["fits"], s) for s in sources) else 1
    return counts


def tex_reason(why):
    """A reason as the paper sets it: "lambda not usable" with the symbol."""
    return why.replace(NOT_USABLE, r"$\lambda$ not usable")


def missing_reason(values, not_usable, whose=""):
    """Why an output has no value in some repeat: the Janssen lambda it is made of is not usable there (at a
    solver bound, or not determined by the data), or the fitter wrote null. "" where every repeat has one."""
    missing = sum(1 for v in values if not math.isfinite(v))
    if not missing:
        return ""
    of = f"of {whose}{len(values)} repeats"
    if not_usable == missing:
        return f"{NOT_USABLE} in {missing} {of}"
    if not_usable:
        return f"no value in {missing} {of} ({NOT_USABLE} in {not_usable})"
    return f"no value in {missing} {of}"


def reference_extrapolation(fit):
    """How far the reference's bottom Janssen fit reaches beyond its data, from janssen-fit's case summary (the
    fitter's rule, not a second one here): its extrapolation mark (sigma_sat more than 20 % above the largest
    measured stress in most repeats), sigma_sat over that stress, and the fill height over lambda (mean over the
    repeats, which the summary does not carry). NaN where absent."""
    janssen = ((fit.get("summary") or {}).get("bottom") or {}).get("janssen") or {}
    sat = number((janssen.get("saturation_stress_Pa") or {}).get("value"))
    measured = number((janssen.get("max_measured_stress_Pa") or {}).get("value"))
    # H/lambda of a lambda that is not usable is the bound's (10^-4 for a hydrostatic curve): no reach (NaN).
    reach = [number((((rep["fits"].get("bottom") or {}).get("janssen") or {}).get("saturation") or {})
                    .get("depth_over_lambda")) if lambda_usable(rep["fits"], "bottom") else math.nan
             for rep in fit["repeats"]]
    return dict(extrapolated=bool(janssen.get("extrapolated")), depth_over_lambda=mean(reach),
                sat_over_measured=sat / measured if measured > 0 else math.nan)


def mean(xs):
    return sum(xs) / len(xs) if xs and all(math.isfinite(x) for x in xs) else math.nan


def sd(xs):
    if len(xs) < 2 or not all(math.isfinite(x) for x in xs):
        return math.nan
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


# --- The verdict on one output (the rule above; docs/trade.md "The verdict"). ---
# Why this form: the error divides by s_r, itself estimated from n_r repeats (3 degrees of freedom at four), so
# an interval of the difference alone in units of s_r (error +- t * its standard error) treats a random unit as
# fixed: at a true shift of exactly safe_sigma it says "not safe" in 12 % of trials, not 2.5 %. Welch's
# statistic e/g is, for normal repeats, noncentral t with noncentrality (true shift)/g, which counts both the
# means' and s_r's scatter (exact when the case scatters as the reference does and g is known; the plug-in of
# s_c/s_r in g is Welch's approximation). Each end of the 95 % interval is a one-sided 97.5 % bound: at a true
# shift of exactly safe_sigma, four repeats each, "safe" comes out in 4.0 % of trials and "not safe" in 3.0 %.
# Cases that reuse the reference's runs (slab height, assignment) or repeat them bitwise (a settling limit
# that no batch reaches) are not independent of it: Welch's interval is then wider than it needs to be, which
# can only turn a verdict into "not resolved", never into a wrong one. Why the error is not paired by seed
# (measured: the cases with a fill of their own do not correlate with the reference seed by seed):
# docs/trade.md, study/scripts/trade_pairing.py.
CONFIDENCE = 0.95
TAIL = (1 - CONFIDENCE) / 2


def welch_scale(n_c, s_c, n_r, s_r):
    """g, the standard error of the difference of the means in units of s_r, sqrt(s_c^2/(n_c s_r^2) + 1/n_r),
    and its Welch-Satterthwaite degrees of freedom. Works on numpy arrays too (the Monte Carlo below)."""
    a = np.asarray(s_c, float) ** 2 / (n_c * np.asarray(s_r, float) ** 2)
    b = 1.0 / n_r
    return np.sqrt(a + b), (a + b) ** 2 / (a ** 2 / (n_c - 1) + b ** 2 / (n_r - 1))


def cdf(delta, t, nu, g):
    """P(T <= t) for Welch's statistic T = (difference of the means)/(its standard error) when the true shift is
    delta reference sd: T is noncentral t, nu degrees of freedom, noncentrality delta/g. Falls as delta grows.
    (Boost's noncentral t flags "invalid" at some integer nu, e.g. 2, while its values are right: they match
    nu = 2 + 1e-7; the flag is silenced, and a value that is really not finite makes the verdict not resolved.)"""
    with np.errstate(invalid="ignore"):
        return stats.nct.cdf(t, nu, np.asarray(delta, float) / g)


def rule(error, g, nu, safe_sigma):
    """The three-way verdict from the error and its Welch scale: the same test as the interval's ends (below)
    against safe_sigma, without solving for them (T's sign is the difference's: with t = e/g >= 0 the interval
    on the shift's size is [max(0, lower), upper]). Works on numpy arrays (the Monte Carlo)."""
    p = cdf(safe_sigma, np.asarray(error, float) / g, nu, g)
    return np.where(p < TAIL, "safe", np.where(p > 1 - TAIL, "not safe", "not resolved"))


def interval(error, g, nu):
    """The 95 % interval of the size of the true shift in reference sd, from the interval of the signed shift
    (the difference taken with the sign that makes it positive): the shifts at which t = e/g is the 97.5 % and
    the 2.5 % point of T, its lower end clipped at 0. It is never empty, and an error of 0 (identical runs)
    gets [0, upper], upper the shift that 4 repeats cannot tell from none."""
    t = error / g  # >= 0, so P(T <= t) >= 1/2 at no shift: the upper end is positive, the lower one clipped
    hi = max(4.0 * error, 4.0)
    while cdf(hi, t, nu, g) > TAIL:
        hi *= 2
    upper = optimize.brentq(lambda d: cdf(d, t, nu, g) - TAIL, 0.0, hi, xtol=1e-10)
    if cdf(0.0, t, nu, g) <= 1 - TAIL:
        return 0.0, upper
    return optimize.brentq(lambda d: cdf(d, t, nu, g) - (1 - TAIL), 0.0, upper, xtol=1e-10), upper


def compare(case_values, ref, safe_sigma, not_usable=0):
    """One output of one case against the reference (ref: mean, sd, values): error, interval, verdict.
    A case that lost the output in a repeat (the fitter wrote null, or not_usable of its repeats' Janssen lambda
    is not usable) is "not resolved", with no number and its reason: the mean of the repeats that kept a value
    is a selection, and a lambda at its bound is no value (the fitter's rule, docs/fit.md "Case summary").
    (Before, the NaN mean gave "n/a" and the case "not resolved" without a reason.) One repeat: n/a."""
    n_c, n_r = len(case_values), len(ref["values"])
    m = mean(case_values)
    missing = missing_reason(case_values, not_usable)
    if missing:
        return dict(mean=math.nan, error=math.nan, lower=math.nan, upper=math.nan, verdict="not resolved",
                    reason=missing)
    if not math.isfinite(m) or n_c < 2:
        return dict(mean=m, error=math.nan, lower=math.nan, upper=math.nan, verdict="n/a",
                    reason="one repeat: no scatter" if n_c < 2 else "no finite mean")
    e = abs(m - ref["mean"]) / ref["sd"]
    g, nu = welch_scale(n_c, sd(case_values), n_r, ref["sd"])
    g, nu = float(g), float(nu)
    lower, upper = interval(e, g, nu)
    return dict(mean=m, error=e, lower=lower, upper=upper, standard_error=g, dof=nu,
                verdict=str(rule(e, g, nu, safe_sigma)))


def error_rates(repeats, safe_sigma, trials=100000, seed=20261224):
    """The rule's rates for this many repeats in the case and the reference, by Monte Carlo with normal repeats
    of equal scatter (a fixed seed: the same numbers on every run): no effect -> P(not safe), the false alarm,
    and P(safe); a true shift of exactly safe_sigma -> P(safe). The former point rule (error >= safe_sigma is
    not safe) is given beside it. None where the repeats are too few for a scatter."""
    if repeats < 2:
        return None
    rng = np.random.default_rng(seed)
    out = {}
    for name, shift in (("no_effect", 0.0), ("at_threshold", safe_sigma)):
        r = rng.standard_normal((trials, repeats))
        c = shift + rng.standard_normal((trials, repeats))
        s_r = r.std(axis=1, ddof=1)
        e = np.abs(c.mean(axis=1) - r.mean(axis=1)) / s_r
        g, nu = welch_scale(repeats, c.std(axis=1, ddof=1), repeats, s_r)
        v = rule(e, g, nu, safe_sigma)
        out[name] = {k: float(np.mean(v == k)) for k in ("safe", "not safe", "not resolved")}
        out[name]["point_rule_not_safe"] = float(np.mean(e >= safe_sigma))
    return dict(repeats=repeats, trials=trials, **out)


def judged(ref_output):
    """Whether the reference resolves an output well enough to judge settings on it: a finite mean and a
    positive, finite repeat scatter, the unit of every error."""
    return math.isfinite(ref_output["mean"]) and math.isfinite(ref_output["sd"]) and ref_output["sd"] > 0


def unresolved_reason(values, not_usable=0):
    """Why the reference's repeats do not resolve an output (judged() is false), for the text and the figure."""
    missing = missing_reason(values, not_usable, whose="its ")
    if missing:
        return missing
    if len(values) < 2:
        return "one repeat: no scatter"
    return "the same value in every repeat: no scatter to measure errors in"


# --- Cost: particle-steps (deterministic) first, CPU time (measured) second. ---
def resumed(run):
    """A run resumed from a checkpoint: trade_run.py says so, or (status files written before it did) the
    engine's wall time, which counts every segment of the run (docs/run-file.md, wall_time_s), exceeds the
    job's own, which timed only the last: then cpu_s, from that job's getrusage, misses the earlier segments."""
    if "resumed" in run:
        return bool(run["resumed"])
    engine, job = run.get("run_wall_time_s"), run.get("wall_s")
    return engine is not None and job is not None and engine > 1.02 * job + 0.5


def cpu_noise(summaries, cases):
    """The relative scatter of CPU seconds per step between the repeats of a case that runs its own
    simulations (same settings, so the same work per step): pooled over those cases, resumed runs left out.
    (scatter, degrees of freedom); NaN where no case has two such runs."""
    squares, dof = 0.0, 0
    for name, info in cases.items():
        if info["kind"] != "run" or summaries[name]["status"] != "ok":
            continue
        rates = [r["cpu_s"] / r["steps"] for r in summaries[name]["runs"] if r["steps"] and not resumed(r)]
        if len(rates) < 2:
            continue
        m = sum(rates) / len(rates)
        squares += sum((x / m - 1) ** 2 for x in rates)
        dof += len(rates) - 1
    return (math.sqrt(squares / dof), dof) if dof else (math.nan, 0)


def cpu_relative_error(runs, noise):
    """Relative standard error of a case's CPU total from the per-run scatter: noise * sqrt(sum c^2) / sum c."""
    total = sum(r["cpu_s"] for r in runs)
    return noise * math.sqrt(sum(r["cpu_s"] ** 2 for r in runs)) / total if total > 0 else math.nan


def cost(summary, particles):
    """Particle-steps, CPU seconds and resumed runs of a case's simulations; particle-steps None unless the
    case ran to the end (a run that blew up has no step count, and its cost is no saving)."""
    runs = summary["runs"]
    ok = summary["status"] == "ok" and all(r["steps"] is not None for r in runs)
    steps = sum(r["steps"] for r in runs) if ok else None
    return dict(steps=steps, particle_steps=steps * particles if ok else None,
                cpu_s=sum(r["cpu_s"] for r in runs), resumed_runs=sum(1 for r in runs if resumed(r)))


PHYSICAL_KNOBS = ("rolling_friction_m", "damping_prefactor")  # parameters of the contact model, not numerics
ANALYSIS_KNOBS = ("slab_height_d", "assignment", "repeats")  # no new simulation


def case_verdict(c, judged_keys):
    """The case's verdict from its outputs' (the order of the rule in the module's docstring)."""
    if c["status"] != "ok":
        return "unstable"
    if c["knob"] == "repeats":
        return "not judged"
    verdicts = [c["outputs"][k]["verdict"] for k in judged_keys]
    if "not safe" in verdicts:
        return "not safe"
    if c["unsettled_batches"]:
        return "unsettled"
    if judged_keys and all(v == "safe" for v in verdicts):
        return "safe"
    return "not resolved"


def analyse(summaries, cases, safe_sigma, particle_diameter, particles):
    """summaries: case name -> trade_fit.py summary; cases: case name -> {knob, value, kind, repeats, reference,
    particles}. Returns the reference's statistics and, per case, cost, saving, and per output mean, error,
    interval and verdict, and the case's verdict."""
    ref = summaries["ref"]
    if ref["status"] != "ok":
        raise SystemExit("trade: the reference case did not run to the end: " +
                         "; ".join(str(r.get("failure")) for r in ref["runs"]))
    ref_values = repeat_values(ref["fit"], particle_diameter)
    ref_not_usable = not_usable_counts(ref["fit"])
    reference = {k: dict(mean=mean(v), sd=sd(v), values=v) for k, v in ref_values.items()}
    ref_cost = cost(ref, cases["ref"].get("particles", particles))
    noise, noise_dof = cpu_noise(summaries, cases)
    quantile = float(stats.t.ppf(1 - TAIL, noise_dof)) if noise_dof else math.nan
    ref_cpu_error = cpu_relative_error(ref["runs"], noise)
    judged_keys = [k for k, _, _ in OUTPUTS if judged(reference[k])]
    result = dict(safe_sigma=safe_sigma, confidence=CONFIDENCE, reference=reference,
                  reference_cpu_s=ref_cost["cpu_s"], reference_steps=ref_cost["steps"],
                  reference_particle_steps=ref_cost["particle_steps"],
                  cpu_noise=noise, cpu_noise_dof=noise_dof, judged_outputs=judged_keys,
                  error_rates=error_rates(len(ref["runs"]), safe_sigma),
                  reference_extrapolation=reference_extrapolation(ref["fit"]),
                  unresolved={k: unresolved_reason(reference[k]["values"], ref_not_usable[k]) for k, _, _ in OUTPUTS
                              if k not in judged_keys},
                  cases={})
    for name, info in cases.items():
        s = summaries[name]
        k = cost(s, info.get("particles", particles))
        ok = s["status"] == "ok"
        c = dict(info, status=s["status"], **k,
                 saving=ref_cost["particle_steps"] / k["particle_steps"] if ok and k["particle_steps"] else math.nan,
                 unstable_runs=sum(1 for r in s["runs"] if r["status"] != "finished"),
                 unsettled_batches=sum(len(r.get("unsettled_batches") or []) for r in s["runs"]),
                 failure=next((r["failure"] for r in s["runs"] if r["status"] != "finished"), None),
                 converged=bool(s["fit"]["converged"]) if s["fit"] else None, outputs={})
        # The measured CPU saving and its 95 % interval; none where a run (the case's or the reference's) was
        # resumed (its CPU misses segments) or the case blew up.
        c["cpu_saving"] = c["cpu_saving_lower"] = c["cpu_saving_upper"] = math.nan
        if ok and k["cpu_s"] > 0 and not k["resumed_runs"] and not ref_cost["resumed_runs"]:
            c["cpu_saving"] = ref_cost["cpu_s"] / k["cpu_s"]
            if info["kind"] == "run" and name != "ref":
                half = quantile * math.hypot(ref_cpu_error, cpu_relative_error(s["runs"], noise))
                c["cpu_saving_lower"], c["cpu_saving_upper"] = c["cpu_saving"] * math.exp(-half), c["cpu_saving"] * math.exp(half)
        c["cpu_gain"] = (None if not math.isfinite(c["cpu_saving_lower"]) else
                         "gain" if c["cpu_saving_lower"] > 1 else "loss" if c["cpu_saving_upper"] < 1 else "within noise")
        values = repeat_values(s["fit"], particle_diameter) if ok else None
        not_usable = not_usable_counts(s["fit"]) if ok else None
        for key, _, _ in OUTPUTS:
            if values is None:
                c["outputs"][key] = dict(mean=math.nan, error=math.nan, lower=math.nan, upper=math.nan,
                                         verdict="unstable")
            elif not judged(reference[key]):
                c["outputs"][key] = dict(mean=mean(values[key]), error=math.nan, lower=math.nan, upper=math.nan,
                                         verdict="n/a")
            elif info["knob"] == "repeats":
                # A subset of the reference's repeats: its distance from the full mean, but no interval (the two
                # are not independent samples) and no verdict (it is bounded by construction).
                m = mean(values[key])
                e = abs(m - reference[key]["mean"]) / reference[key]["sd"]
                c["outputs"][key] = dict(mean=m, error=e, lower=math.nan, upper=math.nan,
                                         verdict="not judged" if math.isfinite(e) else "n/a")
                if not math.isfinite(e):
                    c["outputs"][key]["reason"] = missing_reason(values[key], not_usable[key]) or "no finite mean"
            else:
                c["outputs"][key] = compare(values[key], reference[key], safe_sigma, not_usable[key])
        c["verdict"] = case_verdict(c, judged_keys)
        c["safe_for_judged"] = c["verdict"] == "safe"
        c["safe_for_all"] = c["safe_for_judged"] and all(o["verdict"] == "safe" for o in c["outputs"].values())
        if info["knob"] == "repeats":  # the precision it gives up: sd/sqrt(r) against sd/sqrt(n)
            c["precision_loss"] = math.sqrt(len(ref["runs"]) / info["repeats"])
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


def interval_text(o):
    return f"{significant(o['error'], RATIO_DIGITS)}\\,[{significant(o['lower'], RATIO_DIGITS)}, {significant(o['upper'], RATIO_DIGITS)}]"


CELL_WORDS = {"safe": " safe", "not safe": r" \textbf{not safe}", "not resolved": " n.r.", "not judged": " n.j."}
LOST_MARK = r"$^\P$"  # a case that lost the output in a repeat: n.r. without a number; the table's last row says why


def cell(o):
    if o["verdict"] == "not resolved" and o.get("reason"):
        return "n.r." + LOST_MARK
    if o["verdict"] in ("unstable", "n/a"):
        return o["verdict"]
    if o["verdict"] == "not judged":
        return significant(o["error"], RATIO_DIGITS) + CELL_WORDS["not judged"]
    return interval_text(o) + CELL_WORDS[o["verdict"]]


def poorly_determined(key, ref):
    """The reference's repeats scatter by more than half the output's scale (|mean|; 1 for the agreement,
    itself a fraction): there the verdicts are weak, since a large sd makes every setting look safe."""
    scale = 1.0 if key == "agreement" else abs(ref["mean"])
    return not math.isfinite(ref["sd"]) or ref["sd"] > 0.5 * scale


def name_of(c):
    return f"{KNOB_LABELS[c['knob']]} = {fmt_value(c['knob'], c['value'])}"


def names(cs):
    return ", ".join(name_of(c) for c in cs) or "none"


def saving_text(c):
    """'saves 2.6x (CPU 2.2x)': the deterministic saving, then the measured one where there is one."""
    text = rf"saves ${significant(c['saving'], RATIO_DIGITS)}\times$ in particle-steps"
    if math.isfinite(c["cpu_saving"]):
        text += rf" (CPU time ${significant(c['cpu_saving'], RATIO_DIGITS)}\times$)"
    return text


def gains(c):
    """A case that saves: fewer particle-steps than the reference, and a CPU saving whose interval lies above 1
    (a saving the machine's scatter could make up is not read as a gain)."""
    return c["status"] == "ok" and math.isfinite(c["saving"]) and c["saving"] > 1 and c["cpu_gain"] == "gain"


def dt_macros(result, ref_dt):
    dts = sorted((c for c in result["cases"].values() if c["knob"] == "dt_over_rayleigh"), key=lambda c: c["value"])
    m = {"TradeReferenceDt": parameter(ref_dt)}
    if not dts:
        # A trade without the time-step knob: the text read "tried at dt/T_R = none (...): the largest step that
        # ran is dt/T_R = --".
        return {**m, "TradeLargestSafeDt": "--", "TradeLargestStableDt": "--", "TradeSmallestUnstableDt": "none",
                "TradeDtValues": "none", "TradeCheapestSafeDtSentence": "no other step was tested",
                "TradeDtSentence": (r"The time step is not among this trade's knobs: every case runs the reference's "
                                    rf"$\Delta t/T_R={m['TradeReferenceDt']}$.")}
    points = [(float(ref_dt), True, True)] + [(float(c["value"]), c["status"] == "ok", c["verdict"] == "safe") for c in dts]
    m["TradeLargestSafeDt"] = parameter(max(v for v, ok, safe in points if ok and safe))
    m["TradeLargestStableDt"] = parameter(max(v for v, ok, safe in points if ok))
    unstable = [v for v, ok, _ in points if not ok]
    m["TradeSmallestUnstableDt"] = parameter(min(unstable)) if unstable else "none of those tested"
    m["TradeDtValues"] = ", ".join(f"{float(c['value']):g}" for c in dts)
    # The cheapest safe step that gains (a larger step is not always cheaper: it may stop settling within max_time).
    safe = [c for c in dts if c["verdict"] == "safe" and gains(c)]
    cheapest = max(safe, key=lambda c: c["saving"]) if safe else None
    if cheapest is None:
        m["TradeCheapestSafeDtSentence"] = "no step tested is both safe and measurably cheaper than the reference's"
    else:
        m["TradeCheapestSafeDtSentence"] = (rf"the cheapest safe step is $\Delta t/T_R={parameter(cheapest['value'])}$, "
                                            f"which {saving_text(cheapest)}")
    m["TradeDtSentence"] = (
        rf"The time step was tried at $\Delta t/T_R=$ {m['TradeDtValues']} (reference {m['TradeReferenceDt']}): the "
        rf"largest step that ran is $\Delta t/T_R={m['TradeLargestStableDt']}$ (smallest step that blew up: "
        rf"{m['TradeSmallestUnstableDt']}), and the largest safe, the reference's own step included, is "
        rf"$\Delta t/T_R={m['TradeLargestSafeDt']}$. A larger step is not always cheaper: near the stability limit "
        f"the batches may stop meeting the settling criterion and run to the maximum settling time; "
        f"{m['TradeCheapestSafeDtSentence']}.")
    return m


KNOB_WORDS = {  # the knobs in the text's words, in the order the text names them
    "dt_over_rayleigh": "the time step", "youngs_modulus_Pa": "Young's modulus",
    "settle_kinetic_energy": "the settling energy threshold", "settle_max_time_s": "the maximum settling time",
    "fill_height_d": "the fill height", "rolling_friction_m": r"$\mu_r$", "damping_prefactor": "the damping prefactor",
    "slab_height_d": "the slab height", "assignment": "the slab assignment", "repeats": "fewer repeats",
}


def knobs_text(knobs):
    """What the trade moves, from the knobs its cases have (the configuration's trade knobs), grouped as numerical
    settings, physical parameters of the contact model and choices of the analysis. The text named all ten
    whatever the profile's trade moved (the ci profile's moves two)."""
    def words(group):
        w = [KNOB_WORDS[k] for k in KNOB_WORDS if k in knobs and k in group]
        return w[0] if len(w) == 1 else ", ".join(w[:-1]) + " and " + w[-1] if w else ""
    numerical = [k for k in KNOB_WORDS if k not in PHYSICAL_KNOBS and k not in ANALYSIS_KNOBS]
    parts = [(f"numerical {'setting' if sum(k in knobs for k in numerical) == 1 else 'settings'}", words(numerical)),
             (f"{'a physical parameter' if sum(k in knobs for k in PHYSICAL_KNOBS) == 1 else 'physical parameters'} "
              "of the contact model", words(PHYSICAL_KNOBS)),
             (f"{'a choice' if sum(k in knobs for k in ANALYSIS_KNOBS) == 1 else 'choices'} of the analysis",
              words(ANALYSIS_KNOBS))]
    return "; ".join(f"{head}: {w}" for head, w in parts if w)


def no_run_sentence(knobs):
    """The knobs that need no new simulation, as the trade has them: the slab height (the reference runs
    re-profiled), the assignment (refitted), the repeats (a subset of the reference's). The text named all three
    whatever the profile's trade moved (the ci profile's has the slab height alone); "" where it has none."""
    again = [(w, how) for k, w, how in (("slab_height_d", "slab height", "re-profiled"), ("assignment", "assignment", "refitted"))
             if k in knobs]
    parts = []
    if again:
        what = " and the ".join(w for w, _ in again)
        parts.append(f"the {what} of the profile {'need' if len(again) > 1 else 'needs'} no new simulation (the "
                     f"reference runs are {' or '.join(how for _, how in again)})")
    if "repeats" in knobs:
        parts.append("the repeats knob uses the first repeats of the reference")
    text = "; ".join(parts)
    return text[:1].upper() + text[1:] + "." if text else ""


def reference_values_text(reference):
    r"""The reference's sigma_sat, lambda and phi as the text gives them, mean +- sd over its repeats: "+- sd" only
    where there is one (the text set "$\lambda=\TradeRefLambda\pm\TradeRefLambdaSd\,d$" whatever they were, and
    "10.0 +- n/a" came out in math); a value the repeats lack is named as missing."""
    items, missing = [], []
    for key, label, unit in (("sigma_sat", r"\sigma_\mathrm{sat}", "~Pa"), ("lambda", r"\lambda", r"\,d"),
                             ("phi", r"\phi", "")):
        r = reference[key]
        v, e = rounded(r["mean"], r["sd"])
        if v == "n/a":
            missing.append(f"${label}$")
        elif e == "n/a":
            why = "the same in every repeat" if r["sd"] == 0 else "no sd"
            items.append(f"${label}={v}${unit} ({why})")
        else:
            items.append(f"${label}={v}\\pm{e}${unit}")
    text = ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else "".join(items)
    if missing:
        text += ("; " if text else "") + f"no {' or '.join(missing)} in every repeat"
    return text


def subset_bound(n, r):
    """The largest distance, in sample sd of all n, of the mean of r of n values from the mean of all n."""
    return math.sqrt((n - 1) * (n - r) / (n * r))


def percent(p):
    return significant(100 * p, 2) + r"\,\%"


def macros(result, params):
    cases = result["cases"]
    variations = {n: c for n, c in cases.items() if c["knob"] != "reference"}
    by = lambda verdict: [c for c in variations.values() if c["verdict"] == verdict]
    heading = {key: head for key, head, _ in OUTPUTS}
    judged_keys = result["judged_outputs"]
    unresolved = [heading[k] for k in result["unresolved"]]
    unresolved_why = [f"{heading[k]} ({tex_reason(why)})" for k, why in result["unresolved"].items()]
    # Savings are read only where they are measured gains (gains()); the repeats knob has no verdict.
    saving = [c for c in by("safe") if c["kind"] == "run" and gains(c)]
    best = max(saving, key=lambda c: c["saving"]) if saving else None
    sims = [c for c in cases.values() if c["kind"] == "run"]
    repeats = sorted((c for c in variations.values() if c["knob"] == "repeats"), key=lambda c: c["repeats"])
    # More particle-steps than the reference: refinements, not shortcuts (the physical parameters are named apart).
    costlier = [c for c in variations.values() if math.isfinite(c["saving"]) and c["saving"] < 1
                and c["knob"] not in PHYSICAL_KNOBS]
    physical = [c for c in variations.values() if c["knob"] in PHYSICAL_KNOBS]
    resumed_cases = [c for c in variations.values() if c["kind"] == "run" and c["resumed_runs"]]
    deeper = [c for c in variations.values() if c["knob"] == "fill_height_d" and c["status"] == "ok"
              and float(c["value"]) > float(c["reference"])]
    x = result["reference_extrapolation"]
    rates = result["error_rates"]
    m = {
        "TradeSafeSigma": f"{result['safe_sigma']:g}",
        "TradeConfidence": f"{100 * result['confidence']:g}",
        "TradeCaseDiameter": f"{params['diameter_d']:g}",
        # The reference's fill height in d, as the configuration gives it (trade.profiles.<profile>.fill_height_d,
        # the value the fill-height knob's cases are named against): Section 5 gave only its H/lambda.
        "TradeCaseFillHeight": f"{params['fill_height_d']:g}",
        "TradeCaseParticles": integer(params["particles"]),
        "TradeRepeats": integer(len(params["seeds"])),
        "TradeSeeds": ", ".join(str(s) for s in params["seeds"]),
        "TradeReferenceCpu": significant(result["reference_cpu_s"], CPU_DIGITS),
        "TradeReferenceParticleSteps": significant(result["reference_particle_steps"] / 1e9, CPU_DIGITS),
        "TradeCpuNoise": percent(result["cpu_noise"]) if math.isfinite(result["cpu_noise"]) else "n/a",
        "TradeVariations": integer(len(variations)),
        "TradeKnobsText": knobs_text({c["knob"] for c in variations.values()}),
        "TradeNoRunSentence": no_run_sentence({c["knob"] for c in variations.values()}),
        "TradeJudgedCount": integer(len(variations) - len(by("unstable")) - len(by("not judged"))),
        "TradeSafeCount": integer(len(by("safe"))),
        "TradeSafeList": names(by("safe")),
        "TradeNotSafeCount": integer(len(by("not safe"))),
        "TradeNotSafeList": names(by("not safe")),
        "TradeNotResolvedCount": integer(len(by("not resolved"))),
        "TradeNotResolvedList": names(by("not resolved")),
        "TradeUnstableCount": integer(len(by("unstable"))),
        "TradeUnstableList": names(by("unstable")),
        "TradeCostlierCount": integer(len(costlier)),
        "TradeCostlierList": names(costlier),
        "TradePhysicalList": names(physical),
        "TradeRepeatsSentence": (
            "The repeats knob is not judged: the mean of the first $r$ of the reference's $n$ repeats lies within "
            r"$\sqrt{(n-1)(n-r)/(nr)}\,\sigma$ of the mean of all $n$ by construction, "
            + (f"below {result['safe_sigma']:g}$\\,\\sigma$ for every $r$ tried, so no verdict on it could fail"
               if all(subset_bound(len(params["seeds"]), c["repeats"]) < result["safe_sigma"] for c in repeats) else
               "and its repeats are the reference's own, not an independent sample")
            + r"; what it gives up is precision, the standard error $\sigma/\sqrt{r}$ of its means against $\sigma/\sqrt{n}$ ("
            + ", ".join(rf"$r={c['repeats']}$: ${significant(c['precision_loss'], RATIO_DIGITS)}\times$ wider" for c in repeats)
            + ")." if repeats else ""),
        "TradeFalseAlarm": percent(rates["no_effect"]["not safe"]) if rates else "n/a",
        "TradeNoEffectSafe": percent(rates["no_effect"]["safe"]) if rates else "n/a",
        "TradeBoundarySafe": percent(rates["at_threshold"]["safe"]) if rates else "n/a",
        "TradePointRuleFalseAlarm": percent(rates["no_effect"]["point_rule_not_safe"]) if rates else "n/a",
        "TradeUnresolvedOutputs": ", ".join(unresolved) or "none",
        # Said where it applies, and only there: an output nobody can be judged on is named, not counted as a failure.
        "TradeUnresolvedSentence": (
            f"The reference does not resolve {'; '.join(unresolved_why)} on this case (n/a in the table), so no "
            f"setting is judged on {'it' if len(unresolved) == 1 else 'them'}: safe here means safe for every "
            f"other output ({', '.join(heading[k] for k in judged_keys) or 'none'})." if unresolved else ""),
        # Inside the abstract's definition of safe (it qualifies every count, not the one it stood beside).
        "TradeUnresolvedAbstract": (f"; {', '.join(unresolved)}, which the reference does not resolve, not judged"
                                    if unresolved else ""),
        # The rest of the settings, so that the abstract's counts add up to TradeVariations.
        "TradeOtherAbstract": "".join(
            f"; {n} {what}" for n, what in [
                (len(by("unstable")), "blew up"),
                (len(by("unsettled")), "did not settle"),
                (len(by("not judged")), "(the repeats knob) " + ("is" if len(by("not judged")) == 1 else "are")
                 + " not judged")] if n),
        "TradeUnsettledList": ", ".join(f"{name_of(c)} ({c['unsettled_batches']} batches)"
                                        for c in variations.values() if c["unsettled_batches"]) or "none",
        "TradeCostlierSentence": (
            f"Not every setting is a shortcut: {names(costlier)} "
            f"{'costs' if len(costlier) == 1 else 'cost'} more particle-steps than the reference; "
            f"{'it is a refinement, and its verdict tests' if len(costlier) == 1 else 'they are refinements, and their verdicts test'} "
            "whether the reference's own setting is converged, not what a shortcut loses." if costlier else ""),
        "TradePhysicalSentence": (
            f"The setting{'' if len(physical) == 1 else 's'} {names(physical)} "
            f"{'changes a physical parameter' if len(physical) == 1 else 'change physical parameters'} "
            f"of the contact model, not a numerical setting: {'its error measures' if len(physical) == 1 else 'their errors measure'} "
            "how sensitive the outputs are to the model, not the price of a saving." if physical else ""),
        "TradeResumedSentence": (
            f"Runs of {names(resumed_cases)} were resumed from a checkpoint: their CPU time counts only the last "
            r"segment, so those cases have no CPU saving ($^\S$ in the table)." if resumed_cases else ""),
        "TradeResumedList": ", ".join(f"{name_of(c)} ({c['resumed_runs']} run{'' if c['resumed_runs'] == 1 else 's'})"
                                      for c in variations.values() if c["kind"] == "run" and c["resumed_runs"]) or "none",
        "TradeBestSavingSentence": (
            f"the largest measured saving among the safe settings that run their own simulations is that of "
            f"{name_of(best)}, which {saving_text(best)}" if best else
            "no safe setting that runs its own simulations saves measurably: none has a CPU saving whose interval "
            "lies above 1"),
        "TradeSimulations": integer(sum(c["repeats"] for c in sims)),
        "TradeUnstableRuns": integer(sum(c["unstable_runs"] for c in sims)),
        "TradeCpuMinutes": significant(sum(c["cpu_s"] for c in sims) / 60, CPU_DIGITS),
        # A deeper fill than the reference's, where the reference's sigma_sat is an extrapolation, tests the
        # reference (its fill height is not converged), not a setting: said so beside its verdict.
        "TradeDeeperFillSentence": (
            f"The deeper fill ({names(deeper)}: {'; '.join(deeper_verdicts(c, heading, judged_keys) for c in deeper)}) "
            r"is no shortcut: where it differs from the reference, it measures the reference's own bias (the "
            r"reference's fill is not deep enough for its $\sigma_\mathrm{sat}$ and $\lambda$ to have converged), "
            r"not an error of a cheaper setting."
            if deeper and x["extrapolated"] else ""),
    }
    for key, _, _ in OUTPUTS:
        name = {"sigma_sat": "SatStress", "lambda": "Lambda", "k_inf": "KInf", "phi": "Phi", "agreement": "Agreement"}[key]
        r = result["reference"][key]
        # The sd keeps two significant digits and the mean the same decimals: the paper's formatter
        # (texnumbers.rounded, the twin of janssen-fit's).
        m[f"TradeRef{name}"], m[f"TradeRef{name}Sd"] = rounded(r["mean"], r["sd"])
    m["TradeRefValues"] = reference_values_text(result["reference"])
    # A small case's fill may not reach the saturation: then its sigma_sat is the fit's extrapolation, and the
    # text says so (the main cases reach about 3 lambda; Table 7 marks theirs the same way).
    m["TradeRefExtrapolationSentence"] = (
        f"Its fill reaches only $H={significant(x['depth_over_lambda'], 2)}\\,\\lambda$, so its $\\sigma_\\mathrm{{sat}}$ "
        f"lies {significant(100 * (x['sat_over_measured'] - 1), 2)}\\,\\% above the largest stress measured on "
        r"the floor: on this case $\sigma_\mathrm{sat}$ and $\lambda$ are extrapolations of the Janssen fit, and the "
        r"settings' extrapolations are compared with the reference's."
        if x["extrapolated"] and math.isfinite(x["depth_over_lambda"]) and math.isfinite(x["sat_over_measured"]) else "")
    # Among the judged outputs only: an unresolved one is said to be unresolved (above), not weak.
    poor = [head for key, head, _ in OUTPUTS
            if key in judged_keys and poorly_determined(key, result["reference"][key])]
    m["TradePoorSentence"] = (
        f"On this small case the reference's own scatter exceeds half the output's size for {', '.join(poor)}, "
        r"whose verdicts are therefore weak: a large $\sigma$ makes every setting look safe." if poor else "")
    m.update(dt_macros(result, float(params["reference_dt_over_rayleigh"])))
    return m


def deeper_verdicts(c, heading, judged_keys):
    return ", ".join(f"{heading[k]} {significant(c['outputs'][k]['error'], RATIO_DIGITS)}$\\,\\sigma$ "
                     f"({c['outputs'][k]['verdict']})" for k in judged_keys
                     if c["outputs"][k]["verdict"] in ("not safe", "not resolved"))


def number_cell(text):
    """A number of the table as TeX reads it in a text cell: "-0.085" set in text is a hyphen, not a minus
    (the reference's Delta_b/i in the paper profile's Table 7); \\ensuremath sets the minus in either mode."""
    return f"\\ensuremath{{{text}}}" if text.startswith("-") else text


def table(result):
    heads = " & ".join(h for _, h, _ in OUTPUTS)
    lines = [r"\begin{tabular}{llrrrr" + "l" * len(OUTPUTS) + "}", r"\hline",
             rf"knob & value & $10^9$ particle-steps & saved $\times$ & CPU s & CPU saved $\times$ & {heads} \\", r"\hline"]
    ref = result["reference"]
    lines.append(r"reference & -- & " + f"{significant(result['reference_particle_steps'] / 1e9, CPU_DIGITS)} & 1 & "
                 f"{significant(result['reference_cpu_s'], CPU_DIGITS)} & 1 & " +
                 " & ".join(number_cell(rounded(ref[k]['mean'], ref[k]['sd'])[0]) for k, _, _ in OUTPUTS) + r" \\")
    lines.append(r"repeat scatter $\sigma$ & & & & & & " +
                 " & ".join(rounded(ref[k]['mean'], ref[k]['sd'])[1] for k, _, _ in OUTPUTS) + r" \\")
    lines.append(r"\hline")
    last = None
    for c in result["cases"].values():
        if c["knob"] == "reference":
            continue
        knob = KNOB_LABELS[c["knob"]] if c["knob"] != last else ""
        last = c["knob"]
        ok = c["status"] == "ok"
        saving = significant(c["saving"], RATIO_DIGITS) if ok and math.isfinite(c["saving"]) else "--"
        cpu_saving = significant(c["cpu_saving"], RATIO_DIGITS) if ok and math.isfinite(c["cpu_saving"]) else "--"
        mark = "" if c["converged"] in (True, None) else r"$^\dagger$"
        mark += r"$^\ddagger$" if c["unsettled_batches"] else ""
        particle_steps = significant(c["particle_steps"] / 1e9, CPU_DIGITS) if c["particle_steps"] else "--"
        cpu = significant(c["cpu_s"], CPU_DIGITS) + (r"$^\S$" if c["resumed_runs"] else "")
        lines.append(f"{knob} & {fmt_value(c['knob'], c['value'])}{mark} & {particle_steps} & {saving} & {cpu} & "
                     f"{cpu_saving} & " + " & ".join(cell(c["outputs"][k]) for k, _, _ in OUTPUTS) + r" \\")
    lines.append(r"\hline")
    # The mark's footnote, only where a cell carries it: one row per case that lost an output in a repeat, its
    # outputs grouped by the reason (one long row would widen the table, which the paper scales to the page).
    for c in result["cases"].values():
        if c["knob"] == "reference":
            continue
        reasons = {}
        for k, head, _ in OUTPUTS:
            o = c["outputs"][k]
            if o["verdict"] == "not resolved" and o.get("reason"):
                reasons.setdefault(o["reason"], []).append(head)
        if reasons:
            lines.append(rf"\multicolumn{{{6 + len(OUTPUTS)}}}{{l}}{{{LOST_MARK}\,{name_of(c)}: no error, "
                         + "; ".join(f"{', '.join(heads)}: {tex_reason(why)}" for why, heads in reasons.items()) + r"} \\")
    lines.append(r"\end{tabular}")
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
    fill = params.get("fill_height_d")
    if isinstance(fill, bool) or not isinstance(fill, (int, float)) or not math.isfinite(fill) or fill <= 0:
        sys.exit(f"trade_table.py: fill_height_d is {fill!r}, expected the reference's fill height in d "
                 "(trade.profiles.<profile>.fill_height_d of study/config.yaml), a number > 0")
    summaries = {}
    for p in fit_paths:
        with open(p) as f:
            s = json.load(f)
        summaries[s["case"]] = s
    result = analyse(summaries, cases, float(params["safe_sigma"]), float(params["particle_diameter_m"]),
                     int(params["particles"]))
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
              fill_height_d=sm.params.fill_height_d,
              particles=sm.params.particles, particle_diameter_m=sm.params.particle_diameter_m,
              reference_dt_over_rayleigh=reference_dt_over_rayleigh),
         sm.output.tex, sm.output.json)
    with open(sm.log[0], "w") as log:
        log.write("inputs:\n" + "".join(f"  {p}\n" for p in sm.input.fits))
elif __name__ == "__main__":
    with open(sys.argv[1]) as f:
        spec = json.load(f)
    main(spec["fits"], spec["cases"], spec, sys.argv[2], sys.argv[3])
