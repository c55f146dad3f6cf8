#include "smoothing/displace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "smoothing/shell_mesh_test_util.hpp"

namespace tetmesh {
namespace {

// The inner body's displacement: a translation t plus a rotation by `angle` about the z axis
// through the centre (3, 3, 3); zero for every other node.
std::vector<double> body_motion(const TetMesh& mesh, const double t[3], double angle) {
  std::vector<double> disp(3 * static_cast<size_t>(mesh.node_count()), 0.0);
  const double c = std::cos(angle), s = std::sin(angle);
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (!mesh.node_fixed(v)) continue;
    const double* p = mesh.node(v);
    const double x = p[0] - 3, y = p[1] - 3;
    double* d = &disp[3 * static_cast<size_t>(v)];
    d[0] = c * x - s * y - x + t[0];
    d[1] = s * x + c * y - y + t[1];
    d[2] = t[2];
  }
  return disp;
}

// Fixed nodes at start + achieved * disp exactly, every other boundary node where it was.
void expect_boundary_followed(const TetMesh& mesh, const std::vector<double>& start,
                              const std::vector<double>& disp, double achieved) {
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (mesh.node_movable(v)) continue;
    for (int k = 0; k < 3; ++k) {
      const size_t i = 3 * static_cast<size_t>(v) + k;
      const double expected = achieved == 1.0 ? start[i] + disp[i] : start[i] + achieved * disp[i];
      ASSERT_EQ(mesh.node(v)[k], expected) << "node " << v;
    }
  }
}

TEST(Displace, ATranslationTheShellCanTakeIsAppliedInFull) {
  TetMesh mesh = shell();
  const double t[3] = {1.2, 1.2, 1.2};
  const std::vector<double> disp = body_motion(mesh, t, 0), start = mesh.coordinates();
  const DisplaceResult r = displace(mesh, disp.data(), {});
  EXPECT_EQ(r.achieved, 1.0);
  EXPECT_EQ(mesh.inverted_count(), 0);
  const MeshCheck c = mesh.check();
  EXPECT_TRUE(c.ok) << c.message;
  expect_boundary_followed(mesh, start, disp, r.achieved);
}

TEST(Displace, ALargeRotationGoesAsFarAsTheMeshCanFollowAndStaysValid) {
  TetMesh mesh = shell();
  const double t[3] = {0, 0, 0};
  const std::vector<double> disp = body_motion(mesh, t, 1.5), start = mesh.coordinates();
  const DisplaceResult r = displace(mesh, disp.data(), {});
  EXPECT_GT(r.achieved, 0.0);
  EXPECT_LT(r.achieved, 1.0);  // the connectivity cannot follow 86 degrees without flips
  EXPECT_GT(r.rejected, 0);
  EXPECT_EQ(mesh.inverted_count(), 0);
  const MeshCheck c = mesh.check();
  EXPECT_TRUE(c.ok) << c.message;
  expect_boundary_followed(mesh, start, disp, r.achieved);
}

TEST(Displace, AFixedNodeMovedThroughTheOuterWallIsAnError) {
  TetMesh mesh = shell();
  const double t[3] = {2.5, 0, 0};  // the body's far side would end at x = 6.5 > 6
  const std::vector<double> disp = body_motion(mesh, t, 0), start = mesh.coordinates();
  std::string message;
  try {
    displace(mesh, disp.data(), {});
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    message = e.what();
  }
  EXPECT_NE(message.find("would move through the boundary triangle"), std::string::npos) << message;
  EXPECT_EQ(mesh.coordinates(), start);  // refused before anything moved
}

}  // namespace
}  // namespace tetmesh
