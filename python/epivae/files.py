"""Readers of the three epivae file kinds and the tissue writer (docs/FORMAT*.md)."""
import os
import shlex
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import h5py
import numpy as np

from . import tables
from .topology import FormatError, check_cells

SCHEMA_VERSION = 1
MAX_SIDES = 32
CHUNK_BYTES = 1 << 20


def _value(v):
    """An HDF5 attribute as a plain Python value (strings decoded)."""
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape in ((), (1,)):
        v = v.reshape(()).item()
        return v.decode("utf-8", "replace") if isinstance(v, bytes) else v
    if isinstance(v, np.generic):
        return v.item()
    return v


def attrs_dict(obj):
    return {k: _value(v) for k, v in obj.attrs.items()}


def _open(path, schema):
    """Open path for reading and check its schema; FormatError naming the file otherwise."""
    if not os.path.exists(path):
        raise FormatError("%s: no such file" % path)
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise FormatError("%s: not an HDF5 file (or truncated)" % path) from None
    got = _value(f.attrs["schema"]) if "schema" in f.attrs else None
    if got != schema:
        f.close()
        if got is None:
            raise FormatError("%s: no 'schema' attribute: not an epivae file (expected schema %s)" % (path, schema))
        raise FormatError("%s: schema is '%s', expected '%s'" % (path, got, schema))
    return f


def _array(f, name, path, ndim, kind):
    if name not in f or not isinstance(f[name], h5py.Dataset):
        raise FormatError("%s: missing dataset %s" % (path, name))
    d = f[name]
    if d.ndim != ndim:
        raise FormatError("%s: dataset %s has rank %d, expected %d" % (path, name, d.ndim, ndim))
    if d.dtype.kind not in kind:
        raise FormatError("%s: dataset %s has the wrong type" % (path, name))
    return d[()]


@dataclass
class Tissue:
    """An epivae tissue: periodic box [Lx, Ly], vertex positions [nv, 2], cells as CCW vertex index arrays."""

    box: np.ndarray
    positions: np.ndarray
    cells: List[np.ndarray]
    height: Optional[float] = None
    position_basal: Optional[np.ndarray] = None
    attrs: Dict[str, object] = field(default_factory=dict)

    @property
    def offset(self):
        return np.concatenate([[0], np.cumsum([len(c) for c in self.cells])]).astype(np.int64)

    @property
    def vertex(self):
        return np.concatenate(self.cells).astype(np.int32) if self.cells else np.zeros(0, np.int32)

    def __getitem__(self, key):
        return getattr(self, key)

    # --- tables (pandas, tyssue's column names: epivae.tables) and notebook display

    @property
    def vert_df(self):
        """Vertices: x, y (pandas DataFrame, index 'vert')."""
        return tables.vert_df(self)

    @property
    def edge_df(self):
        """Half-edges round each cell: srce, trgt, face, dx, dy (minimum image), length."""
        return tables.edge_df(self)

    @property
    def face_df(self):
        """Cells: x, y (centroid, in the box), area, perimeter, num_sides."""
        return tables.face_df(self)

    def to_tyssue(self):
        """The datasets of a tyssue planar periodic Sheet: {"vert", "edge", "face", "settings"}."""
        return tables.to_tyssue(self)

    @property
    def d(self):
        """The fraction of cells that are not hexagons, 1 - f6."""
        return float(np.mean([len(c) != 6 for c in self.cells])) if self.cells else float("nan")

    def _summary(self):
        rows = [("cells", len(self.cells)), ("vertices", len(self.positions)),
                ("box", "%.4g × %.4g" % tuple(self.box)), ("d", "%.3f" % self.d)]
        if self.height is not None:
            rows.append(("height", "%.4g" % self.height))
        for k in ("producer", "source"):
            if k in self.attrs:
                rows.append((k, self.attrs[k]))
        return rows

    def __repr__(self):
        h = "" if self.height is None else ", height %.4g" % self.height
        return "Tissue(%d cells, box %.2f × %.2f, d = %.3f%s)" % (len(self.cells), self.box[0], self.box[1], self.d, h)

    def _repr_html_(self):
        return _html_table("Tissue", self._summary())


def _html_table(title, rows):
    import html
    cells = "".join("<tr><th style='text-align:left'>%s</th><td style='text-align:left'>%s</td></tr>"
                    % (html.escape(str(k)), html.escape(str(v))) for k, v in rows)
    return "<table><caption style='text-align:left'><b>%s</b></caption>%s</table>" % (title, cells)


def _read_tissue_group(g, path):
    box = np.asarray(_array(g, "box", path, 1, "fiu"), float)
    pos = np.asarray(_array(g, "vertices/position", path, 2, "fiu"), float)
    off = np.asarray(_array(g, "cells/offset", path, 1, "iu"), np.int64)
    vx = np.asarray(_array(g, "cells/vertex", path, 1, "iu"), np.int64)
    if box.shape != (2,):
        raise FormatError("%s: box has %d entries, expected 2" % (path, box.size))
    if pos.shape[1:] != (2,):
        raise FormatError("%s: vertices/position has shape %s, expected [nv,2]" % (path, list(pos.shape)))
    if off.size < 2 or off[0] != 0 or off[-1] != vx.size or np.any(np.diff(off) < 0):
        raise FormatError("%s: cells/offset does not index cells/vertex" % path)
    basal = None
    if "vertices/position_basal" in g:
        basal = np.asarray(g["vertices/position_basal"][()], float)
    height = None
    if "state" in g and "height" in g["state"].attrs:
        height = float(_value(g["state"].attrs["height"]))
    cells = [vx[off[c]:off[c + 1]].copy() for c in range(off.size - 1)]
    return Tissue(box=box, positions=pos, cells=cells, height=height, position_basal=basal)


def read_tissue(path):
    """Read an epivae-tissue file: Tissue(box, positions, cells, height, position_basal, attrs)."""
    with _open(path, "epivae-tissue") as f:
        t = _read_tissue_group(f, path)
        t.attrs = attrs_dict(f)
        if "history" in f:
            t.history = {k: v[()] for k, v in f["history"].items() if isinstance(v, h5py.Dataset)}
    return t


@dataclass
class Sweep:
    """An epivae-sweep file: data[name] = /sweep/name, attrs (root), status codes, the input tissue."""

    data: Dict[str, np.ndarray]
    attrs: Dict[str, object]
    status_codes: Dict[int, str]
    input: Optional[Tissue] = None

    def __getitem__(self, key):
        return self.data[key]

    def __contains__(self, key):
        return key in self.data

    def keys(self):
        return self.data.keys()

    def __len__(self):
        """The number of states (rows of /sweep)."""
        for k in ("control", "status", "position"):
            if k in self.data:
                return len(self.data[k])
        return 0

    def __iter__(self):
        """The tissues of the states, in file order: sweep.tissue(0), sweep.tissue(1), ..."""
        return (self.tissue(k) for k in range(len(self)))

    def tissue(self, k):
        """The tissue at state k (negative k counts from the end): the input's cells with the
        state's positions, box, height (vae) and basal positions; attrs name the state."""
        n = len(self)
        if not -n <= k < n:
            raise IndexError("state %d of a sweep of %d states" % (k, n))
        k %= n
        if self.input is None or "position" not in self.data:
            raise FormatError("this sweep has no input tissue or no positions")
        model = self.attrs.get("model", "vae")
        box = self.data["box"][k] if "box" in self.data else self.input.box
        height = float(self.data["height"][k]) if "height" in self.data and model != "projected" else None
        basal = self.data["position_basal"][k] if "position_basal" in self.data else None
        attrs = {"state": k, "model": model}
        control = self.attrs.get("control")
        if control and "control" in self.data:
            attrs[control] = float(self.data["control"][k])
        if "status" in self.data:
            attrs["status"] = self.status_codes.get(int(self.data["status"][k]), str(int(self.data["status"][k])))
        return Tissue(box=np.asarray(box, float), positions=np.asarray(self.data["position"][k], float),
                      cells=self.input.cells, height=height, position_basal=basal, attrs=attrs)

    def to_frame(self):
        """One row a state: the per-state scalars of /sweep, box_x, box_y and status_name (pandas)."""
        return tables.sweep_frame(self)

    def _counts(self):
        st = np.asarray(self.data.get("status", []), int)
        return [(self.status_codes.get(c, str(c)), int(np.sum(st == c))) for c in sorted(set(st.tolist()))]

    def _summary(self):
        control = self.attrs.get("control", "?")
        rows = [("control", control), ("model", self.attrs.get("model", "?")), ("states", len(self))]
        if "control" in self.data and len(self):
            rows.append(("range", "%.6g … %.6g" % (np.min(self.data["control"]), np.max(self.data["control"]))))
        if self.input is not None:
            rows.append(("cells", len(self.input.cells)))
        rows += self._counts()
        return rows

    def __repr__(self):
        control = self.attrs.get("control", "?")
        rng = ""
        if "control" in self.data and len(self):
            rng = ", %s %.4g … %.4g" % (control, np.min(self.data["control"]), np.max(self.data["control"]))
        cells = "" if self.input is None else ", %d cells" % len(self.input.cells)
        counts = "; " + ", ".join("%d %s" % (n, name) for name, n in self._counts()) if self._counts() else ""
        return "Sweep(%d states%s, %s model%s%s)" % (len(self), rng, self.attrs.get("model", "?"), cells, counts)

    def _repr_html_(self):
        return _html_table("Sweep", self._summary())


DEFAULT_STATUS_CODES = "0 converged, 1 converged with collapsed sides, 2 critical, 3 capped"


def _parse_codes(s):
    codes = {}
    for part in s.split(","):
        num, _, name = part.strip().partition(" ")
        try:
            codes[int(num)] = name.strip()
        except ValueError:
            pass
    return codes


def read_sweep(path):
    """Read an epivae-sweep file. Files before 0.5.0 get a derived `status` (0, 1 or 3)."""
    with _open(path, "epivae-sweep") as f:
        if "sweep" not in f:
            raise FormatError("%s: missing group sweep" % path)
        data = {k: v[()] for k, v in f["sweep"].items() if isinstance(v, h5py.Dataset)}
        codes = DEFAULT_STATUS_CODES
        if "status" in f["sweep"] and "codes" in f["sweep/status"].attrs:
            codes = _value(f["sweep/status"].attrs["codes"])
        if "status" not in data and "converged" in data:
            conv = np.asarray(data["converged"]) != 0
            coll = np.asarray(data.get("collapsed_sides", np.zeros(conv.shape, np.int32))) > 0
            data["status"] = np.where(conv, np.where(coll, 1, 0), 3).astype(np.int32)
        tissue = _read_tissue_group(f["input"], path) if "input" in f else None
        return Sweep(data=data, attrs=attrs_dict(f), status_codes=_parse_codes(codes), input=tissue)


def _table(g):
    cols = {}
    for k, v in g.items():
        if not isinstance(v, h5py.Dataset):
            continue
        if v.dtype.kind in "OS" or h5py.check_string_dtype(v.dtype):
            cols[k] = np.array(v.asstr()[()], dtype=object)
        else:
            cols[k] = v[()]
    return cols


def _section(g):
    """A result group: {'attrs': {...}, 'tables': {name: {column: array}}}."""
    return {"attrs": attrs_dict(g),
            "tables": {k: _table(v) for k, v in g.items() if isinstance(v, h5py.Group)}}


def read_analysis(path, frames=False):
    """Read an epivae-analysis file: attrs, files (one section per input, in order), table,
    mean_field. Each table is {column: array}, or a pandas DataFrame with frames=True."""
    a = _read_analysis(path)
    return tables.analysis_frames(a) if frames else a


def _read_analysis(path):
    with _open(path, "epivae-analysis") as f:
        out = {"attrs": attrs_dict(f), "files": [], "table": None, "mean_field": None}
        if "files" in f:
            out["files"] = [_section(f["files"][k]) for k in sorted(f["files"])]
        if "table" in f:
            out["table"] = {k: _table(v) for k, v in f["table"].items() if isinstance(v, h5py.Group)}
        if "mean_field" in f:
            out["mean_field"] = _section(f["mean_field"])
        return out


# --- writing -------------------------------------------------------------------------------

def _attr_string(obj, name, value):
    """A fixed-length, NUL-terminated UTF-8 string attribute, as the C tools write them."""
    raw = str(value).encode("utf-8")
    tid = h5py.h5t.C_S1.copy()
    tid.set_size(len(raw) + 1)
    tid.set_strpad(h5py.h5t.STR_NULLTERM)
    tid.set_cset(h5py.h5t.CSET_UTF8)
    if name in obj.attrs:
        del obj.attrs[name]
    a = h5py.h5a.create(obj.id, name.encode(), tid, h5py.h5s.create(h5py.h5s.SCALAR))
    a.write(np.array(raw + b"\0", dtype="S%d" % (len(raw) + 1)), mtype=tid)


def _attr(obj, name, value):
    if isinstance(value, (str, bytes)):
        _attr_string(obj, name, value.decode() if isinstance(value, bytes) else value)
    elif isinstance(value, (bool, np.bool_, int, np.integer)):
        obj.attrs.create(name, np.int64(value), dtype="<i8")
    elif isinstance(value, (float, np.floating)):
        obj.attrs.create(name, np.float64(value), dtype="<f8")
    else:
        raise TypeError("attribute %s: a string, int or float, not %r" % (name, type(value).__name__))


def _chunks(shape, itemsize):
    """Chunk shape of at most CHUNK_BYTES, halving each axis in turn (as core/h5.c)."""
    chunk = list(shape)
    for i in range(len(chunk)):
        while itemsize * int(np.prod(chunk)) > CHUNK_BYTES and chunk[i] > 1:
            chunk[i] = (chunk[i] + 1) // 2
    return tuple(chunk)


def _group(parent, name):
    """A group without timestamps."""
    if name in parent:
        return parent[name]
    gcpl = h5py.h5p.create(h5py.h5p.GROUP_CREATE)
    gcpl.set_obj_track_times(False)
    return h5py.Group(h5py.h5g.create(parent.id, name.encode(), gcpl=gcpl))


def _dataset(f, name, data, dtype):
    data = np.ascontiguousarray(data, dtype=dtype)
    parent = f
    parts = name.split("/")
    for p in parts[:-1]:
        parent = _group(parent, p)
    kw = {}
    if data.size:
        kw = {"chunks": _chunks(data.shape, data.dtype.itemsize), "fletcher32": True}
    parent.create_dataset(parts[-1], data=data, dtype=dtype, track_times=False, **kw)


def _open_write(path):
    """A new HDF5 file in the 1.10 format, no timestamps (as core/h5.c makes them)."""
    fapl = h5py.h5p.create(h5py.h5p.FILE_ACCESS)
    fapl.set_libver_bounds(h5py.h5f.LIBVER_V110, h5py.h5f.LIBVER_V110)
    fapl.set_fclose_degree(h5py.h5f.CLOSE_STRONG)
    fcpl = h5py.h5p.create(h5py.h5p.FILE_CREATE)
    fcpl.set_obj_track_times(False)
    fid = h5py.h5f.create(os.fsencode(path), h5py.h5f.ACC_TRUNC, fapl=fapl, fcpl=fcpl)
    return h5py.File(fid)


def default_producer():
    from . import __version__
    return "epivae-python %s" % __version__


def write_tissue(path, box, positions, cells, height=None, position_basal=None, attrs=None,
                 producer=None, command=None, wrap=True, check=True):
    """Write an epivae-tissue file (docs/FORMAT.md).

    box: [Lx, Ly]; positions: [nv, 2]; cells: one CCW vertex index sequence per cell;
    height: the prism height of a 3D state (written as /state height); attrs: extra root
    attributes (str, int or float each). Positions are wrapped into [0, L) unless wrap=False.
    With check=True (default) the tissue is first checked (ranges, sides, orientation, tiling),
    and FormatError says what is wrong. The file is written under a temporary name beside
    path and renamed into place: nothing is left under path on failure.
    """
    box = np.asarray(box, dtype=float).reshape(-1)
    pos = np.array(positions, dtype=float)
    if box.shape != (2,) or not np.all(np.isfinite(box)) or np.any(box <= 0):
        raise FormatError("box must be two positive finite lengths, got %s" % (box.tolist(),))
    if pos.ndim != 2 or pos.shape[1] != 2:
        raise FormatError("positions must have shape [nv, 2], got %s" % (list(pos.shape),))
    if not np.all(np.isfinite(pos)):
        raise FormatError("positions: non-finite coordinates")
    cells = [np.asarray(c, dtype=np.int64).reshape(-1) for c in cells]
    if check:
        check_cells(box, pos, cells)
    if wrap:
        pos = np.mod(pos, box)
        pos[pos >= box] = 0.0
    basal = None
    if position_basal is not None:
        basal = np.array(position_basal, dtype=float)
        if basal.shape != pos.shape:
            raise FormatError("position_basal must have the shape of positions")
        if wrap:
            basal = np.mod(basal, box)
            basal[basal >= box] = 0.0
    off = np.concatenate([[0], np.cumsum([len(c) for c in cells])]).astype(np.int64)
    vx = (np.concatenate(cells) if cells else np.zeros(0)).astype(np.int32)
    if command is None:
        command = shlex.join(sys.argv) if sys.argv and sys.argv[0] else "python"
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp.", dir=folder)
    os.close(fd)
    try:
        with _open_write(tmp) as f:
            _attr_string(f, "schema", "epivae-tissue")
            _attr(f, "schema_version", SCHEMA_VERSION)
            _attr_string(f, "producer", producer or default_producer())
            _attr_string(f, "command", command)
            for k, v in (attrs or {}).items():
                if k in ("schema", "schema_version", "producer", "command"):
                    raise ValueError("attribute %s is set by write_tissue" % k)
                _attr(f, k, v)
            _dataset(f, "box", box, "<f8")
            _dataset(f, "vertices/position", pos, "<f8")
            if basal is not None:
                _dataset(f, "vertices/position_basal", basal, "<f8")
            _dataset(f, "cells/offset", off, "<i8")
            _dataset(f, "cells/vertex", vx, "<i4")
            if height is not None:
                _attr(_group(f, "state"), "height", float(height))
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
