"""Compares the reproduction with the seed paper's claims, point by point, with numbers from the pipeline's
own results. Writes claims.tex: a table (claim, what we measured, verdict) and macros for the text.
Each verdict is decided here by a stated rule, not by hand."""
import json
import math

import h5py
import numpy as np

snakemake = globals()["snakemake"]
study = json.load(open(snakemake.input.study))
by_case = {c["case"]: c for c in study["cases"]}
macros = {}


def val(e):
    v, s = e.get("value"), e.get("std_error")
    return (math.nan if v is None else v), (math.nan if s is None else s)


def read(path, group):
    with h5py.File(path, "r") as f:
        return {k: f[group][k][()] for k in f[group]}, {k: f[group].attrs[k] for k in f[group].attrs}, \
            {k: f["material"].attrs[k] for k in f["material"].attrs}, {k: f["container"].attrs[k] for k in f["container"].attrs}


rows = []
# 1. Periodic box: hydrostatic. Slope of the internal sigma_zz against depth vs rho_p phi g; bottom vs weight/area.
slopes, ratios = [], []
for path in snakemake.input.periodic:
    prof, attrs, mat, cont = read(path, "profile/branch")
    batches, _, _, _ = read(path, "batches")
    d = mat["particle_diameter_m"]
    keep = (prof["depth_m"] > 3 * d) & (prof["z_bottom_m"] > 0.5 * d)
    slope = np.polyfit(prof["depth_m"][keep], prof["sigma_zz_Pa"][keep], 1)[0]
    expected = mat["particle_density_kg_m3"] * attrs["bulk_packing_fraction"] * mat["gravity_m_s2"]
    slopes.append(slope / expected)
    ratios.append(batches["bottom_force_z_N"][-1] / (batches["mass_kg"][-1] * mat["gravity_m_s2"]))
slope_ratio, bottom_ratio = float(np.mean(slopes)), float(np.mean(ratios))
holds = abs(slope_ratio - 1) < 0.05 and abs(bottom_ratio - 1) < 0.01
macros["PeriodicSlopeRatio"] = f"{slope_ratio:.3f}"
macros["PeriodicBottomRatio"] = f"{bottom_ratio:.4f}"
rows.append(("Periodic box: the stress is hydrostatic (Fig.~1)",
             f"internal slope / $\\rho_p\\phi g$ = {slope_ratio:.3f}; bottom force / weight = {bottom_ratio:.4f}",
             "holds" if holds else "does not hold", "slope within 5\\%, bottom within 1\\%"))

# 2. Bottom-gauged and internal profiles agree: pooled Janssen sigma_sat, bottom vs profile, per diameter.
diffs = []
for c in snakemake.params.diameter_cases:
    b, be = val(by_case[c]["bottom"]["janssen"]["saturation_stress_Pa"])
    p, pe = val(by_case[c]["profile"]["janssen"]["saturation_stress_Pa"])
    diffs.append((c, (p - b) / b, abs(p - b) <= 2 * math.hypot(be, pe) if np.isfinite(be + pe) else False))
worst = max(abs(x[1]) for x in diffs)
agree = sum(1 for x in diffs if x[2] or abs(x[1]) < 0.15)
macros["AgreementWorst"] = f"{100 * worst:.0f}"
macros["AgreementCount"] = f"{agree}"
macros["AgreementTotal"] = f"{len(diffs)}"
rows.append(("Bottom-gauged and internal vertical stress agree (Fig.~3)",
             f"$\\sigma_\\mathrm{{sat}}$ from both agree (within 2 s.e. or 15\\%) in {agree} of {len(diffs)} diameters; "
             f"largest difference {100 * worst:.0f}\\%",
             "holds" if agree == len(diffs) else ("partly" if agree > 0 else "does not hold"),
             "every diameter agrees"))

# 3. Hydrostatic region, then exponential saturation: modified model preferred, saturation reached.
preferred = [by_case[c]["bottom"]["preferred"] for c in snakemake.params.all_cylinder_cases]
mod = sum(1 for p in preferred if p != "janssen")
saturated = sum(1 for c in snakemake.params.all_cylinder_cases if by_case[c]["bottom"]["janssen"]["saturated"])
n_cyl = len(preferred)
macros["ModifiedPreferredCount"] = f"{mod}"
macros["SaturatedCount"] = f"{saturated}"
macros["CylinderCases"] = f"{n_cyl}"
rows.append(("Beyond a hydrostatic region the bottom stress saturates exponentially (Figs.~2, 4)",
             f"modified Janssen preferred by AICc in {mod} of {n_cyl} cases; saturated (depth $\\ge 2\\lambda$) in {saturated}",
             "holds" if mod > n_cyl / 2 and saturated > 0 else "partly" if mod > 0 else "does not hold",
             "modified model preferred in most cases and saturation reached"))


# 4 and 5. Trends of sigma_sat with D and with mu.
def trend(relation):
    out = [t for t in study["trends"] if t["relation"] == relation and t["source"] == "bottom"]
    return max(out, key=lambda t: t["fit"]["n_points"])["fit"] if out else None


for relation, claim, name in (
        ("saturation_stress_vs_diameter", "The saturation stress grows with the container diameter (Fig.~5)", "Diameter"),
        ("saturation_stress_vs_inverse_wall_friction", "The saturation stress falls as the friction rises (Fig.~5)",
         "Friction")):
    fit = trend(relation)
    if fit is None:
        rows.append((claim, "no trend could be fitted", "not tested", "slope $>$ 0 at 2 s.e."))
        continue
    slope, se = val(fit["slope"])
    z = slope / se if se and np.isfinite(se) and se > 0 else math.nan
    macros[f"Trend{name}Significance"] = f"{z:.1f}"
    what = "d$\\sigma_\\mathrm{sat}$/d$D$" if name == "Diameter" else "d$\\sigma_\\mathrm{sat}$/d$(1/\\mu)$"
    rows.append((claim, f"{what} = {slope:.3g} $\\pm$ {se:.2g} (bottom data, {fit['n_points']} cases)",
                 "holds" if z > 2 else ("weakly" if slope > 0 else "does not hold"), "slope $>$ 0 at 2 s.e."))

# 6. k decreases with depth to a constant: k_0 > k_inf in the k_wall fits.
dec = []
for c in snakemake.params.all_cylinder_cases:
    sr = by_case[c]["stress_ratio"]["k_wall"]
    k0, _ = val(sr["k_0"])
    kinf, _ = val(sr["k_inf"])
    dec.append(np.isfinite(k0) and np.isfinite(kinf) and k0 > kinf)
macros["KDecreasingCount"] = f"{sum(dec)}"
rows.append(("The Janssen coefficient decreases with depth to a constant (Fig.~6)",
             f"$k_\\mathrm{{wall}}$: fitted $k_0 > k_\\infty$ in {sum(dec)} of {len(dec)} cases",
             "holds" if sum(dec) > len(dec) / 2 else "does not hold", "$k_0 > k_\\infty$ in most cases"))

# 7. Contact forces: the force distribution is the same at every depth beyond the top (stabilised).
fractions = []
for path in snakemake.input.base_profiles:
    with h5py.File(path, "r") as f:
        s = f["statistics"]
        fractions.append([s[k].attrs["fraction_below_mean"] for k in s if k.startswith("interior_band_") and s[k].attrs["count"] > 0])
fr = np.array([x for run in fractions for x in run])
spread = float(fr.max() - fr.min()) if fr.size else math.nan
macros["ForceFractionBelowMean"] = f"{fr.mean():.2f}" if fr.size else "--"
macros["ForceFractionSpread"] = f"{spread:.2f}"
rows.append(("Contact forces are stabilised beyond the hydrostatic region (Fig.~7)",
             f"fraction of interior contacts below the mean force: {fr.mean():.2f}, spread over depth bands {spread:.2f}",
             "holds" if spread < 0.05 else "partly", "spread of the fraction below 0.05"))

# Aliases for the text: the base and deep cases' fitted numbers under profile-independent names.
aliases = {}
for role, case in (("Base", snakemake.params.base_case), ("Deep", snakemake.params.deep_case)):
    letters = by_case[case]["macro_letters"]
    for src, Src in (("bottom", "Bottom"), ("profile", "Profile")):
        for quantity in ("SatStressPM", "LambdaPM", "KPM"):
            aliases[f"{role}{Src}Janssen{quantity}"] = f"\\{Src}Janssen{quantity}Case{letters}"
        aliases[f"{role}{Src}ModHydroDepthPM"] = f"\\{Src}ModHydroDepthPMCase{letters}"
        aliases[f"{role}{Src}Preferred"] = f"\\{Src}PreferredModelCase{letters}"
    for ratio in ("KWall", "KMean", "KRr"):
        aliases[f"{role}{ratio}InfPM"] = f"\\{ratio}InfPMCase{letters}"
        aliases[f"{role}{ratio}ZeroPM"] = f"\\{ratio}ZeroPMCase{letters}"
    aliases[f"{role}CaseName"] = "\\texttt{" + case.replace("_", "\\_") + "}"

with open(snakemake.output[0], "w") as f:
    f.write("% Generated by study/scripts/claims.py from the study's results.\n")
    for k, v in aliases.items():
        f.write(f"\\newcommand{{\\{k}}}{{{v}}}\n")
    for k, v in macros.items():
        f.write(f"\\newcommand{{\\Claim{k}}}{{{v}}}\n")
    f.write("\\newcommand{\\ClaimsTable}{%\n\\begin{tabular}{p{0.28\\textwidth}p{0.36\\textwidth}p{0.09\\textwidth}p{0.17\\textwidth}}\n\\hline\n")
    f.write("claim of the seed paper & this reproduction & verdict & rule \\\\\n\\hline\n")
    for claim, measured, verdict, rule in rows:
        f.write(f"{claim} & {measured} & \\textbf{{{verdict}}} & {rule} \\\\\n")
    f.write("\\hline\n\\end{tabular}}\n")
