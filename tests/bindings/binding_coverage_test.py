"""Every TETMESH_API function of the header is bound in Fortran (a bind(C, name="...")
interface) and in Python (a ctypes prototype), with the same signature: the same number of
arguments and, per argument and for the result, the same class (a value of the same C type,
or an address). A function may be left out only through a skip list below, with its reason.

usage: binding_coverage_test.py --header H | --include-dirs D1:D2 --fortran F.f90 [F.f90...] --python _lib.py
"""

import argparse
import sys

import abi_parse

# Functions a binding deliberately does not bind: {name: reason}. An entry must name a header
# function the binding really lacks (a stale entry fails the test), with a reason.
FORTRAN_SKIP = {
    # (none: module tetmesh_c binds every function of ABI 0.2)
}
PYTHON_SKIP = {
    # (none: _lib._PROTOTYPES declares every function of ABI 0.2)
}
# Non-tetmesh C functions a binding may bind for itself: {name: reason}.
FORTRAN_EXTRA = {
    "strlen": "C library; tetmesh_c_string copies the library's NUL-terminated strings",
}


def compare(label, header, bound, skip, extra):
    problems = []
    for name, reason in skip.items():
        if not reason.strip():
            problems.append("%s skip list: %s has no reason" % (label, name))
        if name not in header:
            problems.append("%s skip list: %s is not a function of the header" % (label, name))
        elif name in bound:
            problems.append("%s skip list: %s is bound after all; drop the entry" % (label, name))
    for name, (ret, args) in sorted(header.items()):
        if name in skip:
            print("%s: %s skipped: %s" % (label, name, skip[name]))
            continue
        if name not in bound:
            problems.append("%s lacks %s%s" % (label, name, describe(ret, args)))
            continue
        b_ret, b_args = bound[name]
        if len(b_args) != len(args):
            problems.append("%s: %s takes %d arguments, the header %d: %s vs %s"
                            % (label, name, len(b_args), len(args), b_args, args))
        elif b_args != args or b_ret != ret:
            problems.append("%s: %s is %s, the header says %s"
                            % (label, name, describe(b_ret, b_args), describe(ret, args)))
    for name in sorted(set(bound) - set(header)):
        if name not in extra:
            problems.append("%s binds %s, which the header does not declare" % (label, name))
    return problems


def describe(ret, args):
    return "(%s) -> %s" % (", ".join(args), ret)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    hg = ap.add_mutually_exclusive_group(required=True)
    hg.add_argument("--header", help="tetmesh.h")
    hg.add_argument("--include-dirs", help="':'-separated folders, the first tetmesh.h wins")
    ap.add_argument("--fortran", nargs="+", required=True)
    ap.add_argument("--python", required=True)
    a = ap.parse_args()

    a.header = a.header or abi_parse.find_header(a.include_dirs.split(":"))
    with open(a.header) as f:
        header = abi_parse.header_functions(f.read())
    fortran_texts = []
    for path in a.fortran:
        with open(path) as f:
            fortran_texts.append(f.read())
    fortran = abi_parse.fortran_bindings(fortran_texts)
    with open(a.python) as f:
        python = abi_parse.python_prototypes(f.read())

    print("header %s: %d functions" % (a.header, len(header)))
    print("fortran: %d bind(C) names, python: %d prototypes" % (len(fortran), len(python)))
    problems = compare("fortran", header, fortran, FORTRAN_SKIP, FORTRAN_EXTRA)
    problems += compare("python", header, python, PYTHON_SKIP, {})
    for p in problems:
        print("FAIL: " + p)
    if problems:
        return 1
    print("binding_coverage: every header function is bound in Fortran and Python, same signatures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
