"""q* >= max_k q_(n_k): no cell of a compatible state beats its regular polygon
(q_n = (4 n tan(pi/n))^(1/2), the least perimeter of a unit-area n-gon), so a
tissue cannot be compatible below the q_n of its fewest-sided cell. Checked on
every committed result: the data samples' q* in figures/values*.md (against
the cells of data/tissue_*.h5) and every kept ensemble sample (against its
P_n). Exit 0 when every q* holds the bound, 1 otherwise."""
import glob
import math
import os
import re
import sys

import h5py
import numpy as np

top = os.environ.get("EPIVAE_SOURCE") or os.path.join(os.path.dirname(__file__), "..", "..")


def qn(n):
    return math.sqrt(4 * n * math.tan(math.pi / n))


bad = checked = 0


def check(ok, msg):
    global bad, checked
    checked += 1
    print(("ok: " if ok else "FAIL: ") + msg)
    bad += not ok


# the values pages: | sample | cells | d paper | d ours | q_min paper | q_min ours | q* paper | q* ours | ...
for page in sorted(glob.glob(os.path.join(top, "figures", "values*.md"))):
    seen = 0
    for line in open(page, encoding="utf-8"):
        cols = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cols) < 14 or not re.fullmatch(r"d0\.\d+|hex", cols[0]) or not re.fullmatch(r"\d+", cols[1]):
            continue
        path = os.path.join(top, "data", "tissue_%s.h5" % cols[0])
        if not os.path.exists(path):
            continue
        with h5py.File(path, "r") as f:
            sides = np.diff(f["cells/offset"][()])
        if len(sides) != int(cols[1]):
            continue  # a page of another tissue of that level (the quick configuration's)
        nmin = int(np.min(sides))
        q = float(cols[7])
        check(q >= qn(nmin) - 5e-5, "%s %s: q* %.4f >= q_%d = %.5f" % (os.path.basename(page), cols[0], q, nmin, qn(nmin)))
        seen += 1
    if "paper" in os.path.basename(page):  # the page's name, not its folder (a checkout under wt-paper)
        check(seen >= 1, "%s: %d data samples read" % (os.path.basename(page), seen))

samples = sorted(glob.glob(os.path.join(top, "figures", "ensemble", "samples", "*.h5")))
check(len(samples) >= 1, "%d kept ensemble samples" % len(samples))
for path in samples:
    with h5py.File(path, "r") as f:
        g = f["ensemble/samples"]
        q = float(g["q_star"][0])
        pn = g["P_n"][0].decode() if isinstance(g["P_n"][0], bytes) else str(g["P_n"][0])
    ns = [int(kv.split(":")[0]) for kv in pn.split() if float(kv.split(":")[1]) > 0]
    if not math.isfinite(q):
        continue
    check(q >= qn(min(ns)) - 1e-9, "%s: q* %.6f >= q_%d = %.6f" % (os.path.basename(path), q, min(ns), qn(min(ns))))
print("%d checks, %d failed" % (checked, bad))
sys.exit(1 if bad else 0)
