#!/usr/bin/env bash
# The generation benchmark of issue 7, run by hand (never by ctest): every surface of
# ../shared/data/surfaces with the default sizing field, by the seed's pipeline, by TetGen
# -pq1.414, by TetGen -pq1.414 followed by tetmesh's optimizer, and by generate_mesh's TetGen
# path. One process a run (bench_generate), so peak memory is per run; each run is capped by
# a timeout. Prints a Markdown table.
#
#   bash bench/generate_bench.sh [BUILD_DIR] [TIMEOUT_SECONDS] [METHODS...]
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../build}" && pwd)"
limit="${2:-900}"
shift 2 2>/dev/null || shift $#
methods=("$@")
[ ${#methods[@]} -gt 0 ] || methods=(seed tetgen tetgen+opt tetgen-mesher)
data="$(cd "$here/../../shared/data/surfaces" && pwd)"
bench="$build/bin/bench_generate"
[ -x "$bench" ] || { echo "build it first: cmake --build $build --target bench_generate" >&2; exit 1; }

echo "| surface | method | tris recovered with tags | inverted | volume error | max WCN | surface bound | tets with >= 3 boundary faces | min dihedral | nodes | tets | s | tets/s | peak bytes/tet |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for dir in "$data"/S*; do
  surface=$(ls "$dir"/*.off 2>/dev/null | head -n 1)
  [ -n "$surface" ] || continue
  tags=$(ls "$dir"/*.tags 2>/dev/null | head -n 1)
  for m in "${methods[@]}"; do
    row=$(timeout "$limit" "$bench" "$surface" $tags "$m" 2>/dev/null)
    rc=$?
    if [ $rc -eq 124 ]; then
      row="| $(basename "$surface") | $m | timeout after ${limit} s |||||||||||"
    elif [ -z "$row" ]; then
      row="| $(basename "$surface") | $m | crashed (exit $rc) |||||||||||"
    fi
    echo "$row"
  done
done

# The seed's numerical experiments as relative-frequency histograms (bench_insertion):
# §3.2 random points into a recovered cube by Bowyer-Watson and by LSOI, then optimized;
# §3.3 edge refinement by LSOI. Skipped with EXPERIMENTS=0.
if [ "${EXPERIMENTS:-1}" != 0 ] && [ -x "$build/bin/bench_insertion" ]; then
  echo
  echo "## seed §3.2: random points, Bowyer-Watson vs LSOI"
  "$build/bin/bench_insertion" random "${RUNS:-20}"
  echo
  echo "## seed §3.3: edge refinement by LSOI"
  "$build/bin/bench_insertion" refine
fi
