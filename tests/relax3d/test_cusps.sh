#!/bin/sh
# Collapsed sides resolved as vertices of degree 4: test_cusps on an 8x8
# disordered tissue made here (the d0.437 preset with a short protocol: its
# sweeps collapse sides near the crossings; 1 s).
set -u
B=${EPIVAE_BUILD:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$B/generator/epivae-generate" --preset d0.437 --nx 8 --ny 8 --seed 1 --melt-time 200 --relax-time 200 \
    -o "$T/t.h5" --quiet || { echo "cannot make the tissue"; exit 1; }
exec "$B/tests/relax3d/test_cusps" "$T/t.h5"
