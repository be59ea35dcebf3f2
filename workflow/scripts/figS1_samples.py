#!/usr/bin/python3
"""Fig. S1: disordered samples (cells coloured by sidedness, quadrilaterals highlighted) and their
sidedness distributions P(n). Reads the tissues and their epivae-analyze outputs."""
import numpy as np
from matplotlib.patches import Patch

import common as C

sp = C.spec()
levels = sp["levels"]
n = max(len(levels), 1)
fig, axes = C.plt.subplots(2, n, figsize=(3.3 * n, 6.4), gridspec_kw={"height_ratios": [1.25, 1]},
                           squeeze=False)
letters = "abcdefghi"
for i, lv in enumerate(levels):
    tissue = C.read_tissue(lv["tissue"])
    cells = tissue.cells
    sides = np.array([len(c) for c in cells])
    a = C.analysis(lv["analysis"])
    ax = axes[0, i]
    # every cell and its periodic images near the box, so the square is filled; quadrilaterals outlined
    C.epivae.plot.tissue(ax, tissue, color="num_sides")
    ax.set_xticks([])
    ax.set_yticks([])
    nq = int((sides == 4).sum())
    ax.set_title(f"({letters[i]}) {lv['name']}: d = {a['d']:.3f}\n"
                 f"{int(a['nc'])} cells, {nq} quadrilateral{'s' if nq != 1 else ''}", fontsize=9)
    # P(n)
    t = C.table(lv["analysis"], "files/000/sidedness")
    ax = axes[1, i]
    ns, P = t["n"].astype(int), np.nan_to_num(t["P"])
    ax.bar(ns, P, color=[C.side_color(k) for k in ns], edgecolor="0.2", width=0.8)
    for k, p in zip(ns, P):
        if p > 0:
            ax.text(k, p + 0.015, f"{p:.3f}", ha="center", fontsize=7)
    ax.set_xlabel("polygon sidedness n")
    ax.set_ylabel("P(n)")
    ax.set_xticks(range(3, 10))
    ax.set_xlim(2.5, 9.5)
    ax.set_ylim(0, 1.05)
    ax.set_title(f"({letters[n + i]}) ⟨n⟩ = {a['mean_n']:.3f}, μ2 = {a['mu2']:.3f}", fontsize=9)

handles = [Patch(facecolor=C.side_color(k), edgecolor="0.25", label=f"{k}-gon") for k in range(4, 10)]
fig.legend(handles=handles, loc="upper center", ncol=6, fontsize=8, frameon=False, bbox_to_anchor=(0.5, 1.0))
fig.tight_layout(rect=(0, 0.01, 1, 0.96))
C.config_note(fig, sp)
C.save(fig, sp["out"])
