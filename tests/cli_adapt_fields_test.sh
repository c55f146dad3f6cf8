#!/usr/bin/env bash
# `tetmesh adapt --fields FILE.sol --vtu FILE.vtu` on the small cube-cylinder: two linear
# fields (a scalar and a vector) come out exact on the adapted nodes in OUT's .sol, the VTU
# holds L per tet and the fields, and bad field files fail with a message naming them.
#
# usage: cli_adapt_fields_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]
set -u

CLI=${1:?usage: cli_adapt_fields_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]}
DATA=${2:?usage: cli_adapt_fields_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]}
WORK=${3:-$(mktemp -d)}
mkdir -p "$WORK"
V04="$DATA/volumes/V04_ugawg_cube_cylinder/cube-cylinder.mesh"
command -v python3 >/dev/null || { echo "cli_adapt_fields_test: python3 is required"; exit 1; }

failures=0
checks=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
# expect CODE NAME -- command...: runs it with stdout/stderr in $WORK/NAME.{out,err}.
expect() {
  local want=$1 name=$2
  shift 3
  "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local got=$?
  checks=$((checks + 1))
  if [[ $want == nonzero ]]; then
    [[ $got -ne 0 ]] || fail "$name: expected a non-zero exit, got 0"
  elif [[ $got -ne $want ]]; then
    fail "$name: exit $got, expected $want; stderr: $(head -c 400 "$WORK/$name.err")"
  fi
}
contains() {  # contains FILE REGEX WHAT
  checks=$((checks + 1))
  grep -Eq -- "$2" "$1" || fail "$3: '$2' not found in $1"
}
py() { checks=$((checks + 1)); python3 - "$@" || fail "python check: $*"; }

# The fields on the input's nodes: f = 2x - y + 3z + 1 and v = (x, y, z).
py "$V04" "$WORK/fields.sol" "$WORK/short.sol" "$WORK/broken.sol" <<'PY'
import sys
tok = open(sys.argv[1]).read().split()
i = tok.index("Vertices")
n = int(tok[i + 1])
xyz = [tuple(map(float, tok[i + 2 + 4 * k:i + 5 + 4 * k])) for k in range(n)]
def sol(path, rows, header="MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n"):
    with open(path, "w") as f:
        f.write(header + "%d\n2 1 2\n" % len(rows))
        for x, y, z in rows:
            f.write("%.17g %.17g %.17g %.17g\n" % (2 * x - y + 3 * z + 1, x, y, z))
        f.write("End\n")
sol(sys.argv[2], xyz)
sol(sys.argv[3], xyz[:-1])
with open(sys.argv[4], "w") as f:
    f.write("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%d\n1 1\n0.5\nnot-a-number\n" % n)
PY

expect 0 fields -- "$CLI" adapt "$V04" -o "$WORK/out.mesh" --size 0.15 --fields "$WORK/fields.sol" --vtu "$WORK/out.vtu" --quiet
contains "$WORK/fields.out" "wrote .*out.sol \(2 fields transferred" "adapt names the .sol it wrote"
py "$WORK/out.mesh" "$WORK/out.sol" "$WORK/out.vtu" <<'PY'
import sys, re
tok = open(sys.argv[1]).read().split()
i = tok.index("Vertices")
n = int(tok[i + 1])
xyz = [tuple(map(float, tok[i + 2 + 4 * k:i + 5 + 4 * k])) for k in range(n)]
s = open(sys.argv[2]).read().split()
j = s.index("SolAtVertices")
assert int(s[j + 1]) == n, (s[j + 1], n)
assert s[j + 2:j + 5] == ["2", "1", "2"], s[j + 2:j + 5]
vals = list(map(float, s[j + 5:j + 5 + 4 * n]))
for k, (x, y, z) in enumerate(xyz):
    want = (2 * x - y + 3 * z + 1, x, y, z)
    got = vals[4 * k:4 * k + 4]
    assert max(abs(a - b) for a, b in zip(want, got)) < 1e-9, (k, want, got)
vtu = open(sys.argv[3]).read()
for name in ("L_max", "L_min", "wcn", "size", "field1", "field2_1", "field2_3"):
    assert 'Name="%s"' % name in vtu, name
block = vtu.split('Name="L_max" format="ascii">')[1].split("</DataArray>")[0].split()
lmax = list(map(float, block))
assert len(lmax) == int(re.search(r'NumberOfCells="(\d+)"', vtu).group(1)), len(lmax)
assert all(0 < v < 10 for v in lmax), (min(lmax), max(lmax))
PY

# Bad field files: the wrong vertex count (before any adaptation) and a malformed value.
expect nonzero short -- "$CLI" adapt "$V04" -o "$WORK/x.mesh" --size 0.15 --fields "$WORK/short.sol" --quiet
contains "$WORK/short.err" "short.sol' has [0-9]+ vertices, the mesh .* has [0-9]+ nodes" "wrong field length named"
expect nonzero broken -- "$CLI" adapt "$V04" -o "$WORK/x.mesh" --size 0.15 --fields "$WORK/broken.sol" --quiet
contains "$WORK/broken.err" "broken.sol' line 7: field value: 'not-a-number'" "malformed field file named with its line"
expect nonzero missing -- "$CLI" adapt "$V04" -o "$WORK/x.mesh" --size 0.15 --fields "$WORK/nope.sol" --quiet
contains "$WORK/missing.err" "cannot open field file .*nope.sol" "missing field file named"

echo "cli_adapt_fields_test: $checks checks, $failures failures (work dir $WORK)"
[[ $failures -eq 0 ]]
