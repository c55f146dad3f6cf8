"""The structs of the ABI have one layout in C, in the Fortran bind(C) types and in ctypes:
every field at the same offset with the same size, the same sizeof, and every field of the
header's definition present (struct_size-versioned structs are copied byte for byte).

usage: struct_layout_test.py --header H | --include-dirs D1:D2 --c-probe EXE [--fortran-probe EXE | --no-fortran WHY]
                             [--no-python WHY]
Python's side is the tetmesh package on PYTHONPATH (it loads the library: TETMESH_LIBRARY).
"""

import argparse
import subprocess
import sys

import abi_parse

STRUCTS = ("tetmesh_report", "tetmesh_progress", "tetmesh_quality_stats",
           "tetmesh_generate_report")


def python_layout():
    import ctypes

    from tetmesh import _lib

    layout, sizes = {}, {}
    for struct in STRUCTS:
        cls = getattr(_lib, struct)
        for name, _ in cls._fields_:
            d = getattr(cls, name)
            layout[(struct, name)] = (d.offset, d.size)
        sizes[struct] = ctypes.sizeof(cls)
    return layout, sizes


def fields_in_order(layout, struct):
    return [f for (s, f), _ in sorted(layout.items(), key=lambda kv: kv[1][0]) if s == struct]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    hg = ap.add_mutually_exclusive_group(required=True)
    hg.add_argument("--header", help="tetmesh.h")
    hg.add_argument("--include-dirs", help="':'-separated folders, the first tetmesh.h wins")
    ap.add_argument("--c-probe", required=True)
    ap.add_argument("--fortran-probe")
    ap.add_argument("--no-fortran", metavar="WHY")
    ap.add_argument("--no-python", metavar="WHY")
    a = ap.parse_args()
    if not a.fortran_probe and not a.no_fortran:
        ap.error("give --fortran-probe or --no-fortran WHY")

    a.header = a.header or abi_parse.find_header(a.include_dirs.split(":"))
    with open(a.header) as f:
        text = f.read()
    declared = {s: abi_parse.header_struct_fields(text, s) for s in STRUCTS}
    c_layout, c_sizes, _ = abi_parse.read_probe(
        subprocess.run([a.c_probe], check=True, capture_output=True, text=True).stdout)

    problems = []
    for s in STRUCTS:
        if fields_in_order(c_layout, s) != declared[s]:
            problems.append("c_probe.c lists %s fields %s, the header declares %s"
                            % (s, fields_in_order(c_layout, s), declared[s]))

    others = []
    if a.fortran_probe:
        out = subprocess.run([a.fortran_probe], check=True, capture_output=True, text=True).stdout
        layout, sizes, _ = abi_parse.read_probe(out)
        others.append(("fortran", layout, sizes))
    else:
        print("fortran: skipped (%s)" % a.no_fortran)
    if a.no_python:
        print("python: skipped (%s)" % a.no_python)
    else:
        layout, sizes = python_layout()
        others.append(("ctypes", layout, sizes))

    for label, layout, sizes in others:
        for s in STRUCTS:
            if fields_in_order(layout, s) != declared[s]:
                problems.append("%s %s has fields %s, the header %s"
                                % (label, s, fields_in_order(layout, s), declared[s]))
            if sizes.get(s) != c_sizes[s]:
                problems.append("%s sizeof %s = %s, C says %d" % (label, s, sizes.get(s), c_sizes[s]))
            for f in declared[s]:
                c, o = c_layout.get((s, f)), layout.get((s, f))
                if c is not None and o is not None and c != o:
                    problems.append("%s %s.%s at offset %d size %d, C: offset %d size %d"
                                    % (label, s, f, o[0], o[1], c[0], c[1]))
    for s in STRUCTS:
        print("%s: %d fields, %d bytes; compared with %s" % (
            s, len(declared[s]), c_sizes[s], ", ".join(["C"] + [o[0] for o in others])))
    for p in problems:
        print("FAIL: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
