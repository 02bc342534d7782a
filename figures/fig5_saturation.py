"""Fig. 5: saturation stress (pooled Janssen fits, bottom and internal data) against the container diameter
and against the friction coefficient, with the weighted linear trends of janssen-fit study."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import plt, read_json, save, value

snakemake = globals()["snakemake"]
study = read_json(snakemake.input.study)
by_case = {c["case"]: c for c in study["cases"]}
d = snakemake.params.particle_diameter_m
fig, (ax_d, ax_mu) = plt.subplots(1, 2, figsize=(6.2, 2.7))
for src, marker in (("bottom", "o"), ("profile", "s")):
    for ax, series, xkey in ((ax_d, snakemake.params.diameter_series, "diameter_d"),
                             (ax_mu, snakemake.params.friction_series, "friction")):
        x, y, e = [], [], []
        for case in series:
            v, err = value(by_case[case["name"]][src]["janssen"]["saturation_stress_Pa"])
            x.append(case[xkey]); y.append(v); e.append(err)
        ax.errorbar(x, y, yerr=e, fmt=marker, ms=4, mfc="none" if src == "profile" else None,
                    label=f"{src} data" if src == "bottom" else "internal profile")
    for trend in study["trends"]:
        if trend["source"] != src:
            continue
        fit = trend["fit"]
        if trend["relation"] == "saturation_stress_vs_diameter":
            dd = np.linspace(0, max(c["diameter_d"] for c in snakemake.params.diameter_series) * 1.1, 50)
            ax_d.plot(dd, value(fit["intercept"])[0] + value(fit["slope"])[0] * dd * d, "--", lw=0.9, color="gray")
        elif trend["relation"] == "saturation_stress_vs_inverse_wall_friction":
            mu = np.linspace(min(c["friction"] for c in snakemake.params.friction_series) * 0.9,
                             max(c["friction"] for c in snakemake.params.friction_series) * 1.1, 50)
            ax_mu.plot(mu, value(fit["intercept"])[0] + value(fit["slope"])[0] / mu, "--", lw=0.9, color="gray")
ax_d.set_xlabel("container diameter $D/d$")
ax_mu.set_xlabel(r"friction coefficient $\mu$ (particles and wall)")
ax_d.set_ylabel(r"saturation stress $\sigma_\mathrm{sat}$ (Pa)")
ax_d.legend()
ax_d.set_xlim(left=0)
fig.tight_layout()
save(fig, snakemake)
