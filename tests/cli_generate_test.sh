#!/usr/bin/env bash
# `tetmesh generate` on small surfaces: the output .mesh keeps every surface triangle with its
# tag, the .vtu carries quality per tet and the sizing field at the nodes, progress goes to
# stderr with stage names and a bar, regions set refs, and bad input exits non-zero naming
# the file and the triangles.
#
# usage: cli_generate_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]
set -u

CLI=${1:?usage: cli_generate_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]}
DATA=${2:?usage: cli_generate_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]}
WORK=${3:-$(mktemp -d)}
mkdir -p "$WORK"
PART1="$DATA/surfaces/S00_netgen_part1/netgen_part1.off"
command -v python3 >/dev/null || { echo "cli_generate_test: python3 is required"; exit 1; }

failures=0
checks=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
ok() { checks=$((checks + 1)); }
expect() {  # expect CODE NAME -- command...
  local want=$1 name=$2
  shift 3
  "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local got=$?
  ok
  if [[ $want == nonzero ]]; then
    [[ $got -ne 0 ]] || fail "$name: expected a non-zero exit, got 0"
    grep -q "tetmesh:" "$WORK/$name.err" || fail "$name: stderr lacks 'tetmesh:' prefix"
  elif [[ $got -ne $want ]]; then
    fail "$name: exit $got, expected $want; stderr: $(head -c 600 "$WORK/$name.err")"
  fi
}
contains() {  # contains FILE REGEX WHAT
  ok
  grep -Eq -- "$2" "$1" || fail "$3: '$2' not found in $1"
}
check_boundary() {  # check_boundary SURFACE.off MESH [TAGS]
  ok
  python3 "$WORK/check_boundary.py" "$@" || fail "boundary of $2 is not the triangles of $1"
}

# The surface's triangles (sorted node triples, 1-based) with the tags of a .tags file (or 0)
# are exactly the Triangles of the .mesh, and there are tets.
cat >"$WORK/check_boundary.py" <<'PYEOF'
import sys
off, mesh = sys.argv[1], sys.argv[2]
tags = [int(t) for t in open(sys.argv[3]).read().split()] if len(sys.argv) > 3 else None
tok = " ".join(l.split("#")[0] for l in open(off).read().split("\n")).split()
assert tok[0] == "OFF"
nv, nf = int(tok[1]), int(tok[2])
k = 4 + 3 * nv
want = []
for f in range(nf):
    assert tok[k] == "3"
    want.append((tuple(sorted(int(x) + 1 for x in tok[k + 1:k + 4])), tags[f] if tags else 0))
    k += 4
m = open(mesh).read().split()
j = m.index("Triangles")
n = int(m[j + 1])
got = [(tuple(sorted(int(x) for x in m[j + 2 + 4 * i:j + 5 + 4 * i])), int(m[j + 5 + 4 * i]))
       for i in range(n)]
assert sorted(got) == sorted(want), "%d triangles vs %d" % (len(got), len(want))
assert int(m[m.index("Tetrahedra") + 1]) > 0
PYEOF

CUBE="$WORK/cube.off"
printf '%s\n' OFF "8 12 0" "0 0 0" "2 0 0" "2 2 0" "0 2 0" "0 0 2" "2 0 2" "2 2 2" "0 2 2" \
  "3 0 2 1" "3 0 3 2" "3 4 5 6" "3 4 6 7" "3 0 1 5" "3 0 5 4" "3 1 2 6" "3 1 6 5" \
  "3 2 3 7" "3 2 7 6" "3 3 0 4" "3 3 4 7" >"$WORK/cube.off"

# ---- the seed mesher on a cube with every output ----
expect 0 gen -- "$CLI" generate "$CUBE" -o "$WORK/part1.mesh" --vtu "$WORK/part1.vtu" \
  --histogram "$WORK/part1.svg" --hmax 0.7
check_boundary "$CUBE" "$WORK/part1.mesh"
contains "$WORK/gen.out" "^generated .*: [0-9]+ tetrahedra" "quality table"
contains "$WORK/gen.out" "surface bound" "surface bound reported"
contains "$WORK/gen.out" "^inverted +0$" "no inverted tet"
contains "$WORK/gen.err" "\\[[#-]+\\] +[0-9]+%  check" "progress bar with a stage name"
contains "$WORK/part1.vtu" "Name=\"size\"" "vtu sizing field at the nodes"
contains "$WORK/part1.vtu" "Name=\"wcn\"" "vtu wcn per tet"
contains "$WORK/part1.svg" "<svg" "histogram written"
expect 0 genstats -- "$CLI" stats "$WORK/part1.mesh"
contains "$WORK/genstats.out" "^inverted +0$" "generated mesh reads back valid"

# ---- tags, uniform size, quiet ----
python3 -c "
import sys
nf = int(open(sys.argv[1]).read().split()[2])
open(sys.argv[2], 'w').write(''.join('%d\n' % (i % 5 + 1) for i in range(nf)))" \
  "$CUBE" "$WORK/cube.tags"
expect 0 gentags -- "$CLI" generate "$CUBE" -o "$WORK/cube_tags.mesh" --tags "$WORK/cube.tags" \
  --size 0.5 --quiet
check_boundary "$CUBE" "$WORK/cube_tags.mesh" "$WORK/cube.tags"
ok
[[ -s $WORK/gentags.err ]] && fail "gentags: --quiet still wrote to stderr"

# ---- TetGen as the mesher on S00 (when built in) ----
"$CLI" generate "$PART1" -o "$WORK/part1_tetgen.mesh" --mesher tetgen --quiet \
  >"$WORK/gentet.out" 2>"$WORK/gentet.err"
rc=$?
ok
if [[ $rc -ne 0 ]] && grep -q "without TetGen" "$WORK/gentet.err"; then
  echo "cli_generate_test: tetgen mesher skipped, library built without TetGen"
elif [[ $rc -ne 0 ]]; then
  fail "gentet: exit $rc: $(head -c 400 "$WORK/gentet.err")"
else
  check_boundary "$PART1" "$WORK/part1_tetgen.mesh"
fi

# ---- a region point on a cube: every tet gets its ref ----
expect 0 genregion -- "$CLI" generate "$WORK/cube.off" -o "$WORK/cube.mesh" --region 1,1,1,4 \
  --hgrad 1.5 --hmax 1 --quiet
check_boundary "$WORK/cube.off" "$WORK/cube.mesh"
ok
python3 -c "
import sys
m = open(sys.argv[1]).read().split()
t = m.index('Tetrahedra'); n = int(m[t + 1])
refs = {m[t + 2 + 5 * i + 4] for i in range(n)}
assert refs == {'4'}, refs" "$WORK/cube.mesh" || fail "region ref 4 not on every tet"

# ---- bad input ----
head -n 21 "$WORK/cube.off" | sed 's/^8 12 0$/8 11 0/' >"$WORK/open.off"
expect nonzero genopen -- "$CLI" generate "$WORK/open.off" -o "$WORK/never.mesh" --quiet
contains "$WORK/genopen.err" "open.off" "bad surface names the file"
contains "$WORK/genopen.err" "triangle|edge" "bad surface names triangles or edges"
expect nonzero gennofile -- "$CLI" generate "$WORK/no_such.off" -o "$WORK/never.mesh"
contains "$WORK/gennofile.err" "no_such.off" "missing file named"
expect nonzero genmesher -- "$CLI" generate "$PART1" -o "$WORK/never.mesh" --mesher fast
contains "$WORK/genmesher.err" "--mesher" "bad mesher names its flag"
expect nonzero genhole -- "$CLI" generate "$PART1" -o "$WORK/never.mesh" --hole 1,2
contains "$WORK/genhole.err" "--hole" "bad hole names its flag"
expect nonzero genboth -- "$CLI" generate "$PART1" -o "$WORK/never.mesh" --size 1 --sizing x.vdb
expect nonzero gennoout -- "$CLI" generate "$PART1"
expect nonzero genhgrad -- "$CLI" generate "$PART1" -o "$WORK/never.mesh" --hgrad 0.5
contains "$WORK/genhgrad.err" "hgrad" "bounds error names the key"
expect nonzero genbadtags -- "$CLI" generate "$PART1" -o "$WORK/never.mesh" --tags "$WORK/cube.off"
contains "$WORK/genbadtags.err" "cube.off" "bad tags file named"
ok
[[ -e $WORK/never.mesh ]] && fail "a failed generate wrote its output"

echo "cli_generate_test: $checks checks, $failures failures (work dir $WORK)"
[[ $failures -eq 0 ]]
