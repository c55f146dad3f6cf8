#include "geometry/expansion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace tetmesh::geometry {
namespace {

__extension__ typedef __int128 I128;  // exact references only

// The exact value of an expansion whose components are integers (all below 2^120 here).
I128 value(const std::vector<double>& e) {
  I128 total = 0;
  for (const double c : e) total += static_cast<I128>(c);
  return total;
}

// Components in increasing magnitude, none zero, and nonoverlapping: each component's
// magnitude is below the lowest set bit of the next one.
void expect_well_formed(const std::vector<double>& e) {
  for (const double c : e) ASSERT_NE(c, 0);
  for (size_t i = 0; i + 1 < e.size(); ++i) {
    int exponent = 0;
    double mantissa = std::frexp(e[i + 1], &exponent);
    // Lowest set bit of e[i+1]: strip the significand's trailing zero bits.
    double lowest = std::ldexp(1.0, exponent - 53);
    while (std::fmod(std::fabs(e[i + 1]), 2 * lowest) == 0) lowest *= 2;
    (void)mantissa;
    ASSERT_LT(std::fabs(e[i]), lowest) << "components " << i << ", " << i + 1;
  }
}

std::vector<double> from_products(std::mt19937_64& rng, int terms) {
  // An expansion made by exact sums of products of random 26-bit integers times 2^k.
  std::uniform_int_distribution<int64_t> mant(-(1 << 26), 1 << 26);
  std::uniform_int_distribution<int> shift(0, 40);
  std::vector<double> e;
  for (int t = 0; t < terms; ++t) {
    const double x = std::ldexp(static_cast<double>(mant(rng)), shift(rng));
    std::vector<double> single{x};
    if (x == 0) continue;
    std::vector<double> h(e.size() + 1);
    h.resize(expansion::sum(static_cast<int>(e.size()), e.data(), 1, single.data(), h.data()));
    e = h;
  }
  return e;
}

TEST(Expansion, SumScaleAndProductAreExactAndWellFormed) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int64_t> mant(-(1 << 20), 1 << 20);
  std::uniform_int_distribution<int> shift(0, 30);
  for (int trial = 0; trial < 20000; ++trial) {
    const std::vector<double> e = from_products(rng, 1 + trial % 5);
    const std::vector<double> f = from_products(rng, 1 + trial % 3);
    expect_well_formed(e);
    std::vector<double> s(e.size() + f.size());
    s.resize(expansion::sum(static_cast<int>(e.size()), e.data(), static_cast<int>(f.size()),
                            f.data(), s.data()));
    expect_well_formed(s);
    ASSERT_EQ(value(s), value(e) + value(f));
    const double b = std::ldexp(static_cast<double>(mant(rng)), shift(rng));
    std::vector<double> sc(2 * e.size());
    sc.resize(expansion::scale(static_cast<int>(e.size()), e.data(), b, sc.data()));
    expect_well_formed(sc);
    ASSERT_EQ(value(sc), value(e) * static_cast<I128>(b));
    // Keep the product below 2^127: e and f below 2^68 and 2^58 here.
    if (std::fabs(e.empty() ? 0 : e.back()) < 0x1p68 &&
        std::fabs(f.empty() ? 0 : f.back()) < 0x1p58) {
      std::vector<double> p(2 * e.size() * f.size() + 1), scratch(4 * e.size() * f.size() + 1);
      p.resize(expansion::product(static_cast<int>(e.size()), e.data(), static_cast<int>(f.size()),
                                  f.data(), p.data(), scratch.data()));
      expect_well_formed(p);
      ASSERT_EQ(value(p), value(e) * value(f));
      ASSERT_EQ(expansion::sign(static_cast<int>(p.size()), p.data()),
                (value(p) > 0) - (value(p) < 0));
    }
  }
}

TEST(Expansion, TwoSumAndTwoDiffAreErrorFree) {
  // Mixed magnitudes: the rounding error of fl(a +- b) must be recovered exactly.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int64_t> mant(-(int64_t{1} << 52), int64_t{1} << 52);
  std::uniform_int_distribution<int> shift(0, 60);
  for (int trial = 0; trial < 100000; ++trial) {
    const double a = std::ldexp(static_cast<double>(mant(rng)), shift(rng));
    const double b = std::ldexp(static_cast<double>(mant(rng)), shift(rng));
    double x, y;
    expansion::two_sum(a, b, x, y);
    ASSERT_EQ(static_cast<I128>(x) + static_cast<I128>(y),
              static_cast<I128>(a) + static_cast<I128>(b));
    ASSERT_EQ(x, a + b);
    expansion::two_diff(a, b, x, y);
    ASSERT_EQ(static_cast<I128>(x) + static_cast<I128>(y),
              static_cast<I128>(a) - static_cast<I128>(b));
    ASSERT_EQ(x, a - b);
  }
}

// Outside the exact range (not finite, too large, or non-zero and too small) the caller is
// told to use another method; zero coordinates are inside.
TEST(Expansion, Orient3dReferesCoordinatesOutsideTheExactRange) {
  const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  EXPECT_EQ(orient3d_expansion(o, x, y, z), 1);
  EXPECT_EQ(orient3d_expansion(o, y, x, z), -1);
  EXPECT_EQ(orient3d_expansion(o, x, y, o), 0);
  const double bad[] = {INFINITY, -INFINITY, NAN, 0x1p301, -0x1p301, 0x1p-301, -1e-300};
  for (const double v : bad) {
    const double p[3] = {0.5, v, 0.25};
    EXPECT_EQ(orient3d_expansion(p, x, y, z), 2) << v;
    EXPECT_EQ(orient3d_expansion(o, x, y, p), 2) << v;
  }
  const double edge[3] = {kExactMax, -kExactMin, 0};
  EXPECT_NE(orient3d_expansion(edge, x, y, z), 2);
}

}  // namespace
}  // namespace tetmesh::geometry
