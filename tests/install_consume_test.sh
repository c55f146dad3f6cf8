#!/usr/bin/env bash
# Installs the build tree into a fresh prefix and uses it from outside, as a solver would:
#   C:       tests/consumer as a CMake project (find_package(tetmesh) + tetmesh::tetmesh)
#            and with `cc $(pkg-config --cflags --libs tetmesh)`
#   Fortran: tests/consumer_fortran as a CMake project (find_package(tetmesh COMPONENTS
#            fortran) + tetmesh::fortran) and with `pkg-config tetmesh-fortran`
#   Python:  tests/consumer_python/consumer.py on the package the install put where it says
#            (it must load the installed library by itself), and the binding coverage
#            check on the installed header and package
#   CLI:     <prefix>/bin/tetmesh version (found its library through its RPATH)
# The C and Fortran programs run with LD_LIBRARY_PATH = prefix lib (no RPATH into the build
# tree needed). Also checks the installed layout: header, SOVERSION links, package, version
# and pkg-config files, and that none of them names the build or source tree.
#
# usage: install_consume_test.sh BUILD_DIR WORK_DIR [C_COMPILER [SAN_FLAGS]] [options]
#   C_COMPILER  compiler of the tetmesh build (the consumer uses the same one)
#   SAN_FLAGS   sanitizer flags of a sanitizer build, e.g. "-fsanitize=address,undefined"
# options:
#   --version X.Y.Z   the project's version (default: read from the installed tetmesh.pc)
#   --soversion S     the library's SOVERSION (default: major of --version)
#   --fortran FC      Fortran compiler of the build; without it the Fortran part is skipped
#   --python PY       python with numpy; without it the Python part is skipped
#   --python-env "K=V ..."   environment for python only (the ASan runtime preload)
set -euo pipefail

usage="usage: install_consume_test.sh BUILD_DIR WORK_DIR [C_COMPILER [SAN_FLAGS]] [options]"
build=${1:?$usage}
work=${2:?$usage}
shift 2
cc=cc
san=
if [[ $# -gt 0 && $1 != --* ]]; then cc=$1; shift; fi
if [[ $# -gt 0 && $1 != --* ]]; then san=$1; shift; fi
version= soversion= fc= python= python_env=
while [[ $# -gt 0 ]]; do
  case $1 in
    --version) version=$2 ;;
    --soversion) soversion=$2 ;;
    --fortran) fc=$2 ;;
    --python) python=$2 ;;
    --python-env) python_env=$2 ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
  shift 2
done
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
if grep -rn -e "$build" -e "$(cd "$here/.." && pwd)" -e tetmesh_core "$libdir/cmake/tetmesh" "$libdir/pkgconfig"; then
  fail "installed package files name the build/source tree or tetmesh_core"
fi

[[ -n "$version" ]] || version=$(sed -n 's/^Version: *//p' "$pc")
[[ -n "$soversion" ]] || soversion=${version%%.*}
minor_version=$(echo "$version" | cut -d. -f1,2)
echo "version $version, SOVERSION $soversion"
if [[ -n "$fc" ]]; then
  for f in "$libdir/libtetmesh_fortran.a" "$prefix/include/tetmesh.mod" "$prefix/include/tetmesh_c.mod" \
           "$prefix/include/tetmesh_base.mod" "$prefix/include/tetmesh_mesh_calls.mod" \
           "$prefix/include/tetmesh_sizing_calls.mod" "$prefix/include/tetmesh_motion_calls.mod" \
           "$libdir/cmake/tetmesh/tetmeshFortranTargets.cmake" "$libdir/pkgconfig/tetmesh-fortran.pc"; do
    [[ -f "$f" ]] || fail "$f not installed"
  done
fi

echo "== the installed CLI (RPATH to the installed library, no LD_LIBRARY_PATH)"
[[ -x "$prefix/bin/tetmesh" ]] || fail "cmake --install did not install bin/tetmesh"
cli_version=$(env -u LD_LIBRARY_PATH "$prefix/bin/tetmesh" version) || fail "bin/tetmesh version"
[[ "$cli_version" == "tetmesh $version" ]] || fail "bin/tetmesh version says '$cli_version'"
loaded=$(env -u LD_LIBRARY_PATH ldd "$prefix/bin/tetmesh" | sed -n "s/^\s*libtetmesh\.so\.$soversion => \(\S*\).*/\1/p")
[[ -n "$loaded" && "$(readlink -f "$loaded")" == "$(readlink -f "$libdir/libtetmesh.so.$soversion")" ]] ||
  fail "bin/tetmesh does not load $libdir/libtetmesh.so.$soversion: $(ldd "$prefix/bin/tetmesh")"
echo "$cli_version"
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

if [[ -n "$fc" ]]; then
  echo "== find_package(tetmesh COMPONENTS fortran) consumer"
  cmake -S "$here/consumer_fortran" -B "$work/consumer-fortran-build" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_Fortran_COMPILER="$fc" -DCMAKE_BUILD_TYPE=Release -DSAN_FLAGS="$san" \
    -DTETMESH_REQUEST="$minor_version" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
    > "$work/consumer-fortran-configure.log" 2>&1 ||
    { cat "$work/consumer-fortran-configure.log"; fail "Fortran consumer configure"; }
  cmake --build "$work/consumer-fortran-build" > "$work/consumer-fortran-build.log" 2>&1 ||
    { cat "$work/consumer-fortran-build.log"; fail "Fortran consumer build"; }
  "$work/consumer-fortran-build/consumer_fortran" || fail "find_package Fortran consumer run"

  echo "== pkg-config tetmesh-fortran consumer"
  pkg-config --exists --print-errors "tetmesh-fortran = $version" ||
    fail "pkg-config does not find tetmesh-fortran $version"
  fflags=$(pkg-config --cflags --libs tetmesh-fortran)
  echo "pkg-config --cflags --libs tetmesh-fortran: $fflags"
  case "$fflags" in *"$prefix"*-ltetmesh_fortran*-ltetmesh*) ;;
    *) fail "tetmesh-fortran flags do not give $prefix, -ltetmesh_fortran, -ltetmesh: $fflags" ;; esac
  # shellcheck disable=SC2086 # word splitting of the flags is intended
  "$fc" -std=f2018 -Wall -Werror -Wno-compare-reals -ffpe-summary=none $san "$here/consumer_fortran/main.f90" $fflags \
    -J "$work" -o "$work/consumer-fortran-pc" || fail "pkg-config Fortran consumer build"
  "$work/consumer-fortran-pc" || fail "pkg-config Fortran consumer run"
else
  echo "== Fortran consumers: skipped (no --fortran compiler: built without TETMESH_WITH_FORTRAN)"
fi

if [[ -n "$python" ]]; then
  echo "== the installed Python package (the folder the install printed)"
  pydir=$(sed -n 's/.*Python package tetmesh installed to: \(.*\) (add that folder to PYTHONPATH)$/\1/p' \
          "$work/install.log")
  [[ -n "$pydir" ]] || { cat "$work/install.log"; fail "the install did not print the Python package folder"; }
  echo "printed: $pydir"
  [[ -f "$pydir/tetmesh/__init__.py" && -f "$pydir/tetmesh/_version.py" ]] ||
    fail "no Python package tetmesh in $pydir"
  if grep -rn -e "$build" -e "$(cd "$here/.." && pwd)" "$pydir/tetmesh"; then
    fail "the installed Python package names the build/source tree"
  fi
  echo "== binding coverage against the installed header and Python package"
  "$python" "$here/bindings/binding_coverage_test.py" --header "$prefix/include/tetmesh.h" \
    --fortran "$here/../fortran/tetmesh_c.f90" --python "$pydir/tetmesh/_lib.py" ||
    fail "binding coverage of the installed tree"
  # Neither TETMESH_LIBRARY nor LD_LIBRARY_PATH: the package finds the library it came with.
  # shellcheck disable=SC2086 # python_env is a list of K=V words
  (cd "$work" && env -u TETMESH_LIBRARY -u LD_LIBRARY_PATH $python_env PYTHONPATH="$pydir" \
     PYTHONDONTWRITEBYTECODE=1 "$python" "$here/consumer_python/consumer.py" "$prefix" "$version") ||
    fail "the installed Python package"
else
  echo "== Python consumer: skipped (no --python with numpy in this configuration)"
fi

echo "install_consume: ok"
