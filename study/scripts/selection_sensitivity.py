"""How much the model-selection threshold decides: the preferred model and the claim "hydrostatic" of each case
of a fits directory, recomputed for other thresholds from the deltas the case files keep.

Usage: /usr/bin/python3 study/scripts/selection_sensitivity.py FITS_DIR [FITS_DIR ...] [--thresholds 0,2,4,6,10]
e.g.   /usr/bin/python3 study/scripts/selection_sensitivity.py reproduction/ci/fits reproduction/quick/fits \
           reproduction/paper/fits

Each case file (janssen-fit case, docs/fit.md "Case JSON") keeps per repeat, for the bottom curve and the internal
profile, `selection/<modified>/delta` = criterion(Janssen) - criterion(modified) and
`<modified>/hydrostatic_depth_resolved`. From these, per threshold X:
* a modified model is justified in a repeat when delta > X (compare_to_janssen, src/fit/fit.cpp; a NaN or null
  delta is never justified);
* the case's preferred model (per source) is the rule of preferred_over_repeats, src/fit/case_analysis.cpp: a
  modified model justified in most repeats (2 j > n) and with l resolved in most repeats (2 r > n) is a candidate;
  of two candidates the one with the larger j, and at equal j the one with the larger mean delta over the case's
  repeats (its `summary/<source>/<modified>/mean_delta`; None unless every repeat has a finite delta); an exactly
  equal mean, or one that is None, keeps modified_hydrostatic; no candidate: janssen. The mean deltas do not
  depend on X, so only the counts move with it;
* the case's verdict of the claim "hydrostatic" is claims.case_hydrostatic (study/scripts/claims.py; docs/fit.md
  "Claims") on the profile's recomputed counts, and the claim over the cases is claims.rule_hydrostatic. Every
  case file of a fits directory is a cylinder case (the pipeline fits only those), as the claim's cases are.

At the threshold the files were fitted with (their settings/selection_threshold; 2 by default) the recomputation
must give the records' own per-repeat `justified`, repeat counts, mean deltas and `preferred`: a mismatch means the mirror is
wrong and the script stops (exit 1) naming the case, source and key; where the folder's results keep
generated/claims.json beside it, the claim's verdict there must be the recomputed one too. It prints per fits directory a table:
threshold -> the cases whose preferred model (bottom, profile) differs from the reference threshold's, and the
claim's count of cases with a region, without one, and its verdict.
"""
import argparse
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import claims  # noqa: E402  (the claim's rules; without Snakemake only the rules are defined)

MODIFIED = ("modified_hydrostatic", "modified_slope")  # the order of preferred_over_repeats: the first keeps a tie
SOURCES = ("bottom", "profile")
DEFAULT_THRESHOLDS = (0.0, 2.0, 4.0, 6.0, 10.0)


class MirrorMismatch(Exception):
    """The recomputation at the files' own threshold disagrees with what janssen-fit recorded."""


def justified(delta, threshold):
    """compare_to_janssen: delta > threshold; a missing (null) or NaN delta is never justified."""
    return delta is not None and not math.isnan(float(delta)) and float(delta) > threshold


def counts(case, source, threshold):
    """{model: (repeats justified at threshold, repeats with l resolved)} for one source of one case."""
    out = {}
    for m in MODIFIED:
        j = sum(justified(r["fits"][source]["selection"][m]["delta"], threshold) for r in case["repeats"])
        res = sum(bool(r["fits"][source][m]["hydrostatic_depth_resolved"]) for r in case["repeats"])
        out[m] = (j, res)
    return out


def mean_deltas(case, source):
    """{model: the mean over the case's repeats of its delta}, None unless every repeat's delta is finite
    (mean_delta_over_repeats: the sum in repeat order over n, as janssen-fit writes summary/<source>/<model>/mean_delta)."""
    out = {}
    for m in MODIFIED:
        deltas = [r["fits"][source]["selection"][m]["delta"] for r in case["repeats"]]
        finite = all(d is not None and math.isfinite(float(d)) for d in deltas)
        out[m] = sum(float(d) for d in deltas) / len(deltas) if finite and deltas else None
    return out


def case_preferred(model_counts, n, mean_delta):
    """The case's preferred model from {model: (justified, resolved)} over n repeats and {model: mean delta or None}
    (preferred_over_repeats): the candidates are justified and have l resolved in most repeats; of two, the larger
    count, at equal counts the larger mean delta; an equal or missing mean keeps modified_hydrostatic."""
    candidates = [m for m in MODIFIED if 2 * model_counts[m][0] > n and 2 * model_counts[m][1] > n]
    if not candidates:
        return "janssen"
    if len(candidates) == 1:
        return candidates[0]
    h, s = MODIFIED
    if model_counts[h][0] != model_counts[s][0]:
        return s if model_counts[s][0] > model_counts[h][0] else h
    mh, ms = mean_delta[h], mean_delta[s]
    return s if mh is not None and ms is not None and ms > mh else h


def case_claim(model_counts, n):
    """claims.case_hydrostatic on the profile's counts as janssen-fit's summary/profile would hold them."""
    return claims.case_hydrostatic({m: {"repeats_justified": j, "repeats_resolved": r}
                                    for m, (j, r) in model_counts.items()}, n)


def check_reproduces(name, case):
    """At the case's own threshold the mirror must give the recorded justified flags, counts and preferred."""
    threshold = float(case["settings"]["selection_threshold"])
    n = len(case["repeats"])
    if n != case["summary"]["n_repeats"]:
        raise MirrorMismatch(f"{name}: {n} repeats but summary/n_repeats is {case['summary']['n_repeats']}")
    for source in SOURCES:
        for i, r in enumerate(case["repeats"]):
            for m in MODIFIED:
                sel = r["fits"][source]["selection"][m]
                if justified(sel["delta"], threshold) != bool(sel["justified"]):
                    raise MirrorMismatch(f"{name}: repeats[{i}]/fits/{source}/selection/{m}: delta {sel['delta']} at "
                                         f"threshold {threshold:g} gives justified "
                                         f"{justified(sel['delta'], threshold)}, the record says {sel['justified']}")
        c = counts(case, source, threshold)
        md = mean_deltas(case, source)
        summary = case["summary"][source]
        for m in MODIFIED:
            recorded = (summary[m]["repeats_justified"], summary[m]["repeats_resolved"])
            if c[m] != recorded:
                raise MirrorMismatch(f"{name}: summary/{source}/{m}: (repeats_justified, repeats_resolved) "
                                     f"recomputed {c[m]}, recorded {recorded}")
            written = summary[m]["mean_delta"]
            if (written is None) != (md[m] is None) or (
                    written is not None and not math.isclose(float(written), md[m], rel_tol=1e-12, abs_tol=1e-12)):
                raise MirrorMismatch(f"{name}: summary/{source}/{m}/mean_delta: recomputed {md[m]}, "
                                     f"recorded {written}")
        mine = case_preferred(c, n, md)
        if mine != summary["preferred"]:
            raise MirrorMismatch(f"{name}: summary/{source}/preferred: the mirror gives {mine!r} at threshold "
                                 f"{threshold:g}, the record says {summary['preferred']!r}")
    return threshold


def check_claim(fits_dir, verdict):
    """Where the fits folder has its results' generated/claims.json beside it (a results or record folder), the
    claim's verdict at the reference threshold must be the one claims.py wrote; returns whether one was checked."""
    path = os.path.join(os.path.dirname(os.path.abspath(fits_dir)), "generated", "claims.json")
    if not os.path.exists(path):
        return False
    with open(path) as f:
        recorded = json.load(f)["verdicts"]["hydrostatic"]["verdict"]
    if recorded != verdict:
        raise MirrorMismatch(f"{path}: verdicts/hydrostatic/verdict is {recorded!r}, the recomputation at the "
                             f"reference threshold gives {verdict!r}")
    return True


def load(fits_dir):
    """{case name: case JSON} of fits_dir/*.json; each must keep its repeats and, per source and modified model, the
    summary's mean_delta (a file without it was written by a janssen-fit before the tie rule, whose `preferred` the
    mirror of the present rule cannot reproduce: refit it)."""
    paths = sorted(glob.glob(os.path.join(fits_dir, "*.json")))
    if not paths:
        raise SystemExit(f"{fits_dir}: no case files *.json")
    cases = {}
    for p in paths:
        with open(p) as f:
            case = json.load(f)
        if not case.get("repeats"):
            raise SystemExit(f"{p}: key 'repeats' is missing or empty; the thresholds are recomputed from the "
                             f"repeats' deltas, so a case file without them cannot be used")
        for source in SOURCES:
            for m in MODIFIED:
                if "mean_delta" not in case.get("summary", {}).get(source, {}).get(m, {}):
                    raise SystemExit(f"{p}: key 'summary/{source}/{m}/mean_delta' is missing; the file was written "
                                     f"by a janssen-fit before the case rule broke equal counts by the mean delta "
                                     f"(its 'preferred' follows the older rule): refit it with this janssen-fit")
        cases[os.path.splitext(os.path.basename(p))[0]] = case
    return cases


def study(cases, thresholds):
    """Per threshold: {"preferred": {case: (bottom, profile)}, "claim": (verdict, details)}, and the reference
    threshold (the files' own, checked to reproduce the records)."""
    refs = {check_reproduces(name, case) for name, case in cases.items()}
    if len(refs) != 1:
        raise SystemExit(f"the case files were fitted with different thresholds {sorted(refs)}: no one reference")
    out = {}
    for x in sorted(set(thresholds) | refs):
        preferred, per_case = {}, []
        for name, case in cases.items():
            n = len(case["repeats"])
            preferred[name] = tuple(case_preferred(counts(case, s, x), n, mean_deltas(case, s)) for s in SOURCES)
            per_case.append(case_claim(counts(case, "profile", x), n))
        out[x] = {"preferred": preferred, "claim": claims.majority(per_case),
                  "with_region": per_case.count(claims.HOLDS), "without": per_case.count(claims.FAILS),
                  "cases": len(per_case)}
    return out, refs.pop()


def evaluate(cases, x):
    """(per case (bottom, profile) preferred, claim verdict over the cases) at threshold x."""
    preferred = {name: tuple(case_preferred(counts(c, s, x), len(c["repeats"]), mean_deltas(c, s)) for s in SOURCES)
                 for name, c in cases.items()}
    verdict = claims.majority([case_claim(counts(c, "profile", x), len(c["repeats"])) for c in cases.values()])
    return preferred, verdict


def first_moves(cases, reference):
    """The smallest thresholds above the reference at which a preferred model moves (with the moves, as
    moved_cases writes them) and at which the claim's verdict moves (None: no threshold does). Justified flags
    change only where the threshold passes a delta (delta > X turns false at X = delta), and the mean deltas that
    break equal counts do not depend on X, so scanning the deltas above the reference finds both exactly."""
    deltas = sorted({float(r["fits"][s]["selection"][m]["delta"]) for c in cases.values() for r in c["repeats"]
                     for s in SOURCES for m in MODIFIED if justified(r["fits"][s]["selection"][m]["delta"], reference)})
    ref_preferred, ref_verdict = evaluate(cases, reference)
    model_move = claim_move = None
    for d in deltas:
        preferred, verdict = evaluate(cases, d)
        if model_move is None and preferred != ref_preferred:
            model_move = (d, moved_cases(ref_preferred, preferred))
        if claim_move is None and verdict != ref_verdict:
            claim_move = d
        if model_move is not None and claim_move is not None:
            break
    return model_move, claim_move


def moved_cases(reference, preferred):
    """"case B/P -> B'/P'" for each case whose (bottom, profile) preferred models differ from the reference's."""
    return [f"{c} {'/'.join(SHORT[m] for m in reference[c])} -> {'/'.join(SHORT[m] for m in p)}"
            for c, p in preferred.items() if p != reference[c]]


SHORT = {"janssen": "J", "modified_hydrostatic": "MH", "modified_slope": "MS"}


def table(fits_dir, result, reference):
    lines = [f"{fits_dir} (reference threshold {reference:g}; preferred as bottom/profile, "
             f"J janssen, MH modified_hydrostatic, MS modified_slope)",
             "| threshold | cases whose preferred model differs from the reference's | hydrostatic: with / without "
             "/ cases | verdict |", "|---|---|---|---|"]
    ref = result[reference]["preferred"]
    for x, r in result.items():
        moved = moved_cases(ref, r["preferred"])
        lines.append(f"| {x:g} | {', '.join(moved) if moved else 'none'} | {r['with_region']} / {r['without']} / "
                     f"{r['cases']} | {r['claim']} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fits_dirs", nargs="+", help="folders of janssen-fit case files (results/<profile>/fits)")
    ap.add_argument("--thresholds", default=",".join(f"{x:g}" for x in DEFAULT_THRESHOLDS),
                    help="comma-separated thresholds (default %(default)s)")
    args = ap.parse_args(argv)
    try:
        thresholds = [float(x) for x in args.thresholds.split(",")]
    except ValueError:
        raise SystemExit(f"--thresholds: {args.thresholds!r} is not a comma-separated list of numbers")
    if any(not math.isfinite(x) for x in thresholds):
        raise SystemExit(f"--thresholds: {args.thresholds!r} has a value that is not a finite number")
    for d in args.fits_dirs:
        try:
            cases = load(d)
            result, reference = study(cases, thresholds)
            checked = check_claim(d, result[reference]["claim"])
        except MirrorMismatch as e:
            print(f"{d}: the recomputation does not reproduce the records: {e}", file=sys.stderr)
            return 1
        print(table(d, result, reference))
        print(f"reproduces at threshold {reference:g}: every case's justified flags, counts and preferred models"
              + (", and generated/claims.json's hydrostatic verdict" if checked else
                 " (no generated/claims.json beside the folder: the claim's verdict not checked)"))
        model_move, claim_move = first_moves(cases, reference)
        moves = "none" if model_move is None else f"{model_move[0]:.3g} ({', '.join(model_move[1])})"
        print(f"smallest threshold above {reference:g} that moves a preferred model: {moves}; "
              f"that moves the claim's verdict: "
              f"{'none' if claim_move is None else f'{claim_move:.3g}'}")
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
