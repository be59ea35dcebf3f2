#!/usr/bin/python3
"""Where epivae and the paper differ (workflow/rules/paper_method.smk, docs/results.md).

One JSON argument, its "mode" one of
  euler   q*_Euler(T) and q_min_Euler(T) from explicit-Euler p0 sweeps of fixed integration time T a
          state: the table (qstar_euler.md, .csv) and the figure (qstar_euler.png, .pdf);
  screen  d and P(4) of generator runs per convention and quench rate (generator_screen.md, .csv);
  pn      P(n) of the data samples beside the ensemble's mean +- sd (pn_vs_paper.png, .pdf, .md).
"""
import csv
import glob
import json
import math
import os
import sys

import h5py
import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LEVELS = ["d0.493", "d0.437", "d0.213"]
PDF_META = {"CreationDate": None}


def save(fig, base):
    fig.savefig(base + ".png", dpi=150)
    fig.savefig(base + ".pdf", metadata=PDF_META)
    plt.close(fig)


def read_sweep(path):
    with h5py.File(path, "r") as f:
        g = f["sweep"]
        p0 = g["p0"][:]
        mean_p = g["mean_p"][:]
        cell = g["cell_p"][:]
        return {"p0": p0, "mean_p": mean_p, "mean_dev": np.abs(mean_p - p0),
                "cell_dev": np.abs(cell - p0[:, None]).max(axis=1),
                "status": g["status"][:], "iterations": g["iterations"][:],
                "n_cells": cell.shape[1]}


def onset(p0, ok):
    """The lowest p0 from which every state of the sweep (sorted in p0) meets the criterion: NaN
    when the last state does not, i.e. q* lies above the sweep."""
    order = np.argsort(p0)
    p0, ok = p0[order], ok[order]
    if not ok[-1]:
        return math.nan
    i = len(ok) - 1
    while i > 0 and ok[i - 1]:
        i -= 1
    return float(p0[i])


def cpu(paths):
    t = 0.0
    for p in paths:
        if os.path.exists(p):
            with open(p) as f:
                rows = list(csv.DictReader(f, delimiter="\t"))
            t += sum(float(r["s"]) for r in rows)
    return t


def f4(x):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.4f}"


def euler(spec):
    out = spec["out"]
    os.makedirs(out, exist_ok=True)
    mt, ct = float(spec["mean_tol"]), float(spec["cell_tol"])
    rows = []
    curves = {}
    for r in spec["runs"]:
        s = read_sweep(r["near"])
        lo = read_sweep(r["low"])
        ref = read_sweep(r["newton_low"])
        level, n = r["sample"].split("_N")
        q = float(r["q_star"])
        hi = float(s["p0"].max())
        row = {"sample": r["sample"], "level": level, "N": int(n), "T": int(r["T"]),
               "steps_per_state": int(round(r["T"] / spec["dt"])),
               "p0_range": f"{s['p0'].min():.4f}–{hi:.4f}", "n_states": len(s["p0"]),
               "q_star_converged": q,
               "q_star_euler_mean": onset(s["p0"], s["mean_dev"] < mt),
               "q_star_euler_cell": onset(s["p0"], s["cell_dev"] <= ct),
               "q_star_paper": spec["paper"].get(level, {}).get("q_star", math.nan),
               "mean_dev_at_top": float(s["mean_dev"][np.argmax(s["p0"])]),
               "q_min_newton": float(ref["mean_p"].min()),
               "q_min_euler": float(lo["mean_p"].min()),
               "p_lowest_newton": float(ref["mean_p"][np.argmin(ref["p0"])]),
               "p_lowest_euler": float(lo["mean_p"][np.argmin(lo["p0"])]),
               "q_min_paper": spec["paper"].get(level, {}).get("q_min", math.nan),
               "wall_s": cpu(r["benchmarks"]), "sweep_top": hi}
        rows.append(row)
        curves[(r["sample"], r["T"])] = s
    keys = [k for k in rows[0] if k not in ("sweep_top",)]
    with open(os.path.join(out, "qstar_euler.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow({k: ("" if isinstance(row[k], float) and math.isnan(row[k]) else row[k]) for k in keys})
    with open(os.path.join(out, "qstar_euler.md"), "w") as f:
        f.write(f"# q* and q_min with the paper's relaxation method ({spec['config']} configuration)\n\n"
                f"Projected p0 sweeps by explicit Euler, dt/eta = {spec['dt']:g}, T time units a state "
                "(T/dt steps; a state stops earlier only at max force 1e-12), each state started from "
                "the previous one (continued from below). q*_Euler: the lowest p0 of the sweep from "
                f"which every state meets the criterion, mean |<p> - p0| < {mt:g} (the paper's) or "
                f"per cell max_k |p_k - p0| <= {ct:g}; '—': not met at the sweep's top (q*_Euler above "
                "it). q_min: the smallest <p> of the low-p0 sweep (Euler, and Newton converged). "
                "Converged q*: Newton with --refine (figures/values-paper.md, figures/ensemble/samples). "
                "Paper values in the columns marked so. wall: the two sweeps' seconds (Snakemake "
                "benchmark, single-threaded).\n\n")
        f.write("| sample | N | T | states (p0 range) | q* converged | q*_Euler mean | q*_Euler per cell "
                "| q* paper | \\|<p>-p0\\| at top | q_min Newton | q_min Euler | q_min paper | wall s |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['level']} | {r['N']} | {r['T']} | {r['n_states']} ({r['p0_range']}) | "
                    f"{r['q_star_converged']:.4f} | {f4(r['q_star_euler_mean'])} | "
                    f"{f4(r['q_star_euler_cell'])} | {r['q_star_paper']:.3f} | {r['mean_dev_at_top']:.1e} | "
                    f"{r['q_min_newton']:.4f} | {r['q_min_euler']:.4f} | {r['q_min_paper']:.3f} | "
                    f"{r['wall_s']:.0f} |\n")

    # figure: q*_Euler and q_min_Euler against T, one column a level; |<p> - p0| vs p0 below
    sizes = sorted({r["N"] for r in rows}, reverse=True)
    marks = {s: m for s, m in zip(sizes, "os^")}
    fig, ax = plt.subplots(3, 3, figsize=(11, 9.5))
    for j, level in enumerate(LEVELS):
        a, b, c = ax[0, j], ax[1, j], ax[2, j]
        pap = spec["paper"].get(level, {})
        for N in sizes:
            rr = sorted([r for r in rows if r["level"] == level and r["N"] == N], key=lambda r: r["T"])
            if not rr:
                continue
            T = [r["T"] for r in rr]
            for key, fill, lab in (("q_star_euler_mean", True, "mean < 1e-10"),
                                   ("q_star_euler_cell", False, "per cell ≤ 1e-6")):
                y = np.array([r[key] for r in rr])
                ok = ~np.isnan(y)
                a.plot(np.array(T)[ok], y[ok], marker=marks[N], ls="-" if fill else ":",
                       color="C0" if N == sizes[0] else "C2", mfc=None if fill else "none",
                       label=f"N={N}, {lab}")
                if fill and (~ok).any():  # not met in the sweep: a triangle at its top
                    a.plot(np.array(T)[~ok], [r["sweep_top"] for r in np.array(rr)[~ok]], ls="none",
                           marker="^", color="C0" if N == sizes[0] else "C2",
                           label=f"N={N}: not met by the sweep's top")
            a.axhline(rr[0]["q_star_converged"], color="C0" if N == sizes[0] else "C2", lw=0.8,
                      ls="--", label=f"converged q*, N={N}")
            b.plot(T, [r["q_min_euler"] for r in rr], marker=marks[N], color="C0" if N == sizes[0] else "C2",
                   label=f"Euler, N={N}")
            b.axhline(rr[0]["q_min_newton"], color="C0" if N == sizes[0] else "C2", lw=0.8, ls="--",
                      label=f"converged, N={N}")
        if "q_star" in pap:
            a.axhline(pap["q_star"], color="C3", ls=":", label="paper")
        if "q_min" in pap:
            b.axhline(pap["q_min"], color="C3", ls=":", label="paper")
        for x in (a, b):
            x.set_xscale("log")
            x.set_xlabel("integration time T per state")
        a.set_title(f"{level}: q*")
        b.set_title(f"{level}: q_min")
        a.set_ylabel("q*_Euler")
        b.set_ylabel("q_min (smallest <p>, p0 ≤ 3.7)")
        # |<p> - p0| against p0 of the largest size
        for k, (key, s) in enumerate(sorted(((k, v) for k, v in curves.items()
                                             if k[0] == f"{level}_N{sizes[0]}"), key=lambda kv: kv[0][1])):
            o = np.argsort(s["p0"])
            c.semilogy(s["p0"][o], np.maximum(s["mean_dev"][o], 1e-16), marker=".", color=f"C{k}",
                       label=f"T = {key[1]}: |<p>-p0|")
            c.semilogy(s["p0"][o], np.maximum(s["cell_dev"][o], 1e-16), ls=":", color=f"C{k}")
        rr = [r for r in rows if r["level"] == level and r["N"] == sizes[0]]
        if rr:
            c.axvline(rr[0]["q_star_converged"], color="k", lw=0.8, ls="--", label="converged q*")
        if "q_star" in pap:
            c.axvline(pap["q_star"], color="C3", ls=":", label="paper q*")
        c.axhline(mt, color="grey", lw=0.6)
        c.set_xlabel("p0")
        c.set_ylabel(f"N={sizes[0]}: |<p>-p0| (dotted: max_k |p_k-p0|)")
    for x in ax.flat:
        x.legend(fontsize=6)
    fig.suptitle("The paper's method: explicit Euler, dt = 1e-3, T time units a state")
    fig.tight_layout()
    save(fig, os.path.join(out, "qstar_euler"))


def tissue_stats(path):
    with h5py.File(path, "r") as f:
        off = f["cells/offset"][:]
        sides = np.diff(off)
        a = dict(f.attrs)
    N = len(sides)
    return {"N": N, "d": 1.0 - np.mean(sides == 6), "p4": np.mean(sides == 4),
            "quads": int(np.sum(sides == 4)), "sides": sides,
            "t1": float(a.get("t1_count", math.nan)), "d_attr": float(a.get("d", math.nan))}


def screen(spec):
    out = spec["out"]
    os.makedirs(out, exist_ok=True)
    sc = spec["screen"]
    rows = []
    for v, opts in sc["variants"].items():
        for p in sc["presets"]:
            # the runs present: a screen stopped part way reports what it has (n per row)
            st = [tissue_stats(f) for f in (spec["files"][f"{v}|{p}|{s}"] for s in sc["seeds"])
                  if os.path.exists(f)]
            if not st:
                continue
            d = np.array([x["d"] for x in st])
            p4 = np.array([x["p4"] for x in st])
            rows.append({"variant": v, "options": opts or "(preset)", "preset": p, "n": len(st),
                         "d_mean": d.mean(), "d_sd": d.std(ddof=1) if len(d) > 1 else math.nan,
                         "p4_mean": p4.mean(), "with_quads": int(np.sum(p4 > 0)),
                         "t1_mean": np.mean([x["t1"] for x in st]),
                         "d_paper": spec["paper"].get(p, {}).get("d", math.nan)})
    base = {r["preset"]: r["d_mean"] for r in rows if r["variant"] == "default"}
    for r in rows:
        r["d_shift"] = r["d_mean"] - base.get(r["preset"], math.nan)
    keys = list(rows[0])
    with open(os.path.join(out, "generator_screen.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    seeds = ", ".join(str(s) for s in sc["seeds"])
    with open(os.path.join(out, "generator_screen.md"), "w") as f:
        f.write(f"# The generator's conventions at the paper's rates ({spec['config']} configuration)\n\n"
                f"epivae-generate --preset P --nx {sc['size']} --ny {sc['size']} --seed S [options], "
                f"seeds {seeds}, the preset's protocol (melt 1000, quench at the preset's rate, relax "
                "1000), no --target-d. d = 1 - f6 and P(4) over the seeds (mean ± sd of d); "
                "shift: d minus the default's; quads: samples with a quadrilateral.\n\n")
        f.write("| variant | options | preset (paper d) | d | shift | P(4) | quads | T1s per run |\n")
        f.write("|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['variant']} | `{r['options']}` | {r['preset']} ({r['d_paper']:.3f}) | "
                    f"{r['d_mean']:.3f} ± {r['d_sd']:.3f} (n = {r['n']}) | {r['d_shift']:+.3f} | {r['p4_mean']:.4f} | "
                    f"{r['with_quads']}/{r['n']} | {r['t1_mean']:.3g} |\n")


def parse_pn(s):
    if isinstance(s, bytes):
        s = s.decode()
    return {int(k): float(v) for k, v in (t.split(":") for t in s.split())}


def pn(spec):
    out = spec["out"]
    os.makedirs(out, exist_ok=True)
    ns = list(range(3, 11))
    fig, ax = plt.subplots(1, 3, figsize=(11, 3.4), sharey=True)
    lines = [f"# P(n): the data samples beside the N = {spec['size']} ensemble ({spec['config']} "
             "configuration)\n",
             "data/: the `data/tissue_*.h5` samples (found with --target-d); ensemble: mean ± sd over "
             "the kept samples figures/ensemble/samples/LEVEL_N{size}_s*.h5 (preset protocol, melt "
             "seeds 1..M, no --target-d).\n".replace("{size}", str(spec["size"])),
             "| level | source | d | " + " | ".join(f"P({n})" for n in ns) + " |",
             "|---|---|---|" + "---|" * len(ns)]
    for a, level, panel in zip(ax, LEVELS, "def"):
        st = tissue_stats(spec["tissues"][level])
        pd = np.array([np.mean(st["sides"] == n) for n in ns])
        files = sorted(glob.glob(os.path.join(spec["ensemble"], f"{level}_N{spec['size']}_s*.h5")))
        ens, ds = [], []
        for fn in files:
            with h5py.File(fn, "r") as f:
                g = f["ensemble/samples"]
                m = parse_pn(g["P_n"][0])
                ens.append([m.get(n, 0.0) for n in ns])
                ds.append(float(g["d"][0]))
        ens = np.array(ens)
        a.bar(ns, pd, width=0.6, color="0.7", edgecolor="k", label=f"data/ sample, d = {st['d']:.3f}")
        if len(ens):
            a.errorbar(ns, ens.mean(0), yerr=ens.std(0, ddof=1) if len(ens) > 1 else None, fmt="o",
                       color="C3", ms=4, capsize=3,
                       label=f"ensemble N={spec['size']} ({len(ens)}), d = {np.mean(ds):.3f} ± {np.std(ds, ddof=1):.3f}")
        a.set_title(f"({panel}) {level}")
        a.set_xlabel("n (sides)")
        a.set_xticks(ns)
        a.legend(fontsize=7)
        lines.append(f"| {level} | data/ | {st['d']:.4f} | " + " | ".join(f"{x:.4f}" for x in pd) + " |")
        if len(ens):
            mu, sd = ens.mean(0), ens.std(0, ddof=1)
            lines.append(f"| {level} | ensemble ({len(ens)}) | {np.mean(ds):.4f} ± {np.std(ds, ddof=1):.4f} | "
                         + " | ".join(f"{m:.4f} ± {s:.4f}" for m, s in zip(mu, sd)) + " |")
    ax[0].set_ylabel("P(n)")
    fig.suptitle("Polygon sidedness, as Fig. S1 d–f: data/ samples (bars), ensemble mean ± sd (points)")
    fig.tight_layout()
    save(fig, os.path.join(out, "pn_vs_paper"))
    with open(os.path.join(out, "pn_vs_paper.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    spec = json.loads(sys.argv[1])
    {"euler": euler, "screen": screen, "pn": pn}[spec["mode"]](spec)


if __name__ == "__main__":
    main()
