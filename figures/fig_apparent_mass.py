"""Apparent mass against filling mass (Vanel & Clement 1999): M_app = bottom force / g after each batch,
against the mass filled, mean over repeats with its standard error sd/sqrt(n), per case; the screening-mass fit
M_app = M_s (1 - exp(-M_fill / M_s)) of janssen-fit (mean M_s over repeats), and the hydrostatic line
M_app = M_fill. Points above that line are the overshoot janssen-fit reports (docs/fit.md, "Analyses").
Left: the diameter series; right: the friction series. Masses in units of each case's final fill mass, so that
cases of different diameter share the axes."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import case_color, case_label, plt, read_json, save

snakemake = globals()["snakemake"]
fig, axes = plt.subplots(1, 2, figsize=(6.4, 2.9), sharey=True)
for ax, series, title in ((axes[0], snakemake.params.diameter_series, "diameters"),
                          (axes[1], snakemake.params.friction_series, "frictions")):
    for k, case in enumerate(series):
        fit = read_json(case["fit"])
        am = fit["summary"]["apparent_mass"]
        m_final = am["final_fill_mass_kg"]["value"]
        fill = np.array(am["fill_mass_kg"]["value"], dtype=float) / m_final
        ratio = np.array(am["apparent_over_fill_mass"]["value"], dtype=float)
        ratio_se = np.array([np.nan if e is None else e for e in am["apparent_over_fill_mass"]["std_error"]], dtype=float)
        color = case_color(case, k)
        n = fit["summary"]["n_repeats"]
        ms = am["screening_mass_kg"]["value"]
        # Without M_s (the repeats do not all give one: "not resolved", or none does: "no value") the case has no
        # curve; its label says so, where the curve was missing without a word.
        why = "" if ms is not None else f", no $M_s$ ({am['screening_mass_kg'].get('status', 'null')})"
        ax.errorbar(fill, ratio * fill, yerr=ratio_se * fill if n > 1 else None, fmt="o", ms=3.2, color=color,
                    label=f"{case_label(case)} ($n = {n}${why})")
        if ms is not None:
            x = np.linspace(fill.min(), fill.max(), 100)  # the fit covers the batches only
            ax.plot(x, (ms / m_final) * (1 - np.exp(-x / (ms / m_final))), "--", color=color, lw=0.9)
    x = np.linspace(0, 1.05, 10)
    ax.plot(x, x, "k:", lw=1, label=r"$M_\mathrm{app}=M_\mathrm{fill}$")
    ax.set_xlabel(r"filling mass $M_\mathrm{fill}/M_\mathrm{fill}^\mathrm{final}$")
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=6.5, loc="upper left", framealpha=0.9)
axes[0].set_ylabel(r"apparent mass $M_\mathrm{app}/M_\mathrm{fill}^\mathrm{final}$")
fig.tight_layout()
save(fig, snakemake)
