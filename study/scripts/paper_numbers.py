"""Writes numbers.tex: the numbers the paper's Results section quotes about each figure, measured from the
run files and the fits the figures are drawn from (so the text says in numbers what the figure shows).
Every number goes through study/scripts/texnumbers.py, the paper's one formatter; a number that cannot be
measured is written "n/a (reason)", never nan.

Macros (all lengths in particle diameters d, stresses in Pa):
  \\RepeatsNote            what the error bars of the figures are (sd over n repeats, or none for one repeat)
  \\PeriodicPhi            bulk packing fraction of the periodic box
  \\OvershootMax, \\OvershootCase, \\OvershootFill
                          largest bottom stress over the weight per floor area at any batch of a cylinder case
                          (> 1: the floor carries more than the weight, the overshoot) and where it happens
  \\OvershootSentence      the abstract's and the conclusions' one-clause statement of the overshoot's verdicts
                          (cases detected, not resolved); the ratios are the Results' (claims.py)
  \\FinalWeightFractionSmall/Large (+ Case)  final bottom stress / (weight / floor area) of the smallest and
                          largest container of the diameter series (the fraction of the weight the floor carries)
  \\FinalWeightFractionLowMu/HighMu (+ Case) the same at the lowest and the highest friction
  \\BaseFillOverLambda     H/lambda of the base case (bottom Janssen fit): how far its fill reaches saturation
  \\BaseLambdaOf, \\BaseLambdaConclusion  the abstract's and the conclusions' clause on the base case's Janssen
                          length (lambda_clauses): its value, or not resolved
  \\BaseSatOf, \\BaseSatFit, \\DeepSatIs  the abstract's and the Results' clauses on the base and deep cases'
                          Janssen sigma_sat (sat_clauses): its value in Pa, or not resolved
  \\BaseSatAgainstMeasured how far the base case's bottom Janssen sigma_sat lies above (or below) the largest bottom
                          stress measured ("15\\,\\% above"): the fit's saturation against the data's
  \\BottomInternalMedianDiff, \\BottomInternalMaxDiff  median and largest |sigma_int(z) - sigma_bottom(z)| /
                          sigma_bottom(z) over the batches of the diameter series, at matched depth z = fill height
  \\TrendDiameterSlopePM, \\TrendFrictionSlopePM, ... (+ Points)  bottom-data trends of sigma_sat
  \\TrendSentence          the text's sentence on both trends (a slope, or why none was fitted)
  \\TrendKSentence         whether the bottom fit's k changes with D and with mu (Eq. (4) takes it constant)
  \\BaseKWallDeep, \\BaseKWallDeepSd   mean and sd over slabs of k_wall deeper than D (base case), the floor
                          layer left out as janssen-fit leaves it out of k(s) (slab_rules.py)
  \\KWallDeepMin, \\KWallDeepMax        its range over the cylinder cases
  \\KWallDeepAbstract, \\KWallDeepResults  the abstract's and the Results' clauses on both (deep_k_wall_clauses)
  \\BulkCoordination, \\BulkPhi        coordination number (contacts with other particles per particle, the side
                          wall's left out) and packing fraction of the base case's bulk slabs (bulk_structure.py)
  \\WallSlidingFraction, \\FloorSlidingFraction  fraction of side-wall and floor contacts at the Coulomb limit
  \\StrongContactFraction  fraction of particle pairs carrying more than the mean normal force (base case)
  \\DeepSharedBatchesSentence  whether the deep fill's first batches are the base case's, bit for bit (the same
                          seeds and batch size): then the two cases are not independent samples
  \\CylinderCaseCount, \\WeightScreenedCount  cylinder cases, and those whose floor carries less than the
                          weight after the last batch
  \\ContrastRole, \\ContrastCaseLabel  the container fig8 sets beside the base case
  \\StudyDataEpoch         seconds since 1970 of the newest run file: the paper's SOURCE_DATE_EPOCH
"""
import json
import math
import os
import re
import sys

import h5py
import numpy as np

if "snakemake" in globals():
    sys.path.insert(0, globals()["snakemake"].scriptdir)  # study/scripts/texnumbers.py
from texnumbers import (identical_repeats, integer, not_available, plus_minus, rounded, same_in_repeats,  # noqa: E402
                        significant)
from slab_rules import deep_k_wall_slabs  # noqa: E402
from bulk_structure import bulk_coordination_and_phi  # noqa: E402


def read(path):
    with h5py.File(path, "r") as f:
        out = {"path": path, "batches": {k: f["batches"][k][()] for k in f["batches"]},
               "material": dict(f["material"].attrs), "container": dict(f["container"].attrs),
               "profile": {k: f["profile/branch"][k][()] for k in f["profile/branch"]},
               "profile_attrs": dict(f["profile/branch"].attrs)}
        out["contacts"] = {k: f["contacts"][k][()] for k in ("j", "normal_force_N", "sliding")}
    return out


def weight_fraction(run):
    """Bottom stress over the weight per floor area after each batch (1 = the floor carries all the weight)."""
    b = run["batches"]
    g = run["material"]["gravity_m_s2"]
    with np.errstate(invalid="ignore", divide="ignore"):
        return b["bottom_force_z_N"] / (b["mass_kg"] * g)


def repeat_text(summary, digits=3):
    """A janssen-fit repeat summary (docs/fit.md) in words: "v +- e" over several repeats, "v (one repeat)" for
    one (plus_minus alone printed "v (s.e. n/a)" there, as if an error had been lost), "n/a (...)" without a value."""
    value = (summary or {}).get("value")
    if value is None:
        return not_available("no value")
    if (summary.get("n") or 0) < 2:
        return f"{significant(value, digits)} (one repeat)"
    if identical_repeats(summary):
        return same_in_repeats(value, summary["n"], digits)
    return plus_minus(value, summary.get("std_error"))


def overshoot_sentence(detected, cases, unresolved=(), one_repeat=False):
    """The abstract's sentence on the overshoot, one short statement of janssen-fit's repeat-level apparent-mass
    verdicts: `detected` the cases whose overshoot is detected (the 95 % interval of the largest M_app/M_fill above
    1 + tolerance), `unresolved` those where it is not resolved (the interval reaches the line, or one repeat),
    `cases` all cylinder cases, `one_repeat` whether a case has one repeat (then "not resolved" is for want of an
    interval). The numbers (the largest ratios, the line) are stated once, in the Results' apparent-mass section
    (claims.py's \\ClaimOvershootCountsText); the Discussion refers to that section. The same long sentence, with the
    largest ratio, the line and how the ratio is averaged, stood verbatim in the abstract, the Discussion and the
    Conclusions (session 29's referee read)."""
    n = integer(len(cases))
    open_ = ""
    if unresolved:
        why = " (one repeat gives no interval)" if one_repeat else ""
        open_ = (f"; in {integer(len(unresolved))} more the repeats do not resolve whether it did{why}" if detected else
                 f"; in {integer(len(unresolved))} of {n} cylinder cases the repeats do not resolve it{why}")
    if detected:
        return (f"During filling the floor carried more than the weight (an overshoot) in {integer(len(detected))} of "
                f"{n} cylinder cases{open_}.")
    if unresolved:
        return f"No case's overshoot of the floor force above the weight is detected{open_}."
    return "No case showed an overshoot of the floor force above the weight."


def sat_clauses(base, deep, lambda_resolved):
    r"""The text's clauses on the Janssen sigma_sat of the base and deep cases (janssen-fit's repeat summaries
    summary/bottom/janssen, docs/fit.md): "a saturation stress of X Pa" where the repeats give a value, words where
    they do not. Keys: BaseSatOf (the abstract), BaseSatFit (the Results: sigma_sat with the Janssen length, and
    sigma_sat against the largest bottom stress measured), DeepSatIs (the deep fill's). A base case whose sigma_sat was
    not resolved (the ci profile at base_diameter_d 8 and a fill of 18 d) read "a saturation stress of not resolved
    Pa", "sigma_sat = not resolved Pa" and "its sigma_sat lies n/a (...) the largest bottom stress measured"."""
    def has(janssen, key="saturation_stress_Pa"):
        return ((janssen or {}).get(key) or {}).get("value") is not None

    def one(janssen, key="saturation_stress_Pa"):
        return ((janssen or {}).get(key) or {}).get("status") == "one repeat"

    lam = (rf"$\lambda={{}}${janssen_value('Base', 'Lambda', '$d$', one(base, 'lambda_m'))}, so that its fill reaches "
           r"\BaseFillOverLambda{} Janssen lengths" if lambda_resolved else "a Janssen length that the data do not resolve")
    if has(base):
        sat = rf"$\sigma_\mathrm{{sat}}={{}}${janssen_value('Base', 'SatStress', 'Pa', one(base))}"
        against = r"$\sigma_\mathrm{sat}$ lies \BaseSatAgainstMeasured{} the largest bottom stress measured in the case"
        fit = f"{sat} and {lam}, and that {against}" if lambda_resolved else f"{sat} and {lam}; its {against}"
        of = f"a saturation stress of {janssen_value('Base', 'SatStress', 'Pa', one(base))}"
    else:
        fit = (r"a $\sigma_\mathrm{sat}$ that the data do not resolve" if lambda_resolved
               else r"a $\sigma_\mathrm{sat}$ and a Janssen length that the data do not resolve")
        if lambda_resolved:
            fit += f" and {lam}"
        if has(base, "max_measured_stress_Pa"):
            fit += f"; the largest bottom stress measured in the case is {repeat_text(base['max_measured_stress_Pa'], 4)}~Pa"
        of = "a saturation stress that the data do not resolve"
    deep_is = (rf"$\sigma_\mathrm{{sat}}={{}}${janssen_value('Deep', 'SatStress', 'Pa', one(deep))}" if has(deep)
               else r"a $\sigma_\mathrm{sat}$ that the data do not resolve")
    return {"BaseSatOf": of, "BaseSatFit": fit, "DeepSatIs": deep_is}


def janssen_value(role, quantity, unit, one):
    r"""A Janssen fit's value with its unit in the text, from janssen-fit's macros (aliased by claims.py): "v +- e"
    with the unit after it, or with one repeat the bare value, the unit, then "(one repeat)" (the PM macro ends in
    "(one repeat)", which put the unit after the bracket: "1840 (one repeat) Pa", "68.6 (one repeat) d")."""
    if one:
        return rf"\{role}BottomJanssen{quantity}{{}}~{unit} (one repeat)"
    return rf"\{role}BottomJanssen{quantity}PM{{}}~{unit}"


def lambda_clauses(resolved, one=False):
    r"""The text's clauses on the base case's bottom Janssen length: with a resolved lambda its value and how many
    Janssen lengths the fill reaches, without one (its repeats' interval reaches zero, docs/fit.md) a Janssen
    length that the data do not resolve; `one`: a single repeat (a value, no error). The ci record's abstract read
    "the fill reaches only n/a (no Janssen length) Janssen lengths) and a Janssen length of not resolved d"."""
    if resolved:
        lam = janssen_value("Base", "Lambda", "$d$", one)
        return {"BaseLambdaOf": f"a Janssen length of {lam}",
                "BaseLambdaConclusion": (rf"$\lambda={{}}${lam} in the base case, whose fill "
                                         r"reaches \BaseFillOverLambda{} Janssen lengths")}
    return {"BaseLambdaOf": "a Janssen length that the data do not resolve",
            "BaseLambdaConclusion": "in the base case a Janssen length that the data do not resolve"}


TREND_CLAUSES = {  # relation -> (what the slope is against, its unit in the paper)
    "saturation_stress_vs_diameter": ("against the diameter", "Pa per $d$"),
    "saturation_stress_vs_inverse_wall_friction": ("against the inverse friction", "Pa"),
}


def trend_clause(relation, fit, particle_diameter_m, repeats):
    """One clause of the text on the bottom data's sigma_sat trend (Fig. 5): its slope where janssen-fit fitted
    one (`fit`: the study.json trend's fit, SI: the slope against D is per metre), else why there is none. The
    trends are weighted by the repeats' standard errors, so one repeat per case gives none: the text said
    "a slope of n/a (fewer than two cases) Pa per d (n/a (fewer than two cases) cases)" with two cases there."""
    against, unit = TREND_CLAUSES[relation]
    if fit is None:
        why = ("one repeat per case gives no standard errors to weight it" if repeats < 2 else
               "fewer than two cases with repeat-level standard errors")
        return f"{against} no trend is fitted ({why})"
    per = particle_diameter_m if relation.endswith("_vs_diameter") else 1.0
    slope = fit["slope"]
    value = math.nan if slope.get("value") is None else float(slope["value"]) * per
    error = None if slope.get("std_error") is None else float(slope["std_error"]) * per
    return (f"{against} the bottom data give a slope of {plus_minus(value, error)}~{unit} "
            f"({integer(fit['n_points'])} cases)")


def k_trend_sentence(diameter_fit, friction_fit, particle_diameter_m):
    """The text's sentence on whether the bottom fit's k = D/(4 mu_w lambda), which Eq. (4) takes as a constant,
    changes across the cases (study.json trends janssen_k_vs_diameter, against D in m, and
    janssen_k_vs_wall_friction, against mu_w; docs/fit.md: Janssen's slope 0). The text read the sigma_sat
    slopes against D and 1/mu "as Eq. (4) predicts for a constant k" and never said that its own Table 10 gives k
    slopes far from zero (the paper record: 0.0059 +- 0.0012 per d, -0.621 +- 0.037). A slope "changes" k where
    its 95 % interval (the fit's quantile_95 times its standard error) excludes zero."""
    clauses, changes = [], []
    for against, fit, unit, per in (("the diameter", diameter_fit, "per $d$", particle_diameter_m),
                                    ("the friction", friction_fit, "per unit of $\\mu$", 1.0)):
        slope = (fit or {}).get("slope") or {}
        value, error, q = slope.get("value"), slope.get("std_error"), slope.get("quantile_95")
        if value is None or error is None or q is None:
            clauses.append(f"against {against} no trend of it is fitted")
            continue
        value, error = float(value) * per, float(error) * per
        if abs(value) > float(q) * error:
            changes.append(against)
            clauses.append(f"changes with {against} (slope {plus_minus(value, error)}~{unit}, its 95\\,\\% "
                           f"interval clear of zero)")
        else:
            clauses.append(f"does not change with {against} within its 95\\,\\% interval (slope "
                           f"{plus_minus(value, error)}~{unit})")
    text = "The bottom fit's $k$, a constant in Eq.~\\eqref{eq:janssen}, " + " and ".join(clauses)
    if changes:
        # The sign of a sigma_sat slope is judged (Table 5), and apart from it its intercept (rule_proportional,
        # claims.py); the slope's size, D/(4 mu_w k) or gamma/(4 mu_w k), assumes the constant k these slopes deny.
        text += (f": the trend of $\\sigma_\\mathrm{{sat}}$ against {' and against '.join(changes)} is not that of a "
                 f"constant $k$: the claims judge its sign (Table~\\ref{{tab:claims}}), and apart from it whether the "
                 f"line passes through the origin (Table~\\ref{{tab:scalings}}; the lines in Table~\\ref{{tab:trends}})")
    return text + "."


def sat_against_measured(janssen):
    """How far the Janssen fit's sigma_sat lies from the largest bottom stress measured, both means over the
    repeats (janssen-fit's bottom/janssen summary: saturation_stress_Pa, max_measured_stress_Pa), as "15\\,\\%
    above" or "3\\,\\% below". The text gave the base case's sigma_sat (1210 Pa) and "its fill reaches 3.0 Janssen
    lengths", where Janssen's law puts the floor within 5 % of sigma_sat, without saying that the floor never
    carried more than 1050 Pa: the fit's sigma_sat is 15 % above what the data saturate at."""
    def value(key):
        v = ((janssen or {}).get(key) or {}).get("value")
        return math.nan if v is None else float(v)
    sat, top = value("saturation_stress_Pa"), value("max_measured_stress_Pa")
    if not (np.isfinite(sat) and np.isfinite(top) and top > 0):
        return not_available("no Janssen fit or no measured stress")
    gap = 100.0 * (sat / top - 1.0)
    return f"{significant(abs(gap), 2)}\\,\\% {'above' if gap >= 0 else 'below'}"


def slab_mean_and_sd(values):
    """The text of the mean and of the sample standard deviation (n - 1 in the denominator: the slabs are a
    sample of the column's k_wall) of a quantity over slabs (Fig. 6's deep k_wall): the sd to two significant
    digits and the mean to the sd's last digit, as every value +- error in the paper ("0.660 +- 0.052", not
    "0.66 +- 0.052"); the mean alone to two significant digits where there is no sd."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return not_available("no slab deeper than D"), not_available("fewer than two slabs")
    if values.size == 1:
        return significant(values.mean(), 2), not_available("fewer than two slabs")
    sd = values.std(ddof=1)
    if not sd > 0.0:
        return significant(values.mean(), 2), significant(sd, 2)
    return rounded(values.mean(), sd)


def deep_k_wall_clauses(base_values, cases):
    r"""The abstract's and the Results' clauses on k_wall deeper than one container diameter D: `base_values` the
    base case's k_wall in those slabs (all repeats), `cases` (name, values) per cylinder case. The base case's mean
    +- sd over slabs in math where both are numbers (slab_mean_and_sd), the mean alone for one slab; the range of
    the cases' means over two or more cases, the one case's mean for one. The text set
    "$\BaseKWallDeep\pm\BaseKWallDeepSd$" whatever they were ("n/a (fewer than two slabs)" in math) and "between
    \KWallDeepMin{} and \KWallDeepMax{}" over one case or none."""
    deep = [(name, float(np.mean(v))) for name, v in cases if len(v)]
    if not deep:
        text = "no case has a slab deeper than one container diameter, so that $k_\\mathrm{wall}$ there is not measured"
        return {"KWallDeepAbstract": text, "KWallDeepResults": text[:1].upper() + text[1:]}
    if len(deep) == 1:
        name = "\\texttt{" + deep[0][0].replace("_", "\\_") + "}"
        across = f"{significant(deep[0][1], 2)} in the only case with slabs that deep ({name})"
    else:
        means = [m for _, m in deep]
        across = f"between {significant(min(means), 2)} and {significant(max(means), 2)} across cases"
    mean, sd = slab_mean_and_sd(base_values)
    n = len(base_values)
    base = ("the base case has no slab that deep" if n == 0 else f"{mean} (one slab) in the base case" if n == 1
            else f"${mean}\\pm{sd}$ (mean and sd over slabs) in the base case")
    return {"KWallDeepAbstract": f"deeper than one container diameter $k_\\mathrm{{wall}}$ averages {across}",
            "KWallDeepResults": (f"Deeper than one container diameter $D$, $k_\\mathrm{{wall}}$ averages {base}, and "
                                 f"{across}" if n else
                                 f"Deeper than one container diameter $D$, {base}; $k_\\mathrm{{wall}}$ averages {across}")}


def trend_sentence(diameter_clause, friction_clause):
    text = f"{diameter_clause}; {friction_clause}."
    return text[0].upper() + text[1:]

def shared_leading_batches(base_stresses, deep_stresses):
    """How many leading batches the deep fill shares, bit for bit, with the base case in every repeat: the lists
    hold each repeat's bottom stresses after each batch, repeat by repeat in the same seed order. The deep fill
    uses the base case's seeds, so where its batches are as large its first fills are the base case's own (the
    paper record: nine of sixteen batches; the quick profile's batches differ in size and share none)."""
    if not base_stresses or len(base_stresses) != len(deep_stresses):
        return 0
    shared = min(min(len(a), len(b)) for a, b in zip(base_stresses, deep_stresses))
    for a, b in zip(base_stresses, deep_stresses):
        k = 0
        while k < min(len(a), len(b)) and a[k] == b[k]:
            k += 1
        shared = min(shared, k)
    return shared


def deep_shared_sentence(shared, base_batches):
    """The methods' sentence on whether the deep fill is a sample of its own."""
    if shared == 0:
        return "The deep fill's batches are not the base case's, so the two cases are separate fills."
    if shared >= base_batches:
        return ("The deep fill uses the base case's seeds and batches: its first batches are, bit for bit, the base "
                "case's whole fill, which it continues, so the two cases are not independent samples.")
    first = "first batch is" if shared == 1 else f"first {shared} batches are"
    return (f"The deep fill uses the base case's seeds: its {first}, bit for bit, the base case's, "
            "so the two cases are not independent samples.")


def main(snakemake):
    P = snakemake.params
    study = json.load(open(snakemake.input.study))
    by_case = {c["case"]: c for c in study["cases"]}
    macros = {}

    runs = {c["name"]: [read(p) for p in c["runs"]] for c in P.cylinder_cases + [P.periodic_case]}
    d = runs[P.base_case["name"]][0]["material"]["particle_diameter_m"]
    label = {c["name"]: rf"$D = {c['diameter_d']:g}\,d$, $\mu = {c['friction']:g}$" + (", deep fill" if c["kind"] == "deep" else "")
             for c in P.cylinder_cases}

    # Error bars.
    n = P.repeats
    macros["RepeatsNote"] = (f"Error bars: standard deviation over the {n} repeats of a case." if n > 1 else
                             "One repeat per case in this profile: no error bars.")

    # Fig. 1: periodic box.
    macros["PeriodicPhi"] = significant(np.mean([r["profile_attrs"]["bulk_packing_fraction"] for r in runs[P.periodic_case["name"]]]), 3)

    # Figs. 2 and 4: the fraction of the weight on the floor, and its overshoot above 1.
    best = (-math.inf, None, None)
    for c in P.cylinder_cases:
        for r in runs[c["name"]]:
            wf = weight_fraction(r)
            k = int(np.nanargmax(wf))
            if wf[k] > best[0]:
                best = (float(wf[k]), c["name"], float(r["batches"]["fill_height_m"][k] / d))
    macros["OvershootMax"] = significant(best[0], 3)
    macros["OvershootCase"] = label.get(best[1], not_available("no cylinder case"))
    macros["OvershootFill"] = significant(best[2], 2) if best[2] is not None else not_available("no cylinder case")
    # The sentence the abstract uses: an overshoot is stated only where the data show one. Where
    # janssen-fit's repeat-level apparent-mass analysis is in study.json (summary/apparent_mass: the overshoot
    # detected, not detected or not resolved by the 95 % interval of the per-repeat largest M_app/M_fill), its
    # verdict and numbers decide; otherwise the largest single-batch ratio above.
    detected, unresolved, repeat_level = [], [], []
    for c in P.cylinder_cases:
        am = by_case.get(c["name"], {}).get("summary", {}).get("apparent_mass")
        if am and isinstance(am.get("max_apparent_over_fill_mass"), dict):
            repeat_level.append((c["name"], am["max_apparent_over_fill_mass"]))
            if am.get("overshoot") == "detected":
                detected.append(c["name"])
            elif am.get("overshoot") == "not resolved":
                unresolved.append(c["name"])
    if repeat_level:
        one = any((summary.get("n") or 0) < 2 for _, summary in repeat_level)
        macros["OvershootSentence"] = overshoot_sentence(detected, P.cylinder_cases, unresolved, one)
    elif best[1] is None:
        macros["OvershootSentence"] = "No cylinder case was run."
    elif best[0] > 1.0:
        macros["OvershootSentence"] = (f"During filling the floor carried up to {significant(best[0], 3)} times the weight "
                                       f"({label[best[1]]}), an overshoot above the weight.")
    else:
        macros["OvershootSentence"] = (f"At no batch did the floor carry more than the weight "
                                       f"(largest ratio {significant(best[0], 3)}).")


    def final_fraction(name):
        return float(np.mean([weight_fraction(r)[-1] for r in runs[name]]))


    deep = next((c for c in P.cylinder_cases if c["kind"] == "deep"), None)
    if deep is not None:
        base_runs = runs[P.base_case["name"]]
        shared = shared_leading_batches([list(r["batches"]["bottom_stress_Pa"]) for r in base_runs],
                                        [list(r["batches"]["bottom_stress_Pa"]) for r in runs[deep["name"]]])
        macros["DeepSharedBatchesSentence"] = deep_shared_sentence(
            shared, min(len(r["batches"]["bottom_stress_Pa"]) for r in base_runs))
    else:
        macros["DeepSharedBatchesSentence"] = ""
    macros["CylinderCaseCount"] = integer(len(P.cylinder_cases))
    macros["WeightScreenedCount"] = integer(sum(1 for c in P.cylinder_cases if final_fraction(c["name"]) < 1.0))

    for role, series, key in (("Small", P.diameter_series, 0), ("Large", P.diameter_series, -1),
                              ("LowMu", P.friction_series, 0), ("HighMu", P.friction_series, -1)):
        if series:
            c = series[key]
            macros[f"FinalWeightFraction{role}"] = significant(final_fraction(c["name"]), 2)
            macros[f"FinalWeightFraction{role}Case"] = label[c["name"]]
        else:
            macros[f"FinalWeightFraction{role}"] = not_available("empty series")
            macros[f"FinalWeightFraction{role}Case"] = not_available("empty series")


    def estimate(e):
        e = e or {}
        v, s = e.get("value"), e.get("std_error")
        return (math.nan if v is None else float(v)), (math.nan if s is None else float(s))


    base = by_case[P.base_case["name"]]
    lam, _ = estimate(base["bottom"]["janssen"].get("lambda_m"))
    h_base = np.mean([r["batches"]["fill_height_m"][-1] for r in runs[P.base_case["name"]]])
    macros["BaseFillOverLambda"] = significant(h_base / lam, 2) if np.isfinite(lam) and lam > 0 else \
        not_available("no Janssen length")
    macros.update(lambda_clauses(bool(np.isfinite(lam) and lam > 0),
                                 (base["summary"]["bottom"]["janssen"].get("lambda_m") or {}).get("status") == "one repeat"))
    # the repeat summary: the top-level bottom/janssen entry has no max_measured_stress_Pa (it printed n/a)
    macros["BaseSatAgainstMeasured"] = sat_against_measured(base["summary"]["bottom"]["janssen"])
    deep_names = [c["name"] for c in P.cylinder_cases if c["kind"] == "deep"]
    deep_janssen = by_case[deep_names[0]]["summary"]["bottom"]["janssen"] if deep_names else None
    macros.update(sat_clauses(base["summary"]["bottom"]["janssen"], deep_janssen, bool(np.isfinite(lam) and lam > 0)))

    # Fig. 3: bottom and internal stress at matched depth (the internal profile interpolated at each batch's fill).
    diffs = []
    for c in P.diameter_series:
        for r in runs[c["name"]]:
            prof = r["profile"]
            order = np.argsort(prof["depth_m"])
            s_prof, sig_prof = prof["depth_m"][order], prof["sigma_zz_Pa"][order]
            for h, sb in zip(r["batches"]["fill_height_m"], r["batches"]["bottom_stress_Pa"]):
                if s_prof[0] <= h <= s_prof[-1] and sb > 0:
                    diffs.append(abs(np.interp(h, s_prof, sig_prof) - sb) / sb)
    if diffs:
        macros["BottomInternalMedianDiff"] = significant(100 * float(np.median(diffs)), 2)
        macros["BottomInternalMaxDiff"] = significant(100 * float(np.max(diffs)), 2)
    else:
        macros["BottomInternalMedianDiff"] = macros["BottomInternalMaxDiff"] = not_available("no batch within the profile")
    macros["BottomInternalPoints"] = integer(len(diffs))

    # Fig. 5: the trends of the bottom sigma_sat (the group with the most cases).
    clauses = {}
    for relation, name in (("saturation_stress_vs_diameter", "Diameter"), ("saturation_stress_vs_inverse_wall_friction", "Friction")):
        trends = [t for t in study.get("trends", []) if t["relation"] == relation and t["source"] == "bottom" and "slope" in t["fit"]]
        t = max(trends, key=lambda t: t["fit"]["n_points"])["fit"] if trends else None
        clauses[name] = trend_clause(relation, t, d, P.repeats)
        if t is not None:
            # study.json is SI (D in m); the paper's length unit is d, so the slope against D is in Pa per d.
            per_d = d if name == "Diameter" else 1.0
            macros[f"Trend{name}SlopePM"] = plus_minus(*(x * per_d for x in estimate(t["slope"])))
            macros[f"Trend{name}InterceptPM"] = plus_minus(*estimate(t["intercept"]))
            macros[f"Trend{name}Points"] = integer(t["n_points"])
        else:
            for q in ("SlopePM", "InterceptPM", "Points"):
                macros[f"Trend{name}{q}"] = not_available("no trend fitted")
    macros["TrendSentence"] = trend_sentence(clauses["Diameter"], clauses["Friction"])

    def bottom_trend(relation):
        trends = [t for t in study.get("trends", []) if t["relation"] == relation and t["source"] == "bottom"]
        return max(trends, key=lambda t: t["fit"].get("n_points", 0))["fit"] if trends else None

    macros["TrendKSentence"] = k_trend_sentence(bottom_trend("janssen_k_vs_diameter"),
                                                bottom_trend("janssen_k_vs_wall_friction"), d)


    # The scaling collapse of janssen-fit study (sigma_zz/(rho_b g D) against s/D across diameters at one mu_w):
    # the group with the most diameters.
    groups = [g for g in study.get("scaling_collapse", []) if isinstance(g, dict) and g.get("cases")]
    if groups:
        g = max(groups, key=lambda g: len(g["cases"]))
        macros["CollapseMaxSpread"] = significant(100 * g["max_relative_spread"], 2) if g.get("max_relative_spread") is not None \
            else not_available("no common depth range")
        macros["CollapseMeanSpread"] = significant(100 * g["mean_relative_spread"], 2) if g.get("mean_relative_spread") is not None \
            else not_available("no common depth range")
        macros["CollapseCases"] = integer(len(g["cases"]))
        macros["CollapseFriction"] = f"{g.get('wall_friction', math.nan):g}"
    else:
        for k in ("CollapseMaxSpread", "CollapseMeanSpread", "CollapseCases", "CollapseFriction"):
            macros[k] = not_available("fewer than two diameters at one friction")

    # Fig. 6: k_wall deeper than one diameter (the Janssen picture's constant k), per case, on the slabs the
    # fitter fits: the floor layer left out as janssen-fit does (slab_rules.py).
    def deep_k_wall(name):
        values = []
        for r in runs[name]:
            prof = r["profile"]
            D = r["container"].get("diameter_m", math.nan)
            values.extend(prof["k_wall"][deep_k_wall_slabs(prof, D, d)])
        return np.array(values)


    macros["BaseKWallDeep"], macros["BaseKWallDeepSd"] = slab_mean_and_sd(deep_k_wall(P.base_case["name"]))
    per_case = [(c["name"], deep_k_wall(c["name"])) for c in P.cylinder_cases]
    macros.update(deep_k_wall_clauses(deep_k_wall(P.base_case["name"]), per_case))
    means = [m.mean() for _, m in per_case if m.size]
    macros["KWallDeepMin"] = significant(min(means), 2) if means else not_available("no slab deeper than D")
    macros["KWallDeepMax"] = significant(max(means), 2) if means else not_available("no slab deeper than D")

    # Fig. 7: bulk structure and the mobilisation of the wall and floor contacts (base case).
    zs, phis, wall_sliding, floor_sliding, strong = [], [], [], [], []
    for r in runs[P.base_case["name"]]:
        prof = r["profile"]
        surface = r["profile_attrs"]["surface_height_m"]
        z_bulk, phi_bulk = bulk_coordination_and_phi(prof, surface, d, r["path"])
        zs.extend(z_bulk)
        phis.extend(phi_bulk)
        c = r["contacts"]
        wall_sliding.extend(c["sliding"][c["j"] == -2])
        floor_sliding.extend(c["sliding"][c["j"] == -1])
        pair_f = c["normal_force_N"][c["j"] >= 0]
        strong.extend(pair_f > pair_f.mean())
    for key, data, digits in (("BulkCoordination", zs, 3), ("BulkPhi", phis, 3), ("WallSlidingFraction", wall_sliding, 2),
                              ("FloorSlidingFraction", floor_sliding, 2), ("StrongContactFraction", strong, 2)):
        macros[key] = significant(float(np.mean(data)), digits) if len(data) else not_available("no such contacts or slabs")

    # Fig. 8.
    macros["ContrastRole"] = P.contrast_role or not_available("one diameter only")
    macros["ContrastCaseLabel"] = label[P.contrast_case["name"]] if P.contrast_case else not_available("one diameter only")

    # The date of the data: the newest run file. The paper's build takes it as SOURCE_DATE_EPOCH, so that a rebuild
    # from the same results gives the same PDF, whatever day it is.
    epoch = int(max(os.path.getmtime(p) for c in P.cylinder_cases + [P.periodic_case] for p in c["runs"]))
    macros["StudyDataEpoch"] = str(epoch)

    NON_FINITE = re.compile(r"(?<![A-Za-z\\])(nan|inf|infinity)(?![A-Za-z])", re.IGNORECASE)
    bad = [k for k, v in macros.items() if NON_FINITE.search(v)]
    if bad:
        raise SystemExit(f"numbers.tex: {bad} would print nan or inf")
    with open(snakemake.output.tex, "w") as f:
        f.write("% Generated by study/scripts/paper_numbers.py from the run files and study.json.\n")
        for k, v in macros.items():
            f.write(f"\\newcommand{{\\{k}}}{{{v}}}\n")
    with open(snakemake.output.epoch, "w") as f:
        f.write(f"{epoch}\n")


if "snakemake" in globals():
    main(globals()["snakemake"])
