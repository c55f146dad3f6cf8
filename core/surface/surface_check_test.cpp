#include "surface/surface_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>

#include "common/status.hpp"
#include "surface/surface_tags.hpp"

#ifndef TETMESH_SOURCE_DIR
#define TETMESH_SOURCE_DIR "."
#endif

namespace tetmesh::surface {
namespace {

using io::SurfaceData;

const std::string kData = std::string(TETMESH_SOURCE_DIR) + "/tests/data/surfaces/";

// Axis-aligned box with outward triangles (2 per side, tag = side + 1), appended.
void add_box(SurfaceData& s, double lo, double hi, double shift_x = 0) {
  const auto base = static_cast<int32_t>(s.xyz.size() / 3);
  for (int i = 0; i < 8; ++i) {
    s.xyz.insert(s.xyz.end(),
                 {((i & 1) ? hi : lo) + shift_x, (i & 2) ? hi : lo, (i & 4) ? hi : lo});
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int q = 0; q < 6; ++q) {
    const int* v = quads[q];
    s.tris.insert(s.tris.end(), {base + v[0], base + v[1], base + v[2]});
    s.tris.insert(s.tris.end(), {base + v[0], base + v[2], base + v[3]});
    s.tri_tags.insert(s.tri_tags.end(), {q + 1, q + 1});
  }
}

SurfaceData unit_cube() {
  SurfaceData s;
  add_box(s, 0, 1);
  return s;
}

// The check fails with kInvalidMesh and a message containing every `needle`.
void expect_invalid(const SurfaceData& s, std::initializer_list<std::string> needles,
                    const CheckOptions& options = {}) {
  try {
    check_surface(s, options);
    ADD_FAILURE() << "accepted a bad surface";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidMesh) << e.what();
    for (const std::string& n : needles) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
          << "message \"" << e.what() << "\" lacks \"" << n << "\"";
    }
  }
}

TEST(SurfaceCheck, UnitCubeIsValidWithTwelveRidgesAndEightCorners) {
  const SurfaceInfo info = check_surface(unit_cube());
  EXPECT_EQ(info.shells, 1);
  ASSERT_EQ(info.shell_volume.size(), 1u);
  EXPECT_NEAR(info.shell_volume[0], 1.0, 1e-14);
  EXPECT_EQ(info.ridges.size(), 12u);  // the face diagonals are flat
  EXPECT_EQ(info.corners.size(), 8u);
  // Without tags the ridges come from the angles alone; a huge feature angle finds none.
  SurfaceData untagged = unit_cube();
  untagged.tri_tags.clear();
  EXPECT_EQ(check_surface(untagged).ridges.size(), 12u);
  CheckOptions blunt;
  blunt.feature_angle_deg = 95;
  EXPECT_TRUE(check_surface(untagged, blunt).ridges.empty());
  EXPECT_EQ(check_surface(unit_cube(), blunt).ridges.size(), 12u);  // tags still differ
}

TEST(SurfaceCheck, SharedSurfacesAreValid) {
  const SurfaceData part = io::read_surface(kData + "S00_netgen_part1/netgen_part1.off");
  const SurfaceInfo p = check_surface(part);
  EXPECT_EQ(p.shells, 1);
  EXPECT_GT(p.shell_volume[0], 0);
  EXPECT_FALSE(p.ridges.empty());  // a machined part has sharp edges
  const SurfaceData bunny = io::read_surface(kData + "S02_npm_bunny/npm_bunny.off");
  const SurfaceInfo b = check_surface(bunny);
  EXPECT_EQ(b.shells, 1);
  EXPECT_GT(b.shell_volume[0], 0);
}

TEST(SurfaceCheck, CapeBulletHasTwoOutwardShellsAndTagRidges) {
  SurfaceData s = io::read_surface(kData + "S04_cape_bullet_farfield/cape_bullet_farfield.off");
  s.tri_tags =
      read_tags(kData + "S04_cape_bullet_farfield/cape_bullet_farfield.tags", s.tris.size() / 3);
  const SurfaceInfo info = check_surface(s);
  EXPECT_EQ(info.shells, 2);
  // Cart3D convention: both shells have outward normals.
  EXPECT_GT(info.shell_volume[0], 0);
  EXPECT_GT(info.shell_volume[1], 0);
  // Every edge between two tags is a ridge.
  std::map<std::array<int32_t, 2>, std::vector<int32_t>> tags_of_edge;
  for (size_t i = 0; i < s.tris.size() / 3; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      const int32_t a = s.tris[3 * i + j], b = s.tris[3 * i + (j + 1) % 3];
      tags_of_edge[{std::min(a, b), std::max(a, b)}].push_back(s.tri_tags[i]);
    }
  }
  const std::set<std::array<int32_t, 2>> ridges(info.ridges.begin(), info.ridges.end());
  size_t tag_edges = 0;
  for (const auto& [e, tags] : tags_of_edge) {
    ASSERT_EQ(tags.size(), 2u);
    if (tags[0] == tags[1]) continue;
    ++tag_edges;
    EXPECT_EQ(ridges.count(e), 1u);
  }
  EXPECT_GT(tag_edges, 10u);
  EXPECT_FALSE(info.ridges.empty());
  EXPECT_FALSE(info.corners.empty());
}

TEST(SurfaceCheck, OpenCubeNamesTheOpenEdges) {
  SurfaceData s = unit_cube();
  s.tris.resize(s.tris.size() - 3);  // drop the last triangle
  s.tri_tags.pop_back();
  expect_invalid(s, {"3 open edges", "of triangle"});
  // 1-based ids when asked.
  CheckOptions one;
  one.index_base = 1;
  SurfaceData open = unit_cube();
  open.tris.erase(open.tris.begin(), open.tris.begin() + 3);  // drop triangle 0 (0, 2, 3)
  open.tri_tags.erase(open.tri_tags.begin());
  expect_invalid(open, {"edge (1, 3)", "edge (3, 4)"}, one);
}

TEST(SurfaceCheck, TwoCubesSharingAnEdgeOrAVertexAreNonManifold) {
  // Sharing an edge: cube 2 sits diagonally, its nodes (0,0,z) on cube 1's (1,1,z) edge.
  SurfaceData edge_pair = unit_cube();
  add_box(edge_pair, 1, 2);
  for (size_t i = 8; i < 16; ++i) edge_pair.xyz[3 * i + 2] -= 1;  // z back to [0, 1]
  // Merge the coincident nodes of the shared edge, as a surface file would.
  for (int32_t& v : edge_pair.tris) {
    if (v == 8) v = 3;   // (1,1,0)
    if (v == 12) v = 7;  // (1,1,1)
  }
  expect_invalid(edge_pair, {"non-manifold edges", "edge (3, 7) in 4 triangles"});
  // Sharing a vertex only: both cubes are closed, the shared node is pinched.
  SurfaceData vertex_pair = unit_cube();
  add_box(vertex_pair, 1, 2);
  for (int32_t& v : vertex_pair.tris) {
    if (v == 8) v = 7;  // (1,1,1)
  }
  expect_invalid(vertex_pair, {"1 non-manifold nodes", "node 7"});
}

TEST(SurfaceCheck, MultiRegionFormAcceptsInterfacesButStillRefusesOpenEdges) {
  // Two cubes sharing the face x = 1: its four edges join three triangles each.
  SurfaceData s = unit_cube();
  add_box(s, 0, 1, 1);
  std::vector<int32_t> merged(16);
  for (int32_t i = 0; i < 16; ++i) merged[i] = i;
  for (int32_t i = 8; i < 16; ++i) {
    if ((i & 1) == 0) merged[i] = (i - 8) | 1;  // x = 1 nodes of cube 2 are cube 1's
  }
  SurfaceData two;
  two.xyz = s.xyz;
  for (size_t i = 0; i < s.tris.size() / 3; ++i) {
    // Drop cube 2's copy of the shared face (side x = lo: quad index 4, triangles 16, 17).
    if (i == 12 + 8 || i == 12 + 9) continue;
    for (int k = 0; k < 3; ++k) two.tris.push_back(merged[s.tris[3 * i + k]]);
    two.tri_tags.push_back(s.tri_tags[i]);
  }
  expect_invalid(two, {"non-manifold edges"});
  CheckOptions plc;
  plc.manifold = false;
  const SurfaceInfo info = check_surface(two, plc);
  EXPECT_EQ(info.shells, 1);
  // 12 + 12 box edges, 4 of them shared: 20 ridges, 12 corners.
  EXPECT_EQ(info.ridges.size(), 20u);
  EXPECT_EQ(info.corners.size(), 12u);
  two.tris.resize(two.tris.size() - 3);
  two.tri_tags.pop_back();
  expect_invalid(two, {"open edges"}, plc);
}

TEST(SurfaceCheck, FlippedTriangleIsInconsistentOrientation) {
  SurfaceData s = unit_cube();
  std::swap(s.tris[3 * 5 + 1], s.tris[3 * 5 + 2]);
  expect_invalid(s, {"3 edges used twice in the same direction", "triangle 5"});
}

TEST(SurfaceCheck, SelfIntersectingCubesAreFound) {
  SurfaceData s = unit_cube();
  add_box(s, 0.5, 1.5, 0.25);  // a second closed cube through the first
  expect_invalid(s, {"pairs of intersecting triangles", "triangles "});
  // The check can be switched off (then the rest passes: two valid shells).
  CheckOptions fast;
  fast.self_intersections = false;
  EXPECT_EQ(check_surface(s, fast).shells, 2);
  // A vertex pushed through the opposite side: a folded, self-intersecting cube.
  SurfaceData dent = unit_cube();
  dent.xyz[3 * 7 + 0] = -0.5;  // node (1,1,1) moved to (-0.5, 1, 1)
  dent.xyz[3 * 7 + 1] = 0.5;
  dent.xyz[3 * 7 + 2] = 0.5;
  expect_invalid(dent, {"intersecting triangles"});
  // Nested disjoint cubes are fine.
  SurfaceData nested = unit_cube();
  add_box(nested, 0.25, 0.75);
  EXPECT_EQ(check_surface(nested).shells, 2);
}

TEST(SurfaceCheck, DegenerateTrianglesAreNamed) {
  SurfaceData repeated = unit_cube();
  repeated.tris[3 * 4 + 2] = repeated.tris[3 * 4];
  expect_invalid(repeated, {"degenerate triangles (a repeated node)", "triangle 4"});
  // A zero-area sliver: an extra node exactly on an edge, splitting one side into a
  // collinear triangle pair plus a flat one.
  SurfaceData flat = unit_cube();
  flat.xyz.insert(flat.xyz.end(), {0.5, 0, 0});  // node 8 on edge (0, 1)
  flat.tris.insert(flat.tris.end(), {0, 8, 1});
  flat.tri_tags.push_back(9);
  expect_invalid(flat, {"zero area: collinear nodes", "triangle 12 (0, 8, 1)"});
}

TEST(SurfaceCheck, BadCoordinatesAndTooFewTriangles) {
  SurfaceData flat = unit_cube();
  for (size_t i = 0; i < 8; ++i) flat.xyz[3 * i + 1] = 0.5;  // y = 0.5 everywhere
  expect_invalid(flat, {"zero extent along y"});
  SurfaceData huge = unit_cube();
  for (double& c : huge.xyz) c *= 1e150;
  expect_invalid(huge, {"too large coordinates", "node 1 (1e+150, 0, 0)"});
  SurfaceData nan = unit_cube();
  nan.xyz[5] = std::nan("");
  expect_invalid(nan, {"non-finite", "node 1"});
  SurfaceData one;
  one.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  one.tris = {0, 1, 2};
  expect_invalid(one, {"at least 4 triangles", "has 1"});
  one.tris = {0, 1, 2, 0, 2, 1, 0, 1, 2, 0, 2, 1};
  expect_invalid(one, {"at least 4 nodes", "has 3"});
  SurfaceData range = unit_cube();
  range.tris[7] = 99;
  expect_invalid(range, {"out of range", "triangle 2 (node 99)"});
  SurfaceData tags = unit_cube();
  tags.tri_tags.pop_back();
  expect_invalid(tags, {"11 triangle tags for 12 triangles"});
}

TEST(SurfaceCheck, ManyOffendersAreCountedAndTheFirstFewListed) {
  // A triangulated open strip: lots of open edges.
  SurfaceData s;
  for (int i = 0; i < 40; ++i)
    s.xyz.insert(s.xyz.end(), {double(i / 2), double(i % 2), 0.01 * (i % 3)});
  for (int32_t i = 0; i + 2 < 40; ++i) s.tris.insert(s.tris.end(), {i, i + 1, i + 2});
  try {
    check_surface(s);
    ADD_FAILURE() << "accepted an open strip";
  } catch (const Error& e) {
    const std::string all = e.what();
    const std::string m = all.substr(0, all.find(';'));  // the open-edge part
    EXPECT_NE(m.find("open edges"), std::string::npos) << m;
    EXPECT_NE(m.find("more"), std::string::npos) << m;
    EXPECT_EQ(std::count(m.begin(), m.end(), '('), 6) << all;  // 5 edges listed (+ the kind)
  }
}

TEST(SurfaceCheck, RandomCorruptionsAreRefusedOrValidNeverACrash) {
  const SurfaceData part = io::read_surface(kData + "S00_netgen_part1/netgen_part1.off");
  std::mt19937_64 rng(21);
  const size_t nn = part.xyz.size() / 3, nt = part.tris.size() / 3;
  int refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SurfaceData s = part;
    const auto pick = [&](size_t n) { return static_cast<size_t>(rng() % n); };
    switch (trial % 6) {
      case 0:  // a node id replaced
        s.tris[pick(s.tris.size())] = static_cast<int32_t>(pick(nn));
        break;
      case 1:  // a node thrown far through the part
        for (int k = 0; k < 3; ++k) s.xyz[3 * pick(nn) + k] *= -3.0;
        break;
      case 2: {  // a run of triangles removed
        const size_t first = pick(nt - 1), count = 1 + pick(std::min<size_t>(20, nt - first));
        s.tris.erase(s.tris.begin() + 3 * static_cast<long>(first),
                     s.tris.begin() + 3 * static_cast<long>(first + count));
        break;
      }
      case 3: {  // a triangle duplicated
        const size_t t = pick(nt);
        const std::array<int32_t, 3> copy{s.tris[3 * t], s.tris[3 * t + 1], s.tris[3 * t + 2]};
        s.tris.insert(s.tris.end(), copy.begin(), copy.end());
        break;
      }
      case 4:  // a node moved onto another one
        std::copy_n(&s.xyz[3 * pick(nn)], 3, &s.xyz[3 * pick(nn)]);
        break;
      default:  // a random soup of 40 triangles on the same nodes
        s.tris.resize(3 * 40);
        for (int32_t& v : s.tris) v = static_cast<int32_t>(pick(nn));
        break;
    }
    try {
      check_surface(s);
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::kInvalidMesh) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("surface: ", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 40);
}

}  // namespace
}  // namespace tetmesh::surface
