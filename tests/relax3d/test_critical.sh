#!/bin/sh
# States at the transition (ev_relax.h): the first 16 states of the 3D
# benchmark sweep of data/tissue_d0.437.h5 cross the rigidity transition
# (columnar -> cuboidal); the states at the crossing are reported critical
# within the critical budget, with their evidence (soft Hessian, a change of
# compatibility next to them); without the budget no state is critical; on
# an 8x8 disordered tissue made here, tiny --max-steps at a crossing or away
# from one gives capped states, never critical ones; a perfect lattice relaxed without a
# perturbation where it is unstable is flagged as a saddle; the analyzer
# counts critical and capped states and refuses a threshold other than the
# refined file's.
set -u
B=${EPIVAE_BUILD:?}
R=$B/relax3d/epivae-relax3d
A=$B/analysis/epivae-analyze
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
"$B/generator/epivae-generate" --preset d0.437 --nx 8 --ny 8 --seed 2 --melt-time 200 --relax-time 200 \
    -o "$T/t.h5" --quiet || { echo "cannot make the tissue"; exit 1; }
"$B/generator/epivae-generate" --preset hex --nx 8 --ny 8 -o "$T/hex.h5" --quiet || exit 1

S=${EPIVAE_SOURCE:?}/data/tissue_d0.437.h5
"$R" "$S" --S0 5.9 --gamma 0 --xi-sweep 0.5:0.7272727272727273:16 -o "$T/crit.h5" 2> "$T/se" || bad "sweep: $(cat "$T/se")"
grep -q "is critical: at a crossing" "$T/se" && ok "a critical state is named" || bad "no critical state named: $(cat "$T/se")"
"$R" "$S" --S0 5.9 --gamma 0 --xi-sweep 0.6:0.7272727272727273:6 --critical-budget 0 --max-steps 500 -o "$T/nocrit.h5" \
    --quiet 2> "$T/se0" \
    || bad "sweep without critical budget"
"$R" "$T/t.h5" --S0 5.9 --gamma 0 --xi-sweep 1.2:1.35:4 --max-steps 3 -o "$T/cap3.h5" --quiet 2> /dev/null \
    || bad "capped sweep at the crossing"
"$R" "$T/t.h5" --S0 5.9 --gamma 0 --xi-sweep 0.5:0.6:3 --max-steps 3 -o "$T/cap.h5" --quiet 2> /dev/null \
    || bad "capped sweep away from the crossing"
"$R" "$T/hex.h5" --model projected --p0-sweep 3.8:3.8:1 -o "$T/saddle.h5" 2> "$T/ses" || bad "saddle run"
grep -q "not a minimum" "$T/ses" && ok "saddle warned" || bad "saddle not warned: $(cat "$T/ses")"
"$R" "$T/hex.h5" --model projected --p0-sweep 3.8:3.8:1 --perturb 1e-3 -o "$T/nosaddle.h5" 2> "$T/sen" || bad "perturbed run"
grep -q "not a minimum" "$T/sen" && bad "perturbed lattice warned as a saddle" || ok "perturbed lattice: a minimum"
"$A" "$T/crit.h5" -o "$T/an.h5" --json > "$T/an.json" 2> /dev/null || bad "analyze the critical sweep"
"$R" "$T/t.h5" --S0 5.9 --gamma 0 --xi-sweep 1.0:1.5:6 --refine 0.01 -o "$T/ref.h5" --quiet 2> /dev/null || bad "refined sweep"
"$A" "$T/ref.h5" -o "$T/an2.h5" --threshold 1e-8 > /dev/null 2> "$T/sea"; rc=$?
[ $rc -ne 0 ] && grep -q "threshold" "$T/sea" && [ ! -e "$T/an2.h5" ] && ok "analyzer refuses another threshold" \
    || bad "analyzer with another threshold: rc $rc $(cat "$T/sea")"
"$A" "$T/ref.h5" -o "$T/an3.h5" > /dev/null 2>&1 && ok "analyzer takes the refined file's threshold" || bad "refined file"

PY=/usr/bin/python3
if ! $PY -c "import h5py" 2>/dev/null; then echo "no h5py: file checks skipped"; exit $fail; fi
$PY - "$T" <<'PYEOF' || fail=1
import sys, json, h5py, numpy as np
T = sys.argv[1]
bad = 0
def check(c, m):
    global bad
    print(("ok: " if c else "FAIL: ") + m)
    bad |= not c
def load(name):
    f = h5py.File(T + "/" + name, "r")
    return f, f["sweep"]
f, s = load("crit.h5")
st, it = s["status"][:], s["iterations"][:]
cp, p0 = s["cell_p"][:], s["p0"][:]
comp = np.abs(cp - p0[:, None]).max(1) <= f.attrs["threshold"]
check(f.attrs["compatibility"] == b"max_k |p_k - p0| <= threshold", "compatibility criterion named")
check(s["status"].attrs["codes"].decode().startswith("0 converged"), "status codes named")
crit = np.flatnonzero(st == 2)
check(len(crit) >= 1 and (st == 3).sum() == 0, "critical %s, none capped (status counts %s)" % (crit, np.bincount(st, minlength=4)))
budget = f.attrs["critical_budget"]
for i in crit:
    a, b = i - 1, i + 1
    while a >= 0 and st[a] == 2: a -= 1
    while b < len(st) and st[b] == 2: b += 1
    check(0 <= a and b < len(st) and comp[a] != comp[b], "critical row %d sits at a crossing (rows %d, %d)" % (i, a, b))
    check(it[i] == budget, "critical row %d stopped at the budget (%d of %d)" % (i, it[i], budget))
    check(s["lowest_curvature"][i] <= 1e-6, "critical row %d is soft: %.3g" % (i, s["lowest_curvature"][i]))
    check(s["converged"][i] == 0 and s["max_force"][i] > f.attrs["ftol"], "critical row %d is not converged" % i)
check(np.all(np.isnan(s["lowest_curvature"][:][st <= 1]) | (s["lowest_curvature"][:][st <= 1] > -np.inf)),
      "lowest curvature of the others: NaN or a number")
check(f.attrs["minimizer"] == b"newton" and f.attrs["minimizer_option"] == b"auto", "auto picked newton")
check(f.attrs["n_critical"] == len(crit) and f.attrs["n_capped"] == 0, "n_critical, n_capped attributes")
f0, s0 = load("nocrit.h5")
check((s0["status"][:] == 2).sum() == 0, "--critical-budget 0: no critical state (status %s)" % np.bincount(s0["status"][:], minlength=4))
for name in ("cap.h5", "cap3.h5"):
    fc, sc = load(name)
    check(np.all(sc["status"][:] == 3) and np.all(sc["iterations"][:] == 3),
          "%s: tiny --max-steps gives capped states, not critical: %s" % (name, sc["status"][:]))
fs, ss = load("saddle.h5")
check(ss["saddle"][0] == 1 and fs.attrs["n_saddle"] == 1, "perfect lattice at p0 3.8: saddle = 1")
fn, sn = load("nosaddle.h5")
check(sn["saddle"][0] == 0, "perturbed lattice: saddle = 0")
j = json.load(open(T + "/an.json"))
def find(d, k):
    if isinstance(d, dict):
        if k in d: return d[k]
        d = list(d.values())
    for v in d if isinstance(d, list) else []:
        r = find(v, k)
        if r is not None: return r
    return None
check(find(j, "n_critical") == len(crit) and find(j, "n_capped") == 0,
      "analyzer: n_critical %s, n_capped %s" % (find(j, "n_critical"), find(j, "n_capped")))
sys.exit(1 if bad else 0)
PYEOF
exit $fail
