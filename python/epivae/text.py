"""A plain-text tissue: a vertex list and one vertex list per cell (format in docs/python.md).

    # comment lines and blank lines are ignored
    box LX LY
    height H                 (optional: a 3D state's prism height)
    vertices NV
    X Y                      (NV lines)
    cells NC
    I J K ...                (NC lines: a cell's vertex indices, 0-based, in order round it)

Cells may go round either way: they are oriented counter-clockwise on reading.
"""
import numpy as np

from .topology import FormatError, orient_ccw


def read_text(path):
    """Read the text format; returns dict(box, positions, cells, height) for write_tissue."""
    try:
        with open(path, encoding="utf-8") as fh:
            raw = fh.readlines()
    except (OSError, UnicodeDecodeError) as e:
        raise FormatError("%s: cannot read: %s" % (path, getattr(e, "strerror", None) or e)) from None
    lines = []
    for i, s in enumerate(raw, 1):
        s = s.split("#", 1)[0].split()
        if s:
            lines.append((i, s))
    it = iter(lines)
    box = height = None
    pos = cells = None

    def bad(i, msg):
        return FormatError("%s: line %d: %s" % (path, i, msg))

    def numbers(i, words, conv, n, what):
        if len(words) != n:
            raise bad(i, "%s: expected %d numbers, got %d" % (what, n, len(words)))
        try:
            return [conv(w) for w in words]
        except ValueError:
            raise bad(i, "%s: not a number in %r" % (what, " ".join(words))) from None

    for i, w in it:
        key = w[0].lower()
        if key == "box":
            box = numbers(i, w[1:], float, 2, "box")
        elif key == "height":
            height = numbers(i, w[1:], float, 1, "height")[0]
        elif key in ("vertices", "cells"):
            n = numbers(i, w[1:], int, 1, key)[0]
            if n <= 0:
                raise bad(i, "%s count must be positive" % key)
            rows = []
            for _ in range(n):
                try:
                    j, ws = next(it)
                except StopIteration:
                    raise FormatError("%s: the file ends after %d of %d %s" % (path, len(rows), n, key)) from None
                if key == "vertices":
                    rows.append(numbers(j, ws, float, 2, "vertex %d" % len(rows)))
                else:
                    rows.append(np.array(numbers(j, ws, int, len(ws), "cell %d" % len(rows))))
            if key == "vertices":
                pos = np.array(rows)
            else:
                cells = rows
        else:
            raise bad(i, "unknown keyword %r (box, height, vertices, cells)" % w[0])
    for what, v in (("box", box), ("vertices", pos), ("cells", cells)):
        if v is None:
            raise FormatError("%s: no '%s' section" % (path, what))
    box = np.array(box)
    if not np.all(np.isfinite(box)) or np.any(box <= 0):
        raise FormatError("%s: box must be two positive lengths" % path)
    if not np.all(np.isfinite(pos)):
        raise FormatError("%s: non-finite vertex coordinates" % path)
    nv = len(pos)
    for k, c in enumerate(cells):
        if c.size and (c.min() < 0 or c.max() >= nv):
            raise FormatError("%s: cell %d has a vertex index out of range [0, %d)" % (path, k, nv))
        if len(c) < 3:
            raise FormatError("%s: cell %d has %d vertices (at least 3)" % (path, k, len(c)))
    return {"box": box, "positions": pos, "cells": orient_ccw(box, pos, cells), "height": height}


def write_text(path, box, positions, cells, height=None):
    """Write a tissue in the text format (the inverse of read_text)."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("box %.17g %.17g\n" % tuple(box))
        if height is not None:
            fh.write("height %.17g\n" % height)
        fh.write("vertices %d\n" % len(positions))
        for x, y in positions:
            fh.write("%.17g %.17g\n" % (x, y))
        fh.write("cells %d\n" % len(cells))
        for c in cells:
            fh.write(" ".join(str(int(v)) for v in c) + "\n")
