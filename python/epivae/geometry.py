"""Plane geometry of periodic tissues: cells made contiguous across the box, areas, perimeters."""
import numpy as np


def unwrap(poly, box):
    """Vertex coordinates [n, 2] of one cell made contiguous by the minimum image (around vertex 0)."""
    d = poly - poly[0]
    d -= box * np.round(d / box)
    return poly[0] + d


def cell_polygons(pos, cells, box):
    """Each cell's vertices [n, 2], unwrapped (the list of `unwrap(pos[c], box)`)."""
    box = np.asarray(box, float)
    return [unwrap(pos[c], box) for c in cells]


def polygon_area_perimeter(poly):
    """Signed area (positive counter-clockwise), perimeter and centroid of one contiguous polygon."""
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    a = 0.5 * cross.sum()
    per = np.hypot(xn - x, yn - y).sum()
    if a != 0:
        c = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6 * a)
    else:
        c = poly.mean(axis=0)
    return a, per, c
