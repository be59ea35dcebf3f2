#!/usr/bin/python3
"""Fig. S5: energy and apical/basal shape factors q_A, q_B against the preferred apical perimeter
L0 (asymmetric 3D VAE states with kP (P_apical - L0)^2, one sweep file per L0). P0 (arrow) is the
in-plane perimeter at compatibility in the original model, p0 sqrt(A) (Eq. 5)."""
import numpy as np

import common as C

sp = C.spec()
L0, E, qa, qb, qa_sd, qb_sd, P0, conv = [], [], [], [], [], [], [], []
for s in sp["states"]:
    sw = C.read_sweep(s["sweep"])
    nc = sw["cell_q_apical"].shape[1]
    A = sw["box"][-1][0] * sw["box"][-1][1] / nc
    L0.append(s["L0"])
    E.append(sw["energy"][-1] / nc)
    qa.append(sw["cell_q_apical"][-1].mean())
    qb.append(sw["cell_q_basal"][-1].mean())
    qa_sd.append(sw["cell_q_apical"][-1].std())
    qb_sd.append(sw["cell_q_basal"][-1].std())
    P0.append(sw["p0"][-1] * np.sqrt(A))
    conv.append(sw["converged"][-1] > 0)
L0, E, qa, qb, qa_sd, qb_sd, conv = map(np.array, (L0, E, qa, qb, qa_sd, qb_sd, conv))
P0 = float(np.mean(P0))
fig, (ax1, ax2) = C.plt.subplots(1, 2, figsize=(9, 3.6))
ax1.plot(L0[conv], E[conv], "o-", color="k", ms=4, lw=0.8)
if (~conv).any():
    ax1.plot(L0[~conv], E[~conv], "x", color="m", ms=6, label="not converged")
    ax1.legend(fontsize=7)
ax1.set_yscale("symlog", linthresh=1e-8)
ax1.set_xlabel("L0")
ax1.set_ylabel("W / N")
ax1.set_title("(a) energy per cell (symlog axis; 0 = compatible)", fontsize=9)
ax1.annotate("P0", xy=(P0, E[conv].min() if conv.any() else 0), xytext=(P0, np.nanmax(E) / 3),
             ha="center", arrowprops=dict(arrowstyle="->", color="k"), fontsize=8)
ax2.errorbar(L0, qa, yerr=qa_sd, fmt="o-", color="#d62728", ms=4, lw=0.8, label="q_A (apical)")
ax2.errorbar(L0, qb, yerr=qb_sd, fmt="s--", color="#1f77b4", ms=4, lw=0.8, mfc="white", label="q_B (basal)")
ax2.set_xlabel("L0")
ax2.set_ylabel("⟨P/√A⟩ of the side (bars: sd over cells)")
ax2.set_title("(b) apical and basal shape factors", fontsize=9)
ax2.legend(fontsize=8)
ax2.annotate("P0", xy=(P0, ax2.get_ylim()[0]), xytext=(P0, ax2.get_ylim()[0] + 0.15 * np.diff(ax2.get_ylim())[0]),
             ha="center", arrowprops=dict(arrowstyle="->", color="k"), fontsize=8)
fig.suptitle(f"Apical-perimeter penalty kP = {sp['kP']:g}: {sp['tissue_name']}, γ = {sp['gamma']:g}, "
             f"ξ = {sp['xi']:g}, S0 = {sp['S0']:g}; P0 = {P0:.4f}", fontsize=10)
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
