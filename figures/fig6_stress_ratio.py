"""Fig. 6: the Janssen ratios k_mean, k_rr and k_wall against depth (final packings, profiles recomputed by
`dem profile`, branch-assigned slabs, mean over repeats) with the fitted asymptotic decrease k(s) = k_inf + (k_0 - k_inf) exp(-s/ell);
top row the diameter series, bottom row the friction series."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import COLORS, mean_sd, plt, read_json, read_run, save, stress_ratio_curve

snakemake = globals()["snakemake"]
ratios = ("k_mean", "k_rr", "k_wall")
labels = {"k_mean": r"$k_\mathrm{mean} = \sigma_h/\sigma_{zz}$", "k_rr": r"$k_{rr} = \sigma_{rr}/\sigma_{zz}$",
          "k_wall": r"$k_\mathrm{wall} = p_w/\sigma_{zz}$"}
rows = (snakemake.params.diameter_series, snakemake.params.friction_series)
fig, axes = plt.subplots(2, 3, figsize=(7.0, 4.6), sharex=True, sharey=True)
for row, series in zip(axes, rows):
    for k, case in enumerate(series):
        runs = [read_run(p, q) for p, q in zip(case["runs"], case["profiles"])]
        fits = read_json(case["fit"])["pooled"]["fits"]["stress_ratio"]
        d = runs[0]["material"]["particle_diameter_m"]
        depth, _ = mean_sd([r["profile"]["branch"]["depth_m"] for r in runs])
        for ax, ratio in zip(row, ratios):
            kv, _ = mean_sd([r["profile"]["branch"][ratio] for r in runs])
            keep = (depth > 0) & np.isfinite(kv)
            color = COLORS[k % len(COLORS)]
            ax.plot(depth[keep] / d, kv[keep], "o", ms=2.5, color=color, label=case["label"])
            s = np.linspace(0, depth[keep].max() if keep.any() else 1, 100)
            ax.plot(s / d, stress_ratio_curve(fits[ratio], s), "-", lw=0.9, color=color)
for ax, ratio in zip(axes[0], ratios):
    ax.set_title(labels[ratio], fontsize=8.5)
for ax in axes[1]:
    ax.set_xlabel("depth $s/d$")
for ax in axes[:, 0]:
    ax.set_ylabel("stress ratio $k$")
    ax.legend(fontsize=6.5)
axes[0, 0].set_ylim(0, 2.0)
fig.tight_layout()
save(fig, snakemake)
