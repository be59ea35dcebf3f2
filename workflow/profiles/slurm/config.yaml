# Snakemake 7.x profile for a Slurm cluster:
#   snakemake -s workflow/Snakefile --configfile workflow/config/paper.yaml --profile workflow/profiles/slurm
# Every rule is one single-threaded process; its runtime (minutes), mem_mb and cpus_per_task come
# from the `resources:` section of the configuration file (per rule kind). Set your partition and
# account below (or on the command line: --default-resources slurm_partition=... slurm_account=...).
slurm: true
jobs: 200                 # jobs queued at once
latency-wait: 60          # shared file systems can be slow to show outputs
keep-going: true
rerun-incomplete: true
printshellcmds: true
max-jobs-per-second: 5
max-status-checks-per-second: 1   # Snakemake 7 turns anything above 1 (the default is 10) into 0.03: one sacct round per 33 s
default-resources:
  - runtime=60
  - mem_mb=2000
  - cpus_per_task=1
#  - slurm_partition=compute
#  - slurm_account=myproject
