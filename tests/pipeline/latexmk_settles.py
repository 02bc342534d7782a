#!/usr/bin/python3
"""latexmk with the paper's settings (paper/latexmkrc, the call of rule paper) reruns LaTeX until the labels are
settled even when two passes rewrite the .aux within one second at the same size.

latexmk (4.79) takes a file it has read for unchanged when its time, in whole seconds, and its size are what it
saw before, without computing its md5. The ci paper's second and third passes wrote paper.aux at the same size (a
label's page moving from 3 to 4) within one second in 13 of 100 perturbed rebuilds on 2 shared cores, and latexmk
stopped with the log still saying "Label(s) may have changed" (pipeline_paper_checks failed once). The rule's rc
file makes each pass end in a second of its own (paper/latexmkrc).

The case is made on purpose here: a document whose only label is on page 2 in the first pass and on page 1 from
the second on (a page break only while the label is undefined), so that its .aux changes once at the same size;
a stand-in pdflatex first on PATH runs the real one, starts the first pass at the start of a second (the two
short passes then fall into it) and returns from the second pass only in the next second (where latexmk then
looks at the files). With the rule's settings the build must take three passes and end settled. The same build
with the rule's old call (no rc file) must stop after two passes with the warning in the log whenever the two
passes did fall into one second: that shows the check failing on the old behaviour.
"""
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RC = os.path.join(ROOT, "paper", "latexmkrc")
RULE_CALL = ["latexmk", "-norc", "-r", RC, "moves.tex"]  # study/rules/paper.smk, rule paper
OLD_CALL = ["latexmk", "-norc", "-pdf", "-bibtex", "-interaction=nonstopmode", "-halt-on-error", "moves.tex"]
ATTEMPTS = 5  # tries to fit the old call's two passes into one second (each about a second)

DOCUMENT = r"""\documentclass{article}
\begin{document}
\makeatletter\@ifundefined{r@moves}{\null\newpage}{}\makeatother
\section{Moves}\label{moves}
Section~\ref{moves} is on page~\pageref{moves}.
\end{document}
"""

# The stand-in pdflatex: one line per pass (pass number, its start and the .aux's time after it in ns, the .aux's size).
SHIM = r"""#!/usr/bin/python3
import math, os, subprocess, sys, time
log = os.environ["SHIM_LOG"]
n = 1 + (sum(1 for _ in open(log)) if os.path.exists(log) else 0)
def into_next_second(margin):
    now = time.time()
    time.sleep(math.floor(now) + 1 + margin - now)
if n == 1:
    into_next_second(0.01)
start = time.time_ns()
rc = subprocess.call([os.environ["REAL_PDFLATEX"]] + sys.argv[1:])
st = os.stat("moves.aux")
with open(log, "a") as f:
    f.write(f"{n} {start} {st.st_mtime_ns} {st.st_size}\n")
if n == 2:
    into_next_second(0.05)
sys.exit(rc)
"""


def build(call):
    """Runs call on the document in a fresh folder; returns (exit status, [(pass, start ns, aux time ns, aux size)],
    final log, latexmk's output)."""
    with tempfile.TemporaryDirectory() as work:
        shim_dir = os.path.join(work, "shim")
        os.mkdir(shim_dir)
        with open(os.path.join(shim_dir, "pdflatex"), "w") as f:
            f.write(SHIM)
        os.chmod(os.path.join(shim_dir, "pdflatex"), 0o755)
        with open(os.path.join(work, "moves.tex"), "w") as f:
            f.write(DOCUMENT)
        env = dict(os.environ, PATH=shim_dir + os.pathsep + os.environ["PATH"],
                   REAL_PDFLATEX=shutil.which("pdflatex"), SHIM_LOG=os.path.join(work, "passes"))
        proc = subprocess.run(call, cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, errors="replace")
        passes = []
        if os.path.exists(env["SHIM_LOG"]):
            passes = [tuple(int(x) for x in line.split()) for line in open(env["SHIM_LOG"])]
        log_path = os.path.join(work, "moves.log")
        log = open(log_path, errors="replace").read() if os.path.exists(log_path) else ""
        return proc.returncode, passes, log, proc.stdout


def failures(rc, passes, log):
    """What is wrong with a build of the document: it needs exactly three passes and must end settled."""
    out = []
    if rc != 0:
        out.append(f"latexmk exited {rc}")
    if "Label(s) may have changed" in log:
        out.append(f"the final log says 'Label(s) may have changed' after {len(passes)} passes")
    if len(passes) != 3:
        out.append(f"{len(passes)} pdflatex passes; the document needs 3 (its label on page 2, then on page 1, "
                   "then settled)")
    return out


def seconds(passes):
    """The seconds in which the passes wrote the .aux."""
    return [p[2] // 1_000_000_000 for p in passes]


def main():
    for tool in ("latexmk", "pdflatex"):
        if shutil.which(tool) is None:
            print(f"{tool} not found (scripts/install-deps.sh pipeline installs it)")
            return 1
    status = 0
    rc, passes, log, out = build(RULE_CALL)
    bad = failures(rc, passes, log)
    secs = seconds(passes)
    # What the rc file promises, whatever the machine's speed: each pass starts in a later second than the one in
    # which the pass before wrote the .aux (so a rewrite of it gets another time).
    starts = [p[1] // 1_000_000_000 for p in passes]
    if any(start <= sec for sec, start in zip(secs, starts[1:])):
        bad.append(f"passes started in seconds {starts} and wrote moves.aux in seconds {secs}: each must start "
                   "in a later second than the one in which the pass before wrote it")
    if bad:
        status = 1
        print("the rule's call (paper/latexmkrc):\n  " + "\n  ".join(bad) + "\n" + out[-3000:])
    else:
        print(f"the rule's call: {len(passes)} passes, settled; passes started in seconds {starts}, "
              f"wrote the .aux in {secs}")

    # The old call: the same build must fail the check whenever its first two passes fell into one second.
    exercised = 0
    for attempt in range(1, ATTEMPTS + 1):
        rc, passes, log, out = build(OLD_CALL)
        secs = seconds(passes)
        if len(secs) < 2 or secs[0] != secs[1]:
            print(f"old call, attempt {attempt}: passes 1 and 2 wrote the .aux in seconds {secs[:2]}, not one")
            continue
        exercised += 1
        bad = failures(rc, passes, log)
        if not bad:
            status = 1
            print(f"old call, attempt {attempt}: two passes in second {secs[0]} and still settled after "
                  f"{len(passes)} passes: latexmk now sees a same-second rewrite, and paper/latexmkrc's account "
                  "of the failure is out of date")
        else:
            print(f"old call, attempt {attempt}: passes 1 and 2 in one second -> fails as expected: " + "; ".join(bad))
        break
    if not exercised:
        print(f"old call: no attempt of {ATTEMPTS} fitted two passes into one second (a slow or loaded machine); "
              "the old behaviour was not exercised")
    return status


if __name__ == "__main__":
    sys.exit(main())
