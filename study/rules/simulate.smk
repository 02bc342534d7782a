# Build the programs, run every case x repeat, recompute the final packings' profiles.


rule build_dem:
    input:
        sources("src/dem", "src/h5", "src/app"),
    output:
        DEM,
    log:
        f"{BUILD}/build-dem.log",
    params:
        build=lambda wildcards, output: os.path.dirname(os.path.dirname(os.path.dirname(output[0]))),
    threads: workflow.cores
    shell:
        "(cmake -S . -B {params.build:q} -DCMAKE_BUILD_TYPE=Release && "
        "cmake --build {params.build:q} -j{threads} --target dem) > {log:q} 2>&1"


# Separate from build_dem so that a change to the fitter alone does not rerun the simulations; it waits for
# build_dem (its input) because two builds must not run in one build tree at once.
rule build_fit:
    input:
        sources("src/fit", "src/h5"),
        dem=DEM,
    output:
        FIT,
    log:
        f"{BUILD}/build-fit.log",
    params:
        build=lambda wildcards, output: os.path.dirname(os.path.dirname(os.path.dirname(output[0]))),
    threads: workflow.cores
    shell:
        "(cmake -S . -B {params.build:q} -DCMAKE_BUILD_TYPE=Release && "
        "cmake --build {params.build:q} -j{threads} --target janssen-fit) > {log:q} 2>&1"


rule simulate:
    input:
        dem=DEM,
        scene=case_scene,
    output:
        f"{OUT}/runs/{{case}}/seed{{seed}}.h5",
    log:
        f"{OUT}/logs/runs/{{case}}/seed{{seed}}.log",
    params:
        overrides=case_overrides,
    threads: config["threads_per_run"]
    # The study's runs (100-650 s a run in the paper profile) start before the trade's (15-230 s): the long
    # jobs first and the short ones after them, so that no core is left with one long run at the end.
    priority: 1
    resources:
        runtime=240,
        mem_mb=2000,
    # The case's overrides are params: changing a case in study/config.yaml reruns that case only.
    # --resume continues from the last checkpointed batch if an earlier attempt was killed; --restart-if-changed
    # starts afresh (removing the checkpoint, with a line in the log) when that attempt ran another scene, as
    # after an edit of the case: resuming it would mix the two scenes (docs/run-file.md, "The checkpoint").
    # --no-xdmf: the ParaView description is rule xdmf's output, made on request (no figure reads it); written
    # here it would be a file Snakemake does not know (left by --delete-all-output, stale after a rerun).
    shell:
        "{input.dem:q} run {input.scene:q} --out {output:q} --resume --restart-if-changed --no-xdmf "
        "--threads {threads} {params.overrides} > {log:q} 2>&1"


# The ParaView description of one run (docs/run-file.md, "RUN.xdmf"), on request only:
# snakemake --cores 1 results/P/runs/CASE/seedN.xdmf --config profile=P (the target before --config, which takes
# every word after it)
rule xdmf:
    input:
        dem=DEM,
        run=f"{OUT}/runs/{{case}}/seed{{seed}}.h5",
    output:
        f"{OUT}/runs/{{case}}/seed{{seed}}.xdmf",
    log:
        f"{OUT}/logs/xdmf/{{case}}/seed{{seed}}.log",
    shell:
        "{input.dem:q} xdmf {input.run:q} > {log:q} 2>&1"


rule profile:
    input:
        dem=DEM,
        run=f"{OUT}/runs/{{case}}/seed{{seed}}.h5",
    output:
        f"{OUT}/profiles/{{case}}/seed{{seed}}-h{{slab}}d.h5",
    log:
        f"{OUT}/logs/profiles/{{case}}/seed{{seed}}-h{{slab}}d.log",
    params:
        slab_height=lambda w: float(w.slab) * D_PARTICLE,
    shell:
        "{input.dem:q} profile {input.run:q} --slab-height {params.slab_height} --out {output:q} > {log:q} 2>&1"


# A run whose scene measured its final profile at another slab height than the study's slab_height_d: a copy with
# the profile recomputed at slab_height_d, read by the fits and figures instead of the run (common.smk,
# profiled_runs). No new simulation: changing slab_height_d re-profiles and refits only.
rule reslab:
    input:
        dem=DEM,
        run=f"{OUT}/runs/{{case}}/seed{{seed}}.h5",
    output:
        f"{OUT}/reslab/{{case}}/seed{{seed}}-h{{slab}}d.h5",
    log:
        f"{OUT}/logs/reslab/{{case}}/seed{{seed}}-h{{slab}}d.log",
    params:
        slab_height=lambda w: float(w.slab) * D_PARTICLE,
    shell:
        "cp {input.run:q} {output:q} && {input.dem:q} profile {output:q} --slab-height {params.slab_height} > {log:q} 2>&1"
