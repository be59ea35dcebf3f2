#!/bin/sh
# The package files a user or an archive reads: LICENSE is the licence meson.build declares,
# CITATION.cff parses and names the version meson.build declares, and the paper it reproduces.
set -eu
SRC=${EPIVAE_SOURCE:?EPIVAE_SOURCE not set}
VER=${EPIVAE_VERSION:?EPIVAE_VERSION not set}
grep -q "^MIT License" "$SRC/LICENSE" || { echo "FAIL: LICENSE is not the MIT licence"; exit 1; }
grep -q "license : 'MIT'" "$SRC/meson.build" || { echo "FAIL: meson.build does not declare MIT"; exit 1; }
/usr/bin/python3 - "$SRC/CITATION.cff" "$VER" <<'PY'
import sys
import yaml
d = yaml.safe_load(open(sys.argv[1]))
assert d["cff-version"] == "1.2.0", d["cff-version"]
assert str(d["version"]) == sys.argv[2], (d["version"], sys.argv[2])
assert d["license"] == "MIT"
p = d["preferred-citation"]
assert p["title"].startswith("Reentrant Rigidity Transition"), p["title"]
assert [a["family-names"] for a in p["authors"]] == ["Sarkar", "Krajnc"]
PY
# the Python package states the same version (python/pyproject.toml, epivae.__version__)
grep -q "^version = \"$VER\"" "$SRC/python/pyproject.toml" || { echo "FAIL: python/pyproject.toml is not version $VER"; exit 1; }
grep -q "^__version__ = \"$VER\"" "$SRC/python/epivae/__init__.py" || { echo "FAIL: epivae.__version__ is not $VER"; exit 1; }
echo PASS
