# epivae workflow, "paper" configuration: 1024 cells (32 x 32), the paper's preparation protocol
# (SM II: melt 1000 at sigma = 0.5, quench at the preset's rate, relax 1000), p0 resolution 1e-3
# refined to 1e-5, xi resolution 0.02 refined to 1e-4, the default force tolerances (1e-12
# projected, 1e-10 3D). On 2 cores it runs in about 20 minutes (docs/workflow.md gives what was
# measured); locally or on a cluster:
#
#   snakemake -s workflow/Snakefile --configfile workflow/config/paper.yaml --profile workflow/profiles/slurm
#   snakemake -s workflow/Snakefile --configfile workflow/config/paper.yaml --cores 2     # locally

name: paper
bin: build
results: results/paper
figures: figures/paper          # PNG + PDF (docs/img/paper/ keeps the PNGs)
values: figures/values-paper.md
python: /usr/bin/python3
rerun_on_tool_change: false   # a rebuilt tool does not redo hours of sweeps (use --forcerun / delete files)

tissues:
  # The reference samples of data/ (data/README.md): the quench rate and seed that --target-d found,
  # and the random generator that made them, which reproduce those files' datasets without the
  # search (checked for d0.493 with 0.3.0). Before 0.3.0 the rng key was missing: from 0.2.0 on
  # (default generator xoshiro256ss-x8) these lines made other tissues than data/'s (d0.493: d = 0.500).
  d0.493: {preset: d0.493, nx: 32, ny: 32, t1_tension: negate, quench_rate: 0.37433827972510686, quench_seed: 3000010, rng: xoshiro256ss}
  d0.437: {preset: d0.437, nx: 32, ny: 32, seed: 2, quench_rate: 0.2680462751068264, quench_seed: 1793005381, rng: xoshiro256ss-x8}
  d0.213: {preset: d0.213, nx: 32, ny: 32, quench_rate: 0.0017360490017612157, quench_seed: 8000025, rng: xoshiro256ss}
  hex:    {preset: hex, nx: 32, ny: 32}
levels: [d0.493, d0.437, d0.213]
ordered: hex
disordered: d0.437

# Minimizer: the tool's default (--minimizer auto: newton wherever it applies, else FIRE). A key
# `minimizer: {TISSUE: METHOD}` or `{TISSUE: {projected: M, vae: M, asymmetric: M}}` overrides it.
newton_max_steps_asymmetric: 10000

projected: {perturb: 1.0e-3, ftol: 1.0e-12, max_steps: 1000000, seed: 1}
vae:       {kV: 100, perturb: 1.0e-3, ftol: 1.0e-10, max_steps: 1000000, seed: 1}
threshold: 1.0e-6

p0_sweep: {range: "3.4:4.4:1001", refine: 1.0e-5}

xi_sweep: {range: "0.2:3.0:141", refine: 1.0e-4}
diagram:
  hex:    {"0": [5.72, 5.73, 5.75, 5.8, 5.85, 5.9, 6.0, 6.2, 6.4],
           "0.5": [5.6, 5.62, 5.65, 5.7, 5.75, 5.8, 5.9, 6.1, 6.3],
           "-0.5": [5.85, 5.86, 5.88, 5.92, 5.97, 6.05, 6.15, 6.35, 6.55]}
  d0.437: {"0": [5.86, 5.88, 5.9, 5.95, 6.0, 6.1, 6.2, 6.4],
           "0.5": [5.74, 5.76, 5.8, 5.85, 5.9, 6.0, 6.1, 6.3],
           "-0.5": [5.99, 6.01, 6.05, 6.1, 6.15, 6.25, 6.35, 6.55]}
  d0.493: {"0": [6.01, 6.03, 6.06, 6.1, 6.15, 6.25, 6.35, 6.55]}
  d0.213: {"0": [5.83, 5.85, 5.88, 5.92, 5.97, 6.05, 6.15, 6.35]}
fig2c: {gamma: 0.5, S0: [5.5, 5.729, 5.8]}

fig1: {xi_sweep: "0.3:2.7:25", xi: [0.4, 1.0, 2.5], S0_ordered: 5.75, S0_disordered: 5.9,
       gamma: 0.5, fraction: 0.1}

fig3a: {tissue: hex, S0: 5.85, gamma: [-0.02, 0, 0.02], xi_sweep: "0.3:2.3:201"}
fig3c: {tissue: hex, S0: 5.85, gamma_sweep: "-0.2:0.2:81", xi: 0.93}
meanfield:
  tissue: hex
  T: [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1]
  xi_sweep: "0.3:1.7:29"
  refine: 1.0e-6
  T_chi: [-0.04, -0.02, -0.01, -0.005, 0, 0.005, 0.01, 0.02, 0.04]
  kV: [100, 10000]
  n_gamma: 10
  gamma_scale: 0.1
  gamma_T0: 2.0e-5

figS3: {tissue: d0.437, xi: 0.93, S0_compatible: 6.0, S0_incompatible: 5.6}
figS4: {tissue: hex, S0: 5.85, gamma: 0, xi_sweep: "0.3:2.3:101",
        panels: [{kh: 1, h0: 1.25}, {kh: 0, h0: 1.0}, {kh: 1, h0: 0.9}]}
figS5: {tissue: d0.437, xi: 0.93, S0: 6.0, gamma: 0, kP: 1.0, L0: "3.4:4.2:41"}   # L0 >= 4.25: docs/workflow.md, Known problems

xdmf: {every: 2}

resources:
  generate: {runtime: 240, mem_mb: 2000}
  sweep:    {runtime: 1440, mem_mb: 4000}
  analyze:  {runtime: 30, mem_mb: 4000}
  figure:   {runtime: 30, mem_mb: 4000}
