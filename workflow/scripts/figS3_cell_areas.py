#!/usr/bin/python3
"""Fig. S3: in-plane cell-area distributions of a compatible and an incompatible 3D VAE state
(finite kV) at one xi: the states' /sweep/cell_area, on common bins, and their epivae-analyze
summaries (compatibility, area moments). The dashed line is A = xi^(2/3), the in-plane area of a
cell of unit volume at this xi."""
import numpy as np

import common as C

sp = C.spec()
st = sp["states"]
areas = [C.read_sweep(s["sweep"])["cell_area"][-1] for s in st]
lo = min(a.min() for a in areas)
hi = max(a.max() for a in areas)
pad = 0.05 * (hi - lo) + 1e-6
bins = np.linspace(lo - pad, hi + pad, 61)
fig, axes = C.plt.subplots(1, len(st), figsize=(4.3 * len(st), 3.5), squeeze=False, sharex=True)
A0 = sp["xi"] ** (2 / 3)
for ax, s, ar, let in zip(axes[0], st, areas, "abcd"):
    a = C.analysis(s["analysis"])
    sw = C.steps(s["analysis"])
    comp = bool(sw["compatible"][-1] > 0)
    ax.hist(ar, bins=bins, density=False, color="#1f77b4" if comp else "#d62728", edgecolor="0.2", lw=0.4)
    ax.axvline(A0, color="k", ls="--", lw=0.8, label=f"ξ^(2/3) = {A0:.4f}")
    ax.set_xlabel("in-plane cell area A_k")
    ax.set_ylabel("number of cells")
    ax.set_title(f"({let}) S0 = {s['S0']:g}: {'compatible' if comp else 'incompatible'} "
                 f"(|⟨p⟩ − p0| = {sw['dev_mean'][-1]:.1e})\n"
                 f"⟨A⟩ = {a['step_area_mean']:.5f}, sd = {a['step_area_sd']:.1e}", fontsize=8)
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.legend(fontsize=7, loc="upper left")
    ax.yaxis.set_major_locator(C.matplotlib.ticker.MaxNLocator(integer=True))
fig.suptitle(f"In-plane cell areas, {sp['tissue_name']} ({len(areas[0])} cells), ξ = {sp['xi']:g}, "
             f"3D VAE, kV = {sp.get('kV', 100):g}", fontsize=10)
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
