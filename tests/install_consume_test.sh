#!/usr/bin/env bash
# Installs the build tree into a fresh prefix and builds tests/consumer against it twice:
#   1. as a CMake project: find_package(tetmesh REQUIRED) + tetmesh::tetmesh
#   2. with `cc $(pkg-config --cflags --libs tetmesh)`
# then runs both (LD_LIBRARY_PATH = prefix lib, no RPATH into the build tree needed).
# Also checks the installed layout: header, SOVERSION links, package and version files.
#
# usage: install_consume_test.sh BUILD_DIR WORK_DIR [C_COMPILER [SAN_FLAGS]]
#   C_COMPILER  compiler of the tetmesh build (the consumer uses the same one)
#   SAN_FLAGS   sanitizer flags of a sanitizer build, e.g. "-fsanitize=address,undefined"
set -euo pipefail

build=${1:?usage: install_consume_test.sh BUILD_DIR WORK_DIR [C_COMPILER [SAN_FLAGS]]}
work=${2:?usage: install_consume_test.sh BUILD_DIR WORK_DIR [C_COMPILER [SAN_FLAGS]]}
cc=${3:-cc}
san=${4:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

fail() { echo "install_consume: FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

echo "== cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }

# Where GNUInstallDirs put the library (lib, lib64 or lib/<multiarch>).
pc=$(find "$prefix" -name tetmesh.pc -path '*/pkgconfig/*' | head -n 1)
[[ -n "$pc" ]] || fail "no tetmesh.pc installed"
libdir=$(dirname "$(dirname "$pc")")
[[ -f "$prefix/include/tetmesh.h" ]] || fail "header not installed in include/"
[[ -f "$libdir/libtetmesh.so.0.1.0" || -n "$(ls "$libdir"/libtetmesh.so.*.*.* 2>/dev/null)" ]] ||
  fail "no versioned libtetmesh.so.X.Y.Z in $libdir"
[[ -L "$libdir/libtetmesh.so" && -L "$libdir/libtetmesh.so.0" ]] ||
  fail "SOVERSION symlinks libtetmesh.so -> libtetmesh.so.0 -> ... missing in $libdir"
for f in tetmeshConfig.cmake tetmeshConfigVersion.cmake tetmeshTargets.cmake; do
  [[ -f "$libdir/cmake/tetmesh/$f" ]] || fail "$libdir/cmake/tetmesh/$f not installed"
done
# The package must stand alone: no build- or source-tree path, no engine target.
if grep -rn -e "$build" -e "$(cd "$here/.." && pwd)" -e tetmesh_core "$libdir/cmake/tetmesh" "$pc"; then
  fail "installed package files name the build/source tree or tetmesh_core"
fi
echo "installed: $(cd "$prefix" && find . -type f -o -type l | sort | tr '\n' ' ')"

export LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"

echo "== find_package(tetmesh) consumer"
cmake -S "$here/consumer" -B "$work/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release -DSAN_FLAGS="$san" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
  > "$work/consumer-configure.log" 2>&1 ||
  { cat "$work/consumer-configure.log"; fail "consumer configure"; }
grep -q "$prefix" "$work/consumer-build/CMakeCache.txt" || fail "tetmesh not found in $prefix"
cmake --build "$work/consumer-build" > "$work/consumer-build.log" 2>&1 ||
  { cat "$work/consumer-build.log"; fail "consumer build"; }
"$work/consumer-build/consumer" || fail "find_package consumer run"

echo "== pkg-config consumer"
command -v pkg-config > /dev/null || fail "pkg-config not installed (scripts/install-deps.sh)"
export PKG_CONFIG_PATH="$libdir/pkgconfig"
pkg-config --exists --print-errors "tetmesh >= 0.1" || fail "pkg-config does not find tetmesh"
flags=$(pkg-config --cflags --libs tetmesh)
echo "pkg-config --cflags --libs tetmesh: $flags"
case "$flags" in *"$prefix"*) ;; *) fail "pkg-config flags do not point into $prefix: $flags" ;; esac
# shellcheck disable=SC2086 # word splitting of the flags is intended
"$cc" -std=c99 -Wall -Wextra -Wpedantic -Werror $san "$here/consumer/main.c" $flags -lm \
  -o "$work/consumer-pc" || fail "pkg-config consumer build"
"$work/consumer-pc" || fail "pkg-config consumer run"

echo "install_consume: ok"
