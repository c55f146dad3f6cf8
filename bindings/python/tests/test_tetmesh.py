"""Tests of the ctypes binding: arrays in and out, quality, optimize with constraints and a
progress callback, files, zero-copy input, and errors that leave the mesh as it was.

Run: TETMESH_LIBRARY=.../libtetmesh.so PYTHONPATH=bindings/python /usr/bin/python3 -m pytest
"""

import ctypes
import os

import numpy as np
import pytest

import tetmesh

DATA_DIR = os.environ.get("TETMESH_TEST_DATA_DIR", "")  # set by CTest: tests/data
SPHERE = os.path.join(DATA_DIR, "volumes", "V06_cgal_sphere", "sphere.mesh")


# ---- helpers ----

def volumes(xyz, tets):
    """Signed volume of each tet (positive = the orientation the library wants)."""
    a, b, c, d = (xyz[tets[:, k]] for k in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6.0


def _grid_library():
    """tests/grid_mesh.h built as a library (CTest sets TETMESH_TEST_GRID_LIBRARY): the grids
    here are the ones the C and C++ tests use."""
    path = os.environ.get("TETMESH_TEST_GRID_LIBRARY")
    if not path:
        pytest.skip("TETMESH_TEST_GRID_LIBRARY is not set (run the tests through CTest)")
    lib = ctypes.CDLL(path)
    lib.grid_mesh_box_into.restype = ctypes.c_int
    lib.grid_mesh_box_into.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_double,
                                       ctypes.c_uint32, ctypes.c_void_p, ctypes.c_void_p]
    return lib


def cube_grid(n=4, jitter=0.15, seed=1):
    """Unit cube of n^3 cells, 6 Kuhn tets per cell (conforming), interior nodes moved by up to
    jitter / n along each axis, from tests/grid_mesh.h.

    Returns (xyz float64 (N, 3), tets int32 (M, 4), boundary mask (N,) of the hull nodes).
    """
    xyz = np.empty(((n + 1) ** 3, 3), dtype=np.float64)
    tets = np.empty((6 * n ** 3, 4), dtype=np.int32)
    # grid_mesh.h moves a coordinate by jitter * (u - 1/2), u in [0, 1), on unit cells.
    status = _grid_library().grid_mesh_box_into(n, n, n, 2.0 * jitter, seed,
                                                xyz.ctypes.data, tets.ctypes.data)
    assert status == 0, "grid_mesh_box_into failed"
    xyz /= n
    boundary = np.any((xyz == 0.0) | (xyz == 1.0), axis=1)
    assert np.all(volumes(xyz, tets) > 0)
    return xyz, tets, boundary


@pytest.fixture
def grid():
    return cube_grid()


@pytest.fixture
def mesh(grid):
    xyz, tets, _ = grid
    with tetmesh.Mesh(xyz, tets) as m:
        yield m


def snapshot(m):
    """Everything a failed call must leave untouched."""
    tris, tags = m.boundary
    return m.xyz, m.tets, m.refs, tris, tags, m.fixed, m.base


def assert_unchanged(m, before):
    for a, b in zip(snapshot(m), before):
        assert np.array_equal(a, b)


def assert_error(excinfo, *words):
    e = excinfo.value
    assert isinstance(e, tetmesh.Error) and isinstance(e, RuntimeError)
    assert e.status < 0 and e.message
    for w in words:
        assert w in e.message, (w, e.message)


# ---- basics ----

def test_version():
    # The package's version (generated from CMake's project(VERSION)) is the library's;
    # tests/bindings/version_agreement_test.py ties both to the header and the Fortran module.
    assert tetmesh.version() == tetmesh.__version__
    major, minor, patch = (int(p) for p in tetmesh.__version__.split("."))
    assert tetmesh._lib.VERSION_NUMBER == major * 10000 + minor * 100 + patch


def test_version_compatible():
    assert tetmesh.version_compatible() is True
    v = tetmesh._lib.VERSION_NUMBER
    assert tetmesh.version_compatible(v)
    assert not tetmesh.version_compatible(v + 100)    # newer minor
    assert not tetmesh.version_compatible(v + 10000)  # newer major
    assert not tetmesh.version_compatible(-1)


def test_sizes_and_arrays_round_trip(grid):
    xyz, tets, _ = grid
    refs = np.arange(len(tets), dtype=np.int32) % 3
    with tetmesh.Mesh(xyz, tets, refs=refs) as m:
        assert m.sizes == (125, 384)
        assert m.base == 0
        out = m.xyz
        assert out.dtype == np.float64 and out.shape == (125, 3)
        assert np.array_equal(out, xyz)
        assert not np.shares_memory(out, xyz)  # a new array filled by the library
        assert np.array_equal(m.tets, tets) and m.tets.dtype == np.int32
        assert np.array_equal(m.refs, refs)
        m.check()


def test_base_one(grid):
    xyz, tets, _ = grid
    with tetmesh.Mesh(xyz, tets + 1, base=1) as m:
        assert m.base == 1
        assert np.array_equal(m.tets, tets + 1)
        m.set_fixed([1])  # node id 1 in base 1 is node 0
        m.base = 0
        assert list(m.fixed) == [0]


def test_cost_and_quality(mesh):
    per_tet, max_cost = mesh.cost()
    assert per_tet.shape == (384,) and per_tet.dtype == np.float64
    assert np.all((per_tet >= 0) & (per_tet < 1))
    assert max_cost == per_tet.max()
    q = mesh.quality()
    assert q["node_count"] == 125 and q["tet_count"] == 384 and q["inverted"] == 0
    keys = ["min", "p20", "p40", "median", "p60", "p80", "max"]
    for name in ("wcn", "aspect_ratio"):
        assert list(q[name]) == keys
        values = [q[name][k] for k in keys]
        assert values == sorted(values) and values[0] >= 1.0
    assert q["max_cost"] == pytest.approx(max_cost)
    assert 0 < q["min_dihedral_deg"] < q["max_dihedral_deg"] < 180


# ---- optimize ----

def test_tet_measure(mesh):
    vol = mesh.tet_measure("volume")
    assert vol.shape == (mesh.sizes[1],) and np.all(vol > 0)
    assert vol.sum() == pytest.approx(1.0)  # the unit cube
    assert np.array_equal(mesh.tet_measure("cost"), mesh.cost()[0])
    assert np.all(mesh.tet_measure("region") == 0)
    with pytest.raises(ValueError):
        mesh.tet_measure("no_such_measure")
    assert mesh.quality()["reoriented"] == 0


def test_capacity_too_small_writes_nothing(mesh):
    """ABI 0.2: a buffer smaller than the mesh is refused with the needed size; the
    binding always passes the length of the array it allocated."""
    import ctypes

    lib = tetmesh._lib.lib
    n, m = mesh.sizes
    xyz = np.full((n - 1, 3), -7.0)
    st = lib.tetmesh_get_nodes(mesh._handle, n - 1, xyz.ctypes.data_as(tetmesh._lib.dbl_p))
    assert st == tetmesh._lib.ERROR_BUFFER_TOO_SMALL
    assert "too small" in lib.tetmesh_last_error().decode() and str(n) in lib.tetmesh_last_error().decode()
    assert np.all(xyz == -7.0)
    vals = np.full(m - 1, -7.0)
    st = lib.tetmesh_tet_measure(mesh._handle, 0, m - 1, vals.ctypes.data_as(tetmesh._lib.dbl_p))
    assert st == tetmesh._lib.ERROR_BUFFER_TOO_SMALL and np.all(vals == -7.0)
    st = lib.tetmesh_tet_measure(mesh._handle, 99, m, vals.ctypes.data_as(tetmesh._lib.dbl_p))
    assert st == tetmesh._lib.ERROR_INVALID_ARGUMENT
    cost = ctypes.c_double()
    assert lib.tetmesh_cost(mesh._handle, 0, None, ctypes.byref(cost)) == tetmesh._lib.OK


def test_generate_tetgen(tmp_path):
    """The hull of a cube grid as an OFF surface, meshed by TetGen (when built in)."""
    xyz, tets, _ = cube_grid(n=1, jitter=0.0)
    with tetmesh.Mesh(xyz, tets) as cube:
        tris, _ = cube.boundary
    off = tmp_path / "cube.off"
    off.write_text("OFF\n%d %d 0\n" % (len(xyz), len(tris))
                   + "".join("%r %r %r\n" % tuple(p) for p in xyz)
                   + "".join("3 %d %d %d\n" % tuple(t) for t in tris))
    try:
        m = tetmesh.Mesh.generate_tetgen(off, "pq1.414Y")
    except tetmesh.Error as e:
        assert e.status_name == "unsupported", e
        return
    with m:
        m.check()
        assert m.base == 0 and m.tet_measure("volume").sum() == pytest.approx(1.0)
    with pytest.raises(tetmesh.Error):
        tetmesh.Mesh.generate_tetgen(tmp_path / "missing.off")


def test_readme_example(tmp_path):
    # Use from Python: a jittered 4x4x4 cube grid, optimized with its hull nodes kept.
    xyz, tets, boundary = cube_grid(n=4)  # float64 (125, 3), int32 (384, 4)
    with tetmesh.Mesh(xyz, tets) as mesh:
        mesh.set_fixed(np.flatnonzero(~boundary)[:5])  # interior nodes that must not move
        per_tet, max_cost = mesh.cost()
        print("before:", mesh.quality()["wcn"]["max"], max_cost)

        def progress(stage, fraction, cost):
            return False  # True cancels: the report then says stop_reason "cancelled"

        report = mesh.optimize(progress=progress, cycles=20, threshold=0.4)
        print(report["stop_reason"], report["initial_max_cost"], "->", report["final_max_cost"])
        new_xyz, new_tets = mesh.xyz, mesh.tets  # new numpy arrays
        mesh.write(tmp_path / "cube.mesh")  # by extension: .mesh .meshb .node/.ele .vtu .msh .su2 .ugrid .cgns
    # All tets inverted is a convention (Stellar's) and is reoriented; one inverted tet among
    # positive ones is a mixed orientation and is refused.
    mixed = tets.copy()
    mixed[0] = mixed[0, [0, 1, 3, 2]]
    try:
        tetmesh.Mesh(xyz, mixed)
        raise AssertionError("a mixed orientation must be refused")
    except tetmesh.Error as e:
        print(e.status_name, e.message)  # "... 1 of 384 tets has negative volume, the others positive (mixed orientation) ..."
    assert report["final_max_cost"] < max_cost and np.array_equal(new_xyz[boundary], xyz[boundary])
    assert new_tets.shape[1] == 4


def test_optimize_improves_and_keeps_boundary(grid):
    xyz, tets, boundary = grid
    with tetmesh.Mesh(xyz, tets) as m:
        before = m.cost()[1]
        report = m.optimize(cycles=10)
        after = m.cost()[1]
        assert report["initial_max_cost"] == pytest.approx(before)
        assert report["final_max_cost"] == pytest.approx(after)
        assert after < before
        assert report["stop_reason"] in ("converged", "no_improvement", "cycle_limit")
        assert report["cycles_run"] >= 1 and report["node_moves"] > 0
        assert m.sizes[0] == 125  # the node count is kept
        assert np.array_equal(m.xyz[boundary], xyz[boundary])
        m.check()


def test_optimize_report_gives_the_distribution_before_and_after(grid):
    xyz, tets, _ = grid
    with tetmesh.Mesh(xyz, tets) as m:
        q0 = m.quality()
        report = m.optimize(cycles=10)
        q1 = m.quality()
        assert report["initial_median_wcn"] == q0["wcn"]["median"]
        assert report["initial_p80_wcn"] == q0["wcn"]["p80"]
        assert report["initial_min_dihedral_deg"] == q0["min_dihedral_deg"]
        assert report["final_median_wcn"] == q1["wcn"]["median"]
        assert report["final_p80_wcn"] == q1["wcn"]["p80"]
        assert report["final_min_dihedral_deg"] == q1["min_dihedral_deg"]
        # The lexicographic objective (the default): no worse in the middle or the angles.
        assert report["final_median_wcn"] <= report["initial_median_wcn"]
        assert report["final_p80_wcn"] <= report["initial_p80_wcn"]
        assert report["final_min_dihedral_deg"] >= report["initial_min_dihedral_deg"]
        assert report["last_improvement"] in (0, 1, 2, 3, 4, 5)
        assert report["lookahead_flip_flips"] >= 0 and report["lookahead_smooth_flips"] >= 0


def test_fixed_nodes_bit_identical(grid):
    xyz, tets, boundary = grid
    interior = np.flatnonzero(~boundary)
    fixed = interior[::3].astype(np.int32)
    with tetmesh.Mesh(xyz, tets) as m:
        m.set_fixed(fixed)
        assert np.array_equal(m.fixed, np.sort(fixed))
        m.optimize(cycles=5)
        out = m.xyz
        assert out[fixed].tobytes() == xyz[fixed].tobytes()
        moved = np.setdiff1d(interior, fixed)
        assert not np.array_equal(out[moved], xyz[moved])  # the others did move


def test_sphere_file():
    if not os.path.exists(SPHERE):
        pytest.skip("missing test input " + SPHERE)
    with tetmesh.Mesh.read(SPHERE) as m:
        n, ntets = m.sizes
        assert n > 0 and ntets > 0
        q0 = m.quality()
        assert q0["node_count"] == n and q0["inverted"] == 0
        report = m.optimize(cycles=10)
        assert report["final_max_cost"] < report["initial_max_cost"]
        assert m.quality()["max_cost"] == pytest.approx(report["final_max_cost"])
        assert m.sizes[0] == n
        m.check()


def test_progress_callback_and_cancel(mesh):
    calls = []

    def progress(stage, fraction, max_cost):
        calls.append((stage, fraction, max_cost))
        return False  # keep going

    mesh.optimize(progress=progress, cycles=3)
    assert calls
    stages = {c[0] for c in calls}
    # Stages: "topology", "smoothing", "cycle", "final topology"; only require strings and
    # the two main phases.
    assert all(isinstance(s, str) and s for s in stages)
    assert {"topology", "smoothing"} <= stages
    assert all(0.0 <= c[1] <= 1.0 for c in calls)

    # Cancel at the first call: the report says so, the mesh stays valid and no worse.
    before = mesh.cost()[1]
    report = mesh.optimize(progress=lambda stage, fraction, max_cost: True)
    assert report["stop_reason"] == "cancelled" and report["status"] == "cancelled"
    assert mesh.cost()[1] <= before
    mesh.check()


def test_exception_in_callback_cancels_and_propagates(mesh):
    def progress(stage, fraction, max_cost):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        mesh.optimize(progress=progress)
    mesh.check()


# ---- files, clone ----

def test_write_read_round_trip(grid, tmp_path):
    xyz, tets, _ = grid
    with tetmesh.Mesh(xyz, tets) as m:
        m.set_fixed([0, 7])
        path = tmp_path / "cube.mesh"
        m.write(path)
        with tetmesh.Mesh.read(str(path)) as r:
            assert r.sizes == m.sizes
            assert np.allclose(r.xyz, m.xyz, rtol=0, atol=1e-12)
            assert np.array_equal(r.tets, m.tets)
            assert list(r.fixed) == [0, 7]
            assert r.boundary[0].shape == m.boundary[0].shape


def test_clone_is_independent(mesh):
    xyz = mesh.xyz
    with mesh.clone() as c:
        c.optimize(cycles=2)
        assert not np.array_equal(c.xyz, xyz)
    assert np.array_equal(mesh.xyz, xyz)


def test_closed_mesh():
    m = tetmesh.Mesh(*cube_grid(1)[:2])
    m.close()
    m.close()  # twice is fine
    with pytest.raises(ValueError):
        m.sizes


# ---- zero-copy input ----

def test_well_formed_arrays_are_passed_as_is(grid, monkeypatch):
    xyz, tets, _ = grid
    assert tetmesh._common._as_c_array(xyz, np.float64, 3, "xyz") is xyz
    assert tetmesh._common._as_c_array(tets, np.int32, 4, "tets") is tets
    # And the whole constructor never calls ascontiguousarray for them.
    def no_copy(*args, **kwargs):
        raise AssertionError("np.ascontiguousarray called on a well-formed array")
    monkeypatch.setattr(tetmesh._common.np, "ascontiguousarray", no_copy)
    tetmesh.Mesh(xyz, tets).close()


def test_other_arrays_are_converted(grid):
    xyz, tets, _ = grid
    f_order = np.asfortranarray(xyz)
    conv = tetmesh._common._as_c_array(f_order, np.float64, 3, "xyz")
    assert conv is not f_order and conv.flags.c_contiguous and np.array_equal(conv, xyz)
    with tetmesh.Mesh(xyz.astype(np.float32).tolist(), tets.astype(np.int64)) as m:
        assert m.sizes == (125, 384)
    with pytest.raises(TypeError):
        tetmesh._common._as_c_array(tets.astype(float), np.int32, 4, "tets")  # no silent truncation
    with pytest.raises(ValueError):
        tetmesh._common._as_c_array(xyz[:, :2], np.float64, 3, "xyz")


# ---- errors ----

def test_create_errors(grid):
    xyz, tets, _ = grid
    bad = xyz.copy()
    bad[5, 1] = np.nan
    with pytest.raises(tetmesh.Error) as e:
        tetmesh.Mesh(bad, tets)
    # "finite": 0.1 says "not finite", 0.2's counted messages "non-finite coordinate".
    assert_error(e, "tetmesh_create", "node 5", "finite")

    bad = tets.copy()
    bad[3, 2] = 125
    with pytest.raises(tetmesh.Error) as e:
        tetmesh.Mesh(xyz, bad)
    assert_error(e, "tetmesh_create", "tet 3 node 2 = 125", "out of range")

    bad = tets.copy()
    bad[10] = bad[10][[0, 1, 3, 2]]  # inverted
    with pytest.raises(tetmesh.Error) as e:
        tetmesh.Mesh(xyz, bad)
    assert_error(e, "tetmesh_create", "tet 10", "negative volume")
    assert e.value.status_name


def test_option_errors_leave_mesh_unchanged(mesh):
    before = snapshot(mesh)
    with pytest.raises(tetmesh.Error) as e:
        mesh.optimize(no_such_option=1)
    assert_error(e, "unknown option key 'no_such_option'")
    with pytest.raises(tetmesh.Error) as e:
        mesh.optimize(cycles=-1)
    assert_error(e, "cycles", "bounds")
    with pytest.raises(tetmesh.Error) as e:
        mesh.optimize(threshold=2.0)
    assert_error(e, "threshold", "bounds")
    with pytest.raises(tetmesh.Error) as e:
        mesh.optimize(cycles=1.5)  # a float for an integer option: rejected, not truncated
    assert_error(e, "cycles", "integer")
    with pytest.raises(TypeError):
        mesh.optimize(cycles="3")
    assert_unchanged(mesh, before)


def test_constraint_errors_leave_mesh_unchanged(mesh):
    mesh.set_fixed([1, 2])
    before = snapshot(mesh)
    with pytest.raises(tetmesh.Error) as e:
        mesh.set_fixed([3, 999])
    assert_error(e, "tetmesh_set_fixed_nodes", "999", "out of range")
    with pytest.raises(tetmesh.Error) as e:
        mesh.set_boundary([[0, 1, 2], [0, 1, 500]])  # all checked before any is applied
    assert_error(e, "tetmesh_set_boundary", "500", "out of range")
    with pytest.raises(tetmesh.Error) as e:
        mesh.write("/nonexistent-dir/x.mesh")
    assert_error(e, "tetmesh_write")
    assert_unchanged(mesh, before)
    mesh.check()


def test_read_missing_file():
    with pytest.raises(tetmesh.Error) as e:
        tetmesh.Mesh.read("/nonexistent-dir/x.mesh")
    assert_error(e, "x.mesh")


def test_options_table():
    opts = tetmesh.options()
    assert opts["cycles"]["integer"] and not opts["threshold"]["integer"]
    assert opts["threshold"]["min"] <= opts["threshold"]["default"] <= opts["threshold"]["max"]


# ---- logging ----

def test_set_log_levels_and_off(grid):
    xyz, tets, _ = grid
    opts = dict(cycles=3, min_improvement=0.0, threshold=0.0)
    with tetmesh.Mesh(xyz, tets) as base:
        # Default: silent (nothing to call); then info, debug, off.
        base.clone().optimize(**opts)

        got = []
        m = base.clone()
        m.set_log(lambda level, message: got.append((level, message)))  # level="info"
        m.optimize(**opts)
        assert len(got) >= 2
        assert all(isinstance(msg, str) and msg for _, msg in got)
        assert {lvl for lvl, _ in got} <= {"error", "warning", "info"}
        assert "info" in {lvl for lvl, _ in got}

        dbg = []
        m = base.clone()
        m.set_log(lambda level, message: dbg.append((level, message)), level="debug")
        report = m.optimize(**opts)
        cycle_lines = [msg for lvl, msg in dbg if lvl == "debug" and msg.startswith("cycle ")]
        assert 1 <= len(cycle_lines) <= report["cycles_run"]
        assert len([1 for lvl, _ in dbg if lvl == "info"]) >= 2

        # A clone shares the callback and outlives the original's Python object.
        c = m.clone()
        del m
        import gc
        gc.collect()
        dbg.clear()
        c.optimize(**opts)
        assert any(lvl == "debug" for lvl, _ in dbg)

        c.set_log(None)
        dbg.clear()
        c.optimize(**opts)
        assert dbg == []
        c.close()


def test_set_log_errors(mesh):
    with pytest.raises(ValueError, match="level"):
        mesh.set_log(print, level="loud")
    with pytest.raises(TypeError):
        mesh.set_log(print, level=2.0)
    with pytest.raises(TypeError):
        mesh.set_log(42)
    with pytest.raises(tetmesh.Error) as e:
        mesh.set_log(print, level=99)
    assert_error(e, "tetmesh_set_log_callback", "max_level")
    assert e.value.status_name == "invalid argument"


def test_exception_in_log_callback_propagates(mesh):
    def log(level, message):
        raise KeyError("from the log")

    mesh.set_log(log)
    with pytest.raises(KeyError, match="from the log"):
        mesh.optimize(cycles=2)
    mesh.check()
    mesh.set_log(None)
    mesh.optimize(cycles=1)  # no stale exception
