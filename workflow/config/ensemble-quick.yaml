# epivae workflow, "ensemble-quick" configuration: the ensemble rules (workflow/rules/ensemble.smk)
# on 3 samples of 256 cells per level, with the quick configuration's shortened protocol (melt and
# relax 100 time units) and a coarse p0 sweep: a few minutes on 2 cores. Numbers from it are NOT
# the paper's resolution: see ensemble.yaml.
#
#   snakemake -s workflow/Snakefile --configfile workflow/config/ensemble-quick.yaml --cores 2

name: ensemble-quick
bin: build
results: results/ensemble-quick
keep: results/ensemble-quick/samples   # the quick run redoes its samples (nothing committed)
figures: figures/ensemble-quick
page: figures/ensemble-quick.md
python: /usr/bin/python3
rerun_on_tool_change: true

ensemble:
  levels: [d0.493, d0.437, d0.213]
  sizes: [256]                     # 16 x 16 cells
  samples: 3                       # melt seeds 1..3
  protocol: {melt_time: 100, relax_time: 100}

projected: {perturb: 1.0e-3, ftol: 1.0e-10, seed: 1}
threshold: 1.0e-6
p0_sweep: {range: "3.4:4.4:51", refine: 1.0e-4}

paper:
  d0.493: {d: 0.493, q_min: 3.806, q_star: 4.005}
  d0.437: {d: 0.437, q_min: 3.792, q_star: 3.855}
  d0.213: {d: 0.213, q_min: 3.755, q_star: 3.820}
