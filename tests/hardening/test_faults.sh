#!/bin/sh
# Faults (issue 6): kill -9 at random moments never leaves a truncated file
# under the target name; a full disk and a full stdout give a clear error,
# exit 1 and no partial output.
# usage: test_faults.sh GENERATE RELAX3D ANALYZE
set -u
GEN=$(readlink -f "$1") RELAX=$(readlink -f "$2") ANA=$(readlink -f "$3")
dir=$(mktemp -d /tmp/ev_faults_XXXXXX)
mnt="$dir/full"
cleanup() { umount "$mnt" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
cd "$dir"
fail=0
bad() { echo "FAIL: $*"; fail=1; }

# --- kill -9 while a tool runs or writes ---------------------------------
"$GEN" --preset hex --nx 4 --ny 4 -o old.h5 --quiet || bad "seed file"
"$GEN" --preset d0.437 --nx 8 --ny 8 --melt-time 5 --relax-time 2 -o tissue.h5 --quiet || bad "tissue"
old_sum=$(md5sum < old.h5)
kills=0 completed=0 intact=0
i=0
while [ $i -lt 40 ]; do
  i=$((i + 1))
  cp old.h5 target.h5
  if [ $((i % 2)) -eq 0 ]; then
    "$GEN" --preset d0.437 --nx 16 --ny 16 --melt-time 6 --relax-time 2 --seed $i -o target.h5 --quiet &
  else
    "$RELAX" tissue.h5 --model projected --p0-sweep 3.6:4.2:15 --ftol 1e-8 -o target.h5 --quiet &
  fi
  pid=$!
  # a random moment within the run, or after it (0 .. 1 s)
  sleep "0.$(awk -v s=$i 'BEGIN{srand(s); printf "%03d", int(rand()*1000)}')"
  if kill -9 $pid 2>/dev/null; then kills=$((kills + 1)); else completed=$((completed + 1)); fi
  wait $pid 2>/dev/null
  if [ "$(md5sum < target.h5)" = "$old_sum" ]; then
    intact=$((intact + 1))
  elif "$ANA" target.h5 >/dev/null 2>&1; then
    : # the run finished: a whole new file
  else
    bad "kill $i left a damaged target"
  fi
  rm -f .target.h5.tmp.*   # what a killed run leaves: its hidden temporary file
done
echo "kill -9: $i runs, $kills killed (target intact: $intact), $completed finished first"

# --- a full disk ---------------------------------------------------------
mkdir -p "$mnt"
if mount -t tmpfs -o size=8k tmpfs "$mnt" 2>/dev/null; then
  if "$GEN" --preset hex --nx 32 --ny 32 -o "$mnt/t.h5" --quiet 2>err.txt; then
    bad "writing to a full disk succeeded"
  else
    rc=$?
    [ $rc -eq 1 ] || bad "full disk: exit $rc, expected 1"
    [ "$(wc -l < err.txt)" -eq 1 ] || bad "full disk: message is not one line: $(cat err.txt)"
    grep -q "$mnt/t.h5" err.txt || bad "full disk: message does not name the file: $(cat err.txt)"
    [ -z "$(ls -A "$mnt")" ] || bad "full disk: left $(ls -A "$mnt")"
    echo "full disk: $(cat err.txt)"
  fi
  if "$RELAX" tissue.h5 --model projected --p0-sweep 3.6:4.2:20 --ftol 1e-6 -o "$mnt/s.h5" --quiet 2>err.txt; then
    bad "relax3d writing to a full disk succeeded"
  else
    [ -z "$(ls -A "$mnt")" ] || bad "relax3d full disk: left $(ls -A "$mnt")"
    grep -q "$mnt/s.h5" err.txt || bad "relax3d full disk: message does not name the file: $(cat err.txt)"
  fi
  umount "$mnt"
else
  echo "full disk: cannot mount a tmpfs here (not root?): skipped"
fi
# --- a full standard output ----------------------------------------------
if [ -w /dev/full ]; then
  if "$GEN" --preset hex --nx 8 --ny 8 -o - > /dev/full 2>err.txt; then
    bad "writing to /dev/full succeeded"
  else
    [ $? -eq 1 ] || bad "full stdout: exit code"
    grep -qi "standard output" err.txt || bad "full stdout: message: $(cat err.txt)"
    echo "full stdout: $(cat err.txt)"
  fi
fi
exit $fail
