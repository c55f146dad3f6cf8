"""Tests of mesh generation from Python: Mesh.generate (arrays, both meshers, base 1, tags,
regions), Mesh.generate_file with a .tags file, Sizing.surface_file, surface_wcn_bound,
cancellation from the progress callback and errors that name the triangles."""

import os

import numpy as np
import pytest

import tetmesh

DATA_DIR = os.environ.get("TETMESH_TEST_DATA_DIR", "")  # set by CTest: tests/data
PART1 = os.path.join(DATA_DIR, "surfaces", "S00_netgen_part1", "netgen_part1.off")

# The cube [0, 2]^3, outward triangles, 0-based; one tag a face.
CUBE_XYZ = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0],
                     [0, 0, 2], [2, 0, 2], [2, 2, 2], [0, 2, 2]], dtype=np.float64)
CUBE_TRI = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                     [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]],
                    dtype=np.int32)
CUBE_TAGS = np.repeat(np.arange(1, 7, dtype=np.int32), 2)


def boundary_tags(mesh):
    """{sorted triangle: tag} of the mesh's boundary."""
    tris, tags = mesh.boundary
    return {tuple(sorted(t)): int(g) for t, g in zip(tris.tolist(), tags.tolist())}


def check_cube(mesh, report, base):
    mesh.check()
    assert mesh.base == base
    assert np.array_equal(mesh.xyz[:8], CUBE_XYZ)  # the surface nodes, bit for bit
    want = {tuple(sorted(t)): int(g) for t, g in zip((CUBE_TRI + base).tolist(), CUBE_TAGS)}
    assert boundary_tags(mesh) == want
    vol = mesh.tet_measure("volume")
    assert np.all(vol > 0)
    assert abs(vol.sum() - 8.0) <= 1e-10 * 8.0
    assert report["surface_triangles"] == 12 and report["tets"] == mesh.sizes[1]
    assert report["max_wcn"] >= 1.0


@pytest.mark.parametrize("base", [0, 1])
def test_seed_mesher_keeps_the_cube(base):
    stages = []
    mesh, report = tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI + base, tags=CUBE_TAGS, base=base,
                                         progress=lambda s, f: stages.append((s, f)) and False)
    with mesh:
        check_cube(mesh, report, base)
    assert stages and all(0 <= f <= 1 for _, f in stages)


def test_tetgen_mesher_keeps_the_cube():
    try:
        mesh, report = tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI, tags=CUBE_TAGS, mesher=1)
    except tetmesh.Error as e:
        if e.status_name == "unsupported":
            pytest.skip("library built without TetGen")
        raise
    with mesh:
        check_cube(mesh, report, 0)


def test_region_point_sets_the_ref():
    mesh, _ = tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI, regions=[(1, 1, 1, 5)],
                                    generate_optimize=0)
    with mesh:
        assert np.all(mesh.refs == 5)


def write_cube_off(path):
    with open(path, "w") as f:
        f.write("OFF\n8 12 0\n")
        f.writelines("%g %g %g\n" % tuple(p) for p in CUBE_XYZ)
        f.writelines("3 %d %d %d\n" % tuple(t) for t in CUBE_TRI)


@pytest.mark.parametrize("which", ["cube-seed", "part1-tetgen"])
def test_generate_file_with_tags_and_surface_sizing(tmp_path, which):
    if which == "cube-seed":
        surface, mesher = tmp_path / "cube.off", 0
        write_cube_off(surface)
    else:
        surface, mesher = PART1, 1
    try:
        mesh, report = tetmesh.Mesh.generate_file(surface, mesher=mesher)
    except tetmesh.Error as e:
        if mesher == 1 and e.status_name == "unsupported":
            pytest.skip("library built without TetGen")
        raise
    ntri = report["surface_triangles"]
    mesh.close()
    tags = tmp_path / "surface.tags"
    tags.write_text("".join("%d\n" % (i % 4 + 10) for i in range(ntri)))
    with tetmesh.Sizing.surface_file(surface, hgrad=1.5) as s:
        assert np.all(s.evaluate(np.zeros((1, 3))) > 0)
        mesh, report = tetmesh.Mesh.generate_file(surface, tags_path=tags, sizing=s,
                                                  mesher=mesher)
    with mesh:
        mesh.check()
        _, got = mesh.boundary
        assert sorted(got.tolist()) == sorted(i % 4 + 10 for i in range(ntri))
        assert report["nodes"] == mesh.sizes[0]


def test_surface_wcn_bound():
    reg = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=np.float64)
    bound, worst = tetmesh.surface_wcn_bound(reg, [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    assert abs(bound - 1) < 1e-9 and 0 <= worst < 4
    bound, worst = tetmesh.surface_wcn_bound(CUBE_XYZ, CUBE_TRI + 1, base=1)
    assert 1.01 < bound < 2 and 1 <= worst <= 12


def test_cancel_and_errors():
    with pytest.raises(tetmesh.Error) as e:
        tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI, progress=lambda s, f: True)
    assert e.value.status_name == "cancelled"

    def boom(stage, fraction):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI, progress=boom)
    with pytest.raises(tetmesh.Error, match="triangle") as e:
        tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI[:11])  # open
    assert e.value.status_name == "invalid mesh"
    with pytest.raises(tetmesh.Error, match="mesher"):
        tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI, mesher=3)
    with pytest.raises(tetmesh.Error, match="no_such.off"):
        tetmesh.Mesh.generate_file("no_such.off")
    with pytest.raises(ValueError, match="tags"):
        tetmesh.Mesh.generate(CUBE_XYZ, CUBE_TRI, tags=[1, 2])
