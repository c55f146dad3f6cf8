// TetGen .node/.ele/.face and .vtu output.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"
#include "io/mesh_io.hpp"

namespace tetmesh::io::test {
namespace {

using Tetgen = IoTest;
using Vtu = IoTest;

TEST_F(Tetgen, RoundTripThroughAnyOfTheNames) {
  MeshData m = sample_mesh();
  write_mesh(path("t.ele"), m);  // writes t.node, t.ele, t.face
  m.fixed_nodes.clear();         // not representable in TetGen files
  for (const char* name : {"t.node", "t.ele", "t.face", "t"}) {
    SCOPED_TRACE(name);
    expect_same_mesh(m, read_mesh(path(name)));
  }
  EXPECT_EQ(slurp(path("t.ele")).substr(0, 6), "2 4 1\n");
}

TEST_F(Tetgen, ZeroBasedWithAttributesMarkersAndComments) {
  write("z.node",
        "# TetGen output\n"
        "5  3  1  1\n"
        "0  0 0 0   0.5  1\n"
        "1  1 0 0   0.5  1  # comment\n"
        "2  0 1 0   0.5\n"  // missing marker: 0
        "3  0 0 1   0.5  0\n"
        "\n"
        "4  1 1 1   0.5  0\n");
  write("z.ele",
        "2 4 2\n"
        "0  0 1 2 3  -4 9.5\n"
        "1  1 2 3 4  2\n");
  write("z.face", "1 1\n0 0 1 2 6 0 -1\n");
  const MeshData m = read_mesh(path("z.node"));
  EXPECT_EQ(m.xyz.size(), 15u);
  EXPECT_EQ(m.xyz[12], 1);
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{-4, 2}));
  EXPECT_EQ(m.tris, (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(m.tri_tags, (std::vector<int32_t>{6}));
}

TEST_F(Tetgen, FaceFileIsOptionalAndTenNodeTetsKeepCorners) {
  write("q.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  write("q.ele", "1 10 0\n1 1 2 3 4 1 2 3 4 1 2\n");
  const MeshData m = read_mesh(path("q"));
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{0}));
  EXPECT_TRUE(m.tris.empty());
}

TEST_F(Tetgen, BadInputNamesFileAndLine) {
  const std::string node = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
  const std::string ele = "1 4 1\n1 1 2 3 4 7\n";
  struct Case {
    const char* name;
    std::string node, ele, face;
    std::string file, expected;  // file: extension that the message names
  };
  const Case cases[] = {
      {"empty_node", "", ele, "", ".node", ":1: .node header: number of nodes: unexpected end"},
      {"bad_dim", "4 2 0 0\n", ele, "", ".node", ":1: .node header: dimension 2 not supported"},
      {"first_id", "4 3 0 0\n2 0 0 0\n3 1 0 0\n4 0 1 0\n5 0 0 1\n", ele, "", ".node",
       ":2: first node id must be 0 or 1"},
      {"sequence", "4 3\n1 0 0 0\n3 1 0 0\n3 0 1 0\n4 0 0 1\n", ele, "", ".node",
       ":3: node id 3 out of sequence, expected 2"},
      {"missing_coord", "4 3 0 0\n1 0 0 0\n2 1 0\n3 0 1 0\n4 0 0 1\n", ele, "", ".node",
       ":3: node: missing value on this line"},
      {"nan", "4 3 0 0\n1 0 0 0\n2 1 nan 0\n3 0 1 0\n4 0 0 1\n", ele, "", ".node",
       ":3: node: non-finite value 'nan'"},
      {"truncated_node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n", ele, "", ".node",
       ":1: .node header: number of nodes: count 4 needs at least"},
      {"huge_count", "900000000 3 0 0\n1 0 0 0\n", ele, "", ".node", ":1: .node header"},
      {"negative_count", "-4 3 0 0\n", ele, "", ".node",
       ":1: .node header: number of nodes: "
       "negative count -4"},
      {"out_of_range", node, "1 4 1\n1 1 2 3 5 7\n", "", ".ele",
       ":2: tetrahedron 1: node index 5 out of range [1, 4]"},
      {"zero_index", node, "1 4 0\n1 0 2 3 4\n", "", ".ele",
       ":2: tetrahedron 1: node index 0 out of range [1, 4]"},
      {"region", node, "1 4 1\n1 1 2 3 4 1.5\n", "", ".ele",
       ":2: tetrahedron 1: region attribute '1.5' is not a 32-bit integer"},
      {"nodes_per_tet", node, "1 3 0\n", "", ".ele", ":1: .ele header: 3 nodes per tetrahedron"},
      {"truncated_ele", node, "2 4 1\n1 1 2 3 4 7\n", "", ".ele", ":1: .ele header: number of"},
      {"face_range", node, ele, "1 1\n1 1 2 9 3\n", ".face",
       ":2: face 1: node index 9 out of range [1, 4]"},
      {"face_marker", node, ele, "1 1\n1 1 2 3 x\n", ".face",
       ":2: face marker: expected an integer, got 'x'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string base = path(c.name);
    write(std::string(c.name) + ".node", c.node);
    write(std::string(c.name) + ".ele", c.ele);
    if (!c.face.empty()) write(std::string(c.name) + ".face", c.face);
    EXPECT_CONTAINS(error_of([&] { read_mesh(base + ".node"); }), base + c.file + c.expected);
  }
  write("noele.node", node);
  EXPECT_CONTAINS(error_of([&] { read_mesh(path("noele.node")); }),
                  "cannot open '" + path("noele.ele") + "'");
}

// Decodes the base64 payload of a binary inline DataArray (header UInt64 + data).
std::vector<double> decode_binary_doubles(const std::string& b64) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::string bytes;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : b64) {
    const int v = value(c);
    if (v < 0) continue;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  std::vector<double> out(n / 8);
  std::memcpy(out.data(), bytes.data() + 8, n);
  return out;
}

std::string between(const std::string& s, const std::string& open, const std::string& close) {
  const size_t a = s.find(open);
  if (a == std::string::npos) return "";
  const size_t b = s.find(close, a + open.size());
  return s.substr(a + open.size(), b - a - open.size());
}

TEST_F(Vtu, AsciiArraysAndFields) {
  MeshData m = sample_mesh();
  m.xyz[6] = 0.5;  // no subnormal: Points stay ASCII
  write_vtu(path("a.vtu"), m, {{"quality", {0.25, 1.5}}, {"a<b&\"c\"", {-1, 2}}});
  const std::string x = slurp(path("a.vtu"));
  EXPECT_CONTAINS(x, "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"");
  EXPECT_CONTAINS(x, "<Piece NumberOfPoints=\"5\" NumberOfCells=\"2\">");
  EXPECT_CONTAINS(x, "Name=\"connectivity\" format=\"ascii\">\n0 1 2 3\n1 2 3 4\n");
  EXPECT_CONTAINS(x, "Name=\"offsets\" format=\"ascii\">\n4 8 \n");
  EXPECT_CONTAINS(x, "Name=\"types\" format=\"ascii\">\n10 10 \n");
  EXPECT_CONTAINS(x, "Name=\"region\" format=\"ascii\">\n3 -7 \n");
  EXPECT_CONTAINS(x, "Name=\"quality\" format=\"ascii\">\n0.25 1.5 \n");
  EXPECT_CONTAINS(x, "Name=\"a&lt;b&amp;&quot;c&quot;\" format=\"ascii\">\n-1 2 \n");
  EXPECT_CONTAINS(x, "format=\"ascii\">\n0.1 0.3333333333333333 -0\n1e+300 ");
}

TEST_F(Vtu, ValuesAsciiCannotCarryGoBinary) {
  const MeshData m = sample_mesh();  // has a subnormal coordinate
  const std::vector<double> q = {INFINITY, NAN};
  write_vtu(path("b.vtu"), m, {{"q", q}});
  const std::string x = slurp(path("b.vtu"));
  const std::vector<double> points = decode_binary_doubles(
      between(x, "NumberOfComponents=\"3\" format=\"binary\">", "</DataArray>"));
  ASSERT_EQ(points.size(), m.xyz.size());
  EXPECT_EQ(0, std::memcmp(points.data(), m.xyz.data(), points.size() * 8));
  const std::vector<double> field =
      decode_binary_doubles(between(x, "Name=\"q\" format=\"binary\">", "</DataArray>"));
  ASSERT_EQ(field.size(), 2u);
  EXPECT_TRUE(std::isinf(field[0]));
  EXPECT_TRUE(std::isnan(field[1]));
}

TEST_F(Vtu, WellFormedXml) {
  write_mesh(path("plain.vtu"), sample_mesh());
  write_vtu(path("fields.vtu"), sample_mesh(), {{"x&y", {1, NAN}}});
  if (std::system("python3 -c 'import xml.dom.minidom' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 not available";
  }
  for (const char* name : {"plain.vtu", "fields.vtu"}) {
    const std::string cmd =
        "python3 -c \"import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])\" '" +
        path(name) + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << name;
  }
}

TEST_F(Vtu, RejectsBadFields) {
  const MeshData m = sample_mesh();
  EXPECT_CONTAINS(error_of(
                      [&] {
                        write_vtu(path("c.vtu"), m, {{"q", {1.0}}});
                      },
                      Status::kInvalidArgument),
                  "cell field 'q' has 1 values for 2 tets");
  EXPECT_CONTAINS(error_of(
                      [&] {
                        write_vtu(path("c.vtu"), m, {{"region", {1.0, 2.0}}});
                      },
                      Status::kInvalidArgument),
                  "'region' is empty or used twice");
}

}  // namespace
}  // namespace tetmesh::io::test
