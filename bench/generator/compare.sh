#!/bin/sh
# Compare two builds of the generator step (never run by meson test).
# Runs bench_gen_step of build A and build B alternately, REPS times each,
# on one core (taskset -c 1 when available), for N = 256 .. 16384 (sizes as
# in run.sh; --quick: up to 4096), and prints per build and N the best thread
# CPU time per melt step with its tension-update and relax-step parts.
# Alternating matters on hosts whose speed drifts from run to run: only
# numbers of one batch compare.
# Usage: bench/generator/compare.sh BUILD_A BUILD_B [REPS [--quick]]
#   (BUILD_x: a meson build directory with bench/generator/bench_gen_step built)
set -e
[ $# -ge 2 ] || { echo "usage: $0 BUILD_A BUILD_B [REPS [--quick]]" >&2; exit 2; }
A=$1/bench/generator/bench_gen_step
B=$2/bench/generator/bench_gen_step
reps=${3:-3}
for b in "$A" "$B"; do [ -x "$b" ] || { echo "$0: $b: not built (ninja -C ... bench/generator/bench_gen_step)" >&2; exit 1; }; done
pin=""
command -v taskset >/dev/null 2>&1 && pin="taskset -c 1"
sizes="16 32 64 128"
[ "$4" = "--quick" ] && sizes="16 32 64"
out=$(mktemp "${TMPDIR:-/tmp}/bench-compare.XXXXXX")
trap 'rm -f "$out"' EXIT
for n in $sizes; do
    cells=$((n * n))
    timed=$((20000 * 1024 / cells)); [ $timed -lt 1000 ] && timed=1000
    i=0
    while [ $i -lt "$reps" ]; do
        for tag in A B; do
            [ $tag = A ] && bin=$A || bin=$B
            printf '%s %s ' $tag $cells >>"$out"
            $pin "$bin" $n $n $((timed / 2)) $timed redraw xoshiro256ss-x8 >>"$out"
        done
        i=$((i + 1))
    done
done
echo "# best of $reps alternating runs (us per melt step, thread CPU time; redraw rule, xoshiro256ss-x8)"
echo "# A = $1"
echo "# B = $2"
awk '{
    key = $1 " " $2
    for (i = 3; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
    s = v["cpu_us_per_step"] + 0; o = v["ou_cpu_us_per_step"] + 0; r = v["relax_cpu_us_per_step"] + 0
    if (!(key in best) || s < best[key]) best[key] = s
    if (!(key in ou) || o < ou[key]) ou[key] = o
    if (!(key in rel) || r < rel[key]) rel[key] = r
    if (!(key in seen)) { seen[key] = 1; order[++n] = key }
} END {
    for (i = 1; i <= n; i++) { k = order[i]; split(k, p, " ")
        printf "%s N=%-6s step %8.2f  ou %7.2f  relax %7.2f\n", p[1], p[2], best[k], ou[k], rel[k] }
}' "$out"
