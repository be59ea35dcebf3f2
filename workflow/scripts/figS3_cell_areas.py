#!/usr/bin/python3
"""Fig. S3: in-plane cell-area distributions of a compatible and an incompatible 3D VAE state
(kV finite) at one xi (the states' epivae-analyze histograms, step_hist_area)."""
import numpy as np

import common as C

sp = C.spec()
st = sp["states"]
fig, axes = C.plt.subplots(1, len(st), figsize=(4.2 * len(st), 3.4), squeeze=False)
for ax, s, let in zip(axes[0], st, "abcd"):
    a = C.analysis(s["analysis"])
    h = C.table(s["analysis"], "files/000/step_hist_area")
    sw = C.steps(s["analysis"])
    comp = bool(sw["compatible"][-1] > 0)
    A = h["lower"], h["upper"]
    mid = 0.5 * (A[0] + A[1])
    # areas relative to the mean in-plane area (the preferred area of the projected mapping, V = 1)
    ax.bar(mid, h["density"], width=(A[1] - A[0]), color="#1f77b4" if comp else "#d62728",
           edgecolor="0.2", lw=0.4)
    ax.axvline(a["step_area_mean"], color="k", ls="--", lw=0.8)
    ax.set_xlabel("in-plane cell area A_k")
    ax.set_ylabel("probability density")
    ax.set_title(f"({let}) S0 = {s['S0']:g}: {'compatible' if comp else 'incompatible'} "
                 f"(|⟨p⟩ − p0| = {sw['dev_mean'][-1]:.1e})\n"
                 f"⟨A⟩ = {a['step_area_mean']:.6f}, sd = {a['step_area_sd']:.2e}, "
                 f"range {a['step_area_max'] - a['step_area_min']:.2e}", fontsize=8)
    ax.ticklabel_format(axis="x", useOffset=False)
fig.suptitle(f"In-plane cell areas, {sp['tissue_name']}, ξ = {sp['xi']:g}, 3D VAE", fontsize=10)
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
