#include "sizing/cone_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/status.hpp"

namespace tetmesh::sizing {
namespace {

double brute_force(const std::vector<ConeField::Source>& s, double slope, const double p[3],
                   double bound) {
  double best = bound;
  for (const auto& q : s) {
    const double d =
        std::sqrt((p[0] - q.x[0]) * (p[0] - q.x[0]) + (p[1] - q.x[1]) * (p[1] - q.x[1]) +
                  (p[2] - q.x[2]) * (p[2] - q.x[2]));
    best = std::min(best, q.h + slope * d);
  }
  return best;
}

TEST(ConeField, SearchMatchesBruteForceWithAndWithoutHintsAndBounds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), size(0.01, 0.2);
  std::vector<ConeField::Source> sources(3000);
  for (auto& s : sources) s = {{pos(rng), pos(rng), 0.1 * pos(rng)}, size(rng)};
  for (double slope : {0.0, 0.3, 2.0}) {
    const ConeField field(sources, slope);
    for (int t = 0; t < 2000; ++t) {
      const double p[3] = {3 * pos(rng), 3 * pos(rng), 3 * pos(rng)};
      const double bound = t % 2 ? 0.25 : HUGE_VAL;
      int32_t which = -1;
      const double v = field.value(p, bound, t % 3 ? -1 : t, &which);
      ASSERT_DOUBLE_EQ(v, brute_force(sources, slope, p, bound)) << "slope " << slope;
      if (which >= 0) {
        const auto& s = field.source(which);
        const double d =
            std::sqrt((p[0] - s.x[0]) * (p[0] - s.x[0]) + (p[1] - s.x[1]) * (p[1] - s.x[1]) +
                      (p[2] - s.x[2]) * (p[2] - s.x[2]));
        ASSERT_DOUBLE_EQ(v, s.h + slope * d);
      } else {
        ASSERT_EQ(v, bound);
      }
    }
  }
}

TEST(ConeField, RejectsEmptyAndBadSources) {
  EXPECT_THROW(ConeField({}, 0.3), Error);
  EXPECT_THROW(ConeField({{{0, 0, 0}, 0.0}}, 0.3), Error);
  EXPECT_THROW(ConeField({{{0, NAN, 0}, 1.0}}, 0.3), Error);
  EXPECT_THROW(ConeField({{{0, 0, 0}, 1.0}}, -1.0), Error);
}

TEST(ConeField, SurfaceSourcesSampleEveryTriangleFinerThanItsNodeSizes) {
  // Two triangles sharing an edge, one long: sizes at nodes are their mean edge lengths.
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 10, 10, 0};
  const int32_t tris[] = {0, 1, 2, 1, 3, 2};
  const auto s = surface_sources(xyz, 4, tris, 2, 0.0, 0.0);
  ASSERT_GT(s.size(), 4u);
  // Every point of each triangle is within the smallest node size of a sample.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 2; ++t) {
    double smallest = HUGE_VAL;
    for (int c = 0; c < 3; ++c)
      for (const auto& q : s)
        if (q.x[0] == xyz[3 * tris[3 * t + c]] && q.x[1] == xyz[3 * tris[3 * t + c] + 1])
          smallest = std::min(smallest, q.h);
    for (int i = 0; i < 500; ++i) {
      double a = u(rng), b = u(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      double p[3];
      for (int k = 0; k < 3; ++k)
        p[k] = a * xyz[3 * tris[3 * t] + k] + b * xyz[3 * tris[3 * t + 1] + k] +
               (1 - a - b) * xyz[3 * tris[3 * t + 2] + k];
      double nearest = HUGE_VAL;
      for (const auto& q : s)
        nearest = std::min(nearest, std::hypot(p[0] - q.x[0], p[1] - q.x[1], p[2] - q.x[2]));
      ASSERT_LE(nearest, smallest);
    }
  }
  // Shared edge sampled once: no two samples coincide.
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j)
      ASSERT_FALSE(s[i].x[0] == s[j].x[0] && s[i].x[1] == s[j].x[1] && s[i].x[2] == s[j].x[2]);
  EXPECT_THROW(surface_sources(xyz, 3, tris, 2, 0.0, 0.0), Error);
}

}  // namespace
}  // namespace tetmesh::sizing
