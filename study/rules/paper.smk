# Generated tables and statements, then the paper. Every number of the text comes from a generated file.
GEN = f"{OUT}/generated"


# The profile's settings and the paper profile's are params, taken from the configuration Snakemake runs with
# (study/config.yaml with any --configfile or --config on top), not read from study/config.yaml: the table
# then states what the cases were made from, and an edit of a comment or of another key of the file does not
# rerun it.
rule table1:
    log:
        f"{OUT}/logs/generated/table1.log",
    input:
        scene=SCENES["cylinder"],
        texnumbers=TEXNUMBERS,
    output:
        table=f"{GEN}/table1.tex",
        profile=f"{GEN}/profile.tex",
    params:
        profile=PROFILE,
        settings=P,
        # None where the configuration has no paper profile (a user's file may keep only its own): the profile
        # statement then compares with nothing (a KeyError stopped the whole pipeline at parse time).
        paper_settings=config["profiles"].get("paper"),
        cases=CASES,
        slab_height_d=SLAB_HEIGHT_D,
    script:
        "../scripts/table1.py"


rule cases_table:
    log:
        f"{OUT}/logs/generated/cases_table.log",
    input:
        texnumbers=TEXNUMBERS,
    output:
        f"{GEN}/cases.tex",
    params:
        cases=CASES,
        repeats=len(SEEDS),
    script:
        "../scripts/cases_table.py"


rule study_info:
    log:
        f"{OUT}/logs/generated/study_info.log",
    input:
        runs=all_runs(),
        texnumbers=TEXNUMBERS,
    output:
        f"{GEN}/info.tex",
    params:
        version=git_version(),
    # The cores Snakemake was given, read from the job's threads (a param would make a rerun with another
    # --cores redo the paper).
    threads: workflow.cores
    script:
        "../scripts/study_info.py"


rule claims:
    log:
        f"{OUT}/logs/generated/claims.log",
    input:
        study=f"{OUT}/study/study.json",
        periodic=case_info("periodic")["runs"],
        base_profiles=base_case()["profiles"],
        texnumbers=TEXNUMBERS,
    output:
        tex=f"{GEN}/claims.tex",
        json=f"{GEN}/claims.json",
    params:
        diameter_cases=[c["name"] for c in diameter_series()],
        all_cylinder_cases=[n for n in CASES if CASES[n]["scene"] == "cylinder"],
        base_case=base_case()["name"],
        deep_case=deep_case()["name"],
    script:
        "../scripts/claims.py"


rule paper_numbers:
    log:
        f"{OUT}/logs/generated/paper_numbers.log",
    input:
        study=f"{OUT}/study/study.json",
        runs=all_profiled_runs(),
        texnumbers=TEXNUMBERS,
        slab_rules=SLAB_RULES,
        bulk_structure="study/scripts/bulk_structure.py",
    output:
        tex=f"{GEN}/numbers.tex",
        epoch=f"{GEN}/source_date_epoch",
    params:
        repeats=len(SEEDS),
        base_case=base_case(),
        periodic_case=case_info("periodic"),
        cylinder_cases=[case_info(n) for n in CASES if CASES[n]["scene"] == "cylinder"],
        diameter_series=diameter_series(),
        friction_series=friction_series(),
        contrast_case=contrast_case(),
        contrast_role=contrast_role(),
    script:
        "../scripts/paper_numbers.py"


# The PDF depends only on its inputs: SOURCE_DATE_EPOCH is the date of the newest run file (generated/
# source_date_epoch) and FORCE_SOURCE_DATE makes pdfTeX use it for \today, the creation date and the trailer
# ID, so a rebuild from the same results gives the same bytes (tests/pipeline/paper_checks.sh checks it).
# latexmk runs BibTeX on paper/references.bib and reruns LaTeX until the references are settled, with the settings
# of paper/latexmkrc alone (-norc: no system or user rc file). The paper takes four pdflatex passes: the first
# writes the citations, BibTeX the bibliography, the second the citation numbers (its text still shows [?]), the
# third sets them, which moves four labels (tab:parameters, sec:apparent, sec:saturation, sec:mobilisation) a
# page on at the same size of paper.aux, and the fourth confirms. A pass takes about half a second, and latexmk
# trusts a file whose time in whole seconds and size are unchanged: where the second and third passes wrote
# paper.aux in one second it stopped after three passes, exit 0, with "Label(s) may have changed" in the log
# (pipeline_paper_checks failed once; 13 of 100 perturbed rebuilds). The rc file ends each pass in a second of its
# own; tests/pipeline/latexmk_settles.py makes the same-second case on purpose and checks that it settles.
rule paper:
    input:
        tex="paper/paper.tex",
        bib="paper/references.bib",
        latexmkrc="paper/latexmkrc",
        figures=expand(f"{FIG}/{{fig}}.pdf", fig=FIGURES),
        study=rules.fit_study.output,
        epoch=f"{GEN}/source_date_epoch",
        generated=[f"{GEN}/table1.tex", f"{GEN}/profile.tex", f"{GEN}/cases.tex", f"{GEN}/info.tex",
                   f"{GEN}/claims.tex", f"{GEN}/trade.tex", f"{GEN}/settling.tex", f"{GEN}/numbers.tex"],
    output:
        f"{OUT}/paper/paper.pdf",
    log:
        f"{OUT}/logs/paper.log",
    params:
        build=f"{OUT}/paper/build",
    shell:
        "rm -rf {params.build:q} && mkdir -p {params.build:q}/figures {params.build:q}/generated && "
        "cp {input.tex:q} {input.bib:q} {input.latexmkrc:q} {params.build:q}/ && "
        "cp {input.figures:q} {params.build:q}/figures/ && "
        "cp {input.generated:q} {input.study:q} {params.build:q}/generated/ && "
        "epoch=$(cat {input.epoch:q}) && (cd {params.build:q} && SOURCE_DATE_EPOCH=$epoch FORCE_SOURCE_DATE=1 "
        "latexmk -norc -r latexmkrc paper.tex) > {log:q} 2>&1 && "
        "cp {params.build:q}/paper.pdf {output:q}"
