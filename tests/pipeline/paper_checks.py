#!/usr/bin/env python3
"""Checks of a built paper (the pipeline's paper/build directory), each of which can fail:

  log        the LaTeX log has no undefined reference, citation or control sequence, and BibTeX found every entry
  nonfinite  no generated .tex file (generated/*.tex, the .bbl) prints nan or inf
  prose      no number is typed into the prose of paper.tex (prose_numbers.py, with its allow-list)
  figures    every figure file the pipeline made is included in the paper, inside a figure with a \\label,
             and that label is \\ref'd from the text outside the figure itself
  repeats    no long sentence stands twice in the built PDF (pdftotext): a result is stated with its numbers
             once, in the Results; the abstract and the Conclusions state it in a short clause

Usage: paper_checks.py BUILD_DIR FIGURES_DIR [ALLOW_LIST]
Prints one line per failure and exits 1 if any check failed (0 when all pass).
"""
import collections
import glob
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from prose_numbers import read_allow_list, typed_numbers  # noqa: E402

# "nan", "inf", "infinity" as words (any case), not inside a macro name such as \infty or a word like "infer".
# The widest overfull box the log check lets pass, in points (about the width of one digit in 10 pt type).
OVERFULL_LIMIT_PT = 5.0
NON_FINITE = re.compile(r"(?<![A-Za-z\\])(nan|inf|infinity)(?![A-Za-z])", re.IGNORECASE)


def check_log(build):
    failures = []
    log_path = os.path.join(build, "paper.log")
    if not os.path.exists(log_path):
        return [f"log: no {log_path}"]
    log = open(log_path, errors="replace").read()
    for pattern, what in ((r"LaTeX Warning: Reference `[^']*' on page \d+ undefined", "undefined reference"),
                          (r"LaTeX Warning: Citation `[^']*' on page \d+ undefined", "undefined citation"),
                          (r"There were undefined references", "undefined references"),
                          (r"Undefined control sequence", "undefined control sequence"),
                          (r"Label\(s\) may have changed", "labels not settled"),
                          # a float taller than the page runs into the footer (the claims table over the page number)
                          (r"LaTeX Warning: Float too large for page by [0-9.]+pt on input line \d+", "float too large")):
        for m in re.finditer(pattern, log):
            failures.append(f"log: {what}: {m.group(0)}")
    # A box wider than the line by more than a few points is visible: a table standing into the margin (the
    # claims and validation tables stood 10 pt out). A point or two is a word that TeX could not break, not
    # visible at reading size, and left to the author.
    for m in re.finditer(r"Overfull \\hbox \(([0-9.]+)pt too wide\)[^\n]*", log):
        if float(m.group(1)) > OVERFULL_LIMIT_PT:
            failures.append(f"log: overfull box: {m.group(0)}")
    blg = os.path.join(build, "paper.blg")
    if os.path.exists(blg):
        for line in open(blg, errors="replace"):
            if "I didn't find a database entry" in line or line.startswith("Warning--"):
                failures.append(f"bibtex: {line.strip()}")
    else:
        failures.append("bibtex: no paper.blg (was BibTeX run?)")
    return failures


def check_nonfinite(build):
    failures = []
    files = sorted(glob.glob(os.path.join(build, "generated", "*.tex")) + glob.glob(os.path.join(build, "*.bbl")))
    if not files:
        return [f"nonfinite: no generated .tex files under {build}"]
    for path in files:
        for number, line in enumerate(open(path, errors="replace"), start=1):
            if line.lstrip().startswith("%"):
                continue  # comments are not printed
            m = NON_FINITE.search(line)
            if m:
                failures.append(f"nonfinite: {os.path.relpath(path, build)}:{number}: '{m.group(0)}' in: {line.strip()}")
    return failures


def check_prose(build, allow_path):
    tex = open(os.path.join(build, "paper.tex")).read()
    return [f"prose: paper.tex:{n}: typed number: {line}" for n, line in typed_numbers(tex, read_allow_list(allow_path))]


def figure_environments(tex):
    return re.findall(r"\\begin\{figure\*?\}(.*?)\\end\{figure\*?\}", tex, flags=re.S)


def check_figures(build, figures_dir):
    tex = open(os.path.join(build, "paper.tex")).read()
    tex_no_comments = re.sub(r"(?<!\\)%[^\n]*", "", tex)
    failures = []
    made = sorted(os.path.splitext(os.path.basename(p))[0] for p in glob.glob(os.path.join(figures_dir, "*.pdf")))
    if not made:
        return [f"figures: no figure files in {figures_dir}"]
    envs = figure_environments(tex_no_comments)
    outside = tex_no_comments
    for env in envs:
        outside = outside.replace(env, "")
    for name in made:
        holders = [env for env in envs if re.search(rf"\\includegraphics(\[[^\]]*\])?\{{figures/{re.escape(name)}(\.pdf)?\}}", env)]
        if not holders:
            failures.append(f"figures: {name}.pdf is made by the pipeline but not included in the paper")
            continue
        if len(holders) > 1:
            failures.append(f"figures: {name}.pdf is included {len(holders)} times (a figure is never duplicated)")
        for env in holders:
            labels = re.findall(r"\\label\{([^}]*)\}", env)
            if not labels:
                failures.append(f"figures: the figure holding {name}.pdf has no \\label")
            elif not any(re.search(rf"\\(?:ref|autoref|cref)\{{{re.escape(lab)}\}}", outside) for lab in labels):
                failures.append(f"figures: {name}.pdf (label {labels[0]}) is never \\ref'd from the text")
    return failures


# A sentence this long is a statement with its numbers, made once, in the Results; the short clauses that the
# abstract and the Conclusions both give are below it (the overshoot's: 28 words in the ci paper, 34 at most, with
# a reason for one repeat). The records of session 29 had the overshoot sentence (69-78 words) two or three times
# and the saturation estimates' (93-103) twice; all three fail this check, the ci paper of the fix passes it.
REPEAT_MIN_WORDS = 40


def repeated_sentences(text, min_words=REPEAT_MIN_WORDS):
    """[(count, sentence)] of the sentences of at least `min_words` words that stand more than once in `text`
    (a PDF's text: words hyphenated at a line end joined, white space collapsed, split after a full stop)."""
    text = re.sub(r"-\n(?=[a-z])", "", text)
    text = re.sub(r"\s+", " ", text)
    counts = collections.Counter(s.strip() for s in re.split(r"(?<=\.)\s+(?=[A-Z])", text)
                                 if len(s.split()) >= min_words)
    return [(n, s) for s, n in counts.items() if n > 1]


def check_repeats(build):
    pdf = os.path.join(build, "paper.pdf")
    if not os.path.exists(pdf):
        return [f"repeats: no {pdf}"]
    try:
        text = subprocess.run(["pdftotext", pdf, "-"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        return [f"repeats: pdftotext {pdf} failed: {e}"]
    return [f"repeats: a sentence of {len(s.split())} words stands {n} times in the paper: {s[:160]}"
            for n, s in repeated_sentences(text)]


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    build, figures_dir = argv[1], argv[2]
    allow = argv[3] if len(argv) == 4 else None
    failures = (check_log(build) + check_nonfinite(build) + check_prose(build, allow) + check_figures(build, figures_dir)
                + check_repeats(build))
    print("\n".join(failures) if failures else
          "paper checks: log, non-finite numbers, typed numbers, figure references and repeated sentences pass")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
