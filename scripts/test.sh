#!/usr/bin/env bash
# The project's test command (the README's `bash scripts/test.sh`, also run by CI):
# a Release build with all tests, the same tests under AddressSanitizer and UBSan, and the
# multi-threaded ones under ThreadSanitizer.
# One command per line: under `set -e` a failure inside an `a && b` list does not stop the
# script, so a failing first half would be hidden by a passing second half.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
# Formatting is part of the build's rules (.clang-format): any drift fails here, first.
git ls-files '*.c' '*.h' '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DTETMESH_SANITIZERS=address,undefined
cmake --build build-asan -j2
ctest --test-dir build-asan --output-on-failure -j2

# ThreadSanitizer on the tests that run several handles on several threads.
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETMESH_SANITIZERS=thread
cmake --build build-tsan -j2 --target tetmesh concurrency_test c_api_test dlopen_test
ctest --test-dir build-tsan --output-on-failure -R "concurrency_determinism|c_api_test|dlopen_test"
