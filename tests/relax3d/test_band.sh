#!/bin/sh
# The partial-compatibility band (ev_relax.h "States at the transition",
# "Compatibility decided", "Capped states") on a 16x16 d0.213 tissue made
# here: below q* its cells become compatible one by one.
#  - p0 sweep 3.70 -> 3.84 refined to 1e-5: the band states are critical with
#    0 < n_compatible < N, decision 0, and both nearest non-critical
#    neighbours incompatible (so only the change of the set of compatible
#    cells makes them critical); no state is capped; the analyzer brackets
#    q* to 1e-5 (the bracket may end on a decided incompatible state) and
#    q* >= its bound max_k q_(n_k);
#  - a rigid state stopped by --max-steps 2 is capped, never critical;
#  - projected xi sweep at S0 5.83 refined to 1e-4: both window edges are
#    bracketed within 1e-4 and Eq. 7 with the sweep's own q* bracket meets
#    each edge's bracket.
set -u
B=${EPIVAE_BUILD:?}
R=$B/relax3d/epivae-relax3d
A=$B/analysis/epivae-analyze
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "FAIL: h5py is needed (Debian python3-h5py)"; exit 1; }
"$B/generator/epivae-generate" --preset d0.213 --nx 16 --ny 16 --seed 3 -o "$T/t.h5" --quiet \
    || { echo "FAIL: cannot make the tissue"; exit 1; }
"$R" "$T/t.h5" --model projected --p0-sweep 3.70:3.84:57 --perturb 1e-3 --refine 1e-5 -o "$T/p.h5" --quiet \
    2> "$T/se" || { cat "$T/se"; echo "FAIL: p0 sweep"; exit 1; }
"$R" "$T/t.h5" --model projected --p0-sweep 3.5:3.52:3 --perturb 1e-3 --max-steps 2 -o "$T/cap.h5" --quiet \
    2> /dev/null || { echo "FAIL: capped sweep"; exit 1; }
"$A" "$T/p.h5" -o "$T/ap.h5" --json > "$T/ap.json" 2> /dev/null || { echo "FAIL: analyze the p0 sweep"; exit 1; }
"$R" "$T/t.h5" --model projected --S0 5.83 --gamma 0 --xi-sweep 0.6:1.2:31 --perturb 1e-3 --refine 1e-4 \
    -o "$T/x.h5" --quiet 2> /dev/null || { echo "FAIL: xi sweep"; exit 1; }
$PY - "$T" "$A" <<'PYEOF'
import json, subprocess, sys
import h5py
import numpy as np
T, A = sys.argv[1], sys.argv[2]
bad = 0
def check(c, m):
    global bad
    print(("ok: " if c else "FAIL: ") + m)
    bad |= not bool(c)
with h5py.File(T + "/p.h5", "r") as f:
    s = f["sweep"]
    p0, st, nco, dec = s["p0"][()], s["status"][()], s["n_compatible"][()], s["decision"][()]
    thr, nc = float(f.attrs["threshold"]), s["cell_p"].shape[1]
    dev = np.max(np.abs(s["cell_p"][()] - p0[:, None]), axis=1)
    mine = np.sum(np.abs(s["cell_p"][()] - p0[:, None]) <= thr, axis=1)
o = np.argsort(p0, kind="stable")
p0, st, nco, dec, dev, mine = p0[o], st[o], nco[o], dec[o], dev[o], mine[o]
check(np.array_equal(nco, mine), "n_compatible counts the cells within the threshold")
crit = np.flatnonzero(st == 2)
check(len(crit) >= 1, "%d critical states in the band" % len(crit))
check(not np.any(st == 3), "no capped state (%d)" % np.sum(st == 3))
for i in crit:
    check(0 < nco[i] < nc, "critical p0 %.6f partially compatible: %d of %d cells" % (p0[i], nco[i], nc))
    check(dec[i] == 0, "critical p0 %.6f decided incompatible (decision %d)" % (p0[i], dec[i]))
    a, b = i - 1, i + 1
    while a >= 0 and st[a] == 2: a -= 1
    while b < len(st) and st[b] == 2: b += 1
    check(a >= 0 and b < len(st) and nco[a] != nco[b], "critical p0 %.6f: neighbours differ in n_compatible" % p0[i])
check(np.all(dev[(st <= 1) & (dec == 0)] > thr), "a converged state decided incompatible before it was relaxed on "
      "is incompatible (%d such)" % np.sum((st <= 1) & (dec == 0)))
check(np.all(dev[dec == 1] <= thr) and np.all(st[dec == 1] == 0), "every state the decision reached is compatible "
      "and converged (%d such)" % np.sum(dec == 1))
check(any(dev[j] > thr and dev[k] > thr for j, k in [(i - 1, i + 1) for i in crit if 0 < i < len(st) - 1]),
      "a band state with incompatible neighbours on both sides (critical by the new rule only)")
an = json.load(open(T + "/ap.json"))["files"][0]
qs, ql, qb = an["q_star"], an["q_star_lower"], an["q_star_bound"]
check(qs - ql <= 1e-5 + 1e-12, "q* bracketed to %.3g <= 1e-5: [%.8f, %.8f]" % (qs - ql, ql, qs))
check(qs >= qb - 1e-12, "q* %.8f >= its polygon bound %.8f" % (qs, qb))
with h5py.File(T + "/cap.h5", "r") as f:
    sc = f["sweep"]["status"][()]
    check(np.all(sc == 3), "rigid states stopped at --max-steps 2 are capped: %s" % sc.tolist())
    check(np.all(f["sweep"]["n_compatible"][()] == 0), "and have no compatible cell")
def window(q):
    out = subprocess.run([A, T + "/x.h5", "--q-star", repr(q), "-o", T + "/ax.h5", "--json"], capture_output=True,
                         text=True, check=True).stdout
    j = json.loads(out)["files"][0]
    return {k: j[k] for k in ("xi_minus", "xi_minus_out", "xi_plus", "xi_plus_out", "theory_xi_minus_qref",
                              "theory_xi_plus_qref")}
hi, lo = window(qs), window(ql)
for e in ("minus", "plus"):
    a, b = sorted((hi["xi_" + e], hi["xi_" + e + "_out"]))
    check(b - a <= 1e-4 + 1e-12, "xi%s bracketed to %.3g <= 1e-4: [%.6f, %.6f]" % ("-" if e == "minus" else "+", b - a, a, b))
    t1, t2 = sorted((hi["theory_xi_" + e + "_qref"], lo["theory_xi_" + e + "_qref"]))
    check(t1 <= b + 1e-12 and t2 >= a - 1e-12,
          "Eq. 7 with q* in [%.8f, %.8f] gives xi%s in [%.6f, %.6f], meeting the bracket [%.6f, %.6f]"
          % (ql, qs, "-" if e == "minus" else "+", t1, t2, a, b))
sys.exit(bad)
PYEOF
rc=$?
[ $rc -eq 0 ] && echo PASS || echo FAIL
exit $rc
