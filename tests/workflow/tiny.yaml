# The workflow test's configuration (tests/workflow/test_workflow.sh): the smallest rule chain
# generate -> projected p0 sweep -> analyze -> Fig. S2 (its p0 panels) on a 6 x 6 tissue.
name: tiny
bin: build            # overridden by the test (--config bin=$EPIVAE_BUILD)
results: results/tiny
figures: figures
python: /usr/bin/python3
tissues:
  d0.437: {preset: d0.437, nx: 6, ny: 6, melt_time: 20, relax_time: 20, seed: 3}
levels: [d0.437]
ordered: hex          # not generated here: Fig. S2(d) says "not in this configuration"
disordered: d0.437
projected: {perturb: 1.0e-3, ftol: 1.0e-9, max_steps: 200000, seed: 1}
vae: {kV: 100, perturb: 1.0e-3, ftol: 1.0e-10, max_steps: 200000, seed: 1}
threshold: 1.0e-6
p0_sweep: {range: "3.5:4.3:17", refine: 1.0e-2}
xi_sweep: {range: "0.3:2.5:12", refine: 1.0e-2}
diagram: {}
fig2c: {gamma: 0.5, S0: []}
