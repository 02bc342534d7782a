"""Fig. 3: the bottom-gauged curve (bottom stress against fill height while filling) against the internal
sigma_zz profile of the final packing (against depth), one panel per diameter."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import case_label, mean_sd, plt, read_run, save

snakemake = globals()["snakemake"]
cases = snakemake.params.cases
# At most two panels a row, so that a long diameter series keeps readable labels.
ncols = min(len(cases), 2)
nrows = -(-len(cases) // ncols)
fig, axes = plt.subplots(nrows, ncols, figsize=(3.1 * ncols + 0.4, 2.6 * nrows), sharey=False, squeeze=False)
for ax in axes.flat[len(cases):]:
    ax.axis("off")
for ax, case in zip(axes.flat, cases):
    runs = [read_run(p) for p in case["runs"]]
    d = runs[0]["material"]["particle_diameter_m"]
    h, _ = mean_sd([r["batches"]["fill_height_m"] for r in runs])
    s, s_sd = mean_sd([r["batches"]["bottom_stress_Pa"] for r in runs])
    depth, _ = mean_sd([r["profile"]["branch"]["depth_m"] for r in runs])
    szz, szz_sd = mean_sd([r["profile"]["branch"]["sigma_zz_Pa"] for r in runs])
    keep = depth > 0
    ax.errorbar(h / d, s, yerr=s_sd, fmt="o", ms=3.5, label="bottom (filling)")
    ax.errorbar(depth[keep] / d, szz[keep], yerr=szz_sd[keep], fmt="s", ms=3, mfc="none", label="internal (final)")
    ax.set_title(case_label(case), fontsize=8.5)
    ax.set_xlabel(r"depth $s/d$ or fill height $H/d$")  # z is the height above the floor
for row in axes:
    row[0].set_ylabel(r"vertical stress $\sigma_{zz}$ (Pa)")
axes[0][0].legend()
fig.tight_layout()
save(fig, snakemake)
