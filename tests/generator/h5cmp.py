#!/usr/bin/python3
"""h5cmp.py A B [--ignore-attr NAME ...]: exit 0 if every dataset and every
attribute of HDF5 files A and B are equal (values, shapes, dtypes), 1 if not
(the first differences are printed). NaN equals NaN."""
import sys

import h5py
import numpy as np


def collect(f):
    out = {}

    def visit(name, obj):
        out[name] = obj

    f.visititems(visit)
    return out


def equal(x, y):
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape or x.dtype != y.dtype:
        return False
    if x.dtype.kind == "f":
        return bool(np.array_equal(x, y, equal_nan=True))
    return bool(np.array_equal(x, y))


def main():
    args = sys.argv[1:]
    ignore = set()
    while "--ignore-attr" in args:
        i = args.index("--ignore-attr")
        ignore.add(args[i + 1])
        del args[i : i + 2]
    a, b = h5py.File(args[0], "r"), h5py.File(args[1], "r")
    diffs = []
    oa, ob = collect(a), collect(b)
    if set(oa) != set(ob):
        diffs.append("objects differ: %s" % sorted(set(oa) ^ set(ob)))
    for name in sorted(set(oa) & set(ob)):
        if isinstance(oa[name], h5py.Dataset) and not equal(oa[name][()], ob[name][()]):
            diffs.append("dataset %s differs" % name)
    for loc_a, loc_b, where in [(a, b, "/")] + [(oa[n], ob[n], n) for n in sorted(set(oa) & set(ob))]:
        ka, kb = set(loc_a.attrs) - ignore, set(loc_b.attrs) - ignore
        if ka != kb:
            diffs.append("attributes of %s differ: %s" % (where, sorted(ka ^ kb)))
        for k in sorted(ka & kb):
            va, vb = loc_a.attrs[k], loc_b.attrs[k]
            if isinstance(va, (bytes, str)) or isinstance(vb, (bytes, str)):
                if va != vb:
                    diffs.append("attribute %s:%s differs" % (where, k))
            elif not equal(va, vb):
                diffs.append("attribute %s:%s differs: %r vs %r" % (where, k, va, vb))
    for d in diffs[:10]:
        print(d, file=sys.stderr)
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
