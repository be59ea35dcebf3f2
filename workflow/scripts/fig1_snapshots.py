#!/usr/bin/python3
"""Fig. 1 / Fig. 2(a,b): 3D snapshots of the columnar -> cuboidal -> squamous transition (3D VAE
xi sweeps), ordered (top row) and disordered (bottom row) tissue. About `fraction` of the cells
(the patch nearest the box centre) are drawn as prisms, in renormalized units (lengths divided by
sqrt(A), A the in-plane area per cell, so the patch keeps its size and the height is 1/xi); the
scale bar is the absolute unit length V0^(1/3), i.e. A^(-1/2) in these units."""
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import common as C

sp = C.spec()
rows = sp["rows"]
xis = sp["xi"]
fig = C.plt.figure(figsize=(3.6 * len(xis), 3.0 * len(rows)))


def patch(polys, box, frac):
    cen = np.array([p.mean(axis=0) for p in polys]) % box
    d = cen - box / 2
    d -= box * np.round(d / box)
    r = np.hypot(d[:, 0], d[:, 1])
    k = max(1, int(round(frac * len(polys))))
    return np.argsort(r)[:k]


for i, row in enumerate(rows):
    sw = C.read_sweep(row["sweep"])
    st = C.steps(row["analysis"])
    cells = sw.input.cells
    sides = np.array([len(c) for c in cells])
    nc = len(cells)
    first = None
    for j, x in enumerate(xis):
        r = int(np.argmin(np.abs(sw["xi"] - x)))
        box = sw["box"][r]
        A = box[0] * box[1] / nc
        s = 1 / np.sqrt(A)
        polys = C.cell_polygons(sw["position"][r], cells, box)
        if first is None:
            sel = patch(polys, box, sp["fraction"])
            first = sel
        sel = first
        # shift the patch's centre to the origin (periodic copies keep cells contiguous)
        cen = np.array([polys[c].mean(axis=0) for c in sel])
        ref = cen[0]
        H = sw["height"][r] * s
        faces, cols = [], []
        for c, cc in zip(sel, cen):
            dc = cc - ref
            shift = -box * np.round(dc / box)
            p = (polys[c] + shift - ref) * s
            col = C.side_color(sides[c]) if sides[c] != 6 else "#c6dbef"
            bot = [(x_, y_, 0.0) for x_, y_ in p]
            top = [(x_, y_, H) for x_, y_ in p]
            faces += [bot, top]
            cols += [col, col]
            for k in range(len(p)):
                k2 = (k + 1) % len(p)
                faces.append([bot[k], bot[k2], top[k2], top[k]])
                cols.append(col)
        ax = fig.add_subplot(len(rows), len(xis), i * len(xis) + j + 1, projection="3d")
        ax.add_collection3d(Poly3DCollection(faces, facecolors=cols, edgecolors="0.2", linewidths=0.4,
                                             alpha=0.9))
        allp = np.array([v for f in faces for v in f])
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        lo[2], hi[2] = 0, max(H, 1e-3)
        span = hi - lo
        # scale bar: the absolute unit length V0^(1/3) = s in renormalized units, along x, in front
        y0 = lo[1] - 0.12 * span[1]
        lo[1] = y0 - 0.08 * span[1]
        span = hi - lo
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(0, hi[2])
        ax.set_box_aspect(span, zoom=1.2)
        ax.view_init(elev=28, azim=-60)
        ax.set_axis_off()
        ax.plot([lo[0], lo[0] + s], [y0, y0], [0, 0], color="k", lw=2.5)
        ax.text(lo[0] + s / 2, y0 - 0.04 * span[1], 0, r"$V_0^{1/3}$", fontsize=8, ha="center", va="top")
        rr = np.argmin(np.abs(st["xi"] - sw["xi"][r]))
        comp = st["compatible"][rr] > 0
        ax.set_title(f"{row['label']} ({row['name']}), S0 = {row['S0']:g}\n"
                     f"ξ = {sw['xi'][r]:.2f}, ⟨p⟩ = {sw['mean_p'][r]:.3f}, "
                     f"{'compatible (floppy)' if comp else 'incompatible (rigid)'}", fontsize=8)
fig.suptitle(f"Columnar → cuboidal → squamous, γ = {sp['gamma']:g}, 3D VAE "
             f"(~{100 * sp['fraction']:.0f}% of cells shown, lengths in units of √A)", fontsize=10)
fig.tight_layout(rect=(0, 0.01, 1, 0.96))
C.config_note(fig, sp)
C.save(fig, sp["out"])
