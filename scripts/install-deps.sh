#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the tests and the benchmarks need.
# Idempotent and fast on reruns: when everything is already installed it touches nothing
# (no `apt-get update`, which is the slow part and needs the network).
# Usage: bash scripts/install-deps.sh   (as root, or as a user with sudo)
set -euo pipefail

PACKAGES=(
  build-essential cmake g++ gcc gfortran pkg-config  # toolchain (C, C++, Fortran bindings)
  libgtest-dev googletest libgmock-dev               # unit tests
  libtet1.5-dev tetgen                               # TetGen adapter and benchmark baseline
  libtbb-dev                                         # threads
  libembree-dev libcgal-dev libgmp-dev libmpfr-dev   # Embree (core/locate), CGAL predicates (core/geometry)
  libopenvdb-dev libimath-dev libblosc-dev          # OpenVDB sizing grids (core/sizing); links openvdb, Imath, tbb
  python3 python3-numpy python3-pytest               # Python (ctypes) binding and its tests
  valgrind                                           # leak checks of the C API
  libclang-rt-14-dev                                 # sanitizer runtimes
  clang-14 libfuzzer-14-dev                          # fuzz targets (tests/fuzz)
  clang-format git                                   # the format check of scripts/test.sh
  libcgns-dev zlib1g-dev                             # .cgns (optional) and compressed .vtu
  gmsh cgns-convert                                  # interop tests: gmsh -check, cgnscheck
)

is_installed() {
  # `dpkg -s` alone also succeeds for removed packages whose config files remain.
  [[ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)" == "install ok installed" ]]
}

missing=()
for pkg in "${PACKAGES[@]}"; do
  is_installed "$pkg" || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "install-deps: not root and sudo is not available; missing: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${SUDO[@]}" apt-get update
# env: sudo would otherwise drop DEBIAN_FRONTEND from the environment.
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}"
