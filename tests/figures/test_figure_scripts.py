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
    return saved[0]


def estimate(value, se):
    return {"value": value, "std_error": se}


def study_case(name, sat_bottom, sat_profile, se):
    return {"case": name, **{src: {"janssen": {"saturation_stress_Pa": estimate(v, se)}}
                             for src, v in (("bottom", sat_bottom), ("profile", sat_profile))}}


def series_case(name, diameter_d, friction):
    return {"name": name, "diameter_d": diameter_d, "friction": friction}


class Saturation(unittest.TestCase):
    """Fig. 5: the legend names the trend lines only where they are drawn."""

    def draw(self, trends, se):
        cases = [study_case("D6", 1800, 2700, se), study_case("D8", 2000, 4300, se), study_case("D6_mu0.5", 700, 680, se)]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "study.json")
            with open(path, "w") as f:
                json.dump({"cases": cases, "trends": trends}, f)
            fig = run_figure("fig5_saturation.py", {"study": path},
                             {"diameter_series": [series_case("D6", 6, 0.3), series_case("D8", 8, 0.3)],
                              "friction_series": [series_case("D6", 6, 0.3), series_case("D6_mu0.5", 6, 0.5)],
                              "particle_diameter_m": D}, tmp)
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

    def test_drawn_trend_is_in_the_legend(self):
        # sigma = c0 + c1 D with D in metres (study.json is SI), over the two diameters it was fitted on.
        trend = {"relation": "saturation_stress_vs_diameter", "source": "bottom",
                 "fit": {"cases": ["D6", "D8"], "intercept": estimate(1000.0, 10.0), "slope": estimate(5.0e4, 1.0e3),
                         "n_points": 2}}
        labels, lines = self.draw([trend], 50.0)
        self.assertEqual(len(lines), 1)
        self.assertIn("linear trend (bottom)", labels)
        self.assertNotIn("linear trend (internal)", labels)


if __name__ == "__main__":
    unittest.main()
