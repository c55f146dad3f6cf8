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

from ._lib import __version__
from ._common import Error, options, version, version_compatible
from ._locate import Locator, transfer_cell, transfer_nodal
from ._mesh import Mesh
from ._sizing import Sizing, surface_wcn_bound

__all__ = ["Error", "Mesh", "Sizing", "Locator", "transfer_nodal", "transfer_cell", "version",
           "version_compatible", "options", "surface_wcn_bound", "__version__"]
