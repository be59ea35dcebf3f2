#!/usr/bin/python3
"""Status of every sweep under a results folder: states by /sweep/status (converged, with
collapsed sides, critical, capped) per kind of sweep (the folder the file sits in), and the job
CPU time from the workflow's benchmark files. Usage: sweep-status.py results/paper"""
import collections
import glob
import os
import sys

import h5py
import numpy as np

root = sys.argv[1] if len(sys.argv) > 1 else "results/paper"
rows = collections.OrderedDict()
for path in sorted(glob.glob(os.path.join(root, "**", "*.h5"), recursive=True)):
    if "/analysis/" in path:
        continue
    with h5py.File(path, "r") as f:
        if f.attrs.get("schema", b"") not in (b"epivae-sweep", "epivae-sweep") or "sweep/status" not in f:
            continue
        st = f["sweep/status"][:]
    kind = os.path.relpath(os.path.dirname(path), root)
    r = rows.setdefault(kind, np.zeros(6, dtype=np.int64))
    r[0] += 1
    r[1] += st.size
    for code in range(4):
        r[2 + code] += int(np.sum(st == code))
cpu = collections.defaultdict(float)
for path in glob.glob(os.path.join(root, "benchmarks", "*.tsv")):
    with open(path) as fh:
        head = fh.readline().rstrip("\n").split("\t")
        vals = fh.readline().rstrip("\n").split("\t")
    if "cpu_time" in head:
        cpu[os.path.basename(path).split("_")[0].replace(".tsv", "")] += float(vals[head.index("cpu_time")])
print("| sweeps | files | states | converged | collapsed sides | critical | capped |")
print("|---|---|---|---|---|---|---|")
tot = np.zeros(6, dtype=np.int64)
for kind, r in rows.items():
    tot += r
    print(f"| {kind} | " + " | ".join(str(int(x)) for x in r) + " |")
print("| all | " + " | ".join(str(int(x)) for x in tot) + " |")
print(f"\njob CPU time (benchmark cpu_time, s): total {sum(cpu.values()):.0f}; "
      + ", ".join(f"{k} {v:.0f}" for k, v in sorted(cpu.items(), key=lambda kv: -kv[1])))
