"""Fig. 1: the periodic box. Bottom stress after each batch (against fill height) and the internal slab
stress of the final packing (against depth), with the hydrostatic line rho_p phi g s; error bars are the
standard deviation over the repeats (the paper's Fig. 1); right, the distance from that line in layers."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import mean_sd, plt, read_run, save

snakemake = globals()["snakemake"]
runs = [read_run(p) for p in snakemake.input.runs]
d = runs[0]["material"]["particle_diameter_m"]
rho_p = runs[0]["material"]["particle_density_kg_m3"]
g = runs[0]["material"]["gravity_m_s2"]
phi = np.mean([r["profile"]["branch"]["bulk_packing_fraction"] for r in runs])

# Left: the stresses; right: their distance from the hydrostatic line in units of rho_p phi g d (one particle
# layer's weight), where the three series and the 0.5 % slope deviation the text gives can be told apart (on the
# left they lie on one line).
fig, (ax, ax_r) = plt.subplots(1, 2, figsize=(6.8, 2.8))
layer = rho_p * phi * g * d  # Pa: the weight of one layer of the packing per unit area
h, h_sd = mean_sd([r["batches"]["fill_height_m"] for r in runs])
s, s_sd = mean_sd([r["batches"]["bottom_stress_Pa"] for r in runs])
ax.errorbar(h / d, s, xerr=h_sd / d, yerr=s_sd, fmt="o", ms=4, label="bottom, after each batch")
ax_r.errorbar(h / d, (s - rho_p * phi * g * h) / layer, yerr=s_sd / layer, fmt="o", ms=4)
for assignment, marker in (("branch", "s"), ("centre", "^")):
    depth, _ = mean_sd([r["profile"][assignment]["depth_m"] for r in runs])
    szz, szz_sd = mean_sd([r["profile"][assignment]["sigma_zz_Pa"] for r in runs])
    keep = depth > 0
    ax.errorbar(depth[keep] / d, szz[keep], yerr=szz_sd[keep], fmt=marker, ms=3, mfc="none",
                label=f"internal slabs ({assignment})")
    ax_r.errorbar(depth[keep] / d, (szz[keep] - rho_p * phi * g * depth[keep]) / layer, yerr=szz_sd[keep] / layer,
                  fmt=marker, ms=3, mfc="none")
z = np.linspace(0, max(h.max(), 1e-9), 50)
ax.plot(z / d, rho_p * phi * g * z, "k--", label=rf"$\rho_p \phi g s$, $\phi$ = {phi:.3f}")
ax_r.axhline(0, color="k", ls="--", lw=1)
for a in (ax, ax_r):
    # the paper's symbols: s the depth below the free surface, H the fill height (z is the height above the
    # floor, as in Fig. 10's z/d and in sigma_zz)
    a.set_xlabel("depth $s/d$ or fill height $H/d$")
ax.set_ylabel(r"vertical stress $\sigma_{zz}$ (Pa)")
ax_r.set_ylabel(r"$(\sigma_{zz} - \rho_p \phi g s)\,/\,\rho_p \phi g d$")
ax.legend(fontsize=7)
save(fig, snakemake)
