#!/bin/sh
# epivae-analyze --ensemble on real sweeps: three 8x8 d0.437 samples (seeds
# 4, 5, 6: one with quadrilaterals, two without) -> projected p0 sweeps with
# --refine, and a fourth sweep too short to reach q* (its q* undefined).
# The aggregates (-o HDF5, --tsv, --json) are checked against a recomputation
# in Python: d, P(4), the quadrilateral count from each sweep's /input, q_min
# and q* from the single-file analysis of each sweep. The two-stage use (one
# --ensemble -o per sample, then --ensemble over those files) gives the same
# outputs. Then the refusals.
# usage: test_ensemble.sh EPIVAE_GENERATE EPIVAE_RELAX3D EPIVAE_ANALYZE
set -u
G=$1 R=$2 A=$3
TEST_TAG=ens
. "$(dirname "$0")/testlib.sh"

for s in 4 5 6; do
    "$G" --preset d0.437 --nx 8 --ny 8 --seed $s --quiet -o "$D/t$s.h5" &&
        "$R" "$D/t$s.h5" --model projected --p0-sweep 3.6:4.2:7 --refine 1e-3 --quiet -o "$D/s$s.h5" ||
        { echo "FAIL: sample $s"; exit 1; }
done
"$R" "$D/t6.h5" --model projected --p0-sweep 3.6:3.7:3 --quiet -o "$D/short.h5" || { echo "FAIL: short sweep"; exit 1; }
S="$D/s4.h5 $D/s5.h5 $D/s6.h5 $D/short.h5"
for f in $S; do "$A" --quiet -o "$D/$(basename "$f" .h5).single.h5" "$f" > /dev/null || bad "single-file analysis $f"; done

# shellcheck disable=SC2086
"$A" --quiet --ensemble --label d0.437 -o "$D/ens.h5" --tsv "$D/tsv" $S > "$D/ens.txt" && ok "ensemble exit 0" ||
    bad "ensemble exit: $(cat "$D/ens.txt")"
# shellcheck disable=SC2086
"$A" --quiet --ensemble --label d0.437 --json $S > "$D/ens.json" || bad "ensemble --json"
[ "$(wc -l < "$D/tsv/ensemble.tsv")" -eq 2 ] && [ "$(wc -l < "$D/tsv/ensemble_samples.tsv")" -eq 5 ] &&
    head -n 1 "$D/tsv/ensemble.tsv" | grep -q "^level	N	n_samples	d_mean	d_sd	d_se	q_min_mean	q_min_sd	q_min_se	q_star_mean	q_star_sd	q_star_se	frac_quads	n_quadfree	q_star_quadfree_mean	q_star_quadfree_sd	n_critical	n_capped" &&
    head -n 1 "$D/tsv/ensemble_samples.tsv" | grep -q "^file	d	p4	n_quads	q_min	q_star	n_critical	n_capped	" &&
    ok "ensemble.tsv: one row; ensemble_samples.tsv: one row a sample" || bad "TSV layout"

$PY - "$D" <<'PYEOF' && ok "aggregates = the recomputation from /input and the single-file analyses" || bad "aggregates"
import csv, json, math, sys
import h5py
import numpy as np
D = sys.argv[1]
names = ["s4", "s5", "s6", "short"]
def s(x): return x.decode() if isinstance(x, bytes) else x
rows = []
for n in names:
    with h5py.File(f"{D}/{n}.h5", "r") as f:
        sides = np.diff(f["input/cells/offset"][:])
    with h5py.File(f"{D}/{n}.single.h5", "r") as g:
        a = g["files/000"].attrs
        rows.append(dict(file=f"{D}/{n}.h5", d=1 - np.mean(sides == 6), p4=np.mean(sides == 4),
                         n_quads=int(np.sum(sides == 4)), q_min=a["q_min"], q_star=a["q_star"],
                         n_critical=int(a["n_critical"]), n_capped=int(a["n_capped"]), nc=len(sides)))
assert math.isnan(rows[3]["q_star"]), "the short sweep has no q*"
assert rows[0]["n_quads"] > 0 and rows[1]["n_quads"] == 0 and rows[2]["n_quads"] == 0, [r["n_quads"] for r in rows]
def agg(v):
    v = np.array([x for x in v if np.isfinite(x)])
    sd = np.std(v, ddof=1) if len(v) > 1 else math.nan
    return np.mean(v) if len(v) else math.nan, sd, sd / math.sqrt(len(v)) if len(v) > 1 else math.nan, len(v)
exp = {"level": "d0.437", "N": 64, "n_samples": 4}
for k in ("d", "q_min", "q_star"):
    exp[k + "_mean"], exp[k + "_sd"], exp[k + "_se"], exp["n_" + k] = agg([r[k] for r in rows])
del exp["n_d"]
qf = [r["q_star"] for r in rows if r["n_quads"] == 0]
exp["q_star_quadfree_mean"], exp["q_star_quadfree_sd"], _, exp["n_q_star_quadfree"] = agg(qf)
exp["frac_quads"] = np.mean([r["n_quads"] > 0 for r in rows])
exp["n_quadfree"] = sum(r["n_quads"] == 0 for r in rows)
exp["n_critical"] = sum(r["n_critical"] for r in rows)
exp["n_capped"] = sum(r["n_capped"] for r in rows)
assert exp["n_q_star"] == 3 and exp["n_quadfree"] == 3 and exp["n_q_star_quadfree"] == 2, exp
def same(a, b, what):
    if isinstance(b, str):
        assert s(a) == b, (what, a, b)
    elif isinstance(b, float) and math.isnan(b):
        assert a is None or math.isnan(float(a)), (what, a)
    else:
        assert abs(float(a) - float(b)) <= 1e-12 * max(1, abs(float(b))), (what, a, b)
with h5py.File(f"{D}/ens.h5", "r") as f:
    assert s(f.attrs["schema"]) == "epivae-analysis" and "files" not in f
    e = f["ensemble"]
    for k, v in exp.items():
        same(e.attrs[k], v, "h5 " + k)
    t = e["samples"]
    for i, r in enumerate(rows):
        assert s(t["file"][i]) == r["file"] and s(t["level"][i]) == "d0.437" and t["N"][i] == 64
        P = {int(a): float(b) for a, b in (x.split(":") for x in s(t["P_n"][i]).split())}
        assert abs(P.get(4, 0) - r["p4"]) < 1e-6 and abs(sum(P.values()) - 1) < 1e-5, s(t["P_n"][i])
        q = r["q_star"]
        same(t["xi_star"][i], q / 4, "xi* = q*/4")
        same(t["S0_star"][i], 3 * 2 ** (-1 / 3) * q ** (2 / 3), "S0* = 3 2^(-1/3) q*^(2/3)")
        for k in ("d", "p4", "n_quads", "q_min", "q_star", "n_critical", "n_capped"):
            same(t[k][i], float(r[k]), f"h5 samples {k} {i}")
with open(f"{D}/tsv/ensemble.tsv") as fh:
    (row,) = list(csv.DictReader(fh, delimiter="\t"))
for k, v in exp.items():
    same(row[k] if isinstance(v, str) else float(row[k]), v, "tsv " + k)
with open(f"{D}/tsv/ensemble_samples.tsv") as fh:
    srows = list(csv.DictReader(fh, delimiter="\t"))
for r, q in zip(rows, srows):
    assert q["file"] == r["file"]
    for k in ("d", "p4", "q_min", "q_star"):
        same(float(q[k]), float(r[k]), "tsv samples " + k)
j = json.load(open(f"{D}/ens.json"))["ensemble"]
for k, v in exp.items():
    same(j[k], v, "json " + k)
assert j["tables"]["samples"]["file"] == [r["file"] for r in rows]
print(f"d = {exp['d_mean']:.4f} +- {exp['d_se']:.4f}, q_min = {exp['q_min_mean']:.4f} +- {exp['q_min_se']:.4f}, "
      f"q* = {exp['q_star_mean']:.4f} +- {exp['q_star_se']:.4f} ({exp['n_q_star']} of 4), "
      f"quadrilateral-free q* = {exp['q_star_quadfree_mean']:.4f}, frac_quads = {exp['frac_quads']:.2f}")
PYEOF
grep -q "^N: 64$" "$D/ens.txt" && grep -q "^level: d0.437$" "$D/ens.txt" && ok "text summary" || bad "text summary"

# two stages: one small file per sample, then the ensemble of those (and a mix)
K=""
for f in $S; do
    "$A" --quiet --ensemble --label d0.437 -o "$D/kept_$(basename "$f")" "$f" > /dev/null || bad "kept $f"
    K="$K $D/kept_$(basename "$f")"
done
# shellcheck disable=SC2086
"$A" --quiet --ensemble --label d0.437 --tsv "$D/tsv2" $K > "$D/ens2.txt" &&
    cmp -s "$D/tsv/ensemble.tsv" "$D/tsv2/ensemble.tsv" && cmp -s "$D/tsv/ensemble_samples.tsv" "$D/tsv2/ensemble_samples.tsv" &&
    cmp -s "$D/ens.txt" "$D/ens2.txt" && ok "two stages (kept samples) = one stage" || bad "two stages differ"
"$A" --quiet --ensemble --label d0.437 --tsv "$D/tsv3" "$D/kept_s4.h5" "$D/s5.h5" "$D/kept_s6.h5" "$D/short.h5" > /dev/null &&
    cmp -s "$D/tsv/ensemble.tsv" "$D/tsv3/ensemble.tsv" && ok "kept samples and sweeps mixed" || bad "mixed inputs"

# refusals: a tissue, a xi sweep, a sweep without /input, another size (4x4),
# an analysis file not written by --ensemble; bad arguments
"$R" "$D/t4.h5" --model projected --S0 5.9 --xi-sweep 0.8:1.0:3 --quiet -o "$D/xi.h5" || bad "xi sweep"
"$G" --preset hex --nx 4 --ny 4 --quiet -o "$D/hex.h5" &&
    "$R" "$D/hex.h5" --model projected --p0-sweep 3.6:3.7:2 --quiet -o "$D/s16.h5" || bad "4x4 sweep"
cp "$D/s16.h5" "$D/noinput.h5" &&
    $PY -c "import h5py,sys; f=h5py.File(sys.argv[1],'a'); del f['input']" "$D/noinput.h5" || bad "noinput.h5"
for f in t4.h5 xi.h5 noinput.h5 s16.h5 s4.single.h5; do
    "$A" --quiet --ensemble -o "$D/out.h5" "$D/s4.h5" "$D/$f" > /dev/null 2> "$D/e.txt"
    rc=$?
    if [ $rc -eq 1 ] && [ "$(wc -l < "$D/e.txt")" -eq 1 ] && grep -q "$f" "$D/e.txt" && [ ! -e "$D/out.h5" ]; then
        ok "refused $f: $(cat "$D/e.txt")"
    else
        bad "$f (rc $rc): $(cat "$D/e.txt")"
    fi
done
for args in "--label x $D/s4.h5" "--ensemble --table $D/s4.h5"; do
    # shellcheck disable=SC2086
    "$A" $args > /dev/null 2> "$D/e.txt"
    [ $? -eq 2 ] && head -n 1 "$D/e.txt" | grep -q "^epivae-analyze: " && ok "bad args '$args'" || bad "bad args '$args'"
done

finish
