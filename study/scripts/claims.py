"""Compares the reproduction with the seed paper's claims, with numbers from the pipeline's own results.

Writes claims.tex (a table of findings: claim, what we measured, verdict, rule; a table of validations; macros
for the text) and claims.json (the same verdicts, machine-readable). Every verdict is one of
"holds", "does not hold" or "not resolved", and is decided here by a stated rule, not by hand. Each rule is a
plain function of plain data (the rule_* functions below), so that tests/claims/ can give it synthetic data on
which it must hold and data on which it must fail. Run by Snakemake (rule claims, study/rules/paper.smk); on
import without Snakemake only the rules are defined.

Repeat-level numbers come from janssen-fit's case summaries (docs/fit.md): a mean over repeats with its 95 %
interval mean +- t(0.975, n-1) sd/sqrt(n). "At 2 s.e." in a rule means outside that interval (2 s.e. for many
repeats, wider for few: 12.7 s.e. with two).
"""
import json
import math

HOLDS, FAILS, UNRESOLVED = "holds", "does not hold", "not resolved"

# Thresholds of the rules, each with its reason.
# Saturation: the bottom stress gains less than 10 % over the last third of the fill. Janssen's law gains
# (e^{-2H/3lambda} - e^{-H/lambda}) / (1 - e^{-H/lambda}): 33 % when hydrostatic, 9 % at H = 3 lambda (95 % of
# sigma_sat reached), so "< 10 %" means the fill is at least about three Janssen lengths deep.
SATURATION_GAIN = 0.10
# Agreement of bottom and internal stress: at least 80 % of matched depths agree, and the intervals must be
# informative: a median half-width above 20 % of the stress would let any two curves "agree". The 80 % is a
# plain threshold, not a test level: the matched depths are successive batches of the same fills, whose
# differences are correlated (docs/fit.md), so no binomial probability attaches to the count of agreeing
# depths (for independent depths with correct 95 % intervals, fewer than 8 of 10 would agree 1 % of the time).
AGREEMENT_FRACTION = 0.8
AGREEMENT_MAX_WIDTH = 0.2
# k(s): the decay must be seen inside the data, ell < z_max / 3 (the profile then spans three decay lengths
# and k is within e^-3 = 5 % of k_inf at the bottom).
DECAY_DEPTH_FRACTION = 1.0 / 3.0
# Trends: the sign of a slope counts outside its 95 % interval, slope +- q se, and at least 2 se: q is janssen-fit's
# `quantile_95` of the slope (Student's t with nu = points - 2 where the covariance was scaled by chi2/nu, i.e.
# the error was estimated from the scatter of the nu points: 4.30 with four cases; where the repeats' errors
# stand, Student's t with their Welch-Satterthwaite degrees of freedom: 4.30 for two cases of two repeats).
TREND_SIGNIFICANCE = 2.0
# Contact forces: fractions below the mean force that differ by less than 0.05 across depth bands are the same
# distribution for the purpose of the claim (the difference judged on its interval over repeats).
FORCE_FRACTION_SPREAD = 0.05

RULES = {
    "agreement": (r"bottom stress $-$ internal $\sigma_{zz}$ at the same depth, per batch over repeats; a depth agrees "
                  r"when its 95\,\% interval contains 0; holds when $\ge 80\,\%$ agree; not resolved with $<2$ repeats, "
                  r"$<3$ depths or intervals wider than $\pm20\,\%$"),
    "saturation": (r"per case, gain of the bottom stress over the last third of the fill below 10\,\% (95\,\% interval); "
                   r"holds in a majority of cases"),
    "hydrostatic": (r"per case, internal profile: a modified model beats Janssen (AICc) and its $l$ is resolved "
                    r"(deeper than the first slab, $l=0$ outside its 95\,\% profile-likelihood interval) in most repeats; "
                    r"holds in a majority of cases"),
    "k_decrease": (r"per case, $k_\mathrm{wall}(s)$: decay resolved, $\ell < s_\mathrm{max}/3$, $k_0-k_\infty>0$ "
                   r"at 95\,\%, AICc better than a line in most repeats; holds in a majority of cases"),
    "trend": (r"sign of the slope outside its 95\,\% interval and at $\ge 2$ s.e. (covariance scaled by "
              r"$\max(1,\chi^2/\nu)$, then Student's $t_\nu$; unscaled, $t$ with the repeats' degrees of freedom); "
              r"inside: not resolved"),
    "proportional": (r"intercept $c_0$ of the same line (Table~\ref{tab:trends}): its 95\,\% interval (as the "
                     r"slope's) contains 0: holds; excludes 0: does not hold; no line or error, or a half-width as "
                     r"large as the smallest case's value: not resolved; judged on each estimate, $\sigma_\mathrm{sat}$ "
                     r"on its three, $\lambda$ on its two, combined as their trends' (Table~\ref{tab:claims})"),
    # Printed once for the four trend rows, after "trend" (the table ran past the page foot with both in full).
    "trend_estimates": (r"for each estimate ($\sigma_\mathrm{sat}$: Janssen's, the AICc-preferred model's, the "
                        r"measured plateau; $\lambda$: Janssen's, the preferred model's): holds where every fitted "
                        r"one holds, does not hold where one does not, else not resolved"),
    "forces": (r"base case, depth bands wholly below its hydrostatic depth (upper 95\,\% bound): the largest "
               r"minus the smallest band's fraction of contacts below the mean force, paired by repeat; its 95\,\% "
               r"interval below 0.05 holds, above does not hold; else, or $<2$ bands or repeats, not resolved"),
    "periodic": r"internal slope within 5\,\% of $\rho_b g$ and bottom force within 1\,\% of the weight",
    "balance": (r"rms residual of $d\sigma_{zz}/ds=\rho_b g-4\tau_w/D$ over repeats: its 95\,\% interval below "
                r"10\,\% of $\rho_b g$ in every case; above in one: does not hold; else not resolved"),
}


def _number(x):
    return math.nan if x is None else float(x)


def interval(summary):
    """(low, high) of a repeat summary's 95 % interval, or None without one (one repeat, no value)."""
    ci = summary.get("ci95") if summary else None
    if not ci or ci[0] is None or ci[1] is None:
        return None
    return float(ci[0]), float(ci[1])


def majority(verdicts):
    """A claim over cases: holds when most cases hold; does not hold when even counting every unresolved case
    as holding would not give a majority; not resolved otherwise."""
    n = len(verdicts)
    if n == 0:
        return UNRESOLVED
    holding = sum(v == HOLDS for v in verdicts)
    unresolved = sum(v == UNRESOLVED for v in verdicts)
    if 2 * holding > n:
        return HOLDS
    if 2 * (holding + unresolved) <= n:
        return FAILS
    return UNRESOLVED


# ---- rules: each returns (verdict, details dict) ----

def rule_agreement(cases):
    """cases: the summaries' bottom_vs_internal objects (janssen-fit, per diameter case)."""
    agree = matched = 0
    widths = []
    for c in cases:
        for a, w in zip(c["agree"], c["relative_half_width_95"]):
            if a is None or w is None:
                continue
            matched += 1
            agree += bool(a)
            widths.append(float(w))
    details = {"matched": matched, "agree": agree,
               "median_relative_half_width": sorted(widths)[len(widths) // 2] if widths else math.nan}
    if matched < 3:
        return UNRESOLVED, details
    if details["median_relative_half_width"] > AGREEMENT_MAX_WIDTH:
        return UNRESOLVED, details
    return (HOLDS if agree >= AGREEMENT_FRACTION * matched else FAILS), details


def case_saturated(gain_summary):
    ci = interval(gain_summary)
    if ci is None:
        return UNRESOLVED
    if ci[1] < SATURATION_GAIN:
        return HOLDS
    if ci[0] > SATURATION_GAIN:
        return FAILS
    return UNRESOLVED


def rule_saturation(gains):
    """gains: per case, the summary of last_third_gain."""
    per_case = [case_saturated(g) for g in gains]
    return majority(per_case), {"cases": len(per_case), "saturated": per_case.count(HOLDS),
                                "not_saturated": per_case.count(FAILS)}


def case_hydrostatic(profile_summary, n_repeats):
    """profile_summary: summary/profile of one case (its modified models' repeat counts)."""
    if n_repeats < 2:
        return UNRESOLVED
    justified_models = [m for m in ("modified_hydrostatic", "modified_slope")
                        if 2 * profile_summary[m]["repeats_justified"] > n_repeats]
    if not justified_models:
        return FAILS
    if any(2 * profile_summary[m]["repeats_resolved"] > n_repeats for m in justified_models):
        return HOLDS
    return UNRESOLVED


def rule_hydrostatic(cases):
    """cases: (summary/profile, n_repeats) per case."""
    per_case = [case_hydrostatic(p, n) for p, n in cases]
    return majority(per_case), {"cases": len(per_case), "with_region": per_case.count(HOLDS),
                                "without": per_case.count(FAILS)}


def case_k_decrease(k_summary, n_repeats):
    """k_summary: summary/stress_ratio/k_wall of one case."""
    if n_repeats < 2 or k_summary["status"] != "resolved":
        return UNRESOLVED
    ell = _number(k_summary["decay_length_m"]["value"])
    z_max = _number(k_summary["max_depth_m"]["value"])
    drop = interval(k_summary["k_drop"])
    better = 2 * k_summary["repeats_exponential_better_than_line"] > n_repeats
    if drop is None:
        return UNRESOLVED
    ok = ell < DECAY_DEPTH_FRACTION * z_max and drop[0] > 0 and better
    return HOLDS if ok else FAILS


def rule_k_decrease(cases):
    per_case = [case_k_decrease(k, n) for k, n in cases]
    return majority(per_case), {"cases": len(per_case), "decreasing": per_case.count(HOLDS),
                                "not_decreasing": per_case.count(FAILS)}


def rule_trend(fit, expected_sign):
    """fit: a janssen-fit trend fit (slope {value, std_error}); expected_sign +1 or -1 for the claim."""
    if fit is None or "slope" not in fit:
        return UNRESOLVED, {"z": math.nan}
    slope, se = _number(fit["slope"]["value"]), _number(fit["slope"]["std_error"])
    if not (se > 0) or not math.isfinite(slope):
        return UNRESOLVED, {"z": math.nan}
    z = expected_sign * slope / se
    quantile = _number(fit["slope"].get("quantile_95"))
    threshold = max(TREND_SIGNIFICANCE, quantile) if math.isfinite(quantile) else TREND_SIGNIFICANCE
    if z > threshold:
        return HOLDS, {"z": z, "threshold": threshold}
    if z < -threshold:
        return FAILS, {"z": z, "threshold": threshold}
    return UNRESOLVED, {"z": z, "threshold": threshold}


def rule_proportional(fit, smallest=math.nan):
    """Is the trend's quantity proportional to its x, a line through the origin? Janssen's law with a constant k
    (docs/physics.md §5.1) gives sigma_sat = gamma D/(4 mu_w k) and lambda = D/(4 mu_w k): no intercept, against D
    and against 1/mu_w. fit: a janssen-fit trend fit (intercept {value, std_error, quantile_95}). The intercept's
    95 % interval is c0 +- q se with q = max(TREND_SIGNIFICANCE, quantile_95), as the slope's in rule_trend. Holds
    when it contains 0, does not hold when it excludes 0; not resolved without a line (one case) or without an
    error of the intercept, and not resolved when an interval containing 0 is as wide as `smallest`, the smallest
    of the line's case values (same units): it then admits a line whose intercept is the whole of that case's
    value as well as one through the origin (the ci profile's two cases: c0 = 0 +- 5840 Pa beside stresses of
    about a thousand). (Only the slope's sign was judged: the paper record's sigma_sat(D) and lambda(D) lines
    have intercepts of 260 +- 20 Pa and 10.4 +- 0.8 d, and their claims held.)"""
    details = {"value": math.nan, "std_error": math.nan, "low": math.nan, "high": math.nan}
    if fit is None or "intercept" not in fit:
        return UNRESOLVED, details
    c0, se = _number(fit["intercept"].get("value")), _number(fit["intercept"].get("std_error"))
    details.update(value=c0, std_error=se)
    if not (se > 0) or not math.isfinite(c0) or not math.isfinite(se):
        return UNRESOLVED, details
    quantile = _number(fit["intercept"].get("quantile_95"))
    q = max(TREND_SIGNIFICANCE, quantile) if math.isfinite(quantile) else TREND_SIGNIFICANCE
    details.update(low=c0 - q * se, high=c0 + q * se, quantile=q)
    if not details["low"] <= 0.0 <= details["high"]:
        return FAILS, details
    if math.isfinite(smallest) and q * se >= abs(smallest):
        return UNRESOLVED, details
    return HOLDS, details


def _listed(items):
    """'a', 'a and of b', 'a, of b and of c': the lines a sentence names after "the line(s) of"."""
    items = list(items)
    return items[0] if len(items) == 1 else ", of ".join(items[:-1]) + " and of " + items[-1]


def _intercept_range(lines):
    """'lie between A (x) and B (y)' over `lines` (value, c0 text, what) of one quantity, or 'is A (x)' for one."""
    lines = sorted(lines, key=lambda line: line[0])
    if len(lines) == 1:
        return f"is {lines[0][1]} ({lines[0][2]})"
    return f"lie between {lines[0][1]} ({lines[0][2]}) and {lines[-1][1]} ({lines[-1][2]})"


def proportional_sentence(results):
    r"""The Results' sentence on whether the bottom data's trend lines pass through the origin, as Eq. (4) with a
    constant k has them (rule_proportional). `results`: (what, verdict, intercept text, sign[, c0, value, quantity])
    per line, in the order sigma_sat(D), sigma_sat(1/mu), lambda(D), lambda(1/mu), each on its estimates; `what`
    names the line ("Janssen's $\sigma_\mathrm{sat}$ against $D$"), the intercept text is "c0 = ... (95 % interval
    ...)" in the table's units, `c0` the intercept alone ("$c_0$ = 260 \pm 20 Pa"), `value` its number in those
    units and `quantity` "sat" or "lambda". The lines that miss the origin are summed up, not listed: the range of
    their intercepts per quantity, which of them differs in sign from the rest, and what that means for k; each
    intercept with its interval is in Table~\ref{tab:scalings} (the sentence listed all ten intercepts of the paper
    record, with their intervals, beside the table that gives them). A line y = c0 + c1 x gives k_eff = D/(4 mu_w
    lambda) (or gamma D/(4 mu_w sigma_sat)) proportional to x/(c0 + c1 x), which grows with x where c0 > 0 and falls
    where c0 < 0 (c1 > 0): a nonzero intercept is a k that changes along the line."""
    from texnumbers import integer
    text = (r"Equation~\eqref{eq:janssen} with a constant $k$ also puts these lines through the origin: "
            r"$\sigma_\mathrm{sat}$ and $\lambda$ proportional to $D$ and to $1/\mu_w$.")
    rows = []
    for r in results:
        what, verdict, c, sign = r[:4]
        c0, value, quantity = (r[4], r[5], r[6]) if len(r) > 4 else (c, math.nan, None)
        quantity = quantity or ("lambda" if "lambda" in what else "sat")
        rows.append({"what": what, "verdict": verdict, "text": c, "sign": sign, "c0": c0, "value": value,
                     "quantity": quantity})
    failed = [r for r in rows if r["verdict"] == FAILS]
    held = [(r["what"], r["text"]) for r in rows if r["verdict"] == HOLDS]
    unresolved = [r["what"] for r in rows if r["verdict"] == UNRESOLVED]
    table = r"Table~\ref{tab:scalings} gives each intercept with its 95\,\% interval"
    if failed:
        if len(failed) == len(rows) and len(rows) > 1:
            text += f" None of the {integer(len(rows))} lines passes through it ({table})"
        elif len(failed) == 1:
            text += f" The line of {failed[0]['what']} ({failed[0]['c0']}) does not pass through it ({table})"
        else:
            text += (f" Of the {integer(len(rows))} lines, {integer(len(failed))} do not pass through it "
                     f"({table})")
        if len(failed) > 1:
            ranges = []
            for quantity, name in (("sat", r"$\sigma_\mathrm{sat}$"), ("lambda", r"$\lambda$")):
                lines = [(r["value"], r["c0"], r["what"]) for r in failed
                         if r["quantity"] == quantity and math.isfinite(_number(r["value"]))]
                if lines:
                    ranges.append((f"the intercepts of {name} " if len(lines) > 1 else f"that of {name} ")
                                  + _intercept_range(lines))
            if ranges:
                text += ": " + ", ".join(ranges[:1] + [r.replace("the intercepts of", "those of", 1) for r in ranges[1:]])
            positive = [r for r in failed if r["sign"] > 0]
            negative = [r for r in failed if r["sign"] < 0]
            if positive and negative:
                few, word = (negative, "positive") if len(negative) < len(positive) else (positive, "negative")
                if len(few) < len(failed) - len(few):
                    text += (f"; all {word} but that of " if len(few) == 1 else f"; all {word} but those of ") + \
                        _listed([r["what"] for r in few])
        text += ". "
        signs = {r["sign"] for r in failed}
        if signs == {+1}:
            text += (r"A positive intercept makes the effective $k=D/(4\mu_w\lambda)$ grow along the line, with $D$ "
                     r"or with $1/\mu_w$, so these cases do not share one $k$, whatever the sign of the slope.")
        elif signs == {-1}:
            text += (r"A negative intercept makes the effective $k=D/(4\mu_w\lambda)$ fall along the line, with $D$ "
                     r"or with $1/\mu_w$, so these cases do not share one $k$, whatever the sign of the slope.")
        else:
            text += (r"A nonzero intercept makes the effective $k=D/(4\mu_w\lambda)$ change along the line (grow "
                     r"where it is positive, fall where negative), so these cases do not share one $k$.")
    if held:
        text += ((" The line of " if len(held) == 1 else " The lines of ") + _listed([f"{w} ({c})" for w, c in held])
                 + (" passes through the origin within its" if len(held) == 1 else
                    " pass through the origin within their") + r" 95\,\% interval" + ("." if len(held) == 1 else "s."))
    if unresolved:
        text += (" Whether " + ("the line of " if len(unresolved) == 1 else "the lines of ") + _listed(unresolved)
                 + (" passes" if len(unresolved) == 1 else " pass") + " through the origin is not resolved (no line, "
                 "no error of the intercept, or a half-width as large as the smallest case's value).")
    return text


# The estimates a trend or a scaling is judged on (docs/fit.md "Claims"), as (name, label). The saturation stress
# has three: Janssen's sigma_sat, the AICc-preferred model's and the measured plateau. The Janssen length has two:
# Janssen's and the preferred model's, its exponential's decay length below the hydrostatic region of either modified
# model (docs/physics.md §5.2), which a constant k puts at D/(4 mu_w k) as Janssen's; the AICc prefers that model in every fit of the
# quick and paper records, so Janssen's lambda alone judged a curve the criterion says it is not.
SAT_ESTIMATES = (("janssen", "Janssen"), ("preferred", "preferred model"), ("plateau", "measured plateau"))
LAMBDA_ESTIMATES = (("janssen", "Janssen"), ("preferred", "preferred model"))


def rule_trend_estimates(fits, expected_sign, estimates=SAT_ESTIMATES):
    """A trend judged on each of its quantity's estimates (docs/fit.md "Claims"): `estimates` is SAT_ESTIMATES
    or LAMBDA_ESTIMATES, `fits` maps their names ("janssen", "preferred", "plateau") to janssen-fit's trend fit of
    that estimate (None where no line could be fitted: the estimate is not resolved in enough cases, study.json
    trends_not_fitted). Each fitted estimate is judged by rule_trend. The claim holds only where it holds for
    every estimate with a fitted trend (at least one), does not hold where one of them does not (a slope of the
    wrong sign beyond its interval: then the verdict depends on the estimate, and the claim is not shown), and is
    not resolved otherwise (a fitted slope inside its interval, or no estimate fitted). `same` says whether every
    estimate was fitted and all reached one verdict."""
    per = {}
    for name, _ in estimates:
        fit = fits.get(name)
        verdict, d = rule_trend(fit, expected_sign)
        per[name] = {"verdict": verdict, "z": d["z"], "fitted": fit is not None and "slope" in fit}
    return _combined(per, estimates)


def _combined(per, estimates):
    """One verdict from the estimates' (rule_trend_estimates, rule_proportional_estimates): `per` maps each name
    of `estimates` to {verdict, fitted}; holds only where every fitted estimate holds, does not hold where one does
    not, else (or with none fitted) not resolved."""
    fitted = [per[name]["verdict"] for name, _ in estimates if per[name]["fitted"]]
    if not fitted:
        verdict = UNRESOLVED
    elif FAILS in fitted:
        verdict = FAILS
    elif all(v == HOLDS for v in fitted):
        verdict = HOLDS
    else:
        verdict = UNRESOLVED
    same = len(fitted) == len(estimates) and len(set(fitted)) == 1
    return verdict, {"per_estimate": per, "same": same, "estimates": tuple(estimates),
                     "left_out": [name for name, _ in estimates if not per[name]["fitted"]]}


def rule_proportional_estimates(fits, smallest, estimates=SAT_ESTIMATES):
    """Janssen's scaling (a line through the origin, rule_proportional) judged on the same estimates as the
    quantity's trend (rule_trend_estimates): `fits` maps each name of `estimates` to its trend fit (None where none
    was fitted), `smallest` each to the smallest of its line's case values. A constant k puts every estimate of
    sigma_sat = rho_b g lambda and of lambda = D/(4 mu_w k) through the origin (the preferred model's lambda is its
    exponential's, below the hydrostatic region; the continuous-slope model's sigma_sat, rho_b g (l + lambda), only
    where l scales as lambda: docs/fit.md "Trends"; the plateau is sigma_sat where the fill saturates), so the scaling
    holds only where it holds for each fitted estimate: Janssen's extrapolated sigma_sat alone, with its wide
    intercept, cannot carry it against a preferred model or a plateau whose line misses the origin."""
    per = {}
    for name, _ in estimates:
        fit = fits.get(name)
        verdict, d = rule_proportional(fit, smallest.get(name, math.nan))
        per[name] = {"verdict": verdict, "details": d, "fitted": fit is not None and "intercept" in fit}
    return _combined(per, estimates)


def paired_relation(relation, a, b):
    """janssen-fit's relation of the paired difference a - b of two estimates (docs/fit.md "Paired differences") of
    the quantity of `relation`, a relation of any of its estimates: "saturation_stress_vs_diameter" (or
    "preferred_…", "plateau_stress_…"), "janssen", "preferred" -> "saturation_stress_janssen_minus_preferred_vs_diameter";
    "lambda_vs_inverse_wall_friction", "janssen", "preferred" -> "lambda_janssen_minus_preferred_vs_inverse_wall_friction".
    a and b in the order of SAT_ESTIMATES (LAMBDA_ESTIMATES), as janssen-fit names them."""
    x = relation.split("_vs_", 1)[1]
    quantity = "lambda" if relation.replace("preferred_", "", 1).startswith("lambda") else "saturation_stress"
    return f"{quantity}_{a}_minus_{b}_vs_{x}"


def bottom_trend(study, relation):
    """The bottom data's trend entry of `relation` in study.json with the most cases (the claims' series), or None."""
    out = [t for t in study.get("trends", []) if t["relation"] == relation and t["source"] == "bottom"]
    return max(out, key=lambda t: t["fit"]["n_points"]) if out else None


def paired_fits(study, relations, estimates):
    """The paired differences' trend fits of the estimates' pairs (slope_sizes_text's `paired`): `relations` maps each
    name of `estimates` to its relation; for each pair (a, b), a before b in `estimates`, the fit of
    paired_relation(...) in the series (group) of both estimates' own lines (bottom_trend), or None where the study
    has none there (an older study.json, or a difference with too few cases with errors: trends_not_fitted)."""
    names = [name for name, _ in estimates]
    out = {}
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            ta, tb = bottom_trend(study, relations[a]), bottom_trend(study, relations[b])
            fit = None
            if ta is not None and tb is not None and ta["group"] == tb["group"]:
                rel = paired_relation(relations[a], a, b)
                for t in study.get("trends", []):
                    if t["relation"] == rel and t["source"] == "bottom" and t["group"] == ta["group"]:
                        fit = t["fit"]
            out[(a, b)] = fit
    return out


def _slope(fit):
    """(value, se, quantile) of a fit's slope, or None without a slope with a positive error."""
    if not fit or "slope" not in fit:
        return None
    v, se = _number(fit["slope"].get("value")), _number(fit["slope"].get("std_error"))
    q = _number(fit["slope"].get("quantile_95"))
    if not (math.isfinite(v) and se > 0 and math.isfinite(se)):
        return None
    return v, se, q if math.isfinite(q) else TREND_SIGNIFICANCE


def slope_sizes_text(fits, estimates=SAT_ESTIMATES, paired=None):
    """Whether the estimates' slopes of a trend differ in size beyond their errors (the trend rule judges the sign
    only: the quick record's dsigma_sat/dD "held" on Janssen's 88 +- 12 Pa per d beside the preferred model's
    34 +- 4 and the plateau's 16 +- 9). `fits` maps the names of `estimates` (SAT_ESTIMATES, LAMBDA_ESTIMATES) to
    trend fits (or None); `paired` maps each pair (a, b), a before b in `estimates`, to the trend fit of the paired
    difference a - b (paired_fits; None or absent where there is none). Of the fitted pairs, the one whose
    difference is largest in units of its error is named where that exceeds the threshold: 'Janssen's slope is
    2.6 times the preferred model's (their difference 4.4 s.e., paired by repeat): the verdict is on the sign, not
    the size'. The ratio is always the estimates' own slopes'. The difference and its error:
    * paired (docs/fit.md "Paired differences"), where the pair's difference has a line over the same cases as both
      estimates' lines: the slope of the line of the repeats' paired differences a_i - b_i (slope_a - slope_b where
      the cases' errors are equal; the difference as the pair's errors weigh it otherwise), with its own error and
      threshold max(TREND_SIGNIFICANCE, its quantile_95). Both estimates come from the same fills and share each
      fill's noise, so this error is the pair's, smaller than the independent one where they correlate positively;
    * otherwise (an older study.json without the paired relations, or a difference line over other cases than the
      estimates' lines) the slopes' difference with their errors taken as independent, sqrt(se_a^2 + se_b^2), and
      threshold max(TREND_SIGNIFICANCE, either slope's quantile_95): conservative, it can only miss a difference.
    The text says which was used. Empty where no pair differs."""
    from texnumbers import significant
    paired = paired or {}
    rows = []
    for name, label in estimates:
        own = _slope(fits.get(name))
        if own is not None:
            rows.append((name, label) + own + (fits[name],))
    best = None
    for i, a in enumerate(rows):
        for b in rows[i + 1:]:
            pf = paired.get((a[0], b[0]))
            ps = _slope(pf)
            # The paired line's cases against the estimates' own (compared where the fits list them).
            cases = [set(f["cases"]) if f and "cases" in f else None for f in (a[5], b[5], pf)]
            same_cases = cases[2] is None or all(c is None or c == cases[2] for c in cases[:2])
            if ps is not None and same_cases:
                z, threshold, method = abs(ps[0]) / ps[1], max(TREND_SIGNIFICANCE, ps[2]), "paired"
            else:
                z = abs(a[2] - b[2]) / math.hypot(a[3], b[3])
                threshold, method = max(TREND_SIGNIFICANCE, a[4], b[4]), "independent"
            if z > threshold and (best is None or z > best[0]):
                best = (z, a, b, method) if abs(a[2]) >= abs(b[2]) else (z, b, a, method)
    if best is None:
        return ""
    z, big, small, method = best
    own = {"Janssen": "Janssen's", "preferred model": "the preferred model's", "measured plateau": "the measured plateau's"}
    ratio = (f"{significant(big[2] / small[2], 2)} times {own[small[1]]}" if small[2] * big[2] > 0
             else f"of the other sign from {own[small[1]]}")
    how = "paired by repeat" if method == "paired" else "errors taken as independent"
    return (f"{own[big[1]][0].upper() + own[big[1]][1:]} slope is {ratio} (their difference "
            f"{significant(z, 2)} s.e., {how}): the verdict is on the sign, not the size")


# Where the continuous-slope model carries the wall friction (friction_carrier_sentence): lambda's slope against
# 1/mu, resolved with Janssen's sign, counts as much smaller than l's where the far end of its 95 % interval lies
# below a tenth of the near end of l's: then at least nine tenths of the friction's effect on sigma_sat =
# rho_b g (l + lambda) goes through l, at 95 % on both.
CARRIER_SMALL_FRACTION = 0.1

_CARRIER_WORDS = {HOLDS: "resolved", UNRESOLVED: "not resolved", FAILS: "resolved, of the other sign"}


def friction_carrier_sentence(depth_fit, lambda_fit, models, to_d=1.0):
    """Where the case's preferred model puts the wall friction: in its hydrostatic depth l or in its decay length
    lambda (docs/physics.md §5.2). `depth_fit` and `lambda_fit` are janssen-fit's bottom trend fits of
    preferred_depth_vs_inverse_wall_friction and preferred_lambda_vs_inverse_wall_friction (or None: no line),
    `models` the preferred models (bottom data) of the friction series' cases, `to_d` the factor from the fits'
    SI slopes (m) to the paper's d. Each slope is judged by rule_trend with Janssen's sign (+1: a length that
    grows with 1/mu). The sentence:
    * every case prefers the continuous-slope model, sigma_sat = rho_b g (l + lambda): "through l" only where l's
      slope holds and lambda's is not resolved; "chiefly through l" where lambda's holds too but is much smaller
      (CARRIER_SMALL_FRACTION); otherwise what the two slopes do show (lambda carries it, both do, neither
      resolves a trend);
    * every case prefers the hydrostatic-top model, whose sigma_sat = rho_b g lambda has no l: the friction reaches
      sigma_sat through lambda only, whatever l does; the sentence gives both slopes and says so;
    * every case prefers Janssen's model (no l), or no case is named: empty (Janssen's lambda is the claim's own);
    * the cases prefer different models: it says so, and attributes nothing (no one reading holds for the series)."""
    from texnumbers import plus_minus
    models = set(models)
    if not models or models == {"janssen"}:
        return ""
    if len(models) > 1:
        names = {"janssen": "Janssen's", "modified_hydrostatic": "the hydrostatic-top model",
                 "modified_slope": "the continuous-slope model"}
        named = [names.get(m, m) for m in sorted(models)]
        listed = ", ".join(named[:-1]) + " and " + named[-1]
        return (f"The cases of the friction series prefer different models ({listed}), so no one reading says "
                f"whether the wall friction acts on $l$ or on $\\lambda$.")

    def judged(fit, symbol):
        verdict, _ = rule_trend(fit, +1)
        if fit is None or "slope" not in fit:
            return verdict, f"d${symbol}$/d$(1/\\mu)$: no line"
        text = plus_minus(_number(fit["slope"]["value"]) * to_d, _number(fit["slope"]["std_error"]) * to_d)
        return verdict, f"d${symbol}$/d$(1/\\mu)$\\,=\\,{text}~$d$, {_CARRIER_WORDS[verdict]}"

    l_verdict, l_text = judged(depth_fit, "l")
    lam_verdict, lam_text = judged(lambda_fit, "\\lambda")
    return _carrier_text(models, depth_fit, lambda_fit, l_verdict, l_text, lam_verdict, lam_text) + \
        _carrier_cases_note(depth_fit, lambda_fit)


def _carrier_cases_note(depth_fit, lambda_fit):
    """A clause after friction_carrier_sentence where its two lines rest on different cases (one case's l resolved
    and its lambda not, say: the quick record's D8_mu0.4): the slopes are then not of the same series, and the
    reader is told which cases each leaves out. Empty where both lines name the same cases or one is missing."""
    if not depth_fit or not lambda_fit or "cases" not in depth_fit or "cases" not in lambda_fit:
        return ""
    in_l, in_lam = set(depth_fit["cases"]), set(lambda_fit["cases"])
    if in_l == in_lam:
        return ""

    def named(cases):
        return ", ".join("\\texttt{" + c.replace("_", "\\_") + "}" for c in sorted(cases))
    parts = [f"{named(in_l - in_lam)} only in $l$'s"] if in_l - in_lam else []
    parts += [f"{named(in_lam - in_l)} only in $\\lambda$'s"] if in_lam - in_l else []
    return (f" The two lines rest on different cases ({len(in_l)} for $l$, {len(in_lam)} for $\\lambda$; "
            f"{'; '.join(parts)}), so their slopes are not of one series.")


def _carrier_text(models, depth_fit, lambda_fit, l_verdict, l_text, lam_verdict, lam_text):
    """friction_carrier_sentence's sentence itself, from the two lines' verdicts and texts."""
    lead = "In the continuous-slope reading the wall friction"
    depth, decay = "the depth of the hydrostatic region", "the decay length"
    if models == {"modified_hydrostatic"}:
        return (f"In the hydrostatic-top reading $\\sigma_\\mathrm{{sat}}=\\rho_b g\\lambda$ does not contain $l$: "
                f"the wall friction reaches it through {decay} alone ({lam_text}), whatever it does to {depth} "
                f"({l_text}).")
    sat = "$\\sigma_\\mathrm{sat}=\\rho_b g(l+\\lambda)$ falls with the friction"
    if l_verdict == HOLDS and lam_verdict == UNRESOLVED:
        return f"{lead} sets {depth} ({l_text}) and not {decay} ({lam_text}); {sat} through $l$."
    if l_verdict == HOLDS and lam_verdict == HOLDS:
        (lv, lse, lq), (mv, mse, mq) = _slope(depth_fit), _slope(lambda_fit)
        near_l = lv - max(TREND_SIGNIFICANCE, lq) * lse
        far_lam = mv + max(TREND_SIGNIFICANCE, mq) * mse
        if far_lam < CARRIER_SMALL_FRACTION * near_l:
            return (f"{lead} sets chiefly {depth} ({l_text}) and much less {decay} ({lam_text}; below a tenth of "
                    f"$l$'s at 95\\,\\%); {sat} chiefly through $l$.")
        return f"{lead} moves both {depth} ({l_text}) and {decay} ({lam_text}); {sat} through both."
    if l_verdict == HOLDS:  # lambda's slope resolved against Janssen's sign
        return (f"{lead} sets {depth} ({l_text}), while {decay} grows with the friction ({lam_text}): in "
                f"$\\sigma_\\mathrm{{sat}}=\\rho_b g(l+\\lambda)$ the two pull against each other.")
    if lam_verdict == HOLDS:
        return f"{lead} sets {decay} ({lam_text}) and not {depth} ({l_text})."
    return (f"{lead} resolves no trend of Janssen's sign in {depth} ({l_text}) or in {decay} ({lam_text}).")


def friction_carrier_from_study(study, to_d):
    """friction_carrier_sentence of a study.json: the preferred model's two lengths against 1/mu on the friction
    series (the preferred lambda's bottom line with the most cases, and l's line of the same group), with the
    preferred models (bottom) of the cases those lines name, used or left out."""
    lambda_entry = bottom_trend(study, "preferred_lambda_vs_inverse_wall_friction")
    depth_entries = [t for t in study.get("trends", []) + study.get("trends_not_fitted", [])
                     if t["relation"] == "preferred_depth_vs_inverse_wall_friction" and t["source"] == "bottom"
                     and (lambda_entry is None or t["group"] == lambda_entry["group"])]
    depth_entry = max(depth_entries, key=lambda t: t["fit"]["n_points"]) if depth_entries else None
    series = set()
    for entry in (lambda_entry, depth_entry):
        if entry is not None:
            series.update(entry["fit"].get("cases", []) + entry["fit"].get("cases_without_uncertainty", []))
    preferred = {c["case"]: c["summary"]["bottom"]["preferred"] for c in study.get("cases", [])}
    return friction_carrier_sentence(depth_entry["fit"] if depth_entry else None,
                                     lambda_entry["fit"] if lambda_entry else None,
                                     [preferred[c] for c in sorted(series) if c in preferred], to_d)


def _every_estimate(n):
    return "both estimates" if n == 2 else "all three estimates" if n == 3 else f"all {n} estimates"


def trend_estimates_text(details):
    """The claims table's line on whether a trend's (or a scaling's) verdict depends on the estimate; `details`
    as rule_trend_estimates returns them (their `estimates` name the set, SAT_ESTIMATES where absent)."""
    estimates = details.get("estimates", SAT_ESTIMATES)
    if details["same"]:
        return "the verdict is the same for " + _every_estimate(len(estimates))
    per = details["per_estimate"]
    fitted = [(label, per[name]["verdict"]) for name, label in estimates if per[name]["fitted"]]
    left = [label for name, label in estimates if not per[name]["fitted"]]
    if not fitted:
        return "no estimate has a fitted trend"
    if len({v for _, v in fitted}) == 1:
        return (f"the verdict is the same for the estimates with a fitted trend, {' and '.join(l for l, _ in fitted)}; "
                f"no trend fitted: {', '.join(left)}")
    parts = [f"{label}: {v}" for label, v in fitted] + [f"{label}: no trend fitted" for label in left]
    # commas, not brackets: the Discussion gives this text in brackets, and read "(the verdict depends on the
    # estimate (Janssen: holds; preferred model: not resolved))"
    return "the verdict depends on the estimate, " + ", ".join(parts)


def _percent(summary):
    """|sigma_sat / plateau - 1| of a repeat summary in per cent, and what follows the sentence's "it": 'v \\pm e'
    and '' , or 'v' and ' (one repeat)'."""
    from texnumbers import identical_repeats, integer, plus_minus, significant
    v = 100.0 * _number(summary.get("value"))
    if identical_repeats(summary):
        return significant(abs(v), 2), f" (the same in all {integer(summary['n'])} repeats)"
    if summary.get("status") == "ok":
        return plus_minus(abs(v), 100.0 * _number(summary.get("std_error"))), ""
    return significant(abs(v), 2), " (one repeat)"


def _against_plateau(summary):
    """'lies X % above it' / 'below it', or 'is not told apart from it' where the 95 % interval reaches 0."""
    ci = interval(summary)
    v = _number(summary.get("value"))
    number, note = _percent(summary)
    if ci is not None and ci[0] <= 0.0 <= ci[1]:
        return f"is not told apart from it ({number}\\,\\%, the 95\\,\\% interval reaching 0)"
    return f"lies {number}\\,\\% {'above' if v > 0 else 'below'} it{note}"


def saturation_estimates_sentence(estimates, across, preferred_macro=r"\BaseBottomPreferred{}",
                                  preferred_sat_macro=r"\BaseBottomPreferredSatStressPM{}",
                                  plateau_macro=r"\BasePlateauStressPM{}"):
    r"""The abstract's and the Results' sentence on the base case's three estimates of the saturation stress
    (janssen-fit's summary/saturation_estimates, docs/fit.md "The measured plateau"): the preferred model's
    sigma_sat and the measured plateau (as macros), how far Janssen's and the preferred model's sigma_sat lie from
    the plateau (sigma_sat / plateau - 1 over the repeats: above or below where its 95 % interval excludes 0, else
    not told apart), and, across the cylinder cases (`across`: (case name, saturation_estimates) of each), the
    largest relative difference of Janssen's sigma_sat from the plateau among the cases that resolve it. The text
    gave Janssen's sigma_sat alone, 15 % above anything the floor carried in the base case (19 % in D24), while the
    AICc prefers a modified model in every fit of the paper record."""
    preferred = estimates.get("preferred_model")
    plateau = estimates.get("plateau_stress_Pa") or {}
    if preferred == "janssen":
        text = "The AICc prefers Janssen's model itself for the base case"
    else:
        formula = r"\rho_b g\lambda" if preferred == "modified_hydrostatic" else r"\rho_b g(l+\lambda)"
        text = (f"The model the AICc prefers for the base case, {preferred_macro}, gives "
                f"$\\sigma_\\mathrm{{sat}}={formula}={{}}${preferred_sat_macro}~Pa")
    where = "the floor's measured plateau (its mean stress over the last third of the fill)"
    if not plateau.get("resolved"):
        threshold = f"{100 * _number(plateau.get('gain_threshold', 0.02)):.0f}\\,\\%"
        text += (f"; {where} is not resolved, since the bottom stress may still gain {threshold} or more over that "
                 f"third (95\\,\\% interval of the gain)")
    else:
        j = estimates.get("janssen_over_plateau") or {}
        p = estimates.get("preferred_over_plateau") or {}
        text += (f", and {where} is {plateau_macro}~Pa: Janssen's $\\sigma_\\mathrm{{sat}}$ " +
                 (_against_plateau(j) if j.get("value") is not None else "is not resolved"))
        if preferred != "janssen":
            text += ", the preferred model's " + (_against_plateau(p) if p.get("value") is not None else "is not resolved")
    resolved = [(c, e["janssen_over_plateau"]) for c, e in across
                if (e.get("janssen_over_plateau") or {}).get("value") is not None]
    if resolved:
        case, worst = max(resolved, key=lambda ce: abs(_number(ce[1]["value"])))
        v = _number(worst["value"])
        name = case.replace("_", "\\_")
        number, note = _percent(worst)
        which = ("the only case" if len(across) == 1 else
                 f"the only one of the {len(across)} cases that resolves its plateau" if len(resolved) == 1 else
                 f"of the {len(resolved)} of {len(across)} cases that resolve their plateau")
        # One bracket: with one repeat the note's "(one repeat)" and this one stood side by side.
        inner = f"{note.strip()[1:-1]}; {which}" if note else which
        text += (f"; across the cases Janssen's $\\sigma_\\mathrm{{sat}}$ lies furthest from the measured plateau "
                 f"in \\texttt{{{name}}}, {number}\\,\\% {'above' if v > 0 else 'below'} it ({inner})")
    else:
        text += f"; none of the {len(across)} cases resolves its plateau"
    return text + "."


def saturation_estimates_clause(estimates, preferred_macro=r"\BaseBottomPreferred{}"):
    r"""The abstract's short statement on the base case's estimates of the saturation stress: the model the AICc
    prefers and how far Janssen's and the preferred model's sigma_sat lie from the measured plateau (as
    saturation_estimates_sentence judges it). The values of sigma_sat and of the plateau and the case furthest from
    it are the Results' (saturation_estimates_sentence); the abstract gave that whole sentence, verbatim."""
    preferred = estimates.get("preferred_model")
    plateau = estimates.get("plateau_stress_Pa") or {}
    text = ("The AICc prefers Janssen's model itself for the base case" if preferred == "janssen" else
            f"The AICc prefers the {preferred_macro} model for the base case")
    if not plateau.get("resolved"):
        return text + "; the floor's measured plateau is not resolved."
    j = estimates.get("janssen_over_plateau") or {}
    p = estimates.get("preferred_over_plateau") or {}
    text += (r"; against the floor's measured plateau, Janssen's $\sigma_\mathrm{sat}$ " +
             (_against_plateau(j) if j.get("value") is not None else "is not resolved"))
    if preferred != "janssen":
        text += " and the preferred model's " + (_against_plateau(p) if p.get("value") is not None else
                                                  "is not resolved")
    return text + "."


def not_fitted_text(study, relation):
    """Why a bottom-data trend has no line: the cases its largest series left out, each with janssen-fit's reason
    (study.json trends_not_fitted, docs/fit.md "Trends"), e.g. "no trend could be fitted: D6 not resolved"."""
    series = [t for t in study.get("trends_not_fitted", []) if t["relation"] == relation and t["source"] == "bottom"]
    if not series:
        return "no trend could be fitted (fewer than two cases with repeat errors)"
    fit = max(series, key=lambda t: len(t["fit"].get("cases", [])) + len(t["fit"].get("cases_left_out", [])))["fit"]
    left = ", ".join(f"{c['case']} {c['reason']}".replace("_", r"\_") for c in fit.get("cases_left_out", []))
    return (f"no trend could be fitted: {fit.get('n_points', 0)} case(s) with repeat errors"
            + (f"; left out: {left}" if left else ""))


def student_t_95(dof):
    """Two-sided 95 % quantile of Student's t with dof degrees of freedom (scipy)."""
    from scipy import stats
    return float(stats.t.ppf(0.975, dof))


def rule_contact_forces(repeats, hydrostatic_depth_m):
    """Are the contact forces the same distribution at every depth beyond the hydrostatic region?

    repeats: per repeat of the base case, its interior depth bands in index order (run file
    /statistics/interior_band_*, deepest first), each a dict with "fraction" (of its contacts below the band's
    mean normal force), "count" and "depth_top_m" (the band's shallowest depth below the surface).
    hydrostatic_depth_m: the upper end of the 95 % interval of the base case's hydrostatic depth (its preferred
    internal-profile model; 0 when Janssen's model, without a hydrostatic region, is preferred; NaN when it is
    not resolved).

    The bands considered lie wholly below that depth in every repeat. The statistic is the difference between
    the fractions of the two of them whose repeat means are largest and smallest, paired by repeat (the bands
    of one fill share its history); its 95 % interval is Student's t over the repeats, because the contacts of
    one fill are not independent draws (force chains), so a binomial error per band would be too small. Holds
    when the interval lies below FORCE_FRACTION_SPREAD, does not hold when it lies above, otherwise not
    resolved; so are fewer than two bands beyond the depth or fewer than two repeats. Choosing the two extreme
    bands by their means biases the difference up, which makes "holds" harder, not easier."""
    all_bands = [b for bands in repeats for b in bands if b["count"] > 0]
    total = sum(b["count"] for b in all_bands)
    details = {"mean": (sum(b["fraction"] * b["count"] for b in all_bands) / total) if total else math.nan,
               "spread": math.nan, "ci95": (math.nan, math.nan), "n_repeats": len(repeats), "bands_beyond": 0,
               "hydrostatic_depth_m": hydrostatic_depth_m, "above": math.nan}
    if not repeats or not math.isfinite(hydrostatic_depth_m):
        return UNRESOLVED, details
    n_bands = min(len(bands) for bands in repeats)
    beyond = [k for k in range(n_bands)
              if all(bands[k]["count"] > 0 and bands[k]["depth_top_m"] >= hydrostatic_depth_m for bands in repeats)]
    above = [bands[k] for bands in repeats for k in range(n_bands) if k not in beyond and bands[k]["count"] > 0]
    if above:
        details["above"] = sum(b["fraction"] * b["count"] for b in above) / sum(b["count"] for b in above)
    details["bands_beyond"] = len(beyond)
    if len(beyond) < 2:
        return UNRESOLVED, details
    means = {k: sum(bands[k]["fraction"] for bands in repeats) / len(repeats) for k in beyond}
    high, low = max(beyond, key=means.get), min(beyond, key=means.get)
    details["spread"] = means[high] - means[low]
    n = len(repeats)
    if n < 2:
        return UNRESOLVED, details
    diffs = [bands[high]["fraction"] - bands[low]["fraction"] for bands in repeats]
    sd = math.sqrt(sum((x - details["spread"]) ** 2 for x in diffs) / (n - 1))
    half = student_t_95(n - 1) * sd / math.sqrt(n)
    details["ci95"] = (details["spread"] - half, details["spread"] + half)
    if details["ci95"][1] < FORCE_FRACTION_SPREAD:
        return HOLDS, details
    if details["ci95"][0] > FORCE_FRACTION_SPREAD:
        return FAILS, details
    return UNRESOLVED, details


def hydrostatic_depth_bound(profile_summary):
    """Upper end of the 95 % interval of the hydrostatic depth of a case's preferred internal-profile model
    (janssen-fit summary/profile): 0 when Janssen's model (no hydrostatic region) is preferred, NaN when the
    depth is not resolved or has no interval (one repeat)."""
    preferred = profile_summary.get("preferred")
    if preferred == "janssen":
        return 0.0
    model = profile_summary.get(preferred) or {}
    if model.get("hydrostatic_depth_status") != "resolved":
        return math.nan
    ci = interval(model.get("hydrostatic_depth_m"))
    return ci[1] if ci else math.nan


def rule_periodic(slope_ratio, bottom_ratio):
    if not (math.isfinite(slope_ratio) and math.isfinite(bottom_ratio)):
        return UNRESOLVED, {}
    return (HOLDS if abs(slope_ratio - 1) < 0.05 and abs(bottom_ratio - 1) < 0.01 else FAILS), {}


def rule_force_balance(residuals):
    """residuals: per case, the summary of the relative rms residual of the slab force balance over the repeats.

    A case closes the balance when the 95 % interval of its mean residual lies below 10 % of rho_b g, and does not
    when the interval lies above; an interval across 10 %, or one repeat (no interval), does not resolve it. The
    check holds when every case closes, fails when one does not, else is not resolved. (It compared the mean alone
    with 10 %: the quick profile's D6, 0.1000 with an interval of 0.04 to 0.16, turned the verdict with a third
    repeat.)"""
    worst, worst_upper, verdicts = math.nan, math.nan, []
    for r in residuals:
        value = _number(r["value"])
        if not math.isfinite(value):
            verdicts.append(UNRESOLVED)
            continue
        ci = r.get("ci95")
        lo, hi = (_number(ci[0]), _number(ci[1])) if ci else (math.nan, math.nan)
        if not math.isfinite(worst) or value > worst:
            worst, worst_upper = value, hi
        if not (math.isfinite(lo) and math.isfinite(hi)):
            verdicts.append(UNRESOLVED)
        else:
            verdicts.append(HOLDS if hi < 0.10 else FAILS if lo >= 0.10 else UNRESOLVED)
    if not verdicts:
        return UNRESOLVED, {"worst": math.nan, "worst_upper": math.nan}
    verdict = FAILS if FAILS in verdicts else HOLDS if all(v == HOLDS for v in verdicts) else UNRESOLVED
    return verdict, {"worst": worst, "worst_upper": worst_upper}


def decay_sentence(ratio, repeats, where):
    """The text's sentence on one case's fitted k(s) decrease (`ratio`: the case summary's stress_ratio entry):
    its k_0 and k_inf where the repeats resolve the decay (janssen-fit's case summary), otherwise that it is not
    resolved and how many repeats gave a usable fit ("runs from k_0 = not resolved to k_inf = not resolved" read
    as if there were numbers)."""
    if ratio.get("status") == "resolved":
        return (f"The fitted decrease of $k_\\mathrm{{wall}}$ {where} runs from $k_0={{}}${fmt(ratio.get('k_0'))} "
                f"to $k_\\infty={{}}${fmt(ratio.get('k_inf'))}.")
    usable = ratio.get("repeats_usable", ratio.get("repeats_resolved", 0))
    if repeats < 2:
        # One repeat has no interval: "the decay lengths they give do not exclude 0 at 95 %" said it had one.
        return (f"A decrease of $k_\\mathrm{{wall}}$ with depth to a constant is not resolved {where}: one repeat "
                f"gives no interval of its decay length, and the decay is judged on the repeats' scatter.")
    return (f"A decrease of $k_\\mathrm{{wall}}$ with depth to a constant is not resolved {where}: "
            f"{usable} of its {repeats} repeats give a usable fit of the decay, and the decay lengths they give "
            f"do not exclude 0 at 95\\,\\%." if usable == repeats else
            f"A decrease of $k_\\mathrm{{wall}}$ with depth to a constant is not resolved {where}: only {usable} "
            f"of its {repeats} repeats {'gives' if usable == 1 else 'give'} a usable fit of the decay.")


def periodic_sentences(verdict):
    """The text's statements on the periodic box, by the verdict of its validation (rule_periodic): the
    abstract's, the Results' and the Conclusions'. The text said "the stress is hydrostatic", "the box
    validates the stress measurement" and "the periodic box is hydrostatic, as it must be" whatever the rule
    found; a box that fails its rule must say so, since the cylinders' stresses come from the same
    measurement."""
    slope = r"internal slope over $\rho_b g$: \ClaimPeriodicSlopeRatio"
    floor = r"floor force over the weight: \ClaimPeriodicBottomRatio"
    if verdict == HOLDS:
        return {"abstract": rf"In a laterally periodic box the stress is hydrostatic ({slope}).",
                "results": (r"By the rule of Table~\ref{tab:validation} the box is hydrostatic, which validates the "
                            r"stress measurement; it tests nothing of the Janssen effect."),
                "conclusion": r"The periodic box is hydrostatic, as it must be."}
    if verdict == FAILS:
        return {"abstract": (rf"In a laterally periodic box, where the stress must be hydrostatic, it is not by the "
                             rf"rule of the validation ({slope}; {floor}), so the stresses below are not validated."),
                "results": (r"By the rule of Table~\ref{tab:validation} the box is not hydrostatic: the stress "
                            r"measurement fails its validation, and the stresses of the cylinders, measured the same "
                            r"way, are not validated by it."),
                "conclusion": (r"The periodic box, which must be hydrostatic, is not by the rule of its validation, "
                               r"so the stresses of the cylinders are not validated by it.")}
    return {"abstract": (rf"In a laterally periodic box, where the stress must be hydrostatic, the validation does "
                         rf"not resolve whether it is ({slope}; {floor})."),
            "results": (r"By the rule of Table~\ref{tab:validation} whether the box is hydrostatic is not resolved, "
                        r"so it does not validate the stress measurement."),
            "conclusion": (r"Whether the periodic box is hydrostatic, as it must be, is not resolved, so the stresses "
                           r"of the cylinders are not validated by it.")}


def agreement_conclusion(verdict, overshoot_cases):
    r"""The Conclusions' sentence on whether the bottom stress predicts the inside, by the agreement verdict
    (rule_agreement) and the number of cylinder cases whose apparent mass overshoots the filling mass (the
    sentence before it, \OvershootSentence, states the overshoot's counts; its numbers are the Results'). It said,
    whatever the verdict, that the overshoot "limits how well a bottom measurement predicts the inside": an
    agreement that holds contradicts that, and without an overshoot it has no cause to name. `overshoot_cases`
    counts the cases whose overshoot is detected (janssen-fit: the 95 % interval of the largest M_app/M_fill above
    1 + tolerance): an overshoot not resolved is never named as a cause. The sentence gave the median difference
    at matched depth, which the abstract and the Results give, and said again that no overshoot was detected,
    right after \OvershootSentence had said so: it now points to the Results section instead."""
    where = r"(Section~\ref{sec:bottom-internal})"
    rule = r"by the rule of Table~\ref{tab:claims}"
    if verdict == HOLDS:
        return (f"Bottom and internal stress agree at matched depth {rule} {where}: a bottom measurement predicts the "
                f"inside within the repeats' scatter" +
                (", even where the floor force overshoots the weight during filling." if overshoot_cases else "."))
    if verdict == FAILS:
        return (f"Bottom and internal stress do not agree at matched depth {rule} {where}: a bottom measurement does "
                f"not predict the inside within the repeats' scatter" +
                ("; where the floor force overshoots the weight, the bottom stress of a column depends on how it was "
                 r"built, as \citet{vanel1999} and \citet{ovarlez2003} found in experiments." if overshoot_cases
                 else "."))
    return f"Whether bottom and internal stress agree at matched depth is not resolved {rule} {where}."


def overshoot_cases(over):
    """The cases whose overshoot janssen-fit's case summary calls "detected" (the 95 % interval of the largest
    M_app/M_fill above 1 + tolerance) and those it calls "not resolved" (the interval reaches the line, or one
    repeat): over is (case, summary/apparent_mass) per cylinder case."""
    return ([c for c, a in over if a.get("overshoot") == "detected"],
            [c for c, a in over if a.get("overshoot") == "not resolved"])


def _disjoint(a, b):
    return a[1] < b[0] or b[1] < a[0]


def three_k_sentence(bottom, wall, shear, pair=None):
    r"""The Conclusions' sentence on the base case's three measures of k (janssen-fit's stress_ratios summaries:
    `bottom` D/(4 mu_w lambda) of the bottom fit, `wall` the measured k_wall, `shear` tau_w/(mu_w sigma_zz)).
    The text said "unless the three agree, the fitted k of the bottom curve is an effective value", a hedge beside
    numbers that settle it both ways (0.40, 0.69 and 0.37 in the paper record; 0.23, 0.79 and 0.19 in the quick
    one). `pair` is the case's paired difference k_fit - k_wall (summary/paired_differences/
    k_from_bottom_fit_minus_k_wall_measured, docs/fit.md "Paired differences"): both k come from the same fills,
    so the two differ where the 95 % interval of their per-repeat difference excludes 0 (the rule of the record's
    Janssen check (c)). Without it (an older case file) two measures are called different where their own 95 %
    intervals do not overlap (intervals of one mean each: disjoint intervals exclude a zero difference,
    overlapping ones do not show agreement, so they are "not told apart"); that is the lenient side, since the
    positive correlation of the two over the repeats narrows the interval of their difference."""
    ib, iw, is_ = interval(bottom), interval(wall), interval(shear)
    kw = r"the measured $k_\mathrm{wall}$"
    ip = interval(pair) if pair is not None else None
    if pair is not None and ip is None:
        # The pair's `reason` names JSON keys (underscores): the sentence goes into TeX, so it says it in words.
        why = ("one repeat gives no interval" if pair.get("status") == "one repeat" else
               "a repeat does not resolve one of the two")
        return f"Whether the bottom fit's $k$ differs from {kw} is not resolved: {why}."
    if pair is None and (ib is None or iw is None):
        return f"Whether the bottom fit's $k$ differs from {kw} is not resolved: one repeat gives no interval."
    if pair is not None:
        if ip[0] <= 0.0 <= ip[1]:
            return (f"The bottom fit's $k$ and {kw} are not told apart: the 95\\,\\% interval of their difference, "
                    f"paired by repeat, contains zero, so the data do not show the fitted $k$ to be other than the "
                    f"wall's stress ratio.")
        text = (f"The bottom fit's $k$ differs from {kw} (the 95\\,\\% interval of their difference, paired by "
                f"repeat, excludes zero): it is an effective value, not the wall's stress ratio")
    elif not _disjoint(ib, iw):
        return (f"The bottom fit's $k$ and {kw} are not told apart by their 95\\,\\% intervals: the data do not "
                f"show the fitted $k$ to be other than the wall's stress ratio.")
    else:
        text = (f"The bottom fit's $k$ lies outside the 95\\,\\% interval of {kw}: it is an effective value, "
                f"not the wall's stress ratio")
    b, w = _number(bottom.get("value")), _number(wall.get("value"))
    if is_ is not None and abs(b - _number(shear.get("value"))) < abs(b - w):
        text += (r". It lies nearer $\tau_w/(\mu_w\sigma_{zz})$, $k_\mathrm{wall}$ times the wall's mobilisation" +
                 (" (though outside that interval too)" if ib is not None and _disjoint(ib, is_) else "") +
                 r": the wall friction, which Janssen assumes fully mobilised and which is not, accounts for most of "
                 r"the gap")
    return text + "."


def hydrostatic_extent_sentence(extents, janssen_x):
    r"""What the hydrostatic extent s_h/lambda of the cylinder cases says against Janssen's own value x (docs/fit.md
    "Analyses"), from each case's repeat summary of `extent_over_janssen_lambda` (`extents`: the cases that
    resolve it). A case stays hydrostatic deeper than Janssen's law allows where the lower end of its 95 %
    interval lies above x; a case with one repeat (no interval) or an interval that reaches x is not told apart.
    The paper record's cases lie at 0.58-0.91 against 0.10, the ci profile's at 0.13-0.48 over two repeats, which
    the fixed prose "far deeper than the exponential allows" would have misstated."""
    deeper = sum(1 for e in extents if (interval(e) or (-math.inf, None))[0] > janssen_x)
    n = len(extents)
    if n == 0:
        return "No cylinder case resolves its hydrostatic extent in every repeat."
    shape = (r"before it turns towards its plateau (Fig.~\ref{fig:bottom-internal}): the shape the modified fits "
             r"describe with a hydrostatic depth $l$ (Table~\ref{tab:modified})")
    if deeper == n:
        return (f"In {'each' if n > 1 else 'that'} case the stress thus stays hydrostatic deeper than the exponential "
                f"allows (the 95\\,\\% interval of $s_h/\\lambda$ above Janssen's value) " + shape + ".")
    if deeper == 0:
        return ("By its hydrostatic extent no case is told apart from Janssen's law: every 95\\,\\% interval of "
                "$s_h/\\lambda$ reaches Janssen's value, or a single repeat gives none.")
    return (f"In {deeper} of these {n} cases the stress stays hydrostatic deeper than the exponential allows (the "
            f"95\\,\\% interval of $s_h/\\lambda$ above Janssen's value) " + shape + "; in the others the extent is "
            "not told apart from Janssen's.")


def base_hydrostatic_extent_clause(extent):
    r"""The base case's hydrostatic extent in the text, after "stays less than 5 % below that line": its depth s_h
    and s_h over the Janssen length of the same profile, each where its repeat summary has a value (janssen-fit's
    summary/hydrostatic_extent, docs/fit.md "Analyses"), words where not. The ci record, whose base case's lambda is
    not resolved, read "which is not resolved times the Janssen length of the same profile"."""
    def has(key):
        return ((extent or {}).get(key) or {}).get("value") is not None
    if not has("extent_m"):
        return "down to a depth $s_h$ that the data do not resolve"
    depth = r"down to a depth $s_h={}$\BaseHydrostaticExtentPM~$d$"
    if has("extent_over_janssen_lambda"):
        return depth + r", which is \BaseHydrostaticExtentOverLambdaPM{} times the Janssen length of the same profile"
    return depth + "; its ratio to the Janssen length of the same profile is not resolved"


def hydrostatic_extent_range_sentence(n, one_repeat=False):
    r"""The smallest and largest s_h/lambda over the `n` cylinder cases that resolve it (the macros
    HydrostaticExtentOverLambdaMin/Max and their cases): a range over two or more, the one value for one, nothing
    for none (hydrostatic_extent_sentence then says that no case resolves it). One case gave "lies between X (D8 deep)
    and X (D8 deep", none "between not resolved (none) and not resolved (none". With `one_repeat` the values end
    in "(one repeat)" (fmt): the cases follow them with "in", not in a second bracket ("0.12 (one repeat) (D6 mu0.5)")."""
    if n == 0:
        return ""
    if n == 1:
        if one_repeat:
            return (r"Of the cylinder cases only \ClaimHydrostaticExtentOverLambdaMinCase{} resolves it "
                    r"(Table~\ref{tab:analyses}), with $s_h/\lambda={}$\ClaimHydrostaticExtentOverLambdaMin.")
        return (r"Of the cylinder cases only \ClaimHydrostaticExtentOverLambdaMinCase{} resolves it, with "
                r"$s_h/\lambda={}$\ClaimHydrostaticExtentOverLambdaMin{} (Table~\ref{tab:analyses}).")
    if one_repeat:
        return (r"Over the \ClaimHydrostaticExtentCases{} cylinder cases that resolve it (Table~\ref{tab:analyses}), "
                r"$s_h/\lambda$ lies between \ClaimHydrostaticExtentOverLambdaMin{} in "
                r"\ClaimHydrostaticExtentOverLambdaMinCase{} and \ClaimHydrostaticExtentOverLambdaMax{} in "
                r"\ClaimHydrostaticExtentOverLambdaMaxCase.")
    return (r"Over the \ClaimHydrostaticExtentCases{} cylinder cases that resolve it, $s_h/\lambda$ lies between "
            r"\ClaimHydrostaticExtentOverLambdaMin{} (\ClaimHydrostaticExtentOverLambdaMinCase) and "
            r"\ClaimHydrostaticExtentOverLambdaMax{} (\ClaimHydrostaticExtentOverLambdaMaxCase; Table~\ref{tab:analyses}).")


def landry_wall_clause(mobilisation):
    """The Discussion's comparison of the base case's wall with Landry et al.'s walls close to incipient failure
    (mobilisation one), from the mean mobilisation's repeat summary: the text put the two side by side ("to be
    compared with") without saying whether they differ."""
    ci = interval(mobilisation)
    if ci is None:
        return ("whether the wall here is as close to incipient failure as theirs is not resolved: one repeat gives "
                "no interval")
    if ci[1] < 1.0:
        return ("unlike their walls, the wall here is on average over the depth far from incipient failure "
                "(the 95\\,\\% interval of its mean mobilisation lies below one)")
    return ("like their walls, the wall here is not told apart from incipient failure (the 95\\,\\% interval of "
            "its mean mobilisation reaches one)")


def k_bottom_and_wall_clause(k_from_bottom_fit):
    r"""The abstract's clause on the base case's Janssen coefficient from the bottom fit against the one measured at
    the wall (janssen-fit's summary/stress_ratios/k_from_bottom_fit). Where the repeats do not resolve the bottom
    fit's lambda, k = D/(4 mu_w lambda) is not resolved either, and the text says so: "$D/(4\mu_w\lambda)={}$" followed
    by the macro read "D/(4 mu_w lambda) = n/a (no estimate)"."""
    if (k_from_bottom_fit or {}).get("value") is not None:
        return (r"inferred from the bottom fit, $D/(4\mu_w\lambda)={}$\BaseKFromBottomFitPM, compares with "
                r"\BaseKWallMeasuredPM{} measured at the wall")
    return (r"inferred from the bottom fit, $D/(4\mu_w\lambda)$, is not resolved (the repeats' bottom fits do not "
            r"resolve $\lambda$), while the one measured at the wall is \BaseKWallMeasuredPM")


def extrapolation_note(janssen):
    """After the base case's sigma_sat in the abstract: where most repeats' bottom Janssen fits put sigma_sat
    more than 20 % above the largest measured stress (janssen-fit's `extrapolated`), the number is an
    extrapolation of the fit, and the reader is told so there, not only in Table 7's mark."""
    if not janssen.get("extrapolated"):
        return ""
    if "saturation_stress_Pa" in janssen and (janssen["saturation_stress_Pa"] or {}).get("value") is None:
        return ""  # no sigma_sat to call an extrapolation: the abstract says it is not resolved (paper_numbers.sat_clauses)
    # With one repeat the value before it ends in "(one repeat)" (paper_numbers.sat_clauses): a second bracket
    # there read "1840 Pa (one repeat) (an extrapolation of the fit: ...)"; the note becomes a clause.
    one = (janssen.get("saturation_stress_Pa") or {}).get("status") == "one repeat"
    if (janssen.get("lambda_m") or {}).get("value") is None:  # no Janssen length to count the fill in
        return ", which is an extrapolation of the fit," if one else r" (an extrapolation of the fit)"
    reach = r"the fill reaches only \BaseFillOverLambda{} Janssen lengths"
    return (f", which is an extrapolation of the fit ({reach})," if one else f" (an extrapolation of the fit: {reach})")


# ---- the pipeline's part ----

def overshoot_counts_text(over, total):
    r"""The Results' clause on the overshoot's counts, each with its own largest ratio (mean over the repeats of
    each repeat's largest M_app/M_fill): "detected in 4 of 8 cylinder cases (largest ratio 1.135 \pm 0.026, in
    D8_mu0.25) and not resolved in 4 (largest 1.161 \pm 0.055, in D6)". One largest ratio after both counts read
    as if it were an overshoot's where it was D6's, not resolved (the quick record). `over`: (case,
    summary/apparent_mass) per cylinder case; `total` the number of cylinder cases."""
    detected, unresolved = overshoot_cases(over)

    def largest(cases, word):
        rows = [(c, a.get("max_apparent_over_fill_mass") or {}) for c, a in over if c in cases]
        rows = [(c, m) for c, m in rows if math.isfinite(_number(m.get("value")))]
        if not rows:
            return ""
        c, m = max(rows, key=lambda cm: _number(cm[1]["value"]))
        name = c.replace("_", "\\_")
        return f" ({word} {fmt(m)}, in \\texttt{{{name}}})"

    return (f"detected in {len(detected)} of {total} cylinder cases{largest(detected, 'largest ratio')} and not "
            f"resolved in {len(unresolved)}{largest(unresolved, 'largest')}")


def fmt(summary, digits=3):
    """A repeat summary as text through the paper's formatter (texnumbers.py): 'v +- e', 'v (one repeat)' or
    'not resolved'."""
    from texnumbers import identical_repeats, plus_minus, same_in_repeats, significant
    if not summary or summary.get("value") is None:
        return summary.get("status", "n/a") if summary else "n/a"
    v = summary["value"]
    if identical_repeats(summary):
        return same_in_repeats(v, summary["n"], digits)
    if summary.get("status") == "ok":
        return plus_minus(v, summary["std_error"])
    return f"{significant(v, digits)} (one repeat)"


def main(snakemake):
    import sys

    import h5py
    import numpy as np

    sys.path.insert(0, snakemake.scriptdir)  # texnumbers.py, the paper's one number formatter
    from texnumbers import integer, plus_minus, significant

    study = json.load(open(snakemake.input.study))
    by_case = {c["case"]: c for c in study["cases"]}
    summary = {name: c["summary"] for name, c in by_case.items()}
    cylinders = list(snakemake.params.all_cylinder_cases)
    diameters = list(snakemake.params.diameter_cases)
    macros, findings, scalings, validations, verdicts = {}, [], [], [], {}

    def add(group, key, claim, measured, verdict, rule):
        group.append((claim, measured, verdict, rule))
        verdicts[key] = {"claim": claim, "verdict": verdict, "rule": rule}
        name = "".join(w.capitalize() for w in key.split("_"))
        macros[f"{name}Verdict"] = verdict
        macros[f"{name}Rule"] = rule

    # Agreement of bottom and internal stress at matched depth (Fig. 3).
    verdict, d = rule_agreement([summary[c]["bottom_vs_internal"] for c in diameters])
    macros["AgreementMatched"], macros["AgreementCount"] = str(d["matched"]), str(d["agree"])
    add(findings, "agreement", "Bottom-gauged and internal vertical stress agree (Fig.~\\ref{fig:bottom-internal})",
        f"{d['agree']} of {d['matched']} matched depths agree" +
        (f" (median 95\\,\\% half-width {significant(100 * d['median_relative_half_width'], 2)}\\,\\% of the stress)"
         if math.isfinite(d["median_relative_half_width"]) else " (no repeat-level interval)"),
        verdict, RULES["agreement"])

    # Saturation, model-free.
    gains = [summary[c]["saturation_model_free"]["last_third_gain"] for c in cylinders]
    verdict, d = rule_saturation(gains)
    macros["SaturatedCount"], macros["CylinderCases"] = str(d["saturated"]), str(d["cases"])
    ratios = [summary[c]["apparent_mass"]["final_apparent_over_fill_mass"]["value"] for c in cylinders]
    add(findings, "saturation", "The bottom stress saturates as the silo fills (Figs.~\\ref{fig:bottom-diameter}, \\ref{fig:bottom-friction}, \\ref{fig:apparent-mass})",
        f"gain over the last third below 10\\,\\% in {d['saturated']} of {d['cases']} cases, above in "
        f"{d['not_saturated']}; final $M_\\mathrm{{app}}/M_\\mathrm{{fill}}$ "
        f"{significant(min(_number(r) for r in ratios), 2)}--{significant(max(_number(r) for r in ratios), 2)}", verdict,
        RULES["saturation"])

    # Hydrostatic region from the internal profile.
    verdict, d = rule_hydrostatic([(summary[c]["profile"], summary[c]["n_repeats"]) for c in cylinders])
    macros["HydrostaticCount"] = str(d["with_region"])
    add(findings, "hydrostatic", "A hydrostatic region lies above the exponential saturation (Figs.~\\ref{fig:bottom-diameter}, \\ref{fig:bottom-friction})",
        f"resolved hydrostatic depth in the internal profile of {d['with_region']} of {d['cases']} cases; "
        f"Janssen preferred in {d['without']}", verdict, RULES["hydrostatic"])

    # k decreasing to a constant.
    verdict, d = rule_k_decrease([(summary[c]["stress_ratio"]["k_wall"], summary[c]["n_repeats"]) for c in cylinders])
    macros["KDecreasingCount"] = str(d["decreasing"])
    add(findings, "k_decrease", "The Janssen coefficient decreases with depth to a constant (Fig.~\\ref{fig:ratio})",
        f"$k_\\mathrm{{wall}}(s)$ decreases to a resolved constant in {d['decreasing']} of {d['cases']} cases, "
        f"not in {d['not_decreasing']}", verdict, RULES["k_decrease"])

    # Trends with D and mu, of sigma_sat and of lambda (lambda does not contain phi).
    def trend(relation):
        entry = bottom_trend(study, relation)
        return entry["fit"] if entry else None

    d_particle = float(by_case[snakemake.params.base_case]["particle_diameter_m"])

    def is_lambda(relation):
        """lambda_vs_* and preferred_lambda_vs_*: a length, in d in the paper."""
        return relation.replace("preferred_", "", 1).startswith("lambda")

    def estimate_relations(relation):
        """The relation of each estimate of the quantity of `relation` (Janssen's): (estimates, {name: relation})."""
        if is_lambda(relation):
            return LAMBDA_ESTIMATES, {"janssen": relation, "preferred": "preferred_" + relation}
        return SAT_ESTIMATES, {"janssen": relation, "preferred": "preferred_" + relation,
                               "plateau": relation.replace("saturation_stress", "plateau_stress")}

    def slope_scale(relation):
        """study.json's slopes are SI (D in m, lambda in m); the paper's unit of length is d (docs/fit.md)."""
        x = d_particle if relation.endswith("_vs_diameter") else 1.0
        y = 1.0 / d_particle if is_lambda(relation) else 1.0
        return x * y

    def slope_unit(relation):
        return {"saturation_stress_vs_diameter": "Pa per $d$", "saturation_stress_vs_inverse_wall_friction": "Pa",
                "lambda_vs_diameter": "", "lambda_vs_inverse_wall_friction": "$d$"}.get(
            relation.replace("preferred_", "").replace("plateau_stress", "saturation_stress"), "")

    for key, relation, claim, sign, what in (
            ("trend_sat_diameter", "saturation_stress_vs_diameter",
             "The saturation stress grows with the container diameter (Fig.~\\ref{fig:saturation})", +1, "d$\\sigma_\\mathrm{sat}$/d$D$"),
            ("trend_sat_friction", "saturation_stress_vs_inverse_wall_friction",
             "The saturation stress falls as the friction rises (Fig.~\\ref{fig:saturation})", +1, "d$\\sigma_\\mathrm{sat}$/d$(1/\\mu)$"),
            ("trend_lambda_diameter", "lambda_vs_diameter", "The Janssen length grows with the diameter", +1,
             "d$\\lambda$/d$D$"),
            ("trend_lambda_friction", "lambda_vs_inverse_wall_friction", "The Janssen length falls as the friction rises",
             +1, "d$\\lambda$/d$(1/\\mu)$")):
        fit = trend(relation)
        verdict, d = rule_trend(fit, sign)
        name = "".join(w.capitalize() for w in key.split("_"))
        macros[f"{name}Significance"] = significant(d["z"], 2) if math.isfinite(d["z"]) else "n/a (no slope error)"

        def slope_text(f, rel):
            return (f"{plus_minus(_number(f['slope']['value']) * slope_scale(rel), _number(f['slope']['std_error']) * slope_scale(rel))} "
                    f"{slope_unit(rel)}")

        measured = (not_fitted_text(study, relation) if fit is None else
                    f"{what} = {slope_text(fit, relation)} (bottom data, {fit['n_points']} cases)")
        # The same trend of the quantity's other estimates (docs/fit.md "Claims"): sigma_sat's preferred model and
        # measured plateau, lambda's preferred model. The verdict is the claim's only where it does not depend on
        # the estimate.
        estimates, relations = estimate_relations(relation)
        others = {"janssen": fit}
        for est, label in estimates[1:]:
            rel = relations[est]
            others[est] = trend(rel)
            v, de = rule_trend(others[est], sign)
            tag = est.capitalize()  # Preferred, Plateau
            macros[f"{name}{tag}Significance"] = (significant(de["z"], 2) if math.isfinite(de["z"]) else
                                                  "n/a (no trend fitted)" if others[est] is None else
                                                  "n/a (no slope error)")
            if others[est] is not None:
                measured += f"; {label}: " + slope_text(others[est], rel) + f" ({others[est]['n_points']} cases)"
            elif fit is None and not_fitted_text(study, rel) == not_fitted_text(study, relation):
                measured += f"; {label}: none either, the same cases left out"  # the ci profile's lambda rows
            else:
                measured += f"; {label}: " + not_fitted_text(study, rel)
        verdict, de = rule_trend_estimates(others, sign, estimates)
        for est, _ in estimates:
            macros[f"{name}{est.capitalize()}Verdict"] = de["per_estimate"][est]["verdict"]
        macros[f"{name}EstimatesText"] = trend_estimates_text(de)
        measured += "; " + trend_estimates_text(de)
        sizes = slope_sizes_text(others, estimates, paired_fits(study, relations, estimates))
        macros[f"{name}SlopeSizesText"] = sizes
        measured += ("; " + sizes) if sizes else ""
        add(findings, key, claim, measured, verdict, RULES["trend"] + "; " + RULES["trend_estimates"])

    # Where the preferred model carries the wall friction, l or lambda (docs/fit.md "Claims", friction_carrier_sentence).
    macros["FrictionCarrierSentence"] = friction_carrier_from_study(
        study, slope_scale("preferred_lambda_vs_inverse_wall_friction"))

    # Proportionality: Janssen's law with a constant k puts sigma_sat and lambda through the origin.
    proportional = []
    for key, relation, claim, what in (
            ("proportional_sat_diameter", "saturation_stress_vs_diameter",
             "The saturation stress is proportional to the diameter (through the origin, Eq.~\\eqref{eq:janssen})",
             "$\\sigma_\\mathrm{sat}$ against $D$"),
            ("proportional_sat_friction", "saturation_stress_vs_inverse_wall_friction",
             "The saturation stress is proportional to $1/\\mu$ (through the origin)", "$\\sigma_\\mathrm{sat}$ against $1/\\mu$"),
            ("proportional_lambda_diameter", "lambda_vs_diameter",
             "The Janssen length is proportional to the diameter (through the origin)", "$\\lambda$ against $D$"),
            ("proportional_lambda_friction", "lambda_vs_inverse_wall_friction",
             "The Janssen length is proportional to $1/\\mu$ (through the origin)", "$\\lambda$ against $1/\\mu$")):
        name = "".join(w.capitalize() for w in key.split("_"))
        scale = 1.0 / d_particle if is_lambda(relation) else 1.0
        unit = "$d$" if is_lambda(relation) else "Pa"

        def intercept_c0(d):
            return f"$c_0$\\,=\\,{plus_minus(d['value'] * scale, d['std_error'] * scale)}~{unit}"

        def intercept_text(d):
            return (f"{intercept_c0(d)}, 95\\,\\% interval $[{significant(d['low'] * scale, 3)}, "
                    f"{significant(d['high'] * scale, 3)}]$~{unit}")

        def smallest(f, value):
            values = [abs(_number(value(summary[c]))) for c in (f or {}).get("cases", []) if c in summary]
            values = [v for v in values if math.isfinite(v)]
            return min(values) if values else math.nan

        # Each estimate of the quantity (rule_proportional_estimates), as its trend is judged: sigma_sat's three,
        # lambda's two (Janssen's and the preferred model's, the case summary's preferred_lambda_m).
        estimates, relations = estimate_relations(relation)
        if is_lambda(relation):
            values = {"janssen": lambda s: s["bottom"]["janssen"]["lambda_m"].get("value"),
                      "preferred": lambda s: (s["bottom"].get("preferred_lambda_m") or {}).get("value")}
        else:
            values = {"janssen": lambda s: s["bottom"]["janssen"]["saturation_stress_Pa"].get("value"),
                      "preferred": lambda s: (s.get("saturation_estimates") or {}).get(
                          "preferred_saturation_stress_Pa", {}).get("value"),
                      "plateau": lambda s: (s.get("saturation_estimates") or {}).get(
                          "plateau_stress_Pa", {}).get("value")}
        fits = {est: trend(relations[est]) for est, _ in estimates}
        verdict, de = rule_proportional_estimates(fits, {est: smallest(fits[est], values[est]) for est in fits},
                                                  estimates)
        parts, sentence = [], []
        for est, label in estimates:
            f, pe = fits[est], de["per_estimate"][est]
            d = pe["details"]
            if math.isfinite(d["low"]):
                text = intercept_text(d)
                parts.append(f"{label}: {text} ({f['n_points']} cases)")
            elif (f is None and est != "janssen" and fits["janssen"] is None and
                  not_fitted_text(study, relations[est]) == not_fitted_text(study, relation)):
                text = "not resolved"
                parts.append(f"{label}: none either, the same cases left out")
            else:
                text = "not resolved"
                parts.append(f"{label}: " + (not_fitted_text(study, relations[est]) if f is None else
                                             "intercept without an error: not resolved"))
            tag = "" if est == "janssen" else est.capitalize()
            macros[f"{name}{tag}Intercept"] = text
            macros[f"{name}{est.capitalize()}Verdict"] = pe["verdict"]
            if pe["fitted"]:
                line = {"janssen": f"Janssen's {what}", "preferred": f"the preferred model's {what}",
                        "plateau": what.replace("$\\sigma_\\mathrm{sat}$", "the measured plateau")}[est]
                finite = math.isfinite(d["low"])
                sentence.append((line, pe["verdict"], text, 1 if _number(d["value"]) > 0 else -1,
                                 intercept_c0(d) if finite else text,
                                 _number(d["value"]) * scale if finite else math.nan,
                                 "lambda" if is_lambda(relation) else "sat"))
        if not sentence:  # no estimate has a line: the sentence says the scaling is not resolved
            sentence.append((what, UNRESOLVED, "not resolved", +1))
        macros[f"{name}EstimatesText"] = trend_estimates_text(de)
        measured = "; ".join(parts) + "; all from the bottom data; " + trend_estimates_text(de)
        add(scalings, key, claim, measured, verdict, RULES["proportional"])
        proportional.extend(sentence)
    macros["ProportionalSentence"] = proportional_sentence(proportional)

    # Contact forces: the distribution is the same at every depth beyond the hydrostatic region.
    repeats = []
    for path in snakemake.input.base_profiles:
        with h5py.File(path, "r") as f:
            s = f["statistics"]
            names = sorted((k for k in s if k.startswith("interior_band_")), key=lambda k: int(k.rsplit("_", 1)[1]))
            repeats.append([{"fraction": float(s[k].attrs["fraction_below_mean"]), "count": int(s[k].attrs["count"]),
                             "depth_top_m": float(s[k].attrs["depth_top_m"])} for k in names])
    depth = hydrostatic_depth_bound(summary[snakemake.params.base_case]["profile"])
    verdict, d = rule_contact_forces(repeats, depth)
    macros["ForceFractionBelowMean"] = significant(d["mean"], 2) if math.isfinite(d["mean"]) else "n/a (no depth bands)"
    macros["ForceFractionSpread"] = significant(d["spread"], 2) if math.isfinite(d["spread"]) else "not resolved"
    macros["ForceFractionAboveSentence"] = (
        f"In the depth band that reaches into the hydrostatic region a fraction {significant(d['above'], 2)} of "
        f"the contacts carries less than the band's mean force; in the bands below it the fractions differ by "
        f"{macros['ForceFractionSpread']} at most (Table~\\ref{{tab:claims}})."
        if math.isfinite(d["above"]) and math.isfinite(d["spread"]) else "")
    if not math.isfinite(depth):
        measured = "the base case's hydrostatic depth is not resolved"
    elif d["bands_beyond"] < 2:
        measured = (f"{integer(d['bands_beyond'])} depth band(s) below the hydrostatic depth's upper 95\\,\\% bound "
                    f"({significant(depth / d_particle, 2)}\\,$d$); fewer than two to compare")
    else:
        upper = d["ci95"][1]
        where = (f"below the hydrostatic depth's upper 95\\,\\% bound ({significant(depth / d_particle, 2)}\\,$d$)"
                 if depth > 0 else
                 "(Janssen's model preferred: no hydrostatic region)")
        measured = (f"{integer(d['bands_beyond'])} depth bands {where}: fractions below the mean force differ by "
                    f"{macros['ForceFractionSpread']}"
                    + (f" (95\\,\\% interval up to {significant(upper, 2)}; {integer(d['n_repeats'])} repeats)"
                       if math.isfinite(upper) else " (one repeat: no interval)")
                    + (f"; above it {significant(d['above'], 2)}" if math.isfinite(d["above"]) else ""))
    add(findings, "forces", "Contact forces are stabilised beyond the hydrostatic region (Fig.~\\ref{fig:contacts})",
        measured, verdict, RULES["forces"])

    # Validation: the periodic box is hydrostatic (force balance, not a finding).
    slopes, bottom = [], []
    for path in snakemake.input.periodic:
        with h5py.File(path, "r") as f:
            prof, attrs = f["profile/branch"], f["profile/branch"].attrs
            mat = f["material"].attrs
            depth, szz, zb = prof["depth_m"][()], prof["sigma_zz_Pa"][()], prof["z_bottom_m"][()]
            d_p = mat["particle_diameter_m"]
            keep = (depth > 3 * d_p) & (zb > 0.5 * d_p)
            slopes.append(np.polyfit(depth[keep], szz[keep], 1)[0] /
                          (mat["particle_density_kg_m3"] * attrs["bulk_packing_fraction"] * mat["gravity_m_s2"]))
            bottom.append(f["batches/bottom_force_z_N"][-1] / (f["batches/mass_kg"][-1] * mat["gravity_m_s2"]))
    slope_ratio, bottom_ratio = float(np.mean(slopes)), float(np.mean(bottom))
    macros["PeriodicSlopeRatio"], macros["PeriodicBottomRatio"] = significant(slope_ratio, 4), significant(bottom_ratio, 5)
    verdict, _ = rule_periodic(slope_ratio, bottom_ratio)
    add(validations, "periodic", "Periodic box: the stress is hydrostatic (Fig.~\\ref{fig:periodic})",
        f"internal slope / $\\rho_b g$ = {significant(slope_ratio, 4)}; bottom force / weight = {significant(bottom_ratio, 5)}",
        verdict, RULES["periodic"])
    verdict, d = rule_force_balance([summary[c]["force_balance"]["relative_rms_residual"] for c in cylinders])
    macros["ForceBalanceWorst"] = significant(d["worst"], 3) if math.isfinite(d["worst"]) else "n/a (no slab)"
    upper = (f" (95\\,\\% interval up to {significant(d['worst_upper'], 3)})"
             if math.isfinite(d["worst_upper"]) else "")
    add(validations, "balance", "The slab profiles close the vertical force balance",
        f"largest rms residual / $\\rho_b g$: {macros['ForceBalanceWorst']}{upper}", verdict, RULES["balance"])

    # Reported, not judged: the apparent-mass overshoot above the filling mass.
    over = [(c, summary[c]["apparent_mass"]) for c in cylinders]
    detected, unresolved_overshoot = overshoot_cases(over)
    worst = max(over, key=lambda ca: _number(ca[1]["max_apparent_over_fill_mass"]["value"]))
    macros["OvershootCases"] = str(len(detected))
    macros["OvershootUnresolvedCases"] = str(len(unresolved_overshoot))
    macros["OvershootLine"] = significant(1.0 + float(over[0][1].get("overshoot_tolerance", 0.01)), 3) if over else "n/a"
    macros["OvershootMaxRatio"] = fmt(worst[1]["max_apparent_over_fill_mass"])
    macros["OvershootMaxCase"] = "\\texttt{" + worst[0].replace("_", "\\_") + "}"
    macros["OvershootCountsText"] = overshoot_counts_text(over, len(cylinders))

    # The hydrostatic extent over the Janssen length of the same profile (janssen-fit's analyses, docs/fit.md):
    # its smallest and largest case value over the cylinder cases whose every repeat resolves it, set in the text
    # beside Janssen's own value; "not resolved" where no case resolves it.
    extents = [(c, summary[c]["hydrostatic_extent"]["extent_over_janssen_lambda"]) for c in cylinders
               if (summary[c].get("hydrostatic_extent", {}).get("extent_over_janssen_lambda") or {}).get("value") is not None]
    macros["HydrostaticExtentCases"] = integer(len(extents))
    janssen_x = next((summary[c]["hydrostatic_extent"]["janssen_extent_over_lambda"] for c in cylinders
                      if "hydrostatic_extent" in summary[c]), math.nan)
    macros["HydrostaticExtentSentence"] = hydrostatic_extent_sentence([e for _, e in extents], janssen_x)
    macros["HydrostaticExtentRangeSentence"] = hydrostatic_extent_range_sentence(
        len(extents), one_repeat=any((e.get("n") or 0) < 2 for _, e in extents))
    if extents:
        low = min(extents, key=lambda ce: ce[1]["value"])
        high = max(extents, key=lambda ce: ce[1]["value"])
        for name, (case, e) in (("Min", low), ("Max", high)):
            macros[f"HydrostaticExtentOverLambda{name}"] = fmt(e, 2)
            macros[f"HydrostaticExtentOverLambda{name}Case"] = "\\texttt{" + case.replace("_", "\\_") + "}"
    else:
        for name in ("Min", "Max"):
            macros[f"HydrostaticExtentOverLambda{name}"] = "not resolved"
            macros[f"HydrostaticExtentOverLambda{name}Case"] = "none"

    # Aliases for the text: the base and deep cases' numbers under profile-independent names.
    aliases = {}
    for role, case in (("Base", snakemake.params.base_case), ("Deep", snakemake.params.deep_case)):
        letters = by_case[case]["macro_letters"]
        for src, Src in (("bottom", "Bottom"), ("profile", "Profile")):
            for quantity in ("SatStressPM", "LambdaPM", "KPM", "SatStress", "Lambda"):  # the bare values: one repeat
                aliases[f"{role}{Src}Janssen{quantity}"] = f"\\{Src}Janssen{quantity}Case{letters}"
            aliases[f"{role}{Src}ModHydroDepthPM"] = f"\\{Src}ModHydroDepthPMCase{letters}"
            aliases[f"{role}{Src}Preferred"] = f"\\{Src}PreferredModelCase{letters}"
            aliases[f"{role}{Src}PreferredSatStressPM"] = f"\\{Src}PreferredSatStressPMCase{letters}"
        for quantity in ("PlateauStressPM", "JanssenOverPlateauPercentPM", "PreferredOverPlateauPercentPM"):
            aliases[f"{role}{quantity}"] = f"\\{quantity}Case{letters}"
        for quantity in ("ApparentMassFinalRatioPM", "ApparentMassMaxRatioPM", "LastThirdGainPM", "MobilisationPM",
                         "CoulombFractionPM", "KFromBottomFitPM", "KWallMeasuredPM", "KFromWallShearPM",
                         "HydrostaticExtentPM", "HydrostaticExtentOverLambdaPM"):
            aliases[f"{role}{quantity}"] = f"\\{quantity[:-2]}PMCase{letters}"
        aliases[f"{role}Repeats"] = f"\\RepeatsCase{letters}"
        aliases[f"{role}CaseName"] = "\\texttt{" + case.replace("_", "\\_") + "}"

    base = summary[snakemake.params.base_case]
    aliases["BaseSatExtrapolationNote"] = extrapolation_note(base["bottom"]["janssen"])
    aliases["BaseHydrostaticExtentClause"] = base_hydrostatic_extent_clause(base.get("hydrostatic_extent"))
    aliases["BaseSatEstimatesClause"] = saturation_estimates_clause(base["saturation_estimates"])
    aliases["BaseSatEstimatesSentence"] = saturation_estimates_sentence(
        base["saturation_estimates"], [(c, summary[c]["saturation_estimates"]) for c in cylinders])
    aliases["BaseKWallDecaySentence"] = decay_sentence(base["stress_ratio"]["k_wall"], base["n_repeats"], "in the base case")
    for where, sentence in periodic_sentences(verdicts["periodic"]["verdict"]).items():
        aliases[f"Periodic{where.capitalize()}Sentence"] = sentence
    aliases["AgreementConclusionSentence"] = agreement_conclusion(verdicts["agreement"]["verdict"], len(detected))
    k3 = base["stress_ratios"]
    aliases["ThreeKConclusionSentence"] = three_k_sentence(
        k3["k_from_bottom_fit"], k3["k_wall_measured"], k3["k_from_wall_shear"],
        base.get("paired_differences", {}).get("k_from_bottom_fit_minus_k_wall_measured"))
    aliases["LandryWallClause"] = landry_wall_clause(base["wall"]["mean_mobilisation"])
    aliases["BaseKBottomAndWallClause"] = k_bottom_and_wall_clause(k3["k_from_bottom_fit"])

    def table(rows):
        # Ragged columns: justified text in narrow cells hyphenates badly ("not re-solved"). Figure numbers are
        # \ref's to the paper's labels (paper/paper.tex), so they follow the paper's numbering. The widths sum to
        # 0.89 of the text width, leaving the 8 column separations (6 pt each, 48 pt of the 472 pt line): at
        # 0.92 both tables stood 10 pt into the margin (an overfull box, tests/pipeline/paper_checks.py).
        col = "".join(f">{{\\raggedright\\arraybackslash}}p{{{w}\\textwidth}}" for w in (0.24, 0.30, 0.10, 0.25))
        out = (f"\\begin{{tabular}}{{{col}}}\n\\hline\n"
               "claim & this reproduction & verdict & rule \\\\\n\\hline\n")
        previous = None
        for claim, measured, verdict, rule in rows:
            # A rule already printed in the row above is not printed again: with the four proportionality rows
            # the findings ran past the foot of the page.
            out += f"{claim} & {measured} & \\textbf{{{verdict}}} & {'as above' if rule == previous else rule} \\\\\n"
            previous = rule
        return out + "\\hline\n\\end{tabular}"

    with open(snakemake.output.tex, "w") as f:
        f.write("% Generated by study/scripts/claims.py from the study's results; rules: docs/fit.md.\n")
        for k, v in aliases.items():
            f.write(f"\\newcommand{{\\{k}}}{{{v}}}\n")
        for k, v in macros.items():
            f.write(f"\\newcommand{{\\Claim{k}}}{{{v}}}\n")
        f.write("\\newcommand{\\ClaimsTable}{%\n" + table(findings) + "}\n")
        # Janssen's scalings (the proportionality rows) stand in a table of their own: with them the seed
        # paper's claims ran past the foot of the page even in footnotesize (tests/pipeline/paper_checks.py).
        f.write("\\newcommand{\\ScalingTable}{%\n" + table(scalings) + "}\n")
        f.write("\\newcommand{\\ValidationTable}{%\n" + table(validations) + "}\n")
    with open(snakemake.output.json, "w") as f:
        json.dump({"schema": "claims/1", "verdicts": verdicts}, f, indent=1)


if "snakemake" in globals():
    main(globals()["snakemake"])
