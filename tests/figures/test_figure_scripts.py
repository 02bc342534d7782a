"""The figure scripts (figures/*.py) on small synthetic inputs, for what a valid configuration other than the three
profiles can give them: each script runs as Snakemake runs it (a `snakemake` object with input, output, params and
log), and the drawn figure is inspected before figures/common.py's save() closes it.

Run: /usr/bin/python3 -m unittest discover -s tests/figures (CTest: figure_scripts, label unit).
"""
import json
import os
import runpy
import sys
import tempfile
import types
import unittest
import warnings

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
FIGURES = os.path.join(HERE, "..", "..", "figures")
sys.path.insert(0, FIGURES)
import common  # noqa: E402  (the scripts' `from common import ...` then gets this module, save() patched below)

D = 2.0e-3  # particle diameter, m


class Named(list):
    """Snakemake's input/output/params: a list whose entries are also attributes."""

    def __init__(self, d):
        super().__init__(d.values())
        self.__dict__.update(d)


def run_figure(script, inputs, params, workdir):
    """Runs figures/<script> and returns the figure it saved (the Figure object, not closed)."""
    saved = []
    real_save = common.save
    common.save = lambda fig, snakemake: saved.append(fig)
    try:
        sm = types.SimpleNamespace(
            input=Named(inputs), params=Named(params), scriptdir=FIGURES, log=[os.path.join(workdir, "log")],
            output=Named({"pdf": os.path.join(workdir, "f.pdf"), "png": os.path.join(workdir, "f.png")}))
        runpy.run_path(os.path.join(FIGURES, script), init_globals={"snakemake": sm}, run_name="__snakemake__")
    finally:
        common.save = real_save
    saved[0].canvas.draw()  # as savefig would: a label that is not valid mathtext fails here
    return saved[0]


def estimate(value, se):
    return {"value": value, "std_error": se}


def study_case(name, sat_bottom, sat_profile, se, plateau=None):
    """A case of study.json as fig5 reads it; `plateau` the measured plateau (None: not resolved)."""
    plateau_summary = ({**estimate(plateau, se), "status": "ok", "resolved": True} if plateau is not None else
                       {"value": None, "std_error": None, "status": "not resolved", "resolved": False})
    return {"case": name, **{src: {"janssen": {"saturation_stress_Pa": estimate(v, se)}}
                             for src, v in (("bottom", sat_bottom), ("profile", sat_profile))},
            "summary": {"saturation_model_free": {"plateau_stress_Pa": plateau_summary}}}


def series_case(name, diameter_d, friction):
    return {"name": name, "diameter_d": diameter_d, "friction": friction}


def write_run(path, profile, contacts=None):
    """A finished run file with what figures/common.py's read_run reads (docs/run-file.md): one batch, the
    material, /profile/branch with the given arrays and, optionally, /contacts (j, normal_force_N, point_m)."""
    with h5py.File(path, "w") as f:
        f.attrs["status"] = "finished"
        b = f.create_group("batches")
        for k, v in {"fill_height_m": [20 * D], "bottom_stress_Pa": [300.0], "bottom_force_z_N": [1e-3],
                     "mass_kg": [1e-4]}.items():
            b[k] = np.array(v)
        f.create_group("container").attrs["diameter_m"] = 6 * D
        m = f.create_group("material")
        m.attrs["particle_diameter_m"] = D
        m.attrs["gravity_m_s2"] = 9.81
        g = f.create_group("profile").create_group("branch")
        for k, v in profile.items():
            if np.ndim(v):
                g[k] = np.asarray(v, dtype=float)
            else:
                g.attrs[k] = v
        if contacts is not None:
            c = f.create_group("contacts")
            for k, v in contacts.items():
                c[k] = v
    return path


def figure_case(name, diameter_d, friction, runs, fit, base=False):
    return {"name": name, "diameter_d": diameter_d, "friction": friction, "runs": runs, "profiles": runs, "fit": fit,
            "base": base, "kind": "cylinder"}


class MeanSd(unittest.TestCase):
    """common.mean_sd: the mean over the repeats where an entry is not NaN, NaN (no warning) where none has it."""

    def test_entries_missing_in_every_repeat_are_nan_without_a_warning(self):
        nan = float("nan")
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy's "Mean of empty slice" failed here before
            mean, sd = common.mean_sd([[1.0, nan, 3.0, 5.0, 9.0], [3.0, nan, nan, 7.0]])  # the shorter: 4 entries
        self.assertEqual(len(mean), 4)
        # (1 + 3) / 2; missing in both; 3 alone (the second repeat lacks it); (5 + 7) / 2.
        np.testing.assert_array_equal(mean, [2.0, nan, 3.0, 6.0])
        # sample standard deviation of {1, 3} and of {5, 7}: sqrt(2); NaN where a repeat lacks the entry.
        np.testing.assert_allclose(sd, [np.sqrt(2.0), nan, nan, np.sqrt(2.0)], rtol=1e-15)

    def test_one_repeat_has_no_spread(self):
        nan = float("nan")
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            mean, sd = common.mean_sd([[nan, 4.0]])
        np.testing.assert_array_equal(mean, [nan, 4.0])
        np.testing.assert_array_equal(sd, [0.0, 0.0])


class StressRatio(unittest.TestCase):
    """Fig. 6: the shared k axis covers every ratio drawn; a case drawn without k(s) is named in its panel."""

    def draw(self, k_wall, status, k_wall_second=None):
        """Two repeats, k_wall of the second repeat k_wall_second (default: the first's)."""
        depth = D * np.array([1.5, 4.5, 7.5, 10.5, 13.5, 16.5])
        profiles = [{"depth_m": depth, "z_bottom_m": 18 * D - depth - 1.5 * D, "k_mean": np.full(6, 0.8),
                     "k_rr": np.full(6, 0.9), "k_wall": np.asarray(k, dtype=float)}
                    for k in (k_wall, k_wall if k_wall_second is None else k_wall_second)]
        resolved = {"status": status, "k_inf": estimate(0.7, 0.01), "k_0": estimate(1.0, 0.02),
                    "decay_length_m": estimate(5 * D, 0.1 * D)}
        with tempfile.TemporaryDirectory() as tmp:
            fit = os.path.join(tmp, "fit.json")
            with open(fit, "w") as f:
                json.dump({"summary": {"stress_ratio": {k: resolved for k in ("k_mean", "k_rr", "k_wall")}},
                           "settings": {"min_profile_depth_m": 0.0}}, f)
            cases = [figure_case("D6", 6, 0.3, [write_run(os.path.join(tmp, f"r{i}.h5"), p)
                                                for i, p in enumerate(profiles)], fit, base=True)]
            return run_figure("fig6_stress_ratio.py", {}, {"diameter_series": cases, "friction_series": cases}, tmp)

    def test_ratios_outside_the_usual_range_are_on_the_axis(self):
        # k_wall of 2.6 and 0.15 (a wall ratio in a loose top layer, one the old fixed 0.4-1.8 cut off): the axis
        # must reach both, and still show at least 0.4-1.8.
        fig = self.draw([2.6, 1.2, 1.0, 0.9, 0.8, 0.15], "resolved")
        low, high = fig.axes[0].get_ylim()
        self.assertLessEqual(low, 0.15)
        self.assertGreaterEqual(high, 2.6)
        fig = self.draw([1.2, 1.1, 1.0, 0.9, 0.8, 0.8], "resolved")
        self.assertEqual(fig.axes[0].get_ylim(), (0.4, 1.8))

    def test_unresolved_case_is_named(self):
        fig = self.draw([1.2, 1.1, 1.0, 0.9, 0.8, 0.8], "not resolved")
        notes = [t.get_text() for ax in fig.axes for t in ax.texts if "not resolved" in t.get_text()]
        self.assertEqual(len(notes), 6, notes)  # each of the six panels draws the case without its curve
        self.assertIn(r"$D = 6\,d$", notes[0])

    def test_slabs_without_a_ratio_are_counted(self):
        # k_wall of slabs 2 and 5 is NaN (an empty slab) in both repeats, that of slab 4 in the second only: the
        # two k_wall panels count two slabs without a point and one of fewer repeats; k_mean and k_rr, finite
        # everywhere, say nothing. Drawn with warnings as errors: the slabs NaN in every repeat printed numpy's
        # "Mean of empty slice" (common.mean_sd), a warning in the pipeline's log about nothing wrong.
        nan = float("nan")
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            fig = self.draw([1.2, nan, 1.0, 0.9, nan, 0.8], "resolved", [1.2, nan, 1.0, nan, nan, 0.8])
        notes = [[t.get_text() for t in ax.texts if "slabs" in t.get_text()] for ax in fig.axes]
        for row in (0, 1):
            self.assertEqual(notes[3 * row], [])
            self.assertEqual(notes[3 * row + 1], [])
            self.assertEqual(len(notes[3 * row + 2]), 1, notes)
            self.assertRegex(notes[3 * row + 2][0], r"^slabs with no \$k\$ \(empty\):\n\$D = 6\\,d\$[^\n]*: 2\n"
                                                    r"slabs with \$k\$ of fewer repeats, no band:\n\$D = 6\\,d\$[^\n]*: 1$")


class Contacts(unittest.TestCase):
    """Fig. 7: a contact group too small for a histogram is named in the legend, not left out unsaid."""

    def test_small_group_is_named(self):
        rng = np.random.default_rng(7)
        n_bulk, n_wall, n_floor = 300, 60, 4  # 4 floor contacts: fewer than MIN_COUNT (10), no histogram
        j = np.concatenate([np.arange(n_bulk), np.full(n_wall, -2), np.full(n_floor, -1)])
        z = np.concatenate([rng.uniform(5 * D, 15 * D, n_bulk), rng.uniform(0, 20 * D, n_wall), np.zeros(n_floor)])
        contacts = {"i": np.arange(j.size), "j": j, "normal_force_N": rng.exponential(1e-3, j.size),
                    "point_m": np.column_stack([np.zeros(j.size), np.zeros(j.size), z])}
        depth = D * np.array([1.5, 4.5, 7.5])
        profile = {"surface_height_m": 20 * D, "depth_m": depth, "mean_normal_force_N": np.full(3, 1e-3),
                   "pair_coordination": np.full(3, 5.5), "packing_fraction": np.full(3, 0.6)}
        with tempfile.TemporaryDirectory() as tmp:
            runs = [write_run(os.path.join(tmp, "r1.h5"), profile, contacts)]
            fig = run_figure("fig7_contacts.py", {"runs": runs, "profiles": runs}, {}, tmp)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertIn("floor: 4 contacts, too few for P(f) (< 10)", labels)
        self.assertIn("bulk (300 contacts)", labels)


    def test_pooled_count_names_its_repeats(self):
        # Two repeats of 600 bulk contacts: the legend's count is pooled, and says so, with a thousands separator
        # (the paper's "bulk (448463 contacts)" was four repeats' contacts, read as one packing's).
        rng = np.random.default_rng(8)
        n = 600
        contacts = {"i": np.arange(n), "j": np.arange(n), "normal_force_N": rng.exponential(1e-3, n),
                    "point_m": np.column_stack([np.zeros(n), np.zeros(n), rng.uniform(5 * D, 15 * D, n)])}
        profile = {"surface_height_m": 20 * D, "depth_m": D * np.array([1.5, 4.5, 7.5]),
                   "mean_normal_force_N": np.full(3, 1e-3), "pair_coordination": np.full(3, 5.5),
                   "packing_fraction": np.full(3, 0.6)}
        with tempfile.TemporaryDirectory() as tmp:
            runs = [write_run(os.path.join(tmp, f"r{i}.h5"), profile, contacts) for i in (1, 2)]
            fig = run_figure("fig7_contacts.py", {"runs": runs, "profiles": runs}, {}, tmp)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertIn("bulk (1,200 contacts over 2 repeats)", labels)

    def test_legend_covers_neither_the_data_nor_the_tick_labels(self):
        # Four groups with the paper's long labels: inside the axes the legend box ran over the densest bins and
        # past the panel's left edge, over its tick labels (the paper record's Fig. 9).
        rng = np.random.default_rng(9)
        n_bulk, n_wall, n_floor = 400, 200, 100
        j = np.concatenate([np.arange(n_bulk), np.full(n_wall, -2), np.full(n_floor, -1)])
        z = np.concatenate([rng.uniform(5 * D, 15 * D, n_bulk), rng.uniform(0, 20 * D, n_wall), np.zeros(n_floor)])
        contacts = {"i": np.arange(j.size), "j": j, "normal_force_N": rng.exponential(1e-3, j.size),
                    "point_m": np.column_stack([np.zeros(j.size), np.zeros(j.size), z])}
        profile = {"surface_height_m": 20 * D, "depth_m": D * np.array([1.5, 4.5, 7.5]),
                   "mean_normal_force_N": np.full(3, 1e-3), "pair_coordination": np.full(3, 5.5),
                   "packing_fraction": np.full(3, 0.6)}
        with tempfile.TemporaryDirectory() as tmp:
            runs = [write_run(os.path.join(tmp, f"r{i}.h5"), profile, contacts) for i in range(4)]
            fig = run_figure("fig7_contacts.py", {"runs": runs, "profiles": runs}, {}, tmp)
        renderer = fig.canvas.get_renderer()
        ax = fig.axes[0]
        legend = ax.get_legend().get_window_extent(renderer)
        self.assertFalse(legend.overlaps(ax.get_window_extent(renderer)), "the legend lies over the P(f) data")
        (y0, y1), (x0, x1) = ax.get_ylim(), ax.get_xlim()
        shown = ([t for v, t in zip(ax.get_yticks(), ax.get_yticklabels()) if y0 <= v <= y1]
                 + [t for v, t in zip(ax.get_xticks(), ax.get_xticklabels()) if x0 <= v <= x1])
        self.assertTrue(shown)
        for t in shown + [ax.yaxis.label]:
            if t.get_text():
                self.assertFalse(legend.overlaps(t.get_window_extent(renderer)), f"the legend covers {t.get_text()}")


class ContactErrorBars(unittest.TestCase):
    """Fig. 7's P(f) error bars come from the repeats, not from counting the contacts of one fill as independent
    draws (force chains correlate them): the standard deviation over the repeats of each repeat's density."""

    @staticmethod
    def contacts(forces):
        n = forces.size
        return {"i": np.arange(n), "j": np.arange(n), "normal_force_N": forces,
                "point_m": np.column_stack([np.zeros(n), np.zeros(n), np.full(n, 10 * D)])}

    def bulk_error_bars(self, force_lists):
        depth = D * np.array([1.5, 4.5, 7.5])
        profile = {"surface_height_m": 20 * D, "depth_m": depth, "mean_normal_force_N": np.full(3, 1e-3),
                   "pair_coordination": np.full(3, 5.5), "packing_fraction": np.full(3, 0.6)}
        with tempfile.TemporaryDirectory() as tmp:
            runs = [write_run(os.path.join(tmp, f"r{k}.h5"), profile, self.contacts(f))
                    for k, f in enumerate(force_lists)]
            fig = run_figure("fig7_contacts.py", {"runs": runs, "profiles": runs}, {}, tmp)
        bulk = fig.axes[0].containers[0]  # the first errorbar drawn is the bulk's
        x, y = bulk.lines[0].get_data()
        bars = bulk.lines[2]
        half = (np.array([seg[1, 1] - seg[0, 1] for seg in bars[0].get_segments()]) / 2 if bars else None)
        return np.asarray(x), np.asarray(y), half

    def test_identical_repeats_have_no_scatter(self):
        # Two repeats with the same forces: their densities agree bin by bin, so the bars are zero, where the
        # counting error would give density / sqrt(count) > 0 (about 14 % at 50 contacts a bin).
        forces = np.random.default_rng(3).exponential(1e-3, 2000)
        _, y, half = self.bulk_error_bars([forces, forces])
        self.assertTrue(np.all(y > 0))
        np.testing.assert_array_equal(half, 0.0)

    def test_bars_are_the_sd_of_the_repeats_densities(self):
        # Repeat A: half its forces at 0.95 <f>, half at 1.05 <f>; repeat B uniform on (0.5, 1.5) <f>. In the bin
        # [1.0, 1.1) A has density 0.5/0.1 = 5, B about 1 (a tenth of its values over a width 0.1): the bar's
        # half-length is their sd, |5 - 1|/sqrt(2), not a counting error.
        a = np.tile([0.95e-3, 1.05e-3], 500)
        b = np.linspace(0.5e-3, 1.5e-3, 1000, endpoint=False) + 0.5e-6
        x, y, half = self.bulk_error_bars([a, b])
        k = int(np.argmin(np.abs(x - 1.05)))

        def density(f):
            g = f / f.mean()
            return np.count_nonzero((g >= 1.0) & (g < 1.1)) / (f.size * 0.1)

        self.assertAlmostEqual(density(a), 5.0)
        self.assertAlmostEqual(half[k], abs(density(a) - density(b)) / np.sqrt(2), places=9)

    def test_one_repeat_has_no_error_bars(self):
        # As the caption's note says for one repeat: no error bars (no scatter to show).
        _, _, half = self.bulk_error_bars([np.random.default_rng(4).exponential(1e-3, 500)])
        self.assertIsNone(half)


class ApparentMass(unittest.TestCase):
    """The apparent-mass figure: a case without a screening mass (null in the case summary) says so."""

    def test_case_without_screening_mass_is_labelled(self):
        fill = [1e-4, 2e-4, 3e-4, 4e-4]
        def fit(ms):
            screening = {"value": ms, "std_error": None} if ms is not None else {"value": None, "status": "not resolved"}
            return {"summary": {"n_repeats": 2, "apparent_mass": {
                "final_fill_mass_kg": {"value": 4e-4}, "fill_mass_kg": {"value": fill},
                "apparent_over_fill_mass": {"value": [1.0, 0.9, 0.8, 0.7], "std_error": [0.01] * 4},
                "screening_mass_kg": screening}}}
        with tempfile.TemporaryDirectory() as tmp:
            paths = []
            for name, ms in (("a", 3e-4), ("b", None)):
                paths.append(os.path.join(tmp, name + ".json"))
                with open(paths[-1], "w") as f:
                    json.dump(fit(ms), f)
            series = [figure_case("D6", 6, 0.3, [], paths[0], base=True), figure_case("D8", 8, 0.3, [], paths[1])]
            fig = run_figure("fig_apparent_mass.py", {}, {"diameter_series": series, "friction_series": series[:1]},
                             tmp)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertIn(r"$D = 8\,d$, $\mu = 0.3$ ($n = 2$, no $M_s$ (not resolved))", labels)
        self.assertIn(r"$D = 6\,d$, $\mu = 0.3$ ($n = 2$)", labels)
        dashed = [l for l in fig.axes[0].get_lines() if l.get_linestyle() == "--"]
        self.assertEqual(len(dashed), 1)  # the M_s curve of D6 only


class PackingCut(unittest.TestCase):
    """Fig. 8: the colour scale ends at the panels' largest 98th percentile and at 0; the colour bar's arrows say
    that stresses lie beyond those ends (above: always some, by the percentile; below 0: a particle in tension)."""

    def draw(self, tension):
        rng = np.random.default_rng(3)
        n = 200
        position = np.column_stack([rng.uniform(-2 * D, 2 * D, n), rng.uniform(-0.4 * D, 0.4 * D, n),
                                    rng.uniform(0, 20 * D, n)])
        stress = np.zeros((n, 9))
        stress[:, 8] = rng.uniform(10.0, 3000.0, n)
        if tension:
            stress[0, 8] = -50.0
        with tempfile.TemporaryDirectory() as tmp:
            path = write_run(os.path.join(tmp, "r.h5"), {"depth_m": [D]},
                             {"i": np.arange(n - 1), "j": np.arange(1, n), "normal_force_N": rng.uniform(0, 1e-3, n - 1)})
            with h5py.File(path, "a") as f:
                f["particles/position_m"] = position
                f["particles/radius_m"] = np.full(n, 0.5 * D)
                f["particles/stress_Pa"] = stress
            fig = run_figure("fig8_packing.py", {"runs": [path]}, {"labels": ["D6"]}, tmp)
        return fig.axes[0].collections[0].colorbar.extend

    def test_arrows_for_what_the_scale_leaves_out(self):
        self.assertEqual(self.draw(tension=False), "max")
        self.assertEqual(self.draw(tension=True), "both")


class Trade(unittest.TestCase):
    """The trade figure: a case that ran but has no error on an output (trade_table.py's verdict n/a, one repeat,
    or not resolved with a reason, a value lost in a repeat) is named in that output's panel, with the reason; an error bar that runs past the top
    of the axis ends in a mark, which the legend explains."""

    @staticmethod
    def case(knob, v, error, verdict, lower=None, upper=None, reason=None):
        o = {"error": error, "lower": lower, "upper": upper, "verdict": verdict}
        return {"knob": knob, "value": v, "kind": "run", "particle_steps": 2e9, "status": "ok",
                "outputs": {"sat": dict(o, reason=reason) if reason else o}}

    def draw(self, cases):
        trade = {"safe_sigma": 1.5, "reference_particle_steps": 4e9, "judged_outputs": ["sat"], "unresolved": {},
                 "outputs": [{"key": "sat", "label": "saturation stress"}],
                 "knob_labels": {"reference": "ref", "fill_height_d": "H", "batches": "batches"},
                 "cases": {"ref": self.case("reference", 0, 0.0, "safe"), **cases}}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "trade.json")
            with open(path, "w") as f:
                json.dump(trade, f)
            return run_figure("fig_trade.py", {"trade": path}, {}, tmp)

    def test_case_without_error_is_named(self):
        fig = self.draw({"h10": self.case("fill_height_d", 10, None, "n/a"),
                         "b5": self.case("batches", 5, 0.4, "not resolved")})
        notes = [t.get_text() for t in fig.axes[0].texts if "no error" in t.get_text()]
        self.assertEqual(notes, ["no error (no value in every repeat, or one repeat):\nH=10"])

    def test_case_that_lost_a_value_is_named_with_its_reason(self):
        # trade_table.py: a case whose Janssen lambda is not usable in a repeat is not resolved, with no number
        # and its reason, which the panel gives beside the case's name.
        fig = self.draw({"h10": self.case("fill_height_d", 10, None, "not resolved",
                                          reason="lambda not usable in 3 of 3 repeats")})
        notes = [t.get_text() for t in fig.axes[0].texts if "no error" in t.get_text()]
        self.assertEqual(notes, ["no error (no value in every repeat, or one repeat):\nH=10 "
                                 "(lambda not usable in 3 of 3 repeats)"])

    def test_bar_past_the_axis_is_marked(self):
        # H=10: error 2 inside the axis, its interval up to 40 (a case of few repeats), far above any axis that
        # shows the threshold 1.5; b5's interval (0.1-0.9) ends inside the axis and gets no mark.
        fig = self.draw({"h10": self.case("fill_height_d", 10, 2.0, "not resolved", lower=0.5, upper=40.0),
                         "b5": self.case("batches", 5, 0.4, "safe", lower=0.1, upper=0.9)})
        ax = fig.axes[0]
        self.assertLess(ax.get_ylim()[1], 40.0)  # the bar is cut: the test is about its mark
        bars = [l for l in ax.get_lines() if len(l.get_xdata()) == 2 and l.get_xdata()[0] == l.get_xdata()[1]]
        self.assertEqual(len(bars), 2)
        cut = max(bars, key=lambda l: max(l.get_ydata()))
        arrows = [l for l in ax.get_lines() if l.get_gid() == "cut bar"]
        self.assertEqual(len(arrows), 1, "one mark, on the one bar cut at the top")
        self.assertEqual(arrows[0].get_xdata()[0], cut.get_xdata()[0])
        self.assertEqual(arrows[0].get_ydata()[0], max(cut.get_ydata()))  # at the bar's cut end
        self.assertEqual(arrows[0].get_marker(), fig.axes[1].get_legend().legendHandles[-1].get_marker())
        self.assertLessEqual(max(cut.get_ydata()), ax.get_ylim()[1])
        labels = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
        self.assertEqual(labels[-1], "bar's end: the interval goes on above the axis")
        # without a cut bar, no legend entry for one
        fig = self.draw({"b5": self.case("batches", 5, 0.4, "safe", lower=0.1, upper=0.9)})
        self.assertFalse([t.get_text() for t in fig.axes[1].get_legend().get_texts() if "bar's end" in t.get_text()])


    def test_labels_keep_off_other_points_marks(self):
        # Two not-safe points at the same error, the second just right of the first: the first's label, set to
        # the right of its point, ran across the second's mark (the paper's "E=10^6 Pa" over H/d=30).
        a = dict(self.case("fill_height_d", 30, 2.5, "not safe", lower=1.6, upper=3.0), particle_steps=1.0e9)
        b = dict(self.case("batches", 5, 2.5, "not safe", lower=1.6, upper=3.0), particle_steps=1.08e9)
        fig = self.draw({"h30": a, "b5": b})
        ax = fig.axes[0]
        renderer = fig.canvas.get_renderer()
        label = next(t for t in ax.texts if t.get_text() == "H=30")
        cx, cy = ax.transData.transform((1.08, 2.5))
        half = 2.5 * fig.dpi / 72
        from matplotlib.transforms import Bbox
        self.assertFalse(label.get_window_extent(renderer).overlaps(
            Bbox.from_extents(cx - half, cy - half, cx + half, cy + half)), "H=30 is drawn across the mark of b5")

    def test_labels_stay_inside_their_panel(self):
        # Three not-safe points far above the axis, drawn at its top edge close together, and one at the right
        # edge: moved up to keep off each other, labels stood above the axes, over the panel's title (the paper's
        # "H/d=30" in the Janssen-length panel), or ran past the right edge.
        cases = {f"h{i}": dict(self.case("fill_height_d", 30 + i, 30.0, "not safe", lower=20.0, upper=40.0),
                               particle_steps=(1.0 + 0.06 * i) * 1e9) for i in range(3)}
        cases["b5"] = dict(self.case("batches", 5, 30.0, "not safe", lower=20.0, upper=40.0), particle_steps=9e9)
        fig = self.draw(cases)
        ax = fig.axes[0]
        renderer = fig.canvas.get_renderer()
        frame = ax.get_window_extent(renderer)
        labels = [t for t in ax.texts if t.get_text() in ("H=30", "H=31", "H=32", "batches=5")]
        self.assertEqual(len(labels), 4, [t.get_text() for t in ax.texts])
        for t in labels:
            box = t.get_window_extent(renderer)
            self.assertTrue(frame.y0 <= box.y0 and box.y1 <= frame.y1 and frame.x0 <= box.x0 and box.x1 <= frame.x1,
                            f"{t.get_text()} drawn outside its panel: {box} not in {frame}")


class BottomSeries(unittest.TestCase):
    """Figs. 2 and 4: a case whose pooled fit has no values (a failed fit: null estimates) says so in its label."""

    def test_case_without_fit_is_labelled(self):
        janssen = {"model": "janssen", "estimates": {"weight_density_Pa_m": estimate(9000.0, 10.0),
                                                     "lambda_m": estimate(6 * D, 0.1 * D)}}
        failed = {"model": "modified_hydrostatic", "estimates": {"weight_density_Pa_m": estimate(None, None),
                  "lambda_m": estimate(None, None), "hydrostatic_depth_m": estimate(None, None)}}
        with tempfile.TemporaryDirectory() as tmp:
            fit = os.path.join(tmp, "fit.json")
            with open(fit, "w") as f:
                json.dump({"pooled": {"fits": {"bottom": {"janssen": janssen, "modified_hydrostatic": failed}}}}, f)
            runs = [write_run(os.path.join(tmp, f"r{i}.h5"), {"depth_m": [D]}) for i in (1, 2)]
            cases = [figure_case("D6", 6, 0.3, runs, fit, base=True), figure_case("D8", 8, 0.3, runs, fit)]
            fig = run_figure("fig_bottom_series.py", {}, {"cases": cases}, tmp)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertEqual(labels, [r"$D = 6\,d$ (no modified fit)", r"$D = 8\,d$ (no modified fit)"])


    def test_the_cases_legend_reads_in_order_row_by_row(self):
        # Four frictions in the legend's three columns: matplotlib fills columns, so given in order they read
        # 0.25, 0.4, 0.5 on the first row and 0.3 under 0.25 (the paper's Fig. 3 before the fix).
        janssen = {"model": "janssen", "estimates": {"weight_density_Pa_m": estimate(9000.0, 10.0),
                                                     "lambda_m": estimate(6 * D, 0.1 * D)}}
        with tempfile.TemporaryDirectory() as tmp:
            fit = os.path.join(tmp, "fit.json")
            with open(fit, "w") as f:
                json.dump({"pooled": {"fits": {"bottom": {"janssen": janssen}}}}, f)
            runs = [write_run(os.path.join(tmp, f"r{i}.h5"), {"depth_m": [D]}) for i in (1, 2)]
            cases = [figure_case(f"mu{m}", 20, m, runs, fit, base=(m == 0.3)) for m in (0.25, 0.3, 0.4, 0.5)]
            fig = run_figure("fig_bottom_series.py", {}, {"cases": cases}, tmp)
        texts = fig.axes[0].get_legend().get_texts()
        renderer = fig.canvas.get_renderer()
        placed = [(t.get_text(), t.get_window_extent(renderer)) for t in texts]
        # reading order: rows from the top, left to right within a row
        placed.sort(key=lambda p: (-round(p[1].y0), p[1].x0))
        self.assertEqual([p[0] for p in placed], [rf"$\mu = {m:g}$ (no modified fit)" for m in (0.25, 0.3, 0.4, 0.5)])


class RowMajor(unittest.TestCase):
    def test_matches_matplotlibs_column_lengths(self):
        # matplotlib's columns: the first n % ncol one entry longer; the reordering must fill exactly those
        self.assertEqual(common.row_major(list(range(4)), 3), [0, 3, 1, 2])
        self.assertEqual(common.row_major(list(range(6)), 3), [0, 3, 1, 4, 2, 5])
        self.assertEqual(common.row_major(list(range(7)), 3), [0, 3, 6, 1, 4, 2, 5])
        self.assertEqual(common.row_major(list(range(2)), 3), [0, 1])
        self.assertEqual(common.row_major([], 3), [])


class Mobilisation(unittest.TestCase):
    """The mobilisation figure: a case without a Coulomb fraction (null: no /contacts) says so in its label."""

    def test_case_without_coulomb_fraction_is_labelled(self):
        def fit(fraction):
            c = {"value": fraction, "std_error": None} if fraction is not None else {"value": None, "status": "no value"}
            wall = {"depth_m": [3 * D, 6 * D], "mobilisation": [0.7, None]}
            return {"summary": {"wall": {"coulomb_fraction": c}}, "repeats": [{"analyses": {"wall": wall}}]}
        with tempfile.TemporaryDirectory() as tmp:
            paths = []
            for name, fraction in (("a", 0.0045), ("b", None)):
                paths.append(os.path.join(tmp, name + ".json"))
                with open(paths[-1], "w") as f:
                    json.dump(fit(fraction), f)
            series = [figure_case("D6", 6, 0.3, [], paths[0], base=True), figure_case("D8", 8, 0.3, [], paths[1])]
            fig = run_figure("fig_mobilisation.py", {}, {"diameter_series": series, "friction_series": series[:1],
                                                         "particle_diameter_m": D}, tmp)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertEqual(labels, [r"$D = 6\,d$, $\mu = 0.3$; at Coulomb limit: 0.0045",
                                  r"$D = 8\,d$, $\mu = 0.3$; Coulomb fraction: none (no value)"])


class Saturation(unittest.TestCase):
    """Fig. 5: the legend names the trend lines only where they are drawn."""

    def figure(self, cases, trends=()):
        """Fig. 5 drawn from a study.json of `cases` and `trends`, with D6 in both series, D8 and D6_mu0.5."""
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "study.json")
            with open(path, "w") as f:
                json.dump({"cases": cases, "trends": list(trends)}, f)
            return run_figure("fig5_saturation.py", {"study": path},
                              {"diameter_series": [series_case("D6", 6, 0.3), series_case("D8", 8, 0.3)],
                               "friction_series": [series_case("D6", 6, 0.3), series_case("D6_mu0.5", 6, 0.5)],
                               "particle_diameter_m": D}, tmp)

    def draw(self, trends, se):
        cases = [study_case("D6", 1800, 2700, se), study_case("D8", 2000, 4300, se), study_case("D6_mu0.5", 700, 680, se)]
        fig = self.figure(cases, trends)
        ax_d = fig.axes[0]
        labels = [t.get_text() for t in ax_d.get_legend().get_texts()]
        trend_lines = [l for ax in fig.axes for l in ax.get_lines() if len(l.get_xdata()) > 0 and l.get_color() == "gray"]
        return labels, trend_lines

    def test_one_repeat_no_trend_no_legend_entry(self):
        # A profile with repeats: 1 (janssen-fit fits no trend without repeat errors: study.json trends []).
        labels, lines = self.draw([], None)
        self.assertEqual(lines, [])
        self.assertFalse([l for l in labels if "trend" in l], labels)
        self.assertIn("bottom (filling)", labels)

    def test_case_without_a_value_is_named(self):
        # janssen-fit study writes a null saturation stress where no repeat gave one ("no value", docs/fit.md):
        # the point cannot be drawn, so the panel must say which case it is.
        cases = [study_case("D6", 1800, 2700, 50.0), study_case("D8", None, 4300, 50.0),
                 study_case("D6_mu0.5", 700, 680, 50.0)]
        fig = self.figure(cases)
        notes = [t.get_text() for t in fig.axes[0].texts]
        self.assertEqual(len(notes), 1, notes)
        self.assertIn(r"$D = 8\,d$ (bottom (filling))", notes[0])
        self.assertNotIn("internal", notes[0])
        self.assertEqual(len(fig.axes[1].texts), 0)

    def test_the_measured_plateau_is_drawn_only_where_resolved(self):
        # D6's plateau resolved (1500 Pa), D8's and D6_mu0.5's not: one triangle in each panel where D6 is (both
        # series hold D6), none for the others, and the legend names it once.
        cases = [study_case("D6", 1800, 2700, 50.0, plateau=1500.0), study_case("D8", 2000, 4300, 50.0),
                 study_case("D6_mu0.5", 700, 680, 50.0)]
        fig = self.figure(cases)
        for ax in fig.axes:
            triangles = [l for l in ax.get_lines() if l.get_marker() == "^" and len(l.get_xdata()) > 0]
            self.assertEqual(len(triangles), 1)
            self.assertEqual(list(triangles[0].get_ydata()), [1500.0])
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertEqual(labels.count("measured plateau (bottom)"), 1)

    def test_drawn_trend_is_in_the_legend(self):
        # sigma = c0 + c1 D with D in metres (study.json is SI), over the two diameters it was fitted on.
        trend = {"relation": "saturation_stress_vs_diameter", "source": "bottom",
                 "fit": {"cases": ["D6", "D8"], "intercept": estimate(1000.0, 10.0), "slope": estimate(5.0e4, 1.0e3),
                         "n_points": 2}}
        labels, lines = self.draw([trend], 50.0)
        self.assertEqual(len(lines), 1)
        self.assertIn("linear trend (bottom)", labels)
        self.assertNotIn("linear trend (internal)", labels)

    def test_a_trend_is_drawn_over_the_cases_it_was_fitted_on(self):
        # A trend fitted on D6 and D8 in a series that also holds D10 (one whose sigma_sat the fit left out, or a
        # case named in --trend-exclude): its line spans D/d = 6 to 8, not the whole series' 6 to 10 (the mutation
        # audit, docs/physics.md §13: the fitted cases' filter dropped went unseen, the series being the fit's).
        cases = [study_case("D6", 1800, 2700, 50.0), study_case("D8", 2000, 4300, 50.0),
                 study_case("D10", 2600, 5000, 50.0), study_case("D6_mu0.5", 700, 680, 50.0)]
        trend = {"relation": "saturation_stress_vs_diameter", "source": "bottom",
                 "fit": {"cases": ["D6", "D8"], "intercept": estimate(1000.0, 10.0), "slope": estimate(5.0e4, 1.0e3),
                         "n_points": 2}}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "study.json")
            with open(path, "w") as f:
                json.dump({"cases": cases, "trends": [trend]}, f)
            fig = run_figure("fig5_saturation.py", {"study": path},
                             {"diameter_series": [series_case("D6", 6, 0.3), series_case("D8", 8, 0.3),
                                                  series_case("D10", 10, 0.3)],
                              "friction_series": [series_case("D6", 6, 0.3), series_case("D6_mu0.5", 6, 0.5)],
                              "particle_diameter_m": D}, tmp)
        lines = [l for l in fig.axes[0].get_lines() if len(l.get_xdata()) > 0 and l.get_color() == "gray"]
        self.assertEqual(len(lines), 1)
        self.assertEqual((min(lines[0].get_xdata()), max(lines[0].get_xdata())), (6.0, 8.0))


if __name__ == "__main__":
    unittest.main()
