#!/bin/sh
# find_package(epivae) from a CMake project: `meson install --destdir D`, then a three-line
# CMakeLists.txt that builds count_cells.c against epivae::epivae with CMAKE_PREFIX_PATH at the
# installed prefix; the program reads a tissue through the installed library. Skipped (77)
# without cmake (Debian: cmake).
set -eu
B=${EPIVAE_BUILD:?}; SRC=${EPIVAE_SOURCE:?}; VER=${EPIVAE_VERSION:?}; PREFIX=${EPIVAE_PREFIX:?}
command -v cmake >/dev/null 2>&1 || { echo "SKIP: no cmake"; exit 77; }
case ${EPIVAE_SANITIZE:-none} in none|'') ;; *) echo "SKIP: sanitized build (the program needs its runtime)"; exit 77 ;; esac
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
meson install -C "$B" --destdir "$W/root" --no-rebuild >"$W/install.log" 2>&1 \
  || { cat "$W/install.log"; fail "meson install --destdir"; }
mkdir "$W/proj"
cp "$SRC/tests/package/count_cells.c" "$W/proj/"
cat >"$W/proj/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.13)
project(count_cells C)
find_package(epivae 0.1 REQUIRED)
add_executable(count_cells count_cells.c)
target_link_libraries(count_cells PRIVATE epivae::epivae)
CM
cmake -S "$W/proj" -B "$W/pb" -DCMAKE_PREFIX_PATH="$W/root$PREFIX" >"$W/cmake.log" 2>&1 \
  || { cat "$W/cmake.log"; fail "cmake configure with find_package(epivae)"; }
grep -q "epivae_DIR:PATH=$W/root$PREFIX/" "$W/pb/CMakeCache.txt" || fail "find_package found an epivae outside the installed tree"
cmake --build "$W/pb" >"$W/build.log" 2>&1 || { cat "$W/build.log"; fail "cmake --build"; }
# the version file refuses another major version
sed -i 's/find_package(epivae 0.1 REQUIRED)/find_package(epivae 99 REQUIRED)/' "$W/proj/CMakeLists.txt"
cmake -S "$W/proj" -B "$W/pb99" -DCMAKE_PREFIX_PATH="$W/root$PREFIX" >/dev/null 2>&1 \
  && fail "find_package(epivae 99) accepted version $VER"
GOT=$(LD_LIBRARY_PATH=$(dirname "$(find "$W/root" -name "libepivae.so.$VER" | head -1)") "$W/pb/count_cells" "$SRC/data/tissue_d0.437.h5") \
  || fail "count_cells built by CMake does not run"
WANT=$(/usr/bin/python3 -c 'import sys, h5py; print(len(h5py.File(sys.argv[1], "r")["cells/offset"]) - 1)' "$SRC/data/tissue_d0.437.h5")
[ "$GOT" = "$VER $WANT" ] || fail "count_cells printed '$GOT', want '$VER $WANT'"
echo "PASS: find_package(epivae) $VER from $PREFIX under a destdir; count_cells: $GOT"
