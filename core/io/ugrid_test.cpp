// AFLR3 .ugrid: the committed V04 file, round trips in ASCII and both binary byte orders
// with .mapbc names, the shared V01 file with its .mapbc, the cgns-convert tools as an
// independent reader, and bad input.
#include <cstdlib>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

namespace tetmesh::io::test {
namespace {

using Ugrid = IoTest;

TEST_F(Ugrid, ReadsV04) {
  const MeshData m = read_mesh(repo_data("volumes/V04_ugawg_cube_cylinder/cube-cylinder.ugrid"));
  // Header: 395 nodes, 296 triangles, 1937 tets.
  EXPECT_EQ(m.xyz.size(), 395u * 3);
  EXPECT_EQ(m.tris.size(), 296u * 3);
  EXPECT_EQ(m.tets.size(), 1937u * 4);
  EXPECT_EQ(m.xyz[1], 0.5);
  EXPECT_TRUE(m.tag_names.empty());  // no .mapbc beside it
  EXPECT_GT(distinct(m.tri_tags).size(), 1u);
  expect_valid_mesh(m);
}

TEST_F(Ugrid, RoundTripsAsciiBigAndLittleEndianWithMapbc) {
  MeshData m = sample_mesh();
  m.fixed_nodes.clear();
  m.tet_refs = {0, 0};
  m.tag_names = {{10, "wall"}, {20, "farfield"}};
  for (const char* name : {"rt.ugrid", "rt.b8.ugrid", "rt.lb8.ugrid"}) {
    SCOPED_TRACE(name);
    std::filesystem::remove(path("rt.mapbc"));
    write_mesh(path(name), m);
    EXPECT_CONTAINS(slurp(path("rt.mapbc")), "2\n10 0 wall\n20 0 farfield\n");
    const MeshData back = read_mesh(path(name));
    expect_same_mesh(m, back);
    EXPECT_EQ(back.tag_names, m.tag_names);
  }
  // Byte order: the first count (5 nodes) in each order.
  const std::string big = slurp(path("rt.b8.ugrid")), little = slurp(path("rt.lb8.ugrid"));
  EXPECT_EQ(big.substr(0, 4), std::string("\0\0\0\5", 4));
  EXPECT_EQ(little.substr(0, 4), std::string("\5\0\0\0", 4));
  EXPECT_EQ(big.size(), 7u * 4 + 5 * 24 + 2 * 16 + 2 * 16);
}

TEST_F(Ugrid, SharedV01WithMapbc) {
  const std::string p = shared_data("volumes/V01_cape_bullet_inviscid/bullet-inviscid.ugrid");
  if (!file_present(p)) GTEST_SKIP() << "shared input missing: " << p;
  const MeshData m = read_mesh(p);
  const MeshData twin =
      read_mesh(shared_data("volumes/V01_cape_bullet_inviscid/bullet-inviscid.mesh"));
  EXPECT_EQ(m.xyz.size(), twin.xyz.size());
  EXPECT_EQ(m.tets.size(), twin.tets.size());
  EXPECT_EQ(m.tag_names.size(), 9u);
  EXPECT_EQ(m.tag_names.at(21), "farfield_front");
  EXPECT_EQ(m.tag_names.at(3), "base");
  for (const int32_t t : distinct(m.tri_tags)) EXPECT_EQ(m.tag_names.count(t), 1u) << t;
  expect_valid_mesh(m);
}

TEST_F(Ugrid, CgnsToolsReadWhatWeWrite) {
  // cgns-convert's aflr3_to_cgns is an independent AFLR3 reader (ASCII, big and little endian).
  if (std::system("command -v aflr3_to_cgns > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "aflr3_to_cgns is not installed (Debian package cgns-convert)";
  }
  if (!cgns_supported()) GTEST_SKIP() << "built without CGNS: cannot read the converted file";
  const MeshData m = read_mesh(repo_data("volumes/V04_ugawg_cube_cylinder/cube-cylinder.ugrid"));
  const std::pair<const char*, const char*> variants[] = {
      {"v4.ugrid", "-f"}, {"v4.b8.ugrid", "-b"}, {"v4.lb8.ugrid", "-l"}};
  for (const auto& [name, flag] : variants) {
    SCOPED_TRACE(name);
    write_mesh(path(name), m);
    const std::string cmd =
        "cd '" + dir_ + "' && aflr3_to_cgns " + flag + " " + name + " v4.cgns > log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(path("log"));
    const MeshData back = read_cgns(path("v4.cgns"));
    EXPECT_EQ(back.xyz, m.xyz);
    EXPECT_EQ(back.tets, m.tets);
    EXPECT_EQ(back.tris.size(), m.tris.size());
    EXPECT_EQ(distinct(back.tri_tags).size(), distinct(m.tri_tags).size());
  }
}

TEST_F(Ugrid, BadInputNamesFileAndPlace) {
  std::string p = write("a.ugrid", "4 0 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 2 3 5\n");
  EXPECT_CONTAINS(error_of([&] { read_ugrid(p); }), p + ":6: tetrahedron 1: node index 5");
  p = write("b.ugrid", "4 0 0 1 1 0 0\n");
  EXPECT_CONTAINS(error_of([&] { read_ugrid(p); }), p + ":1: header counts announce 21 numbers");
  p = write("c.ugrid", "400000000 0 0 1 0 0 0\n0 0 0\n");
  EXPECT_CONTAINS(error_of([&] { read_ugrid(p); }), p + ":1: header counts announce");
  std::string body = "4 0 0 1 0 1 0\n";
  for (int i = 0; i < 40; ++i) body += "0 ";
  p = write("d.ugrid", body);
  EXPECT_CONTAINS(error_of([&] { read_ugrid(p); }), "1 prisms: only tetrahedral meshes");
  // Binary: a truncated file names the byte.
  const std::string lb8 =
      std::string("\4\0\0\0\0\0\0\0\0\0\0\0\1\0\0\0", 16) + std::string(12, '\0');
  p = write("e.lb8.ugrid", lb8);
  EXPECT_CONTAINS(error_of([&] { read_ugrid(p); }), p + ": byte 28: header counts: needs");
  p = write("f.ugrid", "4 0 0 1 0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 2 3 4\n");
  write("f.mapbc", "2\n5 3000 a\n5 3000 b\n");
  EXPECT_CONTAINS(error_of([&] { read_ugrid(p); }), path("f.mapbc") + ":3: tag 5 listed twice");
}

}  // namespace
}  // namespace tetmesh::io::test
