#!/bin/sh
# `meson install --destdir D`, then the installed package used as a user would: the versioned
# library and its soname, the public headers (each compiles alone, no private one installed),
# epivae.pc, a small C program built with `pkg-config --cflags --libs epivae` that reads a tissue
# through the installed library, the five tools, the man pages (when help2man was found) and the
# bash completions (every long option of a tool's --help is in its completion, which completes).
set -eu
B=${EPIVAE_BUILD:?}; SRC=${EPIVAE_SOURCE:?}; VER=${EPIVAE_VERSION:?}
PREFIX=${EPIVAE_PREFIX:?}; LIBDIR=${EPIVAE_LIBDIR:?}; INCDIR=${EPIVAE_INCLUDEDIR:?}
BINDIR=${EPIVAE_BINDIR:?}; MANDIR=${EPIVAE_MANDIR:?}; DATADIR=${EPIVAE_DATADIR:?}
CC=${EPIVAE_CC:-cc}; HELP2MAN=${EPIVAE_HELP2MAN:-no}
# built with -Db_sanitize=...: the program links the same runtime, first (as meson's own targets do)
case ${EPIVAE_SANITIZE:-none} in none|'') ;; *) CC="$CC -fsanitize=$EPIVAE_SANITIZE" ;; esac
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
D=$W/root
fail() { echo "FAIL: $*"; exit 1; }
under() { case $1 in /*) echo "$D$1" ;; *) echo "$D$PREFIX/$1" ;; esac; }

meson install -C "$B" --destdir "$D" --no-rebuild >"$W/install.log" 2>&1 \
  || { cat "$W/install.log"; fail "meson install --destdir"; }
L=$(under "$LIBDIR"); I=$(under "$INCDIR")/epivae; BIN=$(under "$BINDIR")
MAN=$(under "$MANDIR")/man1; COMP=$(under "$DATADIR")/bash-completion/completions

# the library: versioned file, soname from the major version, the development link
MAJOR=${VER%%.*}
[ -f "$L/libepivae.so.$VER" ] || fail "no $L/libepivae.so.$VER"
[ "$(readlink "$L/libepivae.so.$MAJOR")" = "libepivae.so.$VER" ] || fail "libepivae.so.$MAJOR is not a link to libepivae.so.$VER"
[ "$(readlink "$L/libepivae.so")" = "libepivae.so.$MAJOR" ] || fail "libepivae.so is not a link to libepivae.so.$MAJOR"
readelf -d "$L/libepivae.so.$VER" | grep -q "SONAME.*\[libepivae.so.$MAJOR\]" || fail "soname is not libepivae.so.$MAJOR"

# the headers: every header epivae.h includes (recursively, quoted includes) is installed,
# the solvers' internals are not
[ -f "$I/epivae.h" ] || fail "no $I/epivae.h"
for h in $(grep -ho '#include "[^"]*"' "$I"/*.h | sed 's/.*"\(.*\)"/\1/' | sort -u); do
  [ -f "$I/$h" ] || fail "installed headers include $h, which is not installed"
done
for h in "$I"/*_impl.h "$I"/qn_pairs.h; do
  [ -e "$h" ] && fail "private header $(basename "$h") installed"
done

# pkg-config finds the destdir copy (the .pc is relocatable: paths from its own place)
export PKG_CONFIG_PATH="$L/pkgconfig"
[ "$(pkg-config --modversion epivae)" = "$VER" ] || fail "pkg-config --modversion epivae is not $VER"
CFLAGS=$(pkg-config --cflags epivae); LIBS=$(pkg-config --libs epivae)
names() { # names FLAG DIR WORDS...: one of WORDS is FLAG followed by DIR (after resolving ..)
  f=$1; d=$(realpath "$2"); shift 2
  for w in "$@"; do case $w in "$f"*) [ "$(realpath -m "${w#"$f"}")" = "$d" ] && return 0 ;; esac; done
  return 1
}
# shellcheck disable=SC2086
names -I "$I" $CFLAGS || fail "pkg-config --cflags epivae ($CFLAGS) does not name $I"
# shellcheck disable=SC2086
names -L "$L" $LIBS || fail "pkg-config --libs epivae ($LIBS) does not name $L"

# each installed header compiles on its own, as C11 without warnings
for h in "$I"/*.h; do
  printf '#include <%s>\n' "$(basename "$h")" >"$W/one.c"
  # shellcheck disable=SC2086
  $CC -std=c11 -Wall -Wextra -Werror -fsyntax-only $CFLAGS "$W/one.c" 2>"$W/cc.log" \
    || { cat "$W/cc.log"; fail "$(basename "$h") does not compile alone"; }
done

# the installed tools run from the installed tree as they are, with no LD_LIBRARY_PATH: their
# RUNPATH is relative to their own place ($ORIGIN), and the destdir tree is a prefix outside the
# system paths
for t in epivae-generate epivae-relax3d epivae-analyze; do
  readelf -d "$BIN/$t" | grep -q 'RUNPATH.*\[\$ORIGIN/' || fail "installed $t has no \$ORIGIN-relative RUNPATH"
  got=$(env -u LD_LIBRARY_PATH ldd "$BIN/$t" | sed -n "s/.*libepivae.so.$MAJOR => \([^ ]*\) .*/\1/p")
  [ -n "$got" ] && [ "$(realpath "$got")" = "$(realpath "$L/libepivae.so.$VER")" ] \
    || fail "installed $t, run without LD_LIBRARY_PATH, loads '$got', not the installed libepivae"
  v=$(env -u LD_LIBRARY_PATH "$BIN/$t" --version) || fail "installed $t --version does not run without LD_LIBRARY_PATH"
  case $v in "$t $VER"|"$t $VER ("*")") ;; *) fail "installed $t --version printed '$v'" ;; esac
done

# the installed Python tools run the package meson installed beside them (no pip, no PYTHONPATH),
# and epivae-import validates with the epivae-analyze of the same bin/
PYPKG=$(find "$D" -path '*-packages/epivae/importer.py' | head -1)
[ -n "$PYPKG" ] || fail "the Python package epivae is not installed under the prefix"
for f in "$SRC"/python/epivae/*.py; do
  [ -f "$(dirname "$PYPKG")/$(basename "$f")" ] || fail "python/epivae/$(basename "$f") is not installed (tools/meson.build)"
done
for t in epivae-import epivae-xdmf; do
  v=$(cd "$W" && env -u LD_LIBRARY_PATH -u PYTHONPATH "$BIN/$t" --version) || fail "installed $t --version fails"
  [ "$v" = "$t $VER" ] || fail "installed $t --version printed '$v'"
done
/usr/bin/python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); import epivae
t = epivae.read_tissue(sys.argv[2]); epivae.write_text(sys.argv[3], t.box, t.positions, t.cells)' \
  "$SRC/python" "$SRC/data/tissue_hex.h5" "$W/t.txt"
(cd "$W" && env -u LD_LIBRARY_PATH -u PYTHONPATH -u EPIVAE_BUILD PATH=/usr/bin:/bin "$BIN/epivae-import" t.txt -o t.h5 --progress) \
  2>"$W/import.log" || { cat "$W/import.log"; fail "installed epivae-import t.txt"; }
grep -q "validated by $BIN/epivae-analyze" "$W/import.log" || { cat "$W/import.log"; fail "installed epivae-import did not validate with $BIN/epivae-analyze"; }

# a user's program: build, link against the installed library, run
# shellcheck disable=SC2086
$CC -std=c11 -Wall -Wextra -Werror -o "$W/count_cells" "$SRC/tests/package/count_cells.c" $CFLAGS $LIBS \
  2>"$W/cc.log" || { cat "$W/cc.log"; fail "count_cells.c does not build with pkg-config --cflags --libs epivae"; }
export LD_LIBRARY_PATH="$L"
ldd "$W/count_cells" | grep -q "libepivae.so.$MAJOR => $(realpath "$L")/" || fail "count_cells does not load the installed libepivae"
DATA=$SRC/data/tissue_d0.437.h5
GOT=$("$W/count_cells" "$DATA") || fail "count_cells $DATA"
WANT=$(/usr/bin/python3 -c 'import sys, h5py; print(len(h5py.File(sys.argv[1], "r")["cells/offset"]) - 1)' "$DATA")
[ "$GOT" = "$VER $WANT" ] || fail "count_cells printed '$GOT', want '$VER $WANT'"
"$W/count_cells" "$SRC/README.md" >/dev/null 2>&1 && fail "count_cells accepted a file that is not HDF5"

# the same program as C++ (epivae.h declares the library with C linkage for C++), where c++ exists
if command -v c++ >/dev/null 2>&1; then
  CXX=c++
  case ${EPIVAE_SANITIZE:-none} in none|'') ;; *) CXX="$CXX -fsanitize=$EPIVAE_SANITIZE" ;; esac
  # shellcheck disable=SC2086
  $CXX -x c++ -std=c++17 -Wall -Wextra -Werror -o "$W/count_cells_cxx" "$SRC/tests/package/count_cells.c" $CFLAGS $LIBS \
    2>"$W/cxx.log" || { cat "$W/cxx.log"; fail "count_cells.c does not build as C++ against the installed headers"; }
  GOT_CXX=$("$W/count_cells_cxx" "$DATA") || fail "count_cells (C++) $DATA"
  [ "$GOT_CXX" = "$GOT" ] || fail "count_cells (C++) printed '$GOT_CXX', want '$GOT'"
fi

# the tools
for t in epivae-generate epivae-relax3d epivae-analyze epivae-xdmf epivae-import; do
  [ -x "$BIN/$t" ] || fail "$t not installed executable in $BIN"
done
for t in epivae-generate epivae-relax3d epivae-analyze; do
  ldd "$BIN/$t" | grep -q "libepivae.so.$MAJOR => $(realpath "$L")/" || fail "installed $t does not load the installed libepivae"
  case "$("$BIN/$t" --version)" in  # "TOOL VERSION" or "TOOL VERSION (git describe)"
    "$t $VER"|"$t $VER ("*")") ;;
    *) fail "installed $t --version is not '$t $VER' (or '$t $VER (describe)')" ;;
  esac
done

# man pages, made from --help when help2man was there at build time
if [ "$HELP2MAN" = yes ]; then
  for t in epivae-generate epivae-relax3d epivae-analyze epivae-xdmf epivae-import; do
    [ -f "$MAN/$t.1" ] || fail "no man page $MAN/$t.1"
    grep -q "^\.TH $(echo "$t" | tr '[:lower:]' '[:upper:]') \"1\" .* \"$t $VER\"" "$MAN/$t.1" || fail "$t.1 has no .TH line for $t $VER"
    grep -q "^\.SH SYNOPSIS$" "$MAN/$t.1" && grep -q "^\.SH OPTIONS$" "$MAN/$t.1" || fail "$t.1 lacks SYNOPSIS or OPTIONS"
  done
  grep -q -- 'p0\\-sweep' "$MAN/epivae-relax3d.1" || fail "epivae-relax3d.1 does not describe --p0-sweep"
fi

# bash completions: every long option of each tool's --help, and they complete
for t in epivae-generate epivae-relax3d epivae-analyze epivae-import epivae-xdmf; do
  c=$COMP/$t
  [ -f "$c" ] || fail "no completion $c"
  bash -n "$c" || fail "$c is not valid bash"
  words=$(sed -n 's/.*compgen -W "\(--[^"]*\)".*/\1/p' "$c")
  [ -n "$words" ] || fail "$c lists no options"
  # the options of the option list (lines that start with one), not the prose's "--opt=value"
  for o in $("$BIN/$t" --help | grep -E '^[[:space:]]+-' | grep -o -- '--[A-Za-z0-9][A-Za-z0-9-]*' | sort -u); do
    case " $words " in *" $o "*) ;; *) fail "$t --help names $o, its completion does not" ;; esac
  done
  case " $words " in *" --opt "*) fail "$c offers --opt, a word of the help's prose" ;; esac
  fn=_$(echo "$t" | tr - _)
  got=$(bash -c '. "$1"; COMP_WORDS=("$2" --ver); COMP_CWORD=1; '"$fn"'; echo "${COMPREPLY[*]}"' sh "$c" "$t")
  [ "$got" = "--version" ] || fail "$t --ver<TAB> completes to '$got'"
done
got=$(bash -c '. "$1"; COMP_WORDS=(epivae-import x.h5 --from ""); COMP_CWORD=3; _epivae_import; echo "${COMPREPLY[*]}"' sh "$COMP/epivae-import")
[ "$got" = "tyssue cellgpu text" ] || fail "epivae-import --from <TAB> completes to '$got'"
got=$(bash -c '. "$1"; COMP_WORDS=(epivae-relax3d x.h5 --model ""); COMP_CWORD=3; _epivae_relax3d; echo "${COMPREPLY[*]}"' sh "$COMP/epivae-relax3d")
[ "$got" = "vae projected" ] || fail "epivae-relax3d --model <TAB> completes to '$got'"
got=$(bash -c '. "$1"; COMP_WORDS=(epivae-generate --preset d0.2); COMP_CWORD=2; _epivae_generate; echo "${COMPREPLY[*]}"' sh "$COMP/epivae-generate")
[ "$got" = "d0.213" ] || fail "epivae-generate --preset d0.2<TAB> completes to '$got'"
echo "PASS: installed $(find "$D" -type f | wc -l) files; count_cells: $GOT"
