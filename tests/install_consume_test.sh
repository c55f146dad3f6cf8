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
# The installed header carries the version (generated from project(VERSION)); the library
# file, its SOVERSION 0.MINOR link and the package version file must all agree with it.
version_part() { sed -n "s/^#define TETMESH_VERSION_$1 \([0-9][0-9]*\)$/\1/p" "$prefix/include/tetmesh.h"; }
major=$(version_part MAJOR) minor=$(version_part MINOR) patch=$(version_part PATCH)
[[ -n "$major" && -n "$minor" && -n "$patch" ]] || fail "no TETMESH_VERSION_MAJOR/MINOR/PATCH in the installed header"
[[ -f "$libdir/libtetmesh.so.$major.$minor.$patch" ]] ||
  fail "no libtetmesh.so.$major.$minor.$patch in $libdir"
[[ -L "$libdir/libtetmesh.so" && -L "$libdir/libtetmesh.so.$major.$minor" ]] ||
  fail "SOVERSION symlinks libtetmesh.so -> libtetmesh.so.$major.$minor -> ... missing in $libdir"
soname=$(objdump -p "$libdir/libtetmesh.so.$major.$minor.$patch" | awk '$1 == "SONAME" {print $2}')
[[ "$soname" == "libtetmesh.so.$major.$minor" ]] || fail "SONAME is '$soname', want libtetmesh.so.$major.$minor"
for f in tetmeshConfig.cmake tetmeshConfigVersion.cmake tetmeshTargets.cmake; do
  [[ -f "$libdir/cmake/tetmesh/$f" ]] || fail "$libdir/cmake/tetmesh/$f not installed"
done
# The package must stand alone: no build- or source-tree path, no engine target.
if grep -rn -e "$build" -e "$(cd "$here/.." && pwd)" -e tetmesh_core "$libdir/cmake/tetmesh" "$pc"; then
  fail "installed package files name the build/source tree or tetmesh_core"
fi
echo "installed: $(cd "$prefix" && find . -type f -o -type l | sort | tr '\n' ' ')"

export LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"

# SameMinorVersion, as tetmesh_version_compatible: another minor is refused by find_package.
# (Before 0.2 the package said SameMajorVersion: find_package(tetmesh 0.0.1) took 0.1.0.)
others=("$major.$((minor + 1))")
if ((minor > 0)); then others+=("$major.$((minor - 1)).0"); fi
for other in "${others[@]}"; do
  if cmake -S "$here/consumer" -B "$work/consumer-other" -DCMAKE_PREFIX_PATH="$prefix" \
    -DTETMESH_REQUEST="$other" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
    > "$work/consumer-other.log" 2>&1; then
    fail "find_package(tetmesh $other) accepted the installed $major.$minor.$patch"
  fi
  rm -rf "$work/consumer-other"
done

echo "== find_package(tetmesh $major.$minor) consumer"
cmake -S "$here/consumer" -B "$work/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DTETMESH_REQUEST="$major.$minor" \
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
pkg-config --exists --print-errors "tetmesh = $major.$minor.$patch" || fail "pkg-config does not find tetmesh"
flags=$(pkg-config --cflags --libs tetmesh)
echo "pkg-config --cflags --libs tetmesh: $flags"
case "$flags" in *"$prefix"*) ;; *) fail "pkg-config flags do not point into $prefix: $flags" ;; esac
# shellcheck disable=SC2086 # word splitting of the flags is intended
"$cc" -std=c99 -Wall -Wextra -Wpedantic -Werror $san "$here/consumer/main.c" $flags -lm \
  -o "$work/consumer-pc" || fail "pkg-config consumer build"
"$work/consumer-pc" || fail "pkg-config consumer run"

echo "install_consume: ok"
