"""Build step of the pip package (pyproject.toml holds the metadata).

The version comes from project(tetmesh VERSION ...) in the repository's CMakeLists.txt, the
one place it is written; build_py writes it into the built package as _version.py, the
file CMake generates for its own build and install.
"""

import importlib.util
import os

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


def _source_version():
    # By path: importing the tetmesh package would load numpy and the library.
    spec = importlib.util.spec_from_file_location(
        "tetmesh_source_version", os.path.join(HERE, "tetmesh", "_source_version.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SOURCE_VERSION = _source_version()
VERSION = SOURCE_VERSION.read_version(os.path.join(HERE, "..", "..", "CMakeLists.txt"))


class BuildPyWithVersion(build_py):
    def run(self):
        super().run()
        target = os.path.join(self.build_lib, "tetmesh", "_version.py")
        with open(target, "w") as f:
            f.write(SOURCE_VERSION.version_file_text(*VERSION, source="setup.py"))


setup(version="%d.%d.%d" % VERSION, cmdclass={"build_py": BuildPyWithVersion})
