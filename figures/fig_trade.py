"""The speed-accuracy trade: for each output, the cost of a case (particle-steps of its simulations, the
deterministic cost; CPU time is in the table) against its error (|mean - reference mean| in units of the
reference's repeat-to-repeat scatter) with the error's 95 % interval, one point per knob value (filled: safe,
the interval below the threshold; open: not safe, above it; pale: not resolved, or not judged), the reference
at zero error, the Pareto front (the cheapest case for each level of error) and the band below the safe
threshold. Reads trade.json (study/scripts/trade_table.py)."""
import math
import sys

from matplotlib.transforms import Bbox
from matplotlib.ticker import FuncFormatter, MaxNLocator

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821 (Snakemake defines snakemake)
from common import COLORS, plt, read_json, save  # noqa: E402

snakemake = globals()["snakemake"]
trade = read_json(snakemake.input.trade)
safe = trade["safe_sigma"]
cases = trade["cases"]
knobs = [k for k in dict.fromkeys(c["knob"] for c in cases.values()) if k != "reference"]
color = {k: COLORS[i % len(COLORS)] for i, k in enumerate(knobs)}
markers = "osD^v<>pPX*h"
CUT_BAR = r"$\uparrow$"  # the end of an error bar cut at the axis' top (not the triangle of a point above it)
marker = {k: markers[i % len(markers)] for i, k in enumerate(knobs)}
labels = trade["knob_labels"]


def label(c):
    v = c["value"]
    if c["knob"] == "rolling_friction_m":
        v = rf"{1e6 * float(v):g}$\,\mu$m"  # the thin space inside math: outside it printed as "\,"
    elif c["knob"] == "youngs_modulus_Pa":
        v = rf"$10^{{{math.log10(float(v)):g}}}$ Pa"
    elif not isinstance(v, str):
        v = f"{float(v):g}"
    return f"{labels[c['knob']]}={v}"


outputs = trade["outputs"]
ncols = 3
nrows = math.ceil((len(outputs) + 1) / ncols)
fig, axes = plt.subplots(nrows, ncols, figsize=(10, 3.1 * nrows), squeeze=False)
judged = trade.get("judged_outputs", [o["key"] for o in outputs])
first_judged = None  # whose marks (band, reference, front) the legend shows
annotations_to_separate = []  # per panel: (axes, its marks as (x, y, size), its labels), moved apart below
POINT_SIZE, STAR_SIZE = 5, 10  # the marks' sizes (points): the labels keep off them
clipped_bars = False  # an interval that runs past the top of its panel's axis (the legend then says so)
for ax, out in zip(axes.flat, outputs):
    key = out["key"]
    if key not in judged:
        # The reference does not resolve this output (trade_table.py, judged): no error can be measured in its
        # scatter, so the panel says so instead of showing an empty axis with a reference at zero.
        why = trade.get("unresolved", {}).get(key, "")
        ax.text(0.5, 0.5, f"not resolved by the reference\n({why}):\nno setting is judged on it",
                ha="center", va="center", fontsize=8, transform=ax.transAxes)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(out["label"], fontsize=9)
        continue
    first_judged = first_judged or ax
    errors = [c["outputs"][key]["error"] for c in cases.values() if c["knob"] != "reference"]
    finite = [e for e in errors if e is not None]
    top = max(3 * safe, min(max(finite, default=0) * 1.1, 4 * safe)) if finite else 3 * safe
    ax.axhspan(0, safe, color="tab:green", alpha=0.12, lw=0,
               label=rf"safe: 95 % interval $< {safe:g}\,\sigma_\mathrm{{repeat}}$")
    ax.axhline(1, color="tab:green", lw=0.8, ls=":", label=r"$1\,\sigma_\mathrm{repeat}$")
    points = [(trade["reference_particle_steps"] / 1e9, 0.0)]
    ax.plot(points[0][0], 0, "k*", ms=10, zorder=5, label="reference")
    drawn = []
    no_error = []  # cases that ran but have no error on this output (n/a, or lost in a repeat): named in the panel
    for c in cases.values():
        o = c["outputs"][key]
        if c["knob"] == "reference" or o["verdict"] == "unstable":
            continue  # unstable cases have no outputs: they are listed in the legend panel
        if o["error"] is None:  # with trade_table.py's reason where it gives one (e.g. "lambda not usable in 1 of 3 repeats")
            no_error.append(label(c) + (f" ({o['reason']})" if o.get("reason") else ""))
            continue
        x, y = c["particle_steps"] / 1e9, min(o["error"], top)
        points.append((x, o["error"]))
        drawn.append((c, x, y, o))
        if o.get("upper") is not None and o["error"] <= top:  # the error's 95 % interval (none: not judged)
            ax.plot([x, x], [min(o["lower"], top), min(o["upper"], top)], color=color[c["knob"]], lw=0.7,
                    alpha=0.6, zorder=3)
            if o["upper"] > top:  # cut at the axis' top: an arrow there says that the interval goes on above
                ax.plot(x, top, marker=CUT_BAR, ls="", color=color[c["knob"]], ms=7, zorder=3, gid="cut bar")
                clipped_bars = True
        ax.plot(x, y, marker[c["knob"]] if o["error"] <= top else "^", color=color[c["knob"]], ms=5, zorder=4,
                mfc=color[c["knob"]] if o["verdict"] == "safe" else "none" if o["verdict"] == "not safe" else "white",
                alpha=1.0 if o["verdict"] in ("safe", "not safe") else 0.55)
    # Pareto front: going up in cost, the points that lower the error below every cheaper point's.
    front, best = [], math.inf
    for x, e in sorted(points):
        if e < best:
            front.append((x, e))
            best = e
    fx = [p[0] for p in front]
    fy = [min(p[1], top) for p in front]
    ax.step(fx, fy, where="post", color="0.3", lw=1, ls="--", label="Pareto front")
    # Labels only where they say something: the points on the front, those that are not safe, and those not
    # resolved that stand off the reference (error above 1 sigma). The not-resolved points at the reference's
    # cost and error (the repeats knob, settings that reuse its runs) are told apart by their marks: labelled,
    # they ran into one another there.
    annotations = []
    for c, x, y, o in drawn:
        same_as_reference = c["kind"] != "run" and c["knob"] != "repeats" and o["error"] < 0.05
        on_front = (x, o["error"]) in front and not same_as_reference and c["knob"] != "repeats"
        off_reference = o["verdict"] == "not resolved" and o["error"] >= 1.0
        on_the_star = abs(x / points[0][0] - 1) < 0.15 and o["error"] < 0.3  # printed over the reference's star
        if (on_front and not on_the_star) or o["verdict"] == "not safe" or off_reference:
            annotations.append(ax.annotate(label(c), (x, y), fontsize=6, xytext=(3, 2), textcoords="offset points"))
    marks = [(points[0][0], 0.0, STAR_SIZE)] + [(x, y, POINT_SIZE) for _, x, y, _ in drawn]
    annotations_to_separate.append((ax, marks, annotations))
    if no_error:  # a case without a mean or a scatter on this output was missing from the panel without a word
        ax.text(0.98, 0.97, "no error (no value in every repeat, or one repeat):\n" + "\n".join(no_error), transform=ax.transAxes,
                ha="right", va="top", fontsize=5.5, color="0.3")
    # A log axis only where the costs span a decade; a narrower range on a log axis shows a single tick label.
    costs = [p[0] for p in points if p[0] and p[0] > 0]
    if costs and max(costs) / min(costs) >= 10:
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
        ax.xaxis.set_minor_formatter(FuncFormatter(lambda x, _: f"{x:g}" if f"{x:.1g}"[0] in "25" else ""))
    else:
        ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.margins(x=0.15)
    ax.set_ylim(-0.05 * top, top * 1.15)  # room above the marks drawn at the top edge, for their labels
    ax.set_xlabel(r"cost: particle-steps of the case's runs ($10^9$)")
    ax.set_ylabel(r"error $/\,\sigma_\mathrm{repeat}$")
    ax.set_title(out["label"], fontsize=9, pad=8)
# The last panel: the legend of the knobs and of the marks.
legend_ax = axes.flat[len(outputs)]
legend_ax.axis("off")
handles = [plt.Line2D([], [], color=color[k], marker=marker[k], ls="", label=labels[k]) for k in knobs]
if first_judged is not None:
    handles += first_judged.get_legend_handles_labels()[0]
handles += [plt.Line2D([], [], color="0.4", marker="o", mfc="none", ls="", label="open: not safe"),
            plt.Line2D([], [], color="0.4", marker="o", mfc="white", alpha=0.55, ls="",
                       label="pale: not resolved (interval reaches the threshold)\nor not judged (repeats)"),
            plt.Line2D([], [], color="0.4", lw=0.7, label="bar: the error's 95 % interval"),
            plt.Line2D([], [], color="0.4", marker="^", ls="", label="above the axis")]
if clipped_bars:  # a bar cut at the axis' top read as an interval that ends there
    handles.append(plt.Line2D([], [], color="0.4", marker=CUT_BAR, ms=7, ls="",
                              label="bar's end: the interval goes on above the axis"))
unstable = [label(c) for c in cases.values() if c["status"] != "ok"]
if unstable:
    handles.append(plt.Line2D([], [], color="tab:red", marker="x", ls="", mew=2,
                              label="unstable (blew up, no outputs):\n" + "\n".join(unstable)))
legend_ax.legend(handles=handles, loc="center", fontsize=7.5, frameon=False)
for ax in list(axes.flat)[len(outputs) + 1:]:
    ax.axis("off")
fig.tight_layout()
# Point labels near the reference ran into each other ("repeats=3" over "E_k=0.001"), and over the marks of
# other points (the paper's "E=10^6 Pa" across the mark of H/d=30): with the layout final, each label that
# overlaps a label already placed in its panel, or another point's mark, moves a line up (first: most of them
# sit at error ~0, where a line down runs into the tick labels), then further up, then down.
renderer = fig.canvas.get_renderer()


def mark_boxes(ax, marks):
    """Each mark's box in display coordinates, with its centre."""
    boxes = []
    for x, y, size in marks:
        cx, cy = ax.transData.transform((x, y))
        half = 0.5 * size * fig.dpi / 72
        boxes.append(((cx, cy), Bbox.from_extents(cx - half, cy - half, cx + half, cy + half)))
    return boxes


# A label keeps inside its panel: moved up past the axes' top, the paper's "H/d=30" of the Janssen-length panel
# (a point drawn at the top edge) stood over the panel's title. Where no place to the right is free and inside, the
# label goes to the left of its point; where none is free at all, it takes the first place inside the panel.
PLACES = [((3, 2), "left"), ((3, 9), "left"), ((3, 16), "left"), ((3, 23), "left"), ((3, -5), "left"),
          ((-3, 2), "right"), ((-3, 9), "right"), ((-3, -5), "right"), ((3, -12), "left"), ((-3, -12), "right")]


def inside(box, frame):
    return box.x0 >= frame.x0 and box.x1 <= frame.x1 and box.y0 >= frame.y0 and box.y1 <= frame.y1


for ax, marks, annotations in annotations_to_separate:
    boxes = mark_boxes(ax, marks)
    frame = ax.get_window_extent(renderer)
    placed = []
    for ann in annotations:
        own = ax.transData.transform(ann.xy)
        others = [b for c, b in boxes if abs(c[0] - own[0]) > 0.5 or abs(c[1] - own[1]) > 0.5]
        fallback = None
        for offset, align in PLACES:
            ann.xyann = offset
            ann.set_horizontalalignment(align)
            box = ann.get_window_extent(renderer)
            if not inside(box, frame):
                continue
            fallback = fallback or (offset, align)
            if not any(box.overlaps(p) for p in placed + others):
                break
        else:
            offset, align = fallback or PLACES[0]
            ann.xyann = offset
            ann.set_horizontalalignment(align)
        placed.append(ann.get_window_extent(renderer))
save(fig, snakemake)
