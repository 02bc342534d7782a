#!/usr/bin/python3
"""The command lines the docs show against the programs' own --help.

* README.md's table of programs gives each `dem` subcommand's synopsis: every option it shows exists, and every
  option the subcommand has is shown (a new option must reach the README); it has a row for `janssen-fit case`
  and for `janssen-fit study`, and every option they show exists.
* docs/scene.md's synopsis of `dem check` and `dem run` shows only options that exist.
* docs/fit.md's table of `janssen-fit case` options (with --name and --out of its synopsis) is every option of
  `case`, each with the default that --help gives; `study`'s options are named in its text.
Fails, naming each mismatch.

Usage: cli_doc.py DEM_EXE JANSSEN_FIT_EXE SOURCE_DIR
"""
import os
import re
import subprocess
import sys

dem, fit, source = sys.argv[1:4]
errors = []


def read(name):
    return open(os.path.join(source, name), encoding="utf-8").read()


def help_options(exe, sub):
    """{long option: default or None} from `exe sub --help` (CLI11: `-o,--out TEXT`, `--x FLOAT=2`)."""
    out = subprocess.run([exe, sub, "--help"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"FAIL: {exe} {sub} --help exited {out.returncode}")
    options = {}
    for line in out.stdout.splitlines():
        m = re.match(r"^\s+(?:-\w,)?(--[a-z-]+)(?:\s+(\S.*?))?(?:\s{2,}|$)", line)
        if m and m.group(1) != "--help":
            spec = m.group(2) or ""
            d = re.search(r"=(.+)$", spec)
            options[m.group(1)] = d.group(1).strip() if d else None
    if not options and sub != "xdmf":
        sys.exit(f"FAIL: no options found in {exe} {sub} --help (is the pattern still right?)")
    return options


def shown(synopsis):
    return set(re.findall(r"(--[a-z-]+)", synopsis))


readme = read("README.md")
rows = re.findall(r"^\| `dem (check|run|profile|xdmf) ([^`]*)` \|", readme, re.M)
if {r[0] for r in rows} != {"check", "run", "profile", "xdmf"}:
    errors.append(f"README.md: the table of programs shows {sorted(r[0] for r in rows)}, not check, run, profile, xdmf")
for sub, synopsis in rows:
    have = set(help_options(dem, sub))
    for o in sorted(shown(synopsis) - have):
        errors.append(f"README.md shows `dem {sub} ... {o}`, which dem {sub} --help does not have")
    for o in sorted(have - shown(synopsis)):
        errors.append(f"dem {sub} has {o}, which README.md's table of programs does not show")

# janssen-fit's rows in the same table (a user with only README.md must find the fitter): one for case and one for
# study, and every option a row shows is one its --help has.
fit_rows = re.findall(r"^\| `janssen-fit (case|study) ([^`]*)` \|", readme, re.M)
if sorted(r[0] for r in fit_rows) != ["case", "study"]:
    errors.append(f"README.md: the table of programs shows janssen-fit {sorted(r[0] for r in fit_rows)}, not case and study")
for sub, synopsis in fit_rows:
    for o in sorted(shown(synopsis) - set(help_options(fit, sub))):
        errors.append(f"README.md shows `janssen-fit {sub} ... {o}`, which janssen-fit {sub} --help does not have")

scene_doc = read("docs/scene.md")
for sub, synopsis in re.findall(r"^dem (check|run)\s+(SCENE.*)$", scene_doc, re.M):
    for o in sorted(shown(synopsis) - set(help_options(dem, sub))):
        errors.append(f"docs/scene.md shows `dem {sub} ... {o}`, which dem {sub} --help does not have")

fit_doc = read("docs/fit.md")
table = re.search(r"^\| option of `case` \| default \| meaning \|\n\|[-|]+\|\n((?:\|.*\n)+)", fit_doc, re.M)
if not table:
    sys.exit("FAIL: docs/fit.md: no table '| option of `case` | default | meaning |'")
documented = {}
for line in table.group(1).splitlines():
    cells = [c.strip() for c in line.strip("|").split(" | ")]
    m = re.match(r"`(--[a-z-]+)[^`]*`", cells[0])
    documented[m.group(1)] = cells[1].strip("`")
case_synopsis = re.search(r"^janssen-fit case (.*)$", fit_doc, re.M).group(1)
have = help_options(fit, "case")
for o in sorted(shown(case_synopsis)):
    documented.setdefault(o, None)
for o, default in sorted(documented.items()):
    if o not in have:
        errors.append(f"docs/fit.md documents janssen-fit case {o}, which --help does not have")
    elif default is not None and have[o] is not None and default != have[o]:
        errors.append(f"docs/fit.md gives janssen-fit case {o} the default {default!r}, --help {have[o]!r}")
for o in sorted(set(have) - set(documented)):
    errors.append(f"janssen-fit case has {o}, which docs/fit.md does not document")
study_text = fit_doc.split("`study` takes", 1)[1].split("\n\n", 1)[0] + re.search(r"^janssen-fit study (.*)$", fit_doc, re.M).group(1)
for o in sorted(set(help_options(fit, "study")) - shown(study_text)):
    errors.append(f"janssen-fit study has {o}, which docs/fit.md does not name")

for e in errors:
    print("FAIL:", e, file=sys.stderr)
if errors:
    sys.exit(1)
print(f"the command lines of README.md, docs/scene.md and docs/fit.md agree with --help "
      f"({len(rows)} dem subcommands, {len(documented)} janssen-fit case options)")
