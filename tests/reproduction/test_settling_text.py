"""The paper's list of batches that ended at the settling limit (study/scripts/settling_text.py) numbers
batches from 1, as `dem run`'s log does, while the run file's rows are indexed from 0: a run whose first
batch settled and whose other eight did not must read "batches 2--9 of 9", never "1--8"; consecutive batches read
as a range and the seeds of one case with the same batches share one entry (the paper record listed "batches 2, 3,
4, 5, 6, 7, 8, 9 of 9" once per seed of the periodic box, four times).

Run: /usr/bin/python3 -m unittest discover -s tests/reproduction (CTest: reproduction_janssen_rules).
"""
import importlib.util
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location(
    "settling_text", os.path.join(HERE, "..", "..", "study", "scripts", "settling_text.py"))
st = importlib.util.module_from_spec(spec)
spec.loader.exec_module(st)


class Describe(unittest.TestCase):
    def test_rows_are_numbered_from_one(self):
        settled = [1, 0, 0, 0, 0, 0, 0, 0, 0]  # the paper run's periodic box: the first batch settled
        unmet = [i for i, s in enumerate(settled) if not s]
        text = st.describe([("periodic", 11, unmet, len(settled))])
        self.assertEqual(text, "\\texttt{periodic} seed 11: batches 2--9 of 9")

    def test_ranges_and_seeds_with_the_same_batches(self):
        self.assertEqual(st.batch_ranges([1, 2, 4, 6, 7, 8, 9]), "1, 2, 4, 6--9")
        unmet = list(range(1, 9))
        text = st.describe([("periodic", s, unmet, 9) for s in (13, 11, 14, 12)] + [("periodic", 15, [3], 9)])
        self.assertEqual(text, "\\texttt{periodic} seeds 11, 12, 13 and 14: batches 2--9 of 9 each; "
                               "\\texttt{periodic} seed 15: batch 4 of 9")
        # the same batches in another case are not merged across cases
        self.assertEqual(st.describe([("a", 11, [0, 1], 3), ("b", 11, [0, 1], 3)]),
                         "\\texttt{a} seed 11: batches 1, 2 of 3; \\texttt{b} seed 11: batches 1, 2 of 3")

    def test_one_batch_and_underscores_and_none(self):
        self.assertEqual(st.describe([("dt0_8", 12, [0], 5)]), "\\texttt{dt0\\_8} seed 12: batch 1 of 5")
        self.assertEqual(st.describe([]), "none")


if __name__ == "__main__":
    unittest.main()
