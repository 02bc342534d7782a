"""Janssen's model tested on a study's repeat-level fits, for the reproduction record's README
(record_reproduction.py; the rules are documented in docs/reproduction.md, "Janssen's predictions").

Janssen (1895), docs/physics.md §5: with a constant stress ratio k and a fully mobilised wall friction mu_w,
    sigma_sat = rho_b g lambda,   lambda = D / (4 mu_w k).
So at fixed k and mu_w
  (a) sigma_sat is proportional to D: a straight line through the origin;
  (b) lambda is proportional to D (lambda/D constant);
  (c) the k implied by the bottom fit, k_fit = D/(4 mu_w lambda), equals the stress ratio measured at the
      wall, k_wall = sigma_rr/sigma_zz there (both are per-repeat values; their means and standard errors
      come from janssen-fit's case summary, docs/fit.md). Both come from the same fills, so they are compared
      on their difference paired by repeat (summary/paired_differences/k_from_bottom_fit_minus_k_wall_measured,
      docs/fit.md "Paired differences"), whose error carries their correlation; only a case JSON without that
      pair (older) takes the two errors as independent.
Each rule returns one of the three verdicts of claims.py (holds / does not hold / not resolved) and the
numbers it decided on; a verdict of "holds" for (a) and (b) needs a resolved positive slope, so a study that
cannot see the trend cannot confirm the proportionality either. (a) and (b) are judged on every estimate the
study fits a line to, as the paper's scalings table judges them (claims.py rule_proportional_estimates): sigma_sat
of Janssen's fit, of the AICc-preferred model and the measured plateau; lambda of Janssen's fit and of the
preferred model. A constant k puts each of them through the origin, so the prediction holds only where it holds
for every estimate with a line, does not hold where one does not, and is not resolved otherwise.
"""
import math

HOLDS, FAILS, UNRESOLVED = "holds", "does not hold", "not resolved"

# At least two standard errors, and at least the coefficient's `quantile_95` where janssen-fit gives one (Student's
# t: with nu = points - 2 where the scatter of the cases set the error, with the repeats' Welch-Satterthwaite
# degrees of freedom where their errors stand; docs/fit.md "Trends"): the level of the trend claims of claims.py,
# so the record's Janssen verdicts and the paper's claims read at one level, 95 %. (A fixed 2 s.e. called a
# slope resolved at 2.1 s.e. where four cases' scatter gave t(0.975, 2) = 4.30.)
SIGMAS = 2.0


def _quantile(entry):
    """max(SIGMAS, the entry's quantile_95) where it has a finite one, else SIGMAS."""
    q = entry.get("quantile_95") if isinstance(entry, dict) else None
    return max(SIGMAS, q) if isinstance(q, (int, float)) and math.isfinite(q) else SIGMAS


def _value(entry):
    """(value, std_error) of a {"value", "std_error"} entry, None where absent."""
    if not isinstance(entry, dict):
        return None, None
    return entry.get("value"), entry.get("std_error")


def proportional(trend, units=("", "")):
    """Rule (a)/(b) on one weighted straight-line trend y = intercept + slope * D (janssen-fit study, whose
    covariance is already scaled by max(1, chi2/nu)): holds when the slope is positive at q standard
    errors and the intercept is within q standard errors of 0; does not hold when the slope is resolved
    and the intercept is not 0 at q standard errors, or when the slope is resolved negative (q: _quantile, per
    coefficient); not resolved
    with fewer than 3 cases (a line through 2 points has no test of its intercept) or an unresolved slope.
    Returns (verdict, text)."""
    if not trend:
        return UNRESOLVED, "no trend fit"
    fit = trend.get("fit", {})
    slope, slope_se = _value(fit.get("slope"))
    intercept, intercept_se = _value(fit.get("intercept"))
    n = fit.get("n_points") or 0
    if slope is None or intercept is None or slope_se is None or intercept_se is None:
        return UNRESOLVED, "the fit has no uncertainties"
    q_slope, q_intercept = _quantile(fit.get("slope")), _quantile(fit.get("intercept"))
    text = (f"slope {slope:.3g} ± {slope_se:.2g} {units[0]}, intercept {intercept:.3g} ± {intercept_se:.2g} "
            f"{units[1]} ({n} cases)").replace("  ", " ")
    if n < 3:
        return UNRESOLVED, text + "; fewer than 3 cases"
    if slope < -q_slope * slope_se:
        return FAILS, text + "; slope negative"
    if slope <= q_slope * slope_se:
        return UNRESOLVED, text + f"; slope not resolved (within {q_slope:.3g} s.e. of 0)"
    if abs(intercept) > q_intercept * intercept_se:
        return FAILS, text + f"; intercept not 0 at {q_intercept:.3g} s.e."
    return HOLDS, text


PAIRED, INDEPENDENT = "paired by repeat", "errors taken as independent"


def k_agreement(cases):
    """Rule (c): per case, k_fit and k_wall agree when |d| <= t95 * se_d for d = k_fit - k_wall.
    Where the case has the paired difference (janssen-fit's summary/paired_differences/
    k_from_bottom_fit_minus_k_wall_measured: the S of the per-repeat differences) d and se_d are the pair's, t95 its
    t_quantile_95 (1.96 where absent): the repeats of one case give both k, and a fill that packs differently moves
    both, so their positive correlation makes sqrt(se_fit^2 + se_wall^2) too wide, leaning toward "agree". Only
    where the pair is absent (a case JSON older than it) d = k_fit - k_wall with se_d = sqrt(se_fit^2 + se_wall^2)
    and t95 the larger of the two t_quantile_95. A pair that is present but has no error (one repeat, or not
    resolved) gives no test: the fallback is for older files, not for a pair that cannot decide.
    Holds when most cases with a test agree, does not hold when most disagree, not resolved when no case has a
    test, or on a tie; the text says which error each case was judged on.
    cases: [(name, k_fit_summary, k_wall_summary[, paired_summary])] with janssen-fit's repeat summaries (value,
    std_error, t_quantile_95); a missing or None fourth element is an absent pair. Returns (verdict, text,
    per-case rows (name, k_fit, k_wall, agrees, PAIRED or INDEPENDENT))."""
    rows, agree, disagree, how = [], 0, 0, {PAIRED: 0, INDEPENDENT: 0}
    for name, fit, wall, *rest in cases:
        pair = rest[0] if rest else None
        kf, sf = _value(fit)
        kw, sw = _value(wall)
        if isinstance(pair, dict):
            method = PAIRED
            d, sd = _value(pair)
            t95 = pair.get("t_quantile_95") or 1.96
        else:
            method = INDEPENDENT
            d = kf - kw if None not in (kf, kw) else None
            sd = math.hypot(sf, sw) if None not in (sf, sw) else None
            t95 = max((fit or {}).get("t_quantile_95") or 1.96, (wall or {}).get("t_quantile_95") or 1.96)
        if None in (kf, kw, d, sd):
            rows.append((name, kf, kw, None, method))
            continue
        ok = abs(d) <= t95 * sd
        rows.append((name, kf, kw, ok, method))
        agree += ok
        disagree += not ok
        how[method] += 1
    if agree + disagree == 0:
        return UNRESOLVED, "no case has both k with errors", rows
    judged = [f"{m} in {n}" if how[PAIRED] and how[INDEPENDENT] else m for m, n in how.items() if n]
    text = f"k_fit and k_wall agree in {agree} of {agree + disagree} cases ({', '.join(judged)})"
    if agree > disagree:
        return HOLDS, text, rows
    if disagree > agree:
        return FAILS, text, rows
    return UNRESOLVED, text + " (a tie)", rows


def find_trend(study, relation, group, source="bottom"):
    for t in study.get("trends", []):
        if t.get("relation") == relation and t.get("source") == source and str(t.get("group")) == str(group):
            return t
    return None


def diameter_group(study):
    """The wall friction at which the study varies D: the group of its saturation-vs-diameter trend with the
    most cases (the base friction in every profile of study/config.yaml)."""
    trends = [t for t in study.get("trends", []) if t.get("relation") == "saturation_stress_vs_diameter"
              and t.get("source") == "bottom"]
    if not trends:
        return None
    return max(trends, key=lambda t: t.get("fit", {}).get("n_points") or 0).get("group")


# The estimates of (a) and (b): (label, janssen-fit's relation), Janssen's first (docs/fit.md "Trends").
ESTIMATES = {
    "saturation_stress_vs_diameter": (("Janssen", "saturation_stress_vs_diameter"),
                                      ("preferred model", "preferred_saturation_stress_vs_diameter"),
                                      ("measured plateau", "plateau_stress_vs_diameter")),
    "lambda_vs_diameter": (("Janssen", "lambda_vs_diameter"), ("preferred model", "preferred_lambda_vs_diameter")),
}


def proportional_estimates(study, relation, group, units=("", "")):
    """Rule (a) or (b) on each estimate's trend (ESTIMATES[relation]) at the friction `group`: Janssen's is always
    judged (no line: not resolved), the others where the study fitted one (an older study.json, or an estimate not
    resolved in enough cases, has none: left out and named). Holds only where every judged estimate holds, does not
    hold where one does not, else not resolved. Returns (verdict, text)."""
    judged, left_out = [], []
    for i, (label, rel) in enumerate(ESTIMATES[relation]):
        trend = find_trend(study, rel, group)
        if trend is None and i > 0:
            left_out.append(label)
            continue
        judged.append((label,) + proportional(trend, units))
    verdicts = [v for _, v, _ in judged]
    verdict = FAILS if FAILS in verdicts else HOLDS if all(v == HOLDS for v in verdicts) else UNRESOLVED
    if len(judged) == 1:
        text = judged[0][2]
    else:
        text = "; ".join(f"{label}: {t}, {v}" for label, v, t in judged)
    if left_out:
        text += "; no line of the " + " or the ".join(left_out)
    return verdict, text


def verdict_rows(study):
    """The README's table: (prediction, this reproduction, verdict, rule) for (a), (b), (c)."""
    group = diameter_group(study)
    rows = []
    for relation, what, units in (("saturation_stress_vs_diameter", "σ_sat ∝ D", ("Pa/m", "Pa")),
                                  ("lambda_vs_diameter", "λ ∝ D (λ/D constant)", ("", "m"))):
        verdict, text = proportional_estimates(study, relation, group, units)
        estimates = ", ".join(label for label, _ in ESTIMATES[relation])
        rows.append((f"{what} at μ_w = {group} (bottom fits)", text, verdict,
                     f"slope > 0 and intercept 0 at q s.e., q = max({SIGMAS:g}, the fit's 95 % quantile), for each "
                     f"estimate with a line ({estimates}): holds where all hold, does not hold where one does "
                     "not; not resolved with < 3 cases or an unresolved slope"))
    cases = []
    for c in study.get("cases", []):
        ratios = c.get("summary", {}).get("stress_ratios", {})
        if c.get("case", "").startswith("periodic") or not ratios:
            continue
        pair = c.get("summary", {}).get("paired_differences", {}).get("k_from_bottom_fit_minus_k_wall_measured")
        cases.append((c["case"], ratios.get("k_from_bottom_fit"), ratios.get("k_wall_measured"), pair))
    verdict, text, _ = k_agreement(cases)
    rows.append(("λ = D/(4 μ_w k) with the k measured at the wall", text, verdict,
                 "per case \\|k_fit − k_wall\\| within t₉₅ times the error of their difference paired by repeat "
                 "(the two standard errors in quadrature only for a case file without the pair); holds in most cases"))
    return rows


def tabular_to_markdown(tex, header=None):
    """A generated LaTeX tabular (Table 1, study/scripts/table1.py) as a Markdown table: one row per line
    ending in \\\\, cells split on &, the first full row the header (or `header`, which replaces it: a
    multicolumn header row is dropped); rules dropped."""
    import re
    rows = []
    for line in tex.splitlines():
        line = line.strip()
        if not line.endswith("\\\\") or "\\multicolumn" in line:
            continue
        cells = [c.strip() for c in line[:-2].split("&")]
        cells = [re.sub(r"\\ensuremath\{((?:[^{}]|\{[^{}]*\})*)\}", r"$\1$", c).replace("{,}", ",").replace("\\%", "%") for c in cells]
        rows.append("| " + " | ".join(cells) + " |")
    if not rows:
        return []
    if header:
        rows[0] = "| " + " | ".join(header) + " |"
    width = rows[0].count("|") - 1
    return [rows[0], "|" + "---|" * width] + rows[1:]
