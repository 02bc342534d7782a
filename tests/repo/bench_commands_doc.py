#!/usr/bin/python3
"""The benchmark commands the docs quote against the scripts' own --help.

README.md, docs/*.md, bench/BENCHMARKS.md and the Makefile quote commands of bench/'s scripts (`bench/NAME.sh` or
`bench/NAME.py` in an inline code span, an indented code block or a recipe line). For every quoted command:
* the script exists (a rename or a move must carry the docs along);
* every option it shows (`--reps`, `--scene`, ...) is one the script's --help names: an option dropped or renamed
  leaves the quoted command failing for a user who copies it.
And for every script under bench/ (bench/*.sh, bench/*.py, bench/liggghts/*.sh and *.py):
* `--help` prints a usage message on stdout and exits 0, before it checks any prerequisite (no build needed);
* an unknown option (`--no-such-option`) exits non-zero and names that option or prints the usage on stderr.
Python scripts run under /usr/bin/python3 (Debian's, with h5py and numpy), as the docs show them.
With BUILD_DIR set, the bench programs bench_packing, fill_profile and wall_trace (BUILD_DIR/bench/) are held to
the same two answers.
Fails, naming each mismatch.

Usage: bench_commands_doc.py SOURCE_DIR [MIN_COMMANDS]   (fewer quoted commands found fails: default 50)
"""
import glob
import os
import re
import subprocess
import sys

source = os.path.abspath(sys.argv[1])
min_commands = int(sys.argv[2]) if len(sys.argv) > 2 else 50
errors = []
SCRIPT = re.compile(r"(?<![\w./-])(bench/[\w./-]+\.(?:sh|py))\b")
OPTION = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*)")


def read(name):
    return open(os.path.join(source, name), encoding="utf-8").read()


def quoted_commands(name, text):
    """[(script, the rest of its command)] from a Markdown file or the Makefile."""
    pieces = []
    text = re.sub(r"\\\n\s*", " ", text)  # a trailing backslash continues the line
    if name.endswith(".md"):
        # The lines of fenced and indented code blocks, and the
        # inline code spans of the rest (a span may wrap to the next line, not past a paragraph).
        fenced = re.findall(r"^```[^\n]*\n(.*?)^```", text, flags=re.M | re.S)
        prose = re.sub(r"^```[^\n]*\n.*?^```", "", text, flags=re.M | re.S)
        for block in fenced + re.findall(r"^(?:    |\t)(.*)$", prose, flags=re.M):
            pieces += block.splitlines()
        prose = re.sub(r"^(    |\t).*$", "", prose, flags=re.M)
        for paragraph in re.split(r"\n\s*\n", prose):
            pieces += re.findall(r"`([^`]+)`", paragraph)
    else:
        pieces += re.findall(r"^\t(.*)$", text, flags=re.M)
    commands = []
    for piece in pieces:
        piece = piece.replace("\n", " ")
        matches = list(SCRIPT.finditer(piece))
        for k, m in enumerate(matches):
            end = matches[k + 1].start() if k + 1 < len(matches) else len(piece)
            # The command ends at a comment, a pipe or the next command.
            rest = re.split(r"\s#|\||;|&&", piece[m.end():end])[0]
            commands.append((m.group(1), rest))
    return commands


def run_script(path, *args):
    exe = ["/usr/bin/python3", path] if path.endswith(".py") else ["bash", path]
    try:
        return subprocess.run(exe + list(args), capture_output=True, text=True, timeout=60, cwd=source,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None


helps = {}


def help_text(script):
    if script not in helps:
        out = run_script(os.path.join(source, script), "--help")
        if out is None:
            errors.append(f"{script} --help: did not finish within 60 s")
            helps[script] = None
        elif out.returncode != 0 or not out.stdout.strip():
            errors.append(f"{script} --help: exit {out.returncode}, {len(out.stdout)} characters on stdout "
                          f"(expected a usage message and exit 0); stderr: {out.stderr.strip()[:200]!r}")
            helps[script] = None
        else:
            helps[script] = out.stdout
    return helps[script]


docs = ["README.md", "bench/BENCHMARKS.md", "Makefile"] + sorted(
    os.path.relpath(p, source) for p in glob.glob(os.path.join(source, "docs", "*.md")))
checked = 0
for name in docs:
    for script, rest in quoted_commands(name, read(name)):
        checked += 1
        if not os.path.isfile(os.path.join(source, script)):
            errors.append(f"{name} quotes `{script}{rest}`, but {script} does not exist")
            continue
        text = help_text(script)
        if text is None:
            continue
        known = set(OPTION.findall(text))
        for option in OPTION.findall(rest):
            if option not in known:
                errors.append(f"{name} quotes `{script}{rest.rstrip()}`: {script} --help names no option {option}")
if checked < min_commands:
    errors.append(f"only {checked} quoted commands found in {docs} (is the pattern still right?)")

scripts = sorted(os.path.relpath(p, source) for pattern in ("bench/*.sh", "bench/*.py", "bench/liggghts/*.sh",
                                                             "bench/liggghts/*.py")
                 for p in glob.glob(os.path.join(source, pattern))
                 if open(p, encoding="utf-8").read(2) == "#!")  # not bench/common.sh, which is sourced
for script in scripts:
    help_text(script)
    out = run_script(os.path.join(source, script), "--no-such-option")
    if out is None:
        errors.append(f"{script} --no-such-option: did not finish within 60 s (expected a refusal at once)")
    elif out.returncode == 0 or not ("--no-such-option" in out.stderr or "usage" in out.stderr.lower()):
        errors.append(f"{script} --no-such-option: exit {out.returncode}, stderr {out.stderr.strip()[:200]!r} "
                      "(expected a non-zero exit and an error naming the option or the usage)")

# The bench programs the docs quote as build/bench/NAME (with BUILD_DIR, the build to run them from): the same
# two answers, from their CLI11 command lines.
build = os.environ.get("BUILD_DIR")
# Each with its required arguments (CLI11 names a missing one before an unexpected one); nothing runs.
scene = os.path.join(source, "study", "scenes", "cylinder.yaml")
required = {"bench_packing": [scene, "no-such.data"], "fill_profile": [scene], "wall_trace": [scene, "--csv", "x.csv"]}
programs = sorted(required) if build else []
for program in programs:
    path = os.path.join(build, "bench", program)
    if not os.path.isfile(path):
        errors.append(f"{path}: not built (BUILD_DIR={build})")
        continue
    out = subprocess.run([path, "--help"], capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    if out.returncode != 0 or "Usage:" not in out.stdout:
        errors.append(f"build/bench/{program} --help: exit {out.returncode}, stdout {out.stdout.strip()[:120]!r} "
                      "(expected a usage message and exit 0)")
    out = subprocess.run([path] + required[program] + ["--no-such-option"], capture_output=True, text=True, timeout=60,
                         stdin=subprocess.DEVNULL)
    if out.returncode == 0 or "--no-such-option" not in out.stderr:
        errors.append(f"build/bench/{program} --no-such-option: exit {out.returncode}, stderr "
                      f"{out.stderr.strip()[:200]!r} (expected a non-zero exit and an error naming the option)")

for e in errors:
    print("FAIL:", e)
if errors:
    sys.exit(1)
print(f"{checked} quoted commands of {len(helps)} scripts match their --help; {len(scripts)} scripts and "
      f"{len(programs)} programs give --help and refuse an unknown option")
