"""Tests of Mesh.adapt, the origins of its result, Mesh.size_conformity and the sizing fields
from solver data (Sizing.nodal, Sizing.callback)."""

import numpy as np
import pytest

import tetmesh
from test_tetmesh import cube_grid, volumes


@pytest.fixture
def unit_cube():
    xyz, tets, _ = cube_grid(n=3, jitter=0.1)
    with tetmesh.Mesh(xyz, tets) as m:
        yield m


def test_adapt_refines_and_maps_back_to_the_input(unit_cube):
    with tetmesh.Sizing.uniform(0.2) as h:
        before = unit_cube.size_conformity(h)
        out, report = unit_cube.adapt(h)
        with out:
            out.check()
            after = out.size_conformity(h)
            assert report["splits"] > 0
            assert report["inverted_after"] == 0
            assert report["stop_reason"] in ("converged", "stalled", "pass_limit")
            assert report["after"]["within"] > report["before"]["within"]
            assert after["within"] == pytest.approx(report["after"]["within"])
            assert before["edges"] == report["before"]["edges"]
            assert np.all(volumes(out.xyz, out.tets) > 0)
            # Origins: in range, new nodes -1, a kept tet has its input tet's nodes.
            n_in, m_in = unit_cube.sizes
            node_origin, tet_origin = out.node_origin, out.tet_origin
            assert node_origin.shape == (out.sizes[0],)
            assert np.all((node_origin == -1) | ((node_origin >= 0) & (node_origin < n_in)))
            assert np.any(node_origin == -1)
            assert np.all((tet_origin == -1) | ((tet_origin >= 0) & (tet_origin < m_in)))
            kept = np.nonzero(tet_origin >= 0)[0]
            in_tets = unit_cube.tets
            for t in kept:
                assert set(node_origin[out.tets[t]]) == set(in_tets[tet_origin[t]])
            assert np.all(np.diff(tet_origin[kept]) > 0)  # kept tets keep their order
    # The input is unchanged.
    assert unit_cube.sizes == (n_in, m_in)
    assert np.array_equal(unit_cube.node_origin, np.arange(n_in))


def test_nodal_sizing_and_options(unit_cube):
    n = unit_cube.sizes[0]
    with pytest.raises(tetmesh.Error, match="node count"):
        tetmesh.Sizing.nodal(unit_cube, np.full(n - 1, 0.3))
    bad = np.full(n, 0.3)
    bad[7] = -1.0
    with pytest.raises(tetmesh.Error, match="node 7"):
        tetmesh.Sizing.nodal(unit_cube, bad)
    with tetmesh.Sizing.nodal(unit_cube, np.full(n, 0.3), hgrad=1.5) as h:
        np.testing.assert_allclose(h.evaluate(unit_cube.xyz), 0.3, rtol=1e-6)
        out, report = unit_cube.adapt(h, adapt_passes=2, hausd=0.001)
        with out:
            out.check()
        assert report["passes"] <= 2
        assert report["hausd"] == 0.001
    with pytest.raises(tetmesh.Error, match="adapt_passes"):
        unit_cube.adapt(tetmesh.Sizing.uniform(1.0), adapt_passes=-1)


def test_nodal_sol_file(unit_cube, tmp_path):
    n = unit_cube.sizes[0]
    path = tmp_path / "sizes.sol"
    path.write_text("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%d\n1 1\n%s\nEnd\n"
                    % (n, "\n".join(["0.4"] * n)))
    with tetmesh.Sizing.nodal_sol(unit_cube, path) as h:
        np.testing.assert_allclose(h.evaluate(unit_cube.xyz), 0.4, rtol=1e-6)
    short = tmp_path / "short.sol"
    short.write_text("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2\n1 1\n1\n1\nEnd\n")
    with pytest.raises(tetmesh.Error, match="short.sol"):
        tetmesh.Sizing.nodal_sol(unit_cube, short)


def test_callback_sizing_and_its_errors(unit_cube):
    calls = []

    def graded(xyz):
        calls.append(len(xyz))
        return 0.15 + 0.2 * xyz[:, 2]

    with tetmesh.Sizing.callback(graded) as h:
        np.testing.assert_allclose(h.evaluate(np.array([[0.0, 0.0, 0.5]])), [0.25])
        out, report = unit_cube.adapt(h)
        with out:
            out.check()
        assert calls and report["splits"] > 0

    def broken(xyz):
        raise KeyError("no size here")

    with tetmesh.Sizing.callback(broken) as h, pytest.raises(KeyError, match="no size here"):
        unit_cube.adapt(h)
    with tetmesh.Sizing.callback(lambda xyz: -np.ones(len(xyz))) as h, \
            pytest.raises(tetmesh.Error, match="returned h = -1"):
        h.evaluate(np.zeros((2, 3)))


def test_progress_can_cancel(unit_cube):
    seen = []
    with tetmesh.Sizing.uniform(0.15) as h:
        out, report = unit_cube.adapt(h, progress=lambda p, n: seen.append((p, n)) or True)
        with out:
            out.check()
    assert seen == [(1, 20)]
    assert report["stop_reason"] == "cancelled"
    assert report["status"] == "cancelled" or "cancel" in report["status"]
