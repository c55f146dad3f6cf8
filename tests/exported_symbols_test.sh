#!/usr/bin/env bash
# The export table and the header, as promised in docs/c-abi.md ("The header": only tetmesh_*
# symbols are exported, the header is plain C99):
#  1. every symbol libtetmesh.so defines in its dynamic symbol table starts with tetmesh_
#     (nothing of the engine, of libstdc++ or of a sanitizer runtime leaks out);
#  2. tetmesh.h compiles alone as C99 (-pedantic -Werror -Wall -Wextra) and as C++17
#     (-pedantic -Werror -Wall), and declares the entry points with C linkage.
#
# usage: exported_symbols_test.sh LIBTETMESH_SO HEADER_INCLUDE_DIR [CC [CXX]]
set -euo pipefail

lib=${1:?usage: exported_symbols_test.sh LIBTETMESH_SO HEADER_INCLUDE_DIR [CC [CXX]]}
inc=${2:?usage: exported_symbols_test.sh LIBTETMESH_SO HEADER_INCLUDE_DIR [CC [CXX]]}
cc=${3:-cc}
cxx=${4:-c++}
failures=0
fail() { echo "exported_symbols: FAIL: $*" >&2; failures=$((failures + 1)); }

# Symbols the static linker itself may define in a shared object's dynamic table, which are
# not part of the API and that no version script can hide on every toolchain:
#   _init, _fini                 DT_INIT/DT_FINI entry points (crti.o), older binutils export them
#   _edata, _end, __bss_start    section-boundary markers from the default linker script
# None of them shows up with the current version script (local: *), but they would be
# harmless if a different linker kept them. Nothing else is tolerated.
allowed='^(_init|_fini|_edata|_end|__bss_start)$'

# nm -D --defined-only: "ADDRESS TYPE NAME[@VERSION]"; absolute symbols (type A, e.g. a
# version node name) have no address on some binutils, hence the field count check.
syms=$(nm -D --defined-only "$lib") || { echo "nm failed on $lib" >&2; exit 1; }
count=0
bad=()
while read -r line; do
  [[ -z "$line" ]] && continue
  # shellcheck disable=SC2086
  set -- $line
  if [[ $# -ge 3 ]]; then type=$2 name=$3; else type=$1 name=$2; fi
  name=${name%%@*}
  count=$((count + 1))
  if [[ "$name" == tetmesh_* ]]; then continue; fi
  if [[ "$name" =~ $allowed ]]; then
    echo "note: linker-generated symbol $name ($type) exported"
    continue
  fi
  bad+=("$type $name")
done <<< "$syms"
if [[ ${#bad[@]} -gt 0 ]]; then
  fail "symbols outside tetmesh_* exported from $lib:"
  printf '  %s\n' "${bad[@]}" >&2
fi
# The header's entry points must all be there (a version script typo would drop them).
for fn in $(grep -o 'tetmesh_[a-z_0-9]*(' "$inc/tetmesh.h" | sort -u | tr -d '('); do
  case "$fn" in tetmesh_progress_fn) continue ;; esac
  grep -q " $fn\(@.*\)\?\$" <<< "$syms" || fail "declared $fn is not exported"
done
echo "exported: $count symbols, all tetmesh_*"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '#include "tetmesh.h"\n#include "tetmesh.h" /* include guard */\nint main(void) { return tetmesh_version() == TETMESH_VERSION_NUMBER ? 0 : 1; }\n' > "$tmp/c99.c"
"$cc" -std=c99 -pedantic -Werror -Wall -Wextra -fsyntax-only -I"$inc" "$tmp/c99.c" ||
  fail "tetmesh.h does not compile as C99"
"$cc" -std=c99 -pedantic -Werror -Wall -Wextra -fsyntax-only -I"$inc" -x c "$inc/tetmesh.h" ||
  fail "tetmesh.h alone does not compile as C99"
"$cxx" -std=c++17 -pedantic -Werror -Wall -fsyntax-only -I"$inc" -x c++ "$tmp/c99.c" ||
  fail "tetmesh.h does not compile as C++17"
"$cxx" -std=c++17 -pedantic -Werror -Wall -fsyntax-only -I"$inc" -x c++ "$inc/tetmesh.h" ||
  fail "tetmesh.h alone does not compile as C++17"
# C linkage from C++: the object's reference to tetmesh_version must be unmangled.
"$cxx" -std=c++17 -c -I"$inc" -x c++ "$tmp/c99.c" -o "$tmp/cxx.o" || fail "C++ compile"
if [[ -f "$tmp/cxx.o" ]]; then
  nm -u "$tmp/cxx.o" | grep -qw tetmesh_version || fail "tetmesh_version has C++ linkage in C++"
fi

if [[ $failures -gt 0 ]]; then
  echo "exported_symbols: $failures failures" >&2
  exit 1
fi
echo "exported_symbols: ok"
