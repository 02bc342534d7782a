# The reproduction check (docs/reproduction.md): this profile's case fits against the committed record
# reproduction/<profile>/. Not part of rule all (a profile without a record still makes its paper):
#   snakemake check_reproduction --cores 2 --config profile=ci
# The report lands in results/<profile>/reproduction/check.txt; the job fails on any number outside the
# record's repeat scatter (make check-reproduction runs the same script).
import glob

RECORD = f"reproduction/{PROFILE}"


rule check_reproduction:
    input:
        fits=case_fits(),
        manifest=f"{OUT}/manifest.json",
        record=sorted(glob.glob(f"{RECORD}/fits/*.json")),
    output:
        f"{OUT}/reproduction/check.txt",
    log:
        f"{OUT}/logs/reproduction/check.log",
    # (lambdas: the directories, not files of them, are what the script takes)
    params:
        record=lambda wildcards: RECORD,
        results=lambda wildcards: OUT,
    script:
        "../scripts/check_reproduction.py"


# What this configuration made, as paths under the results directory: the records and the check read only
# these (docs/reproduction.md), so that a case, a repeat or a trade run left from an earlier configuration in
# the same results directory is not recorded or compared as if it were this one's.
rule manifest:
    input:
        fits=case_fits(),
        runs=all_runs(),
        trade=trade_all_statuses(),
    output:
        f"{OUT}/manifest.json",
    log:
        f"{OUT}/logs/reproduction/manifest.log",
    # (a lambda: the directory, not a file of it, is what the script takes)
    params:
        out=lambda wildcards: OUT,
    script:
        "../scripts/write_manifest.py"
