# The speed-accuracy trade (issue #6): the reference case of study/config.yaml's trade entry for this
# profile, and one knob at a time moved from it. Cases and their overrides are made in common.smk
# (make_trade_cases); what each run cost and how it ended is in its status file (study/scripts/trade_run.py),
# so a run that blows up is recorded as unstable instead of stopping the workflow.
import re


wildcard_constraints:
    tcase="|".join(re.escape(n) for n in TRADE_CASES),


rule trade_simulate:
    input:
        dem=DEM,
        scene=SCENES["cylinder"],
    # The status file is the output: a run that blows up leaves no run file (params.run), only its status.
    output:
        status=f"{TRADE}/runs/{{tcase}}/seed{{seed}}.json",
    log:
        f"{OUT}/logs/trade/runs/{{tcase}}/seed{{seed}}.log",
    params:
        overrides=trade_overrides,
        run=lambda w: f"{TRADE}/runs/{w.tcase}/seed{w.seed}.h5",
    threads: config["threads_per_run"]
    resources:
        runtime=240,
        mem_mb=2000,
    script:
        "../scripts/trade_run.py"


# Slab height: no new simulation; a copy of a reference run gets its profile recomputed in place.
rule trade_reslab:
    input:
        dem=DEM,
        status=f"{TRADE}/runs/ref/seed{{seed}}.json",
    output:
        f"{TRADE}/reslab/{{tcase}}/seed{{seed}}.h5",
    log:
        f"{OUT}/logs/trade/reslab/{{tcase}}/seed{{seed}}.log",
    params:
        run=lambda w: f"{TRADE}/runs/ref/seed{w.seed}.h5",
        slab_height=lambda w: float(TRADE_CASES[w.tcase]["value"]) * D_PARTICLE,
    shell:
        "cp {params.run:q} {output:q} && {input.dem:q} profile {output:q} --slab-height {params.slab_height} > {log:q} 2>&1"


rule trade_fit:
    input:
        fit=FIT,
        statuses=trade_statuses,
        reslab=trade_reslab_runs,
        # At a study slab height other than the scene's own, the job re-profiles copies of the runs (dem profile):
        # the input and param exist only then, so that at the scene's own nothing of the job changes.
        **({"dem": DEM} if RESLAB["cylinder"] else {}),
    output:
        f"{TRADE}/fits/{{tcase}}.json",
    log:
        f"{OUT}/logs/trade/fits/{{tcase}}.log",
    params:
        runs=trade_fit_runs,
        options=trade_fit_options,
        **({"reprofile_slab_height_m": trade_reprofile_height} if RESLAB["cylinder"] else {}),
    script:
        "../scripts/trade_fit.py"


rule trade_table:
    input:
        fits=trade_fits(),
        dem=DEM,  # the reference's dt/T_R comes from `dem check --json` on the base scene
        scene=SCENES["cylinder"],
        texnumbers=TEXNUMBERS,
    output:
        tex=f"{OUT}/generated/trade.tex",
        json=f"{TRADE}/trade.json",
    log:
        f"{OUT}/logs/generated/trade_table.log",
    params:
        cases=trade_cases_info(),
        safe_sigma=config["trade"]["safe_sigma"],
        seeds=TRADE_SEEDS,
        diameter_d=TP["diameter_d"],
        fill_height_d=TP["fill_height_d"],
        particles=TRADE_CASES["ref"]["overrides"]["feeding.particles"],
        particle_diameter_m=D_PARTICLE,
    script:
        "../scripts/trade_table.py"


# Batches that ended at the maximum settling time, over every run of the study and of the trade.
rule settling_report:
    input:
        runs=all_runs(),
        statuses=trade_all_statuses(),
        settling_text=SETTLING_TEXT,
    output:
        f"{OUT}/generated/settling.tex",
    log:
        f"{OUT}/logs/generated/settling.log",
    script:
        "../scripts/trade_settling.py"
