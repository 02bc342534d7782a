# A test-only list for tests/mutation/selftest.py: a mutant whose test sleeps, so that the self-test can
# interrupt the runner while the mutant is applied and check that the file is restored.
audit: selftest_slow
mutants:
  - id: SLOW
    file: study/scripts/claims.py
    original: "SATURATION_GAIN = 0.10\n"
    replacement: "SATURATION_GAIN = 0.20\n"
    python: tests/mutation/selftest/sleep_fixture.py
    why: a fixture for the interrupt check; its test sleeps until killed
