# epivae workflow, "paper-method" configuration (workflow/rules/paper_method.smk, docs/results.md
# "Where we differ from the paper, and why"): the paper's relaxation method (explicit Euler,
# dt/eta = 1e-3, a fixed integration time T a state) on p0 sweeps near q*, the generator's
# conventions at the paper's three quench rates (N = 256 screen), and P(n) beside Fig. S1 d-f.
#
#   nice -n 19 snakemake -s workflow/Snakefile --configfile workflow/config/paper-method.yaml --cores 1

name: paper-method
bin: build
results: results/paper-method
figures: figures/paper-method
python: /usr/bin/python3
rerun_on_tool_change: false

paper_method:
  dt: 1.0e-3
  # mean criterion |<p> - p0| < mean_tol (the paper's, Fig. S2c), per-cell max_k |p_k - p0| <= cell_tol
  mean_tol: 1.0e-10
  cell_tol: 1.0e-6
  # near q*: p0 from q* - below to q* + above (continued from below); q_min: <p> of a low-p0 sweep
  below: 0.01
  above: 0.03
  low: "3.4:3.7:4"
  # q_star: the converged (Newton) q*: data/ samples from the paper configuration
  # (figures/values-paper.md), the 256-cell ones from figures/ensemble/samples (same command)
  samples:
    d0.213_N1024: {tissue: data/tissue_d0.213.h5, q_star: 3.8149}
    d0.437_N1024: {tissue: data/tissue_d0.437.h5, q_star: 3.8373}
    d0.493_N1024: {tissue: data/tissue_d0.493.h5, q_star: 4.0000}
    d0.213_N256: {generate: "--preset d0.213 --nx 16 --ny 16 --seed 1", q_star: 3.81194}
    d0.437_N256: {generate: "--preset d0.437 --nx 16 --ny 16 --seed 2", q_star: 3.82896}
    d0.493_N256: {generate: "--preset d0.493 --nx 16 --ny 16 --seed 1", q_star: 4.0000}
  # integration time T per state -> p0 step of the near sweep
  runs:
    d0.213_N1024: {10: 0.002, 100: 0.002}
    d0.437_N1024: {10: 0.002, 100: 0.002}
    d0.493_N1024: {10: 0.002, 100: 0.002}
    d0.213_N256: {10: 0.002, 100: 0.002, 1000: 0.004}
    d0.437_N256: {10: 0.002, 100: 0.002, 1000: 0.004}
    d0.493_N256: {10: 0.002, 100: 0.002, 1000: 0.004}

# the paper's single samples (Fig. S1, S2), marked on the figures
paper:
  d0.493: {d: 0.493, q_min: 3.806, q_star: 4.005}
  d0.437: {d: 0.437, q_min: 3.792, q_star: 3.855}
  d0.213: {d: 0.213, q_min: 3.755, q_star: 3.820}

# the generator's conventions at the paper's three rates (preset protocol, no --target-d), N = 256
generator_screen:
  size: 16
  seeds: [1, 2, 3]
  presets: [d0.493, d0.437, d0.213]
  variants:
    default: ""
    zero: "--t1-tension zero"
    keep: "--t1-tension keep"
    negate: "--t1-tension negate"
    len1.1: "--t1-length 1.1"
    len3: "--t1-length 3"
    lth0.005: "--t1-threshold 0.005"
    lth0.02: "--t1-threshold 0.02"
    dt5e-4: "--dt 5e-4"

# P(n) beside Fig. S1 d-f: the data samples and the committed N = 1024 ensemble
pn:
  tissues: {d0.493: data/tissue_d0.493.h5, d0.437: data/tissue_d0.437.h5, d0.213: data/tissue_d0.213.h5}
  ensemble: figures/ensemble/samples
  size: 1024

resources:
  generate: {runtime: 60, mem_mb: 2000}
  sweep:    {runtime: 120, mem_mb: 4000}
  figure:   {runtime: 10, mem_mb: 2000}
