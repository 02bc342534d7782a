#!/usr/bin/python3
"""Replays the project's mutation audits: each listed one-edit mutant is applied to the working tree, the
targets it touches are rebuilt, the tests that should kill it are run, and the file is restored.

A mutant list (tests/mutation/*.yaml; one list per audit: engine.yaml the engine's physics, io.yaml input, output,
resume and the exit codes, fit.yaml the fitter and its verdict scripts, pipeline.yaml the paper's wording, the
figures' selection, the trade table's marks and the study configuration's checks) holds, per mutant: its id, the file, the exact
original text (it must occur exactly once in the file), its replacement, the build targets to rebuild (none
for a Python mutant), the tests expected to kill it (`ctest`: a regex for `ctest -R`; or `python`: a test file
run with `python3 -m unittest`, optionally narrowed with `k`: unittest's -k pattern, or a list of them),
optionally `env`: a mapping of environment variables set for its tests (e.g. DEM_SIMD: baseline, for a mutant
of the scalar path that the run-time dispatch would not take; the baseline run of those tests gets the same
environment), and a one-line `why`.
An argued equivalent carries `equivalent: <reason>` instead of the expectation that a test kills it.

For each selected mutant the runner records `killed` (with the tests that failed), `survived` or
`build-failed`. A non-equivalent mutant that is not killed, or an equivalent one that a test kills, disagrees
with the list: the runner then exits 1. Before any mutant it refuses a file with uncommitted changes (the
restore must give back the committed bytes) and an original text that does not occur exactly once, and it
runs each selected test set once on the unmutated tree (the baseline: a test that already fails kills
nothing). The file is always restored, on an error, Ctrl-C or SIGTERM too (try/finally), and the touched
targets are rebuilt from the restored sources at the end, so the build directory holds no mutant.

Run (from anywhere):
  /usr/bin/python3 tests/mutation/run.py --build build                 # every list
  /usr/bin/python3 tests/mutation/run.py --build build --audit engine  # one audit (engine, io, fit, pipeline)
  /usr/bin/python3 tests/mutation/run.py --build build --only E03      # one mutant
  /usr/bin/python3 tests/mutation/run.py --list                        # what the lists hold
  /usr/bin/python3 tests/mutation/run.py --check                       # do the lists still apply to the tree?
(--check: every file exists, every original text occurs exactly once and every Python test file exists; nothing
is built, run or edited. The ctest mutation.lists_apply runs it, so an edit that moves a listed text is found
when it is made, not at the next replay.)
Results: a TSV (--out, default BUILD/mutation/results.tsv) and one summary line per audit.
"""
import argparse
import glob
import os
import re
import signal
import subprocess
import sys
import time

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PYTHON = "/usr/bin/python3"
REQUIRED = ("id", "file", "original", "replacement", "why")


class ListError(Exception):
    """A mutant list that cannot be run as written (names the mutant and the file)."""


class Interrupted(Exception):
    pass


def _on_signal(signum, frame):
    raise Interrupted(f"signal {signum}")


def load_lists(paths):
    """The mutants of every list, each with its audit's name; refuses a malformed entry naming it."""
    mutants, seen = [], {}
    for path in paths:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
        if not isinstance(doc, dict) or "audit" not in doc or not isinstance(doc.get("mutants"), list):
            raise ListError(f"{path}: expected a mapping with 'audit' and a list 'mutants'")
        for i, m in enumerate(doc["mutants"]):
            where = f"{path}: mutant #{i + 1}" + (f" ({m.get('id')})" if isinstance(m, dict) and "id" in m else "")
            if not isinstance(m, dict):
                raise ListError(f"{where}: expected a mapping")
            missing = [k for k in REQUIRED if k not in m]
            if missing:
                raise ListError(f"{where}: missing key(s) {', '.join(missing)}")
            unknown = set(m) - set(REQUIRED) - {"build", "ctest", "python", "k", "env", "equivalent"}
            if unknown:
                raise ListError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}")
            if ("ctest" in m) == ("python" in m):
                raise ListError(f"{where}: give exactly one of 'ctest' (a regex) and 'python' (a test file)")
            if "ctest" in m and not isinstance(m.get("build"), list):
                raise ListError(f"{where}: a ctest mutant needs 'build', the list of targets to rebuild ([] for none)")
            env = m.get("env", {})
            if not isinstance(env, dict) or not all(isinstance(k, str) and isinstance(v, (str, int, float))
                                                    and not isinstance(v, bool) for k, v in env.items()):
                raise ListError(f"{where}: 'env' must map variable names to strings or numbers, got {env!r}")
            if m["original"] == m["replacement"]:
                raise ListError(f"{where}: the replacement is the original text")
            if m["id"] in seen:
                raise ListError(f"{where}: id {m['id']} already used in {seen[m['id']]}")
            seen[m["id"]] = path
            mutants.append(dict(m, audit=str(doc["audit"]), list=path, build=list(m.get("build") or []),
                                env={k: str(v) for k, v in env.items()}))
    return mutants


def check_applicable(root, mutants, use_git):
    """Every file clean in git and every original text present exactly once; raises naming the mutant."""
    for m in mutants:
        path = os.path.join(root, m["file"])
        if not os.path.isfile(path):
            raise ListError(f"mutant {m['id']}: file {m['file']} does not exist")
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
        count = text.count(m["original"])
        if count != 1:
            raise ListError(f"mutant {m['id']}: its original text occurs {count} times in {m['file']} "
                            f"(expected exactly once): {m['original']!r}")
        if use_git:
            status = subprocess.run(["git", "-C", root, "status", "--porcelain", "--", m["file"]],
                                    capture_output=True, text=True, check=True).stdout
            if status.strip():
                raise ListError(f"mutant {m['id']}: {m['file']} has uncommitted changes ({status.strip()}); "
                                f"the runner restores files to their bytes and refuses to start on a dirty one")


def build(build_dir, targets, log):
    if not targets:
        return True
    r = subprocess.run(["cmake", "--build", build_dir, "--target", *targets, "-j2"],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log.write(r.stdout)
    return r.returncode == 0


def run_tests(m, root, build_dir, timeout, log):
    """Runs the mutant's tests; returns (passed, failed test names, whether any test ran)."""
    if "ctest" in m:
        cmd = ["ctest", "--test-dir", build_dir, "-R", m["ctest"], "-j2", "--timeout", str(timeout)]
        cwd = root
    else:
        test = os.path.join(root, m["python"])
        cmd = [PYTHON, "-m", "unittest", "discover", "-s", os.path.dirname(test), "-p",
               os.path.basename(test), "-v"]
        ks = m.get("k") or []
        for k in ([ks] if isinstance(ks, str) else ks):
            cmd += ["-k", str(k)]
        cwd = os.path.dirname(test)
    try:
        r = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=timeout * 4, env=dict(os.environ, **m.get("env", {})))
    except subprocess.TimeoutExpired as e:
        log.write(str(e.stdout or ""))
        return False, ["(timed out)"], True
    log.write(r.stdout)
    if "ctest" in m:
        ran = not re.search(r"No tests were found", r.stdout)
        # "  460 - Suite.Test/param  # GetParam() = param (Failed)": the name is the first word after the number
        failed = re.findall(r"^\s*\d+ - (\S+)", r.stdout.split("The following tests FAILED:")[-1], re.M) \
            if "The following tests FAILED:" in r.stdout else []
    else:
        ran = bool(re.search(r"^Ran [1-9]\d* tests?", r.stdout, re.M))
        # "test_x (module.Class.test_x) ... FAIL" (Python 3.11; "(module.Class)" before): Class.test_x
        failed = re.findall(r"^(\w+) \(([\w.]+)\)[^\n]*\.\.\. (?:FAIL|ERROR)", r.stdout, re.M)
        failed = [".".join([p for p in cls.split(".") if p != name][-1:] + [name]) for name, cls in failed]
        if r.returncode != 0 and not failed:
            failed = ["(unittest error)"]
    if r.returncode != 0 and not failed:
        failed = ["(non-zero exit)"]
    return r.returncode == 0, failed, ran


def apply_and_test(m, root, build_dir, timeout, log):
    """Applies one mutant, rebuilds, tests, and always restores the file's bytes."""
    path = os.path.join(root, m["file"])
    with open(path, "rb") as f:
        original_bytes = f.read()
    mutated = original_bytes.decode("utf-8").replace(m["original"], m["replacement"], 1).encode("utf-8")
    try:
        with open(path, "wb") as f:
            f.write(mutated)
        log.write(f"\n===== {m['id']} ({m['file']}){''.join(f' {k}={v}' for k, v in m['env'].items())} =====\n")
        if not build(build_dir, m["build"], log):
            return "build-failed", []
        passed, failed, ran = run_tests(m, root, build_dir, timeout, log)
        if not ran:
            raise ListError(f"mutant {m['id']}: its tests matched nothing ({m.get('ctest') or m.get('python')})")
        return ("survived", []) if passed else ("killed", failed)
    finally:
        with open(path, "wb") as f:
            f.write(original_bytes)
        with open(path, "rb") as f:
            if f.read() != original_bytes:
                sys.exit(f"FATAL: {m['file']} could not be restored; restore it with git checkout -- {m['file']}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", help="the CMake build directory (needed for C++ mutants and ctest)")
    p.add_argument("--root", default=DEFAULT_ROOT, help="the source tree to mutate (default: this checkout)")
    p.add_argument("--lists", nargs="+", help="mutant lists (default: tests/mutation/*.yaml under --root)")
    p.add_argument("--audit", action="append", help="run only this audit (repeatable)")
    p.add_argument("--only", action="append", help="run only this mutant id (repeatable)")
    p.add_argument("--list", action="store_true", help="print the selected mutants and exit")
    p.add_argument("--check", action="store_true",
                   help="check that the selected mutants apply to the tree (files, original texts, Python test "
                        "files) and exit; edits and builds nothing")
    p.add_argument("--out", help="results TSV (default BUILD/mutation/results.tsv, or ./mutation-results.tsv)")
    p.add_argument("--timeout", type=int, default=600, help="ctest's per-test timeout in seconds (default 600)")
    p.add_argument("--no-baseline", action="store_true", help="skip the run of the tests on the unmutated tree")
    p.add_argument("--no-git", action="store_true", help="do not check the files against git (a tree without one)")
    a = p.parse_args(argv)

    root = os.path.abspath(a.root)
    lists = a.lists or sorted(glob.glob(os.path.join(root, "tests", "mutation", "*.yaml")))
    try:
        mutants = load_lists(lists)
    except (ListError, yaml.YAMLError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if a.audit:
        unknown = set(a.audit) - {m["audit"] for m in mutants}
        if unknown:
            print(f"error: no audit {', '.join(sorted(unknown))} in the lists (audits: "
                  f"{', '.join(sorted({m['audit'] for m in mutants}))})", file=sys.stderr)
            return 2
        mutants = [m for m in mutants if m["audit"] in a.audit]
    if a.only:
        unknown = set(a.only) - {m["id"] for m in mutants}
        if unknown:
            print(f"error: no mutant {', '.join(sorted(unknown))} in the selected lists", file=sys.stderr)
            return 2
        mutants = [m for m in mutants if m["id"] in a.only]
    if a.list:
        for m in mutants:
            expect = f"equivalent: {m['equivalent']}" if "equivalent" in m else \
                f"killed by {m.get('ctest') or m['python'] + (' -k ' + str(m['k']) if m.get('k') else '')}"
            env = "".join(f" with {k}={v}" for k, v in m["env"].items())
            print(f"{m['id']}\t{m['audit']}\t{m['file']}\t{expect}{env}\t{m['why']}")
        return 0
    if a.check:
        try:
            check_applicable(root, mutants, use_git=False)
            for m in mutants:
                if m.get("python") and not os.path.isfile(os.path.join(root, m["python"])):
                    raise ListError(f"mutant {m['id']}: its Python test file {m['python']} does not exist")
        except ListError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        print(f"{len(mutants)} mutants of {len({m['audit'] for m in mutants})} audits apply to {root}")
        return 0
    if any("ctest" in m for m in mutants) and not a.build:
        print("error: --build is needed: the selected mutants include ones run through ctest", file=sys.stderr)
        return 2
    build_dir = os.path.abspath(a.build) if a.build else None
    try:
        check_applicable(root, mutants, use_git=not a.no_git)
    except ListError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2

    out = a.out or (os.path.join(build_dir, "mutation", "results.tsv") if build_dir else "mutation-results.tsv")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    log_path = os.path.splitext(out)[0] + ".log"
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _on_signal)
    targets = sorted({t for m in mutants for t in m["build"]})
    rows, code = [], 0
    with open(log_path, "w", encoding="utf-8") as log:
        try:
            if not build(build_dir, targets, log):
                print(f"error: the unmutated tree does not build ({log_path})", file=sys.stderr)
                return 2
            if not a.no_baseline:
                done = set()
                for m in mutants:
                    key = (m.get("ctest"), m.get("python"), str(m.get("k")), tuple(sorted(m["env"].items())))
                    if key in done:
                        continue
                    done.add(key)
                    passed, failed, ran = run_tests(m, root, build_dir, a.timeout, log)
                    if not ran or not passed:
                        print(f"error: baseline: the tests of {m['id']} "
                              f"{'match nothing' if not ran else 'fail on the unmutated tree: ' + ', '.join(failed)}"
                              f" ({log_path})", file=sys.stderr)
                        return 2
            for m in mutants:
                t0 = time.monotonic()
                status, failed = apply_and_test(m, root, build_dir, a.timeout, log)
                seconds = time.monotonic() - t0
                equivalent = "equivalent" in m
                agrees = (status == "survived") if equivalent else (status == "killed")
                if not agrees:
                    code = 1
                row = dict(id=m["id"], audit=m["audit"], file=m["file"], expected="equivalent" if equivalent
                           else "killed", status=status, agrees="yes" if agrees else "no",
                           killed_by=",".join(failed), seconds=f"{seconds:.0f}")
                rows.append(row)
                note = "" if agrees else ("  DISAGREES: argued equivalent, but a test kills it" if equivalent
                                          else "  DISAGREES: listed as killed")
                print(f"{m['id']}\t{status}\t{row['killed_by'] or '-'}\t{row['seconds']} s{note}", flush=True)
        except Interrupted as e:
            print(f"interrupted ({e}); the file is restored", file=sys.stderr)
            code = 130
        except KeyboardInterrupt:
            print("interrupted; the file is restored", file=sys.stderr)
            code = 130
        except ListError as e:
            print(f"error: {e}", file=sys.stderr)
            code = 2
        finally:
            touched = sorted({t for r in rows for m in mutants if m["id"] == r["id"] for t in m["build"]})
            if touched and not build(build_dir, touched, log):
                print("warning: rebuilding the restored sources failed; rebuild before testing", file=sys.stderr)
    with open(out, "w", encoding="utf-8") as f:
        cols = ["id", "audit", "file", "expected", "status", "agrees", "killed_by", "seconds"]
        f.write("\t".join(cols) + "\n")
        for r in rows:
            f.write("\t".join(r[c] for c in cols) + "\n")
    for audit in dict.fromkeys(m["audit"] for m in mutants):
        rs = [r for r in rows if r["audit"] == audit]
        count = lambda **kw: sum(all(r[k] == v for k, v in kw.items()) for r in rs)
        print(f"{audit}: {len(rs)} mutants run: {count(expected='killed', status='killed')} killed, "
              f"{count(expected='equivalent', status='survived')} equivalent (survived as argued), "
              f"{count(expected='killed', status='survived')} survived, {count(status='build-failed')} build-failed; "
              f"{count(agrees='no')} disagree with the list; {sum(int(r['seconds']) for r in rs)} s")
    print(f"results: {out}")
    return code


if __name__ == "__main__":
    sys.exit(main())
