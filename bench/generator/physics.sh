#!/bin/sh
# Disorder d of the presets over seeds (the numbers in docs/results.md, "Samples").
# Long: one N = 1024 run is 2000-2500 time units (2-2.5e6 steps).
# Usage: bench/generator/physics.sh OUTDIR "SEEDS" "PRESETS" [extra epivae-generate options]
#   e.g. bench/generator/physics.sh /tmp/d "1 2 3 4 5" "d0.493 d0.437 d0.213"
#        bench/generator/physics.sh /tmp/dt "1 2 3" "d0.493" --dt 5e-4
#        bench/generator/physics.sh /tmp/neg "1 2 3" "d0.493" --t1-tension negate
# Needs a built tree (build/ or $EPIVAE_BUILD); prints one line per run and
# mean +- standard deviation per preset (Debian's /usr/bin/python3 with h5py).
set -e
src=$(cd "$(dirname "$0")/../.." && pwd)
gen=${EPIVAE_BUILD:-$src/build}/generator/epivae-generate
out=$1; seeds=$2; presets=$3; shift 3
mkdir -p "$out"
for p in $presets; do
    for s in $seeds; do
        "$gen" --preset "$p" --seed "$s" --quiet "$@" -o "$out/${p}_s$s.h5"
    done
done
/usr/bin/python3 - "$out" $presets <<'PYEOF'
import glob, sys
import h5py, numpy as np
out = sys.argv[1]
for p in sys.argv[2:]:
    ds, t1 = [], []
    for f in sorted(glob.glob("%s/%s_s*.h5" % (out, p))):
        a = h5py.File(f, "r").attrs
        ds.append(a["d"]); t1.append(a["t1_count"])
        print("%s seed %d: d = %.4f, T1 = %d (%s, dt %g, t1_length %g)" % (p, a["seed"], a["d"], a["t1_count"],
              a["t1_tension"].decode() if isinstance(a["t1_tension"], bytes) else a["t1_tension"], a["dt"], a["t1_length"]))
    ds = np.array(ds)
    print("%s: d = %.4f +- %.4f (sd, %d seeds; s.e. %.4f), T1 = %.3g" % (p, ds.mean(), ds.std(ddof=1) if len(ds) > 1 else 0,
          len(ds), ds.std(ddof=1) / np.sqrt(len(ds)) if len(ds) > 1 else 0, np.mean(t1)))
PYEOF
