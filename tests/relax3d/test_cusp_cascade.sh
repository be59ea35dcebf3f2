#!/bin/sh
# Collapse cascades in the rigid squamous phase (ev_relax.h, collapsed sides):
# on a 16x16 d0.493 tissue, the projected xi sweep at S0 = 6.3 collapses two
# sides at xi = 2.2, 2.4 and 2.6, and more in the contracted run. The sides
# that collapse there join the contracted set and the contraction is made
# again with a fresh budget, so those states converge (two of them with sides
# at zero length, vertices of degree 4: status 1) instead of ending capped.
# Checked: no capped state, the three states converged, two or more with
# collapsed sides, and every converged state within ftol.
set -u
B=${EPIVAE_BUILD:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$B/generator/epivae-generate" --preset d0.493 --nx 16 --ny 16 --melt-time 100 --relax-time 100 --seed 1 \
    -o "$T/t.h5" --quiet || { echo "FAIL: cannot make the tissue"; exit 1; }
"$B/relax3d/epivae-relax3d" "$T/t.h5" --model projected --S0 6.3 --gamma 0 --xi-sweep 0.2:2.6:13 --refine 0.02 \
    --perturb 0.001 --ftol 1e-09 --seed 1 -o "$T/x.h5" 2> "$T/se" || { cat "$T/se"; echo "FAIL: the sweep"; exit 1; }
/usr/bin/python3 - "$T/x.h5" <<'PY'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1], "r") as f:
    s = f["sweep"]
    xi, st, fm, ncol = s["control"][()], s["status"][()], s["max_force"][()], s["collapsed_sides"][()]
    ftol = float(f.attrs["ftol"])
print("states", len(st), "by status", np.bincount(st, minlength=4).tolist())
assert not np.any(st == 3), ("capped", xi[st == 3])
rows = [int(np.argmin(np.abs(xi - x))) for x in (2.2, 2.4, 2.6)]
assert all(abs(xi[i] - x) < 1e-12 for i, x in zip(rows, (2.2, 2.4, 2.6))), xi[rows]
assert all(st[i] in (0, 1) for i in rows), st[rows]
assert sum(st[i] == 1 and ncol[i] >= 1 for i in rows) >= 2, (st[rows], ncol[rows])
assert np.all(fm[st <= 1] <= ftol), fm[st <= 1].max()
PY
rc=$?
[ $rc -eq 0 ] && echo PASS || echo FAIL
exit $rc
