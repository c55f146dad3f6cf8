#!/usr/bin/env python3
"""Writes the generated part of the seed corpus in corpus/<target>/ (run from anywhere).

Each volume case is written once per reader (Medit ASCII and binary, TetGen, raw arrays for
tetmesh_create), so every reader sees the valid shapes and every defect issue 6 found through
a reader: two identical tets, folded tets, a face shared by three tets, coordinates near 1e150
and 1e-120, all-negative orientation, a pinched vertex, one node of huge valence. Surface seeds
are small closed and broken triangulations in OFF, STL (ASCII and binary) and OBJ. The CFD
formats (Gmsh 2.2/4.1 ASCII and binary, SU2, AFLR3 ugrid in three encodings, VTU ASCII and
base64) get the same volume cases, headers with huge counts, and truncated binary records;
Medit .sol gets small fields of each type. Files added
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


# ---- the CFD formats (issue 6, section 3) ----
def gmsh22_ascii(m):
    out = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$Nodes", "%d" % len(m.xyz)]
    out += ["%d %.17g %.17g %.17g" % ((i + 1,) + p) for i, p in enumerate(m.xyz)]
    out += ["$EndNodes", "$Elements", "%d" % (len(m.tris) + len(m.tets))]
    n = 0
    for (a, b, c), t in zip(m.tris, m.tags):
        n += 1
        out.append("%d 2 2 %d %d %d %d %d" % (n, t, t, a + 1, b + 1, c + 1))
    for (a, b, c, d), r in zip(m.tets, m.refs):
        n += 1
        out.append("%d 4 2 %d %d %d %d %d %d" % (n, r, r, a + 1, b + 1, c + 1, d + 1))
    out.append("$EndElements")
    return "\n".join(out) + "\n"


def gmsh22_binary(m):
    out = bytearray(b"$MeshFormat\n2.2 1 8\n" + struct.pack("<i", 1) + b"\n$EndMeshFormat\n")
    out += b"$Nodes\n%d\n" % len(m.xyz)
    for i, p in enumerate(m.xyz):
        out += struct.pack("<iddd", i + 1, *p)
    out += b"\n$EndNodes\n$Elements\n%d\n" % (len(m.tris) + len(m.tets))
    n = 0
    if m.tris:
        out += struct.pack("<iii", 2, len(m.tris), 2)
        for (a, b, c), t in zip(m.tris, m.tags):
            n += 1
            out += struct.pack("<6i", n, t, t, a + 1, b + 1, c + 1)
    out += struct.pack("<iii", 4, len(m.tets), 2)
    for (a, b, c, d), r in zip(m.tets, m.refs):
        n += 1
        out += struct.pack("<7i", n, r, r, a + 1, b + 1, c + 1, d + 1)
    out += b"\n$EndElements\n"
    return bytes(out)


def gmsh41_ascii(m):
    """No $Entities: every element block is its own entity (tag = region or boundary tag)."""
    nv = len(m.xyz)
    out = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat", "$Nodes", "1 %d 1 %d" % (nv, nv),
           "3 1 0 %d" % nv]
    out += ["%d" % (i + 1) for i in range(nv)]
    out += ["%.17g %.17g %.17g" % p for p in m.xyz]
    out += ["$EndNodes", "$Elements", "%d %d 1 %d" % (1 + bool(m.tris), len(m.tris) + len(m.tets),
                                                      len(m.tris) + len(m.tets))]
    n = 0
    if m.tris:
        out.append("2 1 2 %d" % len(m.tris))
        for a, b, c in m.tris:
            n += 1
            out.append("%d %d %d %d" % (n, a + 1, b + 1, c + 1))
    out.append("3 1 4 %d" % len(m.tets))
    for a, b, c, d in m.tets:
        n += 1
        out.append("%d %d %d %d %d" % (n, a + 1, b + 1, c + 1, d + 1))
    out.append("$EndElements")
    return "\n".join(out) + "\n"


def gmsh41_binary(m):
    nv, ne = len(m.xyz), len(m.tris) + len(m.tets)
    out = bytearray(b"$MeshFormat\n4.1 1 8\n" + struct.pack("<i", 1) + b"\n$EndMeshFormat\n")
    out += b"$Nodes\n" + struct.pack("<4Q", 1, nv, 1, nv) + struct.pack("<iiiQ", 3, 1, 0, nv)
    out += b"".join(struct.pack("<Q", i + 1) for i in range(nv))
    out += b"".join(struct.pack("<ddd", *p) for p in m.xyz)
    out += b"\n$EndNodes\n$Elements\n" + struct.pack("<4Q", 1 + bool(m.tris), ne, 1, ne)
    n = 0
    if m.tris:
        out += struct.pack("<iiiQ", 2, 1, 2, len(m.tris))
        for t in m.tris:
            n += 1
            out += struct.pack("<4Q", n, *(v + 1 for v in t))
    out += struct.pack("<iiiQ", 3, 1, 4, len(m.tets))
    for t in m.tets:
        n += 1
        out += struct.pack("<5Q", n, *(v + 1 for v in t))
    out += b"\n$EndElements\n"
    return bytes(out)


def su2(m):
    out = ["NDIME= 3", "NELEM= %d" % len(m.tets)]
    out += ["10 %d %d %d %d %d" % (t + (i,)) for i, t in enumerate(m.tets)]
    out.append("NPOIN= %d" % len(m.xyz))
    out += ["%.17g %.17g %.17g %d" % (p + (i,)) for i, p in enumerate(m.xyz)]
    by_tag = {}
    for t, tag in zip(m.tris, m.tags):
        by_tag.setdefault(tag, []).append(t)
    out.append("NMARK= %d" % len(by_tag))
    for tag, tris in sorted(by_tag.items()):
        out += ["MARKER_TAG= marker_%d" % tag, "MARKER_ELEMS= %d" % len(tris)]
        out += ["5 %d %d %d" % t for t in tris]
    return "\n".join(out) + "\n"


def ugrid_numbers(m):
    """The AFLR3 layout as (ints and reals in file order, True for a real)."""
    items = [(c, False) for c in (len(m.xyz), len(m.tris), 0, len(m.tets), 0, 0, 0)]
    items += [(x, True) for p in m.xyz for x in p]
    items += [(v + 1, False) for t in m.tris for v in t]
    items += [(t, False) for t in m.tags[:len(m.tris)]]
    items += [(v + 1, False) for t in m.tets for v in t]
    return items


def ugrid_ascii(m):
    counts = "%d %d %d %d %d %d %d\n" % tuple(v for v, _ in ugrid_numbers(m)[:7])
    rest = ugrid_numbers(m)[7:]
    return counts + "".join(("%.17g\n" if real else "%d\n") % v for v, real in rest)


def ugrid_binary(m, order):
    return b"".join(struct.pack(order + ("d" if real else "i"), v) for v, real in ugrid_numbers(m))


def vtu(m, encoding, header_bytes=None):
    """VTK XML with every array ascii, or inline base64 with a UInt32 byte-count header
    (header_bytes, if given, replaces the true count of every array)."""
    import base64
    offsets = [4 * (i + 1) for i in range(len(m.tets))]
    arrays = [("Points", "Float64", None, 3, "<d", [x for p in m.xyz for x in p]),
              ("Cells", "Int32", "connectivity", 1, "<i", [v for t in m.tets for v in t]),
              ("Cells", "Int32", "offsets", 1, "<i", offsets),
              ("Cells", "UInt8", "types", 1, "<B", [10] * len(m.tets)),
              ("CellData", "Int32", "region", 1, "<i", m.refs)]
    out = ['<?xml version="1.0"?>',
           '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
           'header_type="UInt32">', "<UnstructuredGrid>",
           '<Piece NumberOfPoints="%d" NumberOfCells="%d">' % (len(m.xyz), len(m.tets))]
    section = None
    for sec, vtype, name, ncomp, fmt, values in arrays:
        if sec != section:
            if section:
                out.append("</%s>" % section)
            out.append("<%s>" % sec)
            section = sec
        attrs = 'type="%s"%s NumberOfComponents="%d"' % (vtype, ' Name="%s"' % name if name
                                                        else "", ncomp)
        if encoding == "ascii":
            body = " ".join(("%.17g" if vtype == "Float64" else "%d") % v for v in values)
        else:
            raw = b"".join(struct.pack(fmt, v) for v in values)
            count = len(raw) if header_bytes is None else header_bytes
            body = base64.b64encode(struct.pack("<I", count) + raw).decode()
        out.append('<DataArray %s format="%s">%s</DataArray>' %
                   (attrs, "ascii" if encoding == "ascii" else "binary", body))
    out += ["</%s>" % section, "</Piece>", "</UnstructuredGrid>", "</VTKFile>"]
    return "\n".join(out) + "\n"


VOLUME_WRITERS = [  # (target, file suffix, writer)
    ("gmsh_msh", "_v22.msh", gmsh22_ascii),
    ("gmsh_msh", "_v22_binary.msh", gmsh22_binary),
    ("gmsh_msh", "_v41.msh", gmsh41_ascii),
    ("gmsh_msh", "_v41_binary.msh", gmsh41_binary),
    ("su2", ".su2", su2),
    ("ugrid", ".ugrid", ugrid_ascii),
    ("ugrid_b8", ".b8.ugrid", lambda m: ugrid_binary(m, ">")),
    ("ugrid_lb8", ".lb8.ugrid", lambda m: ugrid_binary(m, "<")),
    ("vtu", "_ascii.vtu", lambda m: vtu(m, "ascii")),
    ("vtu", "_base64.vtu", lambda m: vtu(m, "base64")),
]

BIG = 2147483647  # INT32_MAX: a count no seed file can hold
# Headers that announce far more than the file holds: refused before any allocation.
HUGE_COUNTS = [
    ("gmsh_msh", "regression_huge_node_count_v22.msh",
     "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n1 0 0 0\n$EndNodes\n" % BIG),
    ("gmsh_msh", "regression_huge_element_count_v22.msh",
     "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n"
     "%d\n1 4 0 1 1 1 1\n$EndElements\n" % BIG),
    ("gmsh_msh", "regression_huge_node_count_v22_binary.msh",
     b"$MeshFormat\n2.2 1 8\n" + struct.pack("<i", 1) + b"\n$EndMeshFormat\n$Nodes\n%d\n" % BIG +
     struct.pack("<iddd", 1, 0, 0, 0)),
    ("gmsh_msh", "regression_huge_element_block_v22_binary.msh",
     b"$MeshFormat\n2.2 1 8\n" + struct.pack("<i", 1) + b"\n$EndMeshFormat\n$Nodes\n1\n" +
     struct.pack("<iddd", 1, 0, 0, 0) + b"\n$EndNodes\n$Elements\n1\n" +
     struct.pack("<iii", 4, BIG, 0) + struct.pack("<5i", 1, 1, 1, 1, 1)),
    ("gmsh_msh", "regression_huge_node_count_v41.msh",
     "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 %d 1 %d\n3 1 0 %d\n1\n0 0 0\n$EndNodes\n"
     % (BIG, BIG, BIG)),
    ("gmsh_msh", "regression_huge_block_count_v41_binary.msh",
     b"$MeshFormat\n4.1 1 8\n" + struct.pack("<i", 1) + b"\n$EndMeshFormat\n$Nodes\n" +
     struct.pack("<4Q", 1 << 62, 1 << 62, 1, 1 << 62)),
    ("su2", "regression_huge_element_count.su2", "NDIME= 3\nNELEM= %d\n10 0 1 2 3 0\n" % BIG),
    ("su2", "regression_huge_point_count.su2",
     "NDIME= 3\nNELEM= 1\n10 0 1 2 3 0\nNPOIN= 99999999999\n0 0 0 0\n"),
    ("su2", "regression_huge_marker_count.su2", su2(UNIT_TET).replace("NMARK= 0\n", "") +
     "NMARK= %d\nMARKER_TAG= a\nMARKER_ELEMS= 1\n5 0 1 2\n" % BIG),
    ("su2", "regression_huge_marker_elements.su2", su2(UNIT_TET).replace("NMARK= 0\n", "") +
     "NMARK= 1\nMARKER_TAG= a\nMARKER_ELEMS= %d\n5 0 1 2\n" % BIG),
    ("ugrid", "regression_huge_counts.ugrid", "%d 0 0 %d 0 0 0\n0 0 0\n" % (BIG, BIG)),
    ("ugrid_b8", "regression_huge_counts.b8.ugrid",
     struct.pack(">7i", BIG, 0, 0, BIG, 0, 0, 0) + struct.pack(">d", 0)),
    ("ugrid_lb8", "regression_huge_counts.lb8.ugrid",
     struct.pack("<7i", BIG, BIG, 0, BIG, 0, 0, 0) + struct.pack("<d", 0)),
    ("ugrid_lb8", "regression_negative_count.lb8.ugrid", struct.pack("<7i", 4, -1, 0, 1, 0, 0, 0)),
    ("vtu", "regression_huge_counts.vtu",
     vtu(UNIT_TET, "ascii").replace('NumberOfPoints="4" NumberOfCells="1"',
                                    'NumberOfPoints="%d" NumberOfCells="%d"' % (BIG, BIG))),
    ("vtu", "regression_huge_base64_header.vtu",
     vtu(UNIT_TET, "base64", header_bytes=0xFFFFFFF0)),
    ("medit_sol", "regression_huge_vertex_count.sol",
     "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%d\n1 3\n0 0 0\nEnd\n" % BIG),
    ("medit_sol", "regression_huge_field_count.sol",
     "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n1\n%d 1\n0\nEnd\n" % BIG),
]

SOLS = {  # nodal fields on the 4 nodes of UNIT_TET: (types, values per vertex)
    "scalar": ([1], lambda i: [0.1 * (i + 1)]),
    "vector": ([2], lambda i: [i, -i, 0.5]),
    "symmetric_tensor": ([3], lambda i: [1, 0, 1, 0, 0, 1 + i]),
    "three_fields": ([1, 2, 3], lambda i: [i] + [1, 2, 3] + [2, 0, 2, 0, 0, 2]),
}


def sol(types, values, n=4):
    out = ["MeshVersionFormatted 2", "", "Dimension 3", "", "SolAtVertices", "%d" % n,
           "%d %s" % (len(types), " ".join("%d" % t for t in types))]
    out += [" ".join("%.17g" % v for v in values(i)) for i in range(n)]
    return "\n".join(out + ["", "End"]) + "\n"


def truncations(data, last_record_end):
    """Cuts of a binary file inside its header, in the middle, and two bytes into the end of
    its last record (which ends where the last `last_record_end` marker begins)."""
    n = len(data)
    last = data.rindex(last_record_end) - 2
    return {"header": data[:min(n - 1, 40)], "middle": data[:n // 2], "last_record": data[:last]}


def cfd_formats():
    for name, m in CASES.items():
        for target, suffix, write in VOLUME_WRITERS:
            corpus(target, name + suffix, write(m))
    for target, name, data in HUGE_COUNTS:
        corpus(target, name, data)
    # Truncated binary records: the octahedron cut in its header, mid-record and at the end.
    for target, suffix, write in VOLUME_WRITERS:
        if "binary" in suffix or "b8" in suffix or "base64" in suffix:
            data = write(OCTAHEDRON)
            if isinstance(data, str):
                data = data.encode()
            end = {"gmsh_msh": b"\n$EndElements", "vtu": b"</DataArray>"}.get(target, data[-1:])
            for where, cut in truncations(data, end).items():
                corpus(target, "regression_truncated_%s_octahedron%s" % (where, suffix), cut)
    # A base64 record four characters short of its header's byte count, the file intact.
    text = vtu(OCTAHEDRON, "base64")
    at = text.rindex("</DataArray>")
    corpus("vtu", "regression_short_base64_record_octahedron.vtu", text[:at - 4] + text[at:])
    for name, (types, values) in SOLS.items():
        corpus("medit_sol", name + ".sol", sol(types, values))
    corpus("medit_sol", "regression_truncated_values.sol", sol([3], SOLS["symmetric_tensor"][1])[:-40])
    corpus("medit_sol", "regression_coordinates_1e150_values.sol",
           sol([1], lambda i: [1e150 * (i + 1)]))
    corpus("medit_sol", "regression_non_finite_value.sol", sol([1], lambda i: [float("nan")]))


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
    cfd_formats()


if __name__ == "__main__":
    main()
