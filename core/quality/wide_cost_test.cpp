// The four-lane cost and gradient kernels against quality::cost() and cost_gradient_at(), bit
// for bit (memcmp of the doubles), on
// ordinary, nearly flat, inverted, degenerate, huge, tiny and NaN tets, alone and mixed in
// one call; the AVX2 path is run where the CPU has it, the scalar one always.
#include "quality/wide_cost.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "quality/quality.hpp"

namespace tetmesh::quality {
namespace {

using Tet = std::array<std::array<double, 3>, 4>;

Tet random_tet(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  Tet t;
  for (auto& p : t)
    for (double& x : p) x = scale * u(rng);
  return t;
}

// A tet whose apex lies within `height` of the base's plane, on either side.
Tet nearly_flat_tet(std::mt19937_64& rng, double height) {
  Tet t = random_tet(rng, 1);
  t[3][2] = t[0][2] + (t[1][2] - t[0][2]) * 0.25 + (t[2][2] - t[0][2]) * 0.5 + height;
  return t;
}

// The tets of `cases` four at a time (the last group padded with the first tets), through
// `kernel`, each cost compared with cost() of that tet bit for bit.
void expect_same_costs(FourCostsFn kernel, const std::vector<Tet>& cases) {
  ASSERT_FALSE(cases.empty());
  for (size_t first = 0; first < cases.size(); first += 4) {
    const double* points[16];
    const Tet* tets[4];
    for (size_t k = 0; k < 4; ++k) {
      tets[k] = &cases[(first + k) % cases.size()];
      for (size_t i = 0; i < 4; ++i) points[4 * k + i] = (*tets[k])[i].data();
    }
    double costs[4];
    kernel(points, costs);
    for (size_t k = 0; k < 4; ++k) {
      const Tet& t = *tets[k];
      const double expected = cost(t[0].data(), t[1].data(), t[2].data(), t[3].data());
      EXPECT_EQ(std::memcmp(&costs[k], &expected, sizeof expected), 0)
          << "tet " << (first + k) % cases.size() << ": " << costs[k] << " vs " << expected;
    }
  }
}

// The same for the gradient kernel, at every point of each tet in turn (lane k asks for point
// (first / 4 + k + round) % 4, so the lanes of one call ask for different points).
void expect_same_gradients(FourGradientsFn kernel, const std::vector<Tet>& cases) {
  ASSERT_FALSE(cases.empty());
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (int round = 0; round < 4; ++round)
    for (size_t first = 0; first < cases.size(); first += 4) {
      const double* points[16];
      const Tet* tets[4];
      int nodes[4];
      for (size_t k = 0; k < 4; ++k) {
        tets[k] = &cases[(first + k) % cases.size()];
        nodes[k] = static_cast<int>((first / 4 + k + static_cast<size_t>(round)) % 4);
        for (size_t i = 0; i < 4; ++i) points[4 * k + i] = (*tets[k])[i].data();
      }
      double costs[4], gradients[12], inradii[4];
      kernel(points, nodes, costs, gradients, inradii);
      for (size_t k = 0; k < 4; ++k) {
        const Tet& t = *tets[k];
        double gradient[3], inradius;
        const double c = cost_gradient_at(t[0].data(), t[1].data(), t[2].data(), t[3].data(),
                                          nodes[k], gradient, inradius);
        const size_t tet = (first + k) % cases.size();
        EXPECT_TRUE(same(costs[k], c)) << "tet " << tet << ": " << costs[k] << " vs " << c;
        EXPECT_TRUE(same(inradii[k], inradius)) << "tet " << tet;
        for (int i = 0; i < 3; ++i)
          EXPECT_TRUE(same(gradients[3 * k + i], gradient[i]))
              << "tet " << tet << " point " << nodes[k] << ": " << gradients[3 * k + i] << " vs "
              << gradient[i];
      }
    }
}

// Every kind of tet the smoother can meet, and groups mixing the rare ones with ordinary ones.
std::vector<Tet> all_cases() {
  std::mt19937_64 rng(20261218);
  std::vector<Tet> cases;
  for (int i = 0; i < 400; ++i) cases.push_back(random_tet(rng, 1));  // about half inverted
  for (double h : {1e-3, 1e-8, 1e-14, 1e-300, 0.0, -1e-14, -1e-8})
    for (int i = 0; i < 8; ++i) cases.push_back(nearly_flat_tet(rng, h));
  // Degenerate: coincident points, all four coincident, collinear.
  const Tet coincident = {{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  const Tet all_same = {{{0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}}};
  const Tet collinear = {{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}};
  for (const Tet& t : {coincident, all_same, collinear}) cases.push_back(t);
  // Far from unit size (the scaled path), and near the edges of the unscaled range.
  for (double s : {1e150, 1e-120, 1e300, 1e-300, 0x1p140, 0x1p-140, 0x1p147, 0x1p-146})
    for (int i = 0; i < 6; ++i) cases.push_back(random_tet(rng, s));
  // Mixed: a huge, a tiny and two ordinary tets in one call, in every lane position.
  for (int i = 0; i < 6; ++i) {
    cases.push_back(random_tet(rng, 1e150));
    cases.push_back(random_tet(rng, 1));
    cases.push_back(random_tet(rng, 1e-120));
    cases.push_back(random_tet(rng, 1));
    cases.push_back(random_tet(rng, 1));
  }
  // NaN and infinite coordinates, each between ordinary tets.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf})
    for (int point = 0; point < 4; ++point) {
      Tet t = random_tet(rng, 1);
      t[point][point % 3] = bad;
      cases.push_back(t);
      cases.push_back(random_tet(rng, 1));
      cases.push_back(random_tet(rng, 1));
    }
  return cases;
}

TEST(WideCost, ScalarPathMatchesCostBitForBit) {
  expect_same_costs(&four_costs_scalar, all_cases());
}

TEST(WideCost, Avx2PathMatchesCostBitForBit) {
  const FourCostsFn wide = four_costs_avx2();
  if (!wide) GTEST_SKIP() << "no AVX2 on this CPU";
  expect_same_costs(wide, all_cases());
}

TEST(WideCost, ScalarGradientsMatchCostGradientAtBitForBit) {
  expect_same_gradients(&four_gradients_scalar, all_cases());
}

TEST(WideCost, Avx2GradientsMatchCostGradientAtBitForBit) {
  const FourGradientsFn wide = four_gradients_avx2();
  if (!wide) GTEST_SKIP() << "no AVX2 on this CPU";
  expect_same_gradients(wide, all_cases());
}

TEST(WideCost, KernelIsTheAvx2OneWhereAvailable) {
  const FourCostsFn wide = four_costs_avx2();
  EXPECT_EQ(four_costs_kernel(), wide ? wide : &four_costs_scalar);
}

}  // namespace
}  // namespace tetmesh::quality
