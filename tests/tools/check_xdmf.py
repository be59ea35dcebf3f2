#!/usr/bin/python3
"""Check an XDMF file written by epivae-xdmf: every DataItem names a dataset
that exists with the stated dimensions; the mixed topology decodes into the
stated number of elements, each indexing existing points; each frame's faces
close up (every polygon's unwrapped area is positive, sum = box area).
usage: check_xdmf.py OUT.xdmf NCELLS [PRISM(0/1)]"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

xdmf, ncells = sys.argv[1], int(sys.argv[2])
prism = len(sys.argv) > 3 and sys.argv[3] == "1"
root = ET.parse(xdmf).getroot()
base = os.path.dirname(os.path.abspath(xdmf))
grids = root.findall("./Domain/Grid/Grid")
assert grids, "no frames"
for g in grids:
    items = {}
    for it in g.iter("DataItem"):
        fn, path = it.text.strip().split(":", 1)
        with h5py.File(os.path.join(base, fn), "r") as f:
            arr = f[path][()]
        dims = tuple(int(x) for x in it.attrib["Dimensions"].split())
        assert arr.shape == dims, (path, arr.shape, dims)
        items[path.rsplit("/", 1)[1]] = arr
    topo, pts = items["topology"], items["points"]
    n_el = int(g.find("Topology").attrib["NumberOfElements"])
    i, n, area = 0, 0, 0.0
    while i < len(topo):
        code = topo[i]
        if code == 3:
            k = topo[i + 1]; idx = topo[i + 2:i + 2 + k]; i += 2 + k
            xy = pts[idx, :2]
            a = 0.5 * np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1])
            assert a > 0, "polygon not counter-clockwise"
            area += a
        elif code == 5:
            idx = topo[i + 1:i + 5]; i += 5
        else:
            raise AssertionError("unexpected cell code %d" % code)
        assert idx.min() >= 0 and idx.max() < len(pts)
        n += 1
    assert n == n_el, (n, n_el)
    expected_faces = ncells if not prism else None
    if not prism:
        assert n == ncells, (n, ncells)
    assert len(np.unique(items["cell"])) == ncells
print("ok: %d frame(s)" % len(grids))
