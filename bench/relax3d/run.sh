#!/bin/sh
# Benchmark of epivae-relax3d (numbers in docs/performance.md).
#   bench/relax3d/run.sh [BUILD_DIR] [SAMPLE]
# SAMPLE defaults to data/tissue_d0.437.h5 (1024 cells, d ~ 0.437) when it
# exists, else a 32x32 hexagonal lattice with every coordinate displaced
# uniformly by up to 0.1 (made with the test helper mktissue; its topology is
# that of the lattice).
#  1. 3D symmetric xi sweep 0.5 -> 2.0, 100 steps, S0 = 5.9, gamma = 0, ftol 1e-10:
#     FIRE, damped Newton (newton), L-BFGS and GSL conjugate_pr (cg) on the whole
#     sweep; explicit Euler (dt = 1e-3), FIRE and Newton on the first EULER_STEPS
#     steps (Euler is too slow for all).
#  2. projected p0 sweep 3.6 -> 4.2, 601 steps, ftol 1e-12: the same.
# METHODS (default "fire newton lbfgs cg") selects the whole-sweep methods;
# SWEEPS (default "3d proj") the sweeps.
# One core; wall and CPU time per run; converged counts from the tool's summary.
set -u
SRC=$(cd "$(dirname "$0")/../.." && pwd)
B=${1:-$SRC/build}
S=${2:-$SRC/data/tissue_d0.437.h5}
R=$B/relax3d/epivae-relax3d
EULER_STEPS=${EULER_STEPS:-3}
EULER_MAX=${EULER_MAX:-3000000}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
if [ ! -e "$S" ]; then
    echo "# $S not found: using a perturbed 32x32 lattice"
    S=$T/p32.h5
    "$B/tests/relax3d/mktissue" 32 32 "$S" 0.1 7 || exit 1
fi
echo "# sample: $S"
echo "# host: $(uname -m), $(nproc) cpus; $(date -u +%Y-%m-%dT%H:%MZ)"
run() { # label, args...
    label=$1; shift
    /usr/bin/time -f "%e %U" -o "$T/time" "$R" "$S" "$@" -o "$T/out.h5" --quiet 2> "$T/err" > /dev/null
    rc=$?
    nwarn=$(grep -c "NOT converged" "$T/err")
    set -- $(tail -n 1 "$T/time") # (a first line "Command exited with non-zero status N" when rc != 0)
    its=$(/usr/bin/python3 -c "import h5py; s=h5py.File('$T/out.h5')['sweep']; c=s['collapsed_sides'][:] if 'collapsed_sides' in s else [0]; print(int(s['iterations'][:].sum()), len(s['iterations']), int(s['converged'][:].sum()), '%.2g' % s['max_force'][:].max(), int((c > 0).sum()))" 2>/dev/null)
    printf "%-34s rc=%d wall %7.2f s cpu %7.2f s  [iterations states converged max_force with-collapsed-sides] %s  warnings %s\n" \
        "$label" "$rc" "$1" "$2" "$its" "$nwarn"
}
METHODS=${METHODS:-fire newton lbfgs cg}
SWEEPS=${SWEEPS:-3d proj}
X3="--S0 5.9 --gamma 0 --ftol 1e-10"
P2="--model projected --ftol 1e-12"
XE=$(/usr/bin/python3 -c "print(0.5 + 1.5 * ($EULER_STEPS - 1) / 99)")
PE=$(/usr/bin/python3 -c "print(3.6 + 0.6 * ($EULER_STEPS - 1) / 600)")
for sw in $SWEEPS; do
    if [ "$sw" = 3d ]; then A="$X3"; FULL="--xi-sweep 0.5:2.0:100"; FIRST="--xi-sweep 0.5:$XE:$EULER_STEPS"
    else A="$P2"; FULL="--p0-sweep 3.6:4.2:601"; FIRST="--p0-sweep 3.6:$PE:$EULER_STEPS"; fi
    for m in $METHODS; do run "$sw $m whole sweep" $A $FULL --minimizer $m; done
    for m in fire newton; do run "$sw $m first $EULER_STEPS steps" $A $FIRST --minimizer $m; done
    run "$sw euler first $EULER_STEPS steps" $A $FIRST --minimizer euler --max-steps $EULER_MAX
done
