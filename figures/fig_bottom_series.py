"""Figs. 2 and 4: bottom stress against fill height for a series of cases (diameters or frictions), mean over
the repeats with their standard deviation as error bars, the weight of the grains over the floor area
(the bottom stress if the wall carried nothing: what the bottom stress would be without the Janssen effect),
and the pooled Janssen and modified Janssen fits, drawn only over the fill heights they were fitted on.

The stress axis ends a little above the measured points and the fits: the weight lines leave the figure at its
top once the wall carries a part of the weight (they rise to 5-6 times the saturated stress in the paper
profile, which squeezed the measured curves, the figure's subject, into the bottom fifth). The cases' legend lies
above the axes, where it hides no point, and names only the parameter that varies within the series."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import case_color, has_estimates, mean_sd, model_curve, plt, read_json, read_run, row_major, save, \
    weight_per_area

snakemake = globals()["snakemake"]
cases = snakemake.params.cases


def series_labels(cases):
    """Legend labels naming what varies within the series, and the legend's title naming what is fixed."""
    diameters = {c["diameter_d"] for c in cases}
    frictions = {c["friction"] for c in cases}
    deep = lambda c: ", deep fill" if c.get("kind") == "deep" else ""  # noqa: E731
    if len(frictions) == 1:
        labels = [rf"$D = {c['diameter_d']:g}\,d${deep(c)}" for c in cases]
        return labels, rf"$\mu = {next(iter(frictions)):g}$"
    if len(diameters) == 1:
        labels = [rf"$\mu = {c['friction']:g}${deep(c)}" for c in cases]
        return labels, rf"$D = {next(iter(diameters)):g}\,d$"
    return [rf"$D = {c['diameter_d']:g}\,d$, $\mu = {c['friction']:g}${deep(c)}" for c in cases], None


labels, title = series_labels(cases)
fig, ax = plt.subplots(figsize=(4.4, 3.6))
top = 0.0  # the largest measured point (mean + sd) or fitted value drawn
weight_lines = []  # (H/d, weight per area, colour), drawn once the axis' top is known
for k, case in enumerate(cases):
    runs = [read_run(p) for p in case["runs"]]
    fit = read_json(case["fit"])["pooled"]["fits"]["bottom"]
    d = runs[0]["material"]["particle_diameter_m"]
    h, _ = mean_sd([r["batches"]["fill_height_m"] for r in runs])
    s, s_sd = mean_sd([r["batches"]["bottom_stress_Pa"] for r in runs])
    w, _ = mean_sd([weight_per_area(r) for r in runs])
    color = case_color(case, k)
    ax.errorbar(h / d, s, yerr=s_sd if len(runs) > 1 else None, fmt="o", ms=3.5, color=color, label=labels[k],
                zorder=3)
    top = max(top, np.nanmax(s + s_sd))
    weight_lines.append((h / d, w, color))
    # The fits cover the measured fill heights only: no curve below the first batch or beyond the last.
    z = np.linspace(h.min(), h.max(), 120)
    missing = []
    if has_estimates(fit.get("janssen", {}), "lambda_m", "weight_density_Pa_m"):
        curve = model_curve(fit["janssen"], z)
        ax.plot(z / d, curve, "--", color=color, lw=1)
        top = max(top, np.nanmax(curve))
    else:
        missing.append("Janssen")
    preferred = fit.get("selection", {}).get("preferred", "janssen")
    modified = preferred if preferred != "janssen" else "modified_hydrostatic"
    if has_estimates(fit.get(modified, {}), "lambda_m", "weight_density_Pa_m", "hydrostatic_depth_m"):
        curve = model_curve(fit[modified], z)
        ax.plot(z / d, curve, ":", color=color, lw=1.2)
        top = max(top, np.nanmax(curve))
    else:
        missing.append("modified")
    if missing:  # a fit without values (failed, unresolved) has no curve: the case's label says which
        labels[k] += f" (no {' or '.join(missing)} fit)"
y_top = 1.3 * top
exits = []  # H/d where each weight line meets the axis' top
for x, w, color in weight_lines:
    # Each weight line ends where it meets the axis' top (interpolated), instead of being left to the clip
    # path: a PDF viewer at low resolution drew the clipped rest above the axes.
    inside = np.flatnonzero(w <= y_top)
    if not inside.size:
        continue
    last = inside[-1]
    xs, ws = list(x[:last + 1]), list(w[:last + 1])
    if last + 1 < len(w):
        xs.append(x[last] + (y_top - w[last]) * (x[last + 1] - x[last]) / (w[last + 1] - w[last]))
        ws.append(y_top)
        exits.append(xs[-1])
    ax.plot(xs, ws, "-", color=color, lw=0.7, alpha=0.6)
ax.set_xlabel(r"fill height $H/d$")
ax.set_ylabel(r"bottom stress $\sigma_z$ (Pa)")
ax.set_xlim(left=0)
ax.set_ylim(0, y_top)
if exits:  # the label beside the lines where they leave, right of the last one
    ax.annotate(r"$\uparrow$ weight / floor area", xy=(max(exits), 0.97 * y_top), xytext=(4, 0),
                textcoords="offset points", ha="left", va="top", fontsize=6.5, color="0.35")
# Two legends: the cases above the axes (titled with what the series keeps fixed), the line styles inside at
# the lower right, below the saturated stresses, where no point or fit lies.
styles = [ax.plot([], [], "-", color="0.4", lw=0.7)[0], ax.plot([], [], "k--", lw=1)[0],
          ax.plot([], [], "k:", lw=1.2)[0]]
# (the styles' legend is the extra artist: the figure's tight bounding box counts the axes' own legend, the
# cases' one outside the axes, but not an added one)
ax.add_artist(ax.legend(styles, ["weight / floor area", "Janssen fit", "modified Janssen fit"], loc="lower right",
                        fontsize=6.5, framealpha=0.9))
handles, _ = ax.get_legend_handles_labels()
# in the cases' order row by row (matplotlib fills columns: four frictions read 0.25, 0.4, 0.5 / 0.3)
ax.legend(row_major(handles, 3), row_major(labels, 3), loc="lower center", bbox_to_anchor=(0.5, 1.01), ncol=3,
          fontsize=6.5, title=title, title_fontsize=7, framealpha=0.9, columnspacing=1.0, handletextpad=0.4)
save(fig, snakemake)
