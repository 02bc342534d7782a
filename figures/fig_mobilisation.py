"""Wall mobilisation tau_w / (mu_w p_w) against depth (Landry et al. 2003): per slab of the final packing, for
each repeat of each case (janssen-fit's case JSON, analyses.wall; slabs below the excluded top and above the
floor slab). 1 is the Coulomb limit, full mobilisation, which Janssen's k = D/(4 mu_w lambda) assumes. The
legend gives the fraction of wall contacts at the Coulomb limit (mean over repeats).
Left: the diameter series; right: the friction series."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import case_color, case_label, plt, read_json, save

snakemake = globals()["snakemake"]
d = snakemake.params.particle_diameter_m
fig, axes = plt.subplots(1, 2, figsize=(6.4, 3.6), sharey=True)
for ax, series, title in ((axes[0], snakemake.params.diameter_series, "diameters"),
                          (axes[1], snakemake.params.friction_series, "frictions")):
    for k, case in enumerate(series):
        fit = read_json(case["fit"])
        color = case_color(case, k)
        summary = fit["summary"]["wall"]["coulomb_fraction"]
        coulomb = summary["value"]
        # 2 significant digits: 0.0045, not 0.00. Null (no /contacts, or not every repeat gave one) is said, where
        # the label of a case without it was silent about the fraction the caption promises.
        label = case_label(case) + (f"; at Coulomb limit: {coulomb:.2g}" if coulomb is not None else
                                    f"; Coulomb fraction: none ({summary.get('status', 'null')})")
        for r, rep in enumerate(fit["repeats"]):
            w = rep["analyses"]["wall"]
            depth = np.array(w["depth_m"], dtype=float) / d
            mob = np.array([np.nan if m is None else m for m in w["mobilisation"]], dtype=float)
            ax.plot(depth, mob, "o-", ms=2.5, lw=0.7, color=color, alpha=0.8, label=label if r == 0 else None)
    ax.axhline(1.0, color="k", lw=0.8, ls=":")
    ax.set_xlabel(r"depth below the surface $s/d$")
    ax.set_title(title, fontsize=8)
    # Below the panel: inside, it covered the plateau at 0.6-0.8 and the Coulomb line.
    ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
axes[0].set_ylabel(r"mobilisation $\tau_w/(\mu_w p_w)$")
fig.tight_layout()
save(fig, snakemake)
