#!/bin/sh
# One generator -> relax3d -> analyze pipeline (through pipes) under valgrind
# memcheck: no errors, no definite/indirect/possible leaks. Skipped (77)
# without valgrind.
set -u
GEN=$(readlink -f "$1") RELAX=$(readlink -f "$2") ANA=$(readlink -f "$3")
command -v valgrind >/dev/null 2>&1 || { echo "valgrind not installed: skipped"; exit 77; }
[ "${EPIVAE_SANITIZE:-0}" = 1 ] && { echo "sanitizer build: valgrind does not run ASan binaries: skipped"; exit 77; }
dir=$(mktemp -d /tmp/ev_vg_XXXXXX)
trap 'rm -rf "$dir"' EXIT
vg="valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible --show-leak-kinds=definite,indirect,possible --track-origins=yes -q"
$vg --log-file="$dir/gen.vg" "$GEN" --preset d0.437 --nx 6 --ny 6 --melt-time 2 --relax-time 1 --seed 2 -o - --quiet \
  | $vg --log-file="$dir/relax.vg" "$RELAX" - --model projected --p0-sweep 3.7:4.0:4 --ftol 1e-8 -o - --quiet \
  | $vg --log-file="$dir/ana.vg" "$ANA" - > "$dir/summary.txt"
rc=$?
status=0
for t in gen relax ana; do
  if [ -s "$dir/$t.vg" ]; then echo "valgrind reports for $t:"; cat "$dir/$t.vg"; status=1; fi
done
[ $rc -eq 0 ] || { echo "pipeline exit $rc"; status=1; }
grep -q "q_min" "$dir/summary.txt" || { echo "no analysis summary"; status=1; }
[ $status -eq 0 ] && echo "valgrind memcheck: generate | relax3d | analyze: no errors, no leaks"
exit $status
