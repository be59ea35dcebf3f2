#!/usr/bin/python3
"""meshio (Debian python3-meshio) reads what epivae-xdmf writes as VTK: a tissue's OUT.vtu has one
polygon a cell, each cell once, whose areas (from meshio's points) are the tissue's cell areas and
sum to the box area; a sweep's OUT.pvd lists one .vtu a state with the control as time, each read
back with its per-cell p. Exit 77 without meshio.
usage: check_vtu.py TISSUE.h5 OUT.vtu SWEEP.h5 OUT.pvd SRC"""
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

tissue, vtu, sweep, pvd, src = sys.argv[1:6]
try:
    import meshio
except ImportError:
    print("SKIP: no meshio (python3-meshio)")
    sys.exit(77)
sys.path.insert(0, os.path.join(src, "python"))
import epivae  # noqa: E402


def polygon_areas(m):
    """(owner cell, area) of every polygon meshio read, in its blocks' order."""
    owner = np.concatenate(m.cell_data["cell"])
    areas = []
    for block in m.cells:
        assert block.type.startswith("polygon"), block.type
        p = m.points[block.data][..., :2]
        x, y = p[..., 0], p[..., 1]
        areas.append(0.5 * (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1))
    return owner, np.concatenate(areas)


t = epivae.read_tissue(tissue)
m = meshio.read(vtu)
owner, area = polygon_areas(m)
assert sorted(owner.tolist()) == list(range(len(t.cells))), "not one polygon a cell"
f = t.face_df
assert np.allclose(area, f.area.to_numpy()[owner], rtol=1e-12, atol=1e-12), "areas differ from the tissue's"
assert abs(area.sum() - np.prod(t.box)) < 1e-9 * np.prod(t.box)
sides = np.concatenate(m.cell_data["sides"])
assert np.array_equal(sides, f.num_sides.to_numpy()[owner])

s = epivae.read_sweep(sweep)
sets = ET.parse(pvd).getroot().findall("./Collection/DataSet")
assert len(sets) == len(s), (len(sets), len(s))
assert np.allclose([float(d.get("timestep")) for d in sets], s["control"])
for k, d in enumerate(sets):
    mk = meshio.read(os.path.join(os.path.dirname(os.path.abspath(pvd)), d.get("file")))
    ok, _ = polygon_areas(mk)
    assert np.allclose(np.concatenate(mk.cell_data["p"]), s["cell_p"][k][ok])
print("meshio %s reads %s (%d cells) and the %d frames of %s" % (meshio.__version__, vtu, len(owner), len(sets), pvd))
