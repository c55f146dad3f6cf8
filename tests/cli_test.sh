#!/usr/bin/env bash
# The `tetmesh` CLI on the shared volume meshes: stats, conversion round trips, optimize with
# JSON report / SVG / VTU, fixed nodes, and bad input (non-zero exit with a message).
#
# usage: cli_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]
set -u

CLI=${1:?usage: cli_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]}
DATA=${2:?usage: cli_test.sh TETMESH_CLI DATA_DIR [WORK_DIR]}
WORK=${3:-$(mktemp -d)}
mkdir -p "$WORK"
V04="$DATA/volumes/V04_ugawg_cube_cylinder/cube-cylinder.mesh"
V06="$DATA/volumes/V06_cgal_sphere/sphere.mesh"
command -v python3 >/dev/null || { echo "cli_test: python3 is required"; exit 1; }

failures=0
checks=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
ok() { checks=$((checks + 1)); }

# expect CODE NAME -- command...: runs it with stdout/stderr in $WORK/NAME.{out,err}.
expect() {
  local want=$1 name=$2
  shift 3
  "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local got=$?
  ok
  if [[ $want == nonzero ]]; then
    [[ $got -ne 0 ]] || fail "$name: expected a non-zero exit, got 0"
    [[ -s $WORK/$name.err ]] || fail "$name: no message on stderr"
    grep -q "tetmesh:" "$WORK/$name.err" || fail "$name: stderr lacks 'tetmesh:' prefix"
  elif [[ $got -ne $want ]]; then
    fail "$name: exit $got, expected $want; stderr: $(head -c 400 "$WORK/$name.err")"
  fi
}
contains() {  # contains FILE REGEX WHAT
  ok
  grep -Eq -- "$2" "$1" || fail "$3: '$2' not found in $1"
}
py() { ok; python3 - "$@" || fail "python check: $*"; }

# ---- help and usage errors ----
expect 0 help -- "$CLI" --help
contains "$WORK/help.out" "optimize IN -o OUT" "help"
expect 2 noargs -- "$CLI"
expect nonzero badcmd -- "$CLI" frobnicate
contains "$WORK/badcmd.err" "frobnicate" "unknown command named"
expect 0 version -- "$CLI" version
# The project(VERSION) of the build (CTest sets TETMESH_PROJECT_VERSION), dots escaped.
version=${TETMESH_PROJECT_VERSION:-[0-9]*.[0-9]*.[0-9]*}
contains "$WORK/version.out" "^tetmesh ${version//./\\.}$" "version"
expect 0 opthelp -- "$CLI" optimize --help
contains "$WORK/opthelp.out" "min_improvement" "option keys listed"

# ---- stats ----
expect 0 stats06 -- "$CLI" stats "$V06"
contains "$WORK/stats06.out" "min +20th +40th +median +60th +80th +max" "table header"
contains "$WORK/stats06.out" "^WCN( +[0-9]+\.[0-9]+){7}$" "WCN row"
contains "$WORK/stats06.out" "^AR( +[0-9]+\.[0-9]+){7}$" "AR row"
contains "$WORK/stats06.out" "^nodes +757$" "node count"
contains "$WORK/stats06.out" "^tets +3586$" "tet count"
contains "$WORK/stats06.out" "^min dihedral" "min dihedral"
contains "$WORK/stats06.out" "^tets with WCN >= 2" "WCN >= 2 row"
contains "$WORK/stats06.out" "^inverted +0$" "inverted"
# A mesh given with every tet negatively oriented (Stellar's convention) is reoriented, and
# stats says so; the plain V06 says nothing.
python3 - "$V06" "$WORK/v06_negative.mesh" <<'EOF'
import sys
lines = open(sys.argv[1]).read().split("\n")
out, i = [], 0
while i < len(lines):
    out.append(lines[i])
    if lines[i].strip() == "Tetrahedra":
        n = int(lines[i + 1]); out.append(lines[i + 1])
        for k in range(n):
            a = lines[i + 2 + k].split(); a[0], a[1] = a[1], a[0]; out.append(" ".join(a))
        i += 2 + n
        continue
    i += 1
open(sys.argv[2], "w").write("\n".join(out))
EOF
expect 0 stats_negative -- "$CLI" stats "$WORK/v06_negative.mesh"
contains "$WORK/stats_negative.out" "^reoriented +1$" "all-negative mesh reported as reoriented"
contains "$WORK/stats_negative.out" "^inverted +0$" "reoriented mesh has no inverted tet"
ok
if grep -q "^reoriented" "$WORK/stats06.out"; then fail "V06 reported as reoriented"; fi
expect 0 stats06json -- "$CLI" stats "$V06" --json --histogram "$WORK/v06.svg" --vtu "$WORK/v06.vtu"
py "$WORK/stats06json.out" <<'EOF'
import json, sys
q = json.load(open(sys.argv[1]))["quality"]
assert q["nodes"] == 757 and q["tets"] == 3586, q
w = q["wcn"]
order = [w[k] for k in ("min", "p20", "p40", "median", "p60", "p80", "max")]
assert order == sorted(order) and order[0] >= 1.0, order
assert q["inverted"] == 0
# tests/data/README.md: min dihedral of V06 is 1.2 degrees
assert 1.0 < q["min_dihedral_deg"] < 1.4, q["min_dihedral_deg"]
EOF
contains "$WORK/v06.svg" "^<svg " "svg root"
contains "$WORK/v06.svg" "</svg>" "svg closed"
contains "$WORK/v06.vtu" "Name=\"wcn\"" "vtu wcn field"

# ---- convert: .mesh -> .meshb -> .mesh keeps everything the table shows ----
expect 0 conv1 -- "$CLI" convert "$V04" "$WORK/v04.meshb"
expect 0 conv2 -- "$CLI" convert "$WORK/v04.meshb" "$WORK/v04_back.mesh"
expect 0 st_a -- "$CLI" stats "$V04" --json
expect 0 st_b -- "$CLI" stats "$WORK/v04.meshb" --json
expect 0 st_c -- "$CLI" stats "$WORK/v04_back.mesh" --json
py "$WORK/st_a.out" "$WORK/st_b.out" "$WORK/st_c.out" <<'EOF'
import json, sys
a, b, c = (json.load(open(p))["quality"] for p in sys.argv[1:])
assert a["nodes"] == 286 and a["tets"] == 952, a
assert a == b == c, (a, b, c)
EOF
py "$V04" "$WORK/v04_back.mesh" <<'EOF'
import sys
def sections(path):
    tok = open(path).read().split()
    out, i = {}, 0
    while i < len(tok):
        key = tok[i]
        if key in ("Vertices", "Triangles", "Tetrahedra"):
            n = int(tok[i + 1]); w = {"Vertices": 4, "Triangles": 4, "Tetrahedra": 5}[key]
            out[key] = [tuple(tok[i + 2 + w * j: i + 2 + w * (j + 1)]) for j in range(n)]
            i += 2 + w * n
        else:
            i += 1
    return out
a, b = sections(sys.argv[1]), sections(sys.argv[2])
va = [tuple(map(float, v[:3])) for v in a["Vertices"]]
vb = [tuple(map(float, v[:3])) for v in b["Vertices"]]
assert va == vb, "coordinates changed in the round trip"
assert sorted(tuple(sorted(t[:4])) + (t[4],) for t in a["Tetrahedra"]) == \
       sorted(tuple(sorted(t[:4])) + (t[4],) for t in b["Tetrahedra"]), "tets changed"
tags = lambda s: sorted((tuple(sorted(t[:3])), t[3]) for t in s["Triangles"])
assert tags(a) == tags(b), "boundary triangles or their 7 tags changed"
assert len({t[3] for t in a["Triangles"]}) == 7
EOF

# ---- optimize V06 (sphere) with fixed interior nodes, report, histogram, vtu ----
py "$V06" "$WORK/v06_fixed.txt" <<'EOF'
import sys
tok = open(sys.argv[1]).read().split()
i = tok.index("Vertices"); n = int(tok[i + 1])
j = tok.index("Triangles"); m = int(tok[j + 1])
on_surface = {int(x) for k in range(m) for x in tok[j + 2 + 4 * k: j + 5 + 4 * k]}
interior = [v for v in range(1, n + 1) if v not in on_surface]
assert len(interior) > 50
open(sys.argv[2], "w").write("\n".join(map(str, interior[:: 10])) + "\n")
EOF
expect 0 opt06 -- "$CLI" optimize "$V06" -o "$WORK/v06_opt.mesh" --fixed "$WORK/v06_fixed.txt" \
  --cycles 5 --report "$WORK/v06_report.json" --histogram "$WORK/v06_hist.svg" \
  --vtu "$WORK/v06_opt.vtu"
contains "$WORK/opt06.out" "^input " "before table"
contains "$WORK/opt06.out" "^optimized: " "after table"
contains "$WORK/opt06.out" "^2-3 flips +[0-9]+$" "flip counts"
contains "$WORK/opt06.out" "^stop reason +[a-z_]+$" "stop reason"
contains "$WORK/opt06.err" "^(cycle|final) [0-9]+/5 +max WCN" "progress on stderr"
py "$WORK/v06_report.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
b, a, rep = r["before"], r["after"], r["report"]
assert a["nodes"] == b["nodes"] == 757
assert a["inverted"] == 0
assert a["max_cost"] <= b["max_cost"] + 1e-12, (a["max_cost"], b["max_cost"])
assert a["wcn"]["max"] <= b["wcn"]["max"] + 1e-9
assert abs(rep["initial_max_cost"] - b["max_cost"]) < 1e-12
assert rep["final_max_cost"] <= rep["initial_max_cost"]
assert rep["cycles_run"] <= 5 and r["options"]["cycles"] == 5
assert rep["stop_reason"] in ("converged", "no_improvement", "cycle_limit")
assert rep["node_moves"] > 0
EOF
py "$V06" "$WORK/v06_opt.mesh" "$WORK/v06_fixed.txt" <<'EOF'
import sys
def verts(p):
    tok = open(p).read().split(); i = tok.index("Vertices"); n = int(tok[i + 1])
    return [tuple(map(float, tok[i + 2 + 4 * k: i + 5 + 4 * k])) for k in range(n)]
a, b = verts(sys.argv[1]), verts(sys.argv[2])
fixed = [int(x) for x in open(sys.argv[3]).read().split()]
assert len(a) == len(b)
assert all(a[v - 1] == b[v - 1] for v in fixed), "a fixed node moved"
assert any(a[k] != b[k] for k in range(len(a))), "nothing moved"
EOF
expect 0 stats_opt -- "$CLI" stats "$WORK/v06_opt.mesh" --json
py "$WORK/stats_opt.out" "$WORK/v06_report.json" <<'EOF'
import json, sys
q = json.load(open(sys.argv[1]))["quality"]
a = json.load(open(sys.argv[2]))["after"]
assert q["tets"] == a["tets"] and q["nodes"] == a["nodes"]
assert abs(q["max_cost"] - a["max_cost"]) < 1e-9, (q["max_cost"], a["max_cost"])
EOF
contains "$WORK/v06_hist.svg" "before \\(3586 tets\\)" "histogram legend"
contains "$WORK/v06_hist.svg" "after \\(" "histogram after series"
contains "$WORK/v06_opt.vtu" "Name=\"aspect_ratio\"" "vtu fields"

# ---- optimize V04 (7 boundary tags) in seed mode, quietly ----
expect 0 opt04 -- "$CLI" optimize "$V04" -o "$WORK/v04_opt.meshb" --mode seed --sweeps 2 \
  --threshold 0.4 --report "$WORK/v04_report.json" --quiet
ok
[[ -s $WORK/opt04.err ]] && fail "opt04: --quiet still wrote to stderr: $(head -c 200 "$WORK/opt04.err")"
py "$WORK/v04_report.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["options"]["mode"] == 1 and r["options"]["threshold"] == 0.4
assert r["after"]["max_cost"] <= r["before"]["max_cost"] + 1e-12
assert r["after"]["inverted"] == 0 and r["after"]["nodes"] == 286
EOF
expect 0 conv04 -- "$CLI" convert "$WORK/v04_opt.meshb" "$WORK/v04_opt.mesh"
py "$V04" "$WORK/v04_opt.mesh" <<'EOF'
import sys
def tris(p):
    tok = open(p).read().split(); j = tok.index("Triangles"); m = int(tok[j + 1])
    return sorted((tuple(sorted(tok[j + 2 + 4 * k: j + 5 + 4 * k])), tok[j + 5 + 4 * k]) for k in range(m))
assert tris(sys.argv[1]) == tris(sys.argv[2]), "boundary triangulation or tags changed"
EOF

# ---- demo: TetGen bunny, optimized, with its files (when the library has TetGen) ----
"$CLI" demo --out "$WORK/demo" --quiet >"$WORK/demo.out" 2>"$WORK/demo.err"
rc=$?
ok
if [[ $rc -ne 0 ]] && grep -q "without TetGen" "$WORK/demo.err"; then
  echo "cli_test: demo skipped, library built without TetGen"
elif [[ $rc -ne 0 ]]; then
  fail "demo: exit $rc: $(head -c 400 "$WORK/demo.err")"
else
  for f in bunny.mesh bunny.vtu bunny_wcn.svg; do
    ok
    [[ -s $WORK/demo/$f ]] || fail "demo did not write $f"
  done
  contains "$WORK/demo.out" "^TetGen mesh: " "demo before table"
  contains "$WORK/demo.out" "^optimized: " "demo after table"
  contains "$WORK/demo/bunny_wcn.svg" "TetGen \\([0-9]+ tets\\)" "demo histogram legend"
  expect 0 demostats -- "$CLI" stats "$WORK/demo/bunny.mesh"
  contains "$WORK/demostats.out" "^inverted +0$" "demo mesh valid"
fi

# ---- bad input: non-zero exit and a message ----
expect nonzero missing -- "$CLI" stats "$WORK/does_not_exist.mesh"
contains "$WORK/missing.err" "does_not_exist.mesh" "missing file named"
printf 'this is not a mesh\n' >"$WORK/garbage.mesh"
expect nonzero garbage -- "$CLI" stats "$WORK/garbage.mesh"
head -n 100 "$V04" >"$WORK/truncated.mesh"
expect nonzero truncated -- "$CLI" stats "$WORK/truncated.mesh"
head -c 3000 "$WORK/v04.meshb" >"$WORK/truncated.meshb"
expect nonzero truncatedb -- "$CLI" convert "$WORK/truncated.meshb" "$WORK/never.mesh"
# a tet node id past the vertex count
python3 - "$V04" "$WORK/badindex.mesh" <<'EOF'
import sys
lines = open(sys.argv[1]).read().split("\n")
k = lines.index("Tetrahedra") + 2
f = lines[k].split(); f[0] = "9999"; lines[k] = " ".join(f)
open(sys.argv[2], "w").write("\n".join(lines))
EOF
expect nonzero badindex -- "$CLI" stats "$WORK/badindex.mesh"
expect nonzero badext -- "$CLI" convert "$V04" "$WORK/out.unknownext"
expect nonzero badflag -- "$CLI" optimize "$V04" -o "$WORK/x.mesh" --bogus
contains "$WORK/badflag.err" "--bogus" "unknown flag named"
expect nonzero noout -- "$CLI" optimize "$V04"
expect nonzero badnum -- "$CLI" optimize "$V04" -o "$WORK/x.mesh" --cycles many
contains "$WORK/badnum.err" "--cycles" "bad number names its flag"
expect nonzero outofbounds -- "$CLI" optimize "$V04" -o "$WORK/x.mesh" --threshold 7
contains "$WORK/outofbounds.err" "threshold" "bounds error names the key"
echo "1 2 99999" >"$WORK/badfixed.txt"
expect nonzero badfixed -- "$CLI" optimize "$V04" -o "$WORK/x.mesh" --fixed "$WORK/badfixed.txt"
contains "$WORK/badfixed.err" "99999" "bad fixed id named"
expect nonzero nofixedfile -- "$CLI" optimize "$V04" -o "$WORK/x.mesh" --fixed "$WORK/nope.txt"
expect nonzero badmode -- "$CLI" optimize "$V04" -o "$WORK/x.mesh" --mode fast
expect nonzero unwritable -- "$CLI" convert "$V04" "$WORK/no/such/dir/out.mesh"
ok
[[ -e $WORK/x.mesh ]] && fail "a failed optimize wrote its output"

# adapt: a uniform size, a nodal size map (.sol), and its errors.
expect 0 adapt_uniform -- "$CLI" adapt "$V04" -o "$WORK/v04_adapt.mesh" --size 0.15 --quiet
contains "$WORK/adapt_uniform.out" "within \[1/sqrt2, sqrt2\]" "adapt prints conformity"
expect 0 adapt_check -- "$CLI" stats "$WORK/v04_adapt.mesh" --json
py "$WORK/adapt_check.out" <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))["quality"]
assert q["inverted"] == 0 and q["tets"] > 952, q
PY
py "$V04" "$WORK/v04_sizes.sol" <<'PY'
import sys
lines = open(sys.argv[1]).read().split()
n = int(lines[lines.index("Vertices") + 1])
with open(sys.argv[2], "w") as f:
    f.write("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%d\n1 1\n" % n)
    f.write("\n".join(["0.2"] * n) + "\nEnd\n")
PY
expect 0 adapt_sol -- "$CLI" adapt "$V04" -o "$WORK/v04_adapt_sol.mesh" --nodal-size "$WORK/v04_sizes.sol" --hgrad 1.5 --passes 4 --quiet
contains "$WORK/adapt_sol.out" "passes" "adapt prints its passes"
expect nonzero adapt_nosize -- "$CLI" adapt "$V04" -o "$WORK/x.mesh"
contains "$WORK/adapt_nosize.err" "exactly one of" "adapt without a size says so"
expect nonzero adapt_badsize -- "$CLI" adapt "$V04" -o "$WORK/x.mesh" --size -1
contains "$WORK/adapt_badsize.err" "h = -1" "adapt names the bad size"
expect nonzero adapt_nosol -- "$CLI" adapt "$V04" -o "$WORK/x.mesh" --nodal-size "$WORK/nope.sol"
contains "$WORK/adapt_nosol.err" "nope.sol" "adapt names the missing .sol"

echo "cli_test: $checks checks, $failures failures (work dir $WORK)"
[[ $failures -eq 0 ]]
