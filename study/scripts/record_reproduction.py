#!/usr/bin/python3
"""Writes the reproduction record of a finished profile run (docs/reproduction.md):

    /usr/bin/python3 study/scripts/record_reproduction.py --profile ci --results results/ci --record reproduction/ci

The record holds only small products, never run files:
  paper.pdf                  the generated paper
  fits/<case>.json           the fitter's case JSON (janssen-fit/case/1): what check_reproduction.py compares
  study/                     study.json and the fitter's generated tables and macros (macros.tex, table-*.tex)
  generated/                 the pipeline's other generated tables and macros (claims, Table 1, cases, ...),
                             and the claims' verdicts as JSON
  trade/trade.json           the speed-accuracy trade's summary
  runs.csv, batches.csv      one row per run, one row per batch of every run (study/scripts/export_runs.py)
  README.md                  commit, machine, date, time taken (with results/<profile>/record-notes.md, the
                             operator's account of how the run was made, where there is one), the claims with
                             their verdicts, the key numbers with the smallest move of each that
                             check_reproduction.py detects
Whatever the record directory held before is replaced.
"""
import argparse
import csv
import datetime
import glob
import json
import os
import platform
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_reproduction  # noqa: E402  (the key numbers and the check's rule)
import export_runs  # noqa: E402
import janssen_checks  # noqa: E402  (Janssen's predictions as rules that can fail)
import literature_checks  # noqa: E402  (the basic case against the published literature's ranges)

SIMD_FLAGS = ["sse2", "sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512bw", "avx512vl"]


def git(*args):
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine():
    """CPU model, cores, memory and flags of this machine (Linux /proc)."""
    info = dict(model=platform.processor() or "unknown", flags=[], cores=os.cpu_count(), memory_gib=None)
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key.strip() == "model name":
                    info["model"] = value.strip()
                elif key.strip() == "flags" and not info["flags"]:
                    info["flags"] = value.split()
        with open("/proc/meminfo") as f:
            kib = int(next(line for line in f if line.startswith("MemTotal")).split()[1])
            info["memory_gib"] = kib / 2 ** 20
    except (OSError, StopIteration, ValueError):
        pass
    try:
        with open("/etc/debian_version") as f:
            info["os"] = f"Debian {f.read().strip()}"
    except OSError:
        info["os"] = platform.platform()
    return info


def claims_rows(claims_tex, table="ClaimsTable"):
    """The rows (claim, measured, verdict, rule) of a table study/scripts/claims.py writes (\\ClaimsTable, the
    seed paper's findings, or \\ValidationTable, the checks of the set-up)."""
    with open(claims_tex) as f:
        text = f.read()
    start = text.find(f"\\newcommand{{\\{table}}}")
    body = text[start:text.index("\\end{tabular}", start)] if start >= 0 else ""
    rows = []
    for line in body.splitlines():
        line = line.strip()
        if not line.endswith("\\\\"):
            continue
        cells = [c.strip() for c in line[:-2].split(" & ")]
        if cells[0] == "claim" or cells[0].startswith("claim of the seed paper"):
            continue  # the header
        if len(cells) >= 3:
            rows.append(cells)
    return rows


def latex_to_markdown(text):
    """Enough of LaTeX for the claims' cells to read in Markdown: math stays as $...$, commands are dropped."""
    text = re.sub(r"\\textbf\{([^}]*)\}", r"**\1**", text)
    text = re.sub(r"\\ensuremath\{((?:[^{}]|\{[^{}]*\})*)\}", r"$\1$", text)  # the claims' numbers with errors
    text = re.sub(r"\\(?:texttt|emph)\{([^}]*)\}", r"\1", text)
    text = re.sub(r"\\ref\{fig:([^}]*)\}", r"`\1`", text)  # the paper's figure labels, by name
    text = re.sub(r"\\(?:eq)?ref\{(?:eq|tab):([^}]*)\}", r"`\1`", text)  # equations and tables, by label
    text = text.replace("\\,", " ").replace("\\%", "%").replace("~", " ").replace("\\_", "_").replace("$\\ge", "$\\geq")
    return text.replace("|", "\\|")


def verdict_pairs(record_dir):
    """Every verdict of a record, as (group, statement, verdict) in the README's order: the seed paper's claims,
    the checks of the set-up, Janssen's predictions and the literature's ranges."""
    pairs = []
    claims_tex = os.path.join(record_dir, "generated", "claims.tex")
    if os.path.exists(claims_tex):
        for table, group in (("ClaimsTable", "seed paper's claim"), ("ScalingTable", "Janssen's scaling"),
                             ("ValidationTable", "check of the set-up")):
            pairs += [(group, latex_to_markdown(r[0]), latex_to_markdown(r[2]).strip("*"))
                      for r in claims_rows(claims_tex, table)]
    study_json = os.path.join(record_dir, "study", "study.json")
    if os.path.exists(study_json):
        with open(study_json) as f:
            study = json.load(f)
        pairs += [("Janssen's prediction", p, v) for p, _, v, _ in janssen_checks.verdict_rows(study)]
        pairs += [("literature range", w, v) for w, _, _, _, v in literature_checks.verdict_rows(study)]
    return pairs


def compare_records(ours_dir, theirs_dir, theirs_name):
    """This record's verdicts beside another's (e.g. paper against quick): which conclusions survive the
    change of scale. A statement is matched by its text; the Janssen rows name the friction at which D is
    varied, which both profiles share."""
    ours, theirs = verdict_pairs(ours_dir), verdict_pairs(theirs_dir)
    if not ours or not theirs:
        return [f"(no verdicts in {theirs_dir if ours else ours_dir})"]
    there = {(g, s): v for g, s, v in theirs}
    lines = [f"| kind | statement | verdict here | verdict in {theirs_name} | same |", "|---|---|---|---|---|"]
    same = 0
    for group, statement, verdict in ours:
        other = there.get((group, statement))
        same += other == verdict
        lines.append(f"| {group} | {statement} | **{verdict}** | {other or '(not in that record)'} | "
                     f"{'yes' if other == verdict else 'no'} |")
    return [f"{same} of {len(ours)} verdicts are the same in both records.", ""] + lines


def summary_text(entry, scale=1.0, digits=3):
    """A repeat summary S of the fitter (value, std_error, n, status; docs/fit.md) as "v ± se (n)" or its status."""
    if not isinstance(entry, dict):
        return "n/a"
    value, se, n = entry.get("value"), entry.get("std_error"), entry.get("n")
    if value is None:
        return entry.get("status", "n/a")
    text = f"{value * scale:.{digits}g}"
    if entry.get("status") == "at a measured depth" and entry.get("ci95"):
        # an l on a measured depth in most repeats (docs/fit.md "l at a measured depth"): no s.e., the hull of the
        # repeats' profile intervals
        low, high = entry["ci95"]
        return text + f" [{low * scale:.{digits}g}, {high * scale:.{digits}g}] at a measured depth" + (f" ({n})" if n else "")
    if se is not None:
        text += f" ± {se * scale:.2g}"
    return text + (f" ({n})" if n else "")


def janssen_comparisons(study_json):
    """The comparisons with Janssen's model the issue asks the record for, from the study's repeat-level
    summaries (docs/fit.md "Case summary"): sigma_sat against D, lambda/D against 1/(4 mu_w k) with the
    measured k_wall, the hydrostatic depth, k against depth. Numbers only: verdicts are the claims table's."""
    with open(study_json) as f:
        study = json.load(f)
    cases = [c for c in study.get("cases", []) if "summary" in c]
    if not cases:
        return ["(the study JSON has no repeat-level summaries: a fitter older than docs/fit.md's \"Case summary\")"]
    lines = ["Janssen (1895): σ_sat = ρ_b g λ with λ = D/(4 μ_w k), so at fixed k and μ_w, σ_sat ∝ D and λ/D is "
             "constant. Per case, mean ± sd/√n over the n repeats (n in brackets); d the particle diameter.", "",
             "| case | D/d | μ_w | σ_sat bottom (Pa) | σ_sat internal (Pa) | λ/D bottom | 1/(4 μ_w k_wall) measured | "
             "l/d (hydrostatic depth, bottom) | l/d (internal) | k_wall: k₀ → k∞ over ℓ/d |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for c in sorted(cases, key=lambda c: (c["diameter_m"], c["wall_friction"], c["case"])):
        s, d, big_d, mu = c["summary"], c["particle_diameter_m"], c["diameter_m"], c["wall_friction"]
        k_meas = s.get("stress_ratios", {}).get("k_wall_measured", {})
        predicted = ("n/a" if not k_meas or k_meas.get("value") in (None, 0) else
                     f"{1 / (4 * mu * k_meas['value']):.3g}")
        ratio = s.get("stress_ratio", {}).get("k_wall", {})
        k_text = (f"{summary_text(ratio.get('k_0'))} → {summary_text(ratio.get('k_inf'))} over "
                  f"{summary_text(ratio.get('decay_length_m'), 1 / d)}" if ratio.get("status") == "resolved"
                  else f"{ratio.get('status', 'n/a')} (k∞ {summary_text(ratio.get('k_inf'))})")
        hydro = {src: s.get(src, {}).get("modified_hydrostatic", {}).get("hydrostatic_depth_m") for src in ("bottom", "profile")}
        lines.append(f"| {c['case']} | {big_d / d:g} | {mu:g} | "
                     f"{summary_text(s['bottom']['janssen'].get('saturation_stress_Pa'))} | "
                     f"{summary_text(s['profile']['janssen'].get('saturation_stress_Pa'))} | "
                     f"{summary_text(s['bottom']['janssen'].get('lambda_m'), 1 / big_d)} | {predicted} | "
                     f"{summary_text(hydro['bottom'], 1 / d)} | {summary_text(hydro['profile'], 1 / d)} | {k_text} |")
    # Janssen's lines and the preferred model's of sigma_sat(D) and lambda(D) (bottom data: the claims judge the
    # sigma_sat and lambda trends on both, docs/fit.md "Claims").
    units = {"saturation_stress_vs_diameter": ("Pa/m", "Pa"), "lambda_vs_diameter": ("", "m"),
             "saturation_stress_vs_inverse_wall_friction": ("Pa", "Pa"),
             "preferred_saturation_stress_vs_diameter": ("Pa/m", "Pa"), "preferred_lambda_vs_diameter": ("", "m")}
    trends = [t for t in study.get("trends", []) if t.get("relation") in units]
    if trends:
        lines += ["", "Trends (weighted straight lines over cases, janssen-fit study; Janssen: σ_sat = c₁ D with c₁ = "
                  "ρ_b g/(4 μ_w k) and no intercept; preferred_…: the AICc-preferred model's σ_sat and λ, bottom "
                  "data):", "",
                  "| data | relation | group | slope | intercept | χ²/ν | cases |", "|---|---|---|---|---|---|---|"]
        for t in trends:
            fit = t["fit"]
            chi = fit.get("reduced_chi2")
            slope_unit, intercept_unit = units[t["relation"]]
            lines.append(f"| {t['source']} | {t['relation']} | {t['group']} | {summary_text(fit.get('slope'))} "
                         f"{slope_unit} | {summary_text(fit.get('intercept'))} {intercept_unit} | "
                         f"{'n/a' if chi is None else f'{chi:.3g}'} | "
                         f"{fit.get('n_points', 'n/a')} |")
    return lines


def fmt(x, digits=4):
    return "n/a" if x is None else f"{x:.{digits}g}"


def key_number_table(profile_fits, record):
    """Per case and key number: mean and sd over repeats (n), and the least move the check flags."""
    rows = check_reproduction.compare(record, record)
    detect = {}
    for r in rows:
        if "t" in r:
            move = r["t_crit"] * r["scatter"] * (2 / r["n_record"]) ** 0.5
            detect[(r["case"], r["key"])] = move
    lines = ["| case | key number | mean | sd | n | least move the check flags |", "|---|---|---|---|---|---|"]
    for case in sorted(record):
        for key, spec in check_reproduction.KEY_NUMBERS.items():
            values = record[case][key]
            status = check_reproduction.status(values)
            if status != "resolved":
                lines.append(f"| {case} | {key} | {status} | | {len(values)} | the status changes |")
                continue
            m = sum(values) / len(values)
            sd = (sum((v - m) ** 2 for v in values) / (len(values) - 1)) ** 0.5 if len(values) > 1 else None
            move = detect.get((case, key))
            if move is None:
                what = "n/a"
            elif spec["scale"] == "log":
                what = f"x{2.718281828459045 ** move:.3g} or /{2.718281828459045 ** move:.3g}"
            else:
                what = f"+-{move:.3g}"
            lines.append(f"| {case} | {key} | {fmt(m)} | {fmt(sd, 2)} | {len(values)} | {what} |")
    return "\n".join(lines)


def pipeline_times(path):
    """The `make paper` invocations that wrote results (Makefile: one tab-separated line each)."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [line.rstrip("\n").split("\t") for line in f if line.strip() and not line.startswith("#")]


def simd_level_note(invocation):
    """The SIMD level of a `make paper` invocation: its sixth column (newer Makefiles) is DEM_SIMD, "best"
    when it was unset (the engine then runs the best level the CPU offers); older lines have none."""
    if len(invocation) < 6:
        return ""
    return ", SIMD level: the CPU's best" if invocation[5] == "best" else f", SIMD level: DEM_SIMD={invocation[5]}"


def write_readme(args, record_dir, runs, info):
    cases = [r for r in runs if r["part"] == "study"]
    trade = [r for r in runs if r["part"] == "trade"]
    versions = sorted({r["program_version"] for r in runs})
    wall_study = sum(float(r["wall_time_s"]) for r in cases)
    wall_trade = sum(float(r["wall_time_s"]) for r in trade)
    times = pipeline_times(os.path.join(args.results, "pipeline-times.tsv"))
    flags = set(info["flags"])
    record = check_reproduction.read_results(record_dir)
    lines = [f"# Reproduction record: the `{args.profile}` profile", "",
             f"Written by `make record-reproduction PROFILE={args.profile}` (study/scripts/record_reproduction.py) "
             f"from `{args.results}`. `make check-reproduction PROFILE={args.profile}` checks a new run against it "
             "(docs/reproduction.md gives the rule).", "",
             "## Provenance", "",
             f"- commit whose code wrote the record (the record is committed after it): `{git('rev-parse', 'HEAD')}` (`{git('describe', '--always', '--dirty', '--abbrev=12')}`)",
             f"- program version in the run files (the build that simulated): {', '.join(f'`{v}`' for v in versions)}",
             f"- date of the record: {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}",
             f"- machine: {info['model']}, {info['cores']} cores"
             + (f", {info['memory_gib']:.0f} GiB" if info["memory_gib"] else "") + f", {info.get('os', '')}",
             f"- SIMD flags: {', '.join(f for f in SIMD_FLAGS if f in flags) or 'none found'} "
             f"(absent: {', '.join(f for f in SIMD_FLAGS if f not in flags) or 'none'})",
             f"- all CPU flags: `{' '.join(info['flags'])}`", "",
             "## Time taken", "",
             f"- simulations, summed over the runs' `wall_time_s`: study {wall_study / 60:.1f} min ({len(cases)} runs), "
             f"trade {wall_trade / 60:.1f} min ({len(trade)} runs); each run on "
             f"{', '.join(sorted({r['threads'] for r in runs}))} thread(s)"]
    if times:
        total = sum(float(t[2]) for t in times)
        lines.append(f"- the pipeline (`make paper`), wall clock: {total / 60:.1f} min over {len(times)} invocation(s):")
        lines += [f"  - {t[0]} to {t[1]}: {float(t[2]) / 60:.1f} min, {t[3]} cores, exit status {t[4]}"
                  + simd_level_note(t) for t in times]
    else:
        lines.append("- the pipeline's wall clock: not recorded (the run was not made with `make paper`)")
    notes = os.path.join(args.results, "record-notes.md")
    if os.path.exists(notes):  # what the run's operator wrote about how it ran (parts, stops, reruns)
        with open(notes) as f:
            lines += ["", "How the run was made (from `record-notes.md` in the results):", "", f.read().strip()]
    lines += ["", "Per case (minutes of simulation, summed over its repeats):", "", "| case | runs | minutes |", "|---|---|---|"]
    by_case = {}
    for r in cases:
        by_case.setdefault(r["case"], []).append(float(r["wall_time_s"]))
    lines += [f"| {c} | {len(w)} | {sum(w) / 60:.1f} |" for c, w in sorted(by_case.items())]
    claims_tex = os.path.join(record_dir, "generated", "claims.tex")
    if os.path.exists(claims_tex):
        lines += ["", "## The seed paper's claims", "",
                  "Verdicts by the stated rules of study/scripts/claims.py, copied from the generated claims table.", "",
                  "| claim | this reproduction | verdict | rule |", "|---|---|---|---|"]
        for cells in claims_rows(claims_tex):
            cells = [latex_to_markdown(c) for c in cells] + [""] * (4 - len(cells))
            lines.append("| " + " | ".join(cells[:4]) + " |")
        scalings = claims_rows(claims_tex, "ScalingTable")
        if scalings:
            lines += ["", "Janssen's scalings with a constant k (lines through the origin; not claims of the seed paper):",
                      "", "| prediction | this reproduction | verdict | rule |", "|---|---|---|---|"]
            for cells in scalings:
                cells = [latex_to_markdown(c) for c in cells] + [""] * (4 - len(cells))
                lines.append("| " + " | ".join(cells[:4]) + " |")
        validations = claims_rows(claims_tex, "ValidationTable")
        if validations:
            lines += ["", "Validation of the set-up (not findings of the seed paper):", "",
                      "| check | this reproduction | verdict | rule |", "|---|---|---|---|"]
            for cells in validations:
                cells = [latex_to_markdown(c) for c in cells] + [""] * (4 - len(cells))
                lines.append("| " + " | ".join(cells[:4]) + " |")
    table1 = os.path.join(record_dir, "generated", "table1.tex")
    if os.path.exists(table1):
        with open(table1) as f:
            lines += ["", "## The set-up against the seed paper's Table 1", "",
                      "From generated/table1.tex (study/scripts/table1.py reads the scene and the profile):", ""]
            lines += janssen_checks.tabular_to_markdown(f.read(), header=[
                "variable", "symbol", "seed paper: basic value", "seed paper: range", "this record: basic value",
                "this record: range"])
    if args.compare_with:
        lines += ["", f"## Comparison with the record `{args.compare_with}`", "",
                  "Which conclusions survive the scaling down: every verdict of this README beside the same "
                  "statement's verdict in the other record.", ""] + compare_records(
            record_dir, args.compare_with, args.compare_with)
    study_json = os.path.join(record_dir, "study", "study.json")
    lines += ["", "## Comparison with Janssen's model", ""] + janssen_comparisons(study_json)
    if os.path.exists(study_json):
        with open(study_json) as f:
            study = json.load(f)
        lines += ["", "Janssen's predictions as rules (study/scripts/janssen_checks.py, docs/reproduction.md); the "
                  "hydrostatic depth and k against depth are judged by the claims above (hydrostatic region; k "
                  "decreases with depth), with their numbers per case in the table:", "",
                  "| prediction | this reproduction | verdict | rule |", "|---|---|---|---|"]
        lines += [f"| {p} | {m} | **{v}** | {r} |" for p, m, v, r in janssen_checks.verdict_rows(study)]
    if os.path.exists(study_json):
        lines += ["", "## Comparison with the published literature", "",
                  "The seed paper's basic case (D = 20 d, μ_w = 0.3) against the ranges docs/physics.md §9 expects, "
                  "each with its tag: [S] sourced, [L, p%] quoted from memory of the literature with confidence p, "
                  "[I] derived here. σ_sat and λ are compared at D = 20 d only; the numbers without a scale at the "
                  "μ_w = 0.3 case nearest to it, named in the table (study/scripts/literature_checks.py; "
                  "docs/reproduction.md gives the rule: inside when the 95 % interval over repeats overlaps the "
                  "range, outside when it lies wholly beside it, not resolved when it overlaps but is wider than "
                  "the range).", "",
                  "| quantity | expected | source | this reproduction | verdict |", "|---|---|---|---|---|"]
        lines += [f"| {w} | {e} | {s} | {m} | **{v}** |" for w, e, s, m, v in literature_checks.verdict_rows(study)]
    lines += ["", "## Key numbers", "",
              "What `make check-reproduction` compares: per case, the mean over repeats of each repeat's own value. "
              "The last column is the smallest move of the mean (both runs with this record's repeats) that the check "
              "reports as outside the record's scatter.", "",
              key_number_table(None, record), "",
              "## Files", "",
              "`paper.pdf`; `fits/` (case JSON, docs/fit.md); `study/` (study.json, macros.tex, table-*.tex); "
              "`generated/` (the pipeline's other tables and macros); `trade/trade.json`; "
              "`runs.csv` (one row per run), `batches.csv` (one row per batch of every run; docs/run-file.md names the columns)."]
    with open(os.path.join(record_dir, "README.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def copy(src, dst):
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copyfile(src, dst)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--profile", required=True)
    parser.add_argument("--results", required=True, help="the finished profile run, e.g. results/ci")
    parser.add_argument("--record", required=True, help="the record to (re)write, e.g. reproduction/ci")
    parser.add_argument("--compare-with", help="another record whose claims' verdicts the README sets beside "
                        "these, e.g. reproduction/quick for the paper profile")
    args = parser.parse_args(argv)
    needed = [os.path.join(args.results, p) for p in ("paper/paper.pdf", "study/study.json", "study/macros.tex")]
    missing = [p for p in needed if not os.path.exists(p)]
    try:
        fits = check_reproduction.case_fit_files(args.results)
    except check_reproduction.BadInput as e:
        print(f"record-reproduction: {e}", file=sys.stderr)
        return 2
    if missing or not fits:
        print(f"record-reproduction: {args.results} is not a finished profile run: missing "
              f"{', '.join(missing) or 'fits/*.json'} (run make paper PROFILE={args.profile} first)", file=sys.stderr)
        return 2
    staging = args.record.rstrip("/") + ".tmp"
    shutil.rmtree(staging, ignore_errors=True)
    copy(needed[0], os.path.join(staging, "paper.pdf"))
    for path in fits:
        copy(path, os.path.join(staging, "fits", os.path.basename(path)))
    for path in sorted(glob.glob(os.path.join(args.results, "study", "*"))):
        if path.endswith((".json", ".tex")):
            copy(path, os.path.join(staging, "study", os.path.basename(path)))
    for path in sorted(glob.glob(os.path.join(args.results, "generated", "*.tex")) +
                       glob.glob(os.path.join(args.results, "generated", "*.json"))):
        copy(path, os.path.join(staging, "generated", os.path.basename(path)))
    trade = os.path.join(args.results, "trade", "trade.json")
    if os.path.exists(trade):
        copy(trade, os.path.join(staging, "trade", "trade.json"))
    runs, _ = export_runs.export(args.results, staging)
    try:
        write_readme(args, staging, runs, machine())
    except check_reproduction.BadInput as e:
        print(f"record-reproduction: {e}", file=sys.stderr)
        shutil.rmtree(staging, ignore_errors=True)
        return 2
    # Replace the old record only now, so that a failure above leaves it as it was.
    shutil.rmtree(args.record, ignore_errors=True)
    os.rename(staging, args.record)
    print(f"record-reproduction: {args.results} -> {args.record} ({len(runs)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
