#!/bin/sh
# --t1-log: /t1_events holds one row per T1 the generator performed (count = the t1_count
# attribute; cumulative counts agree with /history/t1_count), each with four distinct existing
# cells and the new edge length t1_length x t1_threshold; the default output has no /t1_events and
# the same tissue and history; with --target-d the log is the written sample's; a checkpointed
# run resumed gives the same bytes as the uninterrupted one.
# usage: test_t1_log.sh EPIVAE_GENERATE
set -u
GEN=$(readlink -f "$1")
PY=/usr/bin/python3
D=$(mktemp -d /tmp/ev_t1log_XXXXXX)
trap 'rm -rf "$D"' EXIT
cd "$D" || exit 1
fails=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
SMALL="--nx 6 --ny 6 --melt-time 20 --relax-time 10 --seed 3 --quiet"

"$GEN" $SMALL -o plain.h5 || bad "plain run"
"$GEN" $SMALL --t1-log -o log.h5 || bad "--t1-log run"
"$GEN" --nx 6 --ny 6 --melt-time 10 --relax-time 5 --seed 3 --target-d 0.3 --target-max-attempts 2 --t1-log \
    --keep-closest --quiet -o target.h5 2>/dev/null && [ -f target.h5 ] || bad "--target-d --t1-log run"
$PY - <<'PYEOF' && ok "/t1_events: one row per T1, cells exist, lengths, history counts" || bad "/t1_events contents"
import h5py, numpy as np
with h5py.File("plain.h5", "r") as p, h5py.File("log.h5", "r") as f:
    assert "t1_events" not in p, "default output has /t1_events"
    for k in ["box", "vertices/position", "cells/offset", "cells/vertex", "history/time", "history/t1_count"]:
        assert np.array_equal(p[k][()], f[k][()]), k
    for path in ["log.h5", "target.h5"]:
        with h5py.File(path, "r") as g:
            a, e = g.attrs, g["t1_events"]
            n = len(e["time"])
            assert n == a["t1_count"] and n > 10, (path, n, a["t1_count"])
            assert e["cells"].shape == (n, 4) and e["edge"].shape == (n,) and e["length"].shape == (n,)
            assert e["edge"].dtype.kind == "i" and e["cells"].dtype.kind == "i"
            nc = len(g["cells/offset"]) - 1
            ne = sum(np.diff(g["cells/offset"][()])) // 2
            c = e["cells"][()]
            assert c.min() >= 0 and c.max() < nc, path
            assert all(len(set(r)) == 4 for r in c), "four distinct cells"
            assert e["edge"][()].min() >= 0 and e["edge"][()].max() < ne
            v = e["vertices"][()]
            assert v.shape == (n, 2) and v.min() >= 0 and v.max() < len(g["vertices/position"]) and np.all(v[:, 0] != v[:, 1])
            lnew = a["t1_length"] * a["t1_threshold"]
            assert np.allclose(e["length"][()], lnew, rtol=1e-9, atol=0), path
            t = e["time"][()]
            assert np.all(np.diff(t) >= 0) and t[0] >= 0 and t[-1] <= a["final_time"]
            h = g["history"]
            # history is sampled after the step's T1s: the events up to that time
            assert np.array_equal(np.searchsorted(t, h["time"][()], side="right"), h["t1_count"][()]), path
            for k in ["time", "edge", "vertices", "cells", "length"]:
                assert e[k].attrs["description"] and "units" in e[k].attrs
PYEOF

# checkpoint + resume with --t1-log = uninterrupted, byte for byte
"$GEN" $SMALL --t1-log --checkpoint ck.h5 --checkpoint-interval 7 -o c.h5 || bad "checkpointed run"
mv c.h5 c_ref.h5
$PY -c "import h5py,sys; f=h5py.File('ck.h5','r'); sys.exit(0 if len(f['t1_events/time']) == f['checkpoint'].attrs['t1_count'] > 0 else 1)" \
    && ok "the checkpoint holds the T1 log so far" || bad "checkpoint T1 log"
"$GEN" --resume ck.h5 --quiet || bad "resume"
cmp -s c.h5 c_ref.h5 && ok "resume with --t1-log: same bytes" || bad "resumed --t1-log output differs"
"$GEN" --resume ck.h5 --t1-log -o x.h5 2>err.txt; rc=$?
[ $rc -eq 2 ] && [ ! -e x.h5 ] && ok "--t1-log with --resume refused (exit 2)" || bad "--t1-log --resume: exit $rc"

[ $fails -eq 0 ] && echo PASS || { echo "$fails failed"; exit 1; }
