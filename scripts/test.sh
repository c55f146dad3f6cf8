#!/usr/bin/env bash
# The project's test command (the README's `bash scripts/test.sh`, also run by CI):
# a Release build with all tests (the fuzz corpus replays among them), the same tests under
# AddressSanitizer and UBSan, the multi-threaded ones under ThreadSanitizer, the libFuzzer
# targets for a short fixed run under clang, and the Release tests once more from a fresh
# clone in an empty folder, to prove the repository needs nothing beside it.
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
# The generation runs on whole shared surfaces (S03, the optimized bunny, sizing and region
# variants, the CLI's generate script) take 10-180 s each in Release and far longer here; the
# Release stage above runs them. Under the sanitizers the pipeline is covered by the S02 case,
# the cavity/hole, cancel, tetrahedron and bad-surface tests, and the C/Fortran/Python ones.
# The recovery of S07's 8,990-node sphere by cavity cones takes 11 s in Release and about 23
# minutes here; the S01 cone tests run here. S04's whole generation (about 20 s in Release),
# S01's (about 5 min here) and S01's recovery with its Steiner points (4 min here) also run
# in the Release stage only.
ctest --test-dir build-asan --output-on-failure -j2 \
  -E "GenerateSeed.*S03|Generate\.(DeterministicForASeed|OptimizedBunny|UniformSizing|RegionPointLabels|BulletFarfieldEndsBelowWcn2|NetgenHingeReachesItsSurfaceBound)|cli_generate_test|BoundaryRecovery\.(NearCosphericalSphereComesBackByCavityCones_S07|SteinerPointsKeepOffAFlatFace_S01FlatTetsUnderThePlane)"

# ThreadSanitizer on the tests that run several handles on several threads.
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETMESH_SANITIZERS=thread
cmake --build build-tsan -j2 --target tetmesh concurrency_test c_api_test dlopen_test
# tests/tsan.supp: Embree's TBB workers are not instrumented (see the file).
TSAN_OPTIONS="suppressions=$PWD/tests/tsan.supp" \
  ctest --test-dir build-tsan --output-on-failure -R "concurrency_determinism|c_api_test|dlopen_test"

# libFuzzer under clang with ASan + UBSan (this build is also the proof that clang's sanitizer
# configuration links libtetmesh.so): each target for a fixed 2000 inputs over its corpus.
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DTETMESH_FUZZ=ON -DTETMESH_SANITIZERS=address,undefined \
  -DTETMESH_BUILD_TESTS=OFF -DTETMESH_WITH_FORTRAN=OFF
cmake --build build-fuzz -j2 --target fuzz_all
bash scripts/run_fuzzers.sh build-fuzz 2000

# A clone of the committed HEAD in an empty temporary folder: no ../shared beside it (the
# optional large inputs are absent, their tests skip), no build tree, nothing untracked.
clone_root=$(mktemp -d)
git clone --quiet --no-hardlinks "$PWD" "$clone_root/tetmesh"
if [[ -e $clone_root/shared ]]; then
  echo "test.sh: $clone_root/shared exists, the clone would not stand alone" >&2
  exit 1
fi
cmake -S "$clone_root/tetmesh" -B "$clone_root/tetmesh/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$clone_root/tetmesh/build" -j2
ctest --test-dir "$clone_root/tetmesh/build" --output-on-failure -j2
rm -rf "$clone_root"
