#!/usr/bin/python3
"""Every section citation of the repository lands on a section of the doc it names.

Code, tests, scripts, figures, the paper and the docs cite the docs by section. A renumbered or renamed section
leaves such a citation pointing at nothing, or at a section about something else; this check catches the
first kind.
Scanned: the text files under src/, tests/, bench/, study/, figures/, paper/, docs/ and README.md (not the
fixtures under tests/repo/, nor build outputs). Two kinds of citation:

* By number: "§N", "§N.M" (and "section N.M" right after a doc name, as in "docs/physics.md, section 5.8").
  It resolves when the doc has a Markdown heading numbered N or N.M ("## 5. Janssen theory", "### 5.8 Why").
  A lowercase letter after the number ("§6.1c") names a lettered item of that section: the section must hold
  "(c)". An item of a numbered list is cited as "§10 (item 6)": "§N.M" always names a heading.
  Which doc a number belongs to, first rule that applies:
  1. the doc named right after it: "§5.5 of docs/physics.md";
  2. the nearest doc name before it on its line, unless a ")", ";" or sentence end comes between them:
     "docs/physics.md §2.5, §2.8" (both physics.md); not "(docs/run-file.md): for ... (§2.4)";
  3. otherwise docs/physics.md: the project's convention (docs/physics.md, top: "Code comments cite it as
     `docs/physics.md §N`"), and the only doc with numbered sections. A bare "§5.8" in any file, docs
     included, is physics.md's §5.8. A doc named on an earlier line does not carry over: in prose it names
     another doc a sentence before ("... docs/scene.md. ... each case of §4" means physics.md's §4).
  A citation of an outside work is not checked: the "§" follows a publication year with at most a title
  between ("Burnham & Anderson 2002, §2.2", "Johnson (1985), Contact Mechanics §11.4"), and that year is
  nearer than any doc name. A "§" followed by no number or capitalised name ("§ in the table", a marker) is
  not a citation.
* By name: a quoted name right after a doc name (it may go on on the next line): "docs/run-file.md, \"The
  checkpoint\"", 'docs/fit.md "Analyses"', 'docs/fit.md ("Analyses")', "docs/fit.md's \"Case summary\"",
  LaTeX's \\texttt{docs/physics.md}, ``Time step'', and chains ("Statistics" and "Analyses"); also
  "§ Stability limit" (a capitalised name after "§": in the doc named as for numbers, else in the doc it is
  written in, else docs/physics.md). A name resolves when a heading of that doc, or a bold paragraph label
  of it ("**Resolved over repeats.** ..."), begins with it as whole words, ignoring case, backticks and
  emphasis. A row of a table is no heading: cite its section and name the row unquoted.
Headings and labels inside fenced code blocks do not count. Whether the section says what the citing code
does is not checked here (a reader's job); that it exists is.

Usage: section_citations.py SOURCE_DIR [MIN_CITATIONS]   (default 150: fewer citations found fails, so that a
       broken pattern cannot pass by finding none)
       section_citations.py SOURCE_DIR --expect FILE   (passes only if the failures are exactly FILE's lines:
       the fixture, tests/repo/section_citation_fixture)
"""
import os
import re
import sys

SCANNED = ["src", "tests", "bench", "study", "figures", "paper", "docs"]
SUFFIXES = (".cpp", ".hpp", ".h", ".py", ".sh", ".md", ".txt", ".yaml", ".yml", ".smk", ".tex", ".cmake", ".in")
DEFAULT_DOC = "docs/physics.md"

DOC = re.compile(r"(?<![\w/.-])(docs/[\w-]+\.md|README\.md)")
YEAR = re.compile(r"\b(1[89]\d\d|20\d\d)[a-z]?\)?,?(?:\s+[A-Z][A-Za-z ]*?)?,?\s*$")
NUMBER = re.compile(r"§\s?(\d+(?:\.\d+)*)([a-z]?)(?![\w.]*\d)")
SECTION_WORD = re.compile(r"(docs/[\w-]+\.md)\}?,?\s+section\s+(\d+(?:\.\d+)*)")
NAMED_SIGN = re.compile(r"§\s([A-Z][\w' -]*[\w'])")
OF_DOC = re.compile(r"^\s*of\s*(?://|#|\*)?\s*(?:\\texttt\{)?(docs/[\w-]+\.md|README\.md)")
# After a doc name: ", " / "'s " / "}, " and then one quoted name or several joined by "and" or ",".
OPEN_CLOSE = [('\\"', '\\"'), ('"', '"'), ("``", "''"), ("“", "”"), ("‘", "’"), ("'", "'")]


def normalise(text):
    text = re.sub(r"[`*_]", "", text)
    return " ".join(text.casefold().split())


def parse_doc(path):
    """Numbered sections {number: body text} and the names (headings and bold labels) of a Markdown doc."""
    numbered, names = {}, []
    current = None
    fenced = False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            continue
        heading = re.match(r"^#{1,6}\s+(.*)$", line)
        if heading:
            title = heading.group(1).strip()
            number = re.match(r"(\d+(?:\.\d+)*)\.?\s+(.*)$", title)
            if number:
                current = number.group(1)
                numbered[current] = ""
                title = number.group(2)
            else:
                current = None
            names.append(normalise(title))
            continue
        label = re.match(r"^\s*(?:[*-]\s+)?\*\*([^*]+)\*\*", line)
        if label:
            names.append(normalise(label.group(1)))
        # A ## section's body includes its ### subsections: "§6.1c" looks in 6.1 only, "§6" anywhere in 6.
        if current is not None:
            for number in numbered:
                if current == number or current.startswith(number + "."):
                    numbered[number] += line
    return numbered, names


def name_resolves(name, names):
    want = normalise(name).rstrip(".")
    return any(n == want or (n.startswith(want) and not n[len(want)].isalnum()) for n in names)


def quoted_after(text):
    """The quoted names at the start of text (after a doc name), or []."""
    found = []
    rest = text
    # A separator first: a quote right after the name closes a string literal ("README.md").
    lead = re.match(r"^\}?(?:'s)?(?:,\s*|\s+)(?:(?://|#|\*)\s*)?\(?", rest)
    if not lead:
        return found
    rest = rest[lead.end():]
    while True:
        for opener, closer in OPEN_CLOSE:
            if rest.startswith(opener):
                end = rest.find(closer, len(opener))
                if end > len(opener):
                    found.append(rest[len(opener):end])
                    rest = rest[end + len(closer):]
                    break
        else:
            return found
        joiner = re.match(r"^,?\s+and\s+|^,\s*", rest)
        if not joiner or not any(rest[joiner.end():].startswith(o) for o, _ in OPEN_CLOSE):
            return found
        rest = rest[joiner.end():]


def source_files(root):
    paths = [os.path.join(root, "README.md")] if os.path.exists(os.path.join(root, "README.md")) else []
    for top in SCANNED:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            rel = os.path.relpath(folder, root)
            dirs[:] = sorted(d for d in dirs if d not in ("__pycache__", "build", ".snakemake")
                             and not (rel == os.path.join("tests", "repo") and d.endswith("_fixture")))
            for f in sorted(files):
                if f.endswith(SUFFIXES) or f in ("CMakeLists.txt", "Makefile"):
                    paths.append(os.path.join(folder, f))
    return paths


def check(root):
    docs = {}

    def doc(name):
        if name not in docs:
            path = os.path.join(root, name)
            docs[name] = parse_doc(path) if os.path.exists(path) else None
        return docs[name]

    failures, count = [], 0
    listing = os.environ.get("SECTION_CITATIONS_LIST")  # set: print every citation found, with its doc
    for path in source_files(root):
        rel = os.path.relpath(path, root)
        try:
            lines = open(path, encoding="utf-8").read().split("\n")
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(lines, 1):
            where = f"{rel}:{number}"
            docs_here = [(m.start(), m.group(1)) for m in DOC.finditer(line)]
            nxt = lines[number] if number < len(lines) else ""

            def owner(pos, end):
                after = line[end:] + ("\n" + nxt if line[end:].strip() == "" or line[end:].strip() == "of" else "")
                of = OF_DOC.match(after.replace("\n", " "))
                if of:
                    return of.group(1)
                before = [(p, d) for p, d in docs_here if p < pos]
                year = YEAR.search(line[:pos])
                if year and year.start() > max([p for p, _ in before], default=-1):
                    return None  # an outside work
                if before and not re.search(r"[);]|[.:]\s", line[before[-1][0]:pos].replace(before[-1][1], "")):
                    return before[-1][1]
                return DEFAULT_DOC

            for m in NUMBER.finditer(line):
                target = owner(m.start(), m.end())
                if target is None:
                    if listing:
                        print(f"{where}: outside work {line[max(0, m.start() - 30):m.end()].strip()}")
                    continue
                count += 1
                section, item = m.group(1), m.group(2)
                if listing:
                    print(f"{where}: {target} §{section}{item}")
                parsed = doc(target)
                cited = f"{target} §{section}{item}"
                if parsed is None:
                    failures.append(f"{where}: cites {cited}, but {target} does not exist")
                elif section not in parsed[0]:
                    failures.append(f"{where}: cites {cited}, but {target} has no section {section}")
                elif item and f"({item})" not in parsed[0][section]:
                    failures.append(f"{where}: cites {cited}, but §{section} of {target} has no item ({item})")
            for m in SECTION_WORD.finditer(line):
                count += 1
                if listing:
                    print(f"{where}: {m.group(1)} section {m.group(2)}")
                parsed = doc(m.group(1))
                if parsed is None or m.group(2) not in parsed[0]:
                    failures.append(f"{where}: cites {m.group(1)} section {m.group(2)}, which it does not have")
            for m in NAMED_SIGN.finditer(line):
                target = owner(m.start(), m.end())
                if target is None:
                    continue
                if target == DEFAULT_DOC and not any(p < m.start() for p, _ in docs_here) and rel.startswith("docs/"):
                    target = rel  # "§ Stability limit" in docs/scene.md: its own paragraph
                name = re.split(r"\s+(?:with|of|in|and|for)\s+", m.group(1))[0]
                count += 1
                if listing:
                    print(f"{where}: {target} § {name}")
                parsed = doc(target)
                if parsed is None or not name_resolves(name, parsed[1]):
                    failures.append(f"{where}: cites {target} § {name}, which is no heading of it")
            for m in DOC.finditer(line):
                # A name may go on on the next line (its comment marker dropped).
                following = line[m.end():].rstrip() + " " + re.sub(r"^\s*(?://+|#+|\*|%)?\s*", "", nxt)
                for name in quoted_after(following):
                    count += 1
                    if listing:
                        print(f'{where}: {m.group(1)} "{name}"')
                    parsed = doc(m.group(1))
                    if parsed is None:
                        failures.append(f'{where}: cites {m.group(1)}, "{name}", but {m.group(1)} does not exist')
                    elif not name_resolves(name, parsed[1]):
                        failures.append(f'{where}: cites {m.group(1)}, "{name}", which is no heading of it')
    return failures, count


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    root = os.path.abspath(sys.argv[1])
    failures, count = check(root)
    for f in failures:
        print("FAIL: " + f)
    if len(sys.argv) > 3 and sys.argv[2] == "--expect":
        expected = [l for l in open(sys.argv[3], encoding="utf-8").read().splitlines() if l.strip()]
        got = ["FAIL: " + f for f in failures]
        if got != expected:
            print("the failures above are not those expected:")
            for line in expected:
                print(("  " if line in got else "- missing: ") + line)
            for line in got:
                if line not in expected:
                    print("- unexpected: " + line)
            sys.exit(1)
        print(f"the fixture fails exactly as expected ({len(failures)} dangling of {count} citations)")
        return
    minimum = int(sys.argv[2]) if len(sys.argv) > 2 else 150
    if count < minimum:
        print(f"FAIL: only {count} section citations found (expected at least {minimum}: is the pattern right?)")
        sys.exit(1)
    if failures:
        print(f"{len(failures)} of {count} section citations do not resolve")
        sys.exit(1)
    print(f"all {count} section citations resolve")


if __name__ == "__main__":
    main()
