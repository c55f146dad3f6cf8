#!/usr/bin/env python3
"""Writes the generated part of the seed corpus in corpus/<target>/ (run from anywhere).

Each volume case is written once per reader (Medit ASCII and binary, TetGen, raw arrays for
tetmesh_create), so every reader sees the valid shapes and every defect issue 6 found through
a reader: two identical tets, folded tets, a face shared by three tets, coordinates near 1e150
and 1e-120, all-negative orientation, a pinched vertex, one node of huge valence. Surface seeds
are small closed and broken triangulations in OFF, STL (ASCII and binary) and OBJ. Files added
by hand (e.g. crashes libFuzzer found) sit beside these and are never overwritten unless they
share a name.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def corpus(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(d, name), mode) as f:
        f.write(data)


class Mesh:
    """0-based nodes, tets, boundary triangles with tags, required vertices."""

    def __init__(self, xyz, tets, refs=None, tris=(), tags=None, required=()):
        self.xyz, self.tets = [tuple(p) for p in xyz], [tuple(t) for t in tets]
        self.refs = list(refs) if refs else [0] * len(self.tets)
        self.tris = [tuple(t) for t in tris]
        self.tags = list(tags) if tags else [1] * len(self.tris)
        self.required = list(required)


def hull_triangles(tets):
    """Faces used once, wound outward (opposite to the tet's orientation convention)."""
    count = {}
    faces = {}
    for a, b, c, d in tets:
        for f in ((b, c, d), (a, d, c), (a, b, d), (a, c, b)):
            key = tuple(sorted(f))
            count[key] = count.get(key, 0) + 1
            faces[key] = f
    return [faces[k] for k, n in count.items() if n == 1]


def scaled(m, s):
    return Mesh([(x * s, y * s, z * s) for x, y, z in m.xyz], m.tets, m.refs, m.tris, m.tags,
                m.required)


# ---- the shapes ----
UNIT_TET = Mesh([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 1, 2, 3)])

# Octahedron split into 4 tets around the axis 0-1.
OCTA_XYZ = [(0, 0, -1.5), (0, 0, 1.5), (1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -1, 0)]
OCTA_TETS = [(0, 1, 2, 3), (0, 1, 3, 4), (0, 1, 4, 5), (0, 1, 5, 2)]
OCTAHEDRON = Mesh(OCTA_XYZ, OCTA_TETS, [1, 1, 2, 2], hull_triangles(OCTA_TETS),
                  [1, 2, 3, 4, 1, 2, 3, 4], [2])


def signed_volume(m, t):
    a, b, c, d = (m.xyz[i] for i in t)
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    w = [d[k] - a[k] for k in range(3)]
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
            u[2] * (v[0] * w[1] - v[1] * w[0])) / 6


def positive(m):
    """The same mesh with every tet listed in positive orientation."""
    tets = [t if signed_volume(m, t) > 0 else (t[1], t[0], t[2], t[3]) for t in m.tets]
    return Mesh(m.xyz, tets, m.refs, m.tris, m.tags, m.required)


OCTAHEDRON = positive(OCTAHEDRON)

TWO_IDENTICAL = Mesh(UNIT_TET.xyz, [(0, 1, 2, 3), (0, 1, 2, 3)])
# Node 4 on the same side of face 0-1-2 as node 3: both tets positive, overlapping.
FOLDED = Mesh(UNIT_TET.xyz + [(0.3, 0.3, 0.5)], [(0, 1, 2, 3), (0, 1, 2, 4)])
# Face 0-1-2 in three tets: two above it, one below.
THREE_ON_A_FACE = Mesh(UNIT_TET.xyz + [(0.2, 0.2, -1), (0.3, 0.3, 0.5)],
                       [(0, 1, 2, 3), (0, 2, 1, 4), (0, 1, 2, 5)])
NEGATIVE = Mesh(OCTAHEDRON.xyz, [(t[1], t[0], t[2], t[3]) for t in OCTAHEDRON.tets],
                OCTAHEDRON.refs)
# Two tets that touch at node 0 only: a valid mesh whose hull is pinched there.
PINCH_XYZ = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0.3, 0.3, 1), (-1, 0, 0), (0, -1, 0),
             (-0.3, -0.3, -1)]
PINCHED = positive(Mesh(PINCH_XYZ, [(0, 1, 2, 3), (0, 4, 5, 6)]))
PINCHED.tris = hull_triangles(PINCHED.tets)
PINCHED.tags = [1] * len(PINCHED.tris)


def fan_ball(slices, stacks):
    """A UV sphere coned to its centre (node 0): node 0 lies in every tet."""
    xyz = [(0, 0, 0), (0, 0, 1), (0, 0, -1)]
    ring = []
    for i in range(1, stacks):
        phi = math.pi * i / stacks
        ring.append([])
        for j in range(slices):
            th = 2 * math.pi * j / slices
            ring[-1].append(len(xyz))
            xyz.append((math.sin(phi) * math.cos(th), math.sin(phi) * math.sin(th),
                        math.cos(phi)))
    tris = []
    for j in range(slices):
        k = (j + 1) % slices
        tris.append((1, ring[0][j], ring[0][k]))
        tris.append((2, ring[-1][k], ring[-1][j]))
        for i in range(stacks - 2):
            a, b, c, d = ring[i][j], ring[i][k], ring[i + 1][j], ring[i + 1][k]
            tris += [(a, c, b), (b, c, d)]
    m = positive(Mesh(xyz, [(0,) + t for t in tris]))
    m.tris = hull_triangles(m.tets)
    m.tags = [1] * len(m.tris)
    return m


CASES = {
    "single_tet": UNIT_TET,
    "octahedron_tags_regions_required": OCTAHEDRON,
    "regression_two_identical_tets": TWO_IDENTICAL,
    "regression_folded_tets": FOLDED,
    "regression_face_shared_by_three_tets": THREE_ON_A_FACE,
    "regression_coordinates_1e150": scaled(OCTAHEDRON, 1e150),
    "regression_coordinates_1e-120": scaled(OCTAHEDRON, 1e-120),
    "regression_all_negative_orientation": NEGATIVE,
    "regression_pinched_vertex": PINCHED,
    # Without Triangles the reader derives the hull; the fuzz step then writes and re-reads it.
    "regression_pinched_vertex_hull_written_back": Mesh(PINCHED.xyz, PINCHED.tets),
    "regression_huge_valence_node": fan_ball(32, 11),  # node 0 in 640 tets
}


# ---- writers, one per reader ----
def medit_ascii(m):
    out = ["MeshVersionFormatted 2", "Dimension 3", "Vertices %d" % len(m.xyz)]
    out += ["%.17g %.17g %.17g 0" % p for p in m.xyz]
    if m.tris:
        out.append("Triangles %d" % len(m.tris))
        out += ["%d %d %d %d" % (a + 1, b + 1, c + 1, t) for (a, b, c), t in zip(m.tris, m.tags)]
    out.append("Tetrahedra %d" % len(m.tets))
    out += ["%d %d %d %d %d" % (a + 1, b + 1, c + 1, d + 1, r)
            for (a, b, c, d), r in zip(m.tets, m.refs)]
    if m.required:
        out.append("RequiredVertices %d" % len(m.required))
        out += ["%d" % (v + 1) for v in m.required]
    out.append("End")
    return "\n".join(out) + "\n"


def medit_binary(m):
    """GMF version 2: int32 positions, counts and ids, double coordinates."""
    buf = bytearray(struct.pack("<ii", 1, 2))
    patch = []

    def begin(keyword):
        for at in patch:
            struct.pack_into("<i", buf, at, len(buf))
        patch.clear()
        buf.extend(struct.pack("<i", keyword))
        patch.append(len(buf))
        buf.extend(b"\0\0\0\0")

    begin(3)
    buf.extend(struct.pack("<i", 3))
    begin(4)
    buf.extend(struct.pack("<i", len(m.xyz)))
    for p in m.xyz:
        buf.extend(struct.pack("<dddi", *p, 0))
    if m.tris:
        begin(6)
        buf.extend(struct.pack("<i", len(m.tris)))
        for (a, b, c), t in zip(m.tris, m.tags):
            buf.extend(struct.pack("<iiii", a + 1, b + 1, c + 1, t))
    begin(8)
    buf.extend(struct.pack("<i", len(m.tets)))
    for (a, b, c, d), r in zip(m.tets, m.refs):
        buf.extend(struct.pack("<iiiii", a + 1, b + 1, c + 1, d + 1, r))
    if m.required:
        begin(15)
        buf.extend(struct.pack("<i", len(m.required)))
        for v in m.required:
            buf.extend(struct.pack("<i", v + 1))
    begin(54)  # End: its next position stays 0
    return bytes(buf)


def tetgen(m):
    """.node, .ele and .face separated by a form-feed line (see tetgen_files_fuzzer.cpp)."""
    node = ["%d 3 0 0" % len(m.xyz)] + ["%d %.17g %.17g %.17g" % ((i + 1,) + p)
                                        for i, p in enumerate(m.xyz)]
    ele = ["%d 4 1" % len(m.tets)] + ["%d %d %d %d %d %d" % (i + 1, a + 1, b + 1, c + 1, d + 1, r)
                                      for i, ((a, b, c, d), r) in enumerate(zip(m.tets, m.refs))]
    parts = ["\n".join(node), "\n".join(ele)]
    if m.tris:
        parts.append("\n".join(["%d 1" % len(m.tris)] +
                               ["%d %d %d %d %d" % (i + 1, a + 1, b + 1, c + 1, t)
                                for i, ((a, b, c), t) in enumerate(zip(m.tris, m.tags))]))
    return "\n\f\n".join(parts) + "\n"


def create_arrays(m, base=0):
    """The layout of create_arrays_fuzzer.cpp, raw-double coordinates; None if too large."""
    if len(m.xyz) > 127 or len(m.tets) > 255:
        return None
    flags = 16 | 2 | (1 if base else 0)
    out = bytearray([flags, len(m.xyz), len(m.tets), 0])
    for p in m.xyz:
        out.extend(struct.pack("<ddd", *p))
    for t in m.tets:
        out.extend(bytes((v + base) & 0xFF for v in t))
    out.extend(bytes(r & 0xFF for r in m.refs))
    return bytes(out)


def small_int_arrays(m, exponent):
    """Small-integer coordinates times 10^(2*exponent): the scale cases without raw doubles."""
    out = bytearray([2, len(m.xyz), len(m.tets), exponent & 0xFF])
    for p in m.xyz:
        out.extend(bytes(int(round(x * 2)) & 0xFF for x in p))
    for t in m.tets:
        out.extend(bytes(t))
    out.extend(bytes(r & 0xFF for r in m.refs))
    return bytes(out)


# ---- surfaces ----
TET_SURF = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 2, 1), (0, 1, 3), (0, 3, 2),
                                                           (1, 2, 3)])
CUBE_XYZ = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
CUBE_TRIS = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4), (2, 6, 3),
             (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
SURFACES = {
    "tetrahedron": TET_SURF,
    "cube": (CUBE_XYZ, CUBE_TRIS),
    # Inputs that once crashed TetGen behind this reader (issue 6, section 2, item 1).
    "regression_zero_extent_in_z": ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)],
                                    [(0, 1, 2), (1, 3, 2), (0, 2, 1), (1, 2, 3)]),
    "regression_single_triangle": ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)]),
    "regression_coordinates_1e150": ([tuple(c * 1e150 for c in p) for p in CUBE_XYZ], CUBE_TRIS),
    "regression_open_perturbed_cube": ([(x + 1e-7 * i, y - 3e-8 * i, z) for i, (x, y, z) in
                                        enumerate(CUBE_XYZ)], CUBE_TRIS[:-1]),
}


def off(xyz, tris):
    return ("OFF\n%d %d 0\n" % (len(xyz), len(tris)) +
            "".join("%.17g %.17g %.17g\n" % p for p in xyz) +
            "".join("3 %d %d %d\n" % t for t in tris))


def obj(xyz, tris):
    return ("# fuzz seed\n" + "".join("v %.17g %.17g %.17g\n" % p for p in xyz) +
            "".join("f %d %d %d\n" % tuple(v + 1 for v in t) for t in tris))


def stl_ascii(xyz, tris):
    out = ["solid seed"]
    for t in tris:
        out += ["facet normal 0 0 0", "outer loop"]
        out += ["vertex %.9g %.9g %.9g" % xyz[v] for v in t]
        out += ["endloop", "endfacet"]
    return "\n".join(out + ["endsolid seed"]) + "\n"


def stl_binary(xyz, tris):
    out = bytearray(b"fuzz seed".ljust(80, b" ")) + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0)
        for v in t:
            out += struct.pack("<3f", *xyz[v])
        out += b"\0\0"
    return bytes(out)


def main():
    for name, m in CASES.items():
        corpus("medit_ascii", name + ".mesh", medit_ascii(m))
        corpus("medit_binary", name + ".meshb", medit_binary(m))
        corpus("tetgen_files", name + ".tetgen", tetgen(m))
        arrays = create_arrays(m)
        if arrays is None:  # too big for the byte counts: a smaller fan, node 0 in 224 tets
            arrays = create_arrays(fan_ball(16, 8))
        corpus("create_arrays", name + ".bin", arrays)
    corpus("create_arrays", "octahedron_base1.bin", create_arrays(OCTAHEDRON, base=1))
    corpus("create_arrays", "regression_coordinates_1e150_small_ints.bin",
           small_int_arrays(OCTAHEDRON, 75))
    corpus("create_arrays", "regression_coordinates_1e-120_small_ints.bin",
           small_int_arrays(OCTAHEDRON, -60))
    for name, (xyz, tris) in SURFACES.items():
        corpus("surface_off", name + ".off", off(xyz, tris))
        corpus("surface_obj", name + ".obj", obj(xyz, tris))
        corpus("surface_stl", name + "_ascii.stl", stl_ascii(xyz, tris))
        if max(abs(c) for p in xyz for c in p) < 3e38:  # binary STL has float32 only
            corpus("surface_stl", name + "_binary.stl", stl_binary(xyz, tris))


if __name__ == "__main__":
    main()
