# Snakemake profile for a SLURM cluster (Snakemake 7's built-in --slurm executor).
# Use:  snakemake --profile study/profiles/slurm --config profile=paper
# Per-rule resources (runtime in minutes, memory, cores) are declared in the rules (study/rules/*.smk);
# site details go here: set slurm_account and slurm_partition to your site's values.
slurm: true
jobs: 100
latency-wait: 60
retries: 1
rerun-incomplete: true
default-resources:
  - slurm_account=YOUR_ACCOUNT
  - slurm_partition=YOUR_PARTITION
  - runtime=30
  - mem_mb=2000
