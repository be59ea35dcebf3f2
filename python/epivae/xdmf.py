"""epivae-xdmf: an XDMF file beside an epivae tissue or sweep, so that ParaView opens it.

Writes OUT.xdmf (default: FILE with .xdmf) and its data file OUT.xdmf.h5 beside it. Cells that
straddle the periodic boundary are drawn unwrapped (each cell gets its own copy of its vertices,
shifted by the minimum image and its centroid put in the box), so nothing stretches across the
box. A 2D tissue becomes polygons at z = 0; a 3D state (tissue with /state height, or a vae sweep)
becomes closed prisms: basal polygon at z = 0, apical at z = h, lateral quads. A sweep becomes a
time series, one frame per step (every K-th with --every), with the step's control value as
time. Cell data on every face: cell index, sides, and per step p, area, volume where the sweep has
them. FILE '-' reads standard input (then -o is needed); the XDMF names its data file, so it is
not written to standard output.

Open OUT.xdmf in ParaView (File > Open, "Xdmf3 Reader S" or "XDMF Reader").
"""
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

from . import cli
from .files import attrs_dict
from .geometry import unwrap

PROG = "epivae-xdmf"


def unwrap_cells(box, pos, off, vx):
    """Per-cell unwrapped vertex copies [sum n, 2], each cell's centroid inside the box."""
    pts = np.empty((len(vx), 2))
    for c in range(len(off) - 1):
        q = unwrap(pos[vx[off[c]:off[c + 1]]], box)
        pts[off[c]:off[c + 1]] = q - box * np.floor(q.mean(axis=0) / box)
    return pts


def faces(off, n_pts, prism):
    """Mixed-topology array and per-face cell index. 2D: one polygon per cell (XDMF code 3, then
    count, then indices). prism: basal polygon (points 0..n_pts), apical polygon (n_pts + i),
    lateral quads (code 5)."""
    topo, owner = [], []
    for c in range(len(off) - 1):
        idx = list(range(off[c], off[c + 1]))
        topo += [3, len(idx)] + idx
        owner.append(c)
        if prism:
            topo += [3, len(idx)] + [i + n_pts for i in idx]
            owner.append(c)
            for j in range(len(idx)):
                a, b = idx[j], idx[(j + 1) % len(idx)]
                topo += [5, a, b, b + n_pts, a + n_pts]
                owner.append(c)
    return np.array(topo, dtype=np.int64), np.array(owner, dtype=np.int64)


def _data_item(parent, path, shape, dtype="Float", precision=8):
    it = ET.SubElement(parent, "DataItem", Dimensions=" ".join(map(str, shape)), NumberType=dtype,
                       Precision=str(precision), Format="HDF")
    it.text = path
    return it


def frames_of(path, name, every=1):
    """(cell offsets, cell vertices, frames) of an epivae tissue or sweep file; a frame is
    (time, box, positions, basal positions or None, height or None, cell data {name: values})."""
    import h5py
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise cli.Failure("%s: not an HDF5 file, or truncated or damaged" % name)
    with f:
        schema = attrs_dict(f).get("schema")
        if schema not in ("epivae-tissue", "epivae-sweep"):
            raise cli.Failure("%s: schema is %r, expected epivae-tissue or epivae-sweep" % (name, schema))
        tis = f if schema == "epivae-tissue" else f["input"]
        try:
            off = tis["cells/offset"][()].astype(np.int64)
            vx = tis["cells/vertex"][()].astype(np.int64)
            frames = []
            if schema == "epivae-tissue":
                h = tis["state"].attrs["height"] if "state" in tis and "height" in tis["state"].attrs else None
                basal = tis["vertices/position_basal"][()] if "vertices/position_basal" in tis else None
                frames.append((0.0, tis["box"][()], tis["vertices/position"][()], basal, h, {}))
            else:
                sw = f["sweep"]
                model = attrs_dict(f).get("model") or "vae"
                for s in range(0, len(sw["control"]), every):
                    cd = {k[5:]: sw[k][s] for k in ("cell_p", "cell_area", "cell_volume") if k in sw}
                    h = float(sw["height"][s]) if "height" in sw and model != "projected" else None
                    basal = sw["position_basal"][s] if "position_basal" in sw else None
                    frames.append((float(sw["control"][s]), sw["box"][s], sw["position"][s], basal, h, cd))
        except KeyError as e:
            raise cli.Failure("%s: missing dataset %s" % (name, e.args[0] if e.args else e))
    return off, vx, frames


def write_xdmf(off, vx, frames, out, data_path, progress=False):
    """Write the XDMF file `out` and its data file `data_path` (each under a temporary name)."""
    import h5py
    root = ET.Element("Xdmf", Version="3.0")
    dom = ET.SubElement(root, "Domain")
    coll = ET.SubElement(dom, "Grid", Name="tissue", GridType="Collection", CollectionType="Temporal")
    rel = os.path.basename(data_path)
    with cli.Output(PROG, data_path) as data:
        g = h5py.File(data.tmp, "w")
        for k, fr in enumerate(frames):
            xyz, topo, owner, fields = frame_mesh(off, vx, fr)
            t, cd = fr[0], fr[5]
            base = "frame%05d" % k
            g[base + "/points"] = xyz
            g[base + "/topology"] = topo
            for name, vals in fields.items():
                g[base + "/" + name] = vals
            grid = ET.SubElement(coll, "Grid", Name=base, GridType="Uniform")
            ET.SubElement(grid, "Time", Value=repr(t))
            top = ET.SubElement(grid, "Topology", TopologyType="Mixed", NumberOfElements=str(len(owner)))
            _data_item(top, "%s:/%s/topology" % (rel, base), [len(topo)], "Int", 8)
            geo = ET.SubElement(grid, "Geometry", GeometryType="XYZ")
            _data_item(geo, "%s:/%s/points" % (rel, base), [len(xyz), 3])
            for name in ["cell", "sides"] + sorted(cd):
                a = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Scalar", Center="Cell")
                integer = name in ("cell", "sides")
                _data_item(a, "%s:/%s/%s" % (rel, base, name), [len(owner)], "Int" if integer else "Float", 8)
            if progress:
                sys.stderr.write("%s: frame %d/%d\n" % (PROG, k + 1, len(frames)))
        g.close()
        data.commit()
    ET.indent(root)
    xml = '<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n' + ET.tostring(root, encoding="unicode") + "\n"
    with cli.Output(PROG, out, suffix=".xdmf") as o:
        with open(o.tmp, "w") as x:
            x.write(xml)
        o.commit()


VTK_POLYGON, VTK_QUAD = 7, 9


def vtu_text(xyz, topo, owner, celldata):
    """A VTK XML UnstructuredGrid (ASCII) of the faces of the mixed-topology array `topo`
    (polygons: 3, n, indices; quads: 5, four indices), cell data per face."""
    conn, ends, types = [], [], []
    i = 0
    while i < len(topo):
        if topo[i] == 3:
            n = int(topo[i + 1])
            conn += topo[i + 2:i + 2 + n].tolist()
            types.append(VTK_POLYGON)
            i += 2 + n
        else:
            conn += topo[i + 1:i + 5].tolist()
            types.append(VTK_QUAD)
            i += 5
        ends.append(len(conn))

    def arr(name, kind, values, comps=1):
        fmt = "%.17g" if kind.startswith("Float") else "%d"
        body = " ".join(fmt % v for v in np.asarray(values).ravel())
        ncomp = ' NumberOfComponents="%d"' % comps if comps > 1 else ""
        return '<DataArray type="%s" Name="%s"%s format="ascii">%s</DataArray>' % (kind, name, ncomp, body)

    data = [arr(name, "Int64" if name in ("cell", "sides") else "Float64", vals) for name, vals in celldata.items()]
    return "\n".join([
        '<?xml version="1.0"?>',
        '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">',
        "<UnstructuredGrid>",
        '<Piece NumberOfPoints="%d" NumberOfCells="%d">' % (len(xyz), len(types)),
        "<Points>", arr("Points", "Float64", xyz, 3), "</Points>",
        "<Cells>", arr("connectivity", "Int64", conn), arr("offsets", "Int64", ends),
        arr("types", "UInt8", types), "</Cells>",
        '<CellData Scalars="cell">'] + data + ["</CellData>", "</Piece>", "</UnstructuredGrid>", "</VTKFile>", ""])


def frame_mesh(off, vx, frame):
    """(points [n, 3], mixed topology, face owner, cell data per face) of one frame."""
    t, box, pos, basal, h, cd = frame
    box = np.asarray(box)
    pts = unwrap_cells(box, pos, off, vx)
    prism = h is not None and np.isfinite(h)
    if prism:
        bpts = unwrap_cells(box, basal, off, vx) if basal is not None else pts
        xyz = np.vstack([np.c_[bpts, np.zeros(len(bpts))], np.c_[pts, np.full(len(pts), h)]])
    else:
        xyz = np.c_[pts, np.zeros(len(pts))]
    topo, owner = faces(off, len(vx), prism)
    data = {"cell": owner, "sides": np.diff(off)[owner]}
    data.update({name: np.asarray(vals)[owner] for name, vals in sorted(cd.items())})
    return xyz, topo, owner, data


def write_vtk(off, vx, frames, out):
    """OUT.vtu: one frame (VTK XML UnstructuredGrid, polygons and quads); OUT.pvd: a time series,
    one OUT_NNNNN.vtu a frame beside it."""
    def one(path, frame):
        xyz, topo, owner, data = frame_mesh(off, vx, frame)
        with cli.Output(PROG, path, suffix=".vtu") as o:
            with open(o.tmp, "w") as fh:
                fh.write(vtu_text(xyz, topo, owner, data))
            o.commit()

    if out.endswith(".vtu"):
        one(out, frames[-1])
        return
    stem = os.path.splitext(out)[0]
    rows = []
    for k, fr in enumerate(frames):
        name = "%s_%05d.vtu" % (stem, k)
        one(name, fr)
        rows.append('<DataSet timestep="%r" part="0" file="%s"/>' % (fr[0], os.path.basename(name)))
    with cli.Output(PROG, out, suffix=".pvd") as o:
        with open(o.tmp, "w") as fh:
            fh.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n'
                     + "\n".join(rows) + "\n</Collection>\n</VTKFile>\n")
        o.commit()


def parser():
    p = cli.Parser(PROG, __doc__.split("\n", 2)[2], usage="%(prog)s FILE [-o OUT.xdmf] [options]")
    p.add_argument("input", metavar="FILE", help="an epivae tissue or sweep file ('-': standard input)")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="the XDMF file (default: FILE with .xdmf); OUT.vtu: a VTK XML file of the (last) "
                        "frame instead, OUT.pvd: a VTK time series (one OUT_NNNNN.vtu a frame)")
    p.add_argument("--every", metavar="K", type=int, default=1,
                   help="a sweep: one frame per K-th step (default 1)")
    cli.add_progress(p)
    return p


def main(argv):
    a = parser().parse_args(argv)
    if a.every < 1:
        cli.usage_error(PROG, "--every: a positive integer, not %d" % a.every)
    if a.output == "-":
        cli.refuse_terminal(PROG, "-", reading=False)
        cli.usage_error(PROG, "-o -: the XDMF names its data file, so it is written to a file: -o OUT.xdmf")
    if a.input == "-" and a.output is None:
        cli.usage_error(PROG, "reading standard input needs -o OUT.xdmf")
    out = a.output or os.path.splitext(a.input)[0] + ".xdmf"
    with cli.Input(PROG, a.input) as src:
        off, vx, frames = frames_of(src.path, src.name, a.every)
    if out.endswith((".vtu", ".pvd")):
        write_vtk(off, vx, frames, out)
        if not a.quiet:
            sys.stderr.write("%s: wrote %s (%d frame%s, %d cells)\n"
                             % (PROG, out, len(frames) if out.endswith(".pvd") else 1,
                                "s" * (out.endswith(".pvd") and len(frames) != 1), len(off) - 1))
        return 0
    write_xdmf(off, vx, frames, out, out + ".h5", progress=a.progress)
    if not a.quiet:
        sys.stderr.write("%s: wrote %s (%d frame%s, %d cells) and %s\n"
                         % (PROG, out, len(frames), "s" * (len(frames) != 1), len(off) - 1, out + ".h5"))
    return 0


def console():
    sys.exit(cli.run(PROG, main))
