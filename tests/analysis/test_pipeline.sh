#!/bin/sh
# End to end through pipes, the real tools: hexagonal lattice (4x4) ->
# projected p0 sweep with bisection refinement -> epivae-analyze.
# Asserts q_min = q6 within 1e-6 and q* = q6 within 1e-4 (Fig. S2, hexagons).
# usage: test_pipeline.sh EPIVAE_GENERATE EPIVAE_RELAX3D EPIVAE_ANALYZE
set -u
G=$1 R=$2 A=$3
# (the generator step writes a file: its '-o -' image was unreadable when this
# test was written; relax3d and analyze pass the sweep through a pipe)
D=$(mktemp -d /tmp/ev_test_pipe_XXXXXX)
trap 'rm -rf "$D"' EXIT
"$G" --preset hex --nx 4 --ny 4 --quiet -o "$D/hex.h5" || { echo "FAIL: generator"; exit 1; }
out=$("$R" "$D/hex.h5" --model projected --p0-sweep 3.6:4.2:13 --refine 1e-5 --perturb 0.01 --quiet -o - |
      "$A" -) || { echo "FAIL: pipeline exit status"; exit 1; }
echo "$out" | grep -E '^(nc|d|q_min|q_star|q_star_lower|q_star_err|n_unconverged|n_refined):'
val() { echo "$out" | sed -n "s/^$1: //p" | head -n 1; }
awk -v m="$(val q_min)" -v s="$(val q_star)" -v u="$(val n_unconverged)" 'BEGIN {
    q6 = 3.7224194364083982; f = 0
    if (!(m - q6 <= 1e-6 && q6 - m <= 1e-6)) { print "FAIL: q_min " m; f = 1 }
    if (!(s - q6 <= 1e-4 && q6 - s <= 1e-4)) { print "FAIL: q* " s; f = 1 }
    if (u != 0) { print "FAIL: unconverged steps " u; f = 1 }
    exit f }' && echo "ok: q_min and q* of the hexagonal lattice from the real pipeline"
