#!/usr/bin/env bash
# Issue 9's speed table: the whole `tetmesh optimize` process against `tetgen -rYq100/0O9/7`
# on the same TetGen sphere meshes, 1 and 2 threads, time per tet and peak memory.
# Runs are paired (tetgen, tetmesh 1 thread, tetmesh 2 threads, in turn, RUNS times) and the
# ratios are taken pair by pair, then the median: on a shared machine the speed drifts, and
# a ratio of two runs taken together drifts less than either. Quote ratios, not seconds.
# Peak B/tet is the whole 1-thread `tetmesh optimize` process's peak RSS (shared libraries
# included, about 42 MB of it) over the input's tets.
#
#   bash bench/optimize_speed.sh [BUILD_DIR] [WORK_DIR] [RUNS] [SIZES]
#   SIZES: any of 10k 150k 1m (default "10k 150k")
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../build}" && pwd)"
work="${2:-/tmp/tetmesh-speed}"
runs="${3:-3}"
sizes="${4:-10k 150k}"
cli="$build/bin/tetmesh"
speed="$build/bin/optimize_speed"
py=/usr/bin/python3
[ -x "$cli" ] && [ -x "$speed" ] || {
  echo "build first: cmake --build $build --target tetmesh_cli optimize_speed" >&2
  exit 1
}
mkdir -p "$work"
cd "$work"

"$py" "$here/icosphere.py" 3 sphere1280.off > /dev/null
declare -A area=([10k]=0.0008 [150k]=0.00004 [1m]=0.0000058)
for s in $sizes; do
  [ -f "sphere_$s.1.ele" ] && continue
  cp sphere1280.off "sphere_$s.off"
  tetgen "-pq1.414a${area[$s]}YQ" "sphere_$s.off" > /dev/null
done

# wall seconds and peak RSS (KiB) of one whole process
timed() { /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" > /dev/null 2>&1; cat "$work/time.txt"; }

echo "| input | tets | tetgen -rYq100/0O9/7 s | tetmesh 1 thread s | tetmesh 2 threads s |" \
  "ratio 2 threads / tetgen | speed-up 2 / 1 threads | optimize us/tet (1 thread) |" \
  "peak B/tet | max WCN | median | p80 | min dihedral |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for s in $sizes; do
  base="sphere_$s.1"
  tg=() one=() two=() rss=()
  for ((r = 0; r < runs; ++r)); do
    cp "$base.node" "tg_$s.1.node"
    cp "$base.ele" "tg_$s.1.ele"
    tg+=("$(timed tetgen -rYq100/0O9/7 -Q "tg_$s.1" | cut -d' ' -f1)")
    run1="$(timed "$cli" optimize "$base.ele" -o "out_$s.mesh" --quiet --set threads=1)"
    one+=("${run1% *}")
    rss+=("${run1#* }")
    two+=("$(timed "$cli" optimize "$base.ele" -o "out_$s.mesh" --quiet --set threads=2 | cut -d' ' -f1)")
  done
  line="$("$speed" "$base.ele" threads=1)"
  "$py" - "$s" "${tg[*]}" "${one[*]}" "${two[*]}" "$line" "${rss[*]}" << 'PY'
import statistics as st, sys
name, tg, one, two, line, rss = sys.argv[1:7]
tg, one, two = ([float(x) for x in v.split()] for v in (tg, one, two))
f = dict(kv.split("=") for kv in line.split())
tets = int(f["tets"])
ratio = st.median(b / a for a, b in zip(tg, two))
speedup = st.median(a / b for a, b in zip(one, two))
print(f"| sphere {name} | {tets} | {st.median(tg):.2f} | {st.median(one):.2f} | {st.median(two):.2f} "
      f"| {ratio:.2f} | {speedup:.2f} | {1e6 * float(f['wall']) / tets:.1f} "
      f"| {1024 * max(int(x) for x in rss.split()) / tets:.0f} | {f['max']} | {f['med']} | {f['p80']} | {f['mindih']} |")
PY
done
