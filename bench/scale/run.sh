#!/usr/bin/env bash
# Scale benchmark (issue 6): time per step and peak memory of the generator
# and the relaxer from N = 256 to 65536 cells, on one core.
#   bench/scale/run.sh [BUILD] [MAX_SIDE]     (default build/, 256 -> 256x256 = 65536 cells)
# Prints a table (user CPU time, so a loaded machine does not inflate it): N,
# generator us/step (melt, T1s on), generator peak RSS,
# relax3d (3D VAE, FIRE) us/iteration, relax3d peak RSS, bytes per cell.
set -eu
B=${1:-build}
max=${2:-256}
tmp=$(mktemp -d /tmp/ev_scale_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
printf "%8s %12s %10s %14s %10s %10s %10s\n" N gen_us/step gen_MiB relax_us/iter relax_MiB gen_B/cell relax_B/cell
side=16
while [ $side -le $max ]; do
  n=$((side * side))
  # generator: 2 time units of melt (2000 steps at dt = 1e-3), no relax
  /usr/bin/time -f "%U %M" -o "$tmp/gen.time" taskset -c 0 "$B/generator/epivae-generate" --preset d0.437 \
    --nx $side --ny $side --melt-time 2 --relax-time 0 --quench-rate inf --seed 1 -o "$tmp/t.h5" --quiet
  read -r gsec gkb < "$tmp/gen.time"
  # relaxer: one 3D state, a fixed number of FIRE iterations (not converged on purpose)
  /usr/bin/time -f "%U %M" -o "$tmp/rel.time" taskset -c 0 "$B/relax3d/epivae-relax3d" "$tmp/t.h5" --xi 1.0 \
    --S0 5.9 --max-steps 2000 --ftol 1e-300 -o "$tmp/s.h5" --quiet 2>/dev/null || true
  read -r rsec rkb < "$tmp/rel.time"
  iters=$(/usr/bin/python3 -c "import h5py,sys; f=h5py.File(sys.argv[1]); print(int(f['sweep/iterations'][-1]))" "$tmp/s.h5" 2>/dev/null || echo 2000)
  awk -v n=$n -v gs=$gsec -v gk=$gkb -v rs=$rsec -v rk=$rkb -v it=$iters 'BEGIN{
    printf "%8d %12.1f %10.1f %14.1f %10.1f %10.0f %10.0f\n", n, gs/2000*1e6, gk/1024, rs/it*1e6, rk/1024, gk*1024/n, rk*1024/n }'
  if [ $side -lt $max ]; then prev_g=$gkb prev_r=$rkb prev_n=$n; fi
  side=$((side * 2))
done
echo "(user CPU time, including start-up and output; gen: 2000 steps; relax: $iters iterations;"
echo " B/cell = peak RSS / N, dominated by the ~14 MiB start-up at small N: see the slope)"
echo "memory slope between the two largest N: gen $(awk -v a=$prev_g -v b=$gkb -v n1=$prev_n -v n2=$n 'BEGIN{printf "%.0f", (b-a)*1024/(n2-n1)}') B/cell, relax $(awk -v a=$prev_r -v b=$rkb -v n1=$prev_n -v n2=$n 'BEGIN{printf "%.0f", (b-a)*1024/(n2-n1)}') B/cell"
