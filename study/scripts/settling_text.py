"""The text of the runs whose batches ended at the settling limit (trade_settling.py writes it into the paper).

Batches are numbered from 1, as `dem run` numbers them in its log ("batch 1/9"): the run file's
/batches rows are indexed from 0, so row i is batch i + 1."""


def describe(items):
    """items: (case, seed, 0-based batch indices, batches) -> 'case seed s: batches 1, 4 of 8; ...' in LaTeX."""
    parts = [f"\\texttt{{{case.replace('_', chr(92) + '_')}}} seed {seed}: batch{'es' if len(idx) > 1 else ''} "
             f"{', '.join(str(i + 1) for i in idx)} of {n}" for case, seed, idx, n in items]
    return "; ".join(parts) if parts else "none"
