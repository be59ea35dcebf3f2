#!/usr/bin/python3
"""Fig. 2(d,e): rigidity diagrams S0(xi, gamma). (d) gamma = 0, ordered (black) and disordered
(grey); (e) ordered tissue at several gamma. Points: floppy windows [xi-, xi+] of projected xi
sweeps at several S0; curves: Eq. 7 with the measured q*; hollow circles: critical points."""
import common as C

sp = C.spec()
fig, (ax_d, ax_e) = C.plt.subplots(1, 2, figsize=(10, 4.2))
if sp["d"]:
    C.diagram(ax_d, sp["d"], ["k", "0.55"],
              lambda grp, a: f"{grp['name']} (d = {a['d']:.3f}), q* = {a['q_star']:.4f}",
              "(d) γ = 0: ordered (black), disordered (grey)")
if sp["e"]:
    cols = {-0.5: "#1f77b4", 0.0: "k", 0.5: "#d62728"}
    C.diagram(ax_e, sp["e"], [cols.get(round(g["gamma"], 6), "#2ca02c") for g in sp["e"]],
              lambda grp, a: f"γ = {grp['gamma']:g}", f"(e) ordered tissue ({sp['e'][0]['name']})")
for ax in (ax_d, ax_e):
    ax.text(0.02, 0.02, "floppy above each curve, rigid below; ×: S0 with no floppy state",
            transform=ax.transAxes, fontsize=7)
fig.tight_layout()
C.config_note(fig, sp)
C.save(fig, sp["out"])
