"""Drawing tissues and sweeps with matplotlib (optional: Debian python3-matplotlib).

    import matplotlib.pyplot as plt, epivae, epivae.plot
    fig, (a, b) = plt.subplots(1, 2)
    epivae.plot.tissue(a, epivae.read_tissue("t.h5"), color="num_sides")   # or "area", "perimeter", ...
    epivae.plot.sweep(b, epivae.read_sweep("s.h5"), y="mean_p")           # critical, capped states marked

The workflow's figure scripts draw with these (workflow/scripts/common.py).
"""
import numpy as np

from .geometry import cell_polygons

# sidedness colours (Fig. S1, the snapshots); hexagons light grey, quadrilaterals red
SIDE_COLORS = {3: "#000000", 4: "#d62728", 5: "#1f77b4", 6: "#e8e8e8", 7: "#2ca02c", 8: "#9467bd",
               9: "#8c564b", 10: "#e377c2"}
QUAD_EDGE = "#d62728"


def side_color(n):
    return SIDE_COLORS.get(int(n), "#7f7f7f")


def periodic_images(polys, box):
    """(polygon, cell index) for every cell and each of its periodic images that reaches into the
    box, so that the box is filled."""
    out = []
    for k, p in enumerate(polys):
        for sx in (-1, 0, 1):
            for sy in (-1, 0, 1):
                q = p + np.array([sx * box[0], sy * box[1]])
                if q[:, 0].max() < 0 or q[:, 0].min() > box[0] or q[:, 1].max() < 0 or q[:, 1].min() > box[1]:
                    continue
                out.append((q, k))
    return out


def tissue(ax, t, color="num_sides", cmap="viridis", edgecolor="0.25", linewidth=0.4, quads=True,
           colorbar=False):
    """Draw tissue t into ax, the box filled with the cells and their periodic images.

    color: "num_sides" (sidedness colours, SIDE_COLORS), a column of t.face_df ("area",
    "perimeter", ...), "shape" (perimeter / sqrt(area)), or an array of one value a cell (drawn
    through cmap). quads: outline the quadrilaterals in red. Returns the PolyCollection."""
    from matplotlib.collections import PolyCollection

    box = np.asarray(t.box, float)
    polys = cell_polygons(t.positions, t.cells, box)
    sides = np.array([len(c) for c in t.cells])
    imgs = periodic_images(polys, box)
    verts = [q for q, _ in imgs]
    owner = np.array([k for _, k in imgs], dtype=int)
    if isinstance(color, str) and color == "num_sides":
        cols = [side_color(sides[k]) for k in owner]
        lws = [1.6 if quads and sides[k] == 4 else linewidth for k in owner]
        ecs = [QUAD_EDGE if quads and sides[k] == 4 else edgecolor for k in owner]
        pc = PolyCollection(verts, facecolors=cols, edgecolors=ecs, linewidths=lws)
    else:
        if isinstance(color, str):
            from .tables import face_arrays
            _, area, per, _ = face_arrays(t)
            values = {"area": area, "perimeter": per, "shape": per / np.sqrt(area)}.get(color)
            if values is None:
                values = t.face_df[color].to_numpy()
        else:
            values = np.asarray(color, float)
        if len(values) != len(t.cells):
            raise ValueError("color: one value a cell (%d), got %d" % (len(t.cells), len(values)))
        pc = PolyCollection(verts, array=np.asarray(values)[owner], cmap=cmap, edgecolors=edgecolor,
                            linewidths=linewidth)
    ax.add_collection(pc)
    if quads:
        q4 = [v for v, k in zip(verts, owner) if sides[k] == 4]
        if q4:
            ax.add_collection(PolyCollection(q4, facecolors="none", edgecolors=QUAD_EDGE, linewidths=1.8))
    ax.set_xlim(0, box[0])
    ax.set_ylim(0, box[1])
    ax.set_aspect("equal")
    if colorbar and not (isinstance(color, str) and color == "num_sides"):
        ax.figure.colorbar(pc, ax=ax, label=color if isinstance(color, str) else None)
    return pc


STATUS_MARKS = {"critical": "+", "capped": "x"}


def _status_names(s, n):
    """The status name of each state: a Sweep's codes, or the standard ones for a table."""
    codes = getattr(s, "status_codes", None) or {0: "converged", 1: "converged with collapsed sides",
                                                 2: "critical", 3: "capped"}
    if "status" in s:
        return np.array([codes.get(int(c), str(int(c))) for c in np.asarray(s["status"])], dtype=object)
    conv = np.asarray(s["converged"]) > 0 if "converged" in s else np.ones(n, bool)
    return np.where(conv, "converged", "capped").astype(object)


def sweep(ax, s, y="mean_p", x=None, color=None, label=None, fmt="o-", ms=2.5, lw=0.8, marks=None,
          mark_labels=True):
    """Draw y against the control of sweep s into ax: the converged states as `fmt`, the critical
    and capped states (status 2, 3) as the markers of `marks` ({"critical": "+", "capped": "x"}
    by default; states sharing a marker are drawn together), in the same colour.

    s: an epivae.Sweep or a table of its states (an epivae-analysis 'steps' table, a DataFrame of
    sweep.to_frame()); x: a column (default the sweep's control: "control"). The states are drawn
    in the order of x. Returns the line of the converged states."""
    marks = STATUS_MARKS if marks is None else marks
    xs = np.asarray(s[x or "control"], float)
    ys = np.asarray(s[y], float)
    names = _status_names(s, len(xs))
    o = np.argsort(xs, kind="stable")
    xs, ys, names = xs[o], ys[o], names[o]
    stopped = np.isin(names, list(marks))
    line, = ax.plot(xs[~stopped], ys[~stopped], fmt, ms=ms, lw=lw, color=color, label=label)
    color = line.get_color()
    for m in dict.fromkeys(marks.values()):
        sel = np.isin(names, [k for k, v in marks.items() if v == m])
        if sel.any():
            lab = "/".join(k for k, v in marks.items() if v == m and (names == k).any()) if mark_labels else None
            ax.plot(xs[sel], ys[sel], m, color=color, ms=5, label=lab)
    return line
