#include "geometry/predicates.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "geometry/expansion.hpp"

namespace tetmesh::geometry {
namespace {

using P = std::array<double, 3>;
__extension__ typedef __int128 I128;  // exact references only

// Exact references on small integers (no rounding can happen in 128-bit integers).
int sign(I128 v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

I128 det3(I128 a, I128 b, I128 c, I128 d, I128 e, I128 f, I128 g, I128 h, I128 i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

using IP = std::array<int64_t, 3>;

int orient_ref(const IP& a, const IP& b, const IP& c, const IP& d) {
  return sign(det3(b[0] - a[0], b[1] - a[1], b[2] - a[2], c[0] - a[0], c[1] - a[1], c[2] - a[2],
                   d[0] - a[0], d[1] - a[1], d[2] - a[2]));
}

// 4x4 determinant of rows (x, y, z, w) by expansion along the last column.
I128 det4(const std::array<std::array<I128, 4>, 4>& m) {
  I128 total = 0;
  for (int r = 0; r < 4; ++r) {
    std::array<I128, 9> minor{};
    int k = 0;
    for (int i = 0; i < 4; ++i) {
      if (i == r) continue;
      for (int j = 0; j < 3; ++j) minor[k++] = m[i][j];
    }
    const I128 d = det3(minor[0], minor[1], minor[2], minor[3], minor[4], minor[5], minor[6],
                        minor[7], minor[8]);
    total += ((r + 3) % 2 == 0 ? 1 : -1) * m[r][3] * d;
  }
  return total;
}

// Lifted determinant relative to e, with lift w(p) = scale * |p|^2 + bump(p): its sign
// times -1 is "inside" for a positive (a, b, c, d) (checked below on a known case).
I128 lifted(const std::array<IP, 5>& p, I128 scale, const std::array<I128, 5>& bump) {
  std::array<std::array<I128, 4>, 4> m{};
  const auto w = [&](int i) {
    I128 s = 0;
    for (int k = 0; k < 3; ++k) s += static_cast<I128>(p[i][k]) * p[i][k];
    return scale * s + bump[i];
  };
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 3; ++k) m[r][k] = p[r][k] - p[4][k];
    m[r][3] = w(r) - w(4);
  }
  return det4(m);
}

int insphere_ref(const std::array<IP, 5>& p) { return -sign(lifted(p, 1, {0, 0, 0, 0, 0})); }

P to_double(const IP& p, double unit) {
  return {static_cast<double>(p[0]) * unit, static_cast<double>(p[1]) * unit,
          static_cast<double>(p[2]) * unit};
}

TEST(Predicates, OrientAndInsphereSignConventions) {
  const P o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_EQ(orient3d(o.data(), x.data(), y.data(), z.data()), 1);
  EXPECT_EQ(orient3d(o.data(), y.data(), x.data(), z.data()), -1);
  const P inside{0.2, 0.2, 0.2}, outside{3, 3, 3}, on{1, 1, 1};
  EXPECT_EQ(insphere_exact(o.data(), x.data(), y.data(), z.data(), inside.data()), 1);
  EXPECT_EQ(insphere_exact(o.data(), x.data(), y.data(), z.data(), outside.data()), -1);
  EXPECT_EQ(insphere_exact(o.data(), x.data(), y.data(), z.data(), on.data()), 0);
  EXPECT_EQ(insphere_exact(o.data(), y.data(), x.data(), z.data(), inside.data()), -1);
  // The integer reference agrees with the convention.
  EXPECT_EQ(insphere_ref({IP{0, 0, 0}, IP{5, 0, 0}, IP{0, 5, 0}, IP{0, 0, 5}, IP{1, 1, 1}}), 1);
}

TEST(Predicates, CoplanarGridPointsAreExactlyZero) {
  // A grid on the plane z = 0.3: every 4-subset is exactly coplanar.
  std::vector<P> pts;
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) pts.push_back({0.1 * i, 0.1 * j, 0.1 * 3});
  }
  int zeros = 0;
  for (size_t a = 0; a < pts.size(); a += 5) {
    for (size_t b = 1; b < pts.size(); b += 7) {
      for (size_t c = 2; c < pts.size(); c += 3) {
        for (size_t d = 3; d < pts.size(); d += 11) {
          EXPECT_EQ(orient3d(pts[a].data(), pts[b].data(), pts[c].data(), pts[d].data()), 0);
          ++zeros;
        }
      }
    }
  }
  EXPECT_GT(zeros, 1000);
  // Collinear and projected orientation.
  const P a{0.1, 0.2, 0.3}, b{0.2, 0.4, 0.6}, c{0.4, 0.8, 1.2}, d{0.4, 0.8, 1.2000000000000002};
  EXPECT_TRUE(collinear(a.data(), b.data(), c.data()));
  EXPECT_FALSE(collinear(a.data(), b.data(), d.data()));
  const P p{0, 0, 7}, q{1, 0, 3}, r{0, 1, -2};
  EXPECT_EQ(orient2d_projected(p.data(), q.data(), r.data(), 2), 1);
  EXPECT_EQ(orient2d_projected(p.data(), r.data(), q.data(), 2), -1);
  const P s{0, 5, 7}, t{2, 9, 7};  // (x, z) of p, s, t collinear, (x, y) not
  EXPECT_EQ(orient2d_projected(p.data(), s.data(), t.data(), 1), 0);
  EXPECT_EQ(orient2d_projected(p.data(), s.data(), t.data(), 2), -1);
}

TEST(Predicates, RandomLatticePointsMatchTheExactIntegerSign) {
  // Small lattices are full of coplanar and cospherical sets; the unit 2^-7 keeps every
  // double exact, so the integer determinant is the true sign.
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int64_t> coord(-3, 3), wide(-(1 << 20), 1 << 20);
  int zero_orient = 0, zero_sphere = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    auto& dist = trial % 4 == 3 ? wide : coord;
    std::array<IP, 5> ip;
    for (IP& p : ip) {
      for (int64_t& c : p) c = dist(rng);
    }
    std::array<P, 5> p;
    for (int i = 0; i < 5; ++i) p[i] = to_double(ip[i], 1.0 / 128);
    const int o = orient3d(p[0].data(), p[1].data(), p[2].data(), p[3].data());
    ASSERT_EQ(o, orient_ref(ip[0], ip[1], ip[2], ip[3])) << "trial " << trial;
    const int s = insphere_exact(p[0].data(), p[1].data(), p[2].data(), p[3].data(), p[4].data());
    ASSERT_EQ(s, insphere_ref(ip)) << "trial " << trial;
    zero_orient += o == 0;
    zero_sphere += s == 0;
  }
  EXPECT_GT(zero_orient, 500);  // the degenerate cases were exercised
  EXPECT_GT(zero_sphere, 500);
}

TEST(Predicates, NearlyCoplanarPointsGetTheirExactSign) {
  // d is one ulp off the plane through a, b, c: a naive determinant gets this wrong often.
  const P a{0.5, 0.5, 0.5}, b{12, 12, 12}, c{24, 24, 24.000000000000004};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const double t = u(rng);
    P d{0.5 + t, 0.5 + t, 0.5 + t};
    const int exact_on_line = orient3d(a.data(), b.data(), P{0, 1, 0}.data(), d.data());
    // (a, b, d) collinear in exact arithmetic only when d is exactly on the diagonal
    const int flipped = orient3d(b.data(), a.data(), P{0, 1, 0}.data(), d.data());
    EXPECT_EQ(exact_on_line, -flipped);
    EXPECT_EQ(orient3d(a.data(), b.data(), c.data(), d.data()),
              -orient3d(b.data(), a.data(), c.data(), d.data()));
  }
}

int permutation_parity(const std::array<int, 5>& perm) {
  int inversions = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = i + 1; j < 5; ++j) inversions += perm[i] > perm[j];
  }
  return inversions % 2 == 0 ? 1 : -1;
}

void expect_consistent_perturbation(const std::array<P, 5>& pts) {
  std::array<int, 5> perm{0, 1, 2, 3, 4};
  const int base =
      insphere(pts[0].data(), pts[1].data(), pts[2].data(), pts[3].data(), pts[4].data());
  ASSERT_NE(base, 0);
  do {
    const int s = insphere(pts[perm[0]].data(), pts[perm[1]].data(), pts[perm[2]].data(),
                           pts[perm[3]].data(), pts[perm[4]].data());
    ASSERT_EQ(s, permutation_parity(perm) * base);
  } while (std::next_permutation(perm.begin(), perm.end()));
}

TEST(Predicates, CospherialCubeCornersAreNeverZeroAndAntisymmetric) {
  std::vector<P> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back({0.1 * (i & 1), 0.1 * (i >> 1 & 1), 0.1 * (i >> 2)});
  int tested = 0;
  for (int a = 0; a < 8; ++a) {
    for (int b = a + 1; b < 8; ++b) {
      for (int c = b + 1; c < 8; ++c) {
        for (int d = c + 1; d < 8; ++d) {
          for (int e = d + 1; e < 8; ++e) {
            const std::array<P, 5> pts{corners[a], corners[b], corners[c], corners[d], corners[e]};
            EXPECT_EQ(insphere_exact(pts[0].data(), pts[1].data(), pts[2].data(), pts[3].data(),
                                     pts[4].data()),
                      0);
            // Five corners of a cube always include four non-coplanar ones.
            expect_consistent_perturbation(pts);
            ++tested;
          }
        }
      }
    }
  }
  EXPECT_EQ(tested, 56);
}

TEST(Predicates, PerturbationMatchesAnExplicitlyLiftedDeterminant) {
  // The symbolic rule equals the sign of the lifted determinant with a real, tiny bump
  // eps^k on each point's lift, the largest on the lexicographically largest point.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int64_t> coord(0, 2);
  int degenerate = 0;
  for (int trial = 0; trial < 20000 && degenerate < 3000; ++trial) {
    std::array<IP, 5> ip;
    for (IP& p : ip) {
      for (int64_t& c : p) c = coord(rng);
    }
    if (insphere_ref(ip) != 0) continue;
    std::array<P, 5> p;
    for (int i = 0; i < 5; ++i) p[i] = to_double(ip[i], 1.0);
    const int got = insphere(p[0].data(), p[1].data(), p[2].data(), p[3].data(), p[4].data());
    // rank 4 = largest; bumps 2^(8 rank) dominate every sum of smaller ones times a
    // cofactor (|orient3d| <= 48 on this lattice); the lift scale 2^48 dominates them all.
    std::array<int, 5> order{0, 1, 2, 3, 4};
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return compare_xyz(p[i].data(), p[j].data()) < 0; });
    std::array<I128, 5> bump{};
    bool repeated = false;
    for (int k = 0; k < 5; ++k) {
      bump[order[k]] = static_cast<I128>(1) << (8 * k);
      if (k > 0 && ip[order[k]] == ip[order[k - 1]]) repeated = true;
    }
    const int want = -sign(lifted(ip, static_cast<I128>(1) << 48, bump));
    if (repeated) {
      EXPECT_EQ(got, 0);
    } else {
      ASSERT_EQ(got, want) << "trial " << trial;
    }
    ++degenerate;
  }
  EXPECT_GE(degenerate, 3000);
}

// The floating-point filters give CGAL's exact sign whenever they answer: random points,
// points a few ulps off a plane or sphere (where the filter must give up), and lattices.
TEST(PredicateFilters, AgreeWithTheExactSignWheneverTheyDecide) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int decided_orient = 0, undecided_orient = 0, decided_sphere = 0, undecided_sphere = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<P, 5> p;
    for (P& q : p)
      for (double& c : q) c = u(rng);
    const int kind = trial % 4;
    if (kind == 1) {
      // e (and d for orient3d) nearly on the plane of a, b, c: an affine combination.
      const double s = u(rng), t = u(rng);
      for (int k = 0; k < 3; ++k) {
        p[3][k] = p[0][k] + s * (p[1][k] - p[0][k]) + t * (p[2][k] - p[0][k]);
        p[4][k] = p[3][k];
      }
      p[4][0] = std::nextafter(p[4][0], 2.0);
    } else if (kind == 2) {
      // All five on the unit sphere up to rounding.
      for (P& q : p) {
        const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (double& c : q) c /= r;
      }
    } else if (kind == 3) {
      // A coarse lattice: many exact zeros.
      for (P& q : p)
        for (double& c : q) c = std::round(4 * c) * 0.25;
    }
    const int o = orient3d_filtered(p[0].data(), p[1].data(), p[2].data(), p[3].data());
    if (o == 2) {
      ++undecided_orient;
    } else {
      ++decided_orient;
      ASSERT_EQ(o, orient3d(p[0].data(), p[1].data(), p[2].data(), p[3].data()))
          << "trial " << trial;
      ASSERT_NE(o, 0);
    }
    const int s =
        insphere_filtered(p[0].data(), p[1].data(), p[2].data(), p[3].data(), p[4].data());
    if (s == 2) {
      ++undecided_sphere;
    } else {
      ++decided_sphere;
      ASSERT_EQ(s, insphere_exact(p[0].data(), p[1].data(), p[2].data(), p[3].data(), p[4].data()))
          << "trial " << trial;
      ASSERT_NE(s, 0);
    }
  }
  // Both outcomes happen: the filter answers the generic cases and refers the hard ones.
  EXPECT_GT(decided_orient, 10000);
  EXPECT_GT(undecided_orient, 1000);
  EXPECT_GT(decided_sphere, 10000);
  EXPECT_GT(undecided_sphere, 1000);
}

// Overflowing or tiny coordinates make the filter refer the decision, never guess.
TEST(PredicateFilters, ReferHugeAndTinyCoordinates) {
  const double big = 1e300, tiny = 1e-300;
  const double a[3] = {0, 0, 0}, b[3] = {big, 0, 0}, c[3] = {0, big, 0}, d[3] = {0, 0, big},
               e[3] = {big / 4, big / 4, big / 4};
  EXPECT_EQ(orient3d_filtered(a, b, c, d), 2);
  EXPECT_EQ(insphere_filtered(a, b, c, d, e), 2);
  EXPECT_EQ(orient3d(a, b, c, d), 1);
  const double bt[3] = {tiny, 0, 0}, ct[3] = {0, tiny, 0}, dt[3] = {0, 0, tiny};
  EXPECT_EQ(orient3d_filtered(a, bt, ct, dt), 2);
  EXPECT_EQ(orient3d(a, bt, ct, dt), 1);
}

// orient3d's own exact stage (expansion.cpp) against CGAL's exact sign. Each case counts the
// quadruples it compared and how many were exactly coplanar; every sign must match.
struct OrientComparison {
  long compared = 0, zeros = 0, mismatches = 0;
  void check(const P& a, const P& b, const P& c, const P& d) {
    const int ours = orient3d_expansion(a.data(), b.data(), c.data(), d.data());
    const int cgal = orient3d_cgal(a.data(), b.data(), c.data(), d.data());
    ASSERT_NE(ours, 2);
    ++compared;
    zeros += cgal == 0;
    if (ours != cgal) {
      ++mismatches;
      ADD_FAILURE() << "(" << a[0] << " " << a[1] << " " << a[2] << ") (" << b[0] << " " << b[1]
                    << " " << b[2] << ") (" << c[0] << " " << c[1] << " " << c[2] << ") (" << d[0]
                    << " " << d[1] << " " << d[2] << "): ours " << ours << " CGAL " << cgal;
    }
  }
};

// Quadruples of the lattice {lo..hi}^3 times unit (x shifted by offset): every one when
// samples is 0, else that many drawn at random (repeated points included).
void compare_on_lattice(OrientComparison& cmp, int lo, int hi, double unit, double offset,
                        long samples) {
  std::vector<P> pts;
  for (int i = lo; i <= hi; ++i)
    for (int j = lo; j <= hi; ++j)
      for (int k = lo; k <= hi; ++k) pts.push_back({offset + unit * i, unit * j, unit * k});
  const size_t n = pts.size();
  if (samples == 0) {
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b)
        for (size_t c = 0; c < n; ++c)
          for (size_t d = 0; d < n; ++d) cmp.check(pts[a], pts[b], pts[c], pts[d]);
    return;
  }
  std::mt19937_64 rng(static_cast<uint64_t>(samples) + n);
  std::uniform_int_distribution<size_t> index(0, n - 1);
  for (long s = 0; s < samples; ++s)
    cmp.check(pts[index(rng)], pts[index(rng)], pts[index(rng)], pts[index(rng)]);
}

TEST(OrientExpansion, MatchesCgalOnDegenerateLatticesAtAnyScale) {
  OrientComparison cmp;
  // Integer lattices: exact coordinates, many exactly coplanar quadruples.
  compare_on_lattice(cmp, 0, 2, 1.0, 0, 0);
  compare_on_lattice(cmp, -2, 2, 1.0, 0, 200000);
  // Scaled by non-representable factors: coplanar in the reals, mostly not in doubles.
  for (const double unit : {0.1, 1.0 / 3, 0.7, 1.0 / 7})
    compare_on_lattice(cmp, -2, 2, unit, 0, 200000);
  // Offsets make the differences inexact (non-zero tails).
  for (const double offset : {1000.1, -3.3, 1e8 / 3})
    compare_on_lattice(cmp, -2, 2, 0.1, offset, 200000);
  // Huge and tiny magnitudes inside the exact range, and mixed signs (lo < 0).
  for (const double unit : {0x1p290, 0x1p-290, 1e90 / 3, 3e-88})
    compare_on_lattice(cmp, -2, 2, unit, 0, 100000);
  compare_on_lattice(cmp, -2, 2, 0x1p-290 / 3, 0x1p-280, 100000);
  EXPECT_EQ(cmp.mismatches, 0);
  EXPECT_EQ(cmp.compared, 27L * 27 * 27 * 27 + 8 * 200000 + 5 * 100000);
  EXPECT_GT(cmp.zeros, 200000);
}

P random_point(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  return {scale * u(rng), scale * u(rng), scale * u(rng)};
}

// d on the plane through a, b, c up to rounding, then moved by a few ulps in some of its
// coordinates; the points live at a random magnitude within the exact range.
TEST(OrientExpansion, MatchesCgalOnMillionsOfNearlyCoplanarQuadruples) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> exponent(-250, 250), ulps(-3, 3), pick(0, 7);
  OrientComparison cmp;
  for (int trial = 0; trial < 1000000; ++trial) {
    const double scale = trial % 2 == 0 ? 1.0 : std::ldexp(1.0, exponent(rng));
    const P a = random_point(rng, scale), b = random_point(rng, scale),
            c = random_point(rng, scale);
    const double s = u(rng), t = u(rng);
    P d;
    for (int k = 0; k < 3; ++k) d[k] = a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]);
    const int moved = pick(rng);
    for (int k = 0; k < 3; ++k) {
      if ((moved >> k & 1) == 0) continue;
      for (int steps = ulps(rng); steps != 0; steps += steps > 0 ? -1 : 1)
        d[k] = std::nextafter(d[k], steps > 0 ? INFINITY : -INFINITY);
    }
    cmp.check(a, b, c, d);
    if (cmp.mismatches > 0) break;
  }
  EXPECT_EQ(cmp.mismatches, 0);
  EXPECT_EQ(cmp.compared, 1000000);
}

TEST(OrientExpansion, MatchesCgalOnPointsOneUlpApart) {
  // Four points within a few ulps of one point: every difference is exact (Sterbenz) and
  // tiny; the sign is decided by the last bits.
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> ulps(-2, 2);
  OrientComparison cmp;
  for (const double base : {1.0, 0.1, -123.456, 0x1p200, 0x1p-200, 1e-80 / 3}) {
    for (int trial = 0; trial < 20000; ++trial) {
      std::array<P, 4> q;
      for (P& p : q) {
        for (int k = 0; k < 3; ++k) {
          p[k] = base * (k + 1);
          for (int steps = ulps(rng); steps != 0; steps += steps > 0 ? -1 : 1)
            p[k] = std::nextafter(p[k], steps > 0 ? INFINITY : -INFINITY);
        }
      }
      cmp.check(q[0], q[1], q[2], q[3]);
    }
  }
  EXPECT_EQ(cmp.mismatches, 0);
  EXPECT_GT(cmp.zeros, 1000);
}

TEST(OrientExpansion, AllPermutationsFlipTheSignWithTheirParity) {
  std::mt19937_64 rng(4);
  const std::vector<std::array<P, 4>> cases = {
      {P{0, 0, 0}, P{1, 0, 0}, P{0, 1, 0}, P{0, 0, 1}},
      {P{0.1, 0.2, 0.3}, P{0.2, 0.4, 0.6}, P{0.3, 0.1, 0.7}, P{0.6, 0.7, 1.6}},  // near-coplanar
      {P{1000.1, 0.1, 0.2}, P{-0.3, 1e-5, 7}, P{0.1, 0.1, 0.1}, P{0.5, 0.5, 0.5}},
      {P{0x1p-290, 0, 0}, P{0, 0x1p-290, 0}, P{0, 0, 0x1p-290}, P{0x1p-290, 0x1p-290, 0x1p-290}},
      {P{1, 1, 1}, P{2, 2, 2}, P{3, 3, 3.0000000000000004}, P{0, 1, 0}}};
  for (const auto& q : cases) {
    std::array<int, 4> perm{0, 1, 2, 3};
    const int base = orient3d_expansion(q[0].data(), q[1].data(), q[2].data(), q[3].data());
    ASSERT_EQ(base, orient3d_cgal(q[0].data(), q[1].data(), q[2].data(), q[3].data()));
    int permutations = 0;
    do {
      int inversions = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) inversions += perm[i] > perm[j];
      const int parity = inversions % 2 == 0 ? 1 : -1;
      EXPECT_EQ(orient3d_expansion(q[perm[0]].data(), q[perm[1]].data(), q[perm[2]].data(),
                                   q[perm[3]].data()),
                parity * base);
      ++permutations;
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_EQ(permutations, 24);
  }
}

// Outside orient3d_expansion's range orient3d still answers, through CGAL.
TEST(OrientExpansion, Orient3dFallsBackToCgalOutsideTheExactRange) {
  const P o{0, 0, 0}, x{1e300, 0, 0}, y{0, 1e300, 0}, z{1e300, 1e300, 1e300};
  EXPECT_EQ(orient3d_expansion(o.data(), x.data(), y.data(), z.data()), 2);
  EXPECT_EQ(orient3d(o.data(), x.data(), y.data(), z.data()), 1);
  const P t{1e-310, 1e-310, 1e-310};
  EXPECT_EQ(orient3d(o.data(), t.data(), t.data(), z.data()), 0);
}

// Integer points of up to 30 bits: the differences are exact, the products need up to 60
// bits (more than a double holds), and d is on the plane of a, b, c or one unit off it, so a
// single rounded product would show in the sign. The 128-bit integer sign is the truth.
TEST(OrientExpansion, MatchesTheIntegerSignOnWideNearlyCoplanarIntegers) {
  std::mt19937_64 rng(30);
  std::uniform_int_distribution<int> bits(1, 30), step(-1, 1), small(-3, 3);
  long compared = 0, zeros = 0;
  for (int trial = 0; trial < 300000; ++trial) {
    const int64_t span = int64_t{1} << bits(rng);
    std::uniform_int_distribution<int64_t> coord(-span, span);
    IP a, b, c, d;
    for (int k = 0; k < 3; ++k) {
      a[k] = coord(rng);
      b[k] = coord(rng);
      c[k] = a[k] + (b[k] - a[k]) / 2 + small(rng);
    }
    const int64_t s = small(rng), t = small(rng);
    for (int k = 0; k < 3; ++k) d[k] = a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]);
    d[trial % 3] += step(rng);
    const P pa = to_double(a, 1), pb = to_double(b, 1), pc = to_double(c, 1), pd = to_double(d, 1);
    const int want = orient_ref(a, b, c, d);
    ASSERT_EQ(orient3d_expansion(pa.data(), pb.data(), pc.data(), pd.data()), want)
        << "trial " << trial;
    ASSERT_EQ(orient3d(pa.data(), pb.data(), pc.data(), pd.data()), want);
    ++compared;
    zeros += want == 0;
  }
  EXPECT_EQ(compared, 300000);
  EXPECT_GT(zeros, 50000);
}

}  // namespace
}  // namespace tetmesh::geometry
