// Gmsh .msh 2.2 / 4.1, ASCII / binary: files Gmsh wrote, round trips, Gmsh reading ours
// (`gmsh -check`, and converting them back), and bad input.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

namespace tetmesh::io::test {
namespace {

using Gmsh = IoTest;

const char* const kGmshWritten[] = {
    "formats/cube_two_regions_v22.msh", "formats/cube_two_regions_v22_binary.msh",
    "formats/cube_two_regions_v41.msh", "formats/cube_two_regions_v41_binary.msh"};

void expect_cube_two_regions(const MeshData& m) {
  EXPECT_GT(m.tets.size(), 0u);
  EXPECT_EQ(m.tet_refs.size(), m.tets.size() / 4);
  EXPECT_EQ(m.tri_tags.size(), m.tris.size() / 3);
  EXPECT_EQ(distinct(m.tet_refs), (std::vector<int32_t>{1, 2}));
  EXPECT_EQ(distinct(m.tri_tags), (std::vector<int32_t>{10, 20, 30}));
  EXPECT_EQ(m.tag_names.at(10), "inlet");
  EXPECT_EQ(m.tag_names.at(20), "outlet");
  EXPECT_EQ(m.tag_names.at(30), "walls");
  EXPECT_EQ(m.region_names.at(1), "left");
  EXPECT_EQ(m.region_names.at(2), "right");
  // Inlet triangles lie on x = 0.
  for (size_t t = 0; t < m.tri_tags.size(); ++t) {
    if (m.tri_tags[t] != 10) continue;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.xyz[3 * m.tris[3 * t + k]], 0.0);
  }
  expect_valid_mesh(m);
}

TEST_F(Gmsh, ReadsWhatGmshWritesInEveryVersionAndEncoding) {
  const MeshData first = read_gmsh(repo_data(kGmshWritten[0]));
  for (const char* name : kGmshWritten) {
    SCOPED_TRACE(name);
    const MeshData m = read_mesh(repo_data(name));
    expect_cube_two_regions(m);
    // Same mesh whatever the version and encoding (ASCII coordinates have 16 digits).
    ASSERT_EQ(m.xyz.size(), first.xyz.size());
    for (size_t i = 0; i < m.xyz.size(); ++i) EXPECT_NEAR(m.xyz[i], first.xyz[i], 1e-15);
    EXPECT_EQ(m.tets, first.tets);
    EXPECT_EQ(m.tet_refs, first.tet_refs);
  }
}

MeshData sample_without_fixed() {
  MeshData m = sample_mesh();
  m.fixed_nodes.clear();  // not part of the format
  m.tag_names = {{10, "wall"}, {20, "far field"}};
  m.region_names = {{3, "fluid"}};
  return m;
}

TEST_F(Gmsh, RoundTripsEveryVersionAndEncoding) {
  const MeshData m = sample_without_fixed();
  for (const int version : {22, 41}) {
    for (const bool binary : {false, true}) {
      SCOPED_TRACE(std::to_string(version) + (binary ? " binary" : " ascii"));
      const std::string p = path("rt.msh");
      write_gmsh(p, m, {version, binary});
      const MeshData back = read_gmsh(p);
      expect_same_mesh(m, back);
      EXPECT_EQ(back.tag_names, m.tag_names);
      EXPECT_EQ(back.region_names, m.region_names);
    }
  }
  // The dispatch writes 4.1 ASCII.
  write_mesh(path("d.msh"), m);
  EXPECT_CONTAINS(slurp(path("d.msh")), "$MeshFormat\n4.1 0 8\n");
  expect_same_mesh(m, read_mesh(path("d.msh")));
}

TEST_F(Gmsh, ReadsBigEndianBinary) {
  // A hand-made big-endian 2.2 binary file: Gmsh writes host order, the reader swaps.
  std::string f = "$MeshFormat\n2.2 1 8\n";
  auto be32 = [&](int32_t v) {
    for (int s = 24; s >= 0; s -= 8) f.push_back(static_cast<char>((v >> s) & 0xff));
  };
  auto be64 = [&](double d) {
    uint64_t u;
    std::memcpy(&u, &d, 8);
    for (int s = 56; s >= 0; s -= 8) f.push_back(static_cast<char>((u >> s) & 0xff));
  };
  be32(1);
  f += "\n$EndMeshFormat\n$Nodes\n4\n";
  const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 4; ++i) {
    be32(i + 1);
    for (int k = 0; k < 3; ++k) be64(xyz[i][k]);
  }
  f += "\n$EndNodes\n$Elements\n1\n";
  for (int32_t v : {4, 1, 2, 1, 7, 7, 1, 2, 3, 4}) be32(v);
  f += "\n$EndElements\n";
  const MeshData m = read_gmsh(write("be.msh", f));
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{7}));
  EXPECT_EQ(m.xyz[9 + 2], 1.0);
}

TEST_F(Gmsh, ParametricNodesSparseTagsAndOtherSectionsIn41) {
  // Nodes on a surface with (u, v), tags with gaps, a $NodeData section to skip.
  const std::string p = write("p.msh",
                              "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                              "$Entities\n0 0 1 1\n5 0 0 0 1 1 0 1 77 0\n"
                              "9 0 0 0 1 1 1 2 3 4 1 5\n$EndEntities\n"
                              "$Nodes\n2 4 10 4000\n2 5 1 3\n10\n20\n30\n"
                              "0 0 0 0.5 0.5\n1 0 0 0.1 0.2\n0 1 0 0.3 0.4\n"
                              "3 9 0 1\n4000\n0 0 1\n$EndNodes\n"
                              "$Elements\n2 2 1 2\n2 5 2 1\n1 10 20 30\n"
                              "3 9 4 1\n2 10 20 30 4000\n$EndElements\n"
                              "$NodeData\n1\n\"x\"\n$EndNodeData\n");
  const MeshData m = read_gmsh(p);
  EXPECT_EQ(m.xyz, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{3}));  // the first physical group of volume 9
  EXPECT_EQ(m.tri_tags, (std::vector<int32_t>{77}));
}

bool have_gmsh() { return std::system("gmsh --version > /dev/null 2>&1") == 0; }

// Runs a shell command with its output in `log` (inside the test's own directory: tests run
// in parallel), returns its exit status and output.
int run(const std::string& command, const std::string& log, std::string* output) {
  const std::string line = command + " > '" + log + "' 2>&1";
  const int rc = std::system(line.c_str());
  std::ifstream in(log);
  output->assign(std::istreambuf_iterator<char>(in), {});
  return rc;
}

TEST_F(Gmsh, GmshChecksAndConvertsWhatWeWrite) {
  if (!have_gmsh()) GTEST_SKIP() << "gmsh is not installed (Debian package gmsh)";
  const MeshData cube = read_gmsh(repo_data(kGmshWritten[2]));
  for (const int version : {22, 41}) {
    for (const bool binary : {false, true}) {
      SCOPED_TRACE(std::to_string(version) + (binary ? " binary" : " ascii"));
      const std::string ours = path("ours.msh"), back = path("back.msh");
      write_gmsh(ours, cube, {version, binary});
      std::string out;
      EXPECT_EQ(run("gmsh -check '" + ours + "'", path("log"), &out), 0) << out;
      EXPECT_FALSE(contains(out, "Error")) << out;
      EXPECT_CONTAINS(out, "Done checking mesh coherence");
      // Gmsh reads our physical groups: saved again in the other version, they survive.
      const char* other = version == 22 ? "msh41" : "msh22";
      ASSERT_EQ(
          run("gmsh -0 '" + ours + "' -format " + other + " -o '" + back + "'", path("log"), &out),
          0)
          << out;
      const MeshData again = read_gmsh(back);
      EXPECT_EQ(again.tets.size(), cube.tets.size());
      EXPECT_EQ(distinct(again.tet_refs), distinct(cube.tet_refs));
      EXPECT_EQ(again.region_names, cube.region_names);
      EXPECT_EQ(again.tag_names, cube.tag_names);
      expect_valid_mesh(again);
    }
  }
}

TEST_F(Gmsh, GmshMeshesTheCommittedGeometry) {
  if (!have_gmsh()) GTEST_SKIP() << "gmsh is not installed (Debian package gmsh)";
  const std::string out_path = path("fresh.msh");
  std::string out;
  ASSERT_EQ(run("gmsh -3 '" + repo_data("formats/cube_two_regions.geo") + "' -format msh41 -o '" +
                    out_path + "'",
                path("log"), &out),
            0)
      << out;
  expect_cube_two_regions(read_gmsh(out_path));
}

TEST_F(Gmsh, BadInputNamesFileAndLine) {
  const std::string head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  const std::string nodes = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";
  std::string p = write("a.msh", head + nodes + "$Elements\n1\n1 4 2 1 1 1 2 3 9\n$EndElements\n");
  std::string msg = error_of([&] { read_gmsh(p); });
  EXPECT_CONTAINS(msg, p + ":13:");
  EXPECT_CONTAINS(msg, "element node 9 is not in $Nodes");

  p = write("b.msh", head + "$Nodes\n999999999\n1 0 0 0\n$EndNodes\n");
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), p + ":5: $Nodes: count 999999999 needs");

  p = write("c.msh", "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n");
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), "version '3.0' not supported");

  p = write("d.msh", head + nodes + "$Elements\n1\n1 5 2 1 1 1 2 3 4 1 2 3 4\n$EndElements\n");
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), "hexahedron) is not a linear tetrahedron");

  p = write("e.msh", head + nodes);
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), "no tetrahedra");

  p = write("f.msh", head + "$Nodes\n2\n1 0 0 0\n1 1 0 0\n$EndNodes\n");
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), "node tag 1 appears twice");

  std::string padding;
  for (int i = 0; i < 100; ++i) padding += "1 ";
  p = write("g.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 99\n" + padding);
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), "block of 99 nodes exceeds the total 4");

  p = write("h.msh", "garbage\n");
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), "not a Gmsh .msh file");
}

TEST_F(Gmsh, TruncatedBinaryNamesByteOffset) {
  const std::string full = slurp(repo_data(kGmshWritten[3]));
  for (const size_t cut : {full.size() / 3, full.size() / 2, full.size() - 20}) {
    const std::string p = write("cut.msh", full.substr(0, cut));
    const std::string msg = error_of([&] { read_gmsh(p); });
    EXPECT_CONTAINS(msg, p + ": ");
  }
  const std::string p = write("cut2.msh", slurp(repo_data(kGmshWritten[1])).substr(0, 4000));
  EXPECT_CONTAINS(error_of([&] { read_gmsh(p); }), ": byte ");
}

}  // namespace
}  // namespace tetmesh::io::test
