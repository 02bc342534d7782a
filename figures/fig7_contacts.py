"""Fig. 7: contact forces of the base case's final packings. (a) P(f/<f>) in interior depth bands and at the
floor and side wall (log-binned, each normalised by its own mean); (b) mean normal force, (c) coordination
number and packing fraction against depth."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import COLORS, mean_sd, plt, read_run, save

snakemake = globals()["snakemake"]
runs = [read_run(p, q) for p, q in zip(snakemake.input.runs, snakemake.input.profiles)]
d = runs[0]["material"]["particle_diameter_m"]
fig, (ax_p, ax_f, ax_z) = plt.subplots(1, 3, figsize=(7.2, 2.6))
edges = runs[0]["statistics"]["bin_edges"]
centres = np.sqrt(edges[1:] * edges[:-1])
groups = sorted(k for k in runs[0]["statistics"] if k.startswith("interior_band_")) + ["floor", "side_wall"]
for k, name in enumerate(groups):
    pdf, _ = mean_sd([r["statistics"][name]["pdf"] for r in runs])
    keep = pdf > 0
    st = runs[0]["statistics"][name]
    label = name.replace("_", " ")
    if name.startswith("interior"):
        label = f"depth {st['depth_top_m'] / d:.0f}-{st['depth_bottom_m'] / d:.0f} d"
    ax_p.plot(centres[keep], pdf[keep], "o-" if name.startswith("interior") else "s--", ms=2.5, lw=0.8,
              color=COLORS[k % len(COLORS)], label=label)
f = np.linspace(0, 5, 100)
ax_p.plot(f, 3.0 * (1 - 0.75 * np.exp(-f ** 2)) * np.exp(-1.5 * f), "k:", lw=1, label="Mueth et al. 1998")
ax_p.set_yscale("log")
ax_p.set_xlim(0, 5)
ax_p.set_ylim(1e-3, 3)
ax_p.set_xlabel(r"$f/\langle f\rangle$")
ax_p.set_ylabel(r"$P(f/\langle f\rangle)$")
ax_p.legend(fontsize=6)
depth, _ = mean_sd([r["profile"]["branch"]["depth_m"] for r in runs])
keep = depth > 0
fn, fn_sd = mean_sd([r["profile"]["branch"]["mean_normal_force_N"] for r in runs])
ax_f.errorbar(depth[keep] / d, 1e3 * fn[keep], yerr=1e3 * fn_sd[keep], fmt="o", ms=3)
ax_f.set_xlabel("depth $s/d$")
ax_f.set_ylabel(r"mean normal force (mN)")
z, z_sd = mean_sd([r["profile"]["branch"]["coordination"] for r in runs])
phi, _ = mean_sd([r["profile"]["branch"]["packing_fraction"] for r in runs])
ax_z.errorbar(depth[keep] / d, z[keep], yerr=z_sd[keep], fmt="o", ms=3, label="coordination $Z$")
ax_phi = ax_z.twinx()
ax_phi.plot(depth[keep] / d, phi[keep], "s", ms=3, mfc="none", color=COLORS[1], label=r"packing fraction $\phi$")
ax_phi.set_ylabel(r"$\phi$")
ax_z.set_xlabel("depth $s/d$")
ax_z.set_ylabel("$Z$")
fig.tight_layout()
save(fig, snakemake)
