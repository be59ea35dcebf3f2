#!/bin/sh
# Build the libFuzzer harnesses with clang (ASan + UBSan) straight from the
# core sources and run each for SECONDS (default 30). Exit 77 (skip) when
# clang or its fuzzer runtime is missing. Crashes are kept in $OUT (default
# /tmp/epivae-fuzz) for a look.
#   tests/fuzz/run_fuzz.sh [SECONDS]          # bounded run (CI)
#   tests/fuzz/run_fuzz.sh 3600               # the longer run, on demand
set -eu
secs=${1:-30}
src=$(cd "$(dirname "$0")/../.." && pwd)
out=${OUT:-/tmp/epivae-fuzz}
command -v clang >/dev/null 2>&1 || { echo "clang not found: skipped"; exit 77; }
mkdir -p "$out"
flags="-g -O1 -std=c11 -D_POSIX_C_SOURCE=200809L -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined"
inc="-I$src/core $(pkg-config --cflags gsl hdf5 2>/dev/null || true)"
libs="$(pkg-config --libs gsl fftw3 hdf5) -lhdf5_serial_hl -lm"
core=$(ls "$src"/core/*.c)
status=0
for h in fuzz_tissue_arrays fuzz_tissue_image; do
  if ! clang $flags $inc -o "$out/$h" "$src/tests/fuzz/$h.c" $core $libs 2>"$out/$h.build.log"; then
    if grep -q "fuzzer" "$out/$h.build.log"; then echo "no libFuzzer runtime: skipped"; exit 77; fi
    cat "$out/$h.build.log"; exit 1
  fi
  mkdir -p "$out/$h.corpus"
  seeds="$src/tests/fuzz/seeds"
  [ -d "$seeds" ] && [ "$h" = fuzz_tissue_image ] && cp "$seeds"/*.h5 "$out/$h.corpus/" 2>/dev/null || true
  log="$out/$h.log"
  if (cd "$out" && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$src/tests/lsan.supp "./$h" -max_total_time="$secs" -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 "$h.corpus" >"$log" 2>&1); then
    echo "$h: $(grep -E 'stat::number_of_executed_units' "$log" | awk '{print $2}') executions, no crash"
  else
    echo "$h: CRASH (see $log)"; tail -30 "$log"; status=1
  fi
done
exit $status
