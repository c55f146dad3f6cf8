// Displacement to the limit (see displace.hpp).
#include "smoothing/displace.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "quality/quality.hpp"
#include "quality/tet_costs.hpp"
#include "smoothing/untangle.hpp"

namespace tetmesh {
namespace {

bool moves(const double* disp, int32_t v) {
  const double* d = disp + 3 * static_cast<size_t>(v);
  return d[0] != 0 || d[1] != 0 || d[2] != 0;
}

// Whether the closed segment (p, q) meets triangle (a, b, c), exactly (q may touch it).
bool segment_meets_triangle(const double* p, const double* q, const double* a, const double* b,
                            const double* c) {
  const int op = geometry::orient3d(a, b, c, p), oq = geometry::orient3d(a, b, c, q);
  if (op == oq && op != 0) return false;  // both strictly on one side
  if (op == 0 && oq == 0) return false;   // coplanar: a slide along the wall, not a crossing
  const int s1 = geometry::orient3d(p, q, a, b), s2 = geometry::orient3d(p, q, b, c),
            s3 = geometry::orient3d(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

// The still boundary triangles against the paths of the moving boundary and fixed nodes.
void check_paths(const TetMesh& mesh, const double* disp, int base) {
  std::vector<int32_t> tris, tags;
  mesh.boundary_faces(tris, tags);
  std::vector<int32_t> still;
  for (size_t t = 0; t < tris.size() / 3; ++t)
    if (!moves(disp, tris[3 * t]) && !moves(disp, tris[3 * t + 1]) && !moves(disp, tris[3 * t + 2]))
      still.insert(still.end(), &tris[3 * t], &tris[3 * t] + 3);
  if (still.empty()) return;
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (mesh.node_movable(v) || !moves(disp, v)) continue;
    const double* p = mesh.node(v);
    const double* d = disp + 3 * static_cast<size_t>(v);
    const double q[3] = {p[0] + d[0], p[1] + d[1], p[2] + d[2]};
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = std::min(p[k], q[k]), hi[k] = std::max(p[k], q[k]);
    for (size_t t = 0; t < still.size() / 3; ++t) {
      const int32_t* n = &still[3 * t];
      if (n[0] == v || n[1] == v || n[2] == v) continue;
      bool apart = false;
      for (int k = 0; k < 3 && !apart; ++k) {
        const double a = mesh.node(n[0])[k], b = mesh.node(n[1])[k], c = mesh.node(n[2])[k];
        apart = std::max({a, b, c}) < lo[k] || std::min({a, b, c}) > hi[k];
      }
      if (apart) continue;
      if (segment_meets_triangle(p, q, mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2])))
        fail(Status::kInvalidArgument,
             "disp: node " + std::to_string(v + base) +
                 " (fixed or on the boundary) would move through the boundary triangle (" +
                 std::to_string(n[0] + base) + ", " + std::to_string(n[1] + base) + ", " +
                 std::to_string(n[2] + base) + "), which does not move");
    }
  }
}

}  // namespace

DisplaceResult displace(TetMesh& mesh, const double* disp, const DisplaceOptions& options,
                        int message_base) {
  check_paths(mesh, disp, message_base);
  DisplaceResult result;
  const size_t n = 3 * static_cast<size_t>(mesh.node_count());
  const std::vector<double> start = mesh.coordinates();
  std::vector<double> accepted = start, trial(n);
  std::vector<int32_t> free_nodes, touched;
  for (int32_t v = 0; v < mesh.node_count(); ++v)
    if (mesh.node_movable(v)) free_nodes.push_back(v);
  double step = 1.0;
  for (int attempt = 0; attempt < options.max_steps && result.achieved < 1.0; ++attempt) {
    step = std::min(step, 1.0 - result.achieved);
    if (step < options.min_fraction) break;
    for (size_t i = 0; i < n; ++i) trial[i] = accepted[i] + step * disp[i];
    // The boundary and fixed nodes exactly at start + fraction * disp, without drift.
    const double fraction = result.achieved + step;
    for (int32_t v = 0; v < mesh.node_count(); ++v)
      if (!mesh.node_movable(v))
        for (int k = 0; k < 3; ++k) {
          const size_t i = 3 * static_cast<size_t>(v) + k;
          trial[i] = fraction == 1.0 ? start[i] + disp[i] : start[i] + fraction * disp[i];
        }
    mesh.set_coordinates(trial.data());
    if (untangle(mesh).final_inverted > 0) {
      mesh.set_coordinates(accepted.data());
      step *= 0.5;
      ++result.rejected;
      continue;
    }
    result.achieved = fraction;
    ++result.steps;
    TetCosts costs;
    costs.cost_fn = quality::cost;
    costs.refresh_all(mesh);
    Smoother smoother(mesh, costs, options.smoothing);
    touched.clear();
    smoother.run(free_nodes, touched);
    accepted = mesh.coordinates();
    step *= 2;  // try the rest, or a larger step, next
  }
  mesh.set_coordinates(accepted.data());
  return result;
}

}  // namespace tetmesh
