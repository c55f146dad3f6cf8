#!/usr/bin/env bash
# Issue 7's scale table, run by hand (never by ctest): `tetmesh generate` (the seed mesher,
# default sizing) and `tetgen -pq1.414Y` on the same surfaces in the same run, each one
# process under /usr/bin/time -v, so CPU time and peak RSS are per run. Prints a Markdown
# table with time per generated tet (µs/tet) and peak bytes per tet; the generate report's
# stage times go to OUT_DIR/<name>.report. REUSE=1 reprints the table from an OUT_DIR's
# earlier runs (running only what is missing).
#
#   bash bench/generate_scale.sh [BUILD_DIR] [TIMEOUT_SECONDS] SURFACE...
#   (default surfaces: S02 S03 S05 S09 S12 of ../shared/data/surfaces)
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../build}" && pwd)"
limit="${2:-900}"
shift 2 2>/dev/null || shift $#
cli="$build/bin/tetmesh"
[ -x "$cli" ] || { echo "build it first: cmake --build $build --target tetmesh_cli" >&2; exit 1; }
out="${OUT_DIR:-$(mktemp -d)}"
mkdir -p "$out"
surfaces=("$@")
if [ ${#surfaces[@]} -eq 0 ]; then
  data="$here/../../shared/data/surfaces"
  for s in S02_npm_bunny S03_spot S05_fandisk S09_onera_m6_halfsphere_domain S12_igea; do
    surfaces+=("$(ls "$data/$s"/*.off | head -n 1)")
  done
fi

# CPU seconds (user + sys), wall seconds and peak RSS (kB) from a /usr/bin/time -v log.
times_of() {
  awk -F': ' '/User time/ {u=$2} /System time/ {s=$2} /Elapsed/ {w=$2}
    /Maximum resident/ {r=$2}
    END {n=split(w, p, ":"); ws=0; for (i=1;i<=n;i++) ws=ws*60+p[i]; printf "%.2f %.2f %d", u+s, ws, r}' "$1"
}

echo "| surface | triangles | tets | max WCN | surface bound | CPU s | wall s | µs/tet (CPU) | peak RSS MiB | B/tet | tetgen -pq1.414Y tets | tetgen CPU s | tetgen B/tet |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for surface in "${surfaces[@]}"; do
  name=$(basename "$surface" .off)
  dir=$(dirname "$surface")
  tags=$(ls "$dir"/*.tags 2>/dev/null | head -n 1)
  tagopt=()
  [ -n "$tags" ] && tagopt=(--tags "$tags")
  rc=0
  if [ "${REUSE:-0}" != 1 ] || [ ! -s "$out/$name.time" ]; then
    timeout "$limit" /usr/bin/time -v "$cli" generate "$surface" "${tagopt[@]}" \
      -o "$out/$name.mesh" >"$out/$name.report" 2>"$out/$name.time"
    rc=$?
  fi
  read -r cpu wall rss <<<"$(times_of "$out/$name.time")"
  tris=$(awk '/^  surface triangles/ {print $3; exit}' "$out/$name.report")
  tets=$(awk '/^tets/ {print $2; exit}' "$out/$name.report")
  wcn=$(awk '/^  max WCN/ {print $3; exit}' "$out/$name.report")
  bound=$(awk '/^  max WCN/ {gsub(/\)/, "", $6); print $6; exit}' "$out/$name.report")
  # TetGen in the same run, on a copy (it writes its outputs next to its input).
  if [ "${REUSE:-0}" != 1 ] || [ ! -s "$out/$name.tg.time" ]; then
    cp "$surface" "$out/$name.tg.off"
    timeout "$limit" /usr/bin/time -v tetgen -pq1.414Y -Q "$out/$name.tg.off" >/dev/null \
      2>"$out/$name.tg.time"
  fi
  read -r tcpu twall trss <<<"$(times_of "$out/$name.tg.time")"
  ttets=$(head -n 1 "$out/$name.tg.1.ele" 2>/dev/null | awk '{print $1}')
  if [ $rc -ne 0 ] || [ -z "$tets" ]; then
    echo "| $name | ${tris:-?} | failed (exit $rc): $(tail -n 1 "$out/$name.time" | cut -c1-80) |||||||| ${ttets:-?} | $tcpu | |"
    continue
  fi
  awk -v n="$name" -v tr="$tris" -v t="$tets" -v w="$wcn" -v b="$bound" -v c="$cpu" -v wa="$wall" \
    -v r="$rss" -v tt="${ttets:-0}" -v tc="$tcpu" -v trs="$trss" 'BEGIN {
      printf "| %s | %s | %s | %s | %s | %.1f | %.1f | %.1f | %.0f | %.0f | %s | %.1f | %.0f |\n",
        n, tr, t, w, b, c, wa, 1e6 * c / t, r / 1024, 1024 * r / t, tt, tc,
        (tt > 0 ? 1024 * trs / tt : 0) }'
done
echo
echo "outputs and stage times (the generate report) in $out"
