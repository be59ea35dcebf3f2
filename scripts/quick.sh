#!/usr/bin/env bash
# The main job, quick: install what is missing, build, and run the quick
# reproduction (workflow/ with the `quick` configuration: small tissues, short
# protocols, coarse sweeps; figures in figures/, numbers in figures/values.md).
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash scripts/install-deps.sh
[ -f build/build.ninja ] || meson setup build >/dev/null
ninja -C build >/dev/null
cores=${CORES:-2}
if [ -f workflow/Snakefile ]; then
  exec snakemake -s workflow/Snakefile --configfile workflow/config/quick.yaml --cores "$cores" "$@"
fi
# Until the workflow lands: a small disordered tissue and its summary.
mkdir -p out
./build/generator/epivae-generate --preset d0.437 --nx 16 --ny 16 --seed 1 -o out/quick_d0.437.h5
if [ -x build/analysis/epivae-analyze ]; then ./build/analysis/epivae-analyze out/quick_d0.437.h5; fi
