#!/usr/bin/python3
"""check_layers.py SOURCE_ROOT: exit 0 if every #include "..." in core/<layer>/
names a header of that layer or of a layer below it (LAYERS, the same table
as the dependencies in core/*/meson.build, docs/architecture.md), and if
<hdf5.h> appears only where the HDF5 contract is read or written (HDF5);
else print each offence and exit 1. The build refuses an upward include too;
this test also catches a meson.build that lets a layer see one above it."""
import os
import re
import sys

# layer -> the layers whose headers it may include (itself included)
LAYERS = {
    "base": {"base"},
    "mesh": {"base", "mesh"},
    "io": {"base", "mesh", "io"},
    "sparse": {"base", "sparse"},
    "minimize": {"base", "sparse", "minimize"},
    "model": {"base", "mesh", "sparse", "model"},
    "generate": {"base", "mesh", "io", "sparse", "model", "generate"},
    "relax": {"base", "mesh", "io", "sparse", "minimize", "model", "relax"},
    "analyze": {"base", "mesh", "io", "sparse", "model", "analyze"},
}
GENERATED = {"ev_version.h": "base"}  # configure_file outputs
# where <hdf5.h> may be included: the io layer, the *_io files above it, the analyzer
HDF5 = re.compile(r"^core/(io/.*|[a-z]+/[a-z_]*_io\.[ch]|analyze/.*)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    core = os.path.join(root, "core")
    layers = sorted(d for d in os.listdir(core) if os.path.isdir(os.path.join(core, d)))
    bad = []
    if set(layers) != set(LAYERS):
        bad.append(f"core/ has folders {layers}, the table {sorted(LAYERS)}")
    owner = dict(GENERATED)
    for layer in layers:
        for f in os.listdir(os.path.join(core, layer)):
            if f.endswith(".h"):
                if f in owner:
                    bad.append(f"{f} is in both core/{owner[f]} and core/{layer}")
                owner[f] = layer
    for layer in layers:
        for f in sorted(os.listdir(os.path.join(core, layer))):
            if not f.endswith((".c", ".h")):
                continue
            rel = f"core/{layer}/{f}"
            with open(os.path.join(core, layer, f), encoding="utf-8") as fh:
                text = fh.read()
            for kind, name in INCLUDE.findall(text):
                if kind == "<":
                    if name in ("hdf5.h", "hdf5_hl.h") and not HDF5.match(rel):
                        bad.append(f"{rel}: <{name}> outside the HDF5 side of the code")
                    continue
                where = owner.get(name)
                if where is None:
                    bad.append(f'{rel}: "{name}" is not a header of any layer of core/')
                elif where not in LAYERS.get(layer, set()):
                    bad.append(f'{rel}: "{name}" is core/{where}, not below core/{layer}')
    return report(bad, f"{len(layers)} layers checked, {len(bad)} offences")


def report(bad, summary):
    """Print each offence and then summary; the exit status (1 if any offence)."""
    for b in bad:
        print("FAIL:", b)
    print(summary)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
