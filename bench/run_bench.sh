#!/usr/bin/env bash
# The optimizer benchmark of issue 2: makes inputs with TetGen from the shared data,
# optimizes each with the default settings (and the seed mode on the small ones), keeping the
# boundary and the node count, and compares with `tetgen -r...O9/7` on the same input.
# Run by hand on a quiet machine; prints Markdown tables (copied into the README).
#
#   bash bench/run_bench.sh [BUILD_DIR] [WORK_DIR] [--quick]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../build}" && pwd)"
work="${2:-/tmp/tetmesh-bench}"
quick="${3:-}"
data="$(cd "$here/../../shared/data" && pwd)"
bench="$build/bin/bench_optimize"
cli="$build/bin/tetmesh"
py=/usr/bin/python3
mkdir -p "$work"
cd "$work"

[ -x "$bench" ] || { echo "build bench_optimize first: cmake --build $build --target bench_optimize" >&2; exit 1; }

# name | surface (or poly) | tetgen switches
make_input() {
  local name="$1" src="$2" switches="$3"
  [ -f "$name.1.ele" ] && return 0
  if [ "$switches" = "volume" ]; then  # an existing volume mesh: only convert it
    "$cli" convert "$src" "$name.1.node" > /dev/null
    return 0
  fi
  cp "$src" "$name.${src##*.}"
  tetgen "-${switches}Q" "$name.${src##*.}" > /dev/null
}

"$py" "$here/icosphere.py" 3 sphere1280.off          # smooth closed surface, 1,280 triangles
"$py" "$here/three_boxes.py" boxes.poly 0.02 0.002    # seed §3.4.2: box holding two finer boxes

inputs=(
  "sphere_5k|sphere1280.off|pq1.414a0.0015Y"
  "sphere_10k|sphere1280.off|pq1.414a0.0008Y"
  "sphere_150k|sphere1280.off|pq1.414a0.00004Y"
  "sphere_150k_O0|sphere1280.off|pYa0.00004O0"
  "boxes_150k|boxes.poly|pq1.414Aa"
  "bunny_q|$data/surfaces/S02_npm_bunny/npm_bunny.off|pq1.414Y"
  "bullet_farfield_q|$data/surfaces/S04_cape_bullet_farfield/cape_bullet_farfield.off|pq1.414Y"
  "cube_cavity_O0|$data/surfaces/S07_queso_cube_with_cavity/queso_cube_with_cavity.off|pYO0"
  "rocker_arm_q|$data/surfaces/S08_rocker_arm/rocker_arm.off|pq1.414Y"
  "V01_bullet|$data/volumes/V01_cape_bullet_inviscid/bullet-inviscid.mesh|volume"
  "V02_hand|$data/volumes/V02_libigl_hand/hand.mesh|volume"
  "V06_sphere|$data/volumes/V06_cgal_sphere/sphere.mesh|volume"
)
[ "$quick" = "--quick" ] || inputs+=("sphere_1m|sphere1280.off|pq1.414a0.0000058Y")

echo "# tetmesh optimize benchmark"
echo
echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), one thread."
for entry in "${inputs[@]}"; do
  IFS='|' read -r name src switches <<< "$entry"
  make_input "$name" "$src" "$switches"
  echo
  if [ "$switches" = "volume" ]; then echo "## $name (${src#$data/})"; else echo "## $name (tetgen -$switches)"; fi
  "$bench" "$name.1.ele" "$name.opt.mesh" | tail -n +2
  case "$name" in
    sphere_5k|sphere_10k|bunny_q|sphere_150k|boxes_150k)
      echo
      echo "Seed mode (--mode seed):"
      "$bench" "$name.1.ele" mode=1 | tail -n +4 ;;
  esac
  # TetGen's own optimizer on the same mesh, keeping the boundary (-Y) and the nodes (no q).
  cp "$name.1.node" "$name.tg.node"
  cp "$name.1.ele" "$name.tg.ele"
  cp "$name.1.face" "$name.tg.face" 2> /dev/null || true
  start=$(date +%s.%N)
  tetgen -rYO9/7Q "$name.tg" > /dev/null
  end=$(date +%s.%N)
  echo
  echo "TetGen -rYO9/7 on the same input: $(awk "BEGIN{printf \"%.3f\", $end - $start}") s"
  echo
  "$cli" stats "$name.tg.1.ele" | sed 's/^/    /'
done
