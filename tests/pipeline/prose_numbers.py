#!/usr/bin/env python3
"""Lint: no number typed into the prose of paper/paper.tex. Every number of the text must be a generated macro.

What counts as prose: the body after \\begin{document}, without comments, mathematics ($...$, \\[...\\],
\\(...\\) and the equation-like environments), the arguments of commands that take labels, keys, files or
lengths (\\cite, \\ref, \\label, \\input, \\includegraphics, \\script, ...), optional arguments [...] and
float placements. A digit left in what remains is an error, unless a pattern of the allow-list (one Python
regular expression per line, # comments; tests/pipeline/prose_numbers_allow.txt) covers it: each pattern is
cut out of the prose before the check, so it excuses only what it matches.

Usage: prose_numbers.py PAPER.tex [ALLOW_LIST]   exit 0 clean, 1 typed numbers found (each listed), 2 usage.
"""
import re
import sys

MATH_ENVIRONMENTS = ("equation", "equation*", "align", "align*", "gather", "gather*", "multline", "multline*", "eqnarray")
# Commands whose (first) brace argument is not prose.
NON_PROSE_ARGUMENTS = ("cite", "citet", "citep", "citealt", "citeauthor", "citeyear", "ref", "eqref", "pageref",
                       "label", "input", "include", "includegraphics", "script", "texttt", "url", "href",
                       "bibliography", "bibliographystyle", "usepackage", "documentclass", "setcounter",
                       "vspace", "hspace", "resizebox", "begin", "end", "newcommand", "renewcommand",
                       "setlength", "addtolength", "cline", "multicolumn")


def blank(match):
    """Replaces a match by spaces and its newlines, so line numbers stay right."""
    return re.sub(r"[^\n]", " ", match.group(0))


def prose_of(tex):
    body_start = tex.find("\\begin{document}")
    head = tex[:body_start] if body_start >= 0 else ""
    body = tex[body_start:] if body_start >= 0 else tex
    body = re.sub(r"(?<!\\)%[^\n]*", blank, body)  # comments
    for env in MATH_ENVIRONMENTS:
        e = re.escape(env)
        body = re.sub(rf"\\begin\{{{e}\}}.*?\\end\{{{e}\}}", blank, body, flags=re.S)
    body = re.sub(r"\\\[.*?\\\]", blank, body, flags=re.S)
    body = re.sub(r"\\\(.*?\\\)", blank, body, flags=re.S)
    body = re.sub(r"(?<!\\)\$\$.*?(?<!\\)\$\$", blank, body, flags=re.S)
    body = re.sub(r"(?<!\\)\$.*?(?<!\\)\$", blank, body, flags=re.S)
    names = "|".join(NON_PROSE_ARGUMENTS)
    # \command*[opt]{arg}: the brace and bracket arguments that follow it directly (\resizebox{..}{..},
    # \begin{minipage}[t]{0.49\textwidth}).
    body = re.sub(rf"\\(?:{names})\*?(?:\[[^\]]*\]|\{{[^{{}}]*\}})+", blank, body)
    body = re.sub(r"\[[^\]\n]*\]", blank, body)  # optional arguments and float placements
    body = re.sub(r"\\[A-Za-z]+", blank, body)  # macro names (some hold digit words, never digits)
    return "\n" * head.count("\n") + body


def typed_numbers(tex, allow):
    """(line number, line) of each prose line with a digit left once the allow-list's matches are cut out
    (a pattern excuses only the text it matches, not the rest of its line)."""
    found = []
    for number, line in enumerate(prose_of(tex).split("\n"), start=1):
        for p in allow:
            line = p.sub(" ", line)
        if re.search(r"\d", line):
            found.append((number, tex.split("\n")[number - 1].strip()))
    return found


def read_allow_list(path):
    if not path:
        return []
    patterns = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                patterns.append(re.compile(line))
    return patterns


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        tex = f.read()
    found = typed_numbers(tex, read_allow_list(argv[2] if len(argv) == 3 else None))
    for number, line in found:
        print(f"{argv[1]}:{number}: a number typed into the prose (make it a generated macro): {line}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
