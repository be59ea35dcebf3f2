#!/usr/bin/env bash
# Build epivae in BUILD (default build/) and run the whole test suite.
# Ends with one line "N passed, M failed"; exit 0 only if nothing failed.
#   scripts/test.sh                 # normal build
#   EPIVAE_SANITIZE=1 scripts/test.sh   # AddressSanitizer + UBSan build in build-asan/
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash scripts/install-deps.sh || { echo "dependency installation failed"; echo "0 passed, 1 failed"; exit 1; }
opts=()
build=${BUILD:-build}
if [ "${EPIVAE_SANITIZE:-0}" = 1 ]; then
  build=${BUILD:-build-asan}
  opts=(-Db_sanitize=address,undefined -Db_lundef=false)
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$top/tests/lsan.supp:print_suppressions=0}
fi
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" "${opts[@]}" >/dev/null || { echo "meson setup failed"; echo "0 passed, 1 failed"; exit 1; }
fi
if ! ninja -C "$build" >"$build/ninja.log" 2>&1; then
  tail -40 "$build/ninja.log"
  echo "build failed"
  echo "0 passed, 1 failed"
  exit 1
fi
meson test -C "$build" --print-errorlogs --num-processes 2 ${EPIVAE_TEST_ARGS:-} >"$build/test.log" 2>&1
rc=$?
grep -E '^ *[0-9]+/[0-9]+ ' "$build/test.log"
[ $rc -eq 0 ] || sed -n '/^Summary of Failures/,$p' "$build/test.log" | head -60
/usr/bin/python3 - "$build/meson-logs/testlog.json" <<'PY'
import json, sys
ok = bad = skip = 0
for line in open(sys.argv[1]):
    r = json.loads(line)["result"]
    if r in ("OK", "EXPECTEDFAIL"): ok += 1
    elif r == "SKIP": skip += 1
    else: bad += 1
print(f"{ok} passed, {bad} failed" + (f", {skip} skipped" if skip else ""))
PY
exit $rc
