"""The version of a source checkout, read from the top-level CMakeLists.txt.

project(tetmesh VERSION x.y.z) there is the one place the version is written. A build or an
install of the package carries it in the generated _version.py (CMake's configure_file, or
setup.py's build step, which calls this); only a package imported straight from the source
tree, before any build, falls back to reading it here.
"""

import os
import re

_PROJECT = re.compile(r"project\s*\(\s*tetmesh\s+VERSION\s+(\d+)\.(\d+)\.(\d+)", re.IGNORECASE)


def cmake_lists_path():
    """CMakeLists.txt at the repository root, seen from bindings/python/tetmesh/."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "CMakeLists.txt"))


def read_version(path=None):
    """(major, minor, patch) from project(tetmesh VERSION ...); OSError/ValueError if absent."""
    path = path or cmake_lists_path()
    with open(path) as f:
        m = _PROJECT.search(f.read())
    if not m:
        raise ValueError("%s has no project(tetmesh VERSION x.y.z)" % path)
    return tuple(int(g) for g in m.groups())


def version_file_text(major, minor, patch, source):
    """Text of _version.py, the same as CMake's bindings/python/_version.py.in gives."""
    return ('"""Generated from project(tetmesh VERSION %d.%d.%d) by %s: do not edit."""\n\n'
            '__version__ = "%d.%d.%d"\n'
            "VERSION_NUMBER = %d  # major * 10000 + minor * 100 + patch, as tetmesh_version()\n"
            % (major, minor, patch, source, major, minor, patch,
               major * 10000 + minor * 100 + patch))
