#!/usr/bin/python3
"""Checks a new run of a study profile against its reproduction record (reproduction/<profile>/).

    /usr/bin/python3 study/scripts/check_reproduction.py --record reproduction/ci --results results/ci

Both directories hold the fitter's case JSON files under fits/ (janssen-fit/case/1, docs/fit.md). From each
case file it takes the key numbers of KEY_NUMBERS below, one value per repeat, and compares the new run's
mean over repeats with the record's. The rule (docs/reproduction.md gives its reasoning):

  For key number q of case c, with record repeats x_1..x_n and new repeats y_1..y_m (on the key's scale:
  the logarithm for the positive, multiplicative quantities sigma_sat and lambda, the value itself otherwise),
      t = (mean(y) - mean(x)) / max(s_q * sqrt(1/n + 1/m), floor)
  where s_q is the repeat scatter of q pooled over the cases of both runs,
      s_q^2 = (SS_record + SS_new) / (nu_record + nu_new),  SS = sum_c sum_r (x_cr - mean_c)^2,
      nu = sum_c (n_c - 1),
  and floor = 1e-6 (on the key's scale). The number is OUTSIDE the record's scatter when
      |t| > t_crit = Student-t quantile at 1 - alpha / (2 M) with nu_record + nu_new degrees of freedom.
  The scatter itself must agree: F = (SS_new / nu_new) / (SS_record / nu_record) within the F(nu_new,
  nu_record) quantiles at alpha / (2 M) and 1 - alpha / (2 M). M is the number of value and scatter
  comparisons of the whole check and alpha = 0.05: a new run whose physics is the record's (another
  realisation of the same packings) fails the check with probability at most alpha (Bonferroni). A number
  the record gives a status for ("not resolved" in every repeat, or resolved in only some) is compared as
  that status: the new run must give the same one.

  A repeat resolves a number where the fitter wrote one (not null) and, for the Janssen sigma_sat and lambda
  (bottom and internal), where that fit's lambda is usable (janssen-fit's lambda_usable, docs/fit.md
  "Usable λ": converged, off the solver's bounds and determined by the data). A lambda that is not usable is the
  bound's number (10^4 z_max for a hydrostatic curve) or one the data do not fix, with sigma_sat = gamma lambda:
  compared as a number it would pass as "identical" or fail on the bound's scatter, and its log would enter the
  pooled scatter s_q. It is skipped as a number and compared as a status; the report says so and why. A number
  usable in every repeat of one run and not in some repeat of the other fails the check (status changed): the
  reproduction lost or gained a resolution, and the case summary's sigma_sat and lambda, reported only where every
  repeat's lambda is usable, changed with it. Not usable in some repeats of both runs passes, whichever repeats
  (their counts may differ): the case reports "not resolved" in both, and which marginal fill resolves lambda is
  itself a realisation, as the numbers are.

Exit status: 0 every number is within the record's scatter; 1 at least one is outside it, changed status,
or a case is missing on one side; 2 bad input (a missing directory or file, a file that is not a case JSON,
a key number missing from a file, a record without repeat scatter).
"""
import argparse
import glob
import json
import math
import os
import sys

from scipy import stats

# The key numbers, and where each lives in a case JSON. `path` is taken in every element of the case file's
# "repeats" array (one value per repeat; a null there makes that repeat "not resolved"), or `compute` makes
# the value from that element. Edit this table (only) when the fitter's JSON changes; docs/fit.md lists the
# paths, docs/reproduction.md the reasons for each key.
def matched_relative_difference(repeat, where):
    """(bottom - internal) / bottom stress at matched depth, averaged over the batches that have both: the
    fitter's point-by-point comparison (docs/fit.md, "Analyses", its row bottom vs internal: difference_Pa =
    bottom - internal)."""
    diff = lookup(repeat, ["analyses", "bottom_vs_internal", "difference_Pa"], where)
    bottom = lookup(repeat, ["analyses", "bottom_vs_internal", "bottom_stress_Pa"], where)
    ratios = [d / b for d, b in zip(diff, bottom) if d is not None and b is not None and b > 0]
    return sum(ratios) / len(ratios) if ratios else None


BOTTOM_USABLE = ["fits", "bottom", "janssen", "lambda_usable"]
PROFILE_USABLE = ["fits", "profile", "janssen", "lambda_usable"]
KEY_NUMBERS = {  # usable: the flag without which the repeat's value is no value (NOT_USABLE)
    "sigma_sat_bottom_Pa": dict(
        what="Janssen saturation stress of the bottom-gauged curve", scale="log", usable=BOTTOM_USABLE,
        path=["fits", "bottom", "janssen", "estimates", "saturation_stress_Pa", "value"]),
    "sigma_sat_internal_Pa": dict(
        what="Janssen saturation stress of the internal slab profile", scale="log", usable=PROFILE_USABLE,
        path=["fits", "profile", "janssen", "estimates", "saturation_stress_Pa", "value"]),
    "lambda_bottom_m": dict(
        what="Janssen length of the bottom-gauged curve", scale="log", usable=BOTTOM_USABLE,
        path=["fits", "bottom", "janssen", "estimates", "lambda_m", "value"]),
    "lambda_internal_m": dict(
        what="Janssen length of the internal slab profile", scale="log", usable=PROFILE_USABLE,
        path=["fits", "profile", "janssen", "estimates", "lambda_m", "value"]),
    "k_inf_wall": dict(
        what="asymptotic stress ratio k_inf of the k_wall(s) fit (null where the decay is not resolved)",
        scale="linear", path=["fits", "stress_ratio", "k_wall", "estimates", "k_inf", "value"]),
    "bottom_internal_agreement": dict(
        what="(bottom - internal) / bottom stress at matched depth, mean over batches", scale="linear",
        compute=matched_relative_difference),
    "apparent_mass_ratio": dict(
        what="apparent over filled mass after the last batch (model-free saturation)", scale="linear",
        path=["analyses", "apparent_mass", "final_apparent_over_fill_mass"]),
    "phi_bulk": dict(
        what="bulk packing fraction of the final packing", scale="linear",
        path=["bulk_packing_fraction"]),
}
ALPHA = 0.05          # family-wise false-alarm probability for a rerun of the record's physics
FLOOR = 1e-6          # least standard error on a key's scale (only matters where the record's repeats agree exactly)
NOT_RESOLVED = "not resolved"


class _NotUsable:
    """A repeat's value of a Janssen key number whose lambda the fitter marks not usable (lambda_usable false):
    not resolved, as a null is, and counted apart so that the report can say why."""

    def __repr__(self):
        return "NOT_USABLE"


NOT_USABLE = _NotUsable()
NOT_USABLE_WHY = "lambda not usable"


def has_value(v):
    return v is not None and v is not NOT_USABLE


class BadInput(Exception):
    pass


def lookup(document, path, where):
    node = document
    for i, key in enumerate(path):
        if not isinstance(node, dict) or key not in node:
            raise BadInput(f"{where}: no key '{'.'.join(path[:i + 1])}' (expected the fit JSON of docs/fit.md; "
                           "update KEY_NUMBERS in study/scripts/check_reproduction.py if the schema changed)")
        node = node[key]
    return node


def repeat_value(repeat, name, where):
    """One repeat's value of a key number (a float), None when that repeat does not resolve it (null), or
    NOT_USABLE where its Janssen lambda is not usable (the key's `usable` flag false)."""
    spec = KEY_NUMBERS[name]
    if "usable" in spec:
        usable = lookup(repeat, spec["usable"], where)
        if not isinstance(usable, bool):
            raise BadInput(f"{where}: {'.'.join(spec['usable'])} is {usable!r}, expected true or false")
        if not usable:
            return NOT_USABLE
    value = spec["compute"](repeat, where) if "compute" in spec else lookup(repeat, spec["path"], where)
    if value is None:
        return None
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise BadInput(f"{where}: {name} ({'.'.join(spec.get('path', ['computed']))}) is {value!r}, "
                       "expected a finite number or null")
    return float(value)



def read_manifest(directory):
    """DIRECTORY/manifest.json (rule manifest, study/scripts/write_manifest.py) if the pipeline wrote one, else None
    (a record, or results of a pipeline older than the manifest)."""
    path = os.path.join(directory, "manifest.json")
    return read_json(path, "janssen-study/manifest/1") if os.path.exists(path) else None


def read_json(path, schema):
    """The JSON document at PATH, whose "schema" must be SCHEMA; BadInput naming the file otherwise."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise BadInput(f"{path}: not readable as JSON ({e})")
    if not isinstance(doc, dict) or doc.get("schema") != schema:
        found = doc.get("schema") if isinstance(doc, dict) else None
        raise BadInput(f"{path}: schema is {found!r}, expected '{schema}'")
    return doc


def case_fit_files(directory):
    """The case fits of DIRECTORY: those its manifest lists (a fit left from an earlier configuration in the same
    results directory is not this run's), or every fits/*.json where there is no manifest."""
    manifest = read_manifest(directory)
    if manifest is None:
        return sorted(glob.glob(os.path.join(directory, "fits", "*.json")))
    files = [os.path.join(directory, p) for p in manifest["fits"]]
    missing = [p for p in files if not os.path.exists(p)]
    if missing:
        raise BadInput(f"{directory}/manifest.json lists {', '.join(missing)}, which does not exist "
                       "(an unfinished pipeline run?)")
    return sorted(files)


def read_results(directory):
    """{case: {key: [value or None per repeat]}} from DIRECTORY's case fits (case_fit_files)."""
    if not os.path.isdir(directory):
        raise BadInput(f"{directory}: no such directory")
    files = case_fit_files(directory)
    if not files:
        raise BadInput(f"{directory}: no case fits in {directory}/fits/*.json (expected janssen-fit case output)")
    out = {}
    for path in files:
        doc = read_json(path, "janssen-fit/case/1")
        repeats = lookup(doc, ["repeats"], path)
        if not isinstance(repeats, list) or not repeats:
            raise BadInput(f"{path}: 'repeats' is {repeats!r}, expected a non-empty list")
        out[lookup(doc, ["case"], path)] = {name: [repeat_value(r, name, f"{path}: repeats[{i}]") for i, r in enumerate(repeats)]
                            for name in KEY_NUMBERS}
    return out


def on_scale(name, value, where):
    if KEY_NUMBERS[name]["scale"] == "log":
        if value <= 0:
            raise BadInput(f"{where}: {name} = {value!r}, expected a positive value (it is compared on a log scale)")
        return math.log(value)
    return value


def status(values):
    """"resolved" (a number in every repeat), else how many repeats resolve it and, where some of them lost it to
    a lambda that is not usable, how many: "not resolved: lambda not usable in 2 of 2 repeats"."""
    resolved = sum(has_value(v) for v in values)
    if resolved == len(values):
        return "resolved"
    not_usable = sum(v is NOT_USABLE for v in values)
    if resolved == 0:
        return NOT_RESOLVED + (f": {NOT_USABLE_WHY} in {not_usable} of {len(values)} repeats" if not_usable else "")
    return f"resolved in {resolved} of {len(values)} repeats" + (f": {NOT_USABLE_WHY} in {not_usable}" if not_usable else "")


def status_class(values):
    """What is compared of a status: resolved in every repeat, in none, or in some (how many may vary)."""
    resolved = sum(has_value(v) for v in values)
    return "all" if resolved == len(values) else "none" if resolved == 0 else "some"


def mean(xs):
    return sum(xs) / len(xs)


def sum_of_squares(results, name, cases):
    """The repeat scatter of one key number pooled over cases: (sum of squared deviations from each case's
    mean, degrees of freedom), over the cases that resolve it in every one of at least two repeats."""
    squares, dof = 0.0, 0
    for case in cases:
        values = results[case][name]
        if status(values) != "resolved" or len(values) < 2:
            continue
        xs = [on_scale(name, v, case) for v in values]
        m = mean(xs)
        squares += sum((x - m) ** 2 for x in xs)
        dof += len(xs) - 1
    return squares, dof


def compare(record, new, alpha=ALPHA, floor=FLOOR):
    """Every comparison of the check: a list of dicts (case, key, verdict, and the numbers behind it).
    Values: a two-sample t test of the case means with the repeat variance pooled over the cases of both
    runs. Scatter: per key number, an F test of the new run's pooled repeat variance against the record's.
    Both at the Bonferroni level alpha / (2 M), M the number of value and scatter comparisons."""
    rows = []
    for case in sorted(set(record) | set(new)):
        if case not in new:
            rows.append(dict(case=case, key="(case)", verdict="missing in the new run", failed=True))
        elif case not in record:
            rows.append(dict(case=case, key="(case)", verdict="not in the record", failed=True))
    common = sorted(set(record) & set(new))
    pooled = {}
    for name in KEY_NUMBERS:
        ss_record, dof_record = sum_of_squares(record, name, common)
        ss_new, dof_new = sum_of_squares(new, name, common)
        pooled[name] = dict(ss_record=ss_record, dof_record=dof_record, ss_new=ss_new, dof_new=dof_new,
                            s=math.sqrt((ss_record + ss_new) / (dof_record + dof_new)) if dof_record + dof_new else math.nan)
    value_rows, scatter_rows = [], []
    for case in common:
        for name in KEY_NUMBERS:
            x, y = record[case][name], new[case][name]
            row = dict(case=case, key=name, record_status=status(x), new_status=status(y), n_record=len(x), n_new=len(y))
            if row["record_status"] != "resolved" or row["new_status"] != "resolved":
                same = status_class(x) == status_class(y)
                row["failed"] = not same
                row["verdict"] = (f"status kept ({row['record_status']})" if same else
                                  f"status changed: {row['record_status']} -> {row['new_status']}")
                rows.append(row)
                continue
            p = pooled[name]
            if p["dof_record"] == 0:
                raise BadInput(f"record: no repeat scatter for {name} (no case resolves it in two repeats); "
                               "a record needs at least 2 repeats per case")
            xs = [on_scale(name, v, f"record {case}") for v in x]
            ys = [on_scale(name, v, f"new run {case}") for v in y]
            se = max(p["s"] * math.sqrt(1 / len(xs) + 1 / len(ys)), floor)
            row.update(record_mean=mean(x), new_mean=mean(y), difference=mean(ys) - mean(xs), std_error=se,
                       scatter=p["s"], dof=p["dof_record"] + p["dof_new"], identical=(x == y))
            value_rows.append(row)
            rows.append(row)
    for name, p in pooled.items():
        if p["dof_record"] and p["dof_new"]:
            var_record = max(p["ss_record"] / p["dof_record"], floor ** 2)
            var_new = max(p["ss_new"] / p["dof_new"], floor ** 2)
            row = dict(case="(all cases)", key=name, sd_record=math.sqrt(var_record), sd_new=math.sqrt(var_new),
                       f=var_new / var_record, dof_record=p["dof_record"], dof_new=p["dof_new"],
                       identical=(p["ss_record"] == p["ss_new"]))
            scatter_rows.append(row)
            rows.append(row)
    m = len(value_rows) + len(scatter_rows)
    for row in value_rows:
        row["t_crit"] = float(stats.t.ppf(1 - alpha / (2 * m), row["dof"]))
        row["t"] = row["difference"] / row["std_error"]
        row["failed"] = abs(row["t"]) > row["t_crit"]
        row["verdict"] = ("identical" if row["identical"] else
                          "OUTSIDE the record's scatter" if row["failed"] else "within the record's scatter")
    for row in scatter_rows:
        row["f_low"] = float(stats.f.ppf(alpha / (2 * m), row["dof_new"], row["dof_record"]))
        row["f_high"] = float(stats.f.ppf(1 - alpha / (2 * m), row["dof_new"], row["dof_record"]))
        row["failed"] = not (row["f_low"] <= row["f"] <= row["f_high"])
        row["verdict"] = ("scatter identical" if row["identical"] else
                          f"SCATTER CHANGED (F = {row['f']:.3g})" if row["failed"] else "scatter alike")
    return rows


def report(rows, alpha=ALPHA):
    lines = []
    values = [r for r in rows if "t" in r]
    scatters = [r for r in rows if "f" in r]
    m = len(values) + len(scatters)
    lines.append(f"rule (docs/reproduction.md): |t| = |mean(new) - mean(record)| / (s sqrt(1/n + 1/m)) > t_crit, s the "
                 f"repeat sd pooled over the cases of both runs; F = s_new^2 / s_record^2 outside its two-sided "
                 f"interval; both at the level {alpha:g}/(2 x {m}); log scale for sigma_sat and lambda")
    lines.append(f"{'case':<12} {'key number':<26} {'record':>12} {'new':>12} {'|t| or F':>9} {'limit':>13}  verdict")
    for r in rows:
        if "t" in r:
            lines.append(f"{r['case']:<12} {r['key']:<26} {r['record_mean']:>12.6g} {r['new_mean']:>12.6g} "
                         f"{abs(r['t']):>9.3g} {r['t_crit']:>13.3g}  {r['verdict']}")
        elif "f" in r:
            lines.append(f"{'sd':<12} {r['key']:<26} {r['sd_record']:>12.4g} {r['sd_new']:>12.4g} {r['f']:>9.3g} "
                         f"{r['f_low']:>6.3g}-{r['f_high']:<6.3g}  {r['verdict']}")
        else:
            lines.append(f"{r['case']:<12} {r['key']:<26} {'':>12} {'':>12} {'':>9} {'':>13}  {r['verdict']}")
    skipped = [r for r in rows if NOT_USABLE_WHY in r.get("record_status", "") + r.get("new_status", "")]
    if skipped:
        lines.append(f"{len(skipped)} key numbers compared as statuses, not numbers, because a Janssen lambda is not "
                     "usable in some repeat (janssen-fit's lambda_usable false: at a solver bound or not determined "
                     "by the data, so its lambda and sigma_sat are no estimates): "
                     + ", ".join(f"{r['case']} {r['key']}" for r in skipped))
    failed = [r for r in rows if r["failed"]]
    identical = sum(1 for r in values if r["identical"])
    lines.append(f"{len(rows)} comparisons ({len(values)} values, {len(scatters)} scatters, "
                 f"{len(rows) - len(values) - len(scatters)} statuses or cases): {len(failed)} failed; "
                 f"{identical} of {len(values)} values identical to the record")
    return "\n".join(lines), failed


def main(argv=None):
    parser = argparse.ArgumentParser(description="Checks a new run of a study profile against its reproduction "
                                     "record (docs/reproduction.md).")
    parser.add_argument("--record", required=True, help="the record directory, e.g. reproduction/ci")
    parser.add_argument("--results", required=True, help="the new run's results directory, e.g. results/ci")
    parser.add_argument("--report", help="also write the report to this file")
    args = parser.parse_args(argv)
    try:
        record = read_results(args.record)
        new = read_results(args.results)
        text, failed = report(compare(record, new))
    except BadInput as e:
        print(f"check-reproduction: bad input: {e}", file=sys.stderr)
        return 2
    print(f"check-reproduction: {args.results} against the record {args.record}")
    print(text)
    if args.report:
        with open(args.report, "w") as f:
            f.write(text + "\n")
    if failed:
        print("check-reproduction: FAILED: " + "; ".join(f"{r['case']} {r['key']}: {r['verdict']}" for r in failed))
        return 1
    print("check-reproduction: every key number is within the record's repeat scatter")
    return 0


if __name__ == "__main__":
    smk = globals().get("snakemake")
    if smk is None:
        sys.exit(main())
    # Run by Snakemake's script directive (study/rules/reproduction.smk): the report goes to the rule's log.
    import contextlib
    with open(smk.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        code = main(["--record", smk.params.record, "--results", smk.params.results, "--report", smk.output[0]])
    if code:
        raise SystemExit(f"check-reproduction failed (exit {code}): see {smk.log[0]}")
