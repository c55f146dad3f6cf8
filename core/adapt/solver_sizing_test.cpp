#include "adapt/solver_sizing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "adapt/adapt_test_util.hpp"
#include "mesh/mesh_test_util.hpp"

namespace tetmesh::adapt {
namespace {

double linear_h(const double* p) { return 0.2 + 0.05 * p[0] + 0.02 * p[2]; }

TEST(NodalSizing, ReproducesALinearFieldInsideTheMesh) {
  const TetMesh m = adapt_test::tagged_box(4, 0.1);
  std::vector<double> h(m.node_count());
  for (int32_t v = 0; v < m.node_count(); ++v) h[v] = linear_h(m.node(v));
  sizing::SizingParams params;
  params.hgrad = 1.3;  // the field's slope (0.054) is below hgrad - 1: grading changes nothing
  const auto field = nodal_sizing(m, h.data(), params);
  for (double x : {0.0, 0.37, 1.5, 2.9, 4.0})
    for (double z : {0.0, 1.1, 3.3, 4.0}) {
      const double p[3] = {x, 2.0, z};
      EXPECT_NEAR(field->size_at(p), linear_h(p), 2e-6) << x << " " << z;
    }
  // At the nodes too (the boundary ones included).
  for (int32_t v = 0; v < m.node_count(); v += 7)
    EXPECT_NEAR(field->size_at(m.node(v)), h[v], 2e-6);
}

TEST(NodalSizing, GradesAJumpAndClampsToHminHmax) {
  const TetMesh m = adapt_test::tagged_box(4, 0.0);
  std::vector<double> h(m.node_count(), 1.0);
  int32_t centre = -1;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (m.node(v)[0] == 2.0 && m.node(v)[1] == 2.0 && m.node(v)[2] == 2.0) centre = v;
  ASSERT_GE(centre, 0);
  h[centre] = 0.01;
  sizing::SizingParams params;
  params.hmin = 0.25;
  params.hmax = 0.9;
  params.hgrad = 1.2;
  const auto field = nodal_sizing(m, h.data(), params);
  EXPECT_NEAR(field->size_at(m.node(centre)), 0.25, 1e-6);  // clamped up to hmin
  // Graded from the centre: |h(x) - h(c)| <= (g - 1)(|x - c| + sqrt3 dx).
  const double slack = 0.2 * std::sqrt(3.0) * field->voxel_size() + 1e-6;
  const double mid[3] = {2.5, 2.0, 2.0};
  EXPECT_LE(field->size_at(mid), 0.25 + 0.2 * 0.5 + slack);
  const double corner[3] = {0.0, 0.0, 0.0};
  EXPECT_LE(field->size_at(corner), 0.25 + 0.2 * std::sqrt(12.0) + slack);
  EXPECT_LE(field->size_at(corner), 0.9 + 1e-6);
  // Uniform sizes above hmax are clamped down to it.
  std::vector<double> big(m.node_count(), 2.0);
  const auto capped = nodal_sizing(m, big.data(), params);
  EXPECT_NEAR(capped->size_at(mid), 0.9, 1e-6);
  EXPECT_NEAR(capped->size_at(corner), 0.9, 1e-6);
}

TEST(NodalSizing, BadSizesNameTheNode) {
  const TetMesh m = adapt_test::tagged_box(1, 0.0);
  std::vector<double> h(m.node_count(), 1.0);
  h[3] = 0.0;
  EXPECT_NE(message_of([&] { nodal_sizing(m, h.data(), {}); }).find("node 3"), std::string::npos);
  h[3] = NAN;
  EXPECT_EQ(status_of([&] { nodal_sizing(m, h.data(), {}); }), Status::kInvalidArgument);
}

void twice_x(int64_t n, const double* xyz, double* h, void* user_data) {
  ++*static_cast<int*>(user_data);
  for (int64_t i = 0; i < n; ++i) h[i] = 2 * xyz[3 * i];
}

TEST(CallbackSizing, CallsTheFunctionClampsAndRefusesBadValues) {
  int calls = 0;
  sizing::SizingParams params;
  params.hmin = 0.5;
  const CallbackSizing field(twice_x, &calls, params);
  const double xyz[6] = {1, 0, 0, 0.1, 0, 0};
  double h[2];
  field.evaluate(2, xyz, h);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(h[0], 2.0);
  EXPECT_EQ(h[1], 0.5);  // clamped
  const double origin[3] = {0, 0, 0};
  const CallbackSizing unclamped(twice_x, &calls, sizing::SizingParams{});
  EXPECT_NE(message_of([&] { unclamped.size_at(origin); }).find("returned h = 0"),
            std::string::npos);
  EXPECT_EQ(status_of([&] { CallbackSizing(nullptr, nullptr, {}); }), Status::kInvalidArgument);
}

}  // namespace
}  // namespace tetmesh::adapt
