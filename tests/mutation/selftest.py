"""Checks tests/mutation/run.py itself, without building C++: on a copy of study/scripts and tests/claims in a
temporary git repository it runs the test-only lists in tests/mutation/selftest/ and asserts that

- the two real mutants of claims.py are reported killed, each by the Python test that the docs name, and the one
  argued equivalent wrongly on purpose (a tie counted as a majority) is reported killed and as a disagreement,
  with exit 1, in the printed lines, the summary and the TSV;
- claims.py is restored byte for byte after the run, and after a run interrupted by SIGTERM while a mutant is
  applied (exit 130);
- a mutant's `env` reaches its tests (a fixture test that sees the mutant only under that environment kills
  it with the key and not without it), and a malformed `env` is refused naming the mutant;
- a file with uncommitted changes, and an original text that does not occur exactly once, are refused before
  anything is applied (exit 2, naming the mutant and the file).

Run: /usr/bin/python3 tests/mutation/selftest.py (CTest: mutation.runner_selftest, labels unit and mutation_fast).
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
RUNNER = os.path.join(HERE, "run.py")
FIXTURES = os.path.join(HERE, "selftest")
CLAIMS = os.path.join("study", "scripts", "claims.py")


def git(tree, *args):
    subprocess.run(["git", "-C", tree, *args], check=True, capture_output=True,
                   env=dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@t", GIT_COMMITTER_NAME="t",
                            GIT_COMMITTER_EMAIL="t@t"))


class Runner(unittest.TestCase):
    def setUp(self):
        self.tree = tempfile.mkdtemp(prefix="mutation-selftest-")
        self.addCleanup(shutil.rmtree, self.tree)
        for d in ("study/scripts", "tests/claims", "tests/mutation/selftest"):
            shutil.copytree(os.path.join(ROOT, d), os.path.join(self.tree, d),
                            ignore=shutil.ignore_patterns("__pycache__"))
        git(self.tree, "init", "-q")
        git(self.tree, "add", "-A")
        git(self.tree, "commit", "-q", "-m", "fixture")
        with open(os.path.join(self.tree, CLAIMS), "rb") as f:
            self.claims_bytes = f.read()

    def run_runner(self, *args, **kw):
        return subprocess.run([sys.executable, RUNNER, "--root", self.tree, *args], capture_output=True,
                              text=True, timeout=300, **kw)

    def claims_now(self):
        with open(os.path.join(self.tree, CLAIMS), "rb") as f:
            return f.read()

    def test_kills_and_the_wrong_equivalent_is_a_disagreement(self):
        out = os.path.join(self.tree, "results.tsv")
        r = self.run_runner("--lists", os.path.join(FIXTURES, "mutants.yaml"), "--out", out)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        lines = {line.split("\t")[0]: line for line in r.stdout.splitlines() if line.startswith("S")}
        self.assertRegex(lines["S1"], r"^S1\tkilled\t[^\t]*Agreement\.test_intervals_wider_than_twenty_percent")
        self.assertNotIn("DISAGREES", lines["S1"])
        self.assertRegex(lines["S2"], r"^S2\tkilled\t[^\t]*Validations\.test_periodic_tolerances_are_five_and_one")
        self.assertRegex(lines["S3"], r"^S3\tkilled\t[^\t]*Majority\.test_half_is_not_a_majority.*DISAGREES: "
                                      r"argued equivalent, but a test kills it")
        self.assertIn("selftest: 3 mutants run: 2 killed, 0 equivalent (survived as argued), 0 survived, "
                      "0 build-failed; 1 disagree with the list", r.stdout)
        with open(out) as f:
            rows = [line.rstrip("\n").split("\t") for line in f]
        self.assertEqual(rows[0][:7], ["id", "audit", "file", "expected", "status", "agrees", "killed_by"])
        self.assertEqual([(r[0], r[3], r[4], r[5]) for r in rows[1:]],
                         [("S1", "killed", "killed", "yes"), ("S2", "killed", "killed", "yes"),
                          ("S3", "equivalent", "killed", "no")])
        self.assertEqual(self.claims_now(), self.claims_bytes)
        git(self.tree, "diff", "--exit-code")

    def test_an_interrupted_run_restores_the_file(self):
        p = subprocess.Popen([sys.executable, RUNNER, "--root", self.tree, "--no-baseline", "--lists",
                              os.path.join(FIXTURES, "slow.yaml"), "--out", os.path.join(self.tree, "r.tsv")],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        while self.claims_now() == self.claims_bytes:  # wait until the mutant is applied
            self.assertLess(time.monotonic(), deadline, "the runner never applied the mutant")
            self.assertIsNone(p.poll(), "the runner ended before applying the mutant")
            time.sleep(0.02)
        self.assertIn(b"SATURATION_GAIN = 0.20", self.claims_now())
        time.sleep(0.5)  # inside the sleeping test
        p.send_signal(signal.SIGTERM)
        stdout, stderr = p.communicate(timeout=60)
        self.assertEqual(p.returncode, 130, stdout + stderr)
        self.assertIn("the file is restored", stderr)
        self.assertEqual(self.claims_now(), self.claims_bytes)

    def test_the_env_key_sets_the_environment_of_the_mutants_tests(self):
        r = self.run_runner("--lists", os.path.join(FIXTURES, "env.yaml"), "--out", os.path.join(self.tree, "e.tsv"))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        lines = {line.split("\t")[0]: line for line in r.stdout.splitlines() if line.startswith("ENV")}
        self.assertRegex(lines["ENV1"], r"^ENV1\tkilled\t[^\t]*Lane\.test_the_threshold_is_checked_on_the_scalar")
        self.assertRegex(lines["ENV2"], r"^ENV2\tsurvived\t")
        self.assertNotIn("DISAGREES", r.stdout)
        self.assertEqual(self.claims_now(), self.claims_bytes)
        listed = self.run_runner("--lists", os.path.join(FIXTURES, "env.yaml"), "--list")
        self.assertIn("with MUTATION_SELFTEST_LANE=scalar", listed.stdout)
        bad = os.path.join(self.tree, "badenv.yaml")
        with open(bad, "w") as f:
            f.write("audit: bad\nmutants:\n"
                    "  - {id: B3, file: study/scripts/claims.py, original: 'SATURATION_GAIN = 0.10', replacement: x,"
                    " python: tests/claims/test_claims.py, env: [DEM_SIMD], why: fixture}\n")
        r = self.run_runner("--lists", bad)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("mutant #1 (B3): 'env' must map variable names to strings or numbers", r.stderr)

    def test_a_dirty_file_is_refused_naming_the_mutant_and_the_file(self):
        with open(os.path.join(self.tree, CLAIMS), "ab") as f:
            f.write(b"# an uncommitted edit\n")
        dirty = self.claims_now()
        r = self.run_runner("--lists", os.path.join(FIXTURES, "mutants.yaml"), "--only", "S2")
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("mutant S2: study/scripts/claims.py has uncommitted changes", r.stderr)
        self.assertEqual(self.claims_now(), dirty)

    def test_an_original_text_not_found_once_is_refused(self):
        bad = os.path.join(self.tree, "bad.yaml")
        with open(bad, "w") as f:
            f.write("audit: bad\nmutants:\n"
                    "  - {id: B1, file: study/scripts/claims.py, original: 'no such text', replacement: x,"
                    " python: tests/claims/test_claims.py, why: fixture}\n"
                    "  - {id: B2, file: study/scripts/claims.py, original: 'import', replacement: x,"
                    " python: tests/claims/test_claims.py, why: fixture}\n")
        for only, count in (("B1", "0"), ("B2", "(?:[2-9]|[1-9][0-9]+)")):
            r = self.run_runner("--lists", bad, "--only", only)
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            self.assertRegex(r.stderr, rf"mutant {only}: its original text occurs {count} times in "
                                       r"study/scripts/claims.py \(expected exactly once\)")
        self.assertEqual(self.claims_now(), self.claims_bytes)

    def test_check_passes_on_lists_that_apply_and_names_the_first_that_does_not(self):
        good = self.run_runner("--lists", os.path.join(FIXTURES, "mutants.yaml"), "--check")
        self.assertEqual(good.returncode, 0, good.stdout + good.stderr)
        self.assertRegex(good.stdout, r"^\d+ mutants of 1 audits apply to ")
        # An edit that moves a listed text (here: the text of the fixture's first mutant removed from the file).
        first = yaml.safe_load(open(os.path.join(FIXTURES, "mutants.yaml")))["mutants"][0]
        with open(os.path.join(self.tree, first["file"]), "r+", encoding="utf-8") as f:
            text = f.read().replace(first["original"], "")
            f.seek(0)
            f.truncate()
            f.write(text)
        moved = self.run_runner("--lists", os.path.join(FIXTURES, "mutants.yaml"), "--check")
        self.assertEqual(moved.returncode, 2, moved.stdout + moved.stderr)
        self.assertIn(f"mutant {first['id']}: its original text occurs 0 times", moved.stderr)
        # A Python test file that is gone (its mutant's text occurs once, so the refusal is the test file's).
        bad = os.path.join(self.tree, "gone.yaml")
        text = open(os.path.join(self.tree, CLAIMS)).read()
        unique = next(line for line in text.splitlines() if line.startswith("def ") and text.count(line) == 1)
        with open(bad, "w") as f:
            f.write("audit: gone\nmutants:\n"
                    f"  - {{id: P1, file: study/scripts/claims.py, original: {unique!r}, replacement: x,"
                    " python: tests/claims/no_such_test.py, why: fixture}\n")
        gone = self.run_runner("--lists", bad, "--check")
        self.assertEqual(gone.returncode, 2, gone.stdout + gone.stderr)
        self.assertIn("mutant P1: its Python test file tests/claims/no_such_test.py does not exist", gone.stderr)


if __name__ == "__main__":
    unittest.main()
