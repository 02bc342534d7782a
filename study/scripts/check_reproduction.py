#!/usr/bin/python3
"""Checks a new run of a study profile against its reproduction record (reproduction/<profile>/).

    /usr/bin/python3 study/scripts/check_reproduction.py --record reproduction/ci --results results/ci

Both directories hold the fitter's case JSON files under fits/ (janssen-fit/case/1, docs/fit.md). From each
case file it takes the key numbers of KEY_NUMBERS below, one value per repeat, and compares the new run's
mean over repeats with the record's. The rule (docs/reproduction.md gives its reasoning):

  For key number q of case c, with record repeats x_1..x_n and new repeats y_1..y_m (on the key's scale:
  the logarithm for the positive, multiplicative quantities sigma_sat and lambda, the value itself otherwise),
      t = (mean(y) - mean(x)) / max(s_q * sqrt(1/n + 1/m), floor)
  where s_q is the record's repeat scatter of q pooled over its cases,
      s_q^2 = sum_c sum_r (x_cr - mean_c)^2 / nu_q,   nu_q = sum_c (n_c - 1),
  and floor = 1e-6 (on the key's scale). The number is OUTSIDE the record's scatter when
      |t| > t_crit = Student-t quantile at 1 - alpha / (2 M) with nu_q degrees of freedom,
  with M the number of values compared in the whole check and alpha = 0.05: a new run whose physics is the
  record's (another realisation of the same packings) fails the check with probability at most alpha
  (Bonferroni over the M numbers). A number the record gives a status for ("not resolved" in every repeat,
  or resolved in only some) is compared as that status: the new run must give the same one.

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
# "repeats" array (one value per repeat); a null value, or a false `resolved` flag at `resolved_path`, makes
# that repeat "not resolved". `derived` computes the value from two other key numbers of the same repeat.
# Edit this table (only) when the fitter's JSON changes; docs/fit.md lists the paths.
KEY_NUMBERS = {
    "sigma_sat_bottom_Pa": dict(
        what="Janssen saturation stress of the bottom-gauged curve", scale="log",
        path=["fits", "bottom", "janssen", "estimates", "saturation_stress_Pa", "value"]),
    "sigma_sat_internal_Pa": dict(
        what="Janssen saturation stress of the internal slab profile", scale="log",
        path=["fits", "profile", "janssen", "estimates", "saturation_stress_Pa", "value"]),
    "lambda_bottom_m": dict(
        what="Janssen length of the bottom-gauged curve", scale="log",
        path=["fits", "bottom", "janssen", "estimates", "lambda_m", "value"]),
    "lambda_internal_m": dict(
        what="Janssen length of the internal slab profile", scale="log",
        path=["fits", "profile", "janssen", "estimates", "lambda_m", "value"]),
    "k_inf_wall": dict(
        what="asymptotic stress ratio k_inf of the k_wall(s) fit", scale="linear",
        path=["fits", "stress_ratio", "k_wall", "estimates", "k_inf", "value"],
        resolved_path=["fits", "stress_ratio", "k_wall", "decay_resolved"]),
    "bottom_internal_agreement": dict(
        what="internal over bottom-gauged saturation stress, minus 1", scale="linear",
        derived=("sigma_sat_internal_Pa", "sigma_sat_bottom_Pa", lambda internal, bottom: internal / bottom - 1)),
    "phi_bulk": dict(
        what="bulk packing fraction of the final packing", scale="linear",
        path=["bulk_packing_fraction"]),
}
ALPHA = 0.05          # family-wise false-alarm probability for a rerun of the record's physics
FLOOR = 1e-6          # least standard error on a key's scale (only matters where the record's repeats agree exactly)
NOT_RESOLVED = "not resolved"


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
    """One repeat's value of a key number (a float), or None when that repeat does not resolve it."""
    spec = KEY_NUMBERS[name]
    if "derived" in spec:
        a_name, b_name, combine = spec["derived"]
        a, b = repeat_value(repeat, a_name, where), repeat_value(repeat, b_name, where)
        return None if a is None or b is None else combine(a, b)
    if "resolved_path" in spec and lookup(repeat, spec["resolved_path"], where) is False:
        return None
    value = lookup(repeat, spec["path"], where)
    if value is None:
        return None
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise BadInput(f"{where}: '{'.'.join(spec['path'])}' is {value!r}, expected a finite number or null")
    return float(value)


def read_results(directory):
    """{case: {key: [value or None per repeat]}} from DIRECTORY/fits/*.json."""
    if not os.path.isdir(directory):
        raise BadInput(f"{directory}: no such directory")
    files = sorted(glob.glob(os.path.join(directory, "fits", "*.json")))
    if not files:
        raise BadInput(f"{directory}: no case fits in {directory}/fits/*.json (expected janssen-fit case output)")
    out = {}
    for path in files:
        try:
            with open(path) as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            raise BadInput(f"{path}: not readable as JSON ({e})")
        if doc.get("schema") != "janssen-fit/case/1":
            raise BadInput(f"{path}: schema is {doc.get('schema')!r}, expected 'janssen-fit/case/1'")
        repeats = lookup(doc, ["repeats"], path)
        if not isinstance(repeats, list) or not repeats:
            raise BadInput(f"{path}: 'repeats' is {repeats!r}, expected a non-empty list")
        out[doc["case"]] = {name: [repeat_value(r, name, f"{path}: repeats[{i}]") for i, r in enumerate(repeats)]
                            for name in KEY_NUMBERS}
    return out


def on_scale(name, value, where):
    if KEY_NUMBERS[name]["scale"] == "log":
        if value <= 0:
            raise BadInput(f"{where}: {name} = {value!r}, expected a positive value (it is compared on a log scale)")
        return math.log(value)
    return value


def status(values):
    resolved = sum(v is not None for v in values)
    if resolved == len(values):
        return "resolved"
    if resolved == 0:
        return NOT_RESOLVED
    return f"resolved in {resolved} of {len(values)} repeats"


def status_class(values):
    """What is compared of a status: resolved in every repeat, in none, or in some (how many may vary)."""
    resolved = sum(v is not None for v in values)
    return "all" if resolved == len(values) else "none" if resolved == 0 else "some"


def mean(xs):
    return sum(xs) / len(xs)


def pooled_scatter(record, name):
    """The record's repeat scatter of one key number, pooled over its cases: (s, degrees of freedom)."""
    squares, dof = 0.0, 0
    for case, keys in record.items():
        values = keys[name]
        if status(values) != "resolved" or len(values) < 2:
            continue
        xs = [on_scale(name, v, f"record {case}") for v in values]
        m = mean(xs)
        squares += sum((x - m) ** 2 for x in xs)
        dof += len(xs) - 1
    return (math.sqrt(squares / dof) if dof else math.nan), dof


def compare(record, new, alpha=ALPHA, floor=FLOOR):
    """Every comparison of the check: a list of dicts (case, key, verdict, and the numbers behind it)."""
    rows = []
    for case in sorted(set(record) | set(new)):
        if case not in new:
            rows.append(dict(case=case, key="(case)", verdict="missing in the new run", failed=True))
        elif case not in record:
            rows.append(dict(case=case, key="(case)", verdict="not in the record", failed=True))
    common = sorted(set(record) & set(new))
    scatter = {name: pooled_scatter(record, name) for name in KEY_NUMBERS}
    value_rows = []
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
            s, dof = scatter[name]
            if dof == 0:
                raise BadInput(f"record: no repeat scatter for {name} (no case has two resolved repeats); "
                               "a record needs at least 2 repeats per case")
            xs = [on_scale(name, v, f"record {case}") for v in x]
            ys = [on_scale(name, v, f"new run {case}") for v in y]
            se = max(s * math.sqrt(1 / len(xs) + 1 / len(ys)), floor)
            row.update(record_mean=mean(x), new_mean=mean(y), difference=mean(ys) - mean(xs), std_error=se,
                       scatter=s, dof=dof, identical=(x == y))
            value_rows.append(row)
            rows.append(row)
    m = len(value_rows)
    for row in value_rows:
        row["t_crit"] = float(stats.t.ppf(1 - alpha / (2 * m), row["dof"]))
        row["t"] = row["difference"] / row["std_error"]
        row["failed"] = abs(row["t"]) > row["t_crit"]
        row["verdict"] = ("identical" if row["identical"] else
                          "OUTSIDE the record's scatter" if row["failed"] else "within the record's scatter")
    return rows


def report(rows, alpha=ALPHA):
    lines = []
    values = [r for r in rows if "t" in r]
    if values:
        lines.append(f"rule: |t| = |mean(new) - mean(record)| / (s_pooled sqrt(1/n + 1/m)) > t_crit "
                     f"(Student t, 1 - {alpha:g}/(2 x {len(values)}) quantile); log scale for sigma_sat and lambda")
    lines.append(f"{'case':<16} {'key number':<26} {'record':>12} {'new':>12} {'|t|':>7} {'t_crit':>6}  verdict")
    for r in rows:
        if "t" in r:
            lines.append(f"{r['case']:<16} {r['key']:<26} {r['record_mean']:>12.6g} {r['new_mean']:>12.6g} "
                         f"{abs(r['t']):>7.2f} {r['t_crit']:>6.2f}  {r['verdict']}")
        else:
            lines.append(f"{r['case']:<16} {r['key']:<26} {'':>12} {'':>12} {'':>7} {'':>6}  {r['verdict']}")
    failed = [r for r in rows if r["failed"]]
    identical = sum(1 for r in values if r["identical"])
    lines.append(f"{len(rows)} numbers compared: {len(failed)} outside the record's scatter or changed; "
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
