# A test-only list for tests/mutation/selftest.py: three Python mutants of claims.py whose killing tests are
# Python tests, and one of them argued equivalent wrongly on purpose (the runner must report the disagreement).
audit: selftest
mutants:
  - id: S1
    file: study/scripts/claims.py
    original: "AGREEMENT_MAX_WIDTH = 0.2\n"
    replacement: "AGREEMENT_MAX_WIDTH = 0.4\n"
    python: tests/claims/test_claims.py
    k: Agreement
    why: the agreement rule's 20 % width limit doubled lets uninformative intervals agree
  - id: S2
    file: study/scripts/claims.py
    original: "abs(bottom_ratio - 1) < 0.01"
    replacement: "abs(bottom_ratio - 1) < 0.05"
    python: tests/claims/test_claims.py
    k: Validations
    why: the periodic check's 1 % bottom tolerance widened to 5 %
  - id: S3
    file: study/scripts/claims.py
    original: "    if 2 * holding > n:\n"
    replacement: "    if 2 * holding >= n:\n"
    python: tests/claims/test_claims.py
    k: Majority
    why: a tie counted as a majority
    equivalent: WRONG ON PURPOSE (the self-test's fixture) - Majority.test_half_is_not_a_majority kills it
