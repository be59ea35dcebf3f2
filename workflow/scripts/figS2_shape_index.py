#!/usr/bin/python3
"""Fig. S2: (a-c) <p> against p0 for the disorder levels (projected p0 sweeps): (a) zoom near
small p0 with q_min marked, (b) full range, (c) |<p> - p0| on a log axis with q* marked;
(d) renormalized perimeters against xi for the hexagonal lattice; (e) rigidity diagram at
gamma = 0 for the disorder levels, (f) for one level at several gamma."""
import numpy as np

import common as C

sp = C.spec()
levels = sp["levels"]
COL = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"]
fig, axes = C.plt.subplots(2, 3, figsize=(13.5, 8.2))
ax_a, ax_b, ax_c, ax_d, ax_e, ax_f = axes.ravel()

data = []
for i, lv in enumerate(levels):
    a = C.analysis(lv["p0"])
    st = C.steps(lv["p0"])
    ok = st["converged"] > 0
    data.append((lv, a, st, ok, COL[i % len(COL)]))

# ---- (b) full range, (a) zoom, (c) deviation
for lv, a, st, ok, col in data:
    lab = f"{lv['name']} (d = {a['d']:.3f})"
    for ax, l2 in ((ax_a, f"{lab}: q_min = {a['q_min']:.3f}"), (ax_b, lab)):
        # critical and capped states: one cross
        C.epivae.plot.sweep(ax, st, y="mean_p", x="p0", color=col, label=l2,
                            marks={"critical": "x", "capped": "x"}, mark_labels=False)
    dev = np.maximum(st["dev_mean"][ok], 1e-16)
    ax_c.semilogy(st["p0"][ok], dev, "o-", ms=2.5, lw=0.8, color=col, label=f"{lab}: q* = {a['q_star']:.3f}")
    dmax = np.maximum(st["dev_max"][ok], 1e-16)
    ax_c.semilogy(st["p0"][ok], dmax, ":", lw=0.8, color=col)

p0min = min(st["p0"].min() for _, _, st, _, _ in data) if data else 3.4
p0max = max(st["p0"].max() for _, _, st, _, _ in data) if data else 4.4
qmins = [a["q_min"] for _, a, _, _, _ in data if C.finite(a.get("q_min"))]
qstars = [a["q_star"] for _, a, _, _, _ in data if C.finite(a.get("q_star"))]
# zoom window: small p0 up to the largest q_min (+ margin)
za = (p0min, (max(qmins) + 0.05) if qmins else p0min + 0.4)
ya = ((min(qmins) - 0.02) if qmins else 3.7, (max(qmins) + 0.05) if qmins else 3.9)
ax_a.set_xlim(*za)
ax_a.set_ylim(*ya)
for _, a, _, _, col in data:
    if C.finite(a.get("q_min")):
        ax_a.annotate("", xy=(za[0], a["q_min"]), xytext=(za[0] + 0.06 * (za[1] - za[0]), a["q_min"]),
                      arrowprops=dict(arrowstyle="->", color="red", lw=1.4))
ax_a.legend(fontsize=7, loc="upper left")
ax_a.set_title("(a) zoom at small p0; arrows: q_min", fontsize=10)

x = np.linspace(p0min, p0max, 2)
ax_b.plot(x, x, "k--", lw=0.7, label="⟨p⟩ = p0")
ax_b.axhline(C.Q6, color="0.5", lw=0.6, ls="--")
ax_b.add_patch(C.plt.Rectangle((za[0], ya[0]), za[1] - za[0], ya[1] - ya[0], fill=False, ls="--", lw=0.8))
if qstars:
    zc = (min(qstars) - 0.1, max(qstars) + 0.1)
    ax_b.add_patch(C.plt.Rectangle((zc[0], min(qmins + [C.Q6]) - 0.01), zc[1] - zc[0],
                                   zc[1] - min(qmins + [C.Q6]) + 0.01, fill=False, ls=":", lw=0.8))
ax_b.set_title("(b) full range; boxes: panels a (dashed), c (dotted)", fontsize=10)
ax_b.legend(fontsize=7, loc="upper left")

ylo = 1e-16
for _, a, _, _, col in data:
    if C.finite(a.get("q_star")):
        ax_c.annotate("", xy=(a["q_star"], 3e-11), xytext=(a["q_star"], 3e-13),
                      arrowprops=dict(arrowstyle="<-", color="red", lw=1.4))
th = sp.get("threshold", 1e-6)
ax_c.axhline(th, color="0.5", lw=0.6, ls="--")
ax_c.text(0.99, th * 1.5, "threshold", ha="right", va="bottom", fontsize=7, color="0.4",
          transform=ax_c.get_yaxis_transform())
ax_c.legend(fontsize=7, loc="upper right")
if qstars:
    ax_c.set_xlim(min(qstars) - 0.15, max(qstars) + 0.15)
ax_c.set_ylim(ylo, 10)
ax_c.set_title("(c) |⟨p⟩ − p0| (solid), max_k |p_k − p0| (dotted); arrows: q*", fontsize=10)
for ax in (ax_a, ax_b, ax_c):
    ax.set_xlabel("p0")
ax_a.set_ylabel("⟨p⟩")
ax_b.set_ylabel("⟨p⟩")
ax_c.set_ylabel("|⟨p⟩ − p0|")

# ---- (d) hexagonal lattice, <p> against xi (analogous to Fig. 2c)
hx = sp.get("hex", {})
if hx.get("xi"):
    g = hx.get("gamma", 0)
    for j, s in enumerate(hx["xi"]):
        st = C.steps(s["analysis"])
        ok = st["converged"] > 0
        col = COL[j % len(COL)]
        ax_d.plot(st["xi"][ok], st["mean_p"][ok], "o", ms=3, color=col, label=f"⟨p⟩, S0 = {s['S0']:g}")
        xx = np.linspace(st["xi"].min(), st["xi"].max(), 300)
        ax_d.plot(xx, C.p0_of_xi(xx, s["S0"], g), "--", color=col, lw=0.8, alpha=0.8)
    ax_d.axhline(C.Q6, color="red", lw=1.2, label="q_min = q* = q6")
    C.log_xi_axis(ax_d)
    ax_d.set_ylim(3.4, 4.3)
    ax_d.set_title(f"(d) hexagonal lattice ({hx['name']}), γ = {g:g}; dashed: p0(ξ)", fontsize=10)
    ax_d.legend(fontsize=7, loc="lower center")
else:
    ax_d.text(0.5, 0.5, "not in this configuration", ha="center", transform=ax_d.transAxes)
ax_d.set_xlabel("ξ")
ax_d.set_ylabel("⟨p⟩")


e = sp.get("diag_e", [])
if e:
    C.diagram(ax_e, e, COL, lambda grp, a: f"{grp['name']} (d = {a['d']:.3f}), q* = {a['q_star']:.3f}",
            "(e) γ = 0: Eq. 7 (lines), ξ sweeps (points), critical points (○)")
    ax_e.set_ylim(5.6, None)
f = sp.get("diag_f", [])
if f:
    C.diagram(ax_f, f, ["#1f77b4", "k", "#d62728", "#2ca02c"],
            lambda grp, a: f"γ = {grp['gamma']:g}",
            f"(f) {f[0]['name']} at several γ (q* measured)")
for ax, lst in ((ax_e, e), (ax_f, f)):
    if not lst:
        ax.text(0.5, 0.5, "not in this configuration", ha="center", transform=ax.transAxes)
ax_e.text(0.02, 0.02, "floppy above each curve; ×: S0 with no floppy state", transform=ax_e.transAxes, fontsize=7)

fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
