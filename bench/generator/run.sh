#!/bin/sh
# Generator benchmark (never run by meson test). Builds an optimised copy
# (buildtype=release, -O3) in build-bench/ and reports, on one core:
#   1. the time per melt step (sigma = 0.5, T1s on) for N = 256 .. 16384,
#      as wall time and as thread CPU time (CPU time is the honest number
#      when other processes share the cores), the OU share and the relax
#      step (sigma = 0, no random numbers);
#   2. the two random generators at N = 1024;
#   3. the wall time of the whole d0.213 preset (2.5e6 steps) at N = 1024.
# Usage: bench/generator/run.sh [--quick]   (--quick skips 3 and N = 16384)
set -e
src=$(cd "$(dirname "$0")/../.." && pwd)
bdir=$src/build-bench
[ -d "$bdir" ] || meson setup "$bdir" "$src" --buildtype=release >/dev/null
ninja -C "$bdir" bench/generator/bench_gen_step generator/epivae-generate >/dev/null
B=$bdir/bench/generator/bench_gen_step
echo "# host: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# 1. per-step cost vs N (melt, zero rule, default generator xoshiro256ss-x8)"
sizes="16 32 64 128"
[ "$1" = "--quick" ] && sizes="16 32 64"
for n in $sizes; do
    cells=$((n * n))
    timed=$((20000 * 1024 / cells)); [ $timed -lt 1000 ] && timed=1000
    "$B" $n $n $((timed / 2)) $timed zero xoshiro256ss-x8
done
echo "# 2. generators at N = 1024 (the last: xoshiro256ss-x8 without its AVX-512 loop)"
"$B" 32 32 10000 20000 zero xoshiro256ss-x8
"$B" 32 32 10000 20000 zero xoshiro256ss
"$B" 32 32 10000 20000 zero gsl-taus2
EPIVAE_NO_AVX512=1 "$B" 32 32 10000 20000 zero xoshiro256ss-x8
echo "# T1 rules at N = 1024 (T1s per step in the melt)"
for r in keep redraw negate; do "$B" 32 32 10000 20000 $r xoshiro256ss-x8; done
if [ "$1" != "--quick" ]; then
    echo "# 3. whole d0.213 preset at N = 1024 (2500 time units = 2.5e6 steps)"
    out=$(mktemp "${TMPDIR:-/tmp}/bench-d0213.XXXXXX.h5")
    /usr/bin/time -f "wall %e s, user %U s" "$bdir/generator/epivae-generate" --preset d0.213 -o "$out" --quiet
    rm -f "$out"
fi
