#!/usr/bin/env bash
# Builds the Release CLI and runs `tetmesh demo` (the demo itself lives in tools/).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
build/bin/tetmesh demo
