# Fits per case (all repeats) and across cases; the study fit writes the LaTeX tables and macros.


rule fit_case:
    input:
        fit=FIT,
        runs=case_runs,
    output:
        f"{OUT}/fits/{{case}}.json",
    log:
        f"{OUT}/logs/fits/{{case}}.log",
    params:
        outdir=lambda wildcards, output: os.path.dirname(output[0]),
    shell:
        "{input.fit:q} case --name {wildcards.case:q} --out {params.outdir:q} {input.runs:q} > {log:q} 2>&1"


rule fit_study:
    input:
        fit=FIT,
        cases=case_fits(),
    output:
        json=f"{OUT}/study/study.json",
        macros=f"{OUT}/study/macros.tex",
        tables=expand(f"{OUT}/study/table-{{t}}.tex", t=["saturation", "saturation-estimates", "modified", "stress-ratio", "trends",
                                                                  "analyses", "three-k"]),
    log:
        f"{OUT}/logs/fits/study.log",
    params:
        outdir=lambda wildcards, output: os.path.dirname(output.json),
        # The deep fill repeats the base case's D and mu at another height: tabulated, not a trend point.
        exclude=f"--trend-exclude {deep_case()['name']}",
    shell:
        "{input.fit:q} study --out {params.outdir:q} {params.exclude} {input.cases:q} > {log:q} 2>&1"
