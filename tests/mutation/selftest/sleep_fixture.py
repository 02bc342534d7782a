"""A fixture of tests/mutation/selftest.py: a test that sleeps, so that the runner can be interrupted while a
mutant is applied. Run only through the runner by the self-test (its name keeps unittest discovery off it)."""
import time
import unittest


class Sleep(unittest.TestCase):
    def test_sleeps(self):
        time.sleep(120)
