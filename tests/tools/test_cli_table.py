#!/usr/bin/python3
"""The command-line grammar of the five tools, one column a tool, one row a
habit (issue 20's table): -h, --version, --opt=value, a unique prefix, -oFILE,
--output FILE, -- ending the options, -o - refused when stdout is a terminal (a
pty), --progress printing something on stderr, a bad input file refused in one
line naming it (exit 1, no output). The C tools from BUILD_DIR, the Python
tools as tools/ runs them from the checkout. Prints the table with yes/no per
cell; exits 1 on any "no". Usage: test_cli_table.py BUILD_DIR"""
import os
import pty
import re
import subprocess
import sys
import tempfile
import threading

B = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.environ["EPIVAE_BUILD"])
GEN = os.path.join(B, "generator", "epivae-generate")
REL = os.path.join(B, "relax3d", "epivae-relax3d")
ANA = os.path.join(B, "analysis", "epivae-analyze")
SRC = os.path.abspath(os.environ.get("EPIVAE_SOURCE") or os.path.join(B, ".."))
IMP = os.path.join(SRC, "tools", "epivae-import")
XDMF = os.path.join(SRC, "tools", "epivae-xdmf")
BAD = os.path.join(SRC, "README.md")  # not a tissue
T = tempfile.mkdtemp(prefix="cli-table-")


def run(cmd, **kw):
    return subprocess.run(cmd, cwd=T, capture_output=True, **kw)


def made(cmd, path):
    """cmd exits 0 and writes path (fresh)."""
    p = os.path.join(T, path)
    if os.path.exists(p):
        os.remove(p)
    r = run(cmd)
    return r.returncode == 0 and os.path.getsize(p) > 0 if os.path.exists(p) else False


def tty_refused(cmd):
    """cmd with stdout a terminal: exit 2, one 'prog:' line on stderr, nothing on the terminal."""
    master, slave = pty.openpty()
    shown = bytearray()

    def drain():  # the terminal's reader, so that a tool writing to it never blocks
        while True:
            try:
                b = os.read(master, 65536)
            except OSError:
                return
            if not b:
                return
            shown.extend(b)

    reader = threading.Thread(target=drain, daemon=True)
    reader.start()
    try:
        r = subprocess.run(cmd + ["-o", "-"], cwd=T, stdout=slave, stderr=subprocess.PIPE, timeout=120)
    except subprocess.TimeoutExpired:
        return False
    finally:
        os.close(slave)
    reader.join(5)
    os.close(master)
    prog = os.path.basename(cmd[0]).encode()
    err = [l for l in r.stderr.splitlines() if l.startswith(prog + b": ")]
    return r.returncode == 2 and len(err) == 1 and b"terminal" in err[0] and not shown


def stdin_tty_refused(cmd):
    """cmd reading '-' with stdin a terminal: exit 2, one 'prog:' line naming the terminal."""
    master, slave = pty.openpty()
    try:
        r = subprocess.run(cmd, cwd=T, stdin=slave, capture_output=True, timeout=60)
    except subprocess.TimeoutExpired:
        return False
    finally:
        os.close(slave)
        os.close(master)
    prog = os.path.basename(cmd[0]).encode()
    err = [l for l in r.stderr.splitlines() if l.startswith(prog + b": ")]
    return r.returncode == 2 and len(err) == 1 and b"terminal" in err[0]


# inputs: a 4 x 4 hexagonal tissue, one under a name that looks like an option, and a sweep of it
hexargs = ["--preset", "hex", "--nx", "4", "--ny", "4", "--quiet"]
assert run([GEN] + hexargs + ["-o", "hex.h5"]).returncode == 0, "cannot make the input tissue"
os.link(os.path.join(T, "hex.h5"), os.path.join(T, "-hex.h5"))
sweep = ["--model", "projected", "--p0-sweep", "3.7:3.8:2", "--quiet"]
assert run([REL, "hex.h5"] + sweep + ["-o", "s.h5"]).returncode == 0, "cannot make the input sweep"
sys.path.insert(0, os.path.join(SRC, "python"))
import epivae  # noqa: E402
t = epivae.read_tissue(os.path.join(T, "hex.h5"))
epivae.write_text(os.path.join(T, "t.txt"), t.box, t.positions, t.cells)
os.link(os.path.join(T, "t.txt"), os.path.join(T, "-t.txt"))

tools = {
    "generate": dict(
        help=[GEN, "-h"],
        stdin=None,
        version=[GEN, "--version"],
        bad=None,  # reads no input file
        eq=([GEN, "--preset=hex", "--nx=4", "--ny=4", "--quiet", "--output=o.h5"], "o.h5"),
        prefix=([GEN, "--pres", "hex", "--nx", "4", "--ny", "4", "--qui", "-o", "o.h5"], "o.h5"),
        ofile=([GEN] + hexargs + ["-oo.h5"], "o.h5"),
        output=([GEN] + hexargs + ["--output", "o.h5"], "o.h5"),
        # no operands: after "--" a word is an operand, refused (exit 2); "--" alone ends the options
        dashdash=lambda: made([GEN] + hexargs + ["-o", "o.h5", "--"], "o.h5")
        and run([GEN] + hexargs + ["-o", "o.h5", "--", "--nx"]).returncode == 2,
        tty=[GEN] + hexargs,
        # integers as integers (not 1.873e+06), a rate, an ETA before the end
        progress=([GEN, "--nx", "4", "--ny", "4", "--melt-time", "2", "--relax-time", "1", "--progress", "-o", "o.h5"],
                  re.compile(rb"step \d+/3000 \( *\d+\.\d%\) \d+\.\ds, [0-9.e+]+/s, ETA \d+s")),
    ),
    "relax3d": dict(
        help=[REL, "-h"],
        stdin=None,  # the C tools read a terminal as any input (only -o - to one is refused)
        version=[REL, "--version"],
        bad=([REL, BAD] + sweep + ["-o", "o.h5"], "o.h5"),
        eq=([REL, "hex.h5", "--model=projected", "--p0-sweep=3.7:3.8:2", "--quiet", "--output=o.h5"], "o.h5"),
        prefix=([REL, "hex.h5", "--mod", "projected", "--p0-s", "3.7:3.8:2", "--qui", "-o", "o.h5"], "o.h5"),
        ofile=([REL, "hex.h5"] + sweep + ["-oo.h5"], "o.h5"),
        output=([REL, "hex.h5"] + sweep + ["--output", "o.h5"], "o.h5"),
        dashdash=lambda: made([REL] + sweep + ["-o", "o.h5", "--", "-hex.h5"], "o.h5"),
        tty=[REL, "hex.h5"] + sweep,
        # states past the sweep's count (refinements) counted
        progress=([REL, "hex.h5", "--model", "projected", "--p0-sweep", "3.6:3.9:4", "--perturb", "1e-3", "--refine",
                   "1e-2", "--progress", "-o", "o.h5"], re.compile(rb"relax3d 4/4 \(100\.0%\) \+\d+ more .*/s")),
    ),
    "analyze": dict(
        help=[ANA, "-h"],
        stdin=None,
        version=[ANA, "--version"],
        bad=([ANA, BAD, "-o", "o.h5"], "o.h5"),
        eq=([ANA, "s.h5", "--bins=20", "--threshold=1e-6", "--output=o.h5"], "o.h5"),
        prefix=([ANA, "s.h5", "--bin", "20", "--thr", "1e-6", "-o", "o.h5"], "o.h5"),
        ofile=([ANA, "s.h5", "-oo.h5"], "o.h5"),
        output=([ANA, "s.h5", "--output", "o.h5"], "o.h5"),
        dashdash=lambda: made([ANA, "-o", "o.h5", "--", "-hex.h5"], "o.h5"),
        tty=[ANA, "s.h5"],
        progress=([ANA, "hex.h5", "s.h5", "--progress"], b"file 2/2"),
    ),
    "import": dict(
        help=[IMP, "-h"],
        stdin=[IMP, "-", "-o", "o.h5"],
        version=[IMP, "--version"],
        eq=([IMP, "t.txt", "--from=text", "--output=o.h5"], "o.h5"),
        prefix=([IMP, "t.txt", "--fr", "text", "--out", "o.h5"], "o.h5"),
        ofile=([IMP, "t.txt", "-oo.h5"], "o.h5"),
        output=([IMP, "t.txt", "--output", "o.h5"], "o.h5"),
        dashdash=lambda: made([IMP, "-o", "o.h5", "--", "-t.txt"], "o.h5"),
        tty=[IMP, "t.txt"],
        progress=([IMP, "t.txt", "--progress", "-o", "o.h5"], b"validated"),
        bad=([IMP, BAD, "-o", "o.h5"], "o.h5"),
    ),
    "xdmf": dict(
        help=[XDMF, "-h"],
        stdin=[XDMF, "-", "-o", "o.xdmf"],
        version=[XDMF, "--version"],
        eq=([XDMF, "hex.h5", "--every=1", "--output=o.xdmf"], "o.xdmf"),
        prefix=([XDMF, "hex.h5", "--ev", "1", "--outp", "o.xdmf"], "o.xdmf"),
        ofile=([XDMF, "hex.h5", "-oo.xdmf"], "o.xdmf"),
        output=([XDMF, "hex.h5", "--output", "o.xdmf"], "o.xdmf"),
        dashdash=lambda: made([XDMF, "-o", "o.xdmf", "--", "-hex.h5"], "o.xdmf"),
        tty=[XDMF, "hex.h5"],
        progress=([XDMF, "s.h5", "--progress", "-o", "o.xdmf"], b"frame 2/2"),
        bad=([XDMF, BAD, "-o", "o.xdmf"], "o.xdmf"),
    ),
}

columns = [("-h", "help"), ("--version", "version"), ("--opt=value", "eq"), ("prefix", "prefix"), ("-oFILE", "ofile"),
           ("--output FILE", "output"), ("--", "dashdash"), ("-o - tty", "tty"), ("- stdin tty", "stdin"), ("--progress", "progress"),
           ("bad input", "bad")]


def check(kind, spec):
    if kind == "version":  # "TOOL VERSION" or "TOOL VERSION (git describe)", on stdout
        r = run(spec)
        words = r.stdout.decode().split()
        return r.returncode == 0 and words[:1] == [os.path.basename(spec[0])] and len(words) >= 2
    if kind == "bad":  # one line "prog: FILE: problem", exit 1, no output left
        cmd, out = spec
        p = os.path.join(T, out)
        if os.path.exists(p):
            os.remove(p)
        r = run(cmd)
        lines = r.stderr.decode().splitlines()
        return (r.returncode == 1 and len(lines) == 1 and BAD in lines[0]
                and lines[0].startswith(os.path.basename(cmd[0]) + ": ") and not os.path.exists(p))
    if kind == "stdin":
        return stdin_tty_refused(spec)
    if kind == "help":
        r = run(spec)
        return r.returncode == 0 and b"Usage" in r.stdout and r.stderr == b""
    if kind in ("eq", "prefix", "ofile", "output"):
        return made(*spec)
    if kind == "dashdash":
        return spec()
    if kind == "tty":
        return tty_refused(spec)
    if kind == "progress":
        cmd, want = spec
        r = run(cmd)
        found = want.search(r.stderr) if hasattr(want, "search") else want in r.stderr
        return r.returncode == 0 and bool(found)
    raise ValueError(kind)


width = max(len(c) for c, _ in columns)
print("| check | " + " | ".join(tools) + " |")
print("|---|" + "---|" * len(tools))
failed = 0
for title, kind in columns:
    cells = []
    for name, spec in tools.items():
        if spec[kind] is None:  # not a habit of this tool
            cells.append("n/a")
            continue
        good = check(kind, spec[kind])
        failed += not good
        cells.append("yes" if good else "no")
    print(f"| `{title}` | " + " | ".join(cells) + " |")
subprocess.run(["rm", "-rf", T])
print(f"{failed} cell(s) no" if failed else "every cell yes")
sys.exit(1 if failed else 0)
