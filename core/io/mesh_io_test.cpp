// Dispatch by extension, the shared volume meshes V01-V06 and read/write speed.
#include "io/mesh_io.hpp"

#include <sys/stat.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "io/io_internal.hpp"
#include "io/io_test_util.hpp"

namespace tetmesh::io::test {
namespace {

using MeshIo = IoTest;

TEST_F(MeshIo, FormatFromPath) {
  EXPECT_EQ(format_from_path("a/b.mesh"), Format::kMedit);
  EXPECT_EQ(format_from_path("B.MESH"), Format::kMedit);
  EXPECT_EQ(format_from_path("b.meshb"), Format::kMeditBinary);
  EXPECT_EQ(format_from_path("b.1.node"), Format::kTetgen);
  EXPECT_EQ(format_from_path("b.ele"), Format::kTetgen);
  EXPECT_EQ(format_from_path("b.face"), Format::kTetgen);
  EXPECT_EQ(format_from_path("b.vtu"), Format::kVtu);
  EXPECT_EQ(format_from_path("b.off"), Format::kOff);
  EXPECT_EQ(format_from_path("b.Stl"), Format::kStl);
  EXPECT_EQ(format_from_path("b.obj"), Format::kObj);
  EXPECT_EQ(format_from_path("b.txt"), Format::kUnknown);
  EXPECT_EQ(format_from_path("dir.mesh/noext"), Format::kUnknown);
  EXPECT_EQ(format_from_path(path("nothing")), Format::kUnknown);
  // A TetGen base name is recognized by its .node file.
  write("tg.1.node", "0 3 0 0\n");
  EXPECT_EQ(format_from_path(path("tg.1")), Format::kTetgen);
}

TEST_F(MeshIo, UnknownExtensionNamesPathAndFormats) {
  const std::string p = write("x.dat", "1 2 3\n");
  std::string msg = error_of([&] { read_mesh(p); });
  EXPECT_CONTAINS(msg, "'" + p + "'");
  EXPECT_CONTAINS(msg, ".mesh, .meshb, TetGen .node/.ele/.face");
  msg = error_of([&] { write_mesh(path("y.xyz"), sample_mesh()); });
  EXPECT_CONTAINS(msg, path("y.xyz"));
  EXPECT_CONTAINS(msg, ".vtu");
  msg = error_of([&] { read_surface(p); });
  EXPECT_CONTAINS(msg, ".off, .stl, .obj");
  EXPECT_CONTAINS(error_of([&] { read_mesh(write("s.off", "OFF\n0 0 0\n")); }), "read_surface");
  EXPECT_CONTAINS(error_of([&] { read_mesh(write("v.vtu", "<?xml?>\n")); }), "no <VTKFile>");
  EXPECT_CONTAINS(error_of([&] { read_mesh(write("f.sol", "")); }), "use read_sol");
}

TEST_F(MeshIo, UnwritableDirectoryNamesPath) {
  const std::string p = path("no/such/dir/x.mesh");
  EXPECT_CONTAINS(error_of([&] { write_mesh(p, sample_mesh()); }),
                  "cannot open '" + p + "' for writing");
}

TEST_F(MeshIo, DirectoryNamesPath) {
  const std::string p = path("d.mesh");
  ASSERT_TRUE(std::filesystem::create_directory(p));
  EXPECT_CONTAINS(error_of([&] { read_mesh(p); }), "cannot read '" + p + "': is a directory");
  EXPECT_CONTAINS(error_of([&] { read_surface(p); }), "is a directory");
}

// Found by fuzzing (issue 6, item 6): a .mesh name pointing at /dev/zero was read without
// bound. Only regular files are read, so every parser is bounded by the file size.
TEST_F(MeshIo, EndlessDeviceIsRefusedNotReadForever) {
  const std::string p = path("zero.mesh");
  std::filesystem::create_symlink("/dev/zero", p);
  EXPECT_CONTAINS(error_of([&] { read_mesh(p); }), "cannot read '" + p + "': not a regular file");
  EXPECT_CONTAINS(error_of([&] { read_surface(p); }), "not a regular file");
  for (const char* name : {"zero.msh", "zero.su2", "zero.ugrid", "zero.vtu", "zero.cgns"}) {
    std::filesystem::create_symlink("/dev/zero", path(name));
    EXPECT_CONTAINS(error_of([&] { read_mesh(path(name)); }), "not a regular file");
  }
  std::filesystem::create_symlink("/dev/zero", path("zero.sol"));
  EXPECT_CONTAINS(error_of([&] { read_sol(path("zero.sol")); }), "not a regular file");
}

TEST_F(MeshIo, FifoIsRefusedWithoutWaitingForAWriter) {
  const std::string p = path("pipe.mesh");
  ASSERT_EQ(mkfifo(p.c_str(), 0600), 0);
  EXPECT_CONTAINS(error_of([&] { read_mesh(p); }), "not a regular file");
}

TEST_F(MeshIo, NewFormatsByExtension) {
  EXPECT_EQ(format_from_path("a.msh"), Format::kGmsh);
  EXPECT_EQ(format_from_path("a.SU2"), Format::kSu2);
  EXPECT_EQ(format_from_path("a.ugrid"), Format::kUgrid);
  EXPECT_EQ(format_from_path("a.b8.ugrid"), Format::kUgridBig);
  EXPECT_EQ(format_from_path("a.lb8.ugrid"), Format::kUgridLittle);
  EXPECT_EQ(format_from_path("a.cgns"), Format::kCgns);
  EXPECT_EQ(format_from_path("a.sol"), Format::kMeditSolution);
  // Every mesh format the dispatch writes reads back to the same arrays.
  MeshData m = sample_mesh();
  m.fixed_nodes.clear();
  m.tet_refs = {0, 0};
  m.tri_tags = {1, 2};
  std::vector<std::string> names = {"a.msh", "a.su2", "a.ugrid", "a.b8.ugrid", "a.lb8.ugrid"};
  if (cgns_supported()) names.push_back("a.cgns");
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    write_mesh(path(name), m);
    expect_same_mesh(m, read_mesh(path(name)));
  }
}

// The byte-level entry points the fuzz targets use give what the path-based readers give.
TEST_F(MeshIo, InMemoryParsersMatchTheReaders) {
  MeshData m = sample_mesh();
  m.fixed_nodes.clear();
  m.tet_refs = {0, 0};
  m.tri_tags = {1, 2};
  write_mesh(path("a.msh"), m);
  expect_same_mesh(m, detail::parse_gmsh("a.msh", slurp(path("a.msh"))));
  write_mesh(path("a.su2"), m);
  expect_same_mesh(m, detail::parse_su2("a.su2", slurp(path("a.su2"))));
  write_mesh(path("a.lb8.ugrid"), m);
  expect_same_mesh(m, detail::parse_ugrid("x.lb8.ugrid", slurp(path("a.lb8.ugrid"))));
  write_vtu(path("a.vtu"), m, {});
  const MeshData v = detail::parse_vtu("a.vtu", slurp(path("a.vtu")));
  EXPECT_EQ(v.tets, m.tets);
  const SolData sol =
      detail::parse_sol("a.sol", "MeshVersionFormatted 2 Dimension 3 SolAtVertices 1 1 1 7 End");
  EXPECT_EQ(sol.fields.at(0).values, std::vector<double>{7});
  EXPECT_CONTAINS(error_of([] { detail::parse_gmsh("name.msh", ""); }), "name.msh:1:");
}

TEST_F(MeshIo, ReadSurfaceOfMeditMesh) {
  const MeshData m = sample_mesh();
  write_mesh(path("s.mesh"), m);
  write_mesh(path("s.meshb"), m);
  for (const char* name : {"s.mesh", "s.meshb"}) {
    const SurfaceData s = read_surface(path(name));
    EXPECT_EQ(s.xyz.size(), m.xyz.size());
    EXPECT_EQ(s.tris, m.tris);
    EXPECT_EQ(s.tri_tags, m.tri_tags);
  }
  // A surface-only .mesh is fine for read_surface, not for read_mesh.
  const std::string p = write("surf.mesh",
                              "MeshVersionFormatted 2\nDimension 3\nVertices 3\n0 0 0 0\n"
                              "1 0 0 0\n0 1 0 0\nTriangles 1\n1 2 3 4\nEnd\n");
  EXPECT_EQ(read_surface(p).tri_tags, std::vector<int32_t>{4});
  EXPECT_CONTAINS(error_of([&] { read_mesh(p); }), "no Tetrahedra section");
}

struct Volume {
  const char* file;
  size_t nodes, tets;
};
constexpr Volume kVolumes[] = {
    {"V01_cape_bullet_inviscid/bullet-inviscid.mesh", 14504, 76096},
    {"V02_libigl_hand/hand.mesh", 7234, 29998},
    {"V03_libigl_octopus_low/octopus-low.mesh", 452, 1140},
    {"V04_ugawg_cube_cylinder/cube-cylinder.mesh", 286, 952},
    {"V05_su2_brick_tets/mesh_brick_tets_ffd.mesh", 11703, 59156},
    {"V06_cgal_sphere/sphere.mesh", 757, 3586},
};

bool have(const std::string& p) { return std::ifstream(p).good(); }

// tests/data has the small volumes; V01 and V05 are large optional inputs beside the tree.
std::string volume_path(const Volume& v) {
  const std::string bundled = std::string(TETMESH_TEST_DATA_DIR) + "/volumes/" + v.file;
  return have(bundled) ? bundled : std::string(TETMESH_SHARED_DATA_DIR) + "/volumes/" + v.file;
}

TEST_F(MeshIo, SharedVolumesReadAndRoundTrip) {
  for (const Volume& v : kVolumes) {
    SCOPED_TRACE(v.file);
    if (!have(volume_path(v))) {  // skip only this one, naming what is missing
      std::printf("[ SKIPPED  ] missing optional input %s\n", volume_path(v).c_str());
      continue;
    }
    const MeshData m = read_mesh(volume_path(v));
    EXPECT_EQ(m.xyz.size(), 3 * v.nodes);
    EXPECT_EQ(m.tets.size(), 4 * v.tets);
    EXPECT_EQ(m.tet_refs.size(), v.tets);
    EXPECT_EQ(m.tri_tags.size(), m.tris.size() / 3);
    EXPECT_GT(m.tris.size(), 0u);
    // .mesh -> .meshb -> .mesh -> TetGen, each bit-exact.
    write_mesh(path("r.meshb"), m);
    const MeshData b = read_mesh(path("r.meshb"));
    expect_same_mesh(m, b);
    write_mesh(path("r.mesh"), b);
    const MeshData a = read_mesh(path("r.mesh"));
    expect_same_mesh(m, a);
    write_mesh(path("r.node"), a);
    MeshData t = read_mesh(path("r"));
    t.fixed_nodes = m.fixed_nodes;  // TetGen has no required vertices
    expect_same_mesh(m, t);
  }
}

TEST_F(MeshIo, V04TagsAndFirstElements) {
  const std::string p = volume_path(kVolumes[3]);
  if (!have(p)) GTEST_SKIP() << "no shared data";
  const MeshData m = read_mesh(p);
  EXPECT_EQ(m.xyz[0], 0);
  EXPECT_EQ(m.xyz[1], 0.5);
  EXPECT_EQ(m.xyz[14], 1);  // node 5: 0.5 -6.123233995737e-17 1
  EXPECT_EQ(m.xyz[13], -6.123233995737e-17);
  int max_tag = 0;
  for (int32_t t : m.tri_tags) max_tag = t > max_tag ? t : max_tag;
  EXPECT_EQ(max_tag, 7);  // 7 boundary tags
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST_F(MeshIo, V01Speed) {
  const std::string p = volume_path(kVolumes[0]);
  if (!have(p)) GTEST_SKIP() << "no shared data";
  auto t0 = std::chrono::steady_clock::now();
  const MeshData m = read_mesh(p);
  const double read_ascii = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  write_mesh(path("v01.mesh"), m);
  const double write_ascii = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  write_mesh(path("v01.meshb"), m);
  const double write_binary = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const MeshData b = read_mesh(path("v01.meshb"));
  const double read_binary = seconds_since(t0);
  EXPECT_EQ(b.tets.size(), m.tets.size());
  std::printf(
      "V01: read .mesh %.4f s, write .mesh %.4f s, read .meshb %.4f s, write .meshb %.4f s\n",
      read_ascii, write_ascii, read_binary, write_binary);
  // Generous: sanitizer builds are several times slower than -O2.
  EXPECT_LT(read_ascii, 1.0);
  EXPECT_LT(read_binary, 1.0);
}

}  // namespace
}  // namespace tetmesh::io::test
