"""The text of the runs whose batches ended at the settling limit (trade_settling.py writes it into the paper).

Batches are numbered from 1, as `dem run` numbers them in its log ("batch 1/9"): the run file's
/batches rows are indexed from 0, so row i is batch i + 1. Three or more consecutive batches read as a range
("2--9"), and the seeds of one case with the same batches are named together: the paper record's feeding protocol
listed "batches 2, 3, 4, 5, 6, 7, 8, 9 of 9" four times over, once per seed of the periodic box."""


def batch_ranges(numbers):
    """Sorted batch numbers -> '1, 4, 6--9': runs of three or more as a range, shorter ones one by one."""
    out, run = [], []
    for n in numbers:
        if run and n == run[-1] + 1:
            run.append(n)
            continue
        if run:
            out.append(run)
        run = [n]
    if run:
        out.append(run)
    return ", ".join(f"{r[0]}--{r[-1]}" if len(r) >= 3 else ", ".join(str(n) for n in r) for r in out)


def describe(items):
    """items: (case, seed, 0-based batch indices, batches) -> 'case seed s: batches 1, 4 of 8; ...' in LaTeX; the
    seeds of one case whose batches are the same share one entry ('case seeds 11 and 12: batches 2--9 of 9 each')."""
    groups = []  # (case, [seeds], idx, n), by case and seed
    for case, seed, idx, n in sorted(items, key=lambda item: (item[0], item[1])):
        key = (case, tuple(idx), n)
        if groups and (groups[-1][0], tuple(groups[-1][2]), groups[-1][3]) == key:
            groups[-1][1].append(seed)
        else:
            groups.append((case, [seed], list(idx), n))
    parts = []
    for case, seeds, idx, n in groups:
        name = case.replace("_", chr(92) + "_")
        who = (f"seed {seeds[0]}" if len(seeds) == 1 else
               f"seeds {', '.join(str(s) for s in seeds[:-1])} and {seeds[-1]}")
        each = " each" if len(seeds) > 1 else ""
        parts.append(f"\\texttt{{{name}}} {who}: batch{'es' if len(idx) > 1 else ''} "
                     f"{batch_ranges([i + 1 for i in idx])} of {n}{each}")
    return "; ".join(parts) if parts else "none"
