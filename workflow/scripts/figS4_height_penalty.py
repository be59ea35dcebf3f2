#!/usr/bin/python3
"""Fig. S4: energy per cell against xi with the cell-height penalty kh (h - h0)^2 (3D VAE xi sweeps
of the hexagonal lattice, perturbed), beside the same sweep of the unperturbed lattice, which
stays all regular hexagons (dashed: the all-regular-hexagon energy)."""
import numpy as np

import common as C

sp = C.spec()
pn = sp["panels"]
fig, axes = C.plt.subplots(1, len(pn), figsize=(3.8 * len(pn), 3.5), squeeze=False)
for ax, p, let in zip(axes[0], pn, "abcdef"):
    s = C.steps(p["sim"])
    r = C.steps(p["regular"])
    ok = s["converged"] > 0
    ax.plot(r["xi"], r["energy_cell"], "k--", lw=1.3, label="all regular hexagons", zorder=3)
    ax.plot(s["xi"][ok], s["energy_cell"][ok], "o", color="#ff7f0e", ms=3, label="simulation")
    comp = ok & (s["compatible"] > 0)
    if comp.any():
        x = s["xi"][comp]
        ax.axvspan(x.min(), x.max(), color="#1f77b4", alpha=0.08, lw=0, label="compatible")
    if p["kh"] > 0:
        xi0 = p["h0"] ** -1.5
        ax.axvline(xi0, color="0.5", ls=":", lw=0.8)
        ax.text(xi0, 0.97, f" h = h0 (ξ = {xi0:.2f})", fontsize=7, va="top", color="0.35",
                transform=ax.get_xaxis_transform())
    e = s["energy_cell"][ok]
    lo, hi = np.nanmin(e), np.nanpercentile(e, 50)
    ax.set_ylim(lo - 0.15 * (hi - lo) - 1e-3, hi + 0.4 * (hi - lo) + 1e-3)
    ax.set_xlabel("ξ")
    ax.set_ylabel("W / N")
    ttl = f"({let}) kh = {p['kh']:g}, h0 = {p['h0']:g}" if p["kh"] > 0 else f"({let}) kh = 0 (no height penalty)"
    ax.set_title(ttl, fontsize=9)
axes[0][len(pn) // 2].legend(fontsize=7, loc="upper center")
fig.suptitle(f"Energy with a cell-height penalty, hexagonal lattice, S0 = {sp['S0']:g}, γ = {sp['gamma']:g}",
             fontsize=10)
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
