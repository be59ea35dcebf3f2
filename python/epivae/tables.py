"""Tables of tissues and sweeps for pandas users, with tyssue's column names.

    t.vert_df    vertices: x, y (index 'vert')
    t.edge_df    half-edges of each cell: srce, trgt, face, dx, dy, length (index 'edge')
    t.face_df    cells: x, y (centroid, in the box), area, perimeter, num_sides (index 'face')
    s.to_frame() a sweep's per-state scalars, one row a state, with the status names
    to_tyssue(t) the datasets of a tyssue Sheet (vert, edge, face, settings with the boundaries)

pandas is optional for the rest of the package: these need it (Debian python3-pandas).
"""
import numpy as np

from .geometry import polygon_area_perimeter, unwrap


def pandas():
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("epivae's tables need pandas (Debian: python3-pandas; pip: pandas)", name="pandas") from e
    return pd


def face_arrays(t):
    """Per cell: centroid [nc, 2] (in the box), area, perimeter, number of sides (numpy arrays)."""
    box = np.asarray(t.box, float)
    nc = len(t.cells)
    cen, area, per = np.empty((nc, 2)), np.empty(nc), np.empty(nc)
    for k, c in enumerate(t.cells):
        a, p, xy = polygon_area_perimeter(unwrap(t.positions[c], box))
        area[k], per[k], cen[k] = a, p, xy - box * np.floor(xy / box)
    return cen, area, per, np.array([len(c) for c in t.cells], dtype=np.int64)


def edge_arrays(t):
    """Half-edges, cell by cell round each cell: srce, trgt, face, dx, dy (minimum image), length."""
    box = np.asarray(t.box, float)
    srce = np.concatenate(t.cells).astype(np.int64) if t.cells else np.zeros(0, np.int64)
    trgt = np.concatenate([np.roll(c, -1) for c in t.cells]).astype(np.int64) if t.cells else srce
    face = np.repeat(np.arange(len(t.cells)), [len(c) for c in t.cells])
    d = t.positions[trgt] - t.positions[srce]
    d -= box * np.round(d / box)
    return srce, trgt, face, d[:, 0], d[:, 1], np.hypot(d[:, 0], d[:, 1])


def vert_df(t):
    pd = pandas()
    df = pd.DataFrame({"x": t.positions[:, 0], "y": t.positions[:, 1]})
    df.index.name = "vert"
    return df


def edge_df(t):
    pd = pandas()
    srce, trgt, face, dx, dy, length = edge_arrays(t)
    df = pd.DataFrame({"srce": srce, "trgt": trgt, "face": face, "dx": dx, "dy": dy, "length": length})
    df.index.name = "edge"
    return df


def face_df(t):
    pd = pandas()
    cen, area, per, n = face_arrays(t)
    df = pd.DataFrame({"x": cen[:, 0], "y": cen[:, 1], "area": area, "perimeter": per, "num_sides": n})
    df.index.name = "face"
    return df


def to_tyssue(t):
    """{"vert", "edge", "face": DataFrames, "settings": {"boundaries": ...}}: what a tyssue planar
    periodic Sheet holds (tyssue.Sheet("name", datasets, specs) with settings["boundaries"]), and
    what epivae.from_tyssue reads back (a store with these tables and a settings entry)."""
    pd = pandas()
    e = edge_df(t)
    # tyssue's PlanarPeriodicGeometry: dx, dy across the boundary are the minimum image, and the
    # periodic box is settings["boundaries"]
    return {"vert": vert_df(t), "edge": e[["srce", "trgt", "face", "dx", "dy", "length"]],
            "face": face_df(t),
            "settings": pd.Series({"boundaries": {"x": [0.0, float(t.box[0])], "y": [0.0, float(t.box[1])]}})}


def sweep_frame(s):
    """One row a state: every per-state scalar dataset of /sweep, and status_name."""
    pd = pandas()
    n = len(s)
    cols = {k: v for k, v in s.data.items() if np.ndim(v) == 1 and len(v) == n}
    if "box" in s.data and np.shape(s.data["box"]) == (n, 2):
        cols["box_x"], cols["box_y"] = s.data["box"][:, 0], s.data["box"][:, 1]
    df = pd.DataFrame(cols)
    if "status" in df:
        df["status_name"] = [s.status_codes.get(int(c), str(int(c))) for c in df["status"]]
    df.index.name = "state"
    return df


def analysis_frames(a):
    """read_analysis's result with every table ({column: array}) a DataFrame."""
    pd = pandas()

    def frames(tables):
        return {k: pd.DataFrame(v) for k, v in tables.items()}

    out = dict(a)
    out["files"] = [dict(f, tables=frames(f["tables"])) for f in a["files"]]
    if a.get("table") is not None:
        out["table"] = frames(a["table"])
    if a.get("mean_field") is not None:
        out["mean_field"] = dict(a["mean_field"], tables=frames(a["mean_field"]["tables"]))
    return out
