#!/usr/bin/python3
"""Fig. 2(c): <p> against xi in the disordered tissue for several S0 at lateral tension gamma
(projected xi sweeps), with p0(xi) (Eq. 5, dashed grey) and q_min (red; both measured q_min and
q* come from the tissue's p0 sweep)."""
import numpy as np

import common as C

sp = C.spec()
sw = sp["sweeps"]
g = sp["gamma"]
a0 = C.analysis(sp["p0"])
qmin, qstar = a0.get("q_min"), a0.get("q_star")
fig, axes = C.plt.subplots(1, max(len(sw), 1), figsize=(3.6 * max(len(sw), 1), 3.4), sharey=True, squeeze=False)
for ax, s in zip(axes[0], sw):
    st = C.steps(s["analysis"])
    a = C.analysis(s["analysis"])
    ok = st["converged"] > 0
    comp = ok & (st["compatible"] > 0)
    xx = np.geomspace(st["xi"].min(), st["xi"].max(), 400)
    ax.plot(xx, C.p0_of_xi(xx, s["S0"], g), "--", color="0.55", lw=1.2, label="p0(ξ), Eq. 5")
    if C.finite(qmin):
        ax.axhline(qmin, color="red", lw=1.4, label=f"q_min = {qmin:.3f}")
    if C.finite(qstar):
        ax.axhline(qstar, color="red", lw=0.8, ls=":", label=f"q* = {qstar:.3f}")
    ax.plot(st["xi"][ok & ~comp], st["mean_p"][ok & ~comp], "o", ms=3.5, mfc="white", mec="k",
            label="⟨p⟩, incompatible")
    ax.plot(st["xi"][comp], st["mean_p"][comp], "o", ms=3.5, color="k", label="⟨p⟩, compatible")
    if (~ok).any():
        ax.plot(st["xi"][~ok], st["mean_p"][~ok], "x", color="m", ms=5, label="not converged")
    C.log_xi_axis(ax)
    ax.set_ylim(3.55, 4.05)
    ax.set_xlabel("ξ")
    ttl = f"S0 = {s['S0']:g}"
    if int(a.get("n_windows", 0)) > 0:
        ttl += f": floppy for {a['xi_minus']:.3g} ≤ ξ ≤ {a['xi_plus']:.3g}"
    else:
        ttl += ": rigid at every ξ"
    ax.set_title(ttl, fontsize=9)
axes[0][0].set_ylabel("⟨p⟩")
axes[0][0].legend(fontsize=7, loc="lower center")
fig.suptitle(f"(c) {sp['name']} (d = {a0['d']:.3f}), γ = {g:g}, projected model", fontsize=10)
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
