"""Tests of tetmesh.Locator, transfer_nodal / transfer_cell, Mesh.set_nodes and tangled meshes
(allow_inverted): answers against a brute-force oracle on the unit cube, exact transfer of
linear fields, and errors naming the argument."""

import numpy as np
import pytest

import tetmesh
from test_tetmesh import cube_grid, volumes


def bary_of(xyz, tet, p):
    """Barycentric coordinates of p in tet (4 node ids), by sub-volumes."""
    x = xyz[tet]
    ids = np.arange(4)[None, :]
    total = volumes(x, ids)[0]
    out = []
    for j in range(4):
        y = x.copy()
        y[j] = p
        out.append(volumes(y, ids)[0] / total)
    return np.array(out)


def test_locate_inside_and_outside_against_the_oracle():
    xyz, tets, _ = cube_grid(3, 0.2, 4)
    rng = np.random.default_rng(3)
    pts = rng.uniform(-0.5, 1.5, size=(300, 3))
    pts = np.vstack([pts, xyz[tets[::5, 0]], 0.5 * (xyz[tets[::5, 1]] + xyz[tets[::5, 2]])])
    with tetmesh.Mesh(xyz, tets) as m, tetmesh.Locator(m) as loc:
        tet, bary, dist = loc.locate(pts)
    nearest = np.clip(pts, 0.0, 1.0)
    np.testing.assert_allclose(dist, np.linalg.norm(pts - nearest, axis=1), atol=1e-12)
    rebuilt = np.einsum("ij,ijk->ik", bary, xyz[tets[tet]])
    np.testing.assert_allclose(rebuilt, nearest, atol=1e-12)
    assert np.all(bary >= -1e-9)
    for i in range(0, len(pts), 37):
        np.testing.assert_allclose(bary_of(xyz, tets[tet[i]], nearest[i]), bary[i], atol=1e-9)


def test_locator_survives_its_mesh_and_rejects_bad_points():
    xyz, tets, _ = cube_grid(2)
    m = tetmesh.Mesh(xyz, tets, base=0)
    loc = tetmesh.Locator(m)
    m.close()
    tet, _, dist = loc.locate([[0.5, 0.5, 0.5]])
    assert 0 <= tet[0] < len(tets) and dist[0] == 0
    with pytest.raises(tetmesh.Error, match="xyz: point 1 component 2"):
        loc.locate([[0.5, 0.5, 0.5], [0.1, 0.1, np.nan]])
    loc.close()
    with pytest.raises(ValueError, match="closed"):
        loc.locate([[0.5, 0.5, 0.5]])


def linear(p):
    return np.stack([1 + 2 * p[:, 0] - 3 * p[:, 1] + 0.5 * p[:, 2], p[:, 2] - p[:, 0]], axis=1)


def test_nodal_transfer_is_exact_for_linear_fields_and_cells_come_from_the_centroid_tet():
    xyz_a, tets_a, _ = cube_grid(3, 0.2, 2)
    xyz_b, tets_b, _ = cube_grid(4, 0.2, 9)
    with tetmesh.Mesh(xyz_a, tets_a) as a, tetmesh.Mesh(xyz_b, tets_b) as b:
        dst, outside = tetmesh.transfer_nodal(a, b, linear(xyz_a))
        assert outside == 0
        np.testing.assert_allclose(dst, linear(xyz_b), atol=1e-12)
        one, _ = tetmesh.transfer_nodal(a, b, xyz_a[:, 0])
        np.testing.assert_allclose(one, xyz_b[:, 0], atol=1e-12)
        cells = tetmesh.transfer_cell(a, b, np.arange(len(tets_a), dtype=np.float64))
        centroids = xyz_b[tets_b].mean(axis=1)
        for t in range(0, len(tets_b), 11):
            assert np.all(bary_of(xyz_a, tets_a[int(cells[t])], centroids[t]) >= -1e-12)
        with pytest.raises(tetmesh.Error, match="src_count"):
            tetmesh.transfer_nodal(a, b, linear(xyz_a)[:-1])
        with pytest.raises(tetmesh.Error, match="src_count"):
            tetmesh.transfer_cell(a, b, np.zeros(len(tets_a) + 1))


def test_set_nodes_counts_inverted_tets_and_optimize_untangles_them():
    xyz, tets, boundary = cube_grid(4, 0.15, 1)
    with tetmesh.Mesh(xyz, tets) as m:
        moved = xyz.copy()
        inner = np.flatnonzero(~boundary)
        moved[inner[0], 0] += 0.4  # past its neighbours: a tangle
        m.set_nodes(moved)
        assert m.quality()["inverted"] > 0
        np.testing.assert_array_equal(m.xyz, moved)
        m.optimize()
        assert m.quality()["inverted"] == 0
        np.testing.assert_array_equal(m.xyz[boundary], xyz[boundary])
        with pytest.raises(tetmesh.Error, match="nnodes"):
            m.set_nodes(moved[:-1])


def test_allow_inverted_keeps_a_mixed_orientation_as_inverted_tets():
    xyz, tets, boundary = cube_grid(3, 0.15, 1)
    moved = xyz.copy()
    moved[np.flatnonzero(~boundary)[0], 0] += 0.5
    with pytest.raises(tetmesh.Error, match="mixed orientation"):
        tetmesh.Mesh(moved, tets)
    with tetmesh.Mesh(moved, tets, allow_inverted=True) as m:
        assert 0 < m.quality()["inverted"] < len(tets) // 2


def test_displace_applies_a_growth_in_full_and_refuses_a_path_through_the_boundary():
    xyz, tets, boundary = cube_grid(3, 0.15, 1)
    with tetmesh.Mesh(xyz, tets) as m:
        achieved = m.displace(0.1 * xyz * boundary[:, None], sweeps=2)
        assert achieved == 1.0
        np.testing.assert_array_equal(m.xyz[boundary], (xyz + 0.1 * xyz)[boundary])
        assert m.quality()["inverted"] == 0
        corner = np.flatnonzero(np.all(xyz == 0.0, axis=1))[0]
        through = np.zeros_like(xyz)
        through[corner] = 2.0
        with pytest.raises(tetmesh.Error, match="would move through"):
            m.displace(through)
        with pytest.raises(tetmesh.Error, match="nnodes"):
            m.displace(through[:-1])
