"""Point location (Locator) and field transfer between meshes."""

import ctypes

import numpy as np

from . import _lib
from ._lib import lib
from ._common import _check, _as_c_array, _ptr, _Handle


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
