#!/bin/sh
# epivae-xdmf on a tissue: the XDMF and its data check out (check_xdmf.py);
# where ParaView is installed, pvpython opens it and counts the cells.
set -eu
write_sample=$1 xdmf=$2 check=$3
dir=$(mktemp -d /tmp/ev_xdmf_XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$write_sample" "$dir/t.h5" 8 8
/usr/bin/python3 "$xdmf" "$dir/t.h5"
/usr/bin/python3 "$check" "$dir/t.xdmf" 64
# bad input: clear message, exit 1
if /usr/bin/python3 "$xdmf" /etc/passwd 2>"$dir/err"; then echo "accepted a text file"; exit 1; fi
grep -q "/etc/passwd" "$dir/err"
if command -v pvpython >/dev/null 2>&1; then
  cat > "$dir/pv.py" <<'PY'
import sys
from paraview.simple import OpenDataFile
r = OpenDataFile(sys.argv[1]); r.UpdatePipeline()
print(r.GetDataInformation().GetNumberOfCells())
PY
  n=$(timeout 120 pvpython --force-offscreen-rendering "$dir/pv.py" "$dir/t.xdmf" 2>/dev/null | tail -1)
  [ "$n" = 64 ] || { echo "ParaView reads $n cells, expected 64"; exit 1; }
  echo "ParaView opens it: $n cells"
fi
# VTK for meshio: a tissue as .vtu, a sweep as .pvd; read back by meshio (check_vtu.py; skipped without it)
relax=${EPIVAE_BUILD:?}/relax3d/epivae-relax3d
"$relax" "$dir/t.h5" --model projected --p0-sweep 3.7:3.9:3 --perturb 1e-3 --quiet -o "$dir/s.h5"
/usr/bin/python3 "$xdmf" "$dir/t.h5" -o "$dir/t.vtu" --quiet
/usr/bin/python3 "$xdmf" "$dir/s.h5" -o "$dir/s.pvd" --quiet
/usr/bin/python3 "$(dirname "$check")/check_vtu.py" "$dir/t.h5" "$dir/t.vtu" "$dir/s.h5" "$dir/s.pvd" "${EPIVAE_SOURCE:?}" \
  || { rc=$?; [ "$rc" = 77 ] || exit "$rc"; }
