"""Figs. 2 and 4: bottom stress against fill height for a series of cases (diameters or frictions), with
the pooled Janssen and modified Janssen fits (dashed, dotted) and the hydrostatic line of each case."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import COLORS, mean_sd, model_curve, plt, read_json, read_run, save

snakemake = globals()["snakemake"]
fig, ax = plt.subplots(figsize=(4.2, 3.4))
for k, case in enumerate(snakemake.params.cases):
    runs = [read_run(p) for p in case["runs"]]
    fit = read_json(case["fit"])["pooled"]["fits"]["bottom"]
    d = runs[0]["material"]["particle_diameter_m"]
    h, _ = mean_sd([r["batches"]["fill_height_m"] for r in runs])
    s, s_sd = mean_sd([r["batches"]["bottom_stress_Pa"] for r in runs])
    color = COLORS[k % len(COLORS)]
    ax.errorbar(h / d, s, yerr=s_sd, fmt="o", ms=3.5, color=color, label=case["label"])
    z = np.linspace(0, h.max() * 1.05, 120)
    ax.plot(z / d, model_curve(fit["janssen"], z), "--", color=color, lw=1)
    ax.plot(z / d, model_curve(fit[fit["selection"]["preferred"] if fit["selection"]["preferred"] != "janssen"
                                    else "modified_hydrostatic"], z), ":", color=color, lw=1.2)
ax.plot([], [], "k--", lw=1, label="Janssen fit")
ax.plot([], [], "k:", lw=1.2, label="modified Janssen fit")
ax.set_xlabel("fill height $H/d$")
ax.set_ylabel(r"bottom stress $\sigma_z$ (Pa)")
ax.legend(ncol=1, loc="lower right", framealpha=0.9)
save(fig, snakemake)
