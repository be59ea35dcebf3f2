#!/usr/bin/python3
"""Shared helpers of the epivae figure scripts (workflow/scripts/*.py).

Every figure script is called as `/usr/bin/python3 SCRIPT.py SPEC`, SPEC a JSON object written by
the Snakefile: "out" (the output path without extension), "config" (the configuration's name) and
the HDF5 files it reads. The scripts read only the tools' HDF5 outputs (epivae-tissue,
epivae-sweep, epivae-analysis), through the readers of python/epivae; the closed forms below are the paper's equations, used for the
theory curves drawn beside the data.
"""
import functools
import json
import math
import os
import re
import subprocess
import sys

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The file readers are the package python/epivae of this repository (docs/python.md), used from the
# source tree so that the figures never depend on an installed copy of another version.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import epivae  # noqa: E402
import epivae.plot  # noqa: E402
# drawing (python/epivae/geometry.py, plot.py): cells made contiguous, sidedness colours
from epivae import cell_polygons, unwrap  # noqa: E402,F401
from epivae.plot import SIDE_COLORS, side_color  # noqa: E402,F401

# ---------------------------------------------------------------- closed forms (main text, SM III)
Q6 = 2 ** 1.5 * 3 ** 0.25                      # perimeter of the unit-area regular hexagon
WINDOW_A = 3 ** (2 / 3) * 2 ** (-5 / 6)        # |Xi| = WINDOW_A T^(1/2)
ISOTHERM_C = 2 ** (25 / 6) * 3 ** (-19 / 12)   # gamma = -c Xi^3
CHI_MINUS_A = -3 ** 0.25 / (4 * math.sqrt(2))  # chi- |T|
CHI_PLUS_A = CHI_MINUS_A / 2                   # chi+ T


def xi_star(q):
    return q / 4.0


def s0_star(q, gamma=0.0):
    """Critical point S0* = 3 2^(-1/3) q^(2/3) (minus gamma/4 at lateral tension gamma)."""
    return 3 * 2 ** (-1 / 3) * q ** (2 / 3) - gamma / 4.0


def boundary(xi, q, gamma=0.0):
    """Eq. 7: S0(xi) = (q + 2 xi)/xi^(1/3) - gamma/4."""
    xi = np.asarray(xi, float)
    return (q + 2 * xi) / np.cbrt(xi) - gamma / 4.0


def p0_of_xi(xi, S0, gamma=0.0):
    """Eq. 5 with A = xi^(2/3)."""
    A = np.asarray(xi, float) ** (2 / 3)
    return np.sqrt(A) * (S0 - 2 * A + gamma / 4.0)


# ---------------------------------------------------------------- I/O (python/epivae)

def spec():
    if len(sys.argv) != 2:
        sys.exit(f"usage: {os.path.basename(sys.argv[0])} SPEC-JSON")
    return json.loads(sys.argv[1])


def _read(reader, path):
    """reader(path) of python/epivae; a file it refuses ends the script with its one-line message."""
    try:
        return reader(path)
    except epivae.FormatError as e:
        sys.exit(str(e))


@functools.lru_cache(maxsize=None)
def _analysis_file(path):
    """epivae.read_analysis, once per file and script run (a figure asks for one file many times)."""
    return _read(epivae.read_analysis, path)


def _section(path, group):
    """A result group of an epivae-analysis file: "/" (the root), "mean_field" or "files/NNN"."""
    a = _analysis_file(path)
    if group in ("", "/"):
        return {"attrs": a["attrs"], "tables": {}}
    if group == "mean_field":
        return a["mean_field"] or {"attrs": {}, "tables": {}}
    kind, _, index = group.partition("/")
    if kind == "files" and index.isdigit() and int(index) < len(a["files"]):
        return a["files"][int(index)]
    return {"attrs": {}, "tables": {}}


def attrs(path, group="/"):
    """The attributes of a group of an epivae-analysis file ("/", "mean_field", "files/NNN")."""
    return _section(path, group)["attrs"]


def table(path, group):
    """An epivae-analysis table, GROUP/NAME ("files/000/steps", "mean_field/window"), as a dict of
    arrays; {} when the file has no such table."""
    parent, _, name = group.rpartition("/")
    return _section(path, parent)["tables"].get(name, {})


def analysis(path, index=0):
    """The attributes of input file INDEX of an epivae-analysis file."""
    return attrs(path, f"files/{index:03d}")


def steps(path, index=0):
    """The per-step table of a sweep's analysis, sorted by the control value."""
    t = table(path, f"files/{index:03d}/steps")
    o = np.argsort(t["control"], kind="stable")
    return {k: v[o] for k, v in t.items()}


def read_tissue(path):
    """An epivae-tissue file (epivae.Tissue: box, positions, cells, ...)."""
    return _read(epivae.read_tissue, path)


def read_sweep(path):
    """An epivae-sweep file (epivae.Sweep: s["xi"], s["position"], ..., s.input the input tissue)."""
    return _read(epivae.read_sweep, path)


def save(fig, out):
    """Write OUT.png and OUT.pdf."""
    d = os.path.dirname(out)
    if d:
        os.makedirs(d, exist_ok=True)
    fig.savefig(out + ".png", dpi=150, bbox_inches="tight")
    fig.savefig(out + ".pdf", bbox_inches="tight", metadata={"CreationDate": None})  # same data, same bytes
    plt.close(fig)
    print(f"wrote {out}.png, {out}.pdf")


def config_note(fig, sp, extra=""):
    """A small footer naming the configuration (figures from 'quick' are not the paper's resolution)."""
    fig.text(0.995, 0.003, f"epivae, configuration '{sp['config']}'" + (f"; {extra}" if extra else ""),
             ha="right", va="bottom", fontsize=6, color="0.45")


def finite(x):
    try:
        return x is not None and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def window_points(sweeps):
    """Rigidity-diagram points from analysed xi sweeps [{S0, analysis}]: list of dicts with S0,
    xi_minus/xi_plus estimates and half brackets (NaN when the sweep found no floppy window)."""
    pts = []
    for s in sweeps:
        a = analysis(s["analysis"])
        n = int(a.get("n_windows", 0)) if finite(a.get("n_windows", 0)) else 0
        pts.append({"S0": s["S0"], "n_windows": n,
                    "xi_minus": a.get("xi_minus_est", np.nan) if n else np.nan,
                    "xi_minus_err": a.get("xi_minus_err", np.nan) if n else np.nan,
                    "xi_plus": a.get("xi_plus_est", np.nan) if n else np.nan,
                    "xi_plus_err": a.get("xi_plus_err", np.nan) if n else np.nan,
                    "n_critical": a.get("n_critical", 0), "n_capped": a.get("n_capped", 0),
                    # the brackets: from the incompatible state outside to the edge (the compatible state)
                    "bracket_minus": (a.get("xi_minus_out", np.nan), a.get("xi_minus", np.nan)) if n else (np.nan,) * 2,
                    "bracket_plus": (a.get("xi_plus", np.nan), a.get("xi_plus_out", np.nan)) if n else (np.nan,) * 2})
    return pts


def diagram(ax, groups, colors, label_fn, title):
    """Rigidity diagram S0(xi): Eq. 7 from each group's measured q* (its p0-sweep analysis), the
    critical point (hollow circle), and the windows [xi-, xi+] of its xi sweeps (points)."""
    drawn = False
    xx = np.geomspace(0.2, 3.0, 400)
    for grp, col in zip(groups, colors):
        a = analysis(grp["p0"])
        q = a.get("q_star")
        g = grp["gamma"]
        if finite(q):
            ax.plot(xx, boundary(xx, q, g), "-", color=col, lw=1.2, label=label_fn(grp, a).replace("-", "−"))
            ax.plot([xi_star(q)], [s0_star(q, g)], "o", mfc="white", mec=col, ms=8, mew=1.5)
        pts = window_points(grp["sweeps"])
        for p in pts:
            if p["n_windows"]:
                ax.errorbar([p["xi_minus"], p["xi_plus"]], [p["S0"]] * 2,
                            xerr=[p["xi_minus_err"], p["xi_plus_err"]], fmt="o", color=col, ms=4)
                drawn = True
            else:
                ax.plot([xi_star(q) if finite(q) else 1.0], [p["S0"]], "x", color=col, ms=7, mew=1.5)
    log_xi_axis(ax)
    ax.set_xlim(0.2, 3.0)
    ax.set_xlabel("ξ")
    ax.set_ylabel("S0")
    s0s = [p["S0"] for grp in groups for p in grp["sweeps"]]
    crit = [s0_star(analysis(grp["p0"])["q_star"], grp["gamma"]) for grp in groups
            if finite(analysis(grp["p0"]).get("q_star"))]
    if s0s or crit:
        ax.set_ylim(min(s0s + crit) - 0.12, max(s0s + crit) + 0.45)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper center")
    return drawn


def log_xi_axis(ax):
    """A logarithmic xi axis with plain tick labels (0.2, 0.5, 1, 2)."""
    ax.set_xscale("log")
    ticks = [0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3]
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{t:g}" for t in ticks])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())


MADE_BY = re.compile(r"epivae \S+ \(commit [^)]*\)")


def write_page(path, text):
    """Write a tracked page (values.md, ensemble.md), keeping the text it has (on disk, or else as
    committed: Snakemake removes a job's outputs before running it) when the new one differs only
    in the 'epivae VERSION (commit C)' of made_by(): a run from another commit with the same
    numbers leaves the checkout clean. Returns whether the content changed."""
    old = None
    try:
        with open(path) as fh:
            old = fh.read()
    except OSError:
        folder = os.path.dirname(os.path.abspath(path))
        r = subprocess.run(["git", "show", "HEAD:./" + os.path.basename(path)], cwd=folder,
                           capture_output=True, text=True) if os.path.isdir(folder) else None
        old = r.stdout if r is not None and r.returncode == 0 else None
    same = old is not None and MADE_BY.sub("", old) == MADE_BY.sub("", text)
    d = os.path.dirname(path)
    if d:
        os.makedirs(d, exist_ok=True)
    with open(path, "w") as fh:
        fh.write(old if same else text)
    return not same


def made_by(bin_dir):
    """'epivae VERSION (commit C)': the tools' version (of the build in bin_dir) and the source
    tree's commit ('-dirty' when tracked files other than the outputs under figures/ and docs/img/
    differ from it)."""
    def run(*cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ""
    tool = os.path.join(bin_dir, "relax3d", "epivae-relax3d")
    version = run(tool, "--version").split()[1:2] or ["(version unknown)"]
    commit = run("git", "rev-parse", "--short", "HEAD") or "unknown"
    if run("git", "status", "--porcelain", "--untracked-files=no", "--", ".", ":!figures", ":!docs/img"):
        commit += "-dirty"
    return f"epivae {version[0]} (commit {commit})"
