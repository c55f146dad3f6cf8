#include "sizing/dense_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/status.hpp"

namespace tetmesh::sizing {
namespace {

DenseField cube(int64_t n, double dx, float fill) {
  const double lo[3] = {0, 0, 0};
  const double hi[3] = {dx * (n - 1), dx * (n - 1), dx * (n - 1)};
  DenseField f = make_dense_box(lo, hi, dx, 0, fill, n * n * n);
  EXPECT_EQ(f.dims[0], n);
  return f;
}

double distance(const DenseField& f, size_t a, size_t b) {
  const int64_t nx = f.dims[0], ny = f.dims[1];
  const auto ia = static_cast<int64_t>(a), ib = static_cast<int64_t>(b);
  const double dx = static_cast<double>(ia % nx - ib % nx);
  const double dy = static_cast<double>((ia / nx) % ny - (ib / nx) % ny);
  const double dz = static_cast<double>(ia / (nx * ny) - ib / (nx * ny));
  return f.voxel_size * std::sqrt(dx * dx + dy * dy + dz * dz);
}

TEST(DenseBox, RefusesBoxesOverTheVoxelBudget) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  try {
    make_dense_box(lo, hi, 0.01, 2, 1.0f, 1000);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("max_voxels"), std::string::npos);
  }
}

TEST(DenseBox, SplatMinWritesTheEightCornersAroundThePoint) {
  DenseField f = cube(4, 1.0, 5.0f);
  const double p[3] = {1.5, 1.25, 2.0};
  splat_min(f, p, 2.0f);
  splat_min(f, p, 3.0f);  // larger: no effect
  int lowered = 0;
  for (int64_t k = 0; k < 4; ++k)
    for (int64_t j = 0; j < 4; ++j)
      for (int64_t i = 0; i < 4; ++i) {
        const bool corner = (i == 1 || i == 2) && (j == 1 || j == 2) && (k == 2 || k == 3);
        EXPECT_EQ(f.values[f.index(i, j, k)], corner ? 2.0f : 5.0f);
        lowered += corner;
      }
  EXPECT_EQ(lowered, 8);
}

TEST(Grade, SingleSmallVoxelBecomesAnEuclideanConeCappedAtTheMaximum) {
  const int64_t n = 21;
  DenseField f = cube(n, 0.1, 1.0f);
  const size_t centre = f.index(10, 10, 10);
  f.values[centre] = 0.05f;
  grade(f, 1.5);
  for (size_t v = 0; v < f.count(); ++v) {
    const double expected = std::min(1.0, 0.05 + 0.5 * distance(f, v, centre));
    ASSERT_NEAR(f.values[v], expected, 1e-6) << "voxel " << v;
  }
}

// Guards the gradation bound between any two voxels, not only neighbours: the values are
// Euclidean cones from their source voxels, not 26-neighbour chamfer paths.
TEST(Grade, RandomFieldSatisfiesTheBoundBetweenRandomPairsAndNeverRises) {
  const int64_t n = 24;
  DenseField f = cube(n, 0.05, 1.0f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> size(0.01f, 1.0f);
  for (float& v : f.values) v = size(rng);
  const std::vector<float> before = f.values;
  const double g = 1.3;
  grade(f, g);
  for (size_t v = 0; v < f.count(); ++v) ASSERT_LE(f.values[v], before[v]);
  std::uniform_int_distribution<size_t> pick(0, f.count() - 1);
  double worst = 0.0;
  for (int t = 0; t < 200000; ++t) {
    const size_t a = pick(rng), b = pick(rng);
    if (a == b) continue;
    worst = std::max(worst, std::fabs(double(f.values[a]) - f.values[b]) / distance(f, a, b));
  }
  // 0.3 exactly, plus float rounding of the stored values.
  EXPECT_LE(worst, (g - 1.0) * (1.0 + 1e-4));
  // Grading a graded field changes nothing.
  const std::vector<float> graded = f.values;
  grade(f, g);
  EXPECT_EQ(f.values, graded);
}

}  // namespace
}  // namespace tetmesh::sizing
