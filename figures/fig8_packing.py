"""Fig. 8: a vertical cut through the final packing (|y| < d/2 through the axis) of the base case and of the
smallest container: each sphere drawn as its section with the cut plane, coloured by its vertical stress
(particle Love-Weber stress sigma_zz, /particles/stress_Pa), with the strong contact forces (normal force above
the mean) drawn as lines between the centres, their width proportional to the force (force chains)."""
import sys

import h5py
import numpy as np
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle
from mpl_toolkits.axes_grid1 import make_axes_locatable

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import plt, save  # noqa: E402

snakemake = globals()["snakemake"]
runs = snakemake.input.runs
labels = snakemake.params.labels
fig, axes = plt.subplots(1, len(runs), figsize=(3.2 * len(runs), 6.4), squeeze=False)


def cut_stress(path):
    """sigma_zz of the particles in the vertical cut |y| < d/2 of one run."""
    with h5py.File(path, "r") as f:
        d = f["material"].attrs["particle_diameter_m"]
        return f["particles/stress_Pa"][:, 8][np.abs(f["particles/position_m"][:, 1]) < 0.5 * d]


# One colour scale for every panel (each panel's own 98th percentile made one colour two stresses, 4500 and
# 3600 Pa at the top of the two bars): the largest of the panels' 98th percentiles.
stress_top = max(np.percentile(cut_stress(path), 98) for path in runs)
# The stresses the scale leaves out (above its top: the 2 % of the largest panel, more of the others; below 0: a
# particle in tension) get the end colour; the colour bars' arrows say that there are such particles.
above = any((cut_stress(path) > stress_top).any() for path in runs)
below = any((cut_stress(path) < 0).any() for path in runs)
extend = {(True, True): "both", (True, False): "max", (False, True): "min", (False, False): "neither"}[above, below]
for ax, path, label in zip(axes[0], runs, labels):
    with h5py.File(path, "r") as f:
        x = f["particles/position_m"][()]
        r = f["particles/radius_m"][()]
        szz = f["particles/stress_Pa"][:, 8]
        ci, cj = f["contacts/i"][()], f["contacts/j"][()]
        fn = f["contacts/normal_force_N"][()]
        d = f["material"].attrs["particle_diameter_m"]
        diameter = f["container"].attrs.get("diameter_m", np.nan)
    half = 0.5 * d
    cut = np.abs(x[:, 1]) < half
    section = np.sqrt(np.maximum(r[cut] ** 2 - x[cut, 1] ** 2, 0))
    patches = [Circle((px / d, pz / d), s / d) for px, pz, s in zip(x[cut, 0], x[cut, 2], section)]
    coll = PatchCollection(patches, cmap="viridis", linewidths=0.2, edgecolors="k")
    coll.set_array(szz[cut])
    coll.set_clim(0, stress_top)
    ax.add_collection(coll)
    pair = cj >= 0
    in_cut = pair & cut[ci] & cut[np.where(pair, cj, 0)]
    strong = in_cut & (fn > fn[pair].mean())
    segments = [[(x[i, 0] / d, x[i, 2] / d), (x[j, 0] / d, x[j, 2] / d)] for i, j in zip(ci[strong], cj[strong])]
    widths = 2.0 * fn[strong] / fn[strong].max() if strong.any() else []
    ax.add_collection(LineCollection(segments, linewidths=widths, colors="crimson", alpha=0.8))
    if np.isfinite(diameter):
        for side in (-0.5, 0.5):
            ax.axvline(side * diameter / d, color="k", lw=1)
        # Ticks at the axis and the walls only: matplotlib's default put five labels under the 8 d cylinder,
        # where they ran into each other.
        wall = diameter / (2 * d)
        ax.set_xticks([-wall, 0, wall], [f"\N{MINUS SIGN}{wall:g}", "0", f"{wall:g}"])
    else:
        ax.xaxis.set_major_locator(plt.MaxNLocator(3))
    ax.axhline(0, color="k", lw=1)
    ax.set_aspect("equal")
    ax.set_xlim(x[:, 0].min() / d - 1, x[:, 0].max() / d + 1)
    ax.set_ylim(-1, (x[:, 2] + r).max() / d + 1)
    ax.set_xlabel("$x/d$")
    ax.set_title(label, fontsize=8.5)
    ax.grid(False)
    # The colour bar beside its own panel: fig.colorbar(ax=...) placed it half a panel away from the narrow,
    # equal-aspect cut.
    cax = make_axes_locatable(ax).append_axes("right", size=0.12, pad=0.08)
    fig.colorbar(coll, cax=cax, label=r"particle $\sigma_{zz}$ (Pa)", extend=extend)
axes[0][0].set_ylabel("$z/d$")
fig.tight_layout()
save(fig, snakemake)
