"""Fig. 5: saturation stress (Janssen fits of the bottom and internal data) against the container diameter
and against the friction coefficient, with the weighted linear trends of janssen-fit study, each drawn over
the range of the cases it was fitted on, and the measured plateau of the bottom stress where a case resolves it.
Error bars: the standard errors the fitter reports."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import plt, read_json, save, value

snakemake = globals()["snakemake"]
study = read_json(snakemake.input.study)
by_case = {c["case"]: c for c in study["cases"]}
d = snakemake.params.particle_diameter_m
fig, (ax_d, ax_mu) = plt.subplots(1, 2, figsize=(6.4, 2.8))
xkey_label = {"diameter_d": lambda v: rf"$D = {v:g}\,d$", "friction": lambda v: rf"$\mu = {v:g}$"}
styles = {"bottom": dict(fmt="o", label="bottom (filling)"), "profile": dict(fmt="s", mfc="none", label="internal profile")}
drawn = set()  # the sources whose trend is drawn: only those get a legend entry (one repeat per case fits none)
no_value = {ax_d: [], ax_mu: []}  # (case, source) without a saturation stress (fit null): named in the panel
for src, style in styles.items():
    for ax, series, xkey in ((ax_d, snakemake.params.diameter_series, "diameter_d"),
                             (ax_mu, snakemake.params.friction_series, "friction")):
        x, y, e = [], [], []
        for case in series:
            janssen = by_case[case["name"]][src]["janssen"]
            v, err = value(janssen["saturation_stress_Pa"])
            if not np.isfinite(v):
                no_value[ax].append(f"{xkey_label[xkey](case[xkey])} ({style['label']})")
            x.append(case[xkey]); y.append(v); e.append(err if np.isfinite(err) else 0.0)
        ax.errorbar(x, y, yerr=e, ms=4, capsize=2, **style)
    for trend in study["trends"]:
        if trend["source"] != src or "slope" not in trend["fit"]:
            continue
        fit = trend["fit"]
        c0, c1 = value(fit["intercept"])[0], value(fit["slope"])[0]
        if not (np.isfinite(c0) and np.isfinite(c1)):
            continue
        used = set(fit.get("cases", []))
        ls = "--" if src == "bottom" else ":"
        if trend["relation"] == "saturation_stress_vs_diameter":
            # study.json's trend is against D in metres: sigma = c0 + c1 D, D = (D/d) d
            xs = [c["diameter_d"] for c in snakemake.params.diameter_series if c["name"] in used]
            if len(xs) >= 2:
                dd = np.linspace(min(xs), max(xs), 50)
                ax_d.plot(dd, c0 + c1 * dd * d, ls, lw=0.9, color="gray")
                drawn.add(src)
        elif trend["relation"] == "saturation_stress_vs_inverse_wall_friction":
            xs = [c["friction"] for c in snakemake.params.friction_series if c["name"] in used]
            if len(xs) >= 2:
                mu = np.linspace(min(xs), max(xs), 50)
                ax_mu.plot(mu, c0 + c1 / mu, ls, lw=0.9, color="gray")
                drawn.add(src)
# The measured plateau of the bottom stress (janssen-fit's summary/saturation_model_free/plateau_stress_Pa, docs/fit.md
# "The measured plateau"), where the case resolves it: the model-free estimate beside Janssen's sigma_sat.
plateau_label = "measured plateau (bottom)"
for ax, series, xkey in ((ax_d, snakemake.params.diameter_series, "diameter_d"),
                         (ax_mu, snakemake.params.friction_series, "friction")):
    x, y, e = [], [], []
    for case in series:
        p = by_case[case["name"]]["summary"]["saturation_model_free"]["plateau_stress_Pa"]
        v, err = value(p)
        if p.get("resolved") and np.isfinite(v):
            x.append(case[xkey]); y.append(v); e.append(err if np.isfinite(err) else 0.0)
    if x:
        ax.errorbar(x, y, yerr=e, fmt="^", ms=4, capsize=2, color="0.35", label=plateau_label if ax is ax_d else None)
        if ax is ax_d:
            plateau_label = None
        elif plateau_label:  # points in the friction panel only: the legend (in the diameter panel) still names them
            ax_d.plot([], [], "^", ms=4, color="0.35", label=plateau_label)
for src, ls, name in (("bottom", "--", "bottom"), ("profile", ":", "internal")):
    if src in drawn:
        ax_d.plot([], [], ls, color="gray", lw=0.9, label=f"linear trend ({name})")
for ax, missing in no_value.items():  # a case whose fit gave no value was a gap in the series without a word
    if missing:
        ax.annotate("no saturation stress (fit without a value):\n" + "\n".join(missing), xy=(0.98, 0.03),
                    xycoords="axes fraction", ha="right", va="bottom", fontsize=5.5, color="0.3")
ax_d.set_xlabel(r"container diameter $D/d$")
ax_mu.set_xlabel(r"friction coefficient $\mu$ (particles and wall)")
ax_d.set_ylabel(r"saturation stress $\sigma_\mathrm{sat}$ (Pa)")
ax_mu.set_ylabel(r"saturation stress $\sigma_\mathrm{sat}$ (Pa)")
ax_d.legend(fontsize=6.5)
fig.tight_layout()
save(fig, snakemake)
