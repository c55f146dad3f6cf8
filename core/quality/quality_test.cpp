// Tests of the tetrahedron quality measures against the values printed in seed section 2.1.3,
// the closed forms of eqs. 2.20 and 2.21, invariances, and the dual-number gradient oracle.
#include "quality/quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "common/geometry.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/dual.hpp"
#include "quality/kernels.hpp"

namespace tetmesh::quality {
namespace {

const double kS3 = std::sqrt(3.0);
const double kS2 = std::sqrt(2.0);
const double kInf = std::numeric_limits<double>::infinity();
const double kDeg = 180 / std::acos(-1.0);

struct Tet {
  double p[4][3];
};

double Wcn(const Tet& t) { return wcn(t.p[0], t.p[1], t.p[2], t.p[3]); }
double Cost(const Tet& t) { return cost(t.p[0], t.p[1], t.p[2], t.p[3]); }
double CostSeed(const Tet& t) { return cost_seed(t.p[0], t.p[1], t.p[2], t.p[3]); }
double J(const Tet& t) { return orient3d(t.p[0], t.p[1], t.p[2], t.p[3]); }
double Grad(const Tet& t, double g[12]) { return cost_gradient(t.p[0], t.p[1], t.p[2], t.p[3], g); }
double GradDual(const Tet& t, double g[12]) {
  return cost_gradient_dual(t.p[0], t.p[1], t.p[2], t.p[3], g);
}
double Ar(const Tet& t) { return aspect_ratio(t.p[0], t.p[1], t.p[2], t.p[3]); }
double Ri(const Tet& t) { return inscribed_radius(t.p[0], t.p[1], t.p[2], t.p[3]); }
std::array<double, 6> Angles(const Tet& t) {
  std::array<double, 6> a;
  dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3], a.data());
  return a;
}

Tet RightAngle() { return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }
// Seed figure 2.3: the unit equilateral base with the apex anywhere.
Tet Apex(double x, double y, double z) {
  return {{{0, 0, 0}, {1, 0, 0}, {0.5, kS3 / 2, 0}, {x, y, z}}};
}
Tet Regular() { return Apex(0.5, kS3 / 6, kS2 / kS3); }

Tet RandomTet(std::mt19937_64& rng, double lo = -1, double hi = 1) {
  std::uniform_real_distribution<double> u(lo, hi);
  Tet t;
  for (auto& p : t.p)
    for (double& x : p) x = u(rng);
  return t;
}

// A random tet with J > 0 and WCN below max_wcn (swap two vertices when inverted).
Tet RandomValidTet(std::mt19937_64& rng, double max_wcn = 1e3) {
  for (;;) {
    Tet t = RandomTet(rng);
    if (J(t) < 0) std::swap(t.p[0], t.p[1]);
    if (J(t) > 0 && Wcn(t) < max_wcn) return t;
  }
}

// A random tet with J clearly negative (away from the kink at J = 0).
Tet RandomInvertedTet(std::mt19937_64& rng) {
  for (;;) {
    Tet t = RandomTet(rng);
    if (J(t) > 0) std::swap(t.p[0], t.p[1]);
    if (J(t) < -1e-3) return t;
  }
}

double MaxAbs(const double* g, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(g[i]));
  return m;
}

TEST(QualityTest, RightAngleTetMatchesSeed) {
  const Tet t = RightAngle();
  EXPECT_NEAR(Wcn(t), 1.22474487, 5e-9);
  EXPECT_NEAR(Cost(t), 0.18350342, 5e-9);
  EXPECT_NEAR(CostSeed(t), 0.18350342, 5e-9);
  // Exact values: WCN = sqrt(3/2), c = 1 - sqrt(2/3).
  EXPECT_NEAR(Wcn(t), std::sqrt(1.5), 1e-15);
  EXPECT_NEAR(Cost(t), 1 - std::sqrt(2.0 / 3.0), 1e-15);
  double g[12];
  EXPECT_EQ(Grad(t, g), Cost(t));
}

TEST(QualityTest, EquilateralTetIsOptimal) {
  const Tet t = Regular();
  EXPECT_NEAR(Wcn(t), 1.0, 1e-14);
  EXPECT_NEAR(Cost(t), 0.0, 1e-14);
  EXPECT_NEAR(CostSeed(t), 0.0, 1e-14);
  double g[12];
  EXPECT_NEAR(Grad(t, g), 0.0, 1e-14);
  EXPECT_LT(MaxAbs(g, 12), 1e-14);  // the minimum: zero gradient
}

struct SeedCase {
  double x, y, z;  // apex over the equilateral base
  double wcn, wcn_tol, cost, cost_tol;
};

TEST(QualityTest, Figure23ApexValuesMatchSeed) {
  const SeedCase cases[] = {
      {0, 0, kS2 / kS3, 1.1666667, 5e-8, 0.1429, 5e-5},                // (a)
      {-1, 0, kS2 / kS3, 2.167, 5e-4, 0.5385, 5e-5},                   // (b)
      {0.5, kS3 / 6, kS2 / (2 * kS3), 1.225, 5e-4, 0.1835, 5e-5},      // (c)
      {0.5, kS3 / 6, kS2 / (4 * kS3), 2.0310096, 5e-8, 0.5076, 5e-5},  // (d)
      {0.5, kS3 / 6, 4 * kS2 / kS3, 2.031, 5e-4, 0.5076, 5e-5},        // (f)
  };
  for (const SeedCase& c : cases) {
    const Tet t = Apex(c.x, c.y, c.z);
    EXPECT_NEAR(Wcn(t), c.wcn, c.wcn_tol) << c.x << " " << c.y << " " << c.z;
    EXPECT_NEAR(Cost(t), c.cost, c.cost_tol) << c.x << " " << c.y << " " << c.z;
    EXPECT_EQ(CostSeed(t), Cost(t));
  }
  // (a) and (b) are exactly 7/6 and 13/6.
  EXPECT_NEAR(Wcn(Apex(0, 0, kS2 / kS3)), 7.0 / 6.0, 1e-14);
  EXPECT_NEAR(Wcn(Apex(-1, 0, kS2 / kS3)), 13.0 / 6.0, 1e-14);
}

TEST(QualityTest, ClosedFormEquation220) {
  std::mt19937_64 rng(220);
  std::uniform_real_distribution<double> u(0.05, 2.0);
  for (int i = 0; i < 200; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const double closed = 1 / (18 * z) *
                          std::sqrt(10 - 6 * x + 6 * x * x - 2 * y * kS3 + 6 * y * y + 6 * z * z) *
                          std::sqrt(-3 * y * kS3 + 9 * x * x + 9 * y * y + 18 * z * z - 9 * x + 9);
    EXPECT_NEAR(Wcn(Apex(x, y, z)), closed, 1e-12 * closed);
  }
}

TEST(QualityTest, ClosedFormEquation221) {
  std::mt19937_64 rng(221);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double x2 = u(rng), y2 = u(rng), z2 = u(rng), x3 = u(rng), y3 = u(rng), z3 = u(rng);
    const double den = y2 * z3 - y3 * z2;
    if (den < 1e-2) continue;  // J = den > 0 required
    const double rho1 = 6 * x2 * x2 - 4 * x2 * x3 + 6 * x3 * x3 + 6 * y2 * y2 - 4 * y2 * y3 +
                        6 * y3 * y3 + 6 * z2 * z2 - 4 * z2 * z3 + 6 * z3 * z3 - 4 * x2 - 4 * x3 + 6;
    const double rho2 = x2 * x2 * y3 * y3 + x2 * x2 * z3 * z3 - 2 * x2 * x3 * y2 * y3 -
                        2 * x2 * x3 * z2 * z3 + x3 * x3 * y2 * y2 + x3 * x3 * z2 * z2 +
                        y2 * y2 * z3 * z3 - 2 * y2 * y3 * z2 * z3 + y3 * y3 * z2 * z2 +
                        x2 * y2 * y3 - x2 * y3 * y3 + x2 * z2 * z3 - x2 * z3 * z3 - x3 * y2 * y2 +
                        x3 * y2 * y3 - x3 * z2 * z2 + x3 * z2 * z3 + y2 * y2 - y2 * y3 + y3 * y3 +
                        z2 * z2 - z2 * z3 + z3 * z3;
    const double closed = std::sqrt(rho1 * rho2) / (6 * den);
    const Tet t = {{{0, 0, 0}, {1, 0, 0}, {x2, y2, z2}, {x3, y3, z3}}};
    EXPECT_NEAR(Wcn(t), closed, 1e-11 * closed);
  }
}

// f = ||A W^-1||^2 is half the sum of squared edges and ||adj(A W^-1)||^2 is 4 sum of squared
// face areas, so WCN = sqrt(E sum area^2) / (18 V): a vertex-symmetric form.
TEST(QualityTest, ClosedFormFromEdgesAndFaceAreas) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Tet t = RandomValidTet(rng);
    double e = 0, a2 = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const Vec3 d = load(t.p[a]) - load(t.p[b]);
        e += dot(d, d);
      }
    const int faces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    for (const auto& f : faces) {
      const Vec3 n = cross(load(t.p[f[1]]) - load(t.p[f[0]]), load(t.p[f[2]]) - load(t.p[f[0]]));
      a2 += dot(n, n) / 4;
    }
    const double closed = std::sqrt(e * a2) / (18 * J(t) / 6);
    EXPECT_NEAR(Wcn(t), closed, 1e-10 * closed);
  }
}

// A rotation matrix from a random unit quaternion.
void RandomRotation(std::mt19937_64& rng, double r[3][3]) {
  std::normal_distribution<double> n;
  double w = n(rng), x = n(rng), y = n(rng), z = n(rng);
  const double s = 1 / std::sqrt(w * w + x * x + y * y + z * z);
  w *= s, x *= s, y *= s, z *= s;
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  std::copy(&m[0][0], &m[0][0] + 9, &r[0][0]);
}

void Apply(const double r[3][3], const double* v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
}

TEST(QualityTest, InvariantUnderRotationScaleTranslation) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> shift(-100, 100), log_scale(-6, 6);
  for (int i = 0; i < 300; ++i) {
    const Tet t = RandomValidTet(rng);
    double r[3][3];
    RandomRotation(rng, r);
    const double s = std::exp(log_scale(rng));
    const double d[3] = {shift(rng), shift(rng), shift(rng)};
    Tet u;
    for (int k = 0; k < 4; ++k) {
      Apply(r, t.p[k], u.p[k]);
      for (int c = 0; c < 3; ++c) u.p[k][c] = s * u.p[k][c] + d[c];
    }
    const double w = Wcn(t);
    EXPECT_NEAR(Wcn(u), w, 1e-9 * w);  // translation by 100 costs a few digits
    EXPECT_NEAR(Cost(u), Cost(t), 1e-9);
    EXPECT_NEAR(Ar(u), Ar(t), 1e-9 * Ar(t));
    // The gradient rotates with the tet and scales as 1/s.
    double g[12], h[12];
    Grad(t, g);
    Grad(u, h);
    for (int k = 0; k < 4; ++k) {
      double rg[3];
      Apply(r, g + 3 * k, rg);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(h[3 * k + c] * s, rg[c], 1e-7 * MaxAbs(g, 12));
    }
  }
}

TEST(QualityTest, InvariantUnderEvenPermutations) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 100; ++i) {
    const Tet t = RandomValidTet(rng);
    const double w = Wcn(t);
    std::array<int, 4> perm = {0, 1, 2, 3};
    int even = 0;
    do {
      int inversions = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) inversions += perm[a] > perm[b];
      Tet u;
      for (int k = 0; k < 4; ++k) std::copy(t.p[perm[k]], t.p[perm[k]] + 3, u.p[k]);
      if (inversions % 2 == 0) {
        ++even;
        EXPECT_NEAR(Wcn(u), w, 1e-12 * w);
        EXPECT_NEAR(Ar(u), Ar(t), 1e-12 * Ar(t));
        double g[12], h[12];
        Grad(t, g);
        Grad(u, h);  // the gradient permutes with the points
        for (int k = 0; k < 4; ++k)
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(h[3 * k + c], g[3 * perm[k] + c], 1e-10 * MaxAbs(g, 12));
      } else {
        EXPECT_EQ(Wcn(u), kInf);  // odd permutations invert the tet
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_EQ(even, 12);
  }
}

TEST(QualityTest, InvertedAndFlatTets) {
  Tet t = RightAngle();
  std::swap(t.p[1], t.p[2]);  // J = -1
  ASSERT_EQ(J(t), -1.0);
  EXPECT_EQ(Wcn(t), kInf);
  EXPECT_GE(Cost(t), 1.0);
  EXPECT_EQ(CostSeed(t), 1.0 - J(t));
  EXPECT_EQ(CostSeed(t), 2.0);
  // l_rms^2 = (3 + 3 * 2) / 6 = 3/2.
  EXPECT_NEAR(Cost(t), 1 + 1 / std::pow(1.5, 1.5), 1e-15);
  EXPECT_EQ(Ar(t), kInf);

  std::mt19937_64 rng(13);
  for (int i = 0; i < 100; ++i) {
    const Tet u = RandomInvertedTet(rng);
    EXPECT_EQ(Wcn(u), kInf);
    EXPECT_GT(Cost(u), 1.0);
    EXPECT_EQ(CostSeed(u), 1.0 - J(u));
    double g[12];
    EXPECT_EQ(Grad(u, g), Cost(u));
  }

  const Tet flat = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}};
  EXPECT_EQ(Wcn(flat), kInf);
  EXPECT_EQ(Cost(flat), 1.0);
  EXPECT_EQ(CostSeed(flat), 1.0);
  EXPECT_EQ(Ri(flat), 0.0);

  const Tet point = {{{2, 2, 2}, {2, 2, 2}, {2, 2, 2}, {2, 2, 2}}};
  double g[12];
  EXPECT_EQ(Cost(point), 1.0);
  EXPECT_EQ(Grad(point, g), 1.0);
  EXPECT_EQ(MaxAbs(g, 12), 0.0);
  EXPECT_EQ(Ri(point), 0.0);
}

TEST(QualityTest, CostIsScaleFreeAndSeedCostIsNot) {
  Tet t = RightAngle();
  std::swap(t.p[1], t.p[2]);
  const double c = Cost(t), cs = CostSeed(t);
  for (auto& p : t.p)
    for (double& x : p) x *= 10;
  EXPECT_NEAR(Cost(t), c, 1e-14);
  EXPECT_EQ(CostSeed(t), 1.0 - J(t));
  EXPECT_GT(CostSeed(t), cs);
}

// cost() takes the unscaled edges unless f is near overflow or underflow, where it scales
// them by a power of two: both ways must give the same bits, including across the switch
// (f near 2^-290 and 2^296, i.e. edges near 2^-145 and 2^148) and far beyond it.
TEST(QualityTest, CostIsBitIdenticalAtEveryPowerOfTwoScale) {
  const double base[4][3] = {{0.1, -0.2, 0.05}, {1.3, 0.1, -0.2}, {0.4, 1.1, 0.3}, {0.2, 0.3, 0.9}};
  const double* b[4] = {base[0], base[1], base[2], base[3]};
  const double c0 = quality::cost(b[0], b[1], b[2], b[3]);
  double g0[12];
  const double r0 = quality::inscribed_radius(b[0], b[1], b[2], b[3]);
  quality::cost_gradient(b[0], b[1], b[2], b[3], g0);
  for (int k = -200; k <= 200; ++k) {
    double p[4][3];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) p[i][j] = std::ldexp(base[i][j], k);
    EXPECT_EQ(quality::cost(p[0], p[1], p[2], p[3]), c0) << "scale 2^" << k;
    double g[12], radius = -1;
    EXPECT_EQ(quality::cost_gradient(p[0], p[1], p[2], p[3], g, radius), c0) << "scale 2^" << k;
    EXPECT_EQ(radius, quality::inscribed_radius(p[0], p[1], p[2], p[3])) << "scale 2^" << k;
    EXPECT_EQ(radius, std::ldexp(r0, k)) << "scale 2^" << k;
    for (int i = 0; i < 12; ++i) EXPECT_EQ(g[i], std::ldexp(g0[i], -k)) << "scale 2^" << k;
  }
}

// The smoother's trials evaluate cost_inline in place of a call to cost(): it must give cost's
// bits on valid, inverted, flat and coincident tets and at scales that take the scaled path.
TEST(QualityTest, InlineCostIsCostBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int inverted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    double p[4][3];
    const int scale = trial % 5 == 0 ? (trial % 2 ? 170 : -160) : 0;
    for (auto& q : p)
      for (double& x : q) x = std::ldexp(u(rng), scale);
    if (trial % 97 == 0) std::copy(p[1], p[1] + 3, p[2]);  // a repeated point: flat
    if (trial % 89 == 0)
      for (auto& q : p) std::fill(q, q + 3, 0.25);  // all coincident
    const double c = quality::cost(p[0], p[1], p[2], p[3]);
    const double inlined = detail::cost_inline(p[0], p[1], p[2], p[3]);
    EXPECT_EQ(std::memcmp(&c, &inlined, sizeof c), 0) << "trial " << trial;
    inverted += c >= 1;
  }
  EXPECT_GT(inverted, 100);  // random points: about half the tets are inverted
}

// The smoother takes one point's gradient: it must be cost_gradient's, bit for bit, on valid,
// inverted and flat tets and at scales that take the scaled path.
TEST(QualityTest, OnePointGradientIsTheFullGradientsPart) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    double p[4][3];
    for (auto& q : p)
      for (double& x : q) x = u(rng);
    if (trial % 50 == 0) p[3][0] = p[2][0], p[3][1] = p[2][1], p[3][2] = p[2][2];  // flat
    const int k = trial % 3 == 0 ? 0 : trial % 3 == 1 ? 160 : -170;
    for (auto& q : p)
      for (double& x : q) x = std::ldexp(x, k);
    double full[12], r_full = -1;
    const double c = quality::cost_gradient(p[0], p[1], p[2], p[3], full, r_full);
    for (int node = 0; node < 4; ++node) {
      double part[3], r_part = -1;
      EXPECT_EQ(quality::cost_gradient_at(p[0], p[1], p[2], p[3], node, part, r_part), c);
      EXPECT_EQ(r_part, r_full);
      for (int j = 0; j < 3; ++j)
        EXPECT_EQ(part[j], full[3 * node + j]) << "trial " << trial << " node " << node;
    }
  }
}

void ExpectGradientsAgree(const Tet& t, double rel_tol) {
  double g[12], d[12];
  const double c = Grad(t, g);
  const double cd = GradDual(t, d);
  EXPECT_EQ(c, Cost(t));  // bit-identical to cost(): the optimizer compares the two
  EXPECT_NEAR(c, cd, 1e-13 * std::max(1.0, std::fabs(cd)));
  const double scale = MaxAbs(d, 12);
  // Relative to the largest component (absolute near zero, e.g. at the optimum).
  const double tol = rel_tol * scale + 1e-14;
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(g[i], d[i], tol) << "component " << i;
  // The cost is invariant under translation: the gradient sums to zero per coordinate.
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(g[k] + g[3 + k] + g[6 + k] + g[9 + k], 0.0, 1e-12 * scale + 1e-14);
}

TEST(QualityTest, AnalyticGradientMatchesDualOracleOnValidTets) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < 2000; ++i) ExpectGradientsAgree(RandomValidTet(rng), 1e-10);
  for (const Tet& t : {RightAngle(), Regular(), Apex(0, 0, kS2 / kS3), Apex(-1, 0, kS2 / kS3),
                       Apex(0.5, kS3 / 6, kS2 / (4 * kS3)), Apex(0.5, kS3 / 6, 4 * kS2 / kS3)})
    ExpectGradientsAgree(t, 1e-12);
}

TEST(QualityTest, AnalyticGradientMatchesDualOracleOnInvertedTets) {
  std::mt19937_64 rng(22);
  for (int i = 0; i < 1000; ++i) ExpectGradientsAgree(RandomInvertedTet(rng), 1e-10);
  Tet flat = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}};  // J = 0: inverted branch
  ExpectGradientsAgree(flat, 1e-12);
}

TEST(QualityTest, DualGradientMatchesCentralDifferences) {
  std::mt19937_64 rng(23);
  const double h = 1e-5;
  for (int i = 0; i < 400; ++i) {
    const Tet t = i % 2 ? RandomValidTet(rng, 20) : RandomInvertedTet(rng);
    double d[12];
    GradDual(t, d);
    for (int k = 0; k < 12; ++k) {
      Tet plus = t, minus = t;
      plus.p[k / 3][k % 3] += h;
      minus.p[k / 3][k % 3] -= h;
      const double fd = (Cost(plus) - Cost(minus)) / (2 * h);
      EXPECT_NEAR(d[k], fd, 1e-6 * std::max(1.0, std::fabs(fd))) << "tet " << i << " coord " << k;
    }
  }
}

TEST(QualityTest, NegativeGradientImprovesCost) {
  std::mt19937_64 rng(24);
  for (int i = 0; i < 200; ++i) {
    Tet t = i % 2 ? RandomValidTet(rng) : RandomInvertedTet(rng);
    double g[12];
    const double c = Grad(t, g);
    const double step = 1e-6 / std::max(1.0, MaxAbs(g, 12));
    for (int k = 0; k < 12; ++k) t.p[k / 3][k % 3] -= step * g[k];
    EXPECT_LT(Cost(t), c);
  }
}

TEST(QualityTest, DualNumberArithmetic) {
  using D = Dual<2>;
  const D x = D::variable(3.0, 0), y = D::variable(4.0, 1);
  const D r = sqrt(x * x + y * y);  // d/dx = x/r, d/dy = y/r
  EXPECT_DOUBLE_EQ(r.v, 5.0);
  EXPECT_DOUBLE_EQ(r.d[0], 0.6);
  EXPECT_DOUBLE_EQ(r.d[1], 0.8);
  const D q = (1.0 - x / y) * 2.0 + 1.0 / x - y;  // d/dx = -2/y - 1/x^2, d/dy = 2x/y^2 - 1
  EXPECT_DOUBLE_EQ(q.v, 0.5 + 1.0 / 3.0 - 4.0);
  EXPECT_DOUBLE_EQ(q.d[0], -0.5 - 1.0 / 9.0);
  EXPECT_DOUBLE_EQ(q.d[1], 6.0 / 16.0 - 1.0);
}

TEST(QualityTest, AspectRatio) {
  EXPECT_NEAR(Ar(Regular()), 1.0, 1e-14);
  // Right-angle tet: r_c = sqrt(3)/2, r_i = 1/(3 + sqrt(3)).
  EXPECT_NEAR(Ar(RightAngle()), (kS3 / 2) * (3 + kS3) / 3, 1e-14);
  EXPECT_NEAR(Ar(RightAngle()), (1 + kS3) / 2, 1e-14);
  // Against the circumcenter solved from |c - p_i| = |c - p0| (Cramer) on random tets.
  std::mt19937_64 rng(31);
  for (int i = 0; i < 200; ++i) {
    const Tet t = RandomValidTet(rng, 50);
    const Vec3 a1 = load(t.p[1]) - load(t.p[0]), a2 = load(t.p[2]) - load(t.p[0]),
               a3 = load(t.p[3]) - load(t.p[0]);
    // Rows a_i . c = |a_i|^2 / 2.
    const double b1 = dot(a1, a1) / 2, b2 = dot(a2, a2) / 2, b3 = dot(a3, a3) / 2;
    const double det = dot(a1, cross(a2, a3));
    const Vec3 c = (1 / det) * (b1 * cross(a2, a3) + b2 * cross(a3, a1) + b3 * cross(a1, a2));
    for (int k = 1; k < 4; ++k) {  // it is equidistant
      const Vec3 ck = c - (load(t.p[k]) - load(t.p[0]));
      EXPECT_NEAR(norm(ck), norm(c), 1e-9 * norm(c));
    }
    EXPECT_NEAR(Ar(t), norm(c) / (3 * Ri(t)), 1e-10 * Ar(t));
    EXPECT_GE(Ar(t), 1 - 1e-12);
  }
}

TEST(QualityTest, InscribedRadius) {
  EXPECT_NEAR(Ri(Regular()), 1 / (2 * std::sqrt(6.0)), 1e-15);
  EXPECT_NEAR(Ri(RightAngle()), 1 / (3 + kS3), 1e-15);
  Tet t = RightAngle();
  std::swap(t.p[1], t.p[2]);
  EXPECT_NEAR(Ri(t), 1 / (3 + kS3), 1e-15);  // orientation does not matter
}

TEST(QualityTest, DihedralAngles) {
  const double regular = std::acos(1.0 / 3.0) * kDeg;
  EXPECT_NEAR(regular, 70.528779, 5e-7);
  for (double a : Angles(Regular())) EXPECT_NEAR(a, 70.528779, 5e-7);

  const auto r = Angles(RightAngle());  // edges (0,1),(0,2),(0,3),(1,2),(1,3),(2,3)
  for (int e = 0; e < 3; ++e) EXPECT_NEAR(r[e], 90.0, 1e-12);
  for (int e = 3; e < 6; ++e) EXPECT_NEAR(r[e], 54.7356103, 5e-8);  // acos(1/sqrt(3))

  // Figure 2.3d: the base-to-side angles are 35.26 degrees (edges (0,1),(0,2),(1,2)).
  const auto d = Angles(Apex(0.5, kS3 / 6, kS2 / (4 * kS3)));
  for (int e : {0, 1, 3}) EXPECT_NEAR(d[e], 35.26, 5e-3);
  // (The seed's 140.8 degrees of figure 2.3b is the face angle at p0 between edges 01 and 03,
  // acos(-sqrt(3/5)), not a dihedral angle.)

  // Mirror images (odd permutations) have the same angles; flat tets have 0 or 180.
  Tet m = RightAngle();
  std::swap(m.p[2], m.p[3]);  // edge (0,1) stays, edges (1,2) <-> (1,3)
  const auto mr = Angles(m);
  EXPECT_NEAR(mr[0], 90.0, 1e-12);
  EXPECT_NEAR(mr[3], r[4], 1e-12);
  const auto f = Angles({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}});
  for (double a : f) EXPECT_TRUE(std::fabs(a) < 1e-12 || std::fabs(a - 180) < 1e-12) << a;

  // Against acos of the outward face normals on random tets.
  std::mt19937_64 rng(41);
  const int opp[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};  // faces at each edge
  for (int i = 0; i < 200; ++i) {
    const Tet t = RandomValidTet(rng, 20);
    Vec3 n[4];
    for (int k = 0; k < 4; ++k) {  // outward normal of the face opposite k
      const double* q[3];
      for (int j = 0, c = 0; j < 4; ++j)
        if (j != k) q[c++] = t.p[j];
      n[k] = cross(load(q[1]) - load(q[0]), load(q[2]) - load(q[0]));
      if (dot(n[k], load(t.p[k]) - load(q[0])) > 0) n[k] = -1.0 * n[k];
      n[k] = (1 / norm(n[k])) * n[k];
    }
    const auto a = Angles(t);
    double sum = 0;
    for (int e = 0; e < 6; ++e) {
      EXPECT_NEAR(a[e], std::acos(-dot(n[opp[e][0]], n[opp[e][1]])) * kDeg, 1e-8);
      sum += a[e];
    }
    EXPECT_GT(sum, 360.0);  // a tet's dihedral angles sum to between 2 pi and 3 pi
    EXPECT_LT(sum, 540.0);
  }
}

TEST(QualityTest, LiveTetsWorstFirstSortsByWcnAndSkipsSlotsOutsideTheMesh) {
  // Two tets on the triangle (0, 1, 2): a regular-ish one above it, a flatter one below.
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0.5, 0.9, 0, 0.5, 0.3, 0.8, 0.5, 0.3, -0.1};
  TetMesh mesh = TetMesh::from_arrays(xyz, {0, 1, 2, 3, 0, 2, 1, 4}, {0, 0});
  const double w0 = tet_wcn(mesh, 0), w1 = tet_wcn(mesh, 1);
  ASSERT_LT(w0, w1);
  const auto order = live_tets_worst_first(mesh, {0, -1, 1, 2, 7});
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(order[0].second, 1);
  EXPECT_EQ(order[0].first, w1);
  EXPECT_EQ(order[1].second, 0);
  EXPECT_EQ(order[1].first, w0);
}

}  // namespace
}  // namespace tetmesh::quality
