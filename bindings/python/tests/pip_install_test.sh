#!/usr/bin/env bash
# `pip install bindings/python` from a checkout, offline, then the pip-installed package run
# against a built library: found by $TETMESH_LIBRARY, and by the system search
# (ctypes.util.find_library, which reads LD_LIBRARY_PATH). The checkout is copied first
# (CMakeLists.txt + bindings/python): setuptools writes build/ and *.egg-info next to
# pyproject.toml, which must not land in the source tree.
#
# usage: pip_install_test.sh PYTHON SOURCE_DIR WORK_DIR LIBRARY VERSION
set -euo pipefail
python=${1:?usage: pip_install_test.sh PYTHON SOURCE_DIR WORK_DIR LIBRARY VERSION}
src=${2:?}
work=${3:?}
library=${4:?}
version=${5:?}

fail() { echo "pip_install_test: FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work/tree/bindings"
cp "$src/CMakeLists.txt" "$work/tree/"
cp -r "$src/bindings/python" "$work/tree/bindings/"
find "$work/tree" -name __pycache__ -prune -exec rm -rf {} +
target=$work/target

echo "== pip install --no-build-isolation --no-deps --target $target bindings/python"
PIP_DISABLE_PIP_VERSION_CHECK=1 "$python" -m pip install --no-build-isolation --no-deps \
  --no-index --target "$target" "$work/tree/bindings/python" > "$work/pip.log" 2>&1 ||
  { cat "$work/pip.log"; fail "pip install"; }

[[ -f "$target/tetmesh/__init__.py" && -f "$target/tetmesh/_lib.py" ]] ||
  fail "package files missing in $target/tetmesh"
grep -q "^__version__ = \"$version\"$" "$target/tetmesh/_version.py" ||
  fail "_version.py does not say $version: $(cat "$target/tetmesh/_version.py" 2>&1)"
ls "$target"/tetmesh-"$version".dist-info > /dev/null || fail "no tetmesh-$version.dist-info"
[[ ! -e "$target/tetmesh/_location.py" ]] || fail "a pip package has no library of its own"

check='import tetmesh, sys
assert tetmesh.__version__ == sys.argv[1], (tetmesh.__version__, sys.argv[1])
assert tetmesh.version() == tetmesh.__version__, (tetmesh.version(), tetmesh.__version__)
m = tetmesh.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2, 3]])
assert abs(m.cost()[1] - 0.18350342) < 1e-7  # the right-angle corner tet
print("tetmesh", tetmesh.__version__, "from", tetmesh.__file__, "library", tetmesh._lib.lib._name)'

echo "== by TETMESH_LIBRARY"
(cd "$work" && TETMESH_LIBRARY="$library" PYTHONPATH="$target" "$python" -c "$check" "$version") ||
  fail "import with TETMESH_LIBRARY"

echo "== by the system search (LD_LIBRARY_PATH)"
(cd "$work" && env -u TETMESH_LIBRARY LD_LIBRARY_PATH="$(dirname "$library")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
  PYTHONPATH="$target" "$python" -c "$check" "$version") || fail "import by find_library"

echo "pip_install_test: ok"
