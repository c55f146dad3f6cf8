"""Python binding of tetmesh, the tetrahedral mesh optimizer, over its C ABI via ctypes.

The library is found through $TETMESH_LIBRARY (full path), else the library this package
was installed with by CMake, else the source tree's build/lib/libtetmesh.so, else
ctypes.util.find_library("tetmesh"). tetmesh.__version__ is the version the package was
built from (CMake's project(VERSION)); tetmesh.version() is the loaded library's.

Example::

    import numpy as np, tetmesh
    with tetmesh.Mesh(xyz, tets) as m:          # xyz float64 (n, 3), tets int32 (m, 4)
        report = m.optimize(cycles=20, threshold=0.4)
        new_xyz, new_tets = m.xyz, m.tets

Errors raise tetmesh.Error(status, message); a failed call leaves the mesh as it was.

Logging: silent by default; m.set_log(callback, level="info") sends the optimizer's messages
(callback(level_name, message)) for this mesh and its clones.

Cancellation: when the progress callback returns True, optimize() does NOT raise; it returns
the report with report["stop_reason"] == "cancelled" and the mesh holds the valid, no-worse
partial result (the C API's documented behaviour for TETMESH_CANCELLED).
"""

import ctypes
import numbers
import os

import numpy as np

from . import _lib
from ._lib import __version__, lib

__all__ = ["Error", "Mesh", "Sizing", "Locator", "transfer_nodal", "transfer_cell", "version",
           "version_compatible", "options", "surface_wcn_bound", "__version__"]


class Error(RuntimeError):
    """A failed tetmesh call: .status (negative tetmesh_status), .status_name, .message.

    .message is tetmesh_last_error(), naming the C function and the offending argument.
    """

    def __init__(self, status, message):
        self.status = int(status)
        self.status_name = lib.tetmesh_status_string(self.status).decode()
        self.message = message
        super().__init__("%s (%s, status %d)" % (message, self.status_name, self.status))


def _check(status):
    """Returns a status >= 0, raises Error for < 0 with the thread's last error message."""
    if status < 0:
        # Read the message right away: it is only valid until the next failing call.
        raise Error(status, lib.tetmesh_last_error().decode(errors="replace"))
    return status


def version():
    """Version of the loaded library as a string, e.g. "0.2.0" (tetmesh.__version__ is the
    package's)."""
    v = lib.tetmesh_version()
    return "%d.%d.%d" % (v // 10000, v // 100 % 100, v % 100)


def version_compatible(header_version=None):
    """True when the loaded library can serve this binding (or a program built against
    header_version, a TETMESH_VERSION_NUMBER): same major, same minor while major is 0, and
    the library not older."""
    v = _lib.VERSION_NUMBER if header_version is None else int(header_version)
    return lib.tetmesh_version_compatible(v) == 1


_LOG_NAMES = {value: name for name, value in _lib.LOG_LEVELS.items()}


class _LogSink:
    """The C thunk of a log callback, shared by a mesh and its clones (tetmesh_clone copies
    the C function pointer, so the thunk must live as long as any handle that holds it).
    Exceptions from the callback cannot unwind through C: they are kept in .raised and
    re-raised by optimize() once the run is over."""

    def __init__(self, callback):
        self.callback = callback
        self.raised = []

        def trampoline(level, message, _user):
            try:
                text = message.decode(errors="replace") if message else ""
                callback(_LOG_NAMES.get(level, str(level)), text)
            except BaseException as e:  # noqa: B902 - KeyboardInterrupt too
                self.raised.append(e)

        self.thunk = _lib.LOG_FN(trampoline)


def options():
    """The optimizer's options: {key: {"doc", "integer", "min", "max", "default"}}."""
    out = {}
    for i in range(lib.tetmesh_options_count()):
        key, doc, is_int = ctypes.c_char_p(), ctypes.c_char_p(), ctypes.c_int()
        _check(lib.tetmesh_options_info(i, ctypes.byref(key), ctypes.byref(doc), ctypes.byref(is_int)))
        lo, hi, default = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        _check(lib.tetmesh_options_get_bounds(key.value, ctypes.byref(lo), ctypes.byref(hi),
                                              ctypes.byref(default)))
        out[key.value.decode()] = {"doc": doc.value.decode(), "integer": bool(is_int.value),
                                   "min": lo.value, "max": hi.value, "default": default.value}
    return out


def _checked_cast(a, dtype, name):
    """np.asarray(a) cast to dtype, refusing casts that would change ids silently
    (1.5 -> 1, 2**32 -> 0): numpy's astype truncates and wraps without a word."""
    src = np.asarray(a)
    if np.issubdtype(dtype, np.integer) and src.size:
        if src.dtype.kind not in "iu":
            raise TypeError("%s must hold integers, got dtype %s" % (name, src.dtype))
        info = np.iinfo(dtype)
        if src.min() < info.min or src.max() > info.max:
            raise ValueError("%s has values outside the %s range" % (name, np.dtype(dtype).name))
    return src.astype(dtype, copy=False)


def _as_c_array(a, dtype, cols, name):
    """`a` as a C-contiguous (k, cols) array of `dtype`; `a` itself when it already is one.

    Returning the very same object (no np.ascontiguousarray, no copy) matters for large
    meshes: the library copies the data anyway, a second copy here would be pure waste.
    """
    if (isinstance(a, np.ndarray) and a.dtype == dtype and a.ndim == 2 and a.shape[1] == cols
            and a.flags.c_contiguous):
        return a
    arr = np.ascontiguousarray(_checked_cast(a, dtype, name))
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise ValueError("%s must have shape (k, %d), got %s" % (name, cols, arr.shape))
    return arr


def _as_c_vector(a, name):
    """`a` as a C-contiguous 1-D int32 array (itself when it already is one)."""
    if isinstance(a, np.ndarray) and a.dtype == np.int32 and a.ndim == 1 and a.flags.c_contiguous:
        return a
    arr = np.ascontiguousarray(_checked_cast(a, np.int32, name))
    if arr.ndim != 1:
        raise ValueError("%s must be 1-D, got shape %s" % (name, arr.shape))
    return arr


def _ptr(arr, ctype):
    """Pointer to an array's data for ctypes (NULL for None)."""
    return None if arr is None else arr.ctypes.data_as(ctypes.POINTER(ctype))


def _options_handle(options):
    """A new tetmesh_options_t holding `options` by key (caller destroys it)."""
    opts = _lib.handle_p()
    _check(lib.tetmesh_options_create(ctypes.byref(opts)))
    try:
        for key, value in options.items():
            k = key.encode()
            if isinstance(value, numbers.Integral):
                _check(lib.tetmesh_options_set_int(opts, k, int(value)))
            elif isinstance(value, numbers.Real):
                _check(lib.tetmesh_options_set_real(opts, k, float(value)))
            else:
                raise TypeError("option %r must be an int or a float, got %r" % (key, value))
    except BaseException:
        lib.tetmesh_options_destroy(opts)
        raise
    return opts


class _Handle:
    """The lifetime of one library handle: `_h` holds it, `_destroy_name` names the C function
    that frees it and `_what` names it in errors. close() frees it now (safe twice), the context
    manager frees it on exit, __del__ otherwise."""

    _destroy_name = None
    _what = "handle"

    @property
    def _handle(self):
        if getattr(self, "_h", None) is None:
            raise ValueError("the %s is closed" % self._what)
        return self._h

    def close(self):
        """Frees the handle now; later calls raise ValueError. Safe to call twice."""
        h, self._h = getattr(self, "_h", None), None
        if h is not None:
            getattr(lib, self._destroy_name)(h)

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Sizing(_Handle):
    """An immutable sizing field h(x) (a tetmesh_sizing_t handle), safe to evaluate from
    several threads. Build it with Sizing.uniform, Sizing.surface or Sizing.vdb; hmin, hmax
    and hgrad are keyword arguments of the constructors (there are no setters)."""

    _destroy_name = "tetmesh_sizing_destroy"
    _what = "sizing field"


    def __init__(self):
        raise TypeError("use Sizing.uniform, Sizing.surface or Sizing.vdb")

    @classmethod
    def _build(cls, create, params):
        opts = _options_handle(params)
        try:
            h = _lib.handle_p()
            _check(create(opts, ctypes.byref(h)))
        finally:
            lib.tetmesh_options_destroy(opts)
        s = cls.__new__(cls)
        s._h = h
        return s

    @classmethod
    def uniform(cls, h, **params):
        """h(x) = h everywhere (h > 0)."""
        return cls._build(lambda o, out: lib.tetmesh_sizing_create_uniform(float(h), o, out), params)

    @classmethod
    def surface(cls, xyz, tris, base=0, **params):
        """The default field of a closed surface: xyz float64 (n, 3), tris int32 (m, 3) in
        index base `base`; params hmin, hmax, hgrad."""
        xyz = _as_c_array(xyz, np.float64, 3, "xyz")
        tris = _as_c_array(tris, np.int32, 3, "tris")
        return cls._build(lambda o, out: lib.tetmesh_sizing_create_surface(
            int(base), xyz.shape[0], _ptr(xyz, ctypes.c_double), tris.shape[0],
            _ptr(tris, ctypes.c_int32), o, out), params)

    @classmethod
    def surface_file(cls, path, **params):
        """The default field of a surface file (.off .stl .obj .mesh), the one
        Mesh.generate_file uses without a sizing; params hmin, hmax, hgrad."""
        return cls._build(lambda o, out: lib.tetmesh_sizing_create_surface_file(
            os.fsencode(path), o, out), params)

    @classmethod
    def vdb(cls, path, **params):
        """A .vdb file holding a float grid named "size"."""
        return cls._build(lambda o, out: lib.tetmesh_sizing_create_vdb(os.fsencode(path), o, out),
                          params)

    @classmethod
    def nodal(cls, mesh, h, **params):
        """A size per node of `mesh` (h: one float per node, finite and > 0), interpolated
        linearly over its tets into a grid, clamped to [hmin, hmax] and graded with hgrad."""
        h = np.ascontiguousarray(_checked_cast(h, np.float64, "h"))
        if h.ndim != 1:
            raise ValueError("h must be 1-D, got shape %s" % (h.shape,))
        return cls._build(lambda o, out: lib.tetmesh_sizing_create_nodal(
            mesh._handle, h.shape[0], _ptr(h, ctypes.c_double), o, out), params)

    @classmethod
    def nodal_sol(cls, mesh, path, **params):
        """The nodal sizes of a Medit .sol file (first field scalar, one value per node)."""
        return cls._build(lambda o, out: lib.tetmesh_sizing_create_nodal_sol(
            mesh._handle, os.fsencode(path), o, out), params)

    @classmethod
    def callback(cls, fn, **params):
        """A field that calls fn(xyz) -> h: xyz a float64 (k, 3) array, h k positive values.
        An exception in fn makes the call that evaluates the field fail; Mesh.adapt and
        evaluate re-raise it."""
        raised = []

        def trampoline(n, xyz, h, _user):
            out = np.ctypeslib.as_array(h, shape=(n,))
            try:
                pts = np.ctypeslib.as_array(xyz, shape=(n, 3))
                out[:] = np.asarray(fn(pts), dtype=np.float64).reshape(n)
            except BaseException as e:  # noqa: B902 - must not unwind through C
                raised.append(e)
                out[:] = np.nan
        thunk = _lib.SIZE_FN(trampoline)
        s = cls._build(lambda o, out: lib.tetmesh_sizing_create_callback(thunk, None, o, out),
                       params)
        s._thunk = thunk  # the C function pointer lives as long as the field
        s._raised = raised
        return s

    def _reraise(self):
        raised = getattr(self, "_raised", None)
        if raised:
            e = raised[0]
            del raised[:]
            raise e

    def write_vdb(self, path):
        """Writes a grid field (not a uniform one) as a .vdb float grid named "size"."""
        _check(lib.tetmesh_sizing_write_vdb(self._handle, os.fsencode(path)))

    def evaluate(self, xyz):
        """h at each point of xyz (k, 3), as a float64 array of k values."""
        pts = _as_c_array(xyz, np.float64, 3, "xyz")
        out = np.empty(pts.shape[0], dtype=np.float64)
        status = lib.tetmesh_sizing_evaluate(self._handle, pts.shape[0],
                                             _ptr(pts, ctypes.c_double), _ptr(out, ctypes.c_double))
        self._reraise()
        _check(status)
        return out



def surface_wcn_bound(xyz, tris, base=0):
    """(bound, worst triangle): the surface's lower bound on the max WCN of any mesh keeping
    it, and the triangle (in `base`) attaining it. xyz float64 (n, 3), tris int (m, 3)."""
    xyz = _as_c_array(xyz, np.float64, 3, "xyz")
    tris = _as_c_array(tris, np.int32, 3, "tris")
    bound, worst = ctypes.c_double(), ctypes.c_int64()
    _check(lib.tetmesh_surface_wcn_bound(int(base), xyz.shape[0], _ptr(xyz, ctypes.c_double),
                                         tris.shape[0], _ptr(tris, ctypes.c_int32),
                                         ctypes.byref(bound), ctypes.byref(worst)))
    return bound.value, worst.value


def _generation_options(holes, regions, options):
    """An option set with the keys of `options` and the hole and region points."""
    opts = _options_handle(options)
    try:
        if holes is not None:
            pts = _as_c_array(holes, np.float64, 3, "holes")
            _check(lib.tetmesh_options_set_holes(opts, pts.shape[0], _ptr(pts, ctypes.c_double)))
        if regions is not None:
            rows = list(regions)
            pts = _as_c_array([r[:3] for r in rows] or np.zeros((0, 3)), np.float64, 3, "regions")
            refs = _as_c_vector([int(r[3]) for r in rows], "region refs")
            _check(lib.tetmesh_options_set_regions(opts, pts.shape[0], _ptr(pts, ctypes.c_double),
                                                   _ptr(refs, ctypes.c_int32)))
    except BaseException:
        lib.tetmesh_options_destroy(opts)
        raise
    return opts


def _run_generate(call, sizing, holes, regions, progress, options):
    """Runs a tetmesh_generate* call(sizing, opts, report, cb, out); (Mesh, report dict)."""
    opts = _generation_options(holes, regions, options)
    try:
        report = _lib.tetmesh_generate_report()
        report.struct_size = ctypes.sizeof(report)
        raised = []
        cb = ctypes.cast(None, _lib.PROGRESS_FN)
        if progress is not None:
            def trampoline(info, _user):
                try:
                    p = info.contents
                    return 1 if progress(p.stage.decode(), p.fraction) else 0
                except BaseException as e:  # noqa: B902 - KeyboardInterrupt too
                    raised.append(e)
                    return 1
            cb = _lib.PROGRESS_FN(trampoline)
        h = _lib.handle_p()
        status = call(None if sizing is None else sizing._handle, opts, ctypes.byref(report), cb,
                      ctypes.byref(h))
        if raised:
            if h:
                lib.tetmesh_destroy(h)
            raise raised[0]
        _check(status)
    finally:
        lib.tetmesh_options_destroy(opts)
    out = {name: getattr(report, name) for name, _ in _lib.tetmesh_generate_report._fields_
           if name != "struct_size"}
    out["optimize_stop_reason"] = lib.tetmesh_stop_reason_string(
        report.optimize_stop_reason).decode()
    return Mesh._from_handle(h), out


class Mesh(_Handle):
    """A tetrahedral mesh owned by the library (a tetmesh_t handle).

    Mesh(xyz, tets, base=0, refs=None): xyz float64 (n, 3), tets int32 (m, 4) node ids in
    index base `base` (0 or 1), positively oriented; refs optional int32 (m,) region per tet.
    The library copies the arrays. Use as a context manager (or call close()) to free the
    handle deterministically; __del__ frees it otherwise.
    """

    _destroy_name = "tetmesh_destroy"
    _what = "mesh"


    def __init__(self, xyz, tets, base=0, refs=None, allow_inverted=False):
        self._h = None
        self._log = None
        xyz = _as_c_array(xyz, np.float64, 3, "xyz")
        tets = _as_c_array(tets, np.int32, 4, "tets")
        if refs is not None:
            refs = _as_c_vector(refs, "refs")
            if refs.shape[0] != tets.shape[0]:
                raise ValueError("refs has %d values for %d tets" % (refs.shape[0], tets.shape[0]))
        h = _lib.handle_p()
        if allow_inverted:  # a tangled mesh: inverted tets are kept and counted
            _check(lib.tetmesh_create_flags(ctypes.byref(h), int(base), xyz.shape[0],
                                            _ptr(xyz, ctypes.c_double), tets.shape[0],
                                            _ptr(tets, ctypes.c_int32), _ptr(refs, ctypes.c_int32),
                                            _lib.ALLOW_INVERTED))
        else:
            _check(lib.tetmesh_create(ctypes.byref(h), int(base), xyz.shape[0],
                                      _ptr(xyz, ctypes.c_double), tets.shape[0],
                                      _ptr(tets, ctypes.c_int32), _ptr(refs, ctypes.c_int32)))
        self._h = h

    @classmethod
    def _from_handle(cls, h):
        m = cls.__new__(cls)
        m._h = h
        m._log = None
        return m

    @classmethod
    def read(cls, path, allow_inverted=False):
        """Reads a volume mesh (.mesh .meshb .node/.ele .vtu); index base 0.

        The file's Triangles become the boundary, its RequiredVertices the fixed nodes.
        allow_inverted: accept a tangled mesh (inverted tets are kept and counted).
        """
        h = _lib.handle_p()
        if allow_inverted:
            _check(lib.tetmesh_read_flags(os.fsencode(path), _lib.ALLOW_INVERTED, ctypes.byref(h)))
        else:
            _check(lib.tetmesh_read(os.fsencode(path), ctypes.byref(h)))
        return cls._from_handle(h)

    @classmethod
    def generate_tetgen(cls, surface_path, switches="pq1.414Y"):
        """Volume mesh of a closed surface file (.off .stl .obj .mesh) by TetGen with the
        given switches; index base 0. Error with status "unsupported" when the library was
        built without TetGen."""
        h = _lib.handle_p()
        _check(lib.tetmesh_generate_tetgen(os.fsencode(surface_path), switches.encode(),
                                           ctypes.byref(h)))
        return cls._from_handle(h)

    @classmethod
    def generate(cls, xyz, tris, tags=None, base=0, sizing=None, holes=None, regions=None,
                 progress=None, **options):
        """Volume mesh of a closed surface; returns (Mesh, report dict).

        xyz float64 (n, 3), tris int (m, 3) in index base `base` (the mesh gets that base),
        tags optional int (m,). sizing: a Sizing, or None for the surface's own field
        (options hmin, hmax, hgrad). holes: points (k, 3); regions: rows (x, y, z, ref).
        options by key: mesher (0 seed, 1 TetGen), feature_angle, generate_optimize,
        generate_seed and the optimizer's keys. progress: callable(stage, fraction) -> bool,
        True cancels (Error with status "cancelled"). A bad surface raises Error with status
        "invalid mesh" naming the triangles.
        """
        xyz = _as_c_array(xyz, np.float64, 3, "xyz")
        tris = _as_c_array(tris, np.int32, 3, "tris")
        if tags is not None:
            tags = _as_c_vector(tags, "tags")
            if tags.shape[0] != tris.shape[0]:
                raise ValueError("tags has %d values for %d triangles" % (tags.shape[0], tris.shape[0]))
        return _run_generate(
            lambda s, o, r, cb, out: lib.tetmesh_generate(
                int(base), xyz.shape[0], _ptr(xyz, ctypes.c_double), tris.shape[0],
                _ptr(tris, ctypes.c_int32), _ptr(tags, ctypes.c_int32), s, o, r, cb, None, out),
            sizing, holes, regions, progress, options)

    @classmethod
    def generate_file(cls, surface_path, tags_path=None, sizing=None, holes=None, regions=None,
                      progress=None, **options):
        """Mesh.generate from a surface file (.off .stl .obj .mesh) and an optional .tags
        file; index base 0. Returns (Mesh, report dict)."""
        tags = None if tags_path is None else os.fsencode(tags_path)
        return _run_generate(
            lambda s, o, r, cb, out: lib.tetmesh_generate_file(
                os.fsencode(surface_path), tags, s, o, r, cb, None, out),
            sizing, holes, regions, progress, options)

    def write(self, path):
        """Writes the mesh with boundary and fixed nodes; the format follows the extension."""
        _check(lib.tetmesh_write(self._handle, os.fsencode(path)))

    def clone(self):
        """Deep copy (index base and log callback included)."""
        h = _lib.handle_p()
        _check(lib.tetmesh_clone(self._handle, ctypes.byref(h)))
        m = Mesh._from_handle(h)
        m._log = self._log  # the clone's handle calls the same C thunk
        return m

    # ---- lifetime ----


    def __repr__(self):
        if self._h is None:
            return "<tetmesh.Mesh closed>"
        n, m = self.sizes
        return "<tetmesh.Mesh %d nodes, %d tets, base %d>" % (n, m, self.base)

    def set_nodes(self, xyz):
        """Replaces every coordinate (xyz float64 (n, 3), n the node count); tets may become
        inverted (counted in quality()["inverted"])."""
        xyz = _as_c_array(xyz, np.float64, 3, "xyz")
        _check(lib.tetmesh_set_nodes(self._handle, xyz.shape[0], _ptr(xyz, ctypes.c_double)))

    def displace(self, disp, **options):
        """Moves every node by achieved * disp (float64 (n, 3)), achieved the largest fraction
        in [0, 1] the mesh can follow while staying valid (smoothing in between; options
        sweeps, beta). Returns achieved (1.0: all of it)."""
        disp = _as_c_array(disp, np.float64, 3, "disp")
        opts = _options_handle(options)
        achieved = ctypes.c_double()
        try:
            _check(lib.tetmesh_displace(self._handle, disp.shape[0], _ptr(disp, ctypes.c_double),
                                        opts, ctypes.byref(achieved)))
        finally:
            lib.tetmesh_options_destroy(opts)
        return achieved.value

    # ---- constraints ----

    def set_fixed(self, ids):
        """Replaces the set of fixed nodes (ids in the mesh's base); empty clears it."""
        ids = _as_c_vector(ids, "ids")
        _check(lib.tetmesh_set_fixed_nodes(self._handle, ids.shape[0], _ptr(ids, ctypes.c_int32)))

    def set_boundary(self, tris, tags=None):
        """Declares boundary triangles (k, 3) (mesh faces, any winding) with optional tags (k,)."""
        tris = _as_c_array(tris, np.int32, 3, "tris")
        if tags is not None:
            tags = _as_c_vector(tags, "tags")
            if tags.shape[0] != tris.shape[0]:
                raise ValueError("tags has %d values for %d triangles" % (tags.shape[0], tris.shape[0]))
        _check(lib.tetmesh_set_boundary(self._handle, tris.shape[0], _ptr(tris, ctypes.c_int32),
                                        _ptr(tags, ctypes.c_int32)))

    # ---- logging ----

    def set_log(self, callback, level="info"):
        """Sends the library's log messages for this mesh to callback(level_name, message),
        level_name one of "error", "warning", "info", "debug"; only messages at `level` or
        more severe are delivered. callback None turns logging off (the default: silent).
        Called on the thread running optimize(); an exception raised in the callback is
        re-raised by optimize() after the run (the mesh keeps the run's result).
        Clones made afterwards share the callback.
        """
        if isinstance(level, str):
            if level.lower() not in _lib.LOG_LEVELS:
                raise ValueError("level %r is not one of %s" % (level, ", ".join(_lib.LOG_LEVELS)))
            max_level = _lib.LOG_LEVELS[level.lower()]
        elif isinstance(level, numbers.Integral) and not isinstance(level, bool):
            max_level = int(level)  # out of range: the library's invalid-argument error
        else:
            raise TypeError("level must be a level name or an int, got %r" % (level,))
        if callback is not None and not callable(callback):
            raise TypeError("callback must be callable or None, got %r" % (callback,))
        sink = _LogSink(callback) if callback is not None else None
        thunk = sink.thunk if sink is not None else ctypes.cast(None, _lib.LOG_FN)
        _check(lib.tetmesh_set_log_callback(self._handle, thunk, None, max_level))
        # Only now, once the library holds the new pointer, drop the old thunk.
        self._log = sink

    # ---- optimization ----

    def optimize(self, progress=None, **options):
        """Runs the optimizer; returns the report as a dict.

        options: by key (see tetmesh.options()), e.g. cycles=20, threshold=0.4. Python ints
        (and bools) go through tetmesh_options_set_int, floats through _set_real, so
        cycles=2.5 is rejected rather than truncated. Unknown keys and out-of-bounds values
        raise Error before anything runs.

        progress: optional callable(stage, fraction, max_cost) -> bool, called on this
        thread; returning True cancels. The mesh then keeps the valid, no-worse partial
        result and the report has stop_reason "cancelled" (no exception). An exception
        raised in the callback cancels the run and is re-raised here.

        Report keys: the tetmesh_report fields, stop_reason as a string ("converged",
        "no_improvement", "cycle_limit", "cancelled") and status ("ok", "stopped early",
        "cancelled").
        """
        opts = _lib.handle_p()
        _check(lib.tetmesh_options_create(ctypes.byref(opts)))
        try:
            for key, value in options.items():
                k = key.encode()
                if isinstance(value, numbers.Integral):
                    _check(lib.tetmesh_options_set_int(opts, k, int(value)))
                elif isinstance(value, numbers.Real):
                    _check(lib.tetmesh_options_set_real(opts, k, float(value)))
                else:
                    raise TypeError("option %r must be an int or a float, got %r" % (key, value))

            report = _lib.tetmesh_report()
            report.struct_size = ctypes.sizeof(report)
            raised = []
            cb = ctypes.cast(None, _lib.PROGRESS_FN)  # NULL (ctypes refuses a bare None)
            if progress is not None:
                def trampoline(info, _user):
                    # Exceptions must not unwind through C: store, cancel, re-raise below.
                    try:
                        p = info.contents
                        return 1 if progress(p.stage.decode(), p.fraction, p.max_cost) else 0
                    except BaseException as e:  # noqa: B902 - KeyboardInterrupt too
                        raised.append(e)
                        return 1
                # `cb` is a local that lives until tetmesh_optimize returns, which keeps the
                # C thunk alive for every call the library makes into it.
                cb = _lib.PROGRESS_FN(trampoline)
            log = self._log
            if log is not None:
                del log.raised[:]
            status = lib.tetmesh_optimize(self._handle, opts, ctypes.byref(report), cb, None)
            if raised:
                raise raised[0]
            if log is not None and log.raised:
                e = log.raised[0]
                del log.raised[:]
                raise e
            if status != _lib.CANCELLED:
                _check(status)
        finally:
            lib.tetmesh_options_destroy(opts)

        out = {name: getattr(report, name) for name, _ in _lib.tetmesh_report._fields_
               if name != "struct_size"}
        out["stop_reason"] = lib.tetmesh_stop_reason_string(report.stop_reason).decode()
        out["status"] = lib.tetmesh_status_string(status).decode()
        return out

    # ---- adaptation ----

    def adapt(self, sizing, progress=None, **options):
        """Adapts a copy of the mesh to `sizing` (a Sizing); returns (new Mesh, report dict).

        options by key: hausd, adapt_passes and the optimizer's keys (its final run).
        progress: optional callable(pass_, passes) -> bool, after each pass; True cancels
        (the result holds the valid partial mesh). Report keys: the tetmesh_adapt_report
        fields (before/after as dicts), stop_reason as a string and status.
        """
        opts = _options_handle(options)
        raised = []
        try:
            report = _lib.tetmesh_adapt_report()
            report.struct_size = ctypes.sizeof(report)
            cb = ctypes.cast(None, _lib.PROGRESS_FN)
            if progress is not None:
                def trampoline(info, _user):
                    try:
                        p = info.contents
                        return 1 if progress(p.cycle, p.cycles) else 0
                    except BaseException as e:  # noqa: B902
                        raised.append(e)
                        return 1
                cb = _lib.PROGRESS_FN(trampoline)
            out = _lib.handle_p()
            status = lib.tetmesh_adapt(self._handle, sizing._handle, opts, ctypes.byref(report),
                                       cb, None, ctypes.byref(out))
        finally:
            lib.tetmesh_options_destroy(opts)
        result = Mesh._from_handle(out) if out else None
        if raised:
            raise raised[0]
        sizing._reraise()
        if status not in (_lib.CANCELLED, _lib.STOPPED_EARLY):
            _check(status)

        def stats(s):
            return {name: getattr(s, name) for name, _ in _lib.tetmesh_ratio_stats._fields_}
        rep = {}
        for name, _ in _lib.tetmesh_adapt_report._fields_:
            if name == "struct_size":
                continue
            value = getattr(report, name)
            rep[name] = stats(value) if name in ("before", "after") else value
        rep["stop_reason"] = _lib.ADAPT_STOP.get(report.stop_reason, "unknown")
        rep["status"] = lib.tetmesh_status_string(status).decode()
        return result, rep

    @property
    def node_origin(self):
        """For each node: its id in the mesh it was adapted from (this mesh's base), or -1 for
        a new node; for a mesh not made by adapt, each node's own id. int64 array."""
        out = np.empty(self.sizes[0], dtype=np.int64)
        _check(lib.tetmesh_get_node_origin(self._handle, out.shape[0], _ptr(out, ctypes.c_int64)))
        return out

    @property
    def tet_origin(self):
        """For each tet: the tet it was in the input (this mesh's base), or -1 for a tet made
        by a split, collapse or flip. int64 array."""
        out = np.empty(self.sizes[1], dtype=np.int64)
        _check(lib.tetmesh_get_tet_origin(self._handle, out.shape[0], _ptr(out, ctypes.c_int64)))
        return out

    def size_conformity(self, sizing):
        """Statistics of L = |e| / h(midpoint) over the edges, as a dict (within: the fraction
        in [1/sqrt2, sqrt2])."""
        s = _lib.tetmesh_ratio_stats()
        status = lib.tetmesh_size_conformity(self._handle, sizing._handle, ctypes.byref(s))
        sizing._reraise()
        _check(status)
        return {name: getattr(s, name) for name, _ in _lib.tetmesh_ratio_stats._fields_}

    # ---- quality ----

    _PERCENTILES = ("min", "p20", "p40", "median", "p60", "p80", "max")

    def quality(self):
        """The statistics table as a dict; wcn and aspect_ratio are dicts over
        min/p20/p40/median/p60/p80/max (tets with positive volume)."""
        s = _lib.tetmesh_quality_stats()
        s.struct_size = ctypes.sizeof(s)
        _check(lib.tetmesh_quality(self._handle, ctypes.byref(s)))
        return {
            "node_count": s.node_count,
            "tet_count": s.tet_count,
            "wcn": dict(zip(self._PERCENTILES, s.wcn)),
            "aspect_ratio": dict(zip(self._PERCENTILES, s.aspect_ratio)),
            "min_dihedral_deg": s.min_dihedral_deg,
            "max_dihedral_deg": s.max_dihedral_deg,
            "max_cost": s.max_cost,
            "wcn_at_least_2": s.wcn_at_least_2,
            "inverted": s.inverted,
            "reoriented": s.reoriented,
        }

    def cost(self):
        """(per-tet cost c_W as a float64 array, max cost)."""
        per_tet = np.empty(self.sizes[1], dtype=np.float64)
        max_cost = ctypes.c_double()
        _check(lib.tetmesh_cost(self._handle, per_tet.shape[0], _ptr(per_tet, ctypes.c_double),
                                ctypes.byref(max_cost)))
        return per_tet, max_cost.value

    def tet_measure(self, measure):
        """One value per tet, a new float64 array: measure is one of "wcn", "cost",
        "aspect_ratio", "min_dihedral", "max_dihedral" (degrees), "volume" (signed), "region"."""
        if measure not in _lib.MEASURES:
            raise ValueError("measure %r is not one of %s" % (measure, ", ".join(_lib.MEASURES)))
        out = np.empty(self.sizes[1], dtype=np.float64)
        _check(lib.tetmesh_tet_measure(self._handle, _lib.MEASURES[measure], out.shape[0],
                                       _ptr(out, ctypes.c_double)))
        return out

    def check(self):
        """Full validity check; raises Error (with .bad_tet, in the mesh's base, or -1)."""
        bad = ctypes.c_int64(-1)
        status = lib.tetmesh_check(self._handle, ctypes.byref(bad))
        try:
            _check(status)
        except Error as e:
            e.bad_tet = bad.value
            raise

    # ---- arrays back (always new arrays filled by the library) ----

    @property
    def sizes(self):
        """(node count, tet count)."""
        n, m = ctypes.c_int64(), ctypes.c_int64()
        _check(lib.tetmesh_get_sizes(self._handle, ctypes.byref(n), ctypes.byref(m)))
        return n.value, m.value

    @property
    def base(self):
        """Index base (0 or 1) of every id going in and out of this mesh."""
        b = ctypes.c_int()
        _check(lib.tetmesh_get_index_base(self._handle, ctypes.byref(b)))
        return b.value

    @base.setter
    def base(self, value):
        _check(lib.tetmesh_set_index_base(self._handle, int(value)))

    @property
    def xyz(self):
        """Node coordinates, a new float64 (n, 3) array."""
        out = np.empty((self.sizes[0], 3), dtype=np.float64)
        _check(lib.tetmesh_get_nodes(self._handle, out.shape[0], _ptr(out, ctypes.c_double)))
        return out

    @property
    def tets(self):
        """Tets, a new int32 (m, 4) array of node ids in the mesh's base."""
        out = np.empty((self.sizes[1], 4), dtype=np.int32)
        _check(lib.tetmesh_get_tets(self._handle, out.shape[0], _ptr(out, ctypes.c_int32), None))
        return out

    @property
    def refs(self):
        """Region reference per tet, a new int32 (m,) array."""
        m = self.sizes[1]
        tets = np.empty((m, 4), dtype=np.int32)
        out = np.empty(m, dtype=np.int32)
        _check(lib.tetmesh_get_tets(self._handle, m, _ptr(tets, ctypes.c_int32), _ptr(out, ctypes.c_int32)))
        return out

    @property
    def boundary(self):
        """(tris int32 (k, 3) outward, canonical order; tags int32 (k,))."""
        k = ctypes.c_int64()
        _check(lib.tetmesh_get_boundary_sizes(self._handle, ctypes.byref(k)))
        tris = np.empty((k.value, 3), dtype=np.int32)
        tags = np.empty(k.value, dtype=np.int32)
        _check(lib.tetmesh_get_boundary(self._handle, k.value, _ptr(tris, ctypes.c_int32),
                                        _ptr(tags, ctypes.c_int32)))
        return tris, tags

    @property
    def fixed(self):
        """User-fixed node ids in increasing order, a new int32 array."""
        n = ctypes.c_int64()
        _check(lib.tetmesh_get_fixed_node_count(self._handle, ctypes.byref(n)))
        out = np.empty(n.value, dtype=np.int32)
        _check(lib.tetmesh_get_fixed_nodes(self._handle, n.value, _ptr(out, ctypes.c_int32)))
        return out


class Locator(_Handle):
    """Point location in a snapshot of a mesh (a tetmesh_locator_t): immutable, usable from
    several threads, unaffected by later changes to the mesh. Tet ids are in the mesh's base."""

    _destroy_name = "tetmesh_locator_destroy"
    _what = "locator"


    def __init__(self, mesh):
        self._h = None
        h = _lib.handle_p()
        _check(lib.tetmesh_locator_create(mesh._handle, ctypes.byref(h)))
        self._h = h

    def locate(self, xyz):
        """(tet int32 (k,), bary float64 (k, 4), distance float64 (k,)) for points (k, 3):
        the tet holding each point (distance 0), or for a point outside the tet and the
        barycentric coordinates of the nearest hull point, and the distance to it."""
        pts = _as_c_array(xyz, np.float64, 3, "xyz")
        k = pts.shape[0]
        tet = np.empty(k, dtype=np.int32)
        bary = np.empty((k, 4), dtype=np.float64)
        dist = np.empty(k, dtype=np.float64)
        _check(lib.tetmesh_locate(self._handle, k, _ptr(pts, ctypes.c_double),
                                  _ptr(tet, ctypes.c_int32), _ptr(bary, ctypes.c_double),
                                  _ptr(dist, ctypes.c_double)))
        return tet, bary, dist



def _field(values, name):
    """A C-contiguous float64 (k, ncomp) copy-free view of values ((k,) means ncomp 1)."""
    arr = np.ascontiguousarray(values, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    if arr.ndim != 2:
        raise ValueError("%s must be of shape (k,) or (k, ncomp), got %s" % (name, arr.shape))
    return arr


def transfer_nodal(source, target, values):
    """Nodal field values (nnodes of source, ncomp) or (nnodes,) onto target's nodes by linear
    interpolation; returns (values on target, same shape kind, number of target nodes outside
    source, which got the values at the nearest hull point)."""
    src = _field(values, "values")
    ncomp = src.shape[1]
    n_to = target.sizes[0]
    dst = np.empty((n_to, ncomp), dtype=np.float64)
    outside = ctypes.c_int64()
    _check(lib.tetmesh_transfer_nodal(source._handle, target._handle, ncomp, src.size,
                                      _ptr(src, ctypes.c_double), dst.size,
                                      _ptr(dst, ctypes.c_double), ctypes.byref(outside)))
    return (dst[:, 0] if np.ndim(values) == 1 else dst), outside.value


def transfer_cell(source, target, values):
    """Cell field values (ntets of source, ncomp) or (ntets,) onto target's tets: the value of
    the source tet holding each target centroid."""
    src = _field(values, "values")
    ncomp = src.shape[1]
    m_to = target.sizes[1]
    dst = np.empty((m_to, ncomp), dtype=np.float64)
    _check(lib.tetmesh_transfer_cell(source._handle, target._handle, ncomp, src.size,
                                     _ptr(src, ctypes.c_double), dst.size,
                                     _ptr(dst, ctypes.c_double)))
    return dst[:, 0] if np.ndim(values) == 1 else dst
