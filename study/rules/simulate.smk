# Build the programs, run every case x repeat, recompute the final packings' profiles.


rule build:
    input:
        engine_sources(),
    output:
        dem=DEM,
        fit=FIT,
    log:
        f"{BUILD}/build.log",
    params:
        build=lambda wildcards, output: os.path.dirname(os.path.dirname(os.path.dirname(output.dem))),
    threads: workflow.cores
    shell:
        "(cmake -S . -B {params.build} -DCMAKE_BUILD_TYPE=Release && "
        "cmake --build {params.build} -j{threads} --target dem janssen-fit) > {log} 2>&1"


rule simulate:
    input:
        dem=DEM,
        scene=case_scene,
        config="study/config.yaml",
    output:
        f"{OUT}/runs/{{case}}/seed{{seed}}.h5",
    log:
        f"{OUT}/logs/runs/{{case}}/seed{{seed}}.log",
    params:
        overrides=case_overrides,
    threads: config["threads_per_run"]
    resources:
        runtime=240,
        mem_mb=2000,
    # --resume continues from the last checkpointed batch if an earlier attempt was killed.
    shell:
        "{input.dem} run {input.scene} --out {output} --resume --threads {threads} {params.overrides} > {log} 2>&1"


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
        "{input.dem} profile {input.run} --slab-height {params.slab_height} --out {output} > {log} 2>&1"
