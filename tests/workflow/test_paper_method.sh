#!/bin/sh
# The paper-method rules (workflow/rules/paper_method.smk, workflow/scripts/paper_method.py) on a
# tiny configuration: one 36-cell sample swept by explicit Euler at T = 1 and 30 near a given q*,
# a generator screen of two conventions, P(n) of one tissue. Checks the onset rule of the script on
# synthetic criteria, and the table's q*_Euler against the sweeps' own states.
# Environment: EPIVAE_BUILD (build folder), EPIVAE_SOURCE (source tree). Exit 77 = skipped.
set -eu
tag=pm; . "$(dirname "$0")/lib.sh"
"$BUILD/generator/epivae-generate" --preset d0.437 --nx 6 --ny 6 --melt-time 20 --relax-time 20 \
  --quiet -o t.h5
mkdir -p ens
cat > tiny.yaml <<YAML
name: pm-tiny
bin: $BUILD
results: results/pm
figures: out
python: /usr/bin/python3
paper_method:
  dt: 1.0e-3
  mean_tol: 1.0e-10
  cell_tol: 1.0e-6
  below: 0.02
  above: 0.06
  low: "3.5:3.7:2"
  samples:
    d0.437_N36: {tissue: $tmp/t.h5, q_star: 3.84}
  runs:
    d0.437_N36: {1: 0.02, 30: 0.02}
paper:
  d0.437: {d: 0.437, q_min: 3.792, q_star: 3.855}
generator_screen:
  size: 4
  seeds: [1, 2]
  presets: [d0.437]
  variants: {default: "--melt-time 5 --relax-time 5", negate: "--melt-time 5 --relax-time 5 --t1-tension negate"}
pn:
  tissues: {d0.493: $tmp/t.h5, d0.437: $tmp/t.h5, d0.213: $tmp/t.h5}
  ensemble: $tmp/ens
  size: 36
YAML
snakemake -s "$SRC/workflow/Snakefile" --configfile tiny.yaml --cores 2 > run.log 2>&1 \
  || { cat run.log; echo "FAIL: the paper-method workflow failed"; exit 1; }
for f in out/qstar_euler.md out/qstar_euler.csv out/qstar_euler.png out/generator_screen.md \
         out/generator_screen.csv out/pn_vs_paper.png out/pn_vs_paper.md; do
  [ -s "$f" ] || { echo "FAIL: $f missing or empty"; exit 1; }
done
PYTHONPATH="$SRC/workflow/scripts" /usr/bin/python3 - <<'PY'
import csv, math
import numpy as np
import paper_method as pm
p0 = np.array([3.0, 3.1, 3.2, 3.3, 3.4])
assert pm.onset(p0, np.array([0, 1, 0, 1, 1], bool)) == 3.3
assert pm.onset(p0[::-1], np.array([1, 1, 0, 1, 0], bool)) == 3.3   # sorted in p0 first
assert math.isnan(pm.onset(p0, np.array([1, 1, 1, 1, 0], bool)))    # not met at the top
assert pm.onset(p0, np.ones(5, bool)) == 3.0
rows = list(csv.DictReader(open("out/qstar_euler.csv")))
assert sorted(int(r["T"]) for r in rows) == [1, 30], rows
for r in rows:
    s = pm.read_sweep(f"results/pm/euler/d0.437_N36_T{r['T']}_near.h5")
    assert len(s["p0"]) == 5 and abs(s["p0"].min() - 3.82) < 1e-9, s["p0"]
    assert int(s["iterations"].max()) <= int(r["T"]) * 1000, s["iterations"]
    for key, ok in (("q_star_euler_mean", s["mean_dev"] < 1e-10), ("q_star_euler_cell", s["cell_dev"] <= 1e-6)):
        want = pm.onset(s["p0"], ok)
        got = float(r[key]) if r[key] else math.nan
        assert (math.isnan(want) and math.isnan(got)) or abs(want - got) < 1e-12, (key, r, want)
    lo = pm.read_sweep(f"results/pm/euler/d0.437_N36_T{r['T']}_low.h5")
    assert abs(float(r["q_min_euler"]) - lo["mean_p"].min()) < 1e-12
# the longer integration time relaxes further: a smaller deviation at every state of the sweep's top half
s1, s30 = (pm.read_sweep(f"results/pm/euler/d0.437_N36_T{T}_near.h5") for T in (1, 30))
assert np.all(s30["cell_dev"][2:] <= s1["cell_dev"][2:] * (1 + 1e-9)), (s1["cell_dev"], s30["cell_dev"])
scr = list(csv.DictReader(open("out/generator_screen.csv")))
assert sorted(r["variant"] for r in scr) == ["default", "negate"], scr
for r in scr:
    assert 0 <= float(r["d_mean"]) <= 1 and int(r["n"]) == 2, r
assert float([r for r in scr if r["variant"] == "default"][0]["d_shift"]) == 0.0
PY
echo "paper-method workflow: ok"
