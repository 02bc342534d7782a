#!/usr/bin/env python3
"""The paper checks can fail: each check of paper_checks.py passes on a small built paper that satisfies it
and fails on one that violates it; and pdfTeX with SOURCE_DATE_EPOCH and FORCE_SOURCE_DATE gives the same
bytes on a rebuild, and other bytes for another epoch (so the byte-identity check of the ci paper can fail)."""
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_checks as pc  # noqa: E402

GOOD_TEX = r"""\documentclass{article}
\input{generated/numbers.tex}
\begin{document}
We fitted \NumberOfCases{} cases with $N=45$ spheres each \cite{janssen1895} (Fig.~\ref{fig:a}).
\begin{figure}[tb]\centering
\includegraphics[width=0.5\textwidth]{figures/fig_a.pdf}
\caption{A figure.}\label{fig:a}
\end{figure}
\end{document}
"""
GOOD_LOG = "This is pdfTeX\nOutput written on paper.pdf (1 page).\n"
GOOD_BLG = "This is BibTeX\nDatabase file #1: references.bib\n"


def make(root, tex=GOOD_TEX, log=GOOD_LOG, blg=GOOD_BLG, generated="\\newcommand{\\NumberOfCases}{3}\n",
         figures=("fig_a",)):
    build, figs = os.path.join(root, "build"), os.path.join(root, "figures")
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(os.path.join(build, "generated"))
    os.makedirs(figs)
    open(os.path.join(build, "paper.tex"), "w").write(tex)
    open(os.path.join(build, "paper.log"), "w").write(log)
    open(os.path.join(build, "paper.blg"), "w").write(blg)
    open(os.path.join(build, "generated", "numbers.tex"), "w").write(generated)
    for f in figures:
        open(os.path.join(figs, f + ".pdf"), "w").write("%PDF-1.4\n")
    return build, figs


def main():
    failures = []
    root = tempfile.mkdtemp(prefix="paper-checks-")

    def expect(name, check, args, should_pass):
        got = check(*args)
        if should_pass and got:
            failures.append(f"{name}: expected to pass, failed with {got}")
        if not should_pass and not got:
            failures.append(f"{name}: expected to fail, passed")

    b, f = make(root)
    expect("log, clean", pc.check_log, (b,), True)
    expect("non-finite, clean", pc.check_nonfinite, (b,), True)
    expect("prose, clean", pc.check_prose, (b, None), True)
    expect("figures, clean", pc.check_figures, (b, f), True)

    b, f = make(root, log=GOOD_LOG + "LaTeX Warning: Citation `vanel1999' on page 2 undefined on input line 40.\n")
    expect("log, undefined citation", pc.check_log, (b,), False)
    b, f = make(root, log=GOOD_LOG + "LaTeX Warning: Reference `fig:b' on page 1 undefined on input line 9.\n")
    expect("log, undefined reference", pc.check_log, (b,), False)
    b, f = make(root, log=GOOD_LOG + "LaTeX Warning: Float too large for page by 38.23395pt on input line 392.\n")
    expect("log, float too large", pc.check_log, (b,), False)
    b, f = make(root, log=GOOD_LOG + "Overfull \\hbox (10.21382pt too wide) in paragraph at lines 224--225\n")
    expect("log, table into the margin", pc.check_log, (b,), False)
    b, f = make(root, log=GOOD_LOG + "Overfull \\hbox (1.2pt too wide) in paragraph at lines 24--25\n")
    expect("log, overfull by a point", pc.check_log, (b,), True)
    b, f = make(root, blg=GOOD_BLG + "Warning--I didn't find a database entry for \"landry2003\"\n")
    expect("bibtex, missing entry", pc.check_log, (b,), False)
    for bad in ("\\newcommand{\\X}{$12 \\pm nan$}\n", "\\newcommand{\\X}{inf}\n", "\\newcommand{\\X}{-Inf}\n",
                "a & NaN & b \\\\\n"):
        b, f = make(root, generated=bad)
        expect(f"non-finite, {bad.strip()}", pc.check_nonfinite, (b,), False)
    b, f = make(root, generated="\\newcommand{\\X}{$k_\\infty$ inferred, n/a (not resolved)}\n% nan in a comment\n")
    expect("non-finite, infty and words", pc.check_nonfinite, (b,), True)
    b, f = make(root, tex=GOOD_TEX.replace("We fitted \\NumberOfCases{} cases", "We fitted 3 cases"))
    expect("prose, typed number", pc.check_prose, (b, None), False)
    # An allow-list pattern excuses only what it matches: the convention passes, a result on the same line fails.
    allow = os.path.join(root, "allow.txt")
    b, f = make(root, tex=GOOD_TEX.replace("We fitted", "Intervals are 95\\,\\% ones. We fitted"))
    open(allow, "w").write("# conventions\n95\\\\,\\\\%\n")
    expect("prose, allowed convention", pc.check_prose, (b, allow), True)
    expect("prose, convention without the allow-list", pc.check_prose, (b, None), False)
    b, f = make(root, tex=GOOD_TEX.replace("We fitted \\NumberOfCases{} cases", "Intervals are 95\\,\\% ones. We fitted 3 cases"))
    open(allow, "w").write("95\\\\,\\\\%\n")
    expect("prose, allowed convention beside a typed number", pc.check_prose, (b, allow), False)
    b, f = make(root, tex=GOOD_TEX.replace(r"(Fig.~\ref{fig:a})", ""))
    expect("figures, never referenced", pc.check_figures, (b, f), False)
    b, f = make(root, figures=("fig_a", "fig_b"))
    expect("figures, made but not included", pc.check_figures, (b, f), False)
    b, f = make(root, tex=GOOD_TEX.replace(r"\label{fig:a}", ""))
    expect("figures, no label", pc.check_figures, (b, f), False)

    # Repeated sentences (on a PDF's text): the session-29 paper record's overshoot sentence, typed three times
    # (abstract, Discussion, Conclusions), fails; once, with the short clause twice, it passes.
    long_ = ("No case's overshoot of the floor force above the weight is detected: in 3 of 9 cylinder cases the "
             "repeats do not resolve whether the floor carried more than the weight (the 95 % interval of the largest "
             "ratio reaches 1.01, the weight plus the periodic box's tolerance on its balance; largest ratio 1.067 +- "
             "0.038, D = 8 d, mu = 0.3, mean over the repeats of each repeat's largest ratio), in the others it did not.")
    short = "No case's overshoot of the floor force above the weight is detected; in 3 of 9 cylinder cases the repeats do not resolve it."
    text = f"Abstract. {long_} More.\nDiscussion. {long_}\nConclusions. {long_} End."
    expect("repeats, the long sentence three times", lambda: [str(r) for r in pc.repeated_sentences(text)], (), False)
    expect("repeats, a count of three", lambda: [] if pc.repeated_sentences(text)[0][0] == 3 else ["count"], (), True)
    # twice, once hyphenated at a line end in the PDF's text
    wrapped = f"Abstract. {long_.replace('overshoot of the floor', 'over-' + chr(10) + 'shoot of the floor')}\n{long_}"
    expect("repeats, hyphenated at a line end", lambda: [str(r) for r in pc.repeated_sentences(wrapped)], (), False)
    once = f"Abstract. {short} Results. {long_}\nConclusions. {short} End."
    expect("repeats, once with the short clause twice", lambda: [str(r) for r in pc.repeated_sentences(once)], (), True)
    b, f = make(root)
    expect("repeats, no PDF", pc.check_repeats, (b,), False)

    # SOURCE_DATE_EPOCH: same epoch, same bytes (built a second apart); another epoch, other bytes.
    if shutil.which("pdflatex"):
        doc = os.path.join(root, "date")
        os.makedirs(doc)
        open(os.path.join(doc, "d.tex"), "w").write("\\documentclass{article}\\begin{document}\\today\\end{document}\n")

        def build(epoch):
            env = dict(os.environ, SOURCE_DATE_EPOCH=str(epoch), FORCE_SOURCE_DATE="1")
            subprocess.run(["pdflatex", "-interaction=nonstopmode", "d.tex"], cwd=doc, env=env, check=True,
                           stdout=subprocess.DEVNULL)
            return open(os.path.join(doc, "d.pdf"), "rb").read()

        first = build(1700000000)
        subprocess.run(["sleep", "1.1"], check=True)
        if build(1700000000) != first:
            failures.append("pdfTeX: the same SOURCE_DATE_EPOCH gave different bytes")
        if build(1800000000) == first:
            failures.append("pdfTeX: another SOURCE_DATE_EPOCH gave the same bytes (the date is not embedded)")
    else:
        failures.append("pdflatex not found")
    shutil.rmtree(root, ignore_errors=True)
    print("\n".join(failures) if failures else "paper checks: each passes on good input and fails on bad input")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
