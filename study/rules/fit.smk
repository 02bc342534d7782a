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
        "{input.fit} case --name {wildcards.case} --out {params.outdir} {input.runs} > {log} 2>&1"


rule fit_study:
    input:
        fit=FIT,
        cases=case_fits(),
    output:
        json=f"{OUT}/study/study.json",
        macros=f"{OUT}/study/macros.tex",
        tables=expand(f"{OUT}/study/table-{{t}}.tex", t=["saturation", "modified", "stress-ratio", "trends", "analyses", "three-k"]),
    log:
        f"{OUT}/logs/fits/study.log",
    params:
        outdir=lambda wildcards, output: os.path.dirname(output.json),
        # The deep fill repeats the base case's D and mu at another height: tabulated, not a trend point.
        exclude=f"--trend-exclude {deep_case()['name']}",
    shell:
        "{input.fit} study --out {params.outdir} {params.exclude} {input.cases} > {log} 2>&1"
