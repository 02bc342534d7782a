# Snakemake profile for a SLURM cluster (Snakemake 7's built-in --slurm executor).
# Use:  snakemake --profile study/profiles/slurm --config profile=paper
# Per-rule resources (runtime in minutes, memory, cores) are declared in the rules (study/rules/*.smk);
# site details go here: set slurm_account and slurm_partition to your site's values (or give them on the
# command line: --default-resources replaces this list, so give all four).
# Tested on a one-node SLURM 22.05 cluster by tests/pipeline/slurm_cluster.sh (make slurm-test).
slurm: true
# The builds and study_info take "all cores" (workflow.cores), which --slurm leaves undefined unless set:
# this is the --cpus-per-task of those jobs (a node must have as many); simulations take threads_per_run.
cores: 8
jobs: 100
latency-wait: 60
retries: 1
# No rerun-incomplete: when Snakemake itself dies (a dropped login session) while its SLURM jobs go on and
# finish, it marks their run files incomplete, and rerun-incomplete would delete those finished runs and
# start them from zero. Snakemake then stops and names the files instead; README, "On a SLURM cluster".
default-resources:
  - slurm_account=YOUR_ACCOUNT
  - slurm_partition=YOUR_PARTITION
  - runtime=30
  - mem_mb=2000
