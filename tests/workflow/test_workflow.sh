#!/bin/sh
# Runs the workflow's smallest rule chain end to end (generate a 6 x 6 tissue -> projected p0
# sweep -> epivae-analyze -> Fig. S2) with tests/workflow/tiny.yaml in a temporary directory, then
# checks the outputs and that Snakemake's bookkeeping is incremental (nothing to redo; a changed
# sweep parameter redoes the sweep and what depends on it, not the tissue).
# Environment: EPIVAE_BUILD (build folder), EPIVAE_SOURCE (source tree). Exit 77 = skipped.
set -eu
tag=wf; . "$(dirname "$0")/lib.sh"
fig=figures/figS2_shape_index
run() {
  snakemake -s "$SRC/workflow/Snakefile" --configfile "$SRC/tests/workflow/tiny.yaml" \
    --config bin="$BUILD" --cores 2 "$@"
}
run "$fig.png" > run.log 2>&1 || { cat run.log; echo "FAIL: the workflow failed"; exit 1; }
for f in results/tiny/tissues/d0.437.h5 results/tiny/p0/d0.437.h5 results/tiny/analysis/p0/d0.437.h5 \
         "$fig.png" "$fig.pdf"; do
  [ -s "$f" ] || { echo "FAIL: $f missing or empty"; exit 1; }
done
/usr/bin/python3 - "$fig.png" results/tiny/analysis/p0/d0.437.h5 results/tiny/p0/d0.437.h5 <<'PY'
import sys, math, h5py, numpy as np
png, ana, sweep = sys.argv[1:]
assert open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG"
with h5py.File(ana, "r") as f:
    assert f.attrs["schema"].decode() == "epivae-analysis", f.attrs["schema"]
    a = {k: v for k, v in f["files/000"].attrs.items()}
    dev = f["files/000/steps/dev_mean"][()]
    p0 = f["files/000/steps/p0"][()]
with h5py.File(sweep, "r") as f:
    assert f.attrs["model"].decode() == "projected"
    assert f.attrs["control"].decode() == "p0"
    n = len(f["sweep/control"])
q6 = 2 ** 1.5 * 3 ** 0.25
d, qmin, qstar = float(a["d"]), float(a["q_min"]), float(a["q_star"])
print(f"d = {d:.4f}, q_min = {qmin:.5f}, q* = {qstar:.5f}, {n} sweep rows, {int(a['n_unconverged'])} unconverged")
assert 0 < d < 1, d
assert n >= 17 and int(a["n_refined"]) > 0, "the sweep has its 17 grid steps and bisection rows"
assert math.isfinite(qmin) and math.isfinite(qstar)
# no packing of unit-area polygons beats the hexagon; q* is where every cell matches p0
assert q6 - 1e-9 <= qmin <= qstar <= 4.3, (qmin, qstar)
# compatible above q*, incompatible below: |<p> - p0| < threshold exactly from q* on
o = np.argsort(p0)
assert np.all(dev[o][p0[o] >= qstar] < 1e-6) and np.all(dev[o][p0[o] < qstar - 1e-9][:1] > 1e-6)
PY
# scripts/sweep-status.py counts the sweep's states by status, as /sweep/status has them
/usr/bin/python3 "$SRC/scripts/sweep-status.py" results/tiny > status.md || { cat status.md; echo "FAIL: sweep-status.py"; exit 1; }
/usr/bin/python3 - status.md results/tiny/p0/d0.437.h5 <<'PY'
import sys, h5py, numpy as np
rows = {l.split("|")[1].strip(): [int(x) for x in l.split("|")[2:8]] for l in open(sys.argv[1])
        if l.startswith("| p0 ") or l.startswith("| all ")}
with h5py.File(sys.argv[2], "r") as f:
    st = f["sweep/status"][()]
want = [1, st.size] + [int(np.sum(st == c)) for c in range(4)]
assert rows.get("p0") == want, (rows, want)
assert rows["all"][1] >= st.size, rows
PY
# incremental: nothing to redo
run -n "$fig.png" > dry.log 2>&1 || { cat dry.log; exit 1; }
grep -q "Nothing to be done" dry.log || { cat dry.log; echo "FAIL: a re-run would redo work"; exit 1; }
# a changed sweep parameter: the sweep and its descendants, not the tissue
run -n "$fig.png" --config bin="$BUILD" 'p0_sweep={range: "3.5:4.3:17", refine: 0.005}' > dry2.log 2>&1 \
  || { cat dry2.log; exit 1; }
grep -qw "p0_sweep" dry2.log && grep -qw "figS2" dry2.log && ! grep -qw "generate" dry2.log \
  || { cat dry2.log; echo "FAIL: a changed p0-sweep parameter should redo the sweep only"; exit 1; }
# the per-tissue minimizer: newton for this tissue redoes its sweep, with newton on the command line
run -n -p "$fig.png" --config bin="$BUILD" 'minimizer={d0.437: newton}' > dry3.log 2>&1 || { cat dry3.log; exit 1; }
grep -qw "p0_sweep" dry3.log && grep -q -- "--minimizer newton --max-steps 2000" dry3.log && ! grep -qw "generate" dry3.log \
  || { cat dry3.log; echo "FAIL: minimizer={d0.437: newton} should redo the p0 sweep with --minimizer newton"; exit 1; }
# per model: {projected: newton} reaches the (projected) p0 sweep, {vae: newton} does not
run -n -p "$fig.png" --config bin="$BUILD" 'minimizer={d0.437: {projected: newton}}' > dry4.log 2>&1 || { cat dry4.log; exit 1; }
grep -q -- "--minimizer newton" dry4.log \
  || { cat dry4.log; echo "FAIL: minimizer={d0.437: {projected: newton}} should reach the p0 sweep"; exit 1; }
run -n -p "$fig.png" --config bin="$BUILD" 'minimizer={d0.437: {vae: newton}}' > dry5.log 2>&1 || { cat dry5.log; exit 1; }
grep -q "Nothing to be done" dry5.log && ! grep -q -- "--minimizer newton" dry5.log \
  || { cat dry5.log; echo "FAIL: minimizer={d0.437: {vae: newton}} should leave the projected p0 sweep alone"; exit 1; }
echo "PASS"
