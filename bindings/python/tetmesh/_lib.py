"""ctypes declarations of the tetmesh C ABI 0.2 (tetmesh.h).

Everything here mirrors the header one to one; the Pythonic layer lives in __init__.py.
Structs are exact mirrors (field order and C types) because the library copies
min(struct_size, sizeof its own struct) bytes into them. tests/bindings checks that every
TETMESH_API function has a prototype here and that the struct layouts match C's.

The library is looked up, in order: $TETMESH_LIBRARY (a full path, no fallback when set);
the library installed with this package (_location.py, written by CMake's build and
install); the source tree's build/lib; the system (ctypes.util.find_library).
"""

import ctypes
import ctypes.util
import os

c_int = ctypes.c_int
c_int32 = ctypes.c_int32
c_int64 = ctypes.c_int64
c_double = ctypes.c_double
c_size_t = ctypes.c_size_t
c_char_p = ctypes.c_char_p
c_void_p = ctypes.c_void_p
P = ctypes.POINTER

try:
    from ._version import VERSION_NUMBER, __version__
except ImportError:  # imported straight from a source checkout, before any build
    from . import _source_version

    _v = _source_version.read_version()
    __version__ = "%d.%d.%d" % _v
    VERSION_NUMBER = _v[0] * 10000 + _v[1] * 100 + _v[2]

# tetmesh_log_level: name -> value; messages with level <= max_level are delivered.
LOG_LEVELS = {"error": 0, "warning": 1, "info": 2, "debug": 3}

# tetmesh_status values (only the ones the binding looks at by name).
OK = 0
STOPPED_EARLY = 1
CANCELLED = -5
ERROR_INVALID_ARGUMENT = -1
ERROR_INVALID_MESH = -2
ERROR_BUFFER_TOO_SMALL = -8
INVERTED_LEFT = 2  # tetmesh_optimize: partial success, some tets are still inverted

# Flags of tetmesh_create_flags / tetmesh_read_flags.
ALLOW_INVERTED = 1

# tetmesh_measure: name -> value, for tetmesh_tet_measure.
MEASURES = {"wcn": 0, "cost": 1, "aspect_ratio": 2, "min_dihedral": 3, "max_dihedral": 4,
            "volume": 5, "region": 6}


class tetmesh_report(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("initial_max_cost", c_double),
        ("final_max_cost", c_double),
        ("initial_max_wcn", c_double),
        ("final_max_wcn", c_double),
        ("flips_2_3", c_int64),
        ("flips_3_2", c_int64),
        ("flips_4_4", c_int64),
        ("edge_removals", c_int64),
        ("boundary_flips", c_int64),
        ("node_moves", c_int64),
        ("cycles_run", c_int),
        ("stop_reason", c_int),
        ("seconds", c_double),
        ("initial_median_wcn", c_double),
        ("final_median_wcn", c_double),
        ("initial_p80_wcn", c_double),
        ("final_p80_wcn", c_double),
        ("initial_min_dihedral_deg", c_double),
        ("final_min_dihedral_deg", c_double),
        ("distribution_flips", c_int64),
        ("distribution_moves", c_int64),
        ("distribution_fallback", c_int),
        ("last_improvement", c_int),
        ("node_move_flips", c_int64),
        ("multi_face_removals", c_int64),
        ("lookahead_flip_flips", c_int64),
        ("lookahead_smooth_flips", c_int64),
    ]


class tetmesh_progress(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("stage", c_char_p),
        ("cycle", c_int),
        ("cycles", c_int),
        ("fraction", c_double),
        ("max_cost", c_double),
        ("flips", c_int64),
        ("node_moves", c_int64),
        ("seconds", c_double),
    ]


class tetmesh_quality_stats(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("node_count", c_int64),
        ("tet_count", c_int64),
        ("wcn", c_double * 7),
        ("aspect_ratio", c_double * 7),
        ("min_dihedral_deg", c_double),
        ("max_dihedral_deg", c_double),
        ("max_cost", c_double),
        ("wcn_at_least_2", c_int64),
        ("inverted", c_int64),
        ("reoriented", c_int64),
    ]


class tetmesh_ratio_stats(ctypes.Structure):
    _fields_ = [
        ("edges", c_int64),
        ("min", c_double),
        ("q10", c_double),
        ("q25", c_double),
        ("median", c_double),
        ("q75", c_double),
        ("q90", c_double),
        ("max", c_double),
        ("mean", c_double),
        ("within", c_double),
        ("too_short", c_double),
        ("too_long", c_double),
    ]


class tetmesh_adapt_report(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("splits", c_int64),
        ("boundary_splits", c_int64),
        ("collapses", c_int64),
        ("boundary_collapses", c_int64),
        ("flips", c_int64),
        ("node_moves", c_int64),
        ("passes", c_int),
        ("stop_reason", c_int),
        ("before", tetmesh_ratio_stats),
        ("after", tetmesh_ratio_stats),
        ("max_wcn_before", c_double),
        ("max_wcn_after", c_double),
        ("inverted_after", c_int64),
        ("nodes_before", c_int64),
        ("nodes_after", c_int64),
        ("tets_before", c_int64),
        ("tets_after", c_int64),
        ("hausd", c_double),
        ("seconds", c_double),
    ]


# tetmesh_adapt_stop values, by name.
ADAPT_STOP = {0: "converged", 1: "stalled", 2: "pass_limit", 3: "cancelled"}

# typedef void (*tetmesh_size_fn)(int64_t n, const double* xyz, double* h, void* user_data);
SIZE_FN = ctypes.CFUNCTYPE(None, c_int64, P(c_double), P(c_double), c_void_p)

class tetmesh_generate_report(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("surface_nodes", c_int64),
        ("surface_triangles", c_int64),
        ("recovered_by_flips", c_int64),
        ("steiner_points", c_int64),
        ("missing_after_insertion", c_int64),
        ("recovered_with_steiner", c_int64),
        ("interior_points", c_int64),
        ("refinement_points", c_int64),
        ("simply_partitioned_removed", c_int64),
        ("nodes", c_int64),
        ("tets", c_int64),
        ("max_wcn", c_double),
        ("min_dihedral_deg", c_double),
        ("volume", c_double),
        ("optimize_initial_max_wcn", c_double),
        ("optimize_final_max_wcn", c_double),
        ("optimize_flips", c_int64),
        ("optimize_node_moves", c_int64),
        ("optimize_cycles_run", c_int32),
        ("optimize_stop_reason", c_int32),
        ("seconds_check", c_double),
        ("seconds_box", c_double),
        ("seconds_tiling", c_double),
        ("seconds_boundary_nodes", c_double),
        ("seconds_recovery", c_double),
        ("seconds_outside", c_double),
        ("seconds_refinement", c_double),
        ("seconds_simply_partitioned", c_double),
        ("seconds_optimize", c_double),
        ("seconds_tetgen", c_double),
        ("seconds", c_double),
        ("apex_points", c_int64),
        ("seconds_apex_points", c_double),
        ("apex_moves", c_int64),
        ("seconds_apex_moves", c_double),
    ]


# typedef int (*tetmesh_progress_fn)(const tetmesh_progress* info, void* user_data);
PROGRESS_FN = ctypes.CFUNCTYPE(c_int, P(tetmesh_progress), c_void_p)

# typedef void (*tetmesh_log_fn)(int level, const char* message, void* user_data);
LOG_FN = ctypes.CFUNCTYPE(None, c_int, c_char_p, c_void_p)

# Opaque handles: plain void pointers, the library never sees Python objects.
handle_p = c_void_p
dbl_p = P(c_double)
i32_p = P(c_int32)
i64_p = P(c_int64)

# name: (restype, argtypes)
_PROTOTYPES = {
    "tetmesh_version": (c_int, []),
    "tetmesh_version_compatible": (c_int, [c_int]),
    "tetmesh_status_string": (c_char_p, [c_int]),
    "tetmesh_stop_reason_string": (c_char_p, [c_int]),
    "tetmesh_last_error": (c_char_p, []),
    "tetmesh_create": (c_int, [P(handle_p), c_int, c_int64, dbl_p, c_int64, i32_p, i32_p]),
    "tetmesh_destroy": (None, [handle_p]),
    "tetmesh_clone": (c_int, [handle_p, P(handle_p)]),
    "tetmesh_set_index_base": (c_int, [handle_p, c_int]),
    "tetmesh_get_index_base": (c_int, [handle_p, P(c_int)]),
    "tetmesh_set_log_callback": (c_int, [handle_p, LOG_FN, c_void_p, c_int]),
    "tetmesh_read": (c_int, [c_char_p, P(handle_p)]),
    "tetmesh_write": (c_int, [handle_p, c_char_p]),
    "tetmesh_generate_tetgen": (c_int, [c_char_p, c_char_p, P(handle_p)]),
    "tetmesh_set_boundary": (c_int, [handle_p, c_int64, i32_p, i32_p]),
    "tetmesh_set_fixed_nodes": (c_int, [handle_p, c_int64, i32_p]),
    "tetmesh_options_create": (c_int, [P(handle_p)]),
    "tetmesh_options_destroy": (None, [handle_p]),
    "tetmesh_options_set_int": (c_int, [handle_p, c_char_p, c_int64]),
    "tetmesh_options_set_real": (c_int, [handle_p, c_char_p, c_double]),
    "tetmesh_options_get_real": (c_int, [handle_p, c_char_p, dbl_p]),
    "tetmesh_options_get_bounds": (c_int, [c_char_p, dbl_p, dbl_p, dbl_p]),
    "tetmesh_options_count": (c_int, []),
    "tetmesh_options_info": (c_int, [c_int, P(c_char_p), P(c_char_p), P(c_int)]),
    "tetmesh_optimize": (c_int, [handle_p, handle_p, P(tetmesh_report), PROGRESS_FN, c_void_p]),
    "tetmesh_cost": (c_int, [handle_p, c_int64, dbl_p, dbl_p]),
    "tetmesh_tet_measure": (c_int, [handle_p, c_int, c_int64, dbl_p]),
    "tetmesh_quality": (c_int, [handle_p, P(tetmesh_quality_stats)]),
    "tetmesh_check": (c_int, [handle_p, i64_p]),
    "tetmesh_get_sizes": (c_int, [handle_p, i64_p, i64_p]),
    "tetmesh_get_nodes": (c_int, [handle_p, c_int64, dbl_p]),
    "tetmesh_get_tets": (c_int, [handle_p, c_int64, i32_p, i32_p]),
    "tetmesh_get_boundary_sizes": (c_int, [handle_p, i64_p]),
    "tetmesh_get_boundary": (c_int, [handle_p, c_int64, i32_p, i32_p]),
    "tetmesh_get_fixed_node_count": (c_int, [handle_p, i64_p]),
    "tetmesh_get_fixed_nodes": (c_int, [handle_p, c_int64, i32_p]),
    "tetmesh_sizing_create_uniform": (c_int, [c_double, handle_p, P(handle_p)]),
    "tetmesh_sizing_create_surface": (c_int, [c_int, c_int64, dbl_p, c_int64, i32_p, handle_p,
                                              P(handle_p)]),
    "tetmesh_sizing_create_vdb": (c_int, [c_char_p, handle_p, P(handle_p)]),
    "tetmesh_sizing_write_vdb": (c_int, [handle_p, c_char_p]),
    "tetmesh_sizing_evaluate": (c_int, [handle_p, c_int64, dbl_p, dbl_p]),
    "tetmesh_sizing_destroy": (None, [handle_p]),
    "tetmesh_adapt": (c_int, [handle_p, handle_p, handle_p, P(tetmesh_adapt_report), PROGRESS_FN,
                              c_void_p, P(handle_p)]),
    "tetmesh_get_node_origin": (c_int, [handle_p, c_int64, i64_p]),
    "tetmesh_get_tet_origin": (c_int, [handle_p, c_int64, i64_p]),
    "tetmesh_size_conformity": (c_int, [handle_p, handle_p, P(tetmesh_ratio_stats)]),
    "tetmesh_sizing_create_nodal": (c_int, [handle_p, c_int64, dbl_p, handle_p, P(handle_p)]),
    "tetmesh_sizing_create_nodal_sol": (c_int, [handle_p, c_char_p, handle_p, P(handle_p)]),
    "tetmesh_sizing_create_callback": (c_int, [SIZE_FN, c_void_p, handle_p, P(handle_p)]),
    "tetmesh_options_set_holes": (c_int, [handle_p, c_int64, dbl_p]),
    "tetmesh_options_set_regions": (c_int, [handle_p, c_int64, dbl_p, i32_p]),
    "tetmesh_generate": (c_int, [c_int, c_int64, dbl_p, c_int64, i32_p, i32_p, handle_p, handle_p,
                                 P(tetmesh_generate_report), PROGRESS_FN, c_void_p, P(handle_p)]),
    "tetmesh_generate_file": (c_int, [c_char_p, c_char_p, handle_p, handle_p,
                                      P(tetmesh_generate_report), PROGRESS_FN, c_void_p,
                                      P(handle_p)]),
    "tetmesh_sizing_create_surface_file": (c_int, [c_char_p, handle_p, P(handle_p)]),
    "tetmesh_surface_wcn_bound": (c_int, [c_int, c_int64, dbl_p, c_int64, i32_p, dbl_p, i64_p]),
    "tetmesh_create_flags": (c_int, [P(handle_p), c_int, c_int64, dbl_p, c_int64, i32_p, i32_p,
                                     c_int]),
    "tetmesh_read_flags": (c_int, [c_char_p, c_int, P(handle_p)]),
    "tetmesh_set_nodes": (c_int, [handle_p, c_int64, dbl_p]),
    "tetmesh_displace": (c_int, [handle_p, c_int64, dbl_p, handle_p, dbl_p]),
    "tetmesh_locator_create": (c_int, [handle_p, P(handle_p)]),
    "tetmesh_locate": (c_int, [handle_p, c_int64, dbl_p, i32_p, dbl_p, dbl_p]),
    "tetmesh_locator_destroy": (None, [handle_p]),
    "tetmesh_transfer_nodal": (c_int, [handle_p, handle_p, c_int, c_int64, dbl_p, c_int64, dbl_p,
                                       i64_p]),
    "tetmesh_transfer_cell": (c_int, [handle_p, handle_p, c_int, c_int64, dbl_p, c_int64, dbl_p]),
}


def _installed_library(here):
    """The library this package was built or installed with (_location.py), or None."""
    try:
        from ._location import LIBRARY
    except ImportError:  # pip-installed from the source tree: no library of its own
        return None
    return os.path.normpath(os.path.join(here, LIBRARY))  # LIBRARY may be relative to here


def _candidates():
    """Library paths to try, in order (see the module docstring)."""
    env = os.environ.get("TETMESH_LIBRARY")
    if env:
        # An explicit path is authoritative: do not silently fall back to another copy.
        return [env]
    here = os.path.dirname(os.path.abspath(__file__))  # .../tetmesh
    paths = []
    own = _installed_library(here)
    if own:
        paths.append(own)
    # A source checkout: bindings/python/tetmesh -> build/lib of the repository root.
    paths.append(os.path.normpath(os.path.join(here, "..", "..", "..", "build", "lib",
                                               "libtetmesh.so")))
    found = ctypes.util.find_library("tetmesh")
    if found:
        paths.append(found)
    return paths


def load():
    """Loads libtetmesh and declares every prototype; raises OSError naming what was tried."""
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path + " (missing)")
            continue
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
            continue
        for name, (restype, argtypes) in _PROTOTYPES.items():
            fn = getattr(lib, name)
            fn.restype = restype
            fn.argtypes = argtypes
        return lib
    raise OSError("libtetmesh not found; set TETMESH_LIBRARY to its full path. Tried: "
                  + "; ".join(tried))


lib = load()
