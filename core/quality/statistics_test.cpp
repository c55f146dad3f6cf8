// Tests of the mesh quality table (nearest-rank percentiles, counts, extremes) and per_tet_wcn.
#include "quality/statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/geometry.hpp"
#include "quality/quality.hpp"

namespace tetmesh::quality {
namespace {

const double kS3 = std::sqrt(3.0);
const double kS2 = std::sqrt(2.0);

// A soup of tets with their own nodes: 4 nodes per added tet.
struct Soup {
  std::vector<double> xyz;
  std::vector<int32_t> tets;

  void add(const double (&p)[4][3]) {
    const int32_t base = static_cast<int32_t>(xyz.size() / 3);
    for (const auto& q : p) xyz.insert(xyz.end(), q, q + 3);
    for (int32_t k = 0; k < 4; ++k) tets.push_back(base + k);
  }
  void add_apex(double x, double y, double z) {
    const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0.5, kS3 / 2, 0}, {x, y, z}};
    add(p);
  }
  void add_dead() { tets.insert(tets.end(), {-1, -1, -1, -1}); }
  int64_t nodes() const { return static_cast<int64_t>(xyz.size() / 3); }
  int64_t slots() const { return static_cast<int64_t>(tets.size() / 4); }
  const double* p(int64_t t, int k) const { return xyz.data() + 3 * tets[4 * t + k]; }
  MeshQuality quality() const { return mesh_quality(xyz.data(), nodes(), tets.data(), slots()); }
};

// Reference: full sort and the nearest-rank formula in floating point, checked by hand.
double NearestRank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const int64_t n = static_cast<int64_t>(v.size());
  const int64_t i = static_cast<int64_t>(std::ceil(q * n - 1e-9)) - 1;
  return v[std::clamp<int64_t>(i, 0, n - 1)];
}

void ExpectDistribution(const Distribution& d, const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  EXPECT_EQ(d.min, s.front());
  EXPECT_EQ(d.max, s.back());
  EXPECT_EQ(d.p20, NearestRank(v, 0.2));
  EXPECT_EQ(d.p40, NearestRank(v, 0.4));
  EXPECT_EQ(d.median, NearestRank(v, 0.5));
  EXPECT_EQ(d.p60, NearestRank(v, 0.6));
  EXPECT_EQ(d.p80, NearestRank(v, 0.8));
}

TEST(QualityStatisticsTest, EmptyInputIsAllZero) {
  const MeshQuality q = mesh_quality(nullptr, 0, nullptr, 0);
  EXPECT_EQ(q.node_count, 0);
  EXPECT_EQ(q.tet_count, 0);
  EXPECT_EQ(q.wcn.min, 0);
  EXPECT_EQ(q.wcn.median, 0);
  EXPECT_EQ(q.wcn.max, 0);
  EXPECT_EQ(q.aspect_ratio.p80, 0);
  EXPECT_EQ(q.min_dihedral_deg, 0);
  EXPECT_EQ(q.max_dihedral_deg, 0);
  EXPECT_EQ(q.max_cost, 0);
  EXPECT_EQ(q.wcn_at_least_2, 0);
  EXPECT_EQ(q.inverted, 0);

  Soup only_dead;
  only_dead.add_dead();
  const MeshQuality d = only_dead.quality();
  EXPECT_EQ(d.tet_count, 0);
  EXPECT_EQ(d.wcn.max, 0);
  EXPECT_EQ(d.max_cost, 0);
}

TEST(QualityStatisticsTest, HandBuiltSetHasKnownPercentiles) {
  Soup s;
  s.add_apex(0.5, kS3 / 6, kS2 / kS3);                  // regular: WCN 1
  s.add_apex(0, 0, kS2 / kS3);                          // WCN 7/6
  s.add_dead();                                         // skipped
  s.add({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});  // WCN sqrt(3/2)
  s.add_apex(0.5, kS3 / 6, kS2 / (4 * kS3));            // WCN 2.0310096
  s.add_apex(-1, 0, kS2 / kS3);                         // WCN 13/6
  s.add({{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}});  // inverted, J = -1
  const MeshQuality q = s.quality();
  EXPECT_EQ(q.node_count, 24);
  EXPECT_EQ(q.tet_count, 6);
  EXPECT_EQ(q.inverted, 1);
  EXPECT_EQ(q.wcn_at_least_2, 3);  // 2.031, 13/6 and the inverted one
  // Sorted WCN: 1, 7/6, 1.2247, 2.0310, 2.1667 (n = 5): ranks ceil(q n) = 1, 2, 3, 3, 4.
  EXPECT_NEAR(q.wcn.min, 1.0, 1e-14);
  EXPECT_NEAR(q.wcn.p20, 1.0, 1e-14);
  EXPECT_NEAR(q.wcn.p40, 7.0 / 6.0, 1e-14);
  EXPECT_NEAR(q.wcn.median, 1.22474487, 5e-9);
  EXPECT_NEAR(q.wcn.p60, 1.22474487, 5e-9);
  EXPECT_NEAR(q.wcn.p80, 2.0310096, 5e-8);
  EXPECT_NEAR(q.wcn.max, 13.0 / 6.0, 1e-14);
  // The inverted tet: 1 - J / l_rms^3 with J = -1, l_rms^2 = 3/2.
  EXPECT_NEAR(q.max_cost, 1 + std::pow(1.5, -1.5), 1e-15);
  EXPECT_EQ(q.max_cost, cost(s.p(6, 0), s.p(6, 1), s.p(6, 2), s.p(6, 3)));

  std::vector<double> ars, angles;
  for (int64_t t = 0; t < s.slots(); ++t) {
    if (t == 2 || t == 6) continue;
    ars.push_back(aspect_ratio(s.p(t, 0), s.p(t, 1), s.p(t, 2), s.p(t, 3)));
    double a[6];
    dihedral_angles(s.p(t, 0), s.p(t, 1), s.p(t, 2), s.p(t, 3), a);
    angles.insert(angles.end(), a, a + 6);
  }
  ExpectDistribution(q.aspect_ratio, ars);
  EXPECT_NEAR(q.aspect_ratio.min, 1.0, 1e-14);
  // Extremes over the valid tets (the inverted one would not count).
  EXPECT_EQ(q.min_dihedral_deg, *std::min_element(angles.begin(), angles.end()));
  EXPECT_EQ(q.max_dihedral_deg, *std::max_element(angles.begin(), angles.end()));
}

TEST(QualityStatisticsTest, AllInvertedHasNoDistribution) {
  Soup s;
  s.add({{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}});
  s.add({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});  // flat: J = 0 counts as inverted
  const MeshQuality q = s.quality();
  EXPECT_EQ(q.tet_count, 2);
  EXPECT_EQ(q.inverted, 2);
  EXPECT_EQ(q.wcn_at_least_2, 2);
  EXPECT_EQ(q.wcn.max, 0);
  EXPECT_EQ(q.aspect_ratio.max, 0);
  EXPECT_EQ(q.min_dihedral_deg, 0);
  EXPECT_EQ(q.max_dihedral_deg, 0);
  EXPECT_GT(q.max_cost, 1.0);
}

// Random soups of every small size and a larger one against a sort-based reference.
TEST(QualityStatisticsTest, MatchesSortReferenceOnRandomSoups) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 19, 20, 21, 99, 100, 101, 2000}) {
    Soup s;
    for (int i = 0; i < n; ++i) {
      double p[4][3];
      for (auto& q : p)
        for (double& x : q) x = u(rng);
      s.add(p);
      if (i % 7 == 3) s.add_dead();
    }
    std::vector<double> wcns, ars, angles;
    int64_t inverted = 0, bad = 0, live = 0;
    double max_cost = -1;
    std::vector<double> per;
    per_tet_wcn(s.xyz.data(), s.tets.data(), s.slots(), per);
    ASSERT_EQ(static_cast<int64_t>(per.size()), s.slots());
    for (int64_t t = 0; t < s.slots(); ++t) {
      if (s.tets[4 * t] < 0) {
        EXPECT_TRUE(std::isnan(per[t]));
        continue;
      }
      ++live;
      const double* p0 = s.p(t, 0);
      const double *p1 = s.p(t, 1), *p2 = s.p(t, 2), *p3 = s.p(t, 3);
      const double w = wcn(p0, p1, p2, p3);
      EXPECT_EQ(per[t], w);
      max_cost = std::max(max_cost, cost(p0, p1, p2, p3));
      if (w >= 2) ++bad;
      if (!(orient3d(p0, p1, p2, p3) > 0)) {
        ++inverted;
        EXPECT_EQ(w, std::numeric_limits<double>::infinity());
        continue;
      }
      wcns.push_back(w);
      ars.push_back(aspect_ratio(p0, p1, p2, p3));
      double a[6];
      dihedral_angles(p0, p1, p2, p3, a);
      angles.insert(angles.end(), a, a + 6);
    }
    const MeshQuality q = s.quality();
    EXPECT_EQ(q.tet_count, live);
    EXPECT_EQ(q.inverted, inverted);
    EXPECT_EQ(q.wcn_at_least_2, bad);
    EXPECT_DOUBLE_EQ(q.max_cost, max_cost);  // ties in WCN may differ by an ulp in cost
    if (wcns.empty()) continue;
    ExpectDistribution(q.wcn, wcns);
    ExpectDistribution(q.aspect_ratio, ars);
    EXPECT_NEAR(q.min_dihedral_deg, *std::min_element(angles.begin(), angles.end()), 1e-9);
    EXPECT_NEAR(q.max_dihedral_deg, *std::max_element(angles.begin(), angles.end()), 1e-9);
  }
}

TEST(QualityStatisticsTest, SharedNodesAndNodeCount) {
  // Two tets sharing the face (0,1,2) of the unit base, apexes above and below.
  const double xyz[] = {0,       0,         0,   1,       0,          0, 0.5, kS3 / 2, 0, 0.5,
                        kS3 / 6, kS2 / kS3, 0.5, kS3 / 6, -kS2 / kS3, 9, 9,   9};  // node 5 unused
  const int32_t tets[] = {0, 1, 2, 3, 1, 0, 2, 4};
  const MeshQuality q = mesh_quality(xyz, 6, tets, 2);
  EXPECT_EQ(q.node_count, 6);
  EXPECT_EQ(q.tet_count, 2);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_NEAR(q.wcn.max, 1.0, 1e-14);
  EXPECT_NEAR(q.min_dihedral_deg, 70.528779, 5e-7);
  EXPECT_NEAR(q.max_dihedral_deg, 70.528779, 5e-7);
  EXPECT_NEAR(q.max_cost, 0.0, 1e-14);
}

// Two threads scan the two halves of a large mesh; every figure must be the one scan's, bit
// for bit, including which tet's angles are reported when cosines tie across the halves.
TEST(QualityStatisticsTest, TwoThreadsGiveTheOneThreadTableBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Soup s;
  for (int i = 0; i < 30000; ++i) {
    if (i == 20000) {
      s.add_apex(0.5, kS3 / 6, kS2 / kS3);  // a regular tet in each half: tied extremes
    } else if (i == 5000) {
      s.add_apex(0.5, kS3 / 6, kS2 / kS3);
    } else {
      double p[4][3];
      for (auto& q : p)
        for (double& x : q) x = u(rng);
      s.add(p);
    }
    if (i % 11 == 4) s.add_dead();
  }
  const MeshQuality one = s.quality();
  const MeshQuality two = mesh_quality(s.xyz.data(), s.nodes(), s.tets.data(), s.slots(), 2);
  ASSERT_GT(one.inverted, 0);
  EXPECT_EQ(two.tet_count, one.tet_count);
  EXPECT_EQ(two.inverted, one.inverted);
  EXPECT_EQ(two.wcn_at_least_2, one.wcn_at_least_2);
  EXPECT_EQ(two.max_cost, one.max_cost);
  EXPECT_EQ(two.min_dihedral_deg, one.min_dihedral_deg);
  EXPECT_EQ(two.max_dihedral_deg, one.max_dihedral_deg);
  const Distribution* a[2] = {&one.wcn, &one.aspect_ratio};
  const Distribution* b[2] = {&two.wcn, &two.aspect_ratio};
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(b[i]->min, a[i]->min);
    EXPECT_EQ(b[i]->p20, a[i]->p20);
    EXPECT_EQ(b[i]->p40, a[i]->p40);
    EXPECT_EQ(b[i]->median, a[i]->median);
    EXPECT_EQ(b[i]->p60, a[i]->p60);
    EXPECT_EQ(b[i]->p80, a[i]->p80);
    EXPECT_EQ(b[i]->max, a[i]->max);
  }
}

}  // namespace
}  // namespace tetmesh::quality
