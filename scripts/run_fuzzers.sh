#!/usr/bin/env bash
# Runs every libFuzzer target of a -DTETMESH_FUZZ=ON build for a fixed number of inputs, seeded
# with its corpus from tests/fuzz/corpus/<target>/. New inputs libFuzzer finds go to a scratch
# folder, not into the tree; a crash leaves its input in OUT_DIR and fails the script.
#
# usage: run_fuzzers.sh BUILD_DIR [RUNS] [OUT_DIR]
set -euo pipefail

build=${1:?usage: run_fuzzers.sh BUILD_DIR [RUNS] [OUT_DIR]}
runs=${2:-2000}
out=${3:-$(mktemp -d)}
corpus="$(cd "$(dirname "$0")/.." && pwd)/tests/fuzz/corpus"
list="$build/fuzz_targets.txt"
[[ -s $list ]] || { echo "run_fuzzers: no $list (configure with -DTETMESH_FUZZ=ON)" >&2; exit 1; }

failed=0
while read -r name; do
  [[ -n $name ]] || continue
  mkdir -p "$out/$name"
  echo "fuzz_$name: $runs runs"
  # -max_len: the seeds are small; longer inputs only slow the fixed run budget down.
  # Crashes, leaks and timeouts each stop the target with a non-zero exit and an artifact.
  if ! "$build/bin/fuzz_$name" -runs="$runs" -max_len=8192 -timeout=20 -print_final_stats=1 \
      -artifact_prefix="$out/$name/" "$out/$name" "$corpus/$name" >"$out/$name.log" 2>&1; then
    echo "FAIL: fuzz_$name (log $out/$name.log, inputs in $out/$name/)" >&2
    tail -n 40 "$out/$name.log" >&2
    failed=1
  fi
done <"$list"
exit "$failed"
