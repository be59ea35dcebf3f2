"""Cell polygons on the periodic rectangle: minimum-image geometry, orientation and checks."""
import numpy as np

MAX_SIDES = 32


class FormatError(ValueError):
    """A file or a tissue that does not meet the epivae contract; the message says what."""


def min_image(d, box):
    return d - box * np.round(d / box)


def unwrapped(box, pos, cell):
    """The cell's vertices unwrapped around its first one (minimum-image edges)."""
    p = pos[cell]
    d = min_image(np.diff(p, axis=0), box)
    return np.vstack([p[:1], p[:1] + np.cumsum(d, axis=0)])


def signed_area(box, pos, cell):
    q = unwrapped(box, pos, cell)
    x, y = q[:, 0], q[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def orient_ccw(box, pos, cells):
    """Each cell reversed where its signed area is negative."""
    return [c if signed_area(box, pos, c) > 0 else c[::-1].copy() for c in cells]


def check_cells(box, pos, cells):
    """The checks the C reader makes (docs/FORMAT.md, "On reading"); FormatError on the first failure."""
    nv = len(pos)
    if not cells:
        raise FormatError("no cells")
    edges = {}
    for k, c in enumerate(cells):
        n = len(c)
        if n < 3 or n > MAX_SIDES:
            raise FormatError("cell %d has %d sides (allowed 3..%d)" % (k, n, MAX_SIDES))
        if c.min() < 0 or c.max() >= nv:
            raise FormatError("cell %d has a vertex index out of range [0, %d)" % (k, nv))
        if len(set(c.tolist())) != n:
            raise FormatError("cell %d repeats a vertex" % k)
        for a, b in zip(c.tolist(), np.roll(c, -1).tolist()):
            if (a, b) in edges:
                raise FormatError("edge %d->%d is in cells %d and %d with the same orientation"
                                  % (a, b, edges[(a, b)], k))
            edges[(a, b)] = k
    for (a, b), k in edges.items():
        if (b, a) not in edges:
            raise FormatError("edge %d-%d of cell %d has no neighbour on its other side" % (a, b, k))
    ne = len(edges) // 2
    if nv - ne + len(cells) != 0:
        raise FormatError("V - E + F = %d - %d + %d = %d, expected 0 (a tiling of the torus)"
                          % (nv, ne, len(cells), nv - ne + len(cells)))
    area = np.array([signed_area(box, pos, c) for c in cells])
    bad = np.flatnonzero(area <= 0)
    if bad.size:
        raise FormatError("cell %d is not counter-clockwise (area %.6g)" % (bad[0], area[bad[0]]))
    total = box[0] * box[1]
    if abs(area.sum() - total) > 1e-6 * total:
        raise FormatError("cell areas sum to %.10g, the box area is %.10g" % (area.sum(), total))


def cycles_from_half_edges(srce, trgt, face):
    """Cells as vertex cycles from half-edges (srce -> trgt, one face each)."""
    out = {}
    by_face = {}
    for s, t, f in zip(srce.tolist(), trgt.tolist(), face.tolist()):
        by_face.setdefault(f, {})
        if s in by_face[f]:
            raise FormatError("face %s has two edges leaving vertex %s" % (f, s))
        by_face[f][s] = t
    for f, nxt in by_face.items():
        start = next(iter(nxt))
        cyc = [start]
        v = nxt[start]
        while v != start:
            if v not in nxt or len(cyc) > len(nxt):
                raise FormatError("the edges of face %s do not form one closed loop" % f)
            cyc.append(v)
            v = nxt[v]
        if len(cyc) != len(nxt):
            raise FormatError("the edges of face %s form more than one loop" % f)
        out[f] = cyc
    return out
