#!/bin/sh
# Tool contract of epivae-relax3d: help/version, argument errors
# (exit 2, one "prog: message" line, no output), bad input (exit 1, message
# naming the file, no output), pipes, determinism, and the sweep file's
# content (checked with Debian's python3 + h5py when present).
set -u
B=${EPIVAE_BUILD:?}
R=$B/relax3d/epivae-relax3d
MK=$B/tests/relax3d/mktissue
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$MK" 4 4 "$T/hex.h5" || { echo "cannot make lattice"; exit 1; }

"$R" --help > "$T/help" 2>&1 && grep -q "Usage" "$T/help" && ok "--help" || bad "--help"
# the version is meson.build's (core/base/ev_version.h.in), not a second copy in a header, and the
# git describe of the build beside it when it differs
"$R" --version | grep -Eqx "epivae-relax3d ${EPIVAE_VERSION:?}( \([^ ]+\))?" && ok "--version is $EPIVAE_VERSION" \
    || bad "--version: $("$R" --version) (meson: $EPIVAE_VERSION)"

usage_case() { # description, args...
    d=$1; shift
    rm -f "$T/out.h5"
    "$R" "$@" > "$T/so" 2> "$T/se"; rc=$?
    lines=$(grep -c "^epivae-relax3d: " "$T/se")
    if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && [ ! -e "$T/out.h5" ] && [ ! -s "$T/so" ]; then ok "exit 2: $d"
    else bad "$d: rc $rc, $(cat "$T/se")"; fi
}
H=$T/hex.h5
O="-o $T/out.h5"
usage_case "xi = 0" "$H" --S0 5.8 --xi 0 $O
usage_case "xi < 0" "$H" --S0 5.8 --xi -1 $O
usage_case "xi NaN" "$H" --S0 5.8 --xi nan $O
usage_case "S0 NaN" "$H" --S0 NaN --xi 1 $O
usage_case "0-step xi sweep" "$H" --S0 5.8 --xi-sweep 0.5:1:0 $O
usage_case "0-step p0 sweep" "$H" --model projected --p0-sweep 3.6:4:0 $O
usage_case "xi sweep through 0" "$H" --S0 5.8 --xi-sweep 0:1:5 $O
usage_case "unknown option" "$H" --S0 5.8 --xi 1 --bogus $O
usage_case "missing value" "$H" --S0 5.8 --xi
usage_case "no control" "$H" --S0 5.8 $O
usage_case "no output" "$H" --S0 5.8 --xi 1
usage_case "no S0" "$H" --xi 1 $O
usage_case "p0 sweep in 3D" "$H" --p0-sweep 3.6:4:5 $O
usage_case "free box in projected" "$H" --model projected --S0 5.8 --xi 1 --free-box $O
usage_case "kA in 3D" "$H" --S0 5.8 --xi 1 --kA 5 $O
usage_case "two sweeps" "$H" --model projected --p0-sweep 3.6:4:5 --xi-sweep 1:2:3 $O
usage_case "bad minimizer" "$H" --S0 5.8 --xi 1 --minimizer simplex $O
usage_case "newton with --general-geometry" "$H" --S0 5.8 --xi 1 --minimizer newton --general-geometry $O
usage_case "newton with --free-box --asymmetric" "$H" --S0 5.8 --xi 1 --minimizer newton --free-box --asymmetric $O
usage_case "bad predictor" "$H" --S0 5.8 --xi-sweep 0.8:1:3 --predictor quadratic $O
usage_case "bad cusps" "$H" --S0 5.8 --xi-sweep 0.8:1:3 --cusps maybe $O
usage_case "ftol 0" "$H" --S0 5.8 --xi 1 --ftol 0 $O
usage_case "kP without L0" "$H" --S0 5.8 --xi 1 --kP 1 $O

input_case() { # description, file
    d=$1; f=$2
    rm -f "$T/out.h5"
    "$R" "$f" --S0 5.8 --xi 1 -o "$T/out.h5" 2> "$T/se"; rc=$?
    if [ $rc -eq 1 ] && grep -q "$f" "$T/se" && [ ! -e "$T/out.h5" ] && ! ls "$T" | grep -q tmp; then ok "exit 1: $d"
    else bad "$d: rc $rc, $(cat "$T/se")"; fi
}
input_case "missing file" "$T/nothere.h5"
echo "not hdf5" > "$T/garbage.h5"
input_case "not HDF5" "$T/garbage.h5"
head -c 3000 "$H" > "$T/trunc.h5"
input_case "truncated" "$T/trunc.h5"
"$R" "$H" --model projected --p0-sweep 3.7:3.8:2 -o "$T/sweep.h5" --quiet || bad "making a sweep"
input_case "a sweep, not a tissue" "$T/sweep.h5"
printf "" | "$R" - --S0 5.8 --xi 1 -o - > "$T/so" 2> "$T/se"; rc=$?
[ $rc -eq 1 ] && grep -q "<stdin>" "$T/se" && [ ! -s "$T/so" ] && ok "exit 1: empty stdin" || bad "empty stdin: rc $rc $(cat "$T/se")"

# pipeline, determinism
"$MK" 4 4 - 0.02 5 < /dev/null | "$R" - --model projected --p0-sweep 3.6:4.2:13 --refine 0.01 --perturb 0.02 -o - --quiet > "$T/pipe.h5"
[ $? -eq 0 ] && [ -s "$T/pipe.h5" ] && ok "pipeline" || bad "pipeline"
"$MK" 4 4 "$T/d.h5" 0.02 5
"$R" "$T/d.h5" --model projected --p0-sweep 3.6:4.2:13 --refine 0.01 --perturb 0.02 -o - --quiet > "$T/a.h5"
"$R" "$T/d.h5" --model projected --p0-sweep 3.6:4.2:13 --refine 0.01 --perturb 0.02 -o - --quiet > "$T/b.h5"
cmp -s "$T/a.h5" "$T/b.h5" && ok "same inputs, same bytes" || bad "output differs between identical runs"
"$R" "$T/d.h5" --S0 5.8 --xi 0.9 --asymmetric --perturb 0.01 -o "$T/asym.h5" --quiet || bad "asymmetric run"
"$R" "$T/d.h5" --S0 5.8 --xi 0.9 --max-steps 3 -o "$T/cap.h5" 2> "$T/se"; rc=$?
[ $rc -eq 0 ] && grep -q "NOT converged" "$T/se" && ok "capped state warns" || bad "capped state: rc $rc $(cat "$T/se")"
# a side that the energy drives to zero length (fixed topology: a cusp) stops the run early: the
# d0.493 reference sample at xi 2.12, S0 6.35 (measured: FIRE stops there too, after ~9e4 iterations)
S=${EPIVAE_SOURCE:?}/data/tissue_d0.493.h5
# and the sweep goes on: the next state (xi 1.96) may open the side again and converges (before,
# no Newton step passed the step check of a zero-length side and every later state stalled)
# (with --cusps off: by default the collapsed side is resolved as a vertex of degree 4, below)
"$R" "$S" --model projected --S0 6.35 --gamma 0 --xi-sweep 2.12:1.96:2 --perturb 0.001 --seed 1 --minimizer newton \
    --cusps off -o "$T/cusp.h5" --quiet 2> "$T/se"; rc=$?
[ $rc -eq 0 ] && grep -q "xi = 2.12 NOT converged: a side collapsed to zero length" "$T/se" && ok "collapsed side stops the run" \
    || bad "collapsed side: rc $rc $(cat "$T/se")"
[ $rc -eq 0 ] && [ "$(grep -c "NOT converged" "$T/se")" -eq 1 ] && ok "the state after a collapsed one converges" \
    || bad "after a collapsed side: $(cat "$T/se")"
# a collapsed state has no force balance: the state after it starts from the last one that had
"$R" "$S" --model projected --S0 6.35 --gamma 0 --xi-sweep 2.04:2.2:3 --minimizer newton --critical-budget 0 -o "$T/restart.h5" \
    --cusps off --quiet 2> "$T/se"; rc=$?
[ $rc -eq 0 ] && grep -q "xi = 2.12 NOT converged: a side collapsed" "$T/se" && ok "restart sweep: xi 2.12 collapses" \
    || bad "restart sweep: rc $rc $(cat "$T/se")"
# by default (--cusps resolve) the same state converges as a vertex of degree 4: the contracted
# tissue relaxes to ftol and the side's tension holds the pull of the rest (test_cusps checks the
# minimum itself); the file says so
"$R" "$S" --model projected --S0 6.35 --gamma 0 --xi-sweep 2.12:1.96:2 --perturb 0.001 --seed 1 --minimizer newton \
    -o "$T/resolved.h5" --quiet 2> "$T/se"; rc=$?
[ $rc -eq 0 ] && ! grep -q "NOT converged" "$T/se" && ok "collapsed side resolved: every state converged" \
    || bad "collapsed side resolved: rc $rc $(cat "$T/se")"

# asymmetric prisms with Newton (apical-perimeter penalty, rigid apical side, perturbed lattice):
# converges, and to FIRE's energy (compared in the python part)
for m in newton fire; do
    "$R" "$H" --asymmetric --S0 6 --gamma 0 --xi 0.93 --kP 1 --L0 3.5 --perturb 0.02 --seed 1 --minimizer $m \
        -o "$T/asym_$m.h5" --quiet 2> "$T/se"; rc=$?
    [ $rc -eq 0 ] && ! grep -q "NOT converged" "$T/se" && ok "asymmetric state converges with $m" \
        || bad "asymmetric $m: rc $rc $(cat "$T/se")"
done

PY=/usr/bin/python3
if [ -x $PY ] && $PY -c "import h5py" 2>/dev/null; then
    $PY - "$T" <<'PYEOF' || fail=1
import sys, h5py, numpy as np
T = sys.argv[1]
bad = 0
def check(c, msg):
    global bad
    print(("ok: " if c else "FAIL: ") + msg)
    bad |= (not c)
f = h5py.File(T + "/pipe.h5", "r")
a = f.attrs
s = lambda x: x.decode() if isinstance(x, bytes) else str(x)
check(s(a["schema"]) == "epivae-sweep", "schema epivae-sweep")
check(s(a["model"]) == "projected" and s(a["control"]) == "p0", "model/control attributes")
check(s(a["topology"]).startswith("fixed") and a["t1_transitions"] == 0, "topology attribute")
for k in ["ftol", "max_steps", "minimizer", "threshold", "refine", "perturb", "seed", "kA", "command", "producer"]:
    check(k in a, "attribute " + k)
sw = f["sweep"]
n = sw["control"].shape[0]
nc = f["input/cells/offset"].shape[0] - 1
nv = f["input/vertices/position"].shape[0]
for k in ["control", "xi", "p0", "energy", "w", "mean_p", "height", "converged", "max_force", "xi_measured",
          "iterations", "refined"]:
    check(sw[k].shape == (n,), "/sweep/%s shape" % k)
check(sw["box"].shape == (n, 2), "/sweep/box shape")
for k in ["cell_p", "cell_area", "cell_volume"]:
    check(sw[k].shape == (n, nc), "/sweep/%s shape" % k)
check(sw["position"].shape == (n, nv, 2), "/sweep/position shape")
c = sw["control"][:]
check(np.all(np.diff(c) >= 0), "rows in control order")
check(sw["refined"][:].sum() > 0 and n > 13, "refinement rows added (%d rows)" % n)
check(np.all(sw["converged"][:] == 1), "all converged")
check(np.allclose(sw["p0"][:], c), "p0 = control")
box = sw["box"][:]
Abar = box[:, 0] * box[:, 1] / nc
check(np.allclose(sw["mean_p"][:], (sw["cell_p"][:]).mean(axis=1)), "mean_p = mean of cell_p")
check(np.all(np.isnan(sw["energy"][:])), "energy NaN in a pure p0 sweep")
q6 = 2**1.5 * 3**0.25
mp = sw["mean_p"][:]
check(np.max(np.abs(mp - np.maximum(c, q6))) < 1e-8, "<p> = max(p0, q6)")
g = h5py.File(T + "/asym.h5", "r")["sweep"]
for k in ["position_basal", "cell_p_basal", "cell_q_apical", "cell_q_basal"]:
    check(k in g, "asymmetric run has /sweep/" + k)
check(g["control"].shape == (1,), "single --xi run: one row")
e = h5py.File(T + "/asym.h5", "r")
check(abs(e["sweep/xi"][0] - 0.9) < 1e-12, "xi nominal recorded")
cap = h5py.File(T + "/cap.h5", "r")["sweep"]
check(cap["converged"][0] == 0 and cap["iterations"][0] == 3, "capped state: converged = 0, iterations = 3")
cu = h5py.File(T + "/cusp.h5", "r")["sweep"]
check(cu["converged"][0] == 0 and 100 <= cu["iterations"][0] < 2000, "collapsed side: converged = 0, stopped before the cap")
check(cu["converged"][1] == 1 and cu["max_force"][1] <= 1e-12, "the state after the collapsed one converged")
check(np.isnan(cu["start_control"][0]) and cu["start_control"][1] == 2.12, "start_control: input, then the collapsed state (no earlier one)")
check(cu["collapsed_sides"][0] == 0 and h5py.File(T + "/cusp.h5", "r").attrs["cusps"] == b"off",
      "--cusps off: no collapsed sides recorded, attribute cusps = off")
rv = h5py.File(T + "/resolved.h5", "r")
check(rv.attrs["cusps"] == b"resolve" and list(rv["sweep/converged"][:]) == [1, 1]
      and list(rv["sweep/collapsed_sides"][:]) == [1, 0] and rv["sweep/max_force"][0] <= 1e-12,
      "resolved: converged %s, collapsed_sides %s, max force %s" % (rv["sweep/converged"][:],
      rv["sweep/collapsed_sides"][:], rv["sweep/max_force"][:]))
rs = h5py.File(T + "/restart.h5", "r")["sweep"]
sc = rs["start_control"][:]
check(rs["converged"][0] == 1 and np.isnan(sc[0]) and sc[1] == rs["control"][0] and sc[2] == rs["control"][0],
      "after the collapsed xi 2.12 the next state starts from xi 2.04: start_control %s" % sc)
E = [h5py.File(T + "/asym_%s.h5" % m, "r")["sweep/energy"][0] for m in ("newton", "fire")]
check(abs(E[0] - E[1]) <= 1e-10 * abs(E[1]), "asymmetric: Newton's energy %.15g equals FIRE's %.15g" % (E[0], E[1]))
sys.exit(1 if bad else 0)
PYEOF
else
    echo "skip: no /usr/bin/python3 with h5py, content checks not run"
fi
exit $fail
