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
# A sweep and the analysis of its output run as one Slurm job (one job costs ~5 s beyond its
# command: Snakemake starts twice in it). Small configurations on few nodes gain a little more
# from --group-components sweep=4 --cores 1 (four such pairs in series on one CPU); not here, as
# it would run four of the paper's long sweeps in series. Numbers: docs/workflow.md.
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
