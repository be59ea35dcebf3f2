# epivae workflow, "ensemble" configuration: M independent samples per disorder level and tissue
# size (workflow/rules/ensemble.smk, docs/workflow.md "Ensembles"). Each sample: the preset's
# protocol (melt 1000 at sigma = 0.5, quench at the preset's rate, relax 1000) with melt seed
# 1..M and no --target-d selection, then a projected p0 sweep whose --refine brackets q*.
# The samples' summaries go to `keep` (committed): a stopped run goes on from them.
#
#   snakemake -s workflow/Snakefile --configfile workflow/config/ensemble.yaml --profile workflow/profiles/slurm
#   snakemake -s workflow/Snakefile --configfile workflow/config/ensemble.yaml --cores 2 \
#       --config 'ensemble={sizes: [1024]}'                # locally: one size

name: ensemble
bin: build
results: results/ensemble
keep: figures/ensemble/samples     # one small HDF5 file a sample (epivae-analyze --ensemble -o)
figures: figures/ensemble
page: figures/ensemble.md
python: /usr/bin/python3
rerun_on_tool_change: false        # a rebuilt tool does not redo the kept samples

ensemble:
  levels: [d0.493, d0.437, d0.213]
  sizes: [256, 1024, 4096]         # cells: 16 x 16, 32 x 32, 64 x 64
  samples: 10                      # melt seeds 1..10
  protocol: {}                     # generator options over the preset's (none: the paper's SM II)

projected: {perturb: 1.0e-3, ftol: 1.0e-12, seed: 1}
threshold: 1.0e-6
# q_min is <p> at the lower end, p0 = 3.4; q* is bracketed to 1e-5 by --refine
p0_sweep: {range: "3.4:4.4:101", refine: 1.0e-5}

# the paper's single samples (its Table/Fig. S2), marked on the figures
paper:
  d0.493: {d: 0.493, q_min: 3.806, q_star: 4.005}
  d0.437: {d: 0.437, q_min: 3.792, q_star: 3.855}
  d0.213: {d: 0.213, q_min: 3.755, q_star: 3.820}

resources:
  generate: {runtime: 60, mem_mb: 2000}
  sweep:    {runtime: 720, mem_mb: 8000}
  analyze:  {runtime: 10, mem_mb: 2000}
  figure:   {runtime: 10, mem_mb: 2000}
