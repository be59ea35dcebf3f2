#!/bin/sh
# The ensemble rules (workflow/rules/ensemble.smk) end to end on the ensemble-quick configuration
# made tiny (2 levels x 2 samples of 36 cells, a short protocol, a coarse p0 sweep), in a temporary
# directory: the table's rows against the samples' rows, the page and figures, and the resumption
# the configuration promises: the swept files are temporary, the kept samples (`keep`, here kept/)
# are not, so that a fresh checkout holding only the kept samples redoes no sample, and one that
# lacks a sample redoes that sample alone.
# Environment: EPIVAE_BUILD (build folder), EPIVAE_SOURCE (source tree). Exit 77 = skipped.
set -eu
tag=ens; . "$(dirname "$0")/lib.sh"
run() {
  snakemake -s "$SRC/workflow/Snakefile" --configfile "$SRC/workflow/config/ensemble-quick.yaml" \
    --config bin="$BUILD" keep=kept 'ensemble={levels: [d0.437, d0.213], sizes: [36], samples: 2, protocol: {melt_time: 20, relax_time: 20}}' \
    'p0_sweep={range: "3.5:4.3:17", refine: 1.0e-2}' --cores 2 "$@"
}
run > run.log 2>&1 || { cat run.log; echo "FAIL: the ensemble workflow failed"; exit 1; }
R=results/ensemble-quick
for f in $R/ensemble.tsv $R/ensemble_samples.tsv figures/ensemble-quick.md \
         figures/ensemble-quick/ensemble_q_vs_d.png figures/ensemble-quick/ensemble_q_star_vs_N.png \
         kept/d0.437_N36_s1.h5 kept/d0.213_N36_s2.h5; do
  [ -s "$f" ] || { echo "FAIL: $f missing or empty"; exit 1; }
done
ls $R/p0/*.h5 >/dev/null 2>&1 && { echo "FAIL: the swept files should be temporary"; exit 1; }
/usr/bin/python3 - $R/ensemble.tsv $R/ensemble_samples.tsv figures/ensemble-quick.md <<'PY'
import csv, math, sys
import numpy as np
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
samples = list(csv.DictReader(open(sys.argv[2]), delimiter="\t"))
assert sorted(r["level"] for r in rows) == ["d0.213", "d0.437"], rows
assert len(samples) == 4, samples
for r in rows:
    assert int(r["N"]) == 36 and int(r["n_samples"]) == 2, r
    ss = [s for s in samples if s["level"] == r["level"]]
    assert len(ss) == 2, (r["level"], ss)
    for key in ("d", "q_min", "q_star"):
        x = np.array([float(s[key]) for s in ss])
        x = x[np.isfinite(x)]
        if len(x) == 0:
            continue
        assert math.isclose(float(r[key + "_mean"]), x.mean(), rel_tol=1e-9), (key, r, x)
        if len(x) > 1:
            assert math.isclose(float(r[key + "_sd"]), x.std(ddof=1), rel_tol=1e-6, abs_tol=1e-12), (key, r, x)
    quads = [int(float(s["n_quads"])) > 0 for s in ss]
    assert math.isclose(float(r["frac_quads"]), sum(quads) / len(quads)), r
    for s in ss:
        assert 0 <= float(s["d"]) < 1, s  # a 36-cell sample may come out all hexagons
page = open(sys.argv[3]).read()
assert "| d0.437 | 36 | 2 |" in page and "| d0.213 | 36 | 2 |" in page, page
print("ensemble table:", [(r["level"], r["d_mean"], r["q_min_mean"], r["q_star_mean"]) for r in rows])
PY
run -n > dry.log 2>&1 || { cat dry.log; exit 1; }
grep -q "Nothing to be done" dry.log || { cat dry.log; echo "FAIL: a finished run would redo work"; exit 1; }
# resumption: a fresh checkout has the kept samples only; they stand for their deleted sweeps
rm -rf results figures
run -n > dry2.log 2>&1 || { cat dry2.log; exit 1; }
grep -qE "^rule ensemble_(generate|p0_sweep|sample):" dry2.log && { cat dry2.log; echo "FAIL: the kept samples should not be redone"; exit 1; }
grep -qE "^(local)?rule ensemble_level:" dry2.log || { cat dry2.log; echo "FAIL: the table should be made again from the kept samples"; exit 1; }
rm kept/d0.213_N36_s2.h5
run -n > dry3.log 2>&1 || { cat dry3.log; exit 1; }
n_gen=$(grep -c "^rule ensemble_generate:" dry3.log || true)
grep -q "wildcards: level=d0.213, n=36, seed=2" dry3.log && [ "$n_gen" = 1 ] \
  || { cat dry3.log; echo "FAIL: a lost sample should redo that sample alone"; exit 1; }
echo "ok"
