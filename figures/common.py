"""Shared helpers of the figure scripts: reading run files and fit results, the models, the house style.

Every figure script runs under Snakemake (`script:` directive) with Debian's Python (numpy, h5py,
matplotlib) and reads only files the pipeline made: HDF5 run files (docs/run-file.md) and the fitter's
JSON (docs/fit.md). Units are SI in the files; figures show depths and lengths in particle diameters d.
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({
    "font.size": 9, "axes.labelsize": 9, "legend.fontsize": 7.5, "xtick.labelsize": 8, "ytick.labelsize": 8,
    "figure.dpi": 150, "savefig.dpi": 200, "axes.grid": True, "grid.alpha": 0.3, "lines.linewidth": 1.2,
})
COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
BASE_CASE_COLOR = "black"


def case_color(case, k):
    """The colour of the k-th case of a series: black for the base case, which both the diameter and the
    friction series hold (by its position it was red in one panel and orange in the other), else the k-th
    colour of the cycle."""
    return BASE_CASE_COLOR if case.get("base") else COLORS[k % len(COLORS)]


def read_run(path, profile_path=None):
    """The parts of a run file the figures use, as numpy arrays (SI units). With `profile_path` (a file
    written by `dem profile --out`), /profile and /statistics come from that file instead."""
    with h5py.File(path, "r") as f:
        status = f.attrs["status"]
        status = status.decode() if isinstance(status, bytes) else status
        if status != "finished":
            raise SystemExit(f"{path}: run not finished (status {status})")
        run = {"path": path, "batches": {k: f["batches"][k][()] for k in f["batches"]}}
        run["container"] = {k: f["container"].attrs[k] for k in f["container"].attrs}
        run["material"] = {k: f["material"].attrs[k] for k in f["material"].attrs}
    with h5py.File(profile_path or path, "r") as f:
        run["profile"] = {}
        for assignment in f["profile"]:
            g = f["profile"][assignment]
            run["profile"][assignment] = {k: g[k][()] for k in g}
            run["profile"][assignment].update({k: g.attrs[k] for k in g.attrs})
        run["statistics"] = {}
        if "statistics" in f:
            s = f["statistics"]
            run["statistics"]["bin_edges"] = s["bin_edges"][()]
            for name in s:
                if isinstance(s[name], h5py.Group):
                    run["statistics"][name] = {"pdf": s[name]["pdf"][()], **{k: s[name].attrs[k] for k in s[name].attrs}}
    return run


def read_json(path):
    with open(path) as f:
        return json.load(f)


def value(estimate):
    """(value, std_error) of a fitter estimate; NaN where the fitter wrote null."""
    v = estimate.get("value")
    e = estimate.get("std_error")
    return (np.nan if v is None else v), (np.nan if e is None else e)


def janssen(z, gamma, lam):
    """Janssen (1895): sigma = gamma lambda (1 - exp(-z / lambda)); docs/physics.md §5.1."""
    return gamma * lam * (1 - np.exp(-z / lam))


def modified_hydrostatic(z, gamma, lam, l):
    """Hydrostatic down to l, then the Janssen asymptote (Vanel et al. 2000); docs/physics.md §5.2."""
    return np.where(z <= l, gamma * z, gamma * (lam + (l - lam) * np.exp(-(z - l) / lam)))


def modified_slope(z, gamma, lam, l):
    """Hydrostatic down to l, then an exponential with continuous slope; docs/physics.md §5.2."""
    return np.where(z <= l, gamma * z, gamma * (l + lam * (1 - np.exp(-(z - l) / lam))))


def model_curve(fit, z):
    """Evaluates a fitted model (the fitter's JSON M object) on depths z (m)."""
    e = fit["estimates"]
    gamma = value(e["weight_density_Pa_m"])[0]
    lam = value(e["lambda_m"])[0]
    if fit["model"] == "janssen":
        return janssen(z, gamma, lam)
    l = value(e["hydrostatic_depth_m"])[0]
    if fit["model"] == "modified_hydrostatic":
        return modified_hydrostatic(z, gamma, lam, l)
    return modified_slope(z, gamma, lam, l)


def stress_ratio_curve(fit, s):
    """k(s) = k_inf + (k_0 - k_inf) exp(-s / ell) (the asymptotic decrease fitted by janssen-fit)."""
    e = fit["estimates"]
    k_inf, k_0, ell = (value(e[k])[0] for k in ("k_inf", "k_0", "decay_length_m"))
    return k_inf + (k_0 - k_inf) * np.exp(-s / ell)


def case_label(case):
    """A case's legend label in mathtext: "$D = 6\\,d$, $\\mu = 0.3$" (", deep fill" for the deep case)."""
    if case.get("kind") == "periodic":
        return rf"periodic box, $L = {case['diameter_d']:g}\,d$"
    text = rf"$D = {case['diameter_d']:g}\,d$, $\mu = {case['friction']:g}$"
    return text + (", deep fill" if case.get("kind") == "deep" else "")


def weight_per_area(run):
    """The weight of the grains in the container over the floor area after each batch (Pa): the bottom stress
    if the side wall carried nothing (mass from the run file, area from bottom_stress / bottom_force)."""
    b = run["batches"]
    g = run["material"]["gravity_m_s2"]
    area = b["bottom_force_z_N"] / np.where(b["bottom_stress_Pa"] != 0, b["bottom_stress_Pa"], np.nan)
    return b["mass_kg"] * g / np.nanmedian(area)


def fitted_range(fit):
    """(first, last) depth in m of the points a fitter model was fitted on, from its JSON (None if absent)."""
    for key in ("fitted_depth_range_m", "depth_range_m"):
        r = fit.get(key)
        if isinstance(r, (list, tuple)) and len(r) == 2 and all(x is not None for x in r):
            return float(r[0]), float(r[1])
    return None


def has_estimates(fit, *keys):
    """True when the fitter's model carries a finite value for every key (a failed or unresolved fit does not)."""
    e = fit.get("estimates", {}) if isinstance(fit, dict) else {}
    return all(k in e and np.isfinite(value(e[k])[0]) for k in keys)


def mean_sd(arrays):
    """Mean and standard deviation over repeats of equally long arrays (shortest length used).

    The mean of an entry is over the repeats where it is not NaN (an empty slab has no ratio), and NaN where it is
    NaN in every repeat: the figures count those entries as missing. The standard deviation is NaN where any repeat
    is NaN (fewer repeats: no band). np.nanmean gave the same numbers but printed numpy's "Mean of empty slice"
    RuntimeWarning for each all-NaN entry, a warning in the pipeline's log about nothing wrong."""
    n = min(len(a) for a in arrays)
    stack = np.array([np.asarray(a[:n], dtype=float) for a in arrays])
    sd = stack.std(axis=0, ddof=1) if len(arrays) > 1 else np.zeros(n)
    present = ~np.isnan(stack)
    count = present.sum(axis=0)
    total = np.where(present, stack, 0.0).sum(axis=0)
    mean = np.full(n, np.nan)
    np.divide(total, count, out=mean, where=count > 0)
    return mean, sd


def row_major(items, ncol):
    """`items` reordered so that a legend of `ncol` columns reads them left to right, row by row: matplotlib
    fills a legend's columns top to bottom (the first n % ncol columns one entry longer), so four cases in three
    columns, given in order, read "0.25, 0.4, 0.5" on the first row and "0.3" below."""
    n = len(items)
    rows = -(-n // ncol) if ncol > 0 else 0
    return [items[r * ncol + c] for c in range(ncol) for r in range(rows) if r * ncol + c < n]


def save(fig, snakemake):
    """Writes the figure as vector PDF and PNG (the rule's outputs named pdf and png) and logs what it read."""
    # Provenance inside the files: the inputs the figure was drawn from (each run file holds its seed,
    # program version and resolved scene, so a figure can be traced to what made it).
    inputs = ", ".join(str(p) for p in snakemake.input)
    fig.savefig(snakemake.output.pdf, bbox_inches="tight",
                metadata={"Creator": "janssen-silo figures/" + os.path.basename(sys.argv[0] or "figure"),
                          "Subject": "inputs: " + inputs})
    fig.savefig(snakemake.output.png, bbox_inches="tight", metadata={"Source": "inputs: " + inputs})
    plt.close(fig)
    with open(snakemake.log[0], "w") as log:
        log.write("inputs:\n" + "".join(f"  {p}\n" for p in snakemake.input))
        log.write("outputs:\n" + "".join(f"  {p}\n" for p in snakemake.output))
