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
max-status-checks-per-second: 1   # job-state queries (sacct); Snakemake 7 turns any value above 1,
                                  # the default 10 among them, into 0.03: one query per 33 s
default-resources:
  - runtime=60
  - mem_mb=2000
  - cpus_per_task=1
#  - slurm_partition=compute
#  - slurm_account=myproject
# A sweep and the analysis of its output run as one Slurm job (group `sweep`); the figures, tables
# and values run where Snakemake runs (localrules in the Snakefile). A Slurm job costs 5-15 s
# beyond its command (submission, scheduling, Snakemake started twice in it, the status polls).
# Few nodes and small sweeps (the quick configuration) gain from fewer, longer jobs: one job per
# tissue with `--groups` that also holds generate=sweep, or --group-components sweep=N --cores 1;
# not here, as they run a tissue's sweeps in series (numbers: docs/workflow.md).
groups:
  - p0_sweep=sweep
  - xi_sweep=sweep
  - mf_window_sweep=sweep
  - vae_fig1=sweep
  - vae_fig3a=sweep
  - freebox_gamma=sweep
  - mf_chi_sweep=sweep
  - vae_state=sweep
  - vae_height=sweep
  - vae_asymmetric=sweep
  - analyze=sweep
