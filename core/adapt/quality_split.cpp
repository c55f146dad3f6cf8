#include "adapt/quality_split.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "adapt/edge_split.hpp"
#include "common/geometry.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

namespace {

// The boundary triangle of t with the largest angle: its long edge (p, q) and the cosine of
// the angle at the opposite corner r. False if t has no boundary face.
bool most_obtuse_face(const TetMesh& mesh, int32_t t, int32_t& p, int32_t& q, int32_t& r,
                      double& cos_angle) {
  const int32_t* n = mesh.tet(t);
  bool found = false;
  cos_angle = 2;
  for (int f = 0; f < 4; ++f) {
    if (!mesh.face_is_boundary(t, f)) continue;
    const int32_t v[3] = {n[kLocalFaceNodes[f][0]], n[kLocalFaceNodes[f][1]],
                          n[kLocalFaceNodes[f][2]]};
    for (int i = 0; i < 3; ++i) {
      const Vec3 c = load(mesh.node(v[i]));
      const Vec3 u = load(mesh.node(v[(i + 1) % 3])) - c, w = load(mesh.node(v[(i + 2) % 3])) - c;
      const double l = norm(u) * norm(w);
      if (!(l > 0)) continue;
      const double cosine = dot(u, w) / l;
      if (cosine < cos_angle) {
        cos_angle = cosine;
        r = v[i];
        p = v[(i + 1) % 3];
        q = v[(i + 2) % 3];
        found = true;
      }
    }
  }
  return found;
}

}  // namespace

QualitySplitReport split_for_quality(TetMesh& mesh, const std::vector<int32_t>& bad_tets,
                                     double min_angle_deg, double margin) {
  QualitySplitReport report;
  const std::vector<std::pair<double, int32_t>> order =
      quality::live_tets_worst_first(mesh, bad_tets);
  const double cos_min = std::cos(min_angle_deg * 3.14159265358979323846 / 180.0);
  std::vector<uint8_t> mark(static_cast<size_t>(mesh.tet_slot_count()), 0);
  std::vector<int32_t> marked;
  EdgeCavity cavity;
  SplitScratch scratch;
  for (const auto& entry : order) {
    const int32_t t = entry.second;
    if (t >= static_cast<int32_t>(mark.size()) || !mesh.tet_alive(t)) continue;
    int32_t p = -1, q = -1, r = -1;
    double cos_angle = 1;
    if (!most_obtuse_face(mesh, t, p, q, r, cos_angle) || cos_angle > cos_min) continue;
    ++report.tried;
    if (mark[t]) {
      ++report.conflicts;
      continue;
    }
    const size_t before = marked.size();
    if (!gather_edge_cavity(mesh, t, p, q, cavity, mark, marked)) {
      ++report.conflicts;
      continue;
    }
    auto release = [&] {
      for (size_t k = before; k < marked.size(); ++k) mark[marked[k]] = 0;
      marked.resize(before);
    };
    if (cavity.pinched) {
      release();
      continue;
    }
    // Cut points along (p, q): the foot of r (two right triangles), the midpoint and between.
    const Vec3 a = load(mesh.node(p)), ab = load(mesh.node(q)) - a;
    const double foot = std::clamp(dot(load(mesh.node(r)) - a, ab) / dot(ab, ab), 0.2, 0.8);
    double best_point[3] = {0, 0, 0};
    // The parents are the same for every cut point: their worst WCN is read once.
    double parents = 0;
    for (int32_t u : cavity.tets) parents = std::max(parents, quality::tet_wcn(mesh, u));
    double best = INFINITY;
    for (const double s : {foot, 0.5 * (foot + 0.5), 0.5}) {
      const Vec3 x = a + s * ab;
      const double point[3] = {x.x, x.y, x.z};
      if (!split_keeps_validity(mesh, cavity, point)) continue;
      const double piece = worst_split_piece(mesh, cavity, point);
      if (piece < best) {
        best = piece;
        std::copy(point, point + 3, best_point);
      }
    }
    if (!(best < parents - margin)) {
      release();
      continue;
    }
    const int32_t m = mesh.add_nodes(best_point, 1);
    split_edge(mesh, cavity, m, scratch);
    if (mark.size() < static_cast<size_t>(mesh.tet_slot_count()))
      mark.resize(static_cast<size_t>(mesh.tet_slot_count()), 0);
    for (int32_t u : scratch.slots) mark[u] = 1;
    report.new_nodes.push_back(m);
    ++report.splits;
  }
  return report;
}

}  // namespace tetmesh::adapt
