#include "sizing/vdb_sizing.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "io/mesh_io.hpp"
#include "sizing/cone_field.hpp"
#include "sizing/rasterize.hpp"

#ifndef TETMESH_SOURCE_DIR
#define TETMESH_SOURCE_DIR "."
#endif

namespace tetmesh::sizing {
namespace {

const std::string kData = std::string(TETMESH_SOURCE_DIR) + "/tests/data/";

class VdbSizingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "/tetmesh_sizing_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// A box of n^3 voxels at spacing dx, grid index lo..lo+n-1, values f(world point).
template <typename F>
DenseField box_field(int64_t n, double dx, int64_t lo, const std::array<double, 3>& offset, F f) {
  DenseField d;
  d.lo = {lo, lo, lo};
  d.dims = {n, n, n};
  d.voxel_size = dx;
  d.offset = offset;
  d.values.resize(d.count());
  for (int64_t k = 0; k < n; ++k)
    for (int64_t j = 0; j < n; ++j)
      for (int64_t i = 0; i < n; ++i) {
        const double p[3] = {offset[0] + dx * (lo + i), offset[1] + dx * (lo + j),
                             offset[2] + dx * (lo + k)};
        d.values[d.index(i, j, k)] = static_cast<float>(f(p));
      }
  return d;
}

TEST_F(VdbSizingTest, TrilinearSamplingReproducesALinearFieldInsideTheBox) {
  auto linear = [](const double* p) { return 1.0 + 0.3 * p[0] - 0.2 * p[1] + 0.1 * p[2]; };
  const std::array<double, 3> offset = {0.25, -0.5, 2.0};
  SizingParams params;
  params.grade = false;
  params.hmax = 10.0;
  auto field = VdbSizing::from_dense(box_field(20, 0.1, -5, offset, linear), params);
  EXPECT_EQ(field->active_voxels(), 20u * 20u * 20u);
  EXPECT_DOUBLE_EQ(field->voxel_size(), 0.1);
  std::mt19937 rng(3);
  // Inside the cells between the first and last voxel centres.
  std::uniform_real_distribution<double> u(-0.5 + 1e-9, 1.4 - 1e-9);
  std::vector<double> xyz, h(1000);
  for (int t = 0; t < 1000; ++t)
    for (int a = 0; a < 3; ++a) xyz.push_back(offset[a] + u(rng));
  field->evaluate(1000, xyz.data(), h.data());
  for (int t = 0; t < 1000; ++t) {
    ASSERT_NEAR(h[t], linear(&xyz[3 * t]), 1e-5) << "point " << t;
    ASSERT_EQ(field->size_at(&xyz[3 * t]), h[t]);
  }
  // Far outside the active voxels: the background, hmax.
  const double far[3] = {100.0, 0.0, 0.0};
  EXPECT_EQ(field->size_at(far), 10.0);
  const double nan_point[3] = {std::nan(""), 0.0, 0.0};
  EXPECT_EQ(field->size_at(nan_point), 10.0);
}

// The point-cloud field: random sizes at random points, graded with g = 1.3.
std::shared_ptr<const VdbSizing> random_point_field(double g, int npoints, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), size(0.02, 0.5);
  std::vector<double> xyz, sizes;
  for (int i = 0; i < npoints; ++i) {
    for (int a = 0; a < 3; ++a) xyz.push_back(pos(rng));
    sizes.push_back(size(rng));
  }
  SizingParams params;
  params.hgrad = g;
  params.max_voxels = int64_t{1} << 18;  // keeps the test fast; the voxel size follows
  return VdbSizing::from_points(xyz.data(), sizes.data(), sizes.size(), params);
}

// The stated tolerance. Between voxel centres the graded values satisfy the bound exactly
// (up to float rounding). A trilinear value is a weighted mean of its cell's 8 corners, at a
// weighted mean distance of at most (sqrt(3) / 2) voxel from the point, so between any two
// points |h(x) - h(y)| <= (g - 1)(|x - y| + sqrt(3) voxel). Near a sharp minimum the slope
// over sub-voxel distances can reach sqrt(3) (g - 1); that is the voxel tolerance.
double allowed(double g, double d, double voxel) {
  return (g - 1.0) * (d + std::sqrt(3.0) * voxel) * (1.0 + 1e-5);
}

// The worst |h(a) - h(b)| / allowed(g, |a - b|, voxel) over random pairs in [-r, r]^3, half
// of them close; the outside factor scales the slope allowed for points beyond the box.
double worst_ratio(const VdbSizing& field, double r, double outside_factor, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-r, r), step(-0.2, 0.2);
  double worst = 0.0;
  for (int t = 0; t < 50000; ++t) {
    double a[3], b[3];
    for (int c = 0; c < 3; ++c) {
      a[c] = pos(rng);
      b[c] = t % 2 == 0 ? a[c] + step(rng) : pos(rng);
    }
    const double d = dist(a, b);
    if (d < 1e-12) continue;
    const double ha = field.size_at(a), hb = field.size_at(b);
    EXPECT_GE(ha, field.hmin());
    EXPECT_LE(ha, field.hmax());
    const double g = 1.0 + (field.hgrad() - 1.0) * outside_factor;
    worst = std::max(worst, std::fabs(ha - hb) / allowed(g, d, field.voxel_size()));
  }
  return worst;
}

TEST_F(VdbSizingTest, GradedPointFieldSatisfiesTheBoundBetweenRandomPairs) {
  const double g = 1.3;
  auto field = random_point_field(g, 300, 11);
  EXPECT_DOUBLE_EQ(field->hgrad(), g);
  EXPECT_NEAR(field->hmin(), 0.02, 0.01);
  EXPECT_LE(field->hmax(), 0.5);
  // Inside the graded box (the points' bounding box, about [-1, 1]^3, plus 2 voxels).
  EXPECT_LE(worst_ratio(*field, 1.0, 1.0, 5), 1.0);
  // Beyond it the field grows from the box's boundary at rate g - 1 along the distance to
  // the box: the combined slope can reach sqrt(2) (g - 1), never a jump to hmax.
  EXPECT_LE(worst_ratio(*field, 1.5, std::sqrt(2.0), 6), 1.0);
}

TEST_F(VdbSizingTest, GradationHoldsAlongEveryEdgeOfATetMesh) {
  const io::MeshData mesh = io::read_mesh(kData + "volumes/V06_cgal_sphere/sphere.mesh");
  const size_t nn = mesh.xyz.size() / 3;
  // Sizes that jump between neighbours: fine on one side of a plane, coarse on the other.
  std::vector<double> sizes(nn);
  for (size_t v = 0; v < nn; ++v) sizes[v] = mesh.xyz[3 * v] < 0.1 ? 0.01 : 0.3;
  const double g = 1.3;
  SizingParams params;
  params.hgrad = g;
  params.max_voxels = int64_t{1} << 19;
  auto field = VdbSizing::from_points(mesh.xyz.data(), sizes.data(), nn, params);
  std::vector<double> h(nn);
  field->evaluate(nn, mesh.xyz.data(), h.data());
  std::set<std::pair<int32_t, int32_t>> edges;
  for (size_t t = 0; t < mesh.tets.size(); t += 4)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) edges.insert(std::minmax(mesh.tets[t + a], mesh.tets[t + b]));
  ASSERT_GT(edges.size(), 1000u);
  double worst = 0.0;
  for (const auto& [a, b] : edges) {
    const double d = dist(&mesh.xyz[3 * a], &mesh.xyz[3 * b]);
    worst = std::max(worst, std::fabs(h[a] - h[b]) / allowed(g, d, field->voxel_size()));
  }
  EXPECT_LE(worst, 1.0);
  // The fine side really is fine: grading lowers sizes, never raises them.
  for (size_t v = 0; v < nn; ++v) ASSERT_LE(h[v], sizes[v] * (1.0 + 1e-6) + 1e-7);
}

struct Bunny {
  io::SurfaceData surface = io::read_surface(kData + "surfaces/S02_npm_bunny/npm_bunny.off");
  size_t nn = surface.xyz.size() / 3, nt = surface.tris.size() / 3;
};

TEST_F(VdbSizingTest, DefaultSurfaceFieldIsTheLocalEdgeLengthAtTheSurfaceAndGrowsAway) {
  const Bunny b;
  auto field = VdbSizing::from_surface(b.surface.xyz.data(), b.nn, b.surface.tris.data(), b.nt);
  const std::vector<double> local =
      node_edge_lengths(b.surface.xyz.data(), b.nn, b.surface.tris.data(), b.nt);
  std::vector<double> h(b.nn);
  field->evaluate(b.nn, b.surface.xyz.data(), h.data());
  std::vector<double> ratio(b.nn);
  for (size_t v = 0; v < b.nn; ++v) ratio[v] = h[v] / local[v];
  std::sort(ratio.begin(), ratio.end());
  // Stated tolerance: the exact field is the local edge length at a node (a source), or
  // less near smaller neighbours; the multi-level grid interpolates it on voxels of at most
  // h / 1.5, whose corners lie within sqrt(3) voxels of the node, so it can exceed it by
  // (g - 1) sqrt(3) / 1.5 = 35 % at most, and by 10 % at the median.
  EXPECT_GT(field->levels(), 1u);
  EXPECT_GE(ratio.front(), 0.6);
  EXPECT_LE(ratio.back(), 1.0 + 0.3 * std::sqrt(3.0) / 1.5);
  EXPECT_GE(ratio[b.nn / 2], 0.8);
  EXPECT_LE(ratio[b.nn / 2], 1.1);

  // Away from the surface, along the area-weighted node normals, in both directions.
  std::vector<double> normal(3 * b.nn, 0.0);
  for (size_t t = 0; t < b.nt; ++t) {
    const int32_t* tri = &b.surface.tris[3 * t];
    const double* p0 = &b.surface.xyz[3 * tri[0]];
    const double* p1 = &b.surface.xyz[3 * tri[1]];
    const double* p2 = &b.surface.xyz[3 * tri[2]];
    const double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) normal[3 * tri[c] + a] += n[a];
  }
  double mean_local = 0.0;
  for (double l : local) mean_local += l / b.nn;
  for (double side : {1.0, -1.0}) {
    double previous = 0.0;
    for (double t : {0.0, 2.0, 4.0, 8.0}) {
      double mean = 0.0;
      for (size_t v = 0; v < b.nn; ++v) {
        const double* n = &normal[3 * v];
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double p[3];
        for (int a = 0; a < 3; ++a)
          p[a] = b.surface.xyz[3 * v + a] + side * t * mean_local * n[a] / len;
        mean += field->size_at(p) / b.nn;
      }
      if (t > 0.0) {
        EXPECT_GT(mean, previous * 1.05) << "side " << side << " t " << t;
      }
      previous = mean;
    }
  }
  // hmax defaults to a fifth of the bounding box diagonal.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t v = 0; v < b.nn; ++v)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.surface.xyz[3 * v + a]);
      hi[a] = std::max(hi[a], b.surface.xyz[3 * v + a]);
    }
  EXPECT_NEAR(field->hmax(), dist(lo, hi) / 5.0, 1e-6 * field->hmax());
}

// Two cube shells: a small one of side `small` at the origin inside one of side `big`.
void two_cubes(double small, double big, std::vector<double>& xyz, std::vector<int32_t>& tris) {
  const int32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (double side : {small, big}) {
    const auto base = static_cast<int32_t>(xyz.size() / 3);
    for (int c = 0; c < 8; ++c)
      for (int a = 0; a < 3; ++a) xyz.push_back(((c >> a) & 1 ? 0.5 : -0.5) * side);
    for (const auto& q : quads) {
      for (int v : {q[0], q[1], q[2]}) tris.push_back(base + v);
      for (int v : {q[0], q[2], q[3]}) tris.push_back(base + v);
    }
  }
}

TEST_F(VdbSizingTest, SmallBodyInAHugeFarfieldGetsItsOwnSizeWithFewVoxels) {
  // The S09 defect: a body 10^6 times smaller than its farfield. A dense box of 2^23 voxels
  // has voxels of ~1e3 / 200 here, so it cannot resolve the body; the multi-level grid
  // interpolates the exact graded field within its stated error everywhere.
  std::vector<double> xyz;
  std::vector<int32_t> tris;
  two_cubes(1e-3, 1e3, xyz, tris);
  const double g = 1.3;
  SizingParams params;
  params.hgrad = g;
  auto field =
      VdbSizing::from_surface(xyz.data(), xyz.size() / 3, tris.data(), tris.size() / 3, params);
  EXPECT_GT(field->levels(), 15u);
  EXPECT_LT(field->active_voxels(), 2000000u);
  const ConeField exact(
      surface_sources(xyz.data(), xyz.size() / 3, tris.data(), tris.size() / 3, 0.0, field->hmax()),
      g - 1.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int t = 0; t < 20000; ++t) {
    // Log-uniform distance from the small cube, out to beyond the farfield.
    const double r = 1e-4 * std::pow(10.0, 8.0 * (0.5 + 0.5 * unit(rng)));
    const double p[3] = {r * unit(rng), r * unit(rng), r * unit(rng)};
    const double want = std::min(field->hmax(), exact.value(p, HUGE_VAL));
    const double h = field->size_at(p);
    // Corners within sqrt(3) voxels of p, voxels <= h / 1.5, each lowered by half that
    // (the least over its dual cell).
    const double e = (g - 1.0) * std::sqrt(3.0) / 1.5;
    ASSERT_LE(h, want * (1 + e + 1e-5)) << "at distance " << r;
    ASSERT_GE(h, want * (1 - 1.5 * e - 1e-5)) << "at distance " << r;
  }
  // Near the small cube the size is its own (the cube's edges are 1e-3 to 1.4e-3).
  const double near[3] = {0.0, 0.0, 0.6e-3};
  EXPECT_LT(field->size_at(near), 2e-3);
}

// size_at and evaluate start each lookup at the level of the previous point; the answer
// must be the one a fresh binary search over the levels gives (size_at_uncached), for
// points in any order: near each other, jumping across the 18 levels, and outside the box.
TEST_F(VdbSizingTest, LevelHintGivesTheSameSamplesAsAFreshSearch) {
  std::vector<double> xyz;
  std::vector<int32_t> tris;
  two_cubes(1e-3, 1e3, xyz, tris);
  SizingParams params;
  params.hgrad = 1.3;
  auto field =
      VdbSizing::from_surface(xyz.data(), xyz.size() / 3, tris.data(), tris.size() / 3, params);
  ASSERT_GT(field->levels(), 15u);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> points;
  for (int t = 0; t < 20000; ++t) {
    const double r = t % 2 ? 1e-4 * std::pow(10.0, 8.0 * (0.5 + 0.5 * unit(rng)))
                           : 2e-3 * (0.5 + 0.5 * unit(rng));  // a walk near the small cube
    const double p[3] = {r * unit(rng), r * unit(rng), r * unit(rng)};
    points.insert(points.end(), p, p + 3);
  }
  std::vector<double> batch(points.size() / 3);
  field->evaluate(batch.size(), points.data(), batch.data());
  int finest = 0;
  for (size_t i = 0; i < batch.size(); ++i) {
    const double* p = &points[3 * i];
    const double fresh = field->size_at_uncached(p);
    ASSERT_EQ(field->size_at(p), fresh) << "point " << i;
    ASSERT_EQ(batch[i], fresh) << "point " << i;
    finest += fresh < 2e-3;
  }
  EXPECT_GT(finest, 1000);  // the fine levels were visited, not only the top one
}

// params.threads sets the build's threads (0: the machine's, at most 8); the levels are
// merged in a fixed order, so the grid is the same for any count.
TEST_F(VdbSizingTest, MultiLevelGridIsTheSameForAnyThreadCount) {
  std::vector<double> xyz;
  std::vector<int32_t> tris;
  two_cubes(1e-3, 1e3, xyz, tris);
  SizingParams params;
  params.hgrad = 1.3;
  params.threads = 1;
  auto one =
      VdbSizing::from_surface(xyz.data(), xyz.size() / 3, tris.data(), tris.size() / 3, params);
  params.threads = 3;
  auto three =
      VdbSizing::from_surface(xyz.data(), xyz.size() / 3, tris.data(), tris.size() / 3, params);
  // Large enough that some level is built in parallel (4,096 parents and up).
  ASSERT_GT(one->active_voxels(), 8u * 4096u);
  EXPECT_EQ(one->levels(), three->levels());
  EXPECT_EQ(one->active_voxels(), three->active_voxels());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int t = 0; t < 20000; ++t) {
    const double r = 1e-4 * std::pow(10.0, 8.0 * (0.5 + 0.5 * unit(rng)));
    const double p[3] = {r * unit(rng), r * unit(rng), r * unit(rng)};
    ASSERT_EQ(one->size_at_uncached(p), three->size_at_uncached(p)) << "at distance " << r;
  }
  params.threads = -1;
  EXPECT_THROW(
      VdbSizing::from_surface(xyz.data(), xyz.size() / 3, tris.data(), tris.size() / 3, params),
      tetmesh::Error);
}

TEST_F(VdbSizingTest, SurfaceFieldRespectsHminAndHmax) {
  const Bunny b;
  SizingParams params;
  params.hmin = 0.03;
  params.hmax = 0.05;
  auto field =
      VdbSizing::from_surface(b.surface.xyz.data(), b.nn, b.surface.tris.data(), b.nt, params);
  EXPECT_FLOAT_EQ(field->hmax(), 0.05);
  EXPECT_GE(field->hmin(), 0.03 * (1 - 1e-6));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-1.0, 4.0);
  for (int t = 0; t < 10000; ++t) {
    const double p[3] = {pos(rng), pos(rng), pos(rng)};
    const double h = field->size_at(p);
    ASSERT_GE(h, 0.03 * (1 - 1e-6));
    ASSERT_LE(h, 0.05 * (1 + 1e-6));
  }
}

TEST_F(VdbSizingTest, VdbRoundTripIsBitIdenticalAtTheVoxels) {
  auto field = random_point_field(1.3, 100, 2);
  field->write(path("size.vdb"));
  SizingParams raw;
  raw.grade = false;
  auto back = VdbSizing::read(path("size.vdb"), raw);
  const std::vector<Voxel> written = field->voxels(), read_back = back->voxels();
  ASSERT_GT(written.size(), 1000u);
  EXPECT_TRUE(written == read_back);
  EXPECT_EQ(back->hmax(), field->hmax());
  EXPECT_EQ(back->hmin(), field->hmin());
  EXPECT_EQ(back->hgrad(), 1.3);  // from the file's metadata
  EXPECT_EQ(back->voxel_size(), field->voxel_size());
  // Regrading an already graded field on read changes no voxel (it may add voxels beyond
  // the graded box, where it grades into the margin that now fits the budget).
  SizingParams regrade;
  regrade.max_voxels = int64_t{1} << 19;
  auto regraded = VdbSizing::read(path("size.vdb"), regrade);
  for (const Voxel& v : written) {
    const double centre[3] = {v.i * field->voxel_size(), v.j * field->voxel_size(),
                              v.k * field->voxel_size()};
    ASSERT_EQ(regraded->size_at(centre), v.h);
  }
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> pos(-1.2, 1.2);
  for (int t = 0; t < 1000; ++t) {
    const double p[3] = {pos(rng), pos(rng), pos(rng)};
    ASSERT_EQ(back->size_at(p), field->size_at(p));
  }
}

TEST_F(VdbSizingTest, ReadGradesAUserField) {
  // A user grid: one small voxel in a coarse background, no gradation.
  detail::write_test_grid(path("spike.vdb"), "size", detail::GridKind::kFloat, {{0, 0, 0, 0.01f}},
                          1.0f, 0.1);
  auto field = VdbSizing::read(path("spike.vdb"));
  EXPECT_DOUBLE_EQ(field->hmax(), 1.0);
  for (double d : {0.0, 0.5, 1.0, 2.0}) {
    const double p[3] = {d, 0.0, 0.0};
    EXPECT_NEAR(field->size_at(p), std::min(1.0, 0.01 + 0.3 * d), 1e-5) << d;
  }
}

void expect_read_error(const std::string& file, const std::string& fragment) {
  try {
    VdbSizing::read(file);
    ADD_FAILURE() << "read " << file << " without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kIoError);
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

TEST_F(VdbSizingTest, BadVdbFilesAreRefusedNamingFileAndProblem) {
  using detail::GridKind;
  const std::vector<Voxel> ok = {{0, 0, 0, 0.1f}, {1, 0, 0, 0.2f}};
  expect_read_error(path("missing.vdb"), "cannot read");
  {
    std::ofstream(path("garbage.vdb")) << "this is not a vdb file\n";
    expect_read_error(path("garbage.vdb"), "cannot read");
  }
  detail::write_test_grid(path("other.vdb"), "density", GridKind::kFloat, ok, 1.0f, 0.1);
  expect_read_error(path("other.vdb"), "no grid named 'size' (the file has 'density')");
  detail::write_test_grid(path("double.vdb"), "size", GridKind::kDouble, ok, 1.0f, 0.1);
  expect_read_error(path("double.vdb"), "holds double values, not float");
  detail::write_test_grid(path("int.vdb"), "size", GridKind::kInt32, ok, 1.0f, 0.1);
  expect_read_error(path("int.vdb"), "holds int32 values, not float");
  detail::write_test_grid(path("sheared.vdb"), "size", GridKind::kFloatSheared, ok, 1.0f, 0.1);
  expect_read_error(path("sheared.vdb"), "transform");
  detail::write_test_grid(path("negative.vdb"), "size", GridKind::kFloat,
                          {{0, 0, 0, 0.1f}, {3, -2, 7, -0.5f}}, 1.0f, 0.1);
  expect_read_error(path("negative.vdb"), "value -0.5");
  expect_read_error(path("negative.vdb"), "(3, -2, 7)");
  detail::write_test_grid(path("nan.vdb"), "size", GridKind::kFloat, {{0, 0, 0, std::nanf("")}},
                          1.0f, 0.1);
  expect_read_error(path("nan.vdb"), "nan");
  detail::write_test_grid(path("zero_background.vdb"), "size", GridKind::kFloat, ok, 0.0f, 0.1);
  expect_read_error(path("zero_background.vdb"), "background");
}

TEST_F(VdbSizingTest, WriteErrorNamesTheFile) {
  auto field = random_point_field(1.3, 10, 1);
  const std::string bad = path("no/such/dir/size.vdb");
  try {
    field->write(bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kIoError);
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
  }
}

TEST_F(VdbSizingTest, EvaluateFromFourThreadsEqualsTheSingleThreadResult) {
  auto field = random_point_field(1.3, 200, 9);
  auto other = random_point_field(1.5, 50, 10);  // threads alternate between two fields
  const size_t n = 20000;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> pos(-1.3, 1.3);
  std::vector<double> xyz(3 * n);
  for (double& x : xyz) x = pos(rng);
  std::vector<double> expected(n), expected_other(n);
  field->evaluate(n, xyz.data(), expected.data());
  other->evaluate(n, xyz.data(), expected_other.data());
  std::vector<std::vector<double>> batch(4, std::vector<double>(n)),
      single(4, std::vector<double>(n)), single_other(4, std::vector<double>(n));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round) {
        field->evaluate(n, xyz.data(), batch[t].data());
        for (size_t i = 0; i < n; ++i) {
          single[t][i] = field->size_at(&xyz[3 * i]);
          single_other[t][i] = other->size_at(&xyz[3 * i]);
        }
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(batch[t], expected) << "thread " << t;
    EXPECT_EQ(single[t], expected) << "thread " << t;
    EXPECT_EQ(single_other[t], expected_other) << "thread " << t;
  }
}

}  // namespace
}  // namespace tetmesh::sizing
