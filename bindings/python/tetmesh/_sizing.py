"""Sizing fields (tetmesh_sizing_t) and the surface's WCN lower bound."""

import ctypes
import os

import numpy as np

from . import _lib
from ._lib import lib
from ._common import _check, _checked_cast, _as_c_array, _ptr, _options_handle, _Handle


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
