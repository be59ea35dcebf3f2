#!/usr/bin/python3
"""Fig. 3: (a) W/N against xi for several gamma (3D VAE xi sweeps of the hexagonal lattice) with
W_floppy = W(P = p0 sqrt(A)) and W_rigid = W(P = q6 sqrt(A)) (columns F and W_floppy of
epivae-analyze); (b) |Xi+-| = |xi+- - xi*| against T (hexagonal projected xi sweeps at
S0 = S0* + T, epivae-analyze's mean-field fit) with 3^(2/3) 2^(-5/6) T^(1/2); (c) equilibrium xi
against gamma (3D free-box gamma sweep)."""
import numpy as np

import common as C

sp = C.spec()
na = len(sp["a"])
fig = C.plt.figure(figsize=(3.3 * max(na, 1) + 0.5, 7.6))
na1 = max(na, 1)
gs = fig.add_gridspec(2, 2 * na1)
half = na1

# ---- (a)
for j, p in enumerate(sp["a"]):
    ax = fig.add_subplot(gs[0, 2 * j:2 * j + 2])
    st = C.steps(p["analysis"])
    ok = st["converged"] > 0
    ax.plot(st["xi"], st["W_floppy"], "--", color="#1f77b4", lw=1.3, label="W_floppy")
    ax.plot(st["xi"], st["F"], "--", color="k", lw=1.3, label="W_rigid")
    ax.plot(st["xi"][ok], st["energy_cell"][ok], "o", color="#ff7f0e", ms=3, label="simulation")
    if (~ok).any():
        ax.plot(st["xi"][~ok], st["energy_cell"][~ok], "x", color="m", ms=5, label="not converged")
    e = st["energy_cell"][ok]
    lo, hi = np.nanmin(e), np.nanpercentile(e, 60)
    ax.set_ylim(lo - 0.1 * (hi - lo) - 1e-3, hi + 0.3 * (hi - lo) + 1e-3)
    ax.set_xlabel("ξ")
    if j == 0:
        ax.set_ylabel("W / N")
        ax.legend(fontsize=7, loc="upper center")
    ax.set_title(f"(a) γ = {p['gamma']:g}, S0 = {p['S0']:g}".replace("-", "−"), fontsize=9)

# ---- (b)
ax = fig.add_subplot(gs[1, :half])
mf = C.attrs(sp["b"]["analysis"], "mean_field")
w = C.table(sp["b"]["analysis"], "mean_field/window")
if w:
    T = w["T"]
    ax.errorbar(T, np.abs(w["Xi_minus"]), yerr=w["Xi_minus_err"], fmt="o", color="#1f77b4",
                label=f"|Ξ−| = ξ* − ξ−: β = {mf.get('Xi_minus_beta', np.nan):.3f}")
    ax.errorbar(T, np.abs(w["Xi_plus"]), yerr=w["Xi_plus_err"], fmt="s", color="#d62728", mfc="white",
                label=f"Ξ+ = ξ+ − ξ*: β = {mf.get('Xi_plus_beta', np.nan):.3f}")
    hw = w["Xi_half"] if "Xi_half" in w else 0.5 * (np.abs(w["Xi_minus"]) + np.abs(w["Xi_plus"]))
    lab = "(ξ+ − ξ−)/2"
    if C.finite(mf.get("Xi_half_beta")):
        lab += f": β = {mf['Xi_half_beta']:.3f}, a = {mf['Xi_half_a']:.3f}"
    ax.plot(T, hw, "^", color="k", ms=4, label=lab)
    tt = np.geomspace(T.min() / 1.5, T.max() * 1.5, 50)
    ax.loglog(tt, C.WINDOW_A * np.sqrt(tt), "k--", lw=1,
              label=rf"$3^{{2/3}}\,2^{{-5/6}}\,T^{{1/2}}$ = {C.WINDOW_A:.4f} $T^{{1/2}}$")
    ax.set_xscale("log")
    ax.set_yscale("log")
ax.set_xlabel("T = S0 − S0*(q6)")
ax.set_ylabel("|Ξ±|")
ax.legend(fontsize=7, loc="upper left")
ax.set_title("(b) reentrant transition points, hexagonal lattice, γ = 0", fontsize=9)

# ---- (c)
ax = fig.add_subplot(gs[1, half:])
st = C.steps(sp["c"]["analysis"])
ok = st["converged"] > 0
ax.plot(st["control"][ok], st["xi"][ok], "o", color="#ff7f0e", ms=3.5, label="free-box equilibrium")
if (~ok).any():
    ax.plot(st["control"][~ok], st["xi"][~ok], "x", color="m", label="not converged")
S0 = sp["c"]["S0"]
xx = np.geomspace(0.1, 5, 20000)
f = C.boundary(xx, C.Q6) - S0
roots = xx[:-1][np.sign(f[:-1]) != np.sign(f[1:])]
for r, lab in zip(sorted(roots), ("ξ− (Eq. 7, γ = 0)", "ξ+ (Eq. 7, γ = 0)")):
    ax.axhline(r, color="0.5", ls="--", lw=0.8)
    ax.text(st["control"].max(), r, lab + " ", ha="right", va="bottom", fontsize=7, color="0.35")
ax.axhline(C.xi_star(C.Q6), color="0.5", ls=":", lw=0.8)
ax.text(st["control"].max(), C.xi_star(C.Q6), "ξ* = q6/4 ", ha="right", va="bottom", fontsize=7, color="0.35")
ax.set_xlabel("γ")
ax.set_ylabel("equilibrium ξ")
ax.set_title(f"(c) hexagonal lattice, S0 = {S0:g}, kV = {sp['c']['kV']:g} (sweep in increasing γ)", fontsize=9)
ax.legend(fontsize=7, loc="center left")
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
