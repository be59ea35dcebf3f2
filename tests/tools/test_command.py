#!/usr/bin/python3
"""The `command` attribute is the effective command: run a tool, read the
command its file stores, run that in another folder, and compare every
dataset (and every attribute but command, command_line, producer, and
minimizer_option). Covers the
generator (a preset, and a --target-d search that misses, with
--keep-closest), relax3d (projected p0 sweep, 3D xi sweep) and analyze -o.
Also: a missed --target-d without --keep-closest exits 3 and leaves no file.
Usage: test_command.py BUILD_DIR"""
import os
import shlex
import subprocess
import sys
import tempfile

import h5py
import numpy as np

B = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.environ["EPIVAE_BUILD"])
BIN = {"epivae-generate": os.path.join(B, "generator", "epivae-generate"),
       "epivae-relax3d": os.path.join(B, "relax3d", "epivae-relax3d"),
       "epivae-analyze": os.path.join(B, "analysis", "epivae-analyze")}
# minimizer_option records the --minimizer given ("auto"); the command names the one auto chose
IGNORE = {"command", "command_line", "producer", "minimizer_option",
          "DIMENSION_LIST", "REFERENCE_LIST"}  # dimension-scale links: object references, per file
T = tempfile.mkdtemp(prefix="cli-command-")
D1, D2 = os.path.join(T, "first"), os.path.join(T, "again")
os.mkdir(D1)
os.mkdir(D2)
failed = 0


def report(good, what):
    global failed
    print(("ok: " if good else "FAIL: ") + what)
    failed += not good


def run(argv, cwd):
    argv = [BIN.get(argv[0], argv[0])] + argv[1:]
    return subprocess.run(argv, cwd=cwd, capture_output=True)


def differences(a, b):
    out = []

    def attrs(x, y, name):
        kx, ky = set(x.attrs) - IGNORE, set(y.attrs) - IGNORE
        if kx != ky:
            out.append(f"{name}: attributes {sorted(kx ^ ky)}")
        for k in kx & ky:
            u, v = np.asarray(x.attrs[k]), np.asarray(y.attrs[k])
            if u.dtype != v.dtype or not np.array_equal(u, v, equal_nan=u.dtype.kind == "f"):
                out.append(f"{name}@{k}: {u} != {v}")

    def visit(name, x):
        if name not in b:
            out.append(f"{name}: missing")
            return
        y = b[name]
        attrs(x, y, name)
        if isinstance(x, h5py.Dataset):
            u, v = x[()], y[()]
            same = u.dtype == v.dtype and np.shape(u) == np.shape(v) and (
                np.asarray(u).tolist() == np.asarray(v).tolist() if u.dtype.kind == "O"
                else np.asarray(u).tobytes() == np.asarray(v).tobytes())
            if not same:
                out.append(f"{name}: data differ")

    attrs(a, b, "/")
    a.visititems(visit)
    b.visititems(lambda n, _: None if n in a else out.append(f"{n}: extra"))
    return out


# the first runs, in D1 (relative names, so the stored commands run the same in D2)
first = [
    ("a.h5", "epivae-generate --preset d0.437 --nx 4 --ny 4 --melt-time 5 --relax-time 5 --quiet -o a.h5"),
    ("k.h5", "epivae-generate --nx 4 --ny 4 --melt-time 5 --relax-time 5 --target-d 0.99 --d-tol 1e-3 "
             "--target-max 2 --keep-closest --quiet -o k.h5"),
    ("s.h5", "epivae-relax3d a.h5 --model=projected --p0-sweep 3.6:4.2:7 --quiet -o s.h5"),
    ("x.h5", "epivae-relax3d a.h5 --S0 5.9 --xi-sw 0.8:1.4:4 --perturb 1e-3 --quiet -ox.h5"),
    ("an.h5", "epivae-analyze s.h5 x.h5 --bins=20 -o an.h5"),
]
for out, line in first:
    r = run(shlex.split(line), D1)
    report(r.returncode == 0 and os.path.exists(os.path.join(D1, out)), f"{line} (exit {r.returncode})")

with h5py.File(os.path.join(D1, "k.h5"), "r") as f:
    report(int(f.attrs["target_reached"]) == 0, "--keep-closest: target_reached = 0 in the file")

# each file's stored command, run again in D2, gives the same datasets
for out, _ in first:
    with h5py.File(os.path.join(D1, out), "r") as f:
        command = f.attrs["command"]
        command = command.decode() if isinstance(command, bytes) else command
    r = run(shlex.split(command), D2)
    if r.returncode != 0 or not os.path.exists(os.path.join(D2, out)):
        report(False, f"{out}: its command failed (exit {r.returncode}): {command}")
        continue
    with h5py.File(os.path.join(D1, out), "r") as a, h5py.File(os.path.join(D2, out), "r") as b:
        d = differences(a, b)
    report(not d, f"{out}: its command reproduces it: {command}" + ("" if not d else "\n  " + "\n  ".join(d[:5])))

# a missed --target-d without --keep-closest: exit 3, no output
r = run(shlex.split("epivae-generate --nx 4 --ny 4 --melt-time 5 --relax-time 5 --target-d 0.99 "
                    "--d-tolerance 1e-3 --target-max-attempts 2 --quiet -o miss.h5"), D1)
report(r.returncode == 3 and not os.path.exists(os.path.join(D1, "miss.h5"))
       and b"no output written" in r.stderr, f"missed --target-d: exit {r.returncode}, no file")

subprocess.run(["rm", "-rf", T])
sys.exit(1 if failed else 0)
