"""Import a tyssue planar periodic Sheet from its HDF5 datastore.

tyssue (tyssue/io/hdf5.py, save_datasets) writes one pandas table per element with
HDFStore.put under the keys "vert", "edge", "face" (and "cell" for 3D epithelia); its
HDF5 history (tyssue/core/history.py) adds a "time" column and may hold "settings".
A periodic sheet has settings["boundaries"] = {"x": [lo, hi], "y": [lo, hi]}
(tyssue/config/geometry, planar_periodic_sheet); edges are half-edges srce -> trgt of one
face, positively oriented; for an edge across the boundary, dx/dy (tyssue/geometry/
base_geometry.py, update_periodic_dcoords) differ from the difference of the end
positions by one period.
"""
import os

import numpy as np

from .topology import FormatError, cycles_from_half_edges, orient_ccw

KEYS = {"vert": ("vert", "vert_df"), "edge": ("edge", "edge_df"), "face": ("face", "face_df")}


def _boundaries_from_settings(settings):
    if settings is None:
        return None
    if hasattr(settings, "to_dict"):
        settings = settings.to_dict()
    if not isinstance(settings, dict):
        return None
    b = settings.get("boundaries")
    if isinstance(b, str):
        import json
        b = json.loads(b)
    if b is None or (isinstance(b, float) and np.isnan(b)):
        return None
    if hasattr(b, "to_dict"):
        b = b.to_dict()
    return {k: [float(b[k][0]), float(b[k][1])] for k in ("x", "y")}


def _periods_from_edges(vert, edge, pos_of):
    """Lx, Ly from the edges whose dx/dy differ from trgt - srce by one period (None if no such edge)."""
    out = []
    for u in ("x", "y"):
        if "d" + u not in edge:
            out.append(None)
            continue
        raw = pos_of(edge["trgt"].to_numpy(), u) - pos_of(edge["srce"].to_numpy(), u)
        jump = np.abs(edge["d" + u].to_numpy(float) - raw)
        jump = jump[jump > 1e-9 * max(1.0, float(np.abs(raw).max(initial=1.0)))]
        if jump.size == 0:
            out.append(None)
            continue
        if np.ptp(jump) > 1e-6 * jump.max():
            raise FormatError("edge d%s columns jump by different amounts (%.6g .. %.6g): not one period"
                              % (u, jump.min(), jump.max()))
        out.append(float(jump.mean()))
    return out


def from_tyssue(path, box=None, boundaries=None, time=None):
    """Read a tyssue Sheet datastore; returns dict(box, positions, cells, attrs) for write_tissue.

    The periodic box comes from, in order: box=[Lx, Ly]; boundaries={"x": [lo, hi], "y": [lo, hi]};
    a "settings" entry of the store with "boundaries"; the edges' dx/dy columns (the jump of a
    boundary edge is one period). time: for a history store (a "time" column), the time to take
    (default the last).
    """
    import pandas as pd  # tyssue's own format: pandas + PyTables

    if not os.path.exists(path):
        raise FormatError("%s: no such file" % path)
    try:
        store = pd.HDFStore(path, "r")
    except Exception as e:  # not HDF5, or not a pandas store
        raise FormatError("%s: not a pandas HDF5 store (%s)" % (path, str(e).splitlines()[0] if str(e) else type(e).__name__)) from None
    with store:
        keys = {k.strip("/") for k in store.keys()}
        tables = {}
        for name, aliases in KEYS.items():
            key = next((a for a in aliases if a in keys), None)
            if key is None:
                raise FormatError("%s: no '%s' table (tyssue's save_datasets writes vert, edge, face)" % (path, name))
            tables[name] = store[key]
        settings = None
        for k in ("settings", "settings_df"):
            if k in keys:
                settings = store[k]
    vert, edge, face = tables["vert"], tables["edge"], tables["face"]
    if "time" in vert:
        t = vert["time"].max() if time is None else time
        vert = vert[vert["time"] == t]
        edge = edge[edge["time"] == t] if "time" in edge else edge
        face = face[face["time"] == t] if "time" in face else face
        if len(vert) == 0:
            raise FormatError("%s: no state at time %s" % (path, t))
    for name, df, cols in (("vert", vert, ("x", "y")), ("edge", edge, ("srce", "trgt", "face"))):
        missing = [c for c in cols if c not in df]
        if missing:
            raise FormatError("%s: table %s has no column %s" % (path, name, ", ".join(missing)))
    if "z" in vert and np.ptp(vert["z"].to_numpy(float)) > 0:
        raise FormatError("%s: the sheet is not planar (z varies): epivae needs a planar periodic sheet" % path)
    if "cell" in keys:
        raise FormatError("%s: a 3D epithelium (has a cell table): epivae imports planar sheets" % path)
    vindex = {v: i for i, v in enumerate(vert.index.tolist())}
    xy = vert[["x", "y"]].to_numpy(float)

    def pos_of(labels, u):
        try:
            idx = np.array([vindex[v] for v in labels.tolist()])
        except KeyError as e:
            raise FormatError("%s: an edge names vertex %s, not in the vert table" % (path, e.args[0])) from None
        return xy[idx, 0 if u == "x" else 1]

    lower = np.zeros(2)
    if box is None:
        b = boundaries or _boundaries_from_settings(settings)
        if b is not None:
            box = [b["x"][1] - b["x"][0], b["y"][1] - b["y"][0]]
            lower = np.array([b["x"][0], b["y"][0]])
        else:
            box = _periods_from_edges(vert, edge, pos_of)
            if None in box:
                raise FormatError("%s: no periodic box: the store has no settings boundaries and no edge crosses "
                                  "the boundary in %s (pass the box)" % (path, "x" if box[0] is None else "y"))
    box = np.asarray(box, float)
    srce = np.array([vindex.get(v, -1) for v in edge["srce"].tolist()])
    trgt = np.array([vindex.get(v, -1) for v in edge["trgt"].tolist()])
    if np.any(srce < 0) or np.any(trgt < 0):
        raise FormatError("%s: an edge names a vertex that is not in the vert table" % path)
    try:
        cyc = cycles_from_half_edges(srce, trgt, edge["face"].to_numpy())
    except FormatError as e:
        raise FormatError("%s: %s" % (path, e)) from None
    order = [f for f in face.index.tolist() if f in cyc] + sorted(set(cyc) - set(face.index.tolist()))
    pos = xy - lower
    cells = orient_ccw(box, np.mod(pos, box), [np.array(cyc[f]) for f in order])
    return {"box": box, "positions": pos, "cells": cells,
            "attrs": {"source": "tyssue", "source_file": os.path.basename(path)}}
