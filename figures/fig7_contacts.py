"""Fig. 7: contact forces of the base case's final packings. (a) P(f/<f>) of the normal contact forces in the
bulk (particle pairs more than 2 d below the free surface and above the floor), at the side wall and at the
floor, each normalised by its own mean, pooled over the repeats, on bins of 0.1 <f> merged until each holds
at least MIN_COUNT contacts (a linear force axis, a log density axis; error bars: the standard deviation over
the repeats of each repeat's density, none with one repeat); (b) mean normal force and (c) coordination
number (contacts with other particles per particle, /profile's pair_coordination: the side wall's and the floor's
contacts left out) and packing fraction (over the full cross-section) against depth (mean over the repeats,
standard deviation as error bars)."""
import sys

import h5py
import numpy as np

sys.path.insert(0, globals()["snakemake"].scriptdir)  # figures/common.py
from common import COLORS, mean_sd, plt, read_run, save

MIN_COUNT = 10  # a bin's relative counting error is at most 1/sqrt(10) = 32 %
snakemake = globals()["snakemake"]
runs = [read_run(p, q) for p, q in zip(snakemake.input.runs, snakemake.input.profiles)]
d = runs[0]["material"]["particle_diameter_m"]


def normalised_forces(path, surface_height_m):
    """f/<f> of the normal forces of each contact group of one run file (groups as in docs/run-file.md: j = -1
    floor, -2 side wall, j >= 0 a pair)."""
    with h5py.File(path, "r") as f:
        j = f["contacts/j"][()]
        fn = f["contacts/normal_force_N"][()]
        z = f["contacts/point_m"][:, 2]
    groups = {"bulk": (j >= 0) & (z < surface_height_m - 2 * d) & (z > 2 * d), "side wall": j == -2, "floor": j == -1}
    out = {}
    for name, mask in groups.items():
        f_g = fn[mask & (fn > 0)]
        out[name] = f_g / f_g.mean() if f_g.size else f_g
    return out


BIN_WIDTH = 0.1  # in units of <f>: 10 bins below the mean, where most contacts are


def histogram(x):
    """Density on bins of BIN_WIDTH from 0; adjacent bins are merged until each holds MIN_COUNT values (the
    sparse tail). Linear bins for a linear force axis: the exponential tail is then a straight line on the log
    density axis, as Mueth et al. (1998) plot it."""
    if x.size < MIN_COUNT:
        return np.array([0.0]), np.array([])
    # Integer multiples of BIN_WIDTH, one bin past the largest value: np.arange(0, max + w, w) could end a
    # rounding step below max (when max is a multiple of w) and np.histogram would drop that contact.
    edges = BIN_WIDTH * np.arange(int(np.ceil(x.max() / BIN_WIDTH)) + 2)
    counts, _ = np.histogram(x, edges)
    assert counts.sum() == x.size, f"histogram lost {x.size - counts.sum()} of {x.size} forces"
    merged_edges, merged_counts, acc = [edges[0]], [], 0
    for c, right in zip(counts, edges[1:]):
        acc += c
        if acc >= MIN_COUNT:
            merged_edges.append(right)
            merged_counts.append(acc)
            acc = 0
    if acc:  # the remainder joins the last bin
        merged_edges[-1] = edges[-1]
        merged_counts[-1] += acc
    e = np.array(merged_edges)
    c = np.array(merged_counts, dtype=float)
    density = c / (x.size * np.diff(e))
    return e, density


def repeat_sd(parts, edges):
    """Standard deviation over the repeats of each repeat's own density on the pooled bins: the error bar of
    P(f) where there are repeats. The counting error density/sqrt(count) treats the contacts of one fill as
    independent draws, which force chains make them not."""
    densities = []
    for x in parts:
        counts, _ = np.histogram(x, edges)
        densities.append(counts / (max(x.size, 1) * np.diff(edges)))
    return np.std(np.array(densities), axis=0, ddof=1)


def contact_count(n, repeats):
    """The legend's count: the contacts pooled over the repeats, said so ("bulk (448463 contacts)" read as one
    packing's, four times the base case's), with the paper's thousands separator."""
    return f"{n:,} contacts" + (f" over {repeats} repeats" if repeats > 1 else "")


fig, (ax_p, ax_f, ax_z) = plt.subplots(1, 3, figsize=(7.4, 2.7))
pooled = {}
for run in runs:
    surface = float(run["profile"]["branch"]["surface_height_m"])
    for name, x in normalised_forces(run["path"], surface).items():
        pooled.setdefault(name, []).append(x)
for k, (name, parts) in enumerate(pooled.items()):
    x = np.concatenate(parts)
    edges, density = histogram(x)
    centres = 0.5 * (edges[1:] + edges[:-1])
    if centres.size:  # no error bars with one repeat, as the other panels and the caption's RepeatsNote say
        err = repeat_sd(parts, edges) if len(parts) > 1 else None
    if centres.size:
        ax_p.errorbar(centres, density, yerr=err, fmt="o-" if name == "bulk" else "s--", ms=2.5, lw=0.8,
                      color=COLORS[k % len(COLORS)], label=f"{name} ({contact_count(x.size, len(parts))})")
    else:  # too few for one bin: said in the legend, where the group was missing without a word
        ax_p.plot([], [], " ", label=f"{name}: {x.size} contacts, too few for P(f) (< {MIN_COUNT})")
f = np.linspace(0, 6, 200)
# Mueth, Jaeger & Nagel (1998), their fit to the floor forces of a 3-D packing: P(f) = a (1 - b e^{-f^2}) e^{-beta f}
ax_p.plot(f, 3.0 * (1 - 0.75 * np.exp(-f ** 2)) * np.exp(-1.5 * f), "k:", lw=1, label="Mueth et al. (1998)")
ax_p.set_yscale("log")
ax_p.set_xlim(0, None)
ax_p.set_xlabel(r"$f/\langle f\rangle$")
ax_p.set_ylabel(r"$P(f/\langle f\rangle)$")
# Above the axes, as the right panel's: inside ("upper right", over a decade of room kept above the densest bin),
# the box of four entries was wider than the panel and covered the densest bins and the top tick labels.
ax_p.legend(fontsize=5.5, loc="lower center", bbox_to_anchor=(0.5, 1.04), frameon=False)  # clear of the top tick label
depth, _ = mean_sd([r["profile"]["branch"]["depth_m"] for r in runs])
keep = depth > 0
sd_or_none = (lambda a: a[keep]) if len(runs) > 1 else (lambda a: None)
fn, fn_sd = mean_sd([r["profile"]["branch"]["mean_normal_force_N"] for r in runs])
ax_f.errorbar(depth[keep] / d, 1e3 * fn[keep], yerr=sd_or_none(1e3 * fn_sd), fmt="o", ms=3)
ax_f.set_xlabel(r"depth below the surface $s/d$")
ax_f.set_ylabel(r"mean normal force $\langle f\rangle$ (mN)")
z, z_sd = mean_sd([r["profile"]["branch"]["pair_coordination"] for r in runs])
phi, phi_sd = mean_sd([r["profile"]["branch"]["packing_fraction"] for r in runs])
h_z = ax_z.errorbar(depth[keep] / d, z[keep], yerr=sd_or_none(z_sd), fmt="o", ms=3, color=COLORS[0],
                    label="coordination $Z$ (left)")
ax_phi = ax_z.twinx()
h_phi = ax_phi.errorbar(depth[keep] / d, phi[keep], yerr=sd_or_none(phi_sd), fmt="s", ms=3, mfc="none",
                        color=COLORS[1], label=r"packing fraction $\phi$ (right)")
ax_phi.set_ylabel(r"packing fraction $\phi$")
ax_phi.grid(False)
ax_z.set_xlabel(r"depth below the surface $s/d$")
ax_z.set_ylabel("coordination number $Z$")
# Above the axes: inside, the box covered the deepest packing-fraction points.
ax_z.legend(handles=[h_z, h_phi], fontsize=6, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
fig.tight_layout()
save(fig, snakemake)
