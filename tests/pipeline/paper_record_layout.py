#!/usr/bin/env python3
"""The paper's layout at the sizes of the recorded profiles: paper/paper.tex set with the generated files of each
record (reproduction/PROFILE/generated and study/), which the ci paper that paper_checks.py reads cannot show.
The paper profile's claims table is many rows longer than the ci profile's: it stood 23 pt taller than the page,
into the page number, with no ci build to warn of it.

Each figure is replaced by a blank box of the line's width (the record keeps no figures; a float's height does not
decide whether a table fits the page), and LaTeX runs once, without BibTeX. The check fails on the two layout
warnings of paper_checks.py's log check: a float too large for the page, an overfull box wider than its limit.
Undefined control sequences (a macro the paper now uses and the record does not have yet) are reported, not
failed: the record is rewritten by the pipeline's next paper run, not by hand.

Usage: paper_record_layout.py [PAPER_TEX]   (default paper/paper.tex of this tree; exit 1 on a failure)
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
from paper_checks import check_log  # noqa: E402

PROFILES = ("paper", "quick")
# Figures as blank boxes: \includegraphics[options]{file} keeps its place, not its file.
BLANK_FIGURES = r"\AtBeginDocument{\renewcommand{\includegraphics}[2][]{\rule{\linewidth}{0.6\linewidth}}}"
LAYOUT = ("float too large", "overfull box")


def layout_failures(paper_tex, record):
    """The layout failures of paper_tex set with the record's generated files, and the count of undefined
    control sequences."""
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(paper_tex, os.path.join(tmp, "paper.tex"))
        os.makedirs(os.path.join(tmp, "generated"))
        for path in glob.glob(os.path.join(record, "generated", "*.tex")) + \
                glob.glob(os.path.join(record, "study", "*.tex")):
            shutil.copy(path, os.path.join(tmp, "generated"))
        # No -halt-on-error: it made the first undefined control sequence (a macro newer than the record) fatal,
        # and the check then failed where the docstring says it reports. Nonstop mode runs past it; a fatal error
        # still ends the run, and is failed below.
        subprocess.run(["pdflatex", "-interaction=nonstopmode", "-draftmode",
                        BLANK_FIGURES + r"\input{paper.tex}"], cwd=tmp, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, timeout=300)
        log_path = os.path.join(tmp, "paper.log")
        if not os.path.exists(log_path):
            return ["no paper.log: LaTeX did not run"], 0
        log = open(log_path, errors="replace").read()
        if "Emergency stop" in log or "Fatal error" in log:
            return ["LaTeX stopped: " + log[-400:].strip()], 0
        failures = [f for f in check_log(tmp) if f.split(": ")[1] in LAYOUT]
        return failures, log.count("Undefined control sequence")


def main(argv):
    paper_tex = argv[1] if len(argv) > 1 else os.path.join(ROOT, "paper", "paper.tex")
    if shutil.which("pdflatex") is None:
        print("pdflatex not found")
        return 1
    status = 0
    for profile in PROFILES:
        record = os.path.join(ROOT, "reproduction", profile)
        if not os.path.isdir(os.path.join(record, "generated")):
            print(f"{profile}: no record at {record}")
            status = 1
            continue
        failures, undefined = layout_failures(paper_tex, record)
        for f in failures:
            print(f"{profile}: {f}")
        if undefined:
            print(f"{profile}: note: {undefined} undefined control sequence(s) (the record predates a macro)")
        status |= bool(failures)
        if not failures:
            print(f"{profile}: the paper's floats fit the page and no box stands out")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
