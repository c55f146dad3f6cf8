"""The binding tests can fail: each kind of mismatch between a small header and small
Fortran and Python bindings is reported by the coverage comparison, and the struct and
version readers read what they should."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import abi_parse  # noqa: E402
import binding_coverage_test as coverage  # noqa: E402

HEADER = """
#define TETMESH_API __attribute__((visibility("default")))
#define TETMESH_VERSION_MAJOR 3
#define TETMESH_VERSION_MINOR 14
#define TETMESH_VERSION_PATCH 1
typedef enum tetmesh_status { TETMESH_OK = 0 } tetmesh_status;
typedef struct tetmesh_stats {
  size_t struct_size; /* set by the caller */
  int cycle, cycles;
  double wcn[7];
  const char* stage;
  int64_t reoriented;
} tetmesh_stats;
TETMESH_API int tetmesh_version(void);
TETMESH_API tetmesh_status tetmesh_get_nodes(const tetmesh_t* mesh, int64_t capacity,
                                             double* xyz);  /* capacity in nodes */
TETMESH_API void tetmesh_destroy(tetmesh_t* mesh);
"""

FORTRAN = """
  interface
    function c_version() bind(C, name="tetmesh_version")
      import :: c_int
      integer(c_int) :: c_version
    end function
    function c_get_nodes(mesh, xyz) &  ! 0.1: no capacity
        bind(C, name="tetmesh_get_nodes")
      import :: c_ptr, c_double, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(inout) :: xyz(*)
      integer(c_int) :: c_get_nodes
    end function
    subroutine c_free(p) bind(C, name="tetmesh_free")
      import :: c_ptr
      type(c_ptr), value :: p
    end subroutine
  end interface
"""

PYTHON = """
_PROTOTYPES = {
    "tetmesh_version": (c_int, []),
    "tetmesh_get_nodes": (c_int, [handle_p, c_int, dbl_p]),  # capacity as int, not int64
    "tetmesh_destroy": (None, [handle_p]),
}
"""


def main():
    header = abi_parse.header_functions(HEADER)
    assert header == {"tetmesh_version": ("int", []),
                      "tetmesh_get_nodes": ("int", ["ptr", "i64", "ptr"]),
                      "tetmesh_destroy": (None, ["ptr"])}, header
    fortran = abi_parse.fortran_bindings([FORTRAN])
    python = abi_parse.python_prototypes(PYTHON)

    f_problems = coverage.compare("fortran", header, fortran, {}, {})
    text = "\n".join(f_problems)
    assert "fortran lacks tetmesh_destroy" in text, text
    assert "tetmesh_get_nodes takes 2 arguments, the header 3" in text, text
    assert "binds tetmesh_free, which the header does not declare" in text, text
    assert len(f_problems) == 3, f_problems

    p_problems = coverage.compare("python", header, python, {}, {})
    assert len(p_problems) == 1 and "tetmesh_get_nodes is (ptr, int, ptr)" in p_problems[0], p_problems

    # Skip lists: a reason is required, a stale entry is reported, a good one silences.
    skip = coverage.compare("fortran", header, fortran, {"tetmesh_destroy": "not needed"}, {})
    assert not any("tetmesh_destroy" in p for p in skip), skip
    stale = coverage.compare("python", header, python, {"tetmesh_version": "x", "nope": ""}, {})
    text = "\n".join(stale)
    assert "tetmesh_version is bound after all" in text, text
    assert "nope has no reason" in text and "nope is not a function of the header" in text, text

    # A declaration the parser cannot read is an error, not a silent omission.
    try:
        abi_parse.header_functions(HEADER + "TETMESH_API int tetmesh_cb(int (*fn)(int));\n")
    except ValueError as e:
        assert "parser read 3" in str(e), e
    else:
        raise AssertionError("an unreadable declaration was ignored")

    assert abi_parse.header_struct_fields(HEADER, "tetmesh_stats") == [
        "struct_size", "cycle", "cycles", "wcn", "stage", "reoriented"]
    assert abi_parse.header_version(HEADER) == (3, 14, 1)
    layout, sizes, version = abi_parse.read_probe(
        "layout tetmesh_stats cycle 8 4\nsizeof tetmesh_stats 96\nversion 31401 31401 3.14.1\n")
    assert layout == {("tetmesh_stats", "cycle"): (8, 4)} and sizes == {"tetmesh_stats": 96}
    assert version == (31401, 31401, "3.14.1")
    print("abi_parse_test: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
