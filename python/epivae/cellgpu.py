"""Import a cellGPU vertex-model state.

Two layouts, both from cellGPU's source (sussmanLab/cellGPU):

* src/databases/simpleVertexDatabase.cpp (HDF5, current): extendable 2D datasets, one row per
  record: "boxMatrix" [rec, 4] = (x11, x12, x21, x22), "vertexPosition" [rec, 2 Nv]
  (x0 y0 x1 y1 ...), "vertexVertexNeighbors" and "vertexCellNeighbors" [rec, 3 Nv] (three per
  vertex), "cellPosition" [rec, 2 Nc], "cellType" [rec, Nc], "time" [rec, 1].
* src/databases/DatabaseNetCDFAVM.cpp (NetCDF, until 2025): variables "BoxMatrix" [rec, 4],
  "pos" [rec, 2 Nv], "Vneighs" and "VertexCellNeighbors" [rec, 3 Nv], "cellPositions", "time".
  Written through the legacy netCDF C++ API, i.e. classic netCDF (read here by
  scipy.io.netcdf_file), or netCDF-4 (HDF5) when the file was converted.

Cells are not stored: each cell's vertices are those listing it among their three cells,
put in order along the sides (a side joins two vertices and borders the cells they share)
and oriented counter-clockwise. The box matrix must be diagonal (x12 = x21 = 0): epivae's
box is a rectangle, so sheared boxes are refused.
"""
import os

import numpy as np

from .topology import FormatError, min_image, orient_ccw

LAYOUTS = (
    # (box, positions, vertex neighbours, vertex-cell neighbours)
    ("boxMatrix", "vertexPosition", "vertexVertexNeighbors", "vertexCellNeighbors"),
    ("BoxMatrix", "pos", "Vneighs", "VertexCellNeighbors"),
)

def read_netcdf_classic(path):
    """Variables of a classic (CDF-1/CDF-2) netCDF file as numpy arrays, record dimension first
    (scipy.io.netcdf_file; Debian python3-scipy)."""
    from scipy.io import netcdf_file
    try:
        with netcdf_file(path, "r", mmap=False) as f:
            return {k: np.array(v[...]) for k, v in f.variables.items()}
    except (TypeError, ValueError, IndexError, OSError, EOFError) as e:
        raise FormatError("%s: not a readable classic netCDF file (%s)" % (path, str(e).strip() or type(e).__name__)) from None


def _load(path):
    with open(path, "rb") as fh:
        magic = fh.read(8)
    if magic[:3] == b"CDF":
        return read_netcdf_classic(path)
    if magic != b"\x89HDF\r\n\x1a\n":
        raise FormatError("%s: neither HDF5 nor netCDF" % path)
    import h5py
    with h5py.File(path, "r") as f:
        return {k: v[()] for k, v in f.items() if isinstance(v, h5py.Dataset)}


def _cells(path, nv, vn, vcn, pos, box):
    """Cell vertex cycles from the vertex-vertex and vertex-cell neighbour lists."""
    nc = int(vcn.max()) + 1
    if vcn.min() < 0:
        raise FormatError("%s: a vertex-cell neighbour index is negative" % path)
    members = [[] for _ in range(nc)]
    for v in range(nv):
        for c in set(vcn[v].tolist()):
            members[c].append(v)
    empty = [c for c in range(nc) if len(members[c]) < 3]
    if empty:
        raise FormatError("%s: cell %d has %d vertices" % (path, empty[0], len(members[empty[0]])))
    cells = []
    if vn is not None:
        if vn.min() < 0 or vn.max() >= nv:
            raise FormatError("%s: a vertex neighbour index is out of range [0, %d)" % (path, nv))
        adj = [dict() for _ in range(nc)]
        for v in range(nv):
            for w in vn[v].tolist():
                for c in set(vcn[v].tolist()) & set(vcn[w].tolist()):
                    adj[c].setdefault(v, set()).add(w)
        for c in range(nc):
            a = adj[c]
            if set(a) != set(members[c]) or any(len(s) != 2 for s in a.values()):
                raise FormatError("%s: the sides of cell %d do not form one loop" % (path, c))
            start = members[c][0]
            cyc, prev, v = [start], None, start
            while True:
                nxt = [w for w in sorted(a[v]) if w != prev]
                w = nxt[0]
                if w == start:
                    break
                cyc.append(w)
                prev, v = v, w
                if len(cyc) > len(a):
                    break
            if len(cyc) != len(a):
                raise FormatError("%s: the sides of cell %d form more than one loop" % (path, c))
            cells.append(np.array(cyc))
    else:
        # no vertex neighbours: order by angle about the mean (as cellGPU's own AVM reader does)
        for c in range(nc):
            m = np.array(members[c])
            d = min_image(pos[m] - pos[m[0]], box)
            d -= d.mean(axis=0)
            cells.append(m[np.argsort(np.arctan2(d[:, 1], d[:, 0]))])
    return orient_ccw(box, pos, cells)


def from_cellgpu(path, record=-1):
    """Read one record (default the last) of a cellGPU vertex-model database.

    Returns dict(box, positions, cells, attrs) for write_tissue. A sheared box matrix is refused.
    """
    if not os.path.exists(path):
        raise FormatError("%s: no such file" % path)
    data = _load(path)
    for box_k, pos_k, vn_k, vcn_k in LAYOUTS:
        if box_k in data and pos_k in data and vcn_k in data:
            break
    else:
        raise FormatError("%s: not a cellGPU vertex-model database (no %s)" % (
            path, " / ".join("%s+%s+%s" % (l[0], l[1], l[3]) for l in LAYOUTS)))
    bm = np.asarray(data[box_k], float)
    bm = bm.reshape(-1, 4) if bm.size % 4 == 0 and bm.size else None
    if bm is None:
        raise FormatError("%s: %s is not [records, 4]" % (path, box_k))
    nrec = bm.shape[0]
    if nrec == 0:
        raise FormatError("%s: the database holds no record" % path)
    r = record if record >= 0 else nrec + record
    if not 0 <= r < nrec:
        raise FormatError("%s: record %d out of range (%d records)" % (path, record, nrec))
    x11, x12, x21, x22 = bm[r]
    if x12 != 0 or x21 != 0:
        raise FormatError("%s: sheared box (box matrix x11 %g, x12 %g, x21 %g, x22 %g): "
                          "epivae needs a rectangular box (x12 = x21 = 0)" % (path, x11, x12, x21, x22))
    if not (x11 > 0 and x22 > 0 and np.isfinite(x11) and np.isfinite(x22)):
        raise FormatError("%s: box matrix diagonal %g, %g is not positive" % (path, x11, x22))
    box = np.array([x11, x22])

    def row(k, width):
        a = np.asarray(data[k])
        a = a.reshape(a.shape[0], -1)[r] if a.ndim >= 2 else a
        if width and a.size % width:
            raise FormatError("%s: %s has %d entries per record, not a multiple of %d" % (path, k, a.size, width))
        return a

    pos = row(pos_k, 2).astype(float).reshape(-1, 2)
    nv = pos.shape[0]
    vcn = np.rint(row(vcn_k, 3).astype(float)).astype(np.int64).reshape(-1, 3)
    if vcn.shape[0] != nv:
        raise FormatError("%s: %s lists %d vertices, %s %d" % (path, vcn_k, vcn.shape[0], pos_k, nv))
    vn = None
    if vn_k in data:
        vn = np.rint(row(vn_k, 3).astype(float)).astype(np.int64).reshape(-1, 3)
        if vn.shape[0] != nv:
            raise FormatError("%s: %s lists %d vertices, %s %d" % (path, vn_k, vn.shape[0], pos_k, nv))
    cells = _cells(path, nv, vn, vcn, pos, box)
    attrs = {"source": "cellGPU", "source_file": os.path.basename(path), "source_record": int(r)}
    if "time" in data:
        t = np.asarray(data["time"], float).reshape(nrec, -1)[r]
        if t.size:
            attrs["source_time"] = float(t[0])
    return {"box": box, "positions": pos, "cells": cells, "attrs": attrs}
