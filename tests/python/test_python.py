"""Tests of python/epivae and tools/epivae-import against the C tools.

usage: test_python.py CASE   (roundtrip | tyssue | cellgpu | read | text | install)
Environment: EPIVAE_BUILD (build folder), EPIVAE_SOURCE (source tree). Exit 77 = skipped.
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import warnings

try:
    import h5py  # noqa: F401
    import numpy as np
except ImportError:
    print("h5py or numpy missing: skipped")
    sys.exit(77)

SRC = os.environ["EPIVAE_SOURCE"]
BUILD = os.environ["EPIVAE_BUILD"]
sys.path.insert(0, os.path.join(SRC, "python"))
import epivae  # noqa: E402

ANALYZE = os.path.join(BUILD, "analysis", "epivae-analyze")
RELAX = os.path.join(BUILD, "relax3d", "epivae-relax3d")
IMPORT = os.path.join(SRC, "tools", "epivae-import")


def skip(msg):
    print(msg + ": skipped")
    sys.exit(77)


def run(*cmd, ok=True):
    r = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if ok and r.returncode != 0:
        raise AssertionError("%s failed (%d): %s" % (" ".join(map(str, cmd)), r.returncode, r.stderr))
    return r


def epivae_import(*args, ok=True):
    return run(sys.executable, IMPORT, *args, "--analyze", ANALYZE, ok=ok)


def hexagons(nx, ny, jitter=0.0, seed=1):
    """A periodic honeycomb of nx x ny unit-area cells (ny even): box, positions, CCW cells."""
    a = np.sqrt(2 / np.sqrt(3))
    box = np.array([nx * a, ny * a * np.sqrt(3) / 2])
    r = a / np.sqrt(3)
    index, pos, cells = {}, [], []
    for j in range(ny):
        for i in range(nx):
            cx, cy = (i + 0.5 * (j % 2)) * a, j * a * np.sqrt(3) / 2
            cell = []
            for k in range(6):
                t = np.pi / 6 + k * np.pi / 3
                p = np.mod([cx + r * np.cos(t), cy + r * np.sin(t)], box)
                key = tuple(int(round(v * 1e6)) % int(round(n * 1e6)) for v, n in zip(p, box))
                if key not in index:
                    index[key] = len(pos)
                    pos.append(p)
                cell.append(index[key])
            cells.append(np.array(cell))
    pos = np.array(pos)
    pos += jitter * np.random.default_rng(seed).uniform(-1, 1, pos.shape)
    return box, np.mod(pos, box), cells


def cells_equal(a, b):
    return len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))


def same_cycle(a, b):
    """The same cell, whatever vertex it starts from."""
    a, b = list(a), list(b)
    if len(a) != len(b) or b[0] not in a:
        return False
    k = a.index(b[0])
    return a[k:] + a[:k] == b


def case_roundtrip(tmp):
    box, pos, cells = hexagons(6, 6, jitter=0.05)
    path = os.path.join(tmp, "t.h5")
    epivae.write_tissue(path, box, pos, cells, height=0.8, attrs={"label": "roundtrip", "n": 7, "x": 0.25})
    assert not [f for f in os.listdir(tmp) if f.startswith(".")], "temporary file left"
    # the C tools read it: the analyzer, and the relaxer (its /input holds the tissue as read)
    r = run(ANALYZE, path)
    assert "nc: 36" in r.stdout, r.stdout
    sweep = os.path.join(tmp, "s.h5")
    run(RELAX, path, "--model", "projected", "--p0-sweep", "3.8:3.8:1", "--quiet", "-o", sweep)
    t = epivae.read_tissue(path)
    assert np.array_equal(t.box, box) and np.array_equal(t.positions, pos) and cells_equal(t.cells, cells)
    assert t.height == 0.8 and t.attrs["label"] == "roundtrip" and t.attrs["n"] == 7 and t.attrs["x"] == 0.25
    assert t.attrs["schema"] == "epivae-tissue" and t.attrs["schema_version"] == 1
    assert t.attrs["producer"] == "epivae-python " + os.environ.get("EPIVAE_VERSION", epivae.__version__)
    s = epivae.read_sweep(sweep)
    assert np.array_equal(s.input.positions, pos) and cells_equal(s.input.cells, cells)
    # a tissue written back from read_tissue has the same datasets
    path2 = os.path.join(tmp, "t2.h5")
    epivae.write_tissue(path2, t.box, t.positions, t.cells, height=t.height)
    u = epivae.read_tissue(path2)
    assert np.array_equal(u.positions, t.positions) and cells_equal(u.cells, t.cells)
    # refused before writing: a clockwise cell, a missing cell; nothing is left under the name
    bad = os.path.join(tmp, "bad.h5")
    for cs in ([c[::-1] for c in cells], cells[1:]):
        try:
            epivae.write_tissue(bad, box, pos, cs)
        except epivae.FormatError as e:
            print("refused:", e)
        else:
            raise AssertionError("write_tissue accepted a bad tissue")
        assert not os.path.exists(bad)
    # a file of the wrong schema is refused by read_tissue with its name
    try:
        epivae.read_tissue(sweep)
    except epivae.FormatError as e:
        assert sweep in str(e) and "epivae-sweep" in str(e), e
    else:
        raise AssertionError("read_tissue accepted a sweep")


def write_tyssue_store(path, box, pos, cells, lower, settings=True):
    """A tyssue Sheet datastore as tyssue's save_datasets writes it (vert, edge, face tables)."""
    import pandas as pd
    rng = np.random.default_rng(3)
    labels = 10 + 2 * np.arange(len(pos))  # vertex labels that are not row numbers
    xy = pos + lower
    # tyssue keeps vertices inside (lower, upper]: shift those at the lower bound
    vert = pd.DataFrame({"x": xy[:, 0], "y": xy[:, 1], "is_active": 1}, index=pd.Index(labels, name="vert"))
    rows = []
    for f, c in enumerate(cells):
        for s, t in zip(c, np.roll(c, -1)):
            d = epivae.topology.min_image(pos[t] - pos[s], box)
            rows.append((f, labels[s], labels[t], d[0], d[1]))
    rows = [rows[k] for k in rng.permutation(len(rows))]
    edge = pd.DataFrame(rows, columns=["face", "srce", "trgt", "dx", "dy"])
    edge["length"] = np.hypot(edge.dx, edge.dy)
    edge.index.name = "edge"
    face = pd.DataFrame({"x": 0.0, "y": 0.0, "is_alive": 1, "num_sides": [len(c) for c in cells]},
                        index=pd.Index(np.arange(len(cells)), name="face"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pd.HDFStore(path, "w") as store:
            store.put("vert", vert)
            store.put("edge", edge)
            store.put("face", face)
            if settings:
                b = {"x": [lower[0], lower[0] + box[0]], "y": [lower[1], lower[1] + box[1]]}
                store.put("settings", pd.Series({"geometry": "planar", "boundaries": b}))


def case_tyssue(tmp):
    try:
        import pandas  # noqa: F401
        import tables  # noqa: F401
    except ImportError:
        skip("pandas or PyTables (python3-pandas, python3-tables) missing")
    box, pos, cells = hexagons(6, 6, jitter=0.05, seed=4)
    lower = np.array([-0.3, 0.7])
    for settings in (True, False):
        store = os.path.join(tmp, "sheet%d.hf5" % settings)
        write_tyssue_store(store, box, pos, cells, lower, settings=settings)
        out = os.path.join(tmp, "imported%d.h5" % settings)
        epivae_import(store, "-o", out)
        t = epivae.read_tissue(out)
        assert np.allclose(t.box, box, rtol=0, atol=1e-12), (t.box, box)
        assert len(t.cells) == len(cells) and t.attrs["source"] == "tyssue"
        shift = epivae.topology.min_image(t.positions - pos, box)
        assert np.abs(shift - shift[0]).max() < 1e-9, "positions differ by more than a translation"
        assert all(same_cycle(a, b) for a, b in zip(t.cells, cells)), "cells differ"
    # end to end: relax the imported tissue in a p0 sweep and analyze it
    sweep, ana = os.path.join(tmp, "sweep.h5"), os.path.join(tmp, "ana.h5")
    run(RELAX, out, "--model", "projected", "--p0-sweep", "3.7:3.9:3", "--quiet", "-o", sweep)
    run(ANALYZE, sweep, "-o", ana)
    s = epivae.read_sweep(sweep)
    assert s["p0"].shape == (3,) and np.allclose(s["p0"], [3.7, 3.8, 3.9]), s["p0"]
    assert s["position"].shape == (3, len(pos), 2) and s["cell_p"].shape == (3, len(cells))
    assert s.status_codes[0] == "converged" and s.status_codes[3] == "capped", s.status_codes
    assert s.attrs["model"] == "projected" and s.attrs["control"] == "p0"
    a = epivae.read_analysis(ana)
    f0 = a["files"][0]
    assert a["attrs"]["schema"] == "epivae-analysis" and f0["attrs"]["n_rows"] == 3, f0["attrs"]
    assert np.allclose(f0["tables"]["steps"]["p0"], s["p0"])
    assert list(a["table"]["files"]["schema"]) == ["epivae-sweep"], a["table"]["files"]["schema"]
    # bad input: a face whose edges do not close
    import pandas as pd
    broken = os.path.join(tmp, "broken.hf5")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pd.HDFStore(os.path.join(tmp, "sheet1.hf5"), "r") as st, pd.HDFStore(broken, "w") as out_st:
            out_st.put("vert", st["vert"])
            out_st.put("edge", st["edge"].iloc[1:])
            out_st.put("face", st["face"])
            out_st.put("settings", st["settings"])
    expect_refused(tmp, broken, "loop")


def expect_refused(tmp, src, words, *extra):
    out = os.path.join(tmp, "refused.h5")
    r = epivae_import(src, "-o", out, *extra, ok=False)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert len(lines) == 1 and src in lines[0] and words in lines[0], r.stderr
    assert not os.path.exists(out) and not [f for f in os.listdir(tmp) if f.startswith(".")], "output left"
    print("refused:", lines[0])


def cellgpu_arrays(box, pos, cells):
    """A cellGPU vertex-model record: positions, 3 vertex and 3 cell neighbours per vertex."""
    nv = len(pos)
    vcn = [[] for _ in range(nv)]
    vn = [set() for _ in range(nv)]
    for c, cell in enumerate(cells):
        for s, t in zip(cell, np.roll(cell, -1)):
            vcn[s].append(c)
            vn[s].add(t)
            vn[t].add(s)
    assert all(len(x) == 3 for x in vcn) and all(len(x) == 3 for x in vn)
    return np.ravel(pos), np.ravel([sorted(x, reverse=True) for x in vn]), np.ravel(vcn)


def write_netcdf_classic(path, variables, nrec):
    """A classic (CDF-1) netCDF file: variables {name: (nc_type, [dim sizes], record rows)}."""
    dims, var_dims = [("rec", 0)], []
    for name, (t, shape, _) in variables.items():
        ids = [0]
        for n in shape:
            dims.append(("%s_%d" % (name, len(dims)), n))
            ids.append(len(dims) - 1)
        var_dims.append(ids)

    def nm(s):
        b = s.encode()
        return struct.pack(">i", len(b)) + b + b"\0" * (-len(b) % 4)

    fmt = {4: ">i4", 6: ">f8"}
    vsizes = [int(np.prod(v[1])) * np.dtype(fmt[v[0]]).itemsize for v in variables.values()]
    head = b"CDF\x01" + struct.pack(">i", nrec) + struct.pack(">ii", 0x0A, len(dims))
    head += b"".join(nm(n) + struct.pack(">i", s) for n, s in dims) + struct.pack(">ii", 0, 0)
    body_vars = lambda begins: struct.pack(">ii", 0x0B, len(variables)) + b"".join(
        nm(n) + struct.pack(">i", len(ids)) + b"".join(struct.pack(">i", i) for i in ids)
        + struct.pack(">ii", 0, 0) + struct.pack(">iii", v[0], vs, b)
        for (n, v), ids, vs, b in zip(variables.items(), var_dims, vsizes, begins))
    start = len(head) + len(body_vars([0] * len(variables)))
    begins = list(np.cumsum([start] + vsizes[:-1]))
    data = b"".join(np.asarray(v[2][r], fmt[v[0]]).tobytes() for r in range(nrec) for v in variables.values())
    with open(path, "wb") as fh:
        fh.write(head + body_vars(begins) + data)


def case_cellgpu(tmp):
    box, pos, cells = hexagons(6, 6, jitter=0.04, seed=5)
    p, vn, vcn = cellgpu_arrays(box, pos, cells)
    nv, nc = len(pos), len(cells)
    # the HDF5 layout of src/databases/simpleVertexDatabase.cpp: two records, the second taken
    h5 = os.path.join(tmp, "state.h5")
    with h5py.File(h5, "w") as f:
        f["time"] = [[0.0], [5.0]]
        f["boxMatrix"] = [[1.0, 0, 0, 1.0], [box[0], 0, 0, box[1]]]
        f["cellType"] = np.zeros((2, nc), np.int32)
        f["vertexPosition"] = np.vstack([np.zeros_like(p), p])
        f["cellPosition"] = np.zeros((2, 2 * nc))
        f["vertexVertexNeighbors"] = np.vstack([vn, vn]).astype(float)
        f["vertexCellNeighbors"] = np.vstack([vcn, vcn]).astype(float)
    # the classic netCDF layout of src/databases/DatabaseNetCDFAVM.cpp, one record
    nc_path = os.path.join(tmp, "state.nc")
    write_netcdf_classic(nc_path, {"pos": (6, [2 * nv], [p]), "Vneighs": (4, [3 * nv], [vn]),
                                   "VertexCellNeighbors": (4, [3 * nv], [vcn]),
                                   "BoxMatrix": (6, [4], [[box[0], 0, 0, box[1]]]), "time": (6, [1], [[2.0]])}, 1)
    for src in (h5, nc_path):
        out = os.path.join(tmp, os.path.basename(src) + ".epivae.h5")
        epivae_import(src, "-o", out)
        t = epivae.read_tissue(out)
        assert np.allclose(t.box, box) and np.allclose(t.positions, pos)
        assert all(same_cycle(a, b) for a, b in zip(t.cells, cells)), "cells differ"
        assert t.attrs["source"] == "cellGPU", t.attrs
    assert epivae.read_tissue(os.path.join(tmp, "state.h5.epivae.h5")).attrs["source_time"] == 5.0
    # netCDF written by another writer (scipy's, CDF-2 with 64-bit offsets), two records: the last
    try:
        from scipy.io import netcdf_file
    except ImportError:
        netcdf_file = None
    if netcdf_file is not None:
        nc2 = os.path.join(tmp, "state2.nc")
        with netcdf_file(nc2, "w", version=2) as f:
            f.createDimension("rec", None)
            for d, n in (("v2", 2 * nv), ("v3", 3 * nv), ("four", 4), ("one", 1)):
                f.createDimension(d, n)
            for name, t, d, rows in (("pos", "d", "v2", [np.zeros_like(p), p]), ("Vneighs", "i", "v3", [vn, vn]),
                                     ("VertexCellNeighbors", "i", "v3", [vcn, vcn]),
                                     ("BoxMatrix", "d", "four", [[1.0, 0, 0, 1.0], [box[0], 0, 0, box[1]]]),
                                     ("time", "d", "one", [[0.0], [7.0]])):
                v = f.createVariable(name, t, ("rec", d))
                for r, row in enumerate(rows):
                    v[r] = row
        out = os.path.join(tmp, "state2.epivae.h5")
        epivae_import(nc2, "-o", out)
        t = epivae.read_tissue(out)
        assert np.allclose(t.positions, pos) and t.attrs["source_time"] == 7.0, t.attrs
        assert all(same_cycle(a, b) for a, b in zip(t.cells, cells))
    # a truncated netCDF file: one line naming it
    with open(nc_path, "rb") as fh:
        head = fh.read()
    cut = os.path.join(tmp, "cut.nc")
    with open(cut, "wb") as fh:
        fh.write(head[:len(head) - 100])
    expect_refused(tmp, cut, "netCDF")
    # record 0 is a unit box with every vertex at the origin: refused
    expect_refused(tmp, h5, "", "--record", "0")
    # a sheared box is refused with a clear message
    with h5py.File(h5, "r+") as f:
        f["boxMatrix"][1, 1] = 0.5
    expect_refused(tmp, h5, "sheared box")


def case_read(tmp):
    data = os.path.join(SRC, "data", "tissue_d0.437.h5")
    t = epivae.read_tissue(data)
    assert t.positions.shape == (2048, 2) and len(t.cells) == 1024 and t.height is None
    assert np.allclose(t.box, [34.386, 29.779], atol=1e-3) and t.attrs["schema"] == "epivae-tissue"
    epivae.check_cells(t.box, t.positions, t.cells)  # the C reader's checks hold
    hist = getattr(t, "history", {})
    assert hist, "no /history read"
    r = run(ANALYZE, data)
    d = float([ln.split()[1] for ln in r.stdout.splitlines() if ln.startswith("d:")][0])
    assert abs(d - t.attrs["d"]) < 1e-9, (d, t.attrs["d"])
    # a small sweep: the 4 x 4 lattice of the generator, 3 rows
    tissue, sweep = os.path.join(tmp, "hex.h5"), os.path.join(tmp, "sweep.h5")
    run(os.path.join(BUILD, "generator", "epivae-generate"), "--preset", "hex", "--nx", "4", "--ny", "4",
        "--quiet", "-o", tissue)
    run(RELAX, tissue, "--model", "projected", "--p0-sweep", "3.6:4.0:3", "--quiet", "-o", sweep)
    s = epivae.read_sweep(sweep)
    n = len(s["control"])
    assert n == 3 and s["box"].shape == (3, 2) and s["status"].dtype.kind == "i"
    assert set(s.status_codes) == {0, 1, 2, 3}
    assert s.attrs["schema"] == "epivae-sweep" and s.attrs["n_cells"] == 16 and len(s.input.cells) == 16
    assert np.all((s["converged"] == 1) == np.isin(s["status"], [0, 1]))


def case_text(tmp):
    box, pos, cells = hexagons(4, 4, jitter=0.03, seed=6)
    txt = os.path.join(tmp, "t.txt")
    # some cells clockwise: the importer orients them
    epivae.write_text(txt, box, pos, [c[::-1] if k % 3 == 0 else c for k, c in enumerate(cells)], height=1.2)
    with open(txt) as fh:
        body = fh.read()
    with open(txt, "w") as fh:
        fh.write("# a tissue in the text format\n" + body.replace("\ncells", "\n\n# the cells\ncells"))
    out = os.path.join(tmp, "t.h5")
    epivae_import(txt, "-o", out)
    t = epivae.read_tissue(out)
    assert np.array_equal(t.positions, pos) and cells_equal(t.cells, cells) and t.height == 1.2
    bads = {"short.txt": (body.rsplit("\n", 3)[0] + "\n", "ends after"),
            "range.txt": (body.replace("vertices %d" % len(pos), "vertices %d" % (len(pos) - 1))
                          .replace("\n%.17g %.17g\ncells" % tuple(pos[-1]), "\ncells"), "out of range"),
            "word.txt": ("box 1 1\nvertexes 3\n", "unknown keyword"),
            "torus.txt": (body.rsplit("\n", 2)[0].replace("cells %d" % len(cells), "cells %d" % (len(cells) - 1))
                          + "\n", "")}
    for name, (text, words) in bads.items():
        p = os.path.join(tmp, name)
        with open(p, "w") as fh:
            fh.write(text)
        expect_refused(tmp, p, words)
    r = epivae_import(txt, ok=False)
    assert r.returncode == 2 and r.stderr.startswith("epivae-import: "), r.stderr
    r = run(sys.executable, IMPORT, "--help")
    assert r.stdout.startswith("Usage: epivae-import") and "--output" in r.stdout, r.stdout


def case_tables(tmp):
    """vert_df/edge_df/face_df against epivae-analyze; to_tyssue round trip; a sweep's frame,
    states, length and iteration; analysis tables as DataFrames; short reprs."""
    try:
        import pandas as pd
    except ImportError:
        skip("no pandas (python3-pandas)")
    data = os.path.join(SRC, "data", "tissue_d0.437.h5")
    t = epivae.read_tissue(data)
    r = run(ANALYZE, data, "--json")
    a = json.loads(r.stdout)["files"][0]
    f, e, v = t.face_df, t.edge_df, t.vert_df
    assert list(v.columns) == ["x", "y"] and len(v) == a["nv"]
    assert {"srce", "trgt", "face", "length"} <= set(e.columns), list(e.columns)
    assert list(f.columns) == ["x", "y", "area", "perimeter", "num_sides"], list(f.columns)
    assert len(f) == a["nc"] == 1024
    # the analyzer's means and sd of the cells' areas and perimeters, and its P(n)
    assert abs(f.area.mean() - a["area_mean"]) < 1e-9 and abs(f.area.std(ddof=0) - a["area_sd"]) < 1e-6 * a["area_sd"] + 1e-12, \
        (f.area.mean(), f.area.std(ddof=0), a["area_mean"], a["area_sd"])
    assert abs(f.perimeter.mean() - a["perimeter_mean"]) < 1e-9, (f.perimeter.mean(), a["perimeter_mean"])
    pn = f.num_sides.value_counts(normalize=True)
    assert all(abs(pn[int(n)] - p) < 1e-6 for n, p in a["P_n"].items()), (pn, a["P_n"])
    assert abs(f.area.sum() - np.prod(t.box)) < 1e-9 * np.prod(t.box)
    assert ((f.x >= 0) & (f.x < t.box[0]) & (f.y >= 0) & (f.y < t.box[1])).all()
    # every half-edge has its opposite, of the same length; half the lengths make the perimeters
    pairs = dict(zip(zip(e.srce, e.trgt), e.length))
    assert all(abs(pairs[(b, a_)] - ln) < 1e-12 for (a_, b), ln in pairs.items())
    assert abs(e.groupby("face").length.sum() - f.perimeter).max() < 1e-12
    # to_tyssue: the tables of a tyssue Sheet, stored as tyssue's save_datasets does, read back
    ds = t.to_tyssue()
    store = os.path.join(tmp, "sheet.hf5")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # PyTables pickles the settings' dict
        with pd.HDFStore(store, "w") as st:
            for k in ("vert", "edge", "face", "settings"):
                st.put(k, ds[k])
    back = epivae.from_tyssue(store)
    assert np.array_equal(back["box"], t.box) and np.array_equal(back["positions"], t.positions)
    assert cells_equal(back["cells"], t.cells)
    # without the settings, the box from the boundary-crossing edges' dx, dy
    with pd.HDFStore(os.path.join(tmp, "nosettings.hf5"), "w") as st:
        for k in ("vert", "edge", "face"):
            st.put(k, ds[k])
    back = epivae.from_tyssue(os.path.join(tmp, "nosettings.hf5"))
    assert np.allclose(back["box"], t.box, rtol=1e-12) and cells_equal(back["cells"], t.cells)
    # reprs
    assert repr(t) == "Tissue(1024 cells, box 34.39 × 29.78, d = 0.438)", repr(t)
    assert "<table>" in t._repr_html_() and "1024" in t._repr_html_()
    # a sweep: len, iteration, the tissue at state k, the frame
    hexfile = os.path.join(SRC, "data", "tissue_hex.h5")
    small = os.path.join(tmp, "small.h5")
    run(os.path.join(BUILD, "generator", "epivae-generate"), "--nx", "4", "--ny", "4", "--melt-time", "2",
        "--relax-time", "1", "--quiet", "-o", small)
    sw = os.path.join(tmp, "sweep.h5")
    run(RELAX, small, "--model", "projected", "--p0-sweep", "3.7:3.9:5", "--quiet", "-o", sw)
    s = epivae.read_sweep(sw)
    assert len(s) == 5 and len(list(s)) == 5
    k = 3
    tk = s.tissue(k)
    assert np.array_equal(tk.positions, s["position"][k]) and np.array_equal(tk.box, s["box"][k])
    assert tk.attrs["p0"] == s["control"][k] and tk.attrs["status"] in s.status_codes.values()
    assert np.allclose(tk.face_df.sort_index().perimeter / np.sqrt(tk.face_df.area), s["cell_p"][k], atol=1e-9), \
        "the perimeters / sqrt(areas) of state k are not the sweep's cell_p"
    assert np.array_equal(s.tissue(-1).positions, s["position"][4])
    try:
        s.tissue(5)
        raise AssertionError("tissue(5) of 5 states")
    except IndexError:
        pass
    fr = s.to_frame()
    assert len(fr) == 5 and np.array_equal(fr["mean_p"].to_numpy(), s["mean_p"]) and "status_name" in fr
    assert set(fr.status_name) <= set(s.status_codes.values())
    assert len(repr(s)) < 200 and repr(s).startswith("Sweep(5 states, p0 3.7 … 3.9, projected model, 16 cells"), repr(s)
    assert "<table>" in s._repr_html_()
    # analysis tables as DataFrames
    an = os.path.join(tmp, "a.h5")
    run(ANALYZE, sw, "-o", an)
    af = epivae.read_analysis(an, frames=True)
    steps = af["files"][0]["tables"]["steps"]
    assert isinstance(steps, pd.DataFrame) and len(steps) == 5 and np.array_equal(np.sort(steps.p0), np.sort(s["p0"]))
    assert isinstance(af["table"]["files"], pd.DataFrame)
    assert isinstance(epivae.read_analysis(an)["files"][0]["tables"]["steps"], dict)


def case_plot(tmp):
    """epivae.plot: a tissue's polygons and colours, a sweep's converged line and its marked
    critical and capped states."""
    try:
        import matplotlib
        import pandas  # noqa: F401
    except ImportError:
        skip("no matplotlib or pandas")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import epivae.plot as P
    t = epivae.read_tissue(os.path.join(SRC, "data", "tissue_d0.437.h5"))
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3)
    pc = P.tissue(ax1, t, color="num_sides")
    sides = np.array([len(c) for c in t.cells])
    polys = pc.get_paths()
    assert len(polys) >= len(t.cells), (len(polys), len(t.cells))
    # the cells' own copies and their images, every one coloured by its sidedness
    fc = pc.get_facecolors()
    assert {tuple(np.round(c, 6)) for c in fc} == {tuple(np.round(matplotlib.colors.to_rgba(P.side_color(n)), 6))
                                                    for n in set(sides.tolist())}
    n4 = int((sides == 4).sum())
    outlined = [c for c in ax1.collections[1:]]
    assert (len(outlined) == 1 and len(outlined[0].get_paths()) >= n4) if n4 else not outlined
    assert ax1.get_xlim() == (0, t.box[0]) and ax1.get_ylim() == (0, t.box[1])
    pc = P.tissue(ax2, t, color="area", colorbar=True)
    vals = pc.get_array()
    assert abs(vals.min() - t.face_df.area.min()) < 1e-12 and abs(vals.max() - t.face_df.area.max()) < 1e-12
    # a sweep table with a critical and a capped state, shuffled: drawn in order of p0
    tab = {"control": np.array([3.8, 3.6, 3.7, 3.9, 3.75]), "mean_p": np.array([3.85, 3.8, 3.81, 3.9, 3.82]),
           "status": np.array([0, 0, 2, 0, 3])}
    line = P.sweep(ax3, tab, y="mean_p", color="k", label="s")
    assert list(line.get_xdata()) == [3.6, 3.8, 3.9] and list(line.get_ydata()) == [3.8, 3.85, 3.9]
    marked = {l.get_marker(): list(l.get_xdata()) for l in ax3.lines[1:]}
    assert marked == {"+": [3.7], "x": [3.75]}, marked
    assert sorted(l.get_label() for l in ax3.lines) == ["capped", "critical", "s"]
    ax3.clear()
    P.sweep(ax3, tab, marks={"critical": "x", "capped": "x"}, mark_labels=False)
    assert [list(l.get_xdata()) for l in ax3.lines[1:]] == [[3.7, 3.75]]
    fig.savefig(os.path.join(tmp, "plot.png"))
    plt.close(fig)


def case_notebook(tmp):
    """docs/tutorial.ipynb is committed with its outputs (pictures included) and runs without an
    error from a copy with the outputs cleared (nbclient, Debian python3-nbclient)."""
    try:
        import nbclient
        import nbformat
    except ImportError:
        skip("no nbclient/nbformat (python3-nbclient)")
    path = os.path.join(SRC, "docs", "tutorial.ipynb")
    committed = nbformat.read(path, as_version=4)

    def outputs(nb):
        code = [c for c in nb.cells if c.cell_type == "code"]
        images = sum("image/png" in o.get("data", {}) for c in code for o in c.outputs)
        text = "\n".join(o.get("text", "") + o.get("data", {}).get("text/plain", "") for c in code for o in c.outputs)
        errors = [o for c in code for o in c.outputs if o.output_type == "error"]
        return code, images, text, errors

    code, images, text, errors = outputs(committed)
    assert all(c.execution_count for c in code) and images >= 2 and not errors, \
        "docs/tutorial.ipynb is not committed executed with its pictures"
    nb = nbformat.read(path, as_version=4)
    for c in nb.cells:
        if c.cell_type == "code":
            c.outputs, c.execution_count = [], None
    env_cwd = os.path.join(SRC, "docs")
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    nbclient.NotebookClient(nb, timeout=180, kernel_name="python3", record_timing=False,
                            resources={"metadata": {"path": env_cwd}}).execute()
    code, images, text, errors = outputs(nb)
    assert not errors and images >= 2, (errors, images)
    assert "Tissue(144 cells" in text and "Sweep(41 states, p0 3.6" in text, text[:500]
    assert "same positions: True | same cells: True" in text, text
    nbformat.write(nb, os.path.join(tmp, "executed.ipynb"))


def case_install(tmp):
    """pip install --no-build-isolation into a venv with the system packages, offline."""
    venv = os.path.join(tmp, "venv")
    r = run(sys.executable, "-m", "venv", "--system-site-packages", venv, ok=False)
    if r.returncode != 0 or not os.path.exists(os.path.join(venv, "bin", "pip")):
        skip("python3 -m venv does not work here (python3-venv missing?)")
    work = os.path.join(tmp, "src")
    shutil.copytree(os.path.join(SRC, "python"), work, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    env = dict(os.environ, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    r = subprocess.run([os.path.join(venv, "bin", "pip"), "install", "-q", "--no-build-isolation", work],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    assert r.returncode == 0, r.stdout
    code = ("import epivae, sys; t = epivae.read_tissue(sys.argv[1]); "
            "assert len(t.cells) == 1024; print(epivae.__file__)")
    r = subprocess.run([os.path.join(venv, "bin", "python"), "-c", code, os.path.join(SRC, "data", "tissue_hex.h5")],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp)
    assert r.returncode == 0 and r.stdout.startswith(venv), (r.stdout, r.stderr)
    # the console scripts: epivae-import and epivae-xdmf on the venv's PATH, and python -m epivae;
    # run outside the checkout, the validator from PATH (an installed prefix's bin/)
    vbin = os.path.join(venv, "bin")
    env = dict(os.environ, PATH=os.pathsep.join([vbin, os.path.join(BUILD, "analysis"), "/usr/bin", "/bin"]))
    env.pop("EPIVAE_BUILD", None)
    env.pop("PYTHONPATH", None)
    for cmd in (["epivae-import"], ["epivae-xdmf"], ["python", "-m", "epivae"]):
        r = subprocess.run(cmd + ["--version"], capture_output=True, text=True, env=env, cwd=tmp)
        assert r.returncode == 0 and r.stdout.strip().endswith(epivae.__version__), (cmd, r.stdout, r.stderr)
    box, pos, cells = hexagons(4, 4, jitter=0.03, seed=6)
    epivae.write_text(os.path.join(tmp, "t.txt"), box, pos, cells)
    # epivae-import -o - | epivae-analyze - : the file goes down the pipe, validated on the way
    r = subprocess.run("epivae-import t.txt -o - --progress | epivae-analyze - --json", shell=True,
                       capture_output=True, text=True, env=env, cwd=tmp)
    assert r.returncode == 0 and json.loads(r.stdout)["files"][0]["nc"] == 16, (r.stdout, r.stderr)
    assert "validated by " + os.path.join(BUILD, "analysis", "epivae-analyze") in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(tmp, "-")), "epivae-import -o - wrote a file named '-'"
    r = subprocess.run(["python", "-m", "epivae", "xdmf", "--quiet", "-o", "t.xdmf", "-"], capture_output=True,
                       text=True, env=env, cwd=tmp, input=None, stdin=open(os.path.join(tmp, "t.txt"), "rb"))
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "standard input" in r.stderr, r.stderr


def main():
    case = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="epivae-py.")
    try:
        globals()["case_" + case](tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%s: ok" % case)


if __name__ == "__main__":
    main()
