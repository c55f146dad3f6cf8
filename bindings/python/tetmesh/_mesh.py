"""The Mesh handle: creation, reading, generation, optimization and adaptation."""

import ctypes
import numbers
import os

import numpy as np

from . import _lib
from ._lib import lib
from ._common import (_check, _LogSink, _as_c_array, _as_c_vector, _ptr, _options_handle,
                      _Handle)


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
        opts = _options_handle(options)
        try:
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
