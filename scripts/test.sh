#!/usr/bin/env bash
# The project's test command (the README's `bash scripts/test.sh`, also run by CI):
# a Release build with all tests, then the same tests under AddressSanitizer and UBSan.
# One command per line: under `set -e` a failure inside an `a && b` list does not stop the
# script, so a failing first half would be hidden by a passing second half.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DTETMESH_SANITIZERS=address,undefined
cmake --build build-asan -j2
ctest --test-dir build-asan --output-on-failure -j2
