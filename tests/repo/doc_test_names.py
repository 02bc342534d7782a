#!/usr/bin/python3
"""The tests the docs name exist.

README.md, docs/*.md and bench/BENCHMARKS.md name tests as evidence ("tested: `RollingLimiter.*`",
"(`tests/test_extremes.cpp`, `EnergyGrowthWithNoSourceStopsTheRun`)", "CTest `claims_rules`"). A test renamed
or deleted leaves the docs citing evidence that is gone. Checked, each in an inline code span:
* GoogleTest names `Suite.Name`, `Suite.*` and `Prefix/Suite.*` (Suite and Name start upper-case): a
  TEST/TEST_F/TEST_P(Suite, Name) (any name for `*`) in tests/ or bench/, and for a Prefix an
  INSTANTIATE_TEST_SUITE_P(Prefix, Suite, ...);
* a bare `CamelCaseName` in the same parenthesis or sentence right after a test file (`tests/....cpp` or
  `.py`, within 80 characters): a test, suite or unittest class of that name in that file;
* a name after "CTest" or "ctest" (`name`, `name_*`): an add_test(NAME ...) of a CMakeLists.txt (a name built
  from ${...} matches any text there).
Fails naming each test that does not exist and the doc that names it.

Usage: doc_test_names.py SOURCE_DIR [MIN_NAMES] [--expect FILE]   (fewer names found fails: default 40)
With --expect, passes only when the failures are exactly FILE's lines (the fixture: it must fail, and only there).
"""
import fnmatch
import glob
import os
import re
import sys

args = sys.argv[1:]
expect = None
if "--expect" in args:
    k = args.index("--expect")
    expect = [line for line in open(args[k + 1], encoding="utf-8").read().splitlines() if line.strip()]
    del args[k:k + 2]
source = os.path.abspath(args[0])
min_names = int(args[1]) if len(args) > 1 else 40
errors = []


def read(path):
    return open(path, encoding="utf-8", errors="replace").read()


docs = [p for p in [os.path.join(source, "README.md"), os.path.join(source, "bench", "BENCHMARKS.md")]
        if os.path.isfile(p)] + sorted(glob.glob(os.path.join(source, "docs", "*.md")))
code = {}
for pattern in ("tests/**/*.cpp", "tests/**/*.hpp", "tests/**/*.py", "bench/**/*.cpp"):
    for p in glob.glob(os.path.join(source, pattern), recursive=True):
        code[os.path.relpath(p, source)] = read(p)
all_code = "\n".join(code.values())
ctest_names = []  # add_test's names, with ${...} as `*`
for p in [os.path.join(source, "CMakeLists.txt")] + [q for top in ("src", "tests", "bench", "study") for q in
                                                     glob.glob(os.path.join(source, top, "**", "CMakeLists.txt"), recursive=True)]:
    if not os.path.isfile(p):
        continue
    ctest_names += [re.sub(r"\$\{[^}]*\}", "*", n) for n in re.findall(r"add_test\(\s*NAME\s+([^\s)]+)", read(p))]

GTEST = re.compile(r"`(?:([A-Z]\w*)/)?([A-Z]\w*)\.(\*|[A-Z]\w*)`")
FILE_THEN_NAME = re.compile(r"`?(tests/[\w/.-]+\.(?:cpp|py))`?[^`()\n]{0,80}?[(,]\s*`([A-Z][a-z]\w*)`")
CTEST = re.compile(r"\b(?:CTest|ctest)\s+`([\w.*-]+)`")


def defines_test(text, suite, name):
    name_re = r"\w+" if name == "*" else re.escape(name)
    return re.search(r"\bTEST(?:_F|_P)?\(\s*" + re.escape(suite) + r"\s*,\s*" + name_re + r"\s*\)", text) is not None


checked = 0
for doc in docs:
    rel = os.path.relpath(doc, source)
    text = read(doc)
    for prefix, suite, name in GTEST.findall(text):
        checked += 1
        shown = (prefix + "/" if prefix else "") + suite + "." + name
        if not defines_test(all_code, suite, name):
            errors.append(f"{rel} names the test `{shown}`, but no TEST/TEST_F/TEST_P({suite}, "
                          f"{'...' if name == '*' else name}) exists in tests/ or bench/")
        elif prefix and not re.search(r"INSTANTIATE_TEST_SUITE_P\(\s*" + re.escape(prefix) + r"\s*,\s*" +
                                      re.escape(suite) + r"\b", all_code):
            errors.append(f"{rel} names the test `{shown}`, but no INSTANTIATE_TEST_SUITE_P({prefix}, {suite}, ...) exists")
    for path, name in FILE_THEN_NAME.findall(text):
        checked += 1
        body = code.get(path)
        if body is None:
            errors.append(f"{rel} names the test `{name}` of {path}, which does not exist")
        elif not (re.search(r"\bTEST(?:_F|_P)?\(\s*(?:" + re.escape(name) + r"\s*,|\w+\s*,\s*" + re.escape(name) + r"\s*\))",
                            body) or re.search(r"^class\s+" + re.escape(name) + r"\b", body, re.M)):
            errors.append(f"{rel} names the test `{name}` of {path}, which defines no test, suite or class of that name")
    for name in CTEST.findall(text):
        checked += 1
        # The doc's `name_*` stands for some of the names; a CMake name `prefix_${x}` for any `prefix_...`.
        if not any(fnmatch.fnmatchcase(name, c) or fnmatch.fnmatchcase(c, name) for c in ctest_names):
            errors.append(f"{rel} names the CTest test `{name}`, which no add_test(NAME ...) of a CMakeLists.txt defines")
if checked < min_names:
    errors.append(f"only {checked} test names found in {[os.path.relpath(d, source) for d in docs]} "
                  f"(is the pattern still right?)")
if expect is not None:
    got = ["FAIL: " + e for e in errors]
    if got == expect:
        print(f"the {len(got)} expected failures, and no other")
        sys.exit(0)
    print("expected exactly:", *expect, "got:", *got, sep="\n")
    sys.exit(1)
for e in errors:
    print("FAIL:", e)
if errors:
    sys.exit(1)
print(f"all {checked} test names that {len(docs)} docs quote exist")
