"""Tests of tetmesh.Sizing: uniform, surface and .vdb fields, the .vdb round trip, parameters
through keyword arguments, and errors that name the argument or file."""

import numpy as np
import pytest

import tetmesh

# The surface of the cube [0, 2]^3, outward triangles, 0-based.
CUBE_XYZ = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0],
                     [0, 0, 2], [2, 0, 2], [2, 2, 2], [0, 2, 2]], dtype=np.float64)
CUBE_TRI = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                     [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]],
                    dtype=np.int32)
POINTS = np.stack(np.meshgrid(*[np.linspace(-1, 3, 5)] * 3, indexing="ij"), -1).reshape(-1, 3)


def test_uniform_evaluates_to_h():
    with tetmesh.Sizing.uniform(0.25) as s:
        h = s.evaluate(POINTS)
    assert h.shape == (POINTS.shape[0],)
    assert np.all(h == 0.25)


def test_surface_respects_hmin_hmax_and_one_based_ids_agree():
    with tetmesh.Sizing.surface(CUBE_XYZ, CUBE_TRI, hmin=0.5, hmax=1.5, hgrad=1.5) as s0, \
            tetmesh.Sizing.surface(CUBE_XYZ, CUBE_TRI + 1, base=1, hmin=0.5, hmax=1.5,
                                   hgrad=1.5) as s1:
        h0, h1 = s0.evaluate(POINTS), s1.evaluate(POINTS)
    assert np.all((h0 >= 0.5 - 1e-6) & (h0 <= 1.5 + 1e-6))
    assert np.array_equal(h0, h1)


def test_vdb_round_trip_gives_the_same_values(tmp_path):
    path = tmp_path / "cube.vdb"
    with tetmesh.Sizing.surface(CUBE_XYZ, CUBE_TRI) as s:
        h = s.evaluate(POINTS)
        s.write_vdb(path)
    with tetmesh.Sizing.vdb(path) as back:
        np.testing.assert_allclose(back.evaluate(POINTS), h, rtol=1e-6)


def test_errors_name_the_argument_or_file(tmp_path):
    with pytest.raises(tetmesh.Error, match="h = "):
        tetmesh.Sizing.uniform(0.0)
    with pytest.raises(tetmesh.Error, match="hgrad"):
        tetmesh.Sizing.uniform(1.0, hgrad=0.5)
    with pytest.raises(tetmesh.Error, match="unknown option key"):
        tetmesh.Sizing.uniform(1.0, hsize=1.0)
    bad = CUBE_TRI.copy()
    bad[2, 1] = 8
    with pytest.raises(tetmesh.Error, match="triangle 2"):
        tetmesh.Sizing.surface(CUBE_XYZ, bad)
    with pytest.raises(tetmesh.Error, match="missing.vdb") as e:
        tetmesh.Sizing.vdb(tmp_path / "missing.vdb")
    assert e.value.status_name
    with tetmesh.Sizing.uniform(1.0) as s, pytest.raises(tetmesh.Error, match="uniform"):
        s.write_vdb(tmp_path / "u.vdb")
    with pytest.raises(ValueError, match=r"\(k, 3\)"):
        tetmesh.Sizing.uniform(1.0).evaluate(np.zeros((4, 2)))
    with pytest.raises(TypeError):
        tetmesh.Sizing()


def test_closed_sizing_refuses_calls():
    s = tetmesh.Sizing.uniform(1.0)
    s.close()
    s.close()
    with pytest.raises(ValueError, match="closed"):
        s.evaluate(POINTS)


def test_sizing_options_are_listed():
    table = tetmesh.options()
    assert table["hgrad"]["min"] == 1.0 and table["hgrad"]["default"] == 1.3
    assert table["hmin"]["default"] == 0.0 and table["hmax"]["default"] == 0.0
