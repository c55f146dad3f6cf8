"""One version everywhere: CMake's project(VERSION) = the header's TETMESH_VERSION_* macros =
the Fortran module's TETMESH_VERSION_* constants = the Python package's __version__ and
VERSION_NUMBER = tetmesh_version() of the library, as C, Fortran and Python load it.

usage: version_agreement_test.py --project-version X.Y.Z --header H | --include-dirs D1:D2 --c-probe EXE
                                 [--fortran-probe EXE | --no-fortran WHY] [--no-python WHY]
"""

import argparse
import subprocess
import sys

import abi_parse


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--project-version", required=True)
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

    major, minor, patch = (int(p) for p in a.project_version.split("."))
    number = major * 10000 + minor * 100 + patch
    seen = []  # (where, what it says)
    a.header = a.header or abi_parse.find_header(a.include_dirs.split(":"))
    with open(a.header) as f:
        seen.append(("tetmesh.h TETMESH_VERSION_MAJOR/MINOR/PATCH",
                     "%d.%d.%d" % abi_parse.header_version(f.read())))

    def probe(label, exe):
        _, _, (module_number, library_number, text) = abi_parse.read_probe(
            subprocess.run([exe], check=True, capture_output=True, text=True).stdout)
        seen.append((label + " TETMESH_VERSION_NUMBER", module_number))
        seen.append((label + " tetmesh_version()", library_number))
        seen.append((label + " version string", text))

    probe("C", a.c_probe)
    if a.fortran_probe:
        probe("Fortran", a.fortran_probe)
    else:
        print("fortran: skipped (%s)" % a.no_fortran)
    if a.no_python:
        print("python: skipped (%s)" % a.no_python)
    else:
        import tetmesh

        seen.append(("Python tetmesh.__version__", tetmesh.__version__))
        seen.append(("Python tetmesh._lib.VERSION_NUMBER", tetmesh._lib.VERSION_NUMBER))
        seen.append(("Python tetmesh.version() (the library's)", tetmesh.version()))

    bad = 0
    for where, value in seen:
        want = number if isinstance(value, int) else a.project_version
        ok = value == want
        bad += not ok
        print("%-45s %-8s %s" % (where, value, "ok" if ok else "FAIL: project(VERSION) is %s" % want))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
