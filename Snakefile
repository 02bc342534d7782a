# The Janssen silo study: simulate every case x repeat, recompute profiles, fit, draw, tabulate, write the paper.
#   snakemake --cores all                          quick profile (study/config.yaml: profile)
#   snakemake --cores all --config profile=paper   the real reproduction
#   snakemake -n --config profile=paper            dry run: every case x repeat of the paper
#   snakemake check_reproduction --config profile=ci   the run's key numbers against reproduction/ci/
# Rules are short and declare their inputs (programs, scenes, configuration) and outputs; physics lives in
# src/, plotting in figures/, numbers in the fitter's generated macros.

configfile: "study/config.yaml"


include: "study/rules/common.smk"
include: "study/rules/simulate.smk"
include: "study/rules/fit.smk"
include: "study/rules/trade.smk"
include: "study/rules/figures.smk"
include: "study/rules/paper.smk"
include: "study/rules/reproduction.smk"


rule all:
    input:
        f"{OUT}/paper/paper.pdf",
        f"{OUT}/manifest.json",
