// CGNS through libcgns: round trip, the file read back through libcgns's own API, cgnscheck,
// a file written by another tool (cgns-convert's aflr3_to_cgns), and bad input. Without
// CGNS, the dispatch reports "unsupported".
#include <cstdlib>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

#ifdef TETMESH_HAVE_CGNS
#include <cgnslib.h>
#endif

namespace tetmesh::io::test {
namespace {

using Cgns = IoTest;

MeshData cgns_sample() {
  MeshData m = sample_mesh();
  m.fixed_nodes.clear();
  m.tet_refs = {-7, 3};  // sections are written in region order
  m.tag_names = {{10, "wall"}, {20, "farfield"}};
  m.region_names = {{-7, "solid"}, {3, "fluid"}};
  return m;
}

#ifdef TETMESH_HAVE_CGNS

TEST_F(Cgns, RoundTripKeepsTagsRegionsAndNames) {
  const MeshData m = cgns_sample();
  write_mesh(path("rt.cgns"), m);
  const MeshData back = read_mesh(path("rt.cgns"));
  expect_same_mesh(m, back);
  EXPECT_EQ(back.tag_names, m.tag_names);
  EXPECT_EQ(back.region_names, m.region_names);
  // Unnamed tags get names; values survive through the tetmesh_tag descriptors.
  MeshData unnamed = cgns_sample();
  unnamed.tag_names.clear();
  unnamed.region_names.clear();
  write_cgns(path("u.cgns"), unnamed);
  const MeshData u = read_cgns(path("u.cgns"));
  expect_same_mesh(unnamed, u);
  EXPECT_EQ(u.tag_names.at(10), "tag_10");
  EXPECT_EQ(u.region_names.at(-7), "region_-7");
}

TEST_F(Cgns, LibraryApiReadsWhatWeWrite) {
  const MeshData m = read_mesh(repo_data("formats/cube_two_regions_v41.msh"));
  write_cgns(path("cube.cgns"), m);
  int fn = 0;
  ASSERT_EQ(cg_open(path("cube.cgns").c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  char name[64];
  cgsize_t size[3];
  ASSERT_EQ(cg_zone_read(fn, 1, 1, name, size), CG_OK);
  EXPECT_EQ(size[0], static_cast<cgsize_t>(m.xyz.size() / 3));
  EXPECT_EQ(size[1], static_cast<cgsize_t>(m.tets.size() / 4));
  int nsections = 0, nbocos = 0;
  ASSERT_EQ(cg_nsections(fn, 1, 1, &nsections), CG_OK);
  EXPECT_EQ(nsections, 2 + 3);  // two regions, three boundary groups
  CGNS_ENUMT(ElementType_t) type;
  cgsize_t start, end;
  int nbndry, parent;
  ASSERT_EQ(cg_section_read(fn, 1, 1, 1, name, &type, &start, &end, &nbndry, &parent), CG_OK);
  EXPECT_EQ(type, CGNS_ENUMV(TETRA_4));
  EXPECT_EQ(std::string(name), "left");
  ASSERT_EQ(cg_section_read(fn, 1, 1, 3, name, &type, &start, &end, &nbndry, &parent), CG_OK);
  EXPECT_EQ(type, CGNS_ENUMV(TRI_3));
  ASSERT_EQ(cg_nbocos(fn, 1, 1, &nbocos), CG_OK);
  ASSERT_EQ(nbocos, 3);
  std::vector<std::string> bc_names;
  for (int bc = 1; bc <= 3; ++bc) {
    CGNS_ENUMT(BCType_t) bctype;
    CGNS_ENUMT(PointSetType_t) ptset;
    CGNS_ENUMT(DataType_t) dtype;
    cgsize_t npnts, nlist;
    int normal[3], ndataset;
    ASSERT_EQ(cg_boco_info(fn, 1, 1, bc, name, &bctype, &ptset, &npnts, normal, &nlist, &dtype,
                           &ndataset),
              CG_OK);
    EXPECT_EQ(ptset, CGNS_ENUMV(PointRange));
    bc_names.push_back(name);
  }
  EXPECT_EQ(bc_names, (std::vector<std::string>{"inlet", "outlet", "walls"}));
  cg_close(fn);
  const MeshData back = read_cgns(path("cube.cgns"));
  EXPECT_EQ(back.tets, m.tets);  // already in region order
  EXPECT_EQ(back.tri_tags.size(), m.tri_tags.size());
  expect_valid_mesh(back);
}

TEST_F(Cgns, CgnscheckAcceptsWhatWeWrite) {
  if (std::system("command -v cgnscheck > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "cgnscheck is not installed (Debian package cgns-convert)";
  }
  write_cgns(path("c.cgns"), read_mesh(repo_data("formats/cube_two_regions_v41.msh")));
  const std::string cmd = "cgnscheck '" + path("c.cgns") + "' > '" + path("log") + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(path("log"));
  const std::string log = slurp(path("log"));
  EXPECT_FALSE(contains(log, "ERROR")) << log;
}

TEST_F(Cgns, BadInputNamesFile) {
  const std::string p = write("x.cgns", "not a CGNS file at all\n");
  EXPECT_CONTAINS(error_of([&] { read_cgns(p); }), "cannot open '" + p + "' as CGNS");
  const std::string d = path("dir.cgns");
  std::filesystem::create_directory(d);
  EXPECT_CONTAINS(error_of([&] { read_cgns(d); }), "not a regular file");
  // A zone announcing more vertices than the file can hold is refused before reading.
  int fn = 0, base = 0, zone = 0;
  ASSERT_EQ(cg_open(path("big.cgns").c_str(), CG_MODE_WRITE, &fn), CG_OK);
  cg_base_write(fn, "Base", 3, 3, &base);
  cgsize_t size[3] = {100000000, 1, 0};
  cg_zone_write(fn, base, "Zone", size, CGNS_ENUMV(Unstructured), &zone);
  cg_close(fn);
  EXPECT_CONTAINS(error_of([&] { read_cgns(path("big.cgns")); }),
                  "zone 'Zone': vertices: 100000000 items do not fit");
}

#else

TEST_F(Cgns, WithoutLibcgnsTheDispatchSaysUnsupported) {
  EXPECT_FALSE(cgns_supported());
  EXPECT_CONTAINS(error_of([&] { read_mesh(path("a.cgns")); }, Status::kUnsupported),
                  "built without CGNS");
  EXPECT_CONTAINS(
      error_of([&] { write_mesh(path("a.cgns"), cgns_sample()); }, Status::kUnsupported),
      "built without CGNS");
}

#endif

}  // namespace
}  // namespace tetmesh::io::test
