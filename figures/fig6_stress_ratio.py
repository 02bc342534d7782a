"""Fig. 6: the Janssen ratios k_mean, k_rr and k_wall against the depth s below the free surface (final
packings, profiles recomputed by `dem profile`, branch-assigned slabs), mean over the repeats with their
standard deviation as a band, and the fitted asymptotic decrease k(s) = k_inf + (k_0 - k_inf) exp(-s/ell),
drawn over the depths it was fitted on (not the floor layer, drawn open: docs/fit.md) and only where the repeats
resolve the decay (the case summary of janssen-fit, the rule of Table 9 and of the claim), with the repeats' mean
k_inf, k_0 and ell. (It once drew the fit to the pooled repeats, whose points are correlated within a fill.) Top
row the diameter series, bottom row the friction series."""
import sys

import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import case_color, case_label, has_estimates, mean_sd, plt, read_json, read_run, save, stress_ratio_curve

snakemake = globals()["snakemake"]
ratios = ("k_mean", "k_rr", "k_wall")
labels = {"k_mean": r"$k_\mathrm{mean} = \sigma_h/\sigma_{zz}$", "k_rr": r"$k_{rr} = \sigma_{rr}/\sigma_{zz}$",
          "k_wall": r"$k_\mathrm{wall} = p_w/\sigma_{zz}$"}
series = (snakemake.params.diameter_series, snakemake.params.friction_series)
row_titles = (rf"diameter series, $\mu = {series[0][0]['friction']:g}$" if series[0] else "diameter series",
              rf"friction series, $D = {series[1][0]['diameter_d']:g}\,d$" if series[1] else "friction series")


def case_curve(summary):
    """The case's k(s) from its summary (docs/fit.md "Case summary"), or None where its repeats do not resolve
    the decay."""
    if summary.get("status") != "resolved":
        return None
    fit = {"estimates": {k: summary[k] for k in ("k_inf", "k_0", "decay_length_m")}}
    return fit if has_estimates(fit, "k_inf", "k_0", "decay_length_m") else None


fig, axes = plt.subplots(2, 3, figsize=(7.0, 4.9), sharex=True, sharey=True)
drawn_k = []  # every ratio drawn (points, band edges, curves): the shared k axis covers them all
for row, cases, title in zip(axes, series, row_titles):
    unresolved = {ratio: [] for ratio in ratios}  # the cases drawn without k(s), named in their panel
    # Slabs without a ratio (an empty slab: no stress to divide by, NaN in the run file) are counted per case and
    # panel: one left out of the curve was otherwise a gap nobody was told about. "empty" has no ratio in any
    # repeat (no point); "partial" has one in some repeats only (a point of fewer repeats, no band there).
    empty = {ratio: [] for ratio in ratios}
    partial = {ratio: [] for ratio in ratios}
    for k, case in enumerate(cases):
        runs = [read_run(p, q) for p, q in zip(case["runs"], case["profiles"])]
        result = read_json(case["fit"])
        summaries = result["summary"]["stress_ratio"]
        min_depth = result.get("settings", {}).get("min_profile_depth_m", 0.0) or 0.0
        d = runs[0]["material"]["particle_diameter_m"]
        depth, _ = mean_sd([r["profile"]["branch"]["depth_m"] for r in runs])
        # The floor layer (slab bottom < d above the floor), which janssen-fit leaves out of k(s): its ratios are
        # diluted by the slab height (docs/fit.md), so it is drawn open and not under the fitted curve.
        z_bottom, _ = mean_sd([r["profile"]["branch"]["z_bottom_m"] for r in runs])
        floor_layer = z_bottom < d
        color = case_color(case, k)
        for ax, ratio in zip(row, ratios):
            kv, kv_sd = mean_sd([r["profile"]["branch"][ratio] for r in runs])
            keep = (depth > 0) & np.isfinite(kv)
            if ((depth > 0) & ~keep).any():
                empty[ratio].append((case, int(((depth > 0) & ~keep).sum())))
            if len(runs) > 1 and (keep & ~np.isfinite(kv_sd)).any():
                partial[ratio].append((case, int((keep & ~np.isfinite(kv_sd)).sum())))
            ax.plot(depth[keep & ~floor_layer] / d, kv[keep & ~floor_layer], "o", ms=2.5, color=color,
                    label=case_label(case))
            ax.plot(depth[keep & floor_layer] / d, kv[keep & floor_layer], "o", ms=2.5, mfc="none", color=color)
            drawn_k.append(kv[keep])
            if len(runs) > 1:
                ax.fill_between(depth[keep] / d, (kv - kv_sd)[keep], (kv + kv_sd)[keep], color=color, alpha=0.18, lw=0)
                drawn_k += [(kv - kv_sd)[keep], (kv + kv_sd)[keep]]
            fitted = keep & (depth > min_depth) & ~floor_layer
            curve = case_curve(summaries[ratio])
            if fitted.sum() >= 2 and curve is not None:
                s = np.linspace(depth[fitted].min(), depth[fitted].max(), 100)
                ax.plot(s / d, stress_ratio_curve(curve, s), "-", lw=0.9, color=color)
                drawn_k.append(stress_ratio_curve(curve, s))
            else:
                unresolved[ratio].append(case)
    for ax, ratio in zip(row, ratios):
        notes = []
        if unresolved[ratio]:  # a missing curve is said, not left to be taken for an oversight
            notes.append("no $k(s)$ (decay not resolved):\n" + "\n".join(case_label(c) for c in unresolved[ratio]))
        for counted, what in ((empty, "no $k$ (empty)"), (partial, "$k$ of fewer repeats, no band")):
            if counted[ratio]:
                notes.append(f"slabs with {what}:\n" + "\n".join(f"{case_label(c)}: {n}" for c, n in counted[ratio]))
        if notes:  # lower left: the ratios fall with depth, the small ones lie at the right
            ax.annotate("\n".join(notes), xy=(0.02, 0.03), xycoords="axes fraction", ha="left", va="bottom",
                        fontsize=5.5, color="0.3")
    row[0].annotate(title, xy=(0.02, 0.97), xycoords="axes fraction", va="top", fontsize=7.5,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.7", alpha=0.9))
for ax, ratio in zip(axes[0], ratios):
    ax.set_title(labels[ratio], fontsize=8.5)
for ax in axes[1]:
    ax.set_xlabel(r"depth below the surface $s/d$")
for ax in axes[:, 0]:
    ax.set_ylabel(r"stress ratio $k$")
for ax in axes[:, 2]:
    ax.legend(fontsize=6.5, loc="upper right")
# At least 0.4-1.8, the range of the paper's cases (0 to 2 squashed the four friction cases into one band), and
# wider where a ratio drawn lies outside it: a fixed 0.4-1.8 clipped such points without a sign.
k_drawn = np.concatenate([np.ravel(a) for a in drawn_k] or [np.array([])])
k_drawn = k_drawn[np.isfinite(k_drawn)]
k_low, k_high = (min(0.4, k_drawn.min()), max(1.8, k_drawn.max())) if k_drawn.size else (0.4, 1.8)
margin = 0.03 * (k_high - k_low) if (k_low < 0.4 or k_high > 1.8) else 0.0
axes[0, 0].set_ylim(k_low - (margin if k_low < 0.4 else 0), k_high + (margin if k_high > 1.8 else 0))
axes[0, 0].set_xlim(left=0)
fig.tight_layout()
save(fig, snakemake)
