"""Figs. 2 and 4: bottom stress against fill height for a series of cases (diameters or frictions), mean over
the repeats with their standard deviation as error bars, the weight of the grains over the floor area
(the bottom stress if the wall carried nothing: what the bottom stress would be without the Janssen effect),
and the pooled Janssen and modified Janssen fits, drawn only over the fill heights they were fitted on."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import case_color, case_label, has_estimates, mean_sd, model_curve, plt, read_json, read_run, save, \
    weight_per_area

snakemake = globals()["snakemake"]
fig, ax = plt.subplots(figsize=(4.4, 3.5))
for k, case in enumerate(snakemake.params.cases):
    runs = [read_run(p) for p in case["runs"]]
    fit = read_json(case["fit"])["pooled"]["fits"]["bottom"]
    d = runs[0]["material"]["particle_diameter_m"]
    h, _ = mean_sd([r["batches"]["fill_height_m"] for r in runs])
    s, s_sd = mean_sd([r["batches"]["bottom_stress_Pa"] for r in runs])
    w, _ = mean_sd([weight_per_area(r) for r in runs])
    color = case_color(case, k)
    ax.errorbar(h / d, s, yerr=s_sd if len(runs) > 1 else None, fmt="o", ms=3.5, color=color, label=case_label(case),
                zorder=3)
    ax.plot(h / d, w, "-", color=color, lw=0.7, alpha=0.6)
    # The fits cover the measured fill heights only: no curve below the first batch or beyond the last.
    z = np.linspace(h.min(), h.max(), 120)
    if has_estimates(fit.get("janssen", {}), "lambda_m", "weight_density_Pa_m"):
        ax.plot(z / d, model_curve(fit["janssen"], z), "--", color=color, lw=1)
    preferred = fit.get("selection", {}).get("preferred", "janssen")
    modified = preferred if preferred != "janssen" else "modified_hydrostatic"
    if has_estimates(fit.get(modified, {}), "lambda_m", "weight_density_Pa_m", "hydrostatic_depth_m"):
        ax.plot(z / d, model_curve(fit[modified], z), ":", color=color, lw=1.2)
ax.plot([], [], "-", color="0.4", lw=0.7, label="weight / floor area")
ax.plot([], [], "k--", lw=1, label="Janssen fit")
ax.plot([], [], "k:", lw=1.2, label="modified Janssen fit")
ax.set_xlabel(r"fill height $H/d$")
ax.set_ylabel(r"bottom stress $\sigma_z$ (Pa)")
ax.set_xlim(left=0)
ax.set_ylim(bottom=0)
ax.legend(ncol=1, loc="upper left", framealpha=0.9, fontsize=6.5)
save(fig, snakemake)
