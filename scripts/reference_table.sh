#!/usr/bin/env bash
# The reference-sample table (issue 4): projected p0 sweeps with bisection
# on the samples in data/, analyzed together; plus the sample-to-sample
# spread of q_min and q* over extra seeds at d ~ 0.437.
#   scripts/reference_table.sh [OUTDIR] [NSEEDS]
# Writes OUTDIR/table.tsv (one row a sample) and prints it.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
B=$top/build
out=${1:-$top/results/reference}
nseeds=${2:-0}
mkdir -p "$out"
sweep() { # tissue -> sweep file
  local in=$1 name=$2 extra=${3:-}
  [ -f "$out/$name-p0sweep.h5" ] && return 0
  "$B/relax3d/epivae-relax3d" "$in" --model projected --p0-sweep 3.70:4.10:41 --refine 2.5e-3 \
    --threshold 1e-8 --ftol 1e-10 --max-steps 300000 $extra -o "$out/$name-p0sweep.h5" --quiet
}
sweep "$top/data/tissue_hex.h5" hex "--perturb 1e-3"
for d in 0.493 0.437 0.213; do sweep "$top/data/tissue_d$d.h5" "d$d"; done
files=("$out"/hex-p0sweep.h5 "$out"/d0.493-p0sweep.h5 "$out"/d0.437-p0sweep.h5 "$out"/d0.213-p0sweep.h5)
for s in $(seq 2 $((nseeds + 1))); do
  [ -f "$out/seed$s.h5" ] || "$B/generator/epivae-generate" --preset d0.437 --seed $s -o "$out/seed$s.h5" --quiet
  sweep "$out/seed$s.h5" "d0.437-seed$s"
  files+=("$out/d0.437-seed$s-p0sweep.h5")
done
"$B/analysis/epivae-analyze" --table --threshold 1e-8 "${files[@]}" > "$out/table.tsv"
cat "$out/table.tsv"
