# A test-only list for tests/mutation/selftest.py: one mutant of claims.py, listed twice. Its fixture test sees it
# only when MUTATION_SELFTEST_LANE=scalar is set, so it must be killed with the `env` key and survive without it
# (the second entry, argued equivalent for the fixture), as a kick mutant is seen only at DEM_SIMD=baseline.
audit: selftest_env
mutants:
  - id: ENV1
    file: study/scripts/claims.py
    original: "SATURATION_GAIN = 0.10\n"
    replacement: "SATURATION_GAIN = 0.20\n"
    python: tests/mutation/selftest/env_fixture.py
    env: {MUTATION_SELFTEST_LANE: scalar}
    why: the runner must set the mutant's environment for its tests
  - id: ENV2
    file: study/scripts/claims.py
    original: "SATURATION_GAIN = 0.10\n"
    replacement: "SATURATION_GAIN = 0.20\n"
    python: tests/mutation/selftest/env_fixture.py
    why: without the environment the fixture's test cannot see the mutant
    equivalent: the fixture's test checks the threshold only on the scalar lane (MUTATION_SELFTEST_LANE unset here)
