#!/usr/bin/python3
"""Every Python source of the repository compiles with warnings as errors.

Python 3.11 (Debian 12) compiles an invalid escape in a plain string literal ("\\," or "\\%" in an f-string that
builds LaTeX) with only a DeprecationWarning, which nobody sees, and keeps the backslash; Python 3.12 warns
(SyntaxWarning) and a later version will refuse the file. So a script that works here could stop on a user's
newer Python: this check fails on such a literal now. Usage: python_compiles.py ROOT; prints one "FAIL: ..." line
per file and exits 1 if any, else prints the number of files checked."""
import os
import sys
import warnings

SKIP_DIRS = {".git", ".snakemake", "results", "__pycache__"}


def sources(root):
    for top, dirs, files in os.walk(root):
        # Fixtures (tests/repo/*_fixture) hold deliberate defects; they are checked as their own root.
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("build") and not d.endswith("_fixture"))
        for name in sorted(files):
            if name.endswith(".py"):
                yield os.path.join(top, name)


def main():
    root = sys.argv[1]
    failures, n = [], 0
    for path in sources(root):
        n += 1
        with open(path, encoding="utf-8") as f:
            text = f.read()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                compile(text, path, "exec")
            except (SyntaxError, Warning) as e:
                line = getattr(e, "lineno", None)
                failures.append(f"FAIL: {os.path.relpath(path, root)}" + (f":{line}" if line else "") + f": {e}")
    for f in failures:
        print(f)
    if failures:
        return 1
    print(f"{n} Python files compile with warnings as errors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
