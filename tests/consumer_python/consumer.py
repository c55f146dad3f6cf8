"""The smallest real Python user of an installed tetmesh: the package installed by
`cmake --install` must load the library installed with it (no TETMESH_LIBRARY, no
LD_LIBRARY_PATH), report the project's version and compute one tet's cost.

usage: consumer.py PREFIX VERSION   (run with PYTHONPATH = the folder the install printed)
"""

import os
import sys

import tetmesh

prefix, version = os.path.realpath(sys.argv[1]), sys.argv[2]
library = os.path.realpath(tetmesh._lib.lib._name)
assert library.startswith(prefix + os.sep), "loaded %s, not the library in %s" % (library, prefix)
assert os.path.realpath(tetmesh.__file__).startswith(prefix + os.sep), tetmesh.__file__
assert tetmesh.__version__ == version == tetmesh.version(), (tetmesh.__version__, version,
                                                              tetmesh.version())
with tetmesh.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[1, 2, 3, 4]], base=1) as m:
    per_tet, max_cost = m.cost()
    assert abs(max_cost - 0.18350342) < 1e-7 and per_tet[0] == max_cost, (per_tet, max_cost)
    assert m.tets.tolist() == [[1, 2, 3, 4]]
print("consumer.py: tetmesh %s from %s, library %s, one tet, cost %.8f: ok"
      % (tetmesh.__version__, os.path.dirname(tetmesh.__file__), library, max_cost))
