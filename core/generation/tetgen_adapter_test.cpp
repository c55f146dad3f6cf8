#include "generation/tetgen_adapter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"

#ifndef TETMESH_SOURCE_DIR
#define TETMESH_SOURCE_DIR "."  // standalone build: run from the repository root
#endif

namespace tetmesh::generation {
namespace {

using io::MeshData;
using io::SurfaceData;

// A minimal OFF reader, so that this test does not depend on core/io.
SurfaceData read_off(const std::string& path) {
  std::ifstream in(path);
  std::string magic;
  size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  if (!in || magic != "OFF") ADD_FAILURE() << "cannot read OFF header of " << path;
  SurfaceData s;
  s.xyz.resize(3 * nv);
  for (double& c : s.xyz) in >> c;
  for (size_t f = 0; f < nf && in; ++f) {
    int k = 0;
    in >> k;
    std::vector<int32_t> poly(static_cast<size_t>(std::max(k, 0)));
    for (int32_t& v : poly) in >> v;
    for (size_t i = 1; i + 1 < poly.size(); ++i) {  // fan
      s.tris.insert(s.tris.end(), {poly[0], poly[i], poly[i + 1]});
    }
  }
  if (!in) ADD_FAILURE() << "truncated OFF file " << path;
  s.tri_tags.assign(s.tris.size() / 3, 0);
  return s;
}

void add_quad(SurfaceData& s, int32_t a, int32_t b, int32_t c, int32_t d, int32_t tag) {
  s.tris.insert(s.tris.end(), {a, b, c, a, c, d});
  s.tri_tags.insert(s.tri_tags.end(), {tag, tag});
}

// Unit cube [0,1]^3, outward triangles, tag k+1 on the two triangles of side k.
SurfaceData unit_cube() {
  SurfaceData s;
  for (int i = 0; i < 8; ++i) {
    s.xyz.insert(s.xyz.end(), {double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  }
  add_quad(s, 0, 2, 3, 1, 1);  // z = 0
  add_quad(s, 4, 5, 7, 6, 2);  // z = 1
  add_quad(s, 0, 1, 5, 4, 3);  // y = 0
  add_quad(s, 2, 6, 7, 3, 4);  // y = 1
  add_quad(s, 0, 4, 6, 2, 5);  // x = 0
  add_quad(s, 1, 3, 7, 5, 6);  // x = 1
  return s;
}

// Two unit cubes side by side along x, sharing the internal face x = 1 (tag 9): two regions.
SurfaceData two_cubes() {
  SurfaceData s;
  auto id = [](int x, int y, int z) { return int32_t(4 * x + 2 * y + z); };
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) s.xyz.insert(s.xyz.end(), {double(x), double(y), double(z)});
  for (int x = 0; x < 3; ++x) {
    add_quad(s, id(x, 0, 0), id(x, 1, 0), id(x, 1, 1), id(x, 0, 1), x == 1 ? 9 : 1);
  }
  for (int x = 0; x < 2; ++x) {
    add_quad(s, id(x, 0, 0), id(x + 1, 0, 0), id(x + 1, 0, 1), id(x, 0, 1), 2);
    add_quad(s, id(x, 1, 0), id(x + 1, 1, 0), id(x + 1, 1, 1), id(x, 1, 1), 2);
    add_quad(s, id(x, 0, 0), id(x + 1, 0, 0), id(x + 1, 1, 0), id(x, 1, 0), 3);
    add_quad(s, id(x, 0, 1), id(x + 1, 0, 1), id(x + 1, 1, 1), id(x, 1, 1), 3);
  }
  return s;
}

// Signed volume enclosed by triangles (divergence theorem); positive for outward ones.
double enclosed_volume(const std::vector<double>& xyz, const std::vector<int32_t>& tris) {
  double v = 0.0;
  for (size_t f = 0; f < tris.size() / 3; ++f) {
    const Vec3 a = load(&xyz[3 * tris[3 * f]]), b = load(&xyz[3 * tris[3 * f + 1]]),
               c = load(&xyz[3 * tris[3 * f + 2]]);
    v += dot(a, cross(b, c)) / 6.0;
  }
  return v;
}

double tet_vol(const MeshData& m, size_t t) {
  const int32_t* v = &m.tets[4 * t];
  return tet_volume(&m.xyz[3 * v[0]], &m.xyz[3 * v[1]], &m.xyz[3 * v[2]], &m.xyz[3 * v[3]]);
}

// Checks that hold for every output: sizes, ids in range, positive tets, volume
// conserved, outward boundary enclosing the same volume, no fixed nodes.
void expect_valid(const MeshData& m, double expected_volume) {
  ASSERT_EQ(m.xyz.size() % 3, 0u);
  ASSERT_EQ(m.tets.size() % 4, 0u);
  ASSERT_EQ(m.tris.size() % 3, 0u);
  ASSERT_GT(m.tets.size(), 0u);
  ASSERT_EQ(m.tet_refs.size(), m.tets.size() / 4);
  ASSERT_EQ(m.tri_tags.size(), m.tris.size() / 3);
  EXPECT_TRUE(m.fixed_nodes.empty());
  const int32_t nn = static_cast<int32_t>(m.xyz.size() / 3);
  for (int32_t v : m.tets) ASSERT_TRUE(v >= 0 && v < nn);
  for (int32_t v : m.tris) ASSERT_TRUE(v >= 0 && v < nn);
  double total = 0.0;
  size_t nonpositive = 0;
  for (size_t t = 0; t < m.tets.size() / 4; ++t) {
    const double v = tet_vol(m, t);
    nonpositive += v <= 0.0;
    total += v;
  }
  EXPECT_EQ(nonpositive, 0u);
  EXPECT_NEAR(total, expected_volume, 1e-9 * expected_volume);
}

std::set<std::array<int32_t, 3>> sorted_tris(const std::vector<int32_t>& tris) {
  std::set<std::array<int32_t, 3>> out;
  for (size_t f = 0; f < tris.size() / 3; ++f) {
    std::array<int32_t, 3> t{tris[3 * f], tris[3 * f + 1], tris[3 * f + 2]};
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  return out;
}

// With Y the input vertices come first, bit-identical, and the triangles are the input's.
void expect_surface_kept(const SurfaceData& s, const MeshData& m) {
  ASSERT_GE(m.xyz.size(), s.xyz.size());
  EXPECT_TRUE(std::equal(s.xyz.begin(), s.xyz.end(), m.xyz.begin()));
  EXPECT_EQ(m.tris.size(), s.tris.size());
  EXPECT_EQ(sorted_tris(m.tris), sorted_tris(s.tris));
}

TEST(TetgenAdapter, UnitCubeKeepsSurface) {
  const SurfaceData cube = unit_cube();
  ASSERT_DOUBLE_EQ(enclosed_volume(cube.xyz, cube.tris), 1.0);
  const MeshData m = tetgen_tetrahedralize(cube, "pY");
  expect_valid(m, 1.0);
  expect_surface_kept(cube, m);
  EXPECT_NEAR(enclosed_volume(m.xyz, m.tris), 1.0, 1e-12);  // outward
  for (int32_t r : m.tet_refs) EXPECT_EQ(r, 0);
  // Each tag stays on its own side: the two triangles of side k carry tag k+1.
  std::map<std::array<int32_t, 3>, int32_t> tag_of;
  for (size_t f = 0; f < cube.tris.size() / 3; ++f) {
    std::array<int32_t, 3> t{cube.tris[3 * f], cube.tris[3 * f + 1], cube.tris[3 * f + 2]};
    std::sort(t.begin(), t.end());
    tag_of[t] = cube.tri_tags[f];
  }
  for (size_t f = 0; f < m.tris.size() / 3; ++f) {
    std::array<int32_t, 3> t{m.tris[3 * f], m.tris[3 * f + 1], m.tris[3 * f + 2]};
    std::sort(t.begin(), t.end());
    EXPECT_EQ(m.tri_tags[f], tag_of.at(t));
  }
}

TEST(TetgenAdapter, UnitCubeRefinedWithVolumeBound) {
  const SurfaceData cube = unit_cube();
  const MeshData m = tetgen_tetrahedralize(cube, "pq1.414a0.01");  // Steiner points on faces
  expect_valid(m, 1.0);
  EXPECT_GE(m.tets.size() / 4, 100u);
  for (size_t t = 0; t < m.tets.size() / 4; ++t) EXPECT_LE(tet_vol(m, t), 0.01 * (1 + 1e-12));
  EXPECT_GT(m.tris.size(), cube.tris.size());
  EXPECT_NEAR(enclosed_volume(m.xyz, m.tris), 1.0, 1e-12);
  for (int32_t tag : m.tri_tags) EXPECT_TRUE(tag >= 1 && tag <= 6) << tag;
  const MeshData m2 = tetgen_tetrahedralize(cube, "pYa0.01O0");
  expect_valid(m2, 1.0);
  expect_surface_kept(cube, m2);
}

TEST(TetgenAdapter, Bunny) {
  const SurfaceData bunny = read_off(TETMESH_SOURCE_DIR "/data/bunny.off");
  ASSERT_EQ(bunny.xyz.size(), 3u * 1839);
  ASSERT_EQ(bunny.tris.size(), 3u * 3674);
  const double volume = enclosed_volume(bunny.xyz, bunny.tris);
  ASSERT_GT(volume, 0.0);
  const MeshData m = tetgen_tetrahedralize(bunny, "pq1.414Y");
  expect_valid(m, volume);
  expect_surface_kept(bunny, m);
  EXPECT_NEAR(enclosed_volume(m.xyz, m.tris), volume, 1e-9 * volume);
  EXPECT_GT(m.xyz.size(), bunny.xyz.size());  // quality needs interior Steiner points
}

TEST(TetgenAdapter, RegionAttributes) {
  const SurfaceData s = two_cubes();  // not consistently oriented: TetGen does not need it
  const MeshData m = tetgen_tetrahedralize(s, "pAY");
  expect_valid(m, 2.0);
  expect_surface_kept(s, m);  // includes the internal face, a boundary between regions
  std::map<int32_t, double> volume_of_ref;
  for (size_t t = 0; t < m.tets.size() / 4; ++t) volume_of_ref[m.tet_refs[t]] += tet_vol(m, t);
  ASSERT_EQ(volume_of_ref.size(), 2u);
  for (const auto& [ref, v] : volume_of_ref) EXPECT_NEAR(v, 1.0, 1e-12) << "ref " << ref;
  EXPECT_EQ(std::count(m.tri_tags.begin(), m.tri_tags.end(), 9), 2);
}

TEST(TetgenAdapter, ConcurrentCallsAreSerializedAndDeterministic) {
  const SurfaceData cube = unit_cube();
  const MeshData serial = tetgen_tetrahedralize(cube, "pq1.2a0.005");
  std::vector<MeshData> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results) {
    threads.emplace_back([&cube, &r] { r = tetgen_tetrahedralize(cube, "pq1.2a0.005"); });
  }
  for (auto& t : threads) t.join();
  for (const MeshData& r : results) {
    EXPECT_EQ(r.xyz, serial.xyz);
    EXPECT_EQ(r.tets, serial.tets);
    EXPECT_EQ(r.tris, serial.tris);
  }
}

void expect_error(Status status, const std::function<void()>& call) {
  try {
    call();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), status) << e.what();
    EXPECT_NE(std::string(e.what()).find("tetgen"), std::string::npos) << e.what();
  }
}

TEST(TetgenAdapter, BadSurfaceIsAnErrorNotACrash) {
  const Status kBad = Status::kInvalidMesh;  // from the surface validation
  expect_error(kBad, [] { tetgen_tetrahedralize(SurfaceData{}, "pY"); });
  SurfaceData s = unit_cube();
  s.tris.clear();
  s.tri_tags.clear();
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.xyz[7] = std::numeric_limits<double>::quiet_NaN();
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.xyz[7] = std::numeric_limits<double>::infinity();
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.tris[5] = 8;
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s.tris[5] = -1;
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.tris[4] = s.tris[3];  // degenerate triangle
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.tris.pop_back();
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.xyz.pop_back();
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.tri_tags.pop_back();
  expect_error(kBad, [&] { tetgen_tetrahedralize(s, "pY"); });
  s = unit_cube();
  s.tri_tags.clear();  // no tags is fine: all 0
  const MeshData m = tetgen_tetrahedralize(s, "pY");
  for (int32_t tag : m.tri_tags) EXPECT_EQ(tag, 0);
}

TEST(TetgenAdapter, SelfIntersectingAndOpenSurfacesAreRefusedBeforeTetgen) {
  // Two overlapping cubes: the surface intersects itself.
  SurfaceData s = unit_cube();
  const SurfaceData b = unit_cube();
  for (size_t i = 0; i < b.xyz.size(); ++i) s.xyz.push_back(b.xyz[i] + 0.5);
  for (int32_t v : b.tris) s.tris.push_back(v + 8);
  s.tri_tags.insert(s.tri_tags.end(), b.tri_tags.begin(), b.tri_tags.end());
  expect_error(Status::kInvalidMesh, [&] { tetgen_tetrahedralize(s, "pY"); });
  // The next run works.
  expect_valid(tetgen_tetrahedralize(unit_cube(), "pY"), 1.0);

  // An open box (the top removed) encloses nothing.
  s = unit_cube();
  s.tris.erase(s.tris.begin() + 6, s.tris.begin() + 12);
  s.tri_tags.erase(s.tri_tags.begin() + 2, s.tri_tags.begin() + 4);
  expect_error(Status::kInvalidMesh, [&] { tetgen_tetrahedralize(s, "pY"); });
}

TEST(TetgenAdapter, UnsupportedSwitchesAreRejected) {
  const SurfaceData cube = unit_cube();
  for (const char* sw : {"pg", "pk", "pV", "pf", "po2", "pN", "pd", "pa", "paY", "r", "p q"}) {
    expect_error(Status::kInvalidArgument, [&] { tetgen_tetrahedralize(cube, sw); });
  }
  const MeshData m = tetgen_tetrahedralize(cube, "");  // "p" is implied
  expect_valid(m, 1.0);
}

// The inputs that made TetGen abort or crash the process (issue 6, found by fuzzing): each
// is now refused by the validation with a message, and TetGen never sees it.
void expect_refused(const SurfaceData& s, const std::string& needle) {
  try {
    tetgen_tetrahedralize(s, "pq1.414Y");
    ADD_FAILURE() << "accepted: " << needle;
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidMesh) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TetgenAdapter, ZeroExtentAlongOneAxisIsRefused) {
  SurfaceData s = unit_cube();
  for (size_t i = 0; i < s.xyz.size(); i += 3) s.xyz[i + 2] = 0.25;  // all at z = 0.25
  expect_refused(s, "zero extent along z");
}

TEST(TetgenAdapter, SingleTriangleIsRefused) {
  SurfaceData s;
  s.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.tris = {0, 1, 2};
  expect_refused(s, "at least 4 triangles");
  s.tris = {0, 1, 2, 0, 2, 1, 0, 1, 2, 0, 2, 1};  // four copies of it, both ways
  expect_refused(s, "triangle");
}

TEST(TetgenAdapter, CoordinatesNear1e150AreRefused) {
  SurfaceData s = unit_cube();
  for (double& c : s.xyz) c = 1e150 * (c + 1);
  expect_refused(s, "too large coordinates");
}

TEST(TetgenAdapter, OpenPerturbedCubeIsRefused) {
  SurfaceData s = unit_cube();
  for (size_t i = 0; i < s.xyz.size(); ++i) s.xyz[i] += 1e-3 * std::sin(7.0 * i);
  s.tris.resize(s.tris.size() - 3);
  s.tri_tags.pop_back();
  expect_refused(s, "open edges");
}

TEST(TetgenAdapter, GarbageBinaryStlIsRefused) {
  // Random triangle soups through the STL reader: each is an error, never a crash.
  uint64_t state = 12345;
  const auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state >> 33);
  };
  for (int file = 0; file < 20; ++file) {
    const uint32_t count = 4 + next() % 60;
    std::string bytes(80, 'x');
    bytes.append(reinterpret_cast<const char*>(&count), 4);
    for (uint32_t t = 0; t < count; ++t) {
      for (int k = 0; k < 12; ++k) {
        // Small random floats, and now and then a vertex repeated from the last triangle.
        float v = static_cast<float>(next() % 1000) / 100.0f;
        if (file % 2 == 1 && k >= 3 && next() % 3 == 0) v = static_cast<float>(next() % 4);
        bytes.append(reinterpret_cast<const char*>(&v), 4);
      }
      bytes.append(2, '\0');
    }
    const std::string path = ::testing::TempDir() + "garbage" + std::to_string(file) + ".stl";
    std::ofstream(path, std::ios::binary) << bytes;
    try {
      const SurfaceData s = io::read_surface(path);
      tetgen_tetrahedralize(s, "pq1.414Y");
      ADD_FAILURE() << "garbage STL " << file << " was meshed";
    } catch (const Error& e) {
      EXPECT_NE(e.status(), Status::kInternal) << e.what();
    }
  }
}

}  // namespace
}  // namespace tetmesh::generation
