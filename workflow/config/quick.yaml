# epivae workflow, "quick" configuration: every figure of the paper in a few minutes on 2 cores.
# Small tissues (16 x 16 cells), a shortened preparation protocol (melt and relax 100 time units
# instead of 1000; the quench rates are the paper's), coarse sweeps, looser force tolerance in
# the projected model (classification threshold stays 1e-6). Numbers from it are NOT the paper's
# resolution: see paper.yaml.
#
#   snakemake -s workflow/Snakefile --configfile workflow/config/quick.yaml --cores 2

name: quick
bin: build                    # meson build folder, relative to the repository root (or absolute)
results: results/quick        # intermediate HDF5 files (relative to the working directory)
figures: figures              # PNG + PDF + values.md
python: /usr/bin/python3      # Debian's python3 (h5py, numpy, matplotlib)
rerun_on_tool_change: true    # a rebuilt tool (newer binary) redoes what it made

# ---- tissues (epivae-generate). preset + overrides; d levels of SM II.
tissues:
  d0.493: {preset: d0.493, nx: 16, ny: 16, melt_time: 100, relax_time: 100, seed: 1}
  d0.437: {preset: d0.437, nx: 16, ny: 16, melt_time: 100, relax_time: 100, seed: 1}
  d0.213: {preset: d0.213, nx: 16, ny: 16, melt_time: 100, relax_time: 100, seed: 1}
  hex:    {preset: hex, nx: 16, ny: 16}
  hexs:   {preset: hex, nx: 4, ny: 4}        # a small hexagonal lattice: energies, mean field
levels: [d0.493, d0.437, d0.213]   # the three disorder levels (Fig. S1, S2)
ordered: hex                       # ordered tissue of Fig. 1, 2
disordered: d0.437                 # the main text's disordered sample

# ---- relaxer settings shared by every run of a model
projected: {perturb: 1.0e-3, ftol: 1.0e-9, max_steps: 300000, seed: 1}
vae:       {kV: 100, perturb: 1.0e-3, ftol: 1.0e-10, max_steps: 300000, seed: 1}
threshold: 1.0e-6                  # analysis: compatible when |<p> - p0| < threshold

# ---- Fig. S2(a-c): projected p0 sweeps of every level (+ the hexagonal lattice, for q* = q6)
p0_sweep: {range: "3.4:4.4:51", refine: 2.0e-3}

# ---- projected xi sweeps (Fig. 2c, S2d, rigidity diagrams)
xi_sweep: {range: "0.2:2.6:13", refine: 2.0e-2}
# Rigidity diagrams: S0 values of the xi sweeps, per tissue and gamma (keys are gamma values).
diagram:
  hex:    {"0": [5.70, 5.75, 5.85, 6.0], "0.5": [5.6, 5.7, 5.85], "-0.5": [5.87, 5.95, 6.1]}
  d0.437: {"0": [5.9, 6.1], "0.5": [5.8, 6.0], "-0.5": [6.05, 6.2]}
  d0.493: {"0": [6.15, 6.3]}
  d0.213: {"0": [5.9, 6.1]}
fig2c: {gamma: 0.5, S0: [5.5, 5.729, 5.8]}      # d0.437 (Fig. 2c) and hex (Fig. S2d)

# ---- Fig. 1 / 2(a,b): 3D VAE xi sweeps, snapshots
fig1: {xi_sweep: "0.3:2.7:25", xi: [0.4, 1.0, 2.5], S0_ordered: 5.75, S0_disordered: 5.9,
       gamma: 0.5, fraction: 0.1}

# ---- Fig. 3
fig3a: {tissue: hexs, S0: 5.85, gamma: [-0.02, 0, 0.02], xi_sweep: "0.3:2.3:81"}
fig3c: {tissue: hexs, S0: 5.85, gamma_sweep: "-0.2:0.2:41", xi: 0.93}
meanfield:
  tissue: hexs
  T: [0.005, 0.01, 0.02, 0.04, 0.08]    # window sweeps at S0 = S0*(q6) + T (Fig. 3b)
  xi_sweep: "0.3:1.7:15"
  refine: 1.0e-5
  T_chi: [-0.04, -0.02, -0.01, 0, 0.01, 0.02, 0.04]   # free-box gamma sweeps (chi, isotherm)
  kV: [100, 10000]                    # the theory is kV -> infinity; 100 is the paper's
  n_gamma: 8                          # gamma in +-gamma_scale |T|^(3/2) (T = 0: gamma_T0)
  gamma_scale: 0.1
  gamma_T0: 2.0e-5

# ---- Supplemental 3D figures
figS3: {tissue: d0.437, xi: 0.93, S0_compatible: 6.0, S0_incompatible: 5.6}
figS4: {tissue: hexs, S0: 5.85, gamma: 0, xi_sweep: "0.3:2.3:41",
        panels: [{kh: 1, h0: 1.25}, {kh: 0, h0: 1.0}, {kh: 1, h0: 0.9}]}
figS5: {tissue: d0.437, xi: 0.93, S0: 6.0, gamma: 0, kP: 1.0, L0: "3.4:4.2:17"}   # L0 >= 4.3 does not converge (docs/workflow.md)

# ---- ParaView export (tools/epivae-xdmf)
xdmf: {every: 4}

# ---- Slurm resources per rule kind (minutes, MB); ignored by local runs
resources:
  generate: {runtime: 30, mem_mb: 1000}
  sweep:    {runtime: 60, mem_mb: 2000}
  analyze:  {runtime: 10, mem_mb: 2000}
  figure:   {runtime: 10, mem_mb: 2000}
