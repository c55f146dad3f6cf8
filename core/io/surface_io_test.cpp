// Surfaces: OFF, STL (ASCII and binary), OBJ; the shared surfaces S00-S03, S07.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "io/io_internal.hpp"
#include "io/io_test_util.hpp"
#include "io/mesh_io.hpp"

namespace tetmesh::io::test {
namespace {

using Surface = IoTest;

std::string surface_path(const std::string& file) {
  return std::string(TETMESH_TEST_DATA_DIR) + "/surfaces/" + file;
}

bool have(const std::string& p) { return std::ifstream(p).good(); }

void expect_counts(const std::string& file, size_t nv, size_t nt) {
  SCOPED_TRACE(file);
  const SurfaceData s = read_surface(surface_path(file));
  EXPECT_EQ(s.xyz.size(), 3 * nv);
  EXPECT_EQ(s.tris.size(), 3 * nt);
  EXPECT_EQ(s.tri_tags, std::vector<int32_t>(nt, 0));
  for (int32_t id : s.tris) ASSERT_TRUE(id >= 0 && size_t(id) < nv);
}

std::vector<double> bbox(const SurfaceData& s) {
  std::vector<double> b = {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < s.xyz.size(); ++i) {
    b[i % 3] = std::min(b[i % 3], s.xyz[i]);
    b[3 + i % 3] = std::max(b[3 + i % 3], s.xyz[i]);
  }
  return b;
}

TEST_F(Surface, SharedSurfaces) {
  if (!have(surface_path("S00_netgen_part1/part1.stl"))) GTEST_SKIP() << "no shared data";
  expect_counts("S00_netgen_part1/part1.stl", 190, 380);
  expect_counts("S00_netgen_part1/netgen_part1.off", 190, 380);
  expect_counts("S01_netgen_hinge/hinge.stl", 598, 1212);
  expect_counts("S02_npm_bunny/npm_bunny.off", 1839, 3674);
  expect_counts("S03_spot/spot.obj", 2930, 5856);
  expect_counts("S03_spot/spot.off", 2930, 5856);
  expect_counts("S07_queso_cube_with_cavity/cube_with_cavity.stl", 8998, 17988);  // binary
  expect_counts("S07_queso_cube_with_cavity/queso_cube_with_cavity.off", 8998, 17988);
  // The STL and OFF copies of S00 describe the same part.
  const std::vector<double> a = bbox(read_surface(surface_path("S00_netgen_part1/part1.stl")));
  const std::vector<double> b =
      bbox(read_surface(surface_path("S00_netgen_part1/netgen_part1.off")));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], b[k], 1e-5);
}

TEST_F(Surface, OffWithCommentsPolygonsAndColors) {
  const SurfaceData s = read_surface(write("q.off",
                                           "OFF # header comment\n"
                                           "# a comment line\n"
                                           "5 2 0\n"
                                           "0 0 0\n1 0 0\n1 1 0 255 0 0\n0 1 0\n0.5 0.5 1\n"
                                           "4 0 1 2 3  0.1 0.2 0.3\n"
                                           "3 0 1 4\n"));
  EXPECT_EQ(s.xyz.size(), 15u);
  EXPECT_EQ(s.tris, (std::vector<int32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4}));
  EXPECT_EQ(s.tri_tags.size(), 3u);
  // Counts on the header line, no edge count.
  EXPECT_EQ(read_surface(write("h.off", "OFF 3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")).tris.size(),
            3u);
}

TEST_F(Surface, ObjSlashesNegativeIndicesAndPolygons) {
  const SurfaceData s = read_surface(write("o.obj",
                                           "# comment\n"
                                           "mtllib x.mtl\n"
                                           "o thing\n"
                                           "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\n"
                                           "vt 0 0\nvn 0 0 1\n"
                                           "g group\ns off\nusemtl m\n"
                                           "f 1/1/1 2/2/1 3//1 4\n"
                                           "v 0.5 0.5 1\n"
                                           "f -1 -5 -4\n"));
  EXPECT_EQ(s.xyz.size(), 15u);
  EXPECT_EQ(s.tris, (std::vector<int32_t>{0, 1, 2, 0, 2, 3, 4, 0, 1}));
}

TEST_F(Surface, StlAsciiMergesVerticesExactly) {
  const std::string facet =
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
      "      vertex 0 1 0\n    endloop\n  endfacet\n";
  const std::string text = "solid two\n" + facet +
                           "facet normal 0 0 0 outer loop vertex 1 0 0 vertex 0 1 0 "
                           "vertex -0 0 1e-30 endloop endfacet\n"
                           "endsolid two\nSOLID other\nFACET NORMAL 0 0 0 OUTER LOOP\n"
                           "VERTEX 0 0 0 VERTEX 1.0 0 0 VERTEX 0 0 1e-30 ENDLOOP ENDFACET\n"
                           "endsolid\n";
  const SurfaceData s = read_surface(write("a.stl", text));
  EXPECT_EQ(s.xyz.size(), 12u);  // (0,0,0) (1,0,0) (0,1,0) (0,0,1e-30); -0 == 0
  EXPECT_EQ(s.tris, (std::vector<int32_t>{0, 1, 2, 1, 2, 3, 0, 1, 3}));
}

std::string binary_stl(const std::vector<float>& corners, const std::string& header) {
  std::string b = header;
  b.resize(80, ' ');
  const uint32_t n = static_cast<uint32_t>(corners.size() / 9);
  b.append(reinterpret_cast<const char*>(&n), 4);
  for (uint32_t i = 0; i < n; ++i) {
    const float normal[3] = {0, 0, 1};
    b.append(reinterpret_cast<const char*>(normal), 12);
    b.append(reinterpret_cast<const char*>(&corners[9 * i]), 36);
    b.append(2, '\0');
  }
  return b;
}

TEST_F(Surface, StlBinaryEvenWithSolidHeader) {
  const std::vector<float> c = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 0.5f, 0.5f, 1};
  const SurfaceData s = read_surface(write("b.stl", binary_stl(c, "solid but binary")));
  EXPECT_EQ(s.xyz.size(), 12u);
  EXPECT_EQ(s.tris, (std::vector<int32_t>{0, 1, 2, 1, 2, 3}));
  EXPECT_EQ(s.xyz[9], 0.5);
}

TEST_F(Surface, BadInputNamesFileAndLine) {
  struct Case {
    const char* file;
    std::string text, expected;
  };
  const std::vector<float> one = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string nan_stl = binary_stl(one, "x");
  const float nan = NAN;
  std::memcpy(&nan_stl[84 + 12 + 16], &nan, 4);
  const Case cases[] = {
      {"empty.off", "", ":1: empty file, expected OFF header"},
      {"header.off", "OFX\n3 1 0\n", ":1: expected OFF header, got 'OFX'"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       ":6: face 0: vertex index 3 out of range [0, 2]"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
       ":6: face 0: vertex index -1"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n", ":4: vertex: non-finite value"},
      {"truncated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1",
       ":2: OFF header: number of vertices: count 3"},
      {"truncated_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       ":2: OFF header: number of faces: count 2 needs"},
      {"short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", ":6: face: missing value"},
      {"count.off", "OFF\n-3 1 0\n", ":2: OFF header: number of vertices: negative count -3"},
      {"huge.off", "OFF\n2000000000 1 0\n0 0 0\n", ":2: OFF header: number of vertices: count"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", ":4: f: vertex index 0 out of range"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
       ":4: f: vertex index 4 out of range (3 vertices defined so far)"},
      {"relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", ":4: f: vertex index -4"},
      {"nan.obj", "v 0 0 0\nv 1 0 inf\n", ":2: v: non-finite value 'inf'"},
      {"short_v.obj", "v 0 0\nv 1 0 0\n", ":1: v: missing value on this line"},
      {"garbage.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", ":4: f: expected an integer"},
      {"garbage.stl", "this is no stl", ": not an STL file: 14 bytes, no 'solid' keyword"},
      {"short_binary.stl", binary_stl(one, "x").substr(0, 120),
       ": not an STL file: no 'solid' keyword, and the size 120 is not 84 + 50 * 1"},
      {"nan.stl", nan_stl, ": triangle 1 at byte 112: non-finite coordinate"},
      {"keyword.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertx 1 0 0\n",
       ":5: expected 'vertex' or 'endloop', got 'vertx'"},
      {"truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0",
       ":5: vertex: unexpected end of file"},
      {"two_vertices.stl",
       "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
       ":6: facet with 2 vertices"},
      {"stl_nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n",
       ":4: vertex: non-finite value 'nan'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string p = write(c.file, c.text);
    EXPECT_CONTAINS(error_of([&] { read_surface(p); }), p + c.expected);
  }
}

TEST_F(Surface, RandomCorruptionNeverCrashes) {
  const std::string off =
      "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
      "4 1 2 3 0 255 0 0\n3 0 3 2\n";
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1/1 2/2 4/3\n"
      "f -3 -2 -1\nf 1//1 4//1 3//1\n";
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  const std::string bin = binary_stl({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0}, "");
  std::mt19937 rng(3);
  const char junk[] = "0123456789-+./ \n#xnaOFvf";
  for (int iter = 0; iter < 3000; ++iter) {
    for (int kind = 0; kind < 4; ++kind) {
      std::string s = kind == 0 ? off : kind == 1 ? obj : kind == 2 ? stl : bin;
      for (int k = 0; k < 2; ++k) {
        s[rng() % s.size()] =
            kind == 3 ? static_cast<char>(rng()) : junk[rng() % (sizeof junk - 1)];
      }
      if (rng() % 8 == 0) s.resize(rng() % s.size());
      try {
        const SurfaceData r = kind == 0   ? detail::parse_off("f.off", s)
                              : kind == 1 ? detail::parse_obj("f.obj", s)
                                          : detail::parse_stl("f.stl", s);
        for (int32_t id : r.tris) ASSERT_TRUE(id >= 0 && size_t(id) < r.xyz.size() / 3);
      } catch (const Error&) {
      }
    }
  }
}

}  // namespace
}  // namespace tetmesh::io::test
