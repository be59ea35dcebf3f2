#!/bin/sh
# Tool contract of epivae-generate: help/version, argument errors (exit 2,
# one "prog: message" line, no output), bad --resume files (exit 1, no
# output), determinism (same command -> same bytes), pipe = file, checkpoint
# + resume = uninterrupted (periodic checkpoint and SIGINT/SIGTERM), and
# --target-d on a small tissue.
# Usage: test_generate_tool.sh EPIVAE_GENERATE H5CMP_PY
abspath() { case $1 in /*) echo "$1" ;; *) echo "$(pwd)/$1" ;; esac; }
GEN=$(abspath "$1")
H5CMP=$(abspath "$2")
PY=/usr/bin/python3
W=$(mktemp -d "${TMPDIR:-/tmp}/gen-tool.XXXXXX")
trap 'rm -rf "$W"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }
cd "$W" || exit 1
SMALL="--nx 8 --ny 8 --melt-time 20 --quench-rate 0.2 --relax-time 10 --seed 3 --quiet"

# --help, --version
"$GEN" --help > help.txt 2> err.txt && grep -q "Usage: epivae-generate" help.txt && [ ! -s err.txt ] && ok help || bad help
"$GEN" --version | grep -q "epivae-generate" && ok version || bad version

# argument errors: exit 2, one line "epivae-generate: ..." (plus the Try line), no output file
for args in "--nx abc -o x.h5" "--ny 7 -o x.h5" "--dt -1 -o x.h5" "--bogus -o x.h5" "--preset d0.9 -o x.h5" \
            "--t1-length 0.5 -o x.h5" "--t1-tension maybe -o x.h5" "--quench-rate 0 -o x.h5" "--nx 8" \
            "--sigma nan -o x.h5" "--target-d 1.5 -o x.h5" "--max-quads 0 -o x.h5" "--target-d 0.3 --max-quads -1 -o x.h5" \
            "--target-d 0.3 --quench-quads-limit 1 -o x.h5" "--target-d 0.3 --max-quads 2 --quench-quads-limit 1 -o x.h5" \
            "--min-side 0.05 -o x.h5" "--target-d 0.3 --min-side -1 -o x.h5" \
            "--resume ck.h5 --nx 4 -o x.h5" "-o"; do
    # shellcheck disable=SC2086
    "$GEN" $args > out.txt 2> err.txt
    rc=$?
    if [ $rc -eq 2 ] && head -n1 err.txt | grep -q "^epivae-generate: " && [ ! -s out.txt ] && [ ! -e x.h5 ] \
       && [ -z "$(ls -A | grep -v -e err.txt -e out.txt -e help.txt)" ]; then ok "usage error: $args"
    else bad "usage error: $args (exit $rc: $(cat err.txt))"; fi
done

# bad --resume files: exit 1, message names the file, no output
echo "not hdf5" > junk.h5
"$GEN" --preset hex --nx 4 --ny 4 -o tissue.h5 --quiet || bad "hex lattice"
for f in missing.h5 junk.h5 tissue.h5; do
    "$GEN" --resume $f -o r.h5 2> err.txt
    rc=$?
    [ $rc -eq 1 ] && grep -q "$f" err.txt && [ ! -e r.h5 ] && ok "bad resume file $f" || bad "bad resume $f (exit $rc: $(cat err.txt))"
done
# unwritable output folder: exit 1
"$GEN" $SMALL -o /nonexistent-dir/x.h5 2> err.txt
[ $? -eq 1 ] && ok "unwritable output" || bad "unwritable output: $(cat err.txt)"

# determinism: the same command twice gives the same bytes
"$GEN" $SMALL -o a.h5 && mv a.h5 a1.h5 && "$GEN" $SMALL -o a.h5 && cmp -s a.h5 a1.h5 && ok "same command, same bytes" \
    || bad "same command, different bytes"
# every kernel path (AVX-512 / AVX2 / SSE2 and scalar, where the processor has
# them) gives the same datasets, for each generator kind
for r in xoshiro256ss-x8 xoshiro256ss; do
    "$GEN" $SMALL --rng $r -o k0.h5
    for v in EPIVAE_NO_AVX512 EPIVAE_NO_AVX2; do
        env $v=1 "$GEN" $SMALL --rng $r -o k1.h5
        $PY "$H5CMP" k0.h5 k1.h5 --ignore-attr command --ignore-attr command_line >/dev/null && ok "$r: $v=1 gives the same datasets" || bad "$r: $v=1 changes the result"
    done
done
"$GEN" $SMALL --seed 4 -o b.h5
$PY "$H5CMP" a.h5 b.h5 2>/dev/null && bad "seed 3 and 4 agree" || ok "seeds differ"
# pipe = file, dataset by dataset (the command attribute differs by "-o -")
"$GEN" $SMALL -o - > pipe.h5 && $PY "$H5CMP" --ignore-attr command --ignore-attr command_line a.h5 pipe.h5 && ok "pipe = file" || bad "pipe differs from file"
# the written tissue is valid and wrapped
$PY - a.h5 <<'PYEOF' && ok "schema, history, attributes" || bad "content"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
a = f.attrs
assert a["schema"] == b"epivae-tissue" and a["schema_version"] == 1
for k in ["kA", "P0", "tau", "sigma", "dt", "melt_time", "quench_rate", "relax_time", "t1_threshold",
          "t1_length", "t1_tension", "seed", "nx", "ny", "d", "t1_count", "command", "producer"]:
    assert k in a, k
box = f["box"][()]
p = f["vertices/position"][()]
assert (p >= 0).all() and (p[:, 0] < box[0]).all() and (p[:, 1] < box[1]).all()
off = f["cells/offset"][()]
n = np.diff(off)
assert len(n) == 64 and abs(a["d"] - np.mean(n != 6)) < 1e-12
h = f["history"]
assert len(h["time"]) == 36 and h["time"][-1] == 35.0 and h["t1_count"][-1] == a["t1_count"]
assert abs(h["d"][-1] - a["d"]) < 1e-12
PYEOF

# checkpoint + resume from the last periodic checkpoint = uninterrupted
"$GEN" $SMALL --checkpoint ck.h5 --checkpoint-interval 7 -o c.h5 || bad "checkpointed run"
cp c.h5 c_ref.h5
$PY -c "import h5py,sys; f=h5py.File('ck.h5','r'); sys.exit(0 if f['checkpoint'].attrs['step']==28000 else 1)" \
    && ok "periodic checkpoint at t = 28" || bad "periodic checkpoint step"
rm c.h5
"$GEN" --resume ck.h5 --quiet || bad "resume"
cmp -s c.h5 c_ref.h5 && ok "resume from periodic checkpoint: same bytes" || bad "resumed output differs"
"$GEN" --resume ck.h5 --quiet -o c2.h5 && $PY "$H5CMP" c2.h5 c_ref.h5 --ignore-attr command && ok "resume to another file" || bad "resume -o"

# interrupted by SIGINT / SIGTERM: exit 130 / 143, checkpoint written, no output; resume = uninterrupted
LONG="--nx 8 --ny 8 --melt-time 300 --quench-rate 0.1 --relax-time 300 --seed 9 --quiet"
"$GEN" $LONG --checkpoint ckl.h5 --checkpoint-interval 50 -o l.h5 && mv l.h5 l_ref.h5 && rm -f ckl.h5
for sig in INT TERM; do
    "$GEN" $LONG --checkpoint ckl.h5 --checkpoint-interval 50 -o l.h5 &
    pid=$!
    # interrupt once the first periodic checkpoint (t = 50 of 610) exists
    n=0
    while [ ! -e ckl.h5 ] && [ $n -lt 600 ]; do sleep 0.05; n=$((n + 1)); done
    sleep 0.2
    kill -s $sig $pid
    wait $pid
    rc=$?
    want=130; [ $sig = TERM ] && want=143
    if [ $rc -eq $want ] && [ -e ckl.h5 ] && [ ! -e l.h5 ] && [ -z "$(ls -A | grep '\.tmp\.')" ]; then ok "SIG$sig: exit $rc, checkpoint, no output"
    else bad "SIG$sig: exit $rc (want $want), checkpoint $(ls ckl.h5 2>&1), output $(ls l.h5 2>&1)"; fi
    "$GEN" --resume ckl.h5 --quiet && cmp -s l.h5 l_ref.h5 && ok "SIG$sig + resume = uninterrupted (same bytes)" \
        || bad "SIG$sig resume differs"
    rm -f l.h5 ckl.h5
done

# --target-d on a small tissue, and its record reproduces the sample
T="--nx 8 --ny 8 --melt-time 20 --relax-time 10 --seed 2 --quiet"
"$GEN" $T --target-d 0.3 --d-tolerance 0.05 -o t.h5
rc=$?
$PY - t.h5 > t_args.txt <<'PYEOF' && ok "target-d (exit $rc)" || bad "target-d"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
a = f.attrs
assert abs(a["d"] - 0.3) <= 0.05, a["d"]
assert a["target_reached"] == 1 and len(f["target/d"]) == a["target_attempts"]
assert abs(f["target/d"][-1] - a["d"]) < 1e-12
qs = a["quench_seed"]
print("--quench-rate %.17g" % a["quench_rate"] + (" --quench-seed %d" % qs if qs >= 0 else ""))
PYEOF
[ $rc -eq 0 ] || bad "target-d exit $rc"
# shellcheck disable=SC2046
"$GEN" $T $(cat t_args.txt) -o t2.h5 && $PY - t.h5 t2.h5 <<'PYEOF' && ok "target-d record reproduces the sample" || bad "target-d reproduction"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert np.array_equal(a["vertices/position"][()], b["vertices/position"][()])
assert np.array_equal(a["cells/vertex"][()], b["cells/vertex"][()])
PYEOF

# --target-d with --max-quads 0: on this seed the first two attempts land within the
# tolerance but contain quadrilaterals, so the search goes on (measured: d = 0.4375 / 2,
# 0.4531 / 1, then 0.5312 / 0)
# the three cases share one small search: seed 4, target 0.45 +- 0.1, at most 12 attempts
T4="--nx 8 --ny 8 --melt-time 20 --relax-time 10 --seed 4 --quiet --target-d 0.45 --d-tolerance 0.1 --target-max-attempts 12"
# shellcheck disable=SC2086
"$GEN" $T4 --max-quads 0 -o q.h5
rc=$?
$PY - q.h5 <<'PYEOF' && [ $rc -eq 0 ] && ok "target-d --max-quads 0 (exit $rc)" || bad "target-d --max-quads 0 (exit $rc)"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
a = f.attrs
sides = np.diff(f["cells/offset"][()])
nq = f["target/quadrilaterals"][()]
assert a["target_reached"] == 1 and a["target_max_quads"] == 0
assert np.count_nonzero(sides == 4) == 0 == nq[-1], (sides, nq)
assert abs(a["d"] - 0.45) <= 0.1 and len(nq) == a["target_attempts"] == len(f["target/quadrilaterals_quench"])
# every earlier attempt failed the d tolerance or had quadrilaterals, and at least one
# of them met the tolerance (else the option was not exercised)
dd = np.abs(f["target/d"][:-1] - 0.45) <= 0.1
assert np.all(~dd | (nq[:-1] > 0)) and np.any(dd), (f["target/d"][()], nq)
PYEOF
# ... with --quench-quads-limit 1: the first attempt (2 quadrilaterals after its quench) is
# not relaxed (recorded with d = NaN, -1 quadrilaterals); the next seed at the same rate is
# shellcheck disable=SC2086
"$GEN" $T4 --max-quads 0 --quench-quads-limit 1 -o ql.h5
rc=$?
$PY - ql.h5 <<'PYEOF' && [ $rc -eq 0 ] && ok "target-d --quench-quads-limit 1 (exit $rc)" || bad "target-d --quench-quads-limit 1 (exit $rc)"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
nq, nqq, d = f["target/quadrilaterals"][()], f["target/quadrilaterals_quench"][()], f["target/d"][()]
skipped = nqq > 1
assert f.attrs["target_quench_quads_limit"] == 1 and f.attrs["target_reached"] == 1
assert skipped[0] and np.all(np.isnan(d[skipped])) and np.all(nq[skipped] == -1), (d, nq, nqq)
assert not skipped[-1] and nq[-1] == 0 and np.count_nonzero(np.diff(f["cells/offset"][()]) == 4) == 0
assert f["target/quench_rate"][1] == f["target/quench_rate"][0]  # the rate stays after a skipped attempt
PYEOF
# ... with --min-side 0.11: on seed 4 the first attempt lands within the tolerance (d = 0.4375) with
# a shortest side of 0.0958, so the search goes on (measured: the second, 0.1102, is accepted)
# shellcheck disable=SC2086
"$GEN" $T4 --min-side 0.11 -o ms.h5
rc=$?
$PY - ms.h5 <<'PYEOF' && [ $rc -eq 0 ] && ok "target-d --min-side 0.11 (exit $rc)" || bad "target-d --min-side 0.11 (exit $rc)"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
a = f.attrs
p, L = f["vertices/position"][()], f["box"][()]
off, cv = f["cells/offset"][()], f["cells/vertex"][()]
sides = []
for c in range(len(off) - 1):
    v = cv[off[c]:off[c + 1]]
    d = p[np.roll(v, -1)] - p[v]
    d -= L * np.round(d / L)
    sides.append(np.hypot(d[:, 0], d[:, 1]))
lmin = np.concatenate(sides).min()
ms, dd = f["target/min_side"][()], f["target/d"][()]
assert a["target_reached"] == 1 and a["target_min_side"] == 0.11
assert lmin >= 0.11 and abs(ms[-1] - lmin) < 1e-12, (lmin, ms)
within = np.abs(dd[:-1] - 0.45) <= 0.1
assert np.any(within) and np.all(~within | (ms[:-1] < 0.11)), (dd, ms)
PYEOF

# hex preset
$PY - tissue.h5 <<'PYEOF' && ok "hex preset" || bad "hex preset"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["d"] == 0 and len(f["cells/offset"]) == 17
assert np.all(np.diff(f["cells/offset"][()]) == 6)
PYEOF
exit $fail
