#!/usr/bin/python3
"""Make a corpus of damaged epivae input files from one valid file.

usage: make_corpus.py VALID.h5 OUTDIR [--seed S] [--schema epivae-tissue]
Writes OUTDIR/NNNN-<category>.h5 and OUTDIR/manifest.tsv with lines
    path <TAB> category <TAB> expect
where expect is "refuse" (must be refused) or "benign" (a bit flip that HDF5
shows to leave every dataset and the schema unchanged: dead bytes or a
provenance string; the reader may accept it).

Categories: truncated, random bytes, bit flips, schema (missing/wrong/typed),
missing datasets, wrong ranks/shapes/types, out-of-range and negative
indices, bad offsets, clockwise (not counter-clockwise) cells, polygons that
are not closed / edges in one cell only, NaN and infinite coordinates, zero or
negative box, absurd sizes (headers claiming up to 2^40 entries).
"""
import os
import random
import sys

import h5py
import numpy as np


def load(path, only=None):
    """Every dataset and root attribute of a file, as numpy values (only the
    root attributes named in only, when given)."""
    data, attrs = {}, {}
    with h5py.File(path, "r") as f:
        for k in f.attrs.keys():
            if only is None or k in only:
                attrs[k] = f.attrs[k]
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data[name] = obj[()]
            if only is None:
                for k, v in obj.attrs.items():
                    attrs[name + "@" + k] = v
        f.visititems(visit)
    return data, attrs


def save(path, data, attrs, drop=(), override=None):
    """Write data/attrs with h5py (a foreign writer), applying changes."""
    override = override or {}
    with h5py.File(path, "w") as f:
        on_data = []  # attributes of datasets (units, description, ...): set once those exist
        for k, v in attrs.items():
            if k in drop:
                continue
            if "@" in k:
                obj, a = k.split("@", 1)
                if obj in data:
                    on_data.append((obj, a, v))
                    continue
                grp = f.require_group(obj)
                grp.attrs[a] = v
            else:
                f.attrs[k] = v
        for k, v in data.items():
            if k in drop:
                continue
            v = override.get(k, v)
            if callable(v):
                v(f, k)
            else:
                f[k] = v
        for obj, a, v in on_data:
            if obj in f and isinstance(f[obj], h5py.Dataset):
                f[obj].attrs[a] = v
        for k, v in override.items():
            if k not in data and k.startswith("attr:"):
                f.attrs[k[5:]] = v


def same_content(a, b):
    da, aa = a
    db, ab = b
    if set(da) != set(db):
        return False
    for k in da:
        if not np.array_equal(np.asarray(da[k]), np.asarray(db[k])):
            return False
    for k in ("schema", "schema_version"):
        if (k in aa) != (k in ab) or (k in aa and np.asarray(aa[k]).tolist() != np.asarray(ab[k]).tolist()):
            return False
    return True


def classify(base, path):
    """'benign' if HDF5 reads the same datasets and schema from path, else
    'refuse'. Runs in a forked child: the HDF5 library itself can crash on a
    damaged file."""
    pid = os.fork()
    if pid == 0:
        try:
            code = 0 if same_content(base, load(path, only=("schema", "schema_version"))) else 1
        except Exception:
            code = 2
        os._exit(code)
    _, status = os.waitpid(pid, 0)
    return "benign" if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0 else "refuse"


def main():
    args = sys.argv[1:]
    seed, schema = 1, "epivae-tissue"
    if "--seed" in args:
        i = args.index("--seed"); seed = int(args[i + 1]); del args[i:i + 2]
    if "--schema" in args:
        i = args.index("--schema"); schema = args[i + 1]; del args[i:i + 2]
    src, out = args
    os.makedirs(out, exist_ok=True)
    rng = random.Random(seed)
    raw = open(src, "rb").read()
    base = load(src)
    data, attrs = base
    entries = []

    def name(cat):
        return os.path.join(out, "%04d-%s.h5" % (len(entries), cat))

    def add_bytes(cat, b, expect="refuse"):
        p = name(cat)
        open(p, "wb").write(b)
        entries.append((p, cat, expect))

    def add_h5(cat, **kw):
        p = name(cat)
        save(p, data, attrs, **kw)
        entries.append((p, cat, "refuse"))

    # Truncations at many lengths (including 0 bytes).
    for n in sorted(set([0, 1, 7, 8, 512] + [rng.randrange(1, len(raw)) for _ in range(200)])):
        add_bytes("truncated", raw[:n])
    # Random bytes, and random bytes behind a real HDF5 signature.
    for _ in range(40):
        add_bytes("random", bytes(rng.randrange(256) for _ in range(rng.randrange(1, 4096))))
    for _ in range(20):
        add_bytes("random-signature", raw[:8] + bytes(rng.randrange(256) for _ in range(rng.randrange(8, 4096))))
    # Bit flips anywhere: classified by what HDF5 (through h5py) then reads.
    for _ in range(450):
        b = bytearray(raw)
        pos = rng.randrange(len(b))
        b[pos] ^= 1 << rng.randrange(8)
        tmp = name("bitflip")
        open(tmp, "wb").write(bytes(b))
        entries.append((tmp, "bitflip", classify(base, tmp)))

    if schema == "epivae-tissue":
        tissue_cases(rng, data, attrs, add_h5)

    with open(os.path.join(out, "manifest.tsv"), "w") as m:
        for p, c, e in entries:
            m.write("%s\t%s\t%s\n" % (p, c, e))
    n_ref = sum(e == "refuse" for _, _, e in entries)
    print("%d inputs (%d must be refused, %d benign bit flips)" % (len(entries), n_ref, len(entries) - n_ref))


def tissue_cases(rng, data, attrs, add_h5):
    pos = data["vertices/position"]
    off = data["cells/offset"]
    vx = data["cells/vertex"]
    nv, nc = len(pos), len(off) - 1
    # Schema.
    add_h5("schema-missing", drop=("schema",))
    add_h5("schema-version-missing", drop=("schema_version",))
    for s in ["epivae-sweep", "epivae-analysis", "", "EPIVAE-TISSUE", "epivae-tissue "]:
        add_h5("schema-wrong", override={"attr:schema": s})
    add_h5("schema-typed", override={"attr:schema": 7})
    for v in [0, -1, 99999]:
        add_h5("schema-version", override={"attr:schema_version": v})
    # Missing datasets.
    for k in ["box", "vertices/position", "cells/offset", "cells/vertex"]:
        add_h5("missing-" + k.replace("/", "-"), drop=(k,))
    # Wrong ranks, shapes and types.
    bad_shapes = {
        "box": [np.ones((2, 2)), np.ones(3), np.ones(1), np.array(2.0), np.array([b"a", b"b"])],
        "vertices/position": [pos.ravel(), np.ones((nv, 3)), pos[:, :1], pos[: nv // 2], pos.astype("S8"),
                              np.ones((nv, 2, 1))],
        "cells/offset": [off.astype(float) + 0.5, off.reshape(1, -1), off[:-1], off[:1], off.astype("S4")],
        "cells/vertex": [vx.astype(float) + 0.25, vx.reshape(1, -1), vx[:-1], np.concatenate([vx, vx[:3]]),
                         vx.astype("S4")],
    }
    for k, vals in bad_shapes.items():
        for v in vals:
            add_h5("shape-" + k.replace("/", "-"), override={k: v})
    # Out-of-range and negative vertex indices.
    for _ in range(60):
        w = vx.copy()
        i = rng.randrange(len(w))
        w[i] = rng.choice([nv, nv + rng.randrange(1, 1000), -1, -rng.randrange(2, 1000), 2**31 - 1, -2**31])
        add_h5("index-range", override={"cells/vertex": w})
    # Bad offsets.
    for _ in range(40):
        o = off.copy()
        kind = rng.randrange(5)
        if kind == 0: o[0] = rng.choice([1, -1, 3])
        elif kind == 1:
            i = rng.randrange(1, nc); o[i] = o[i - 1] + rng.choice([0, 1, 2])  # a cell with < 3 sides
        elif kind == 2:
            i = rng.randrange(1, nc); o[i], o[i + 1] = o[i + 1], o[i]      # non-monotone
        elif kind == 3: o[-1] = o[-1] + rng.choice([-1, 1, 5])
        else:
            i = rng.randrange(1, nc); o[i] = o[i] + rng.choice([-1, 1])     # unequal split
        add_h5("offset", override={"cells/offset": o})
    # Clockwise cells.
    for _ in range(50):
        w = vx.copy()
        c = rng.randrange(nc)
        w[off[c]:off[c + 1]] = w[off[c]:off[c + 1]][::-1]
        add_h5("clockwise", override={"cells/vertex": w})
    # Edges in one cell only / polygons that do not close onto their neighbours.
    for _ in range(80):
        w = vx.copy()
        c = rng.randrange(nc)
        j = rng.randrange(off[c], off[c + 1])
        choices = [v for v in range(nv) if v not in set(w[off[c]:off[c + 1]])]
        w[j] = rng.choice(choices)
        add_h5("one-sided-edge", override={"cells/vertex": w})
    for _ in range(30):  # drop a vertex from a cell (cell no longer closes onto its neighbours)
        c = rng.randrange(nc)
        j = rng.randrange(off[c], off[c + 1])
        w = np.delete(vx, j)
        o = off.copy(); o[c + 1:] -= 1
        add_h5("unclosed", override={"cells/vertex": w, "cells/offset": o})
    for _ in range(20):  # a vertex repeated inside a cell
        w = vx.copy(); c = rng.randrange(nc)
        w[off[c] + 1] = w[off[c]]
        add_h5("repeated-vertex", override={"cells/vertex": w})
    # NaN and infinite coordinates; zero or negative box.
    for _ in range(60):
        p = pos.copy()
        p[rng.randrange(nv), rng.randrange(2)] = rng.choice([np.nan, np.inf, -np.inf])
        add_h5("nonfinite", override={"vertices/position": p})
    for b in [(0, 1), (1, 0), (-1, 1), (1, -1), (0, 0), (np.nan, 1), (1, np.inf), (-8, -8), (1e-300, 1), (1e300, 1)]:
        add_h5("box", override={"box": np.array(b, dtype=float)})
    # Absurd sizes: headers claiming huge extents (no storage allocated).
    def huge(shape, dtype):
        def make(f, k):
            f.create_dataset(k, shape=shape, dtype=dtype, chunks=tuple(min(s, 1024) for s in shape))
        return make
    for k, shape, dt in [("cells/offset", (2**40,), "i8"), ("cells/vertex", (2**40,), "i4"),
                         ("vertices/position", (2**40, 2), "f8"), ("cells/offset", (2**28,), "i8"),
                         ("vertices/position", (2**31, 2), "f8"), ("box", (2**33,), "f8")]:
        add_h5("absurd-size", override={k: huge(shape, dt)})


if __name__ == "__main__":
    main()
