#include "generation/interior_apex_points.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/geometry.hpp"
#include "geometry/predicates.hpp"
#include "quality/surface_bound.hpp"

namespace tetmesh::generation {
namespace {

using Point = std::array<double, 3>;

// The circumcentre of tet (p0, p1, p2, p3): p0 + (|a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b))
// / (2 a . (b x c)) with a, b, c the edges from p0. False for a flat tet.
bool circumcentre(const double* p0, const double* p1, const double* p2, const double* p3,
                  Point& out) {
  const Vec3 o = load(p0), a = load(p1) - o, b = load(p2) - o, c = load(p3) - o;
  const Vec3 bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  const double det = 2 * dot(a, bc);
  if (!(std::abs(det) > 0)) return false;
  const double la = dot(a, a), lb = dot(b, b), lc = dot(c, c);
  out = {o.x + (la * bc.x + lb * ca.x + lc * ab.x) / det,
         o.y + (la * bc.y + lb * ca.y + lc * ab.y) / det,
         o.z + (la * bc.z + lb * ca.z + lc * ab.z) / det};
  return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
}

}  // namespace

void interior_candidate_points(const TetMesh& mesh, int32_t t, double below_wcn, int max_points,
                               std::vector<Point>& points) {
  points.clear();
  if (max_points <= 0) return;
  const int32_t* n = mesh.tet(t);
  const double* p[4] = {mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])};

  // The faces' best apexes, both sides of each face.
  std::vector<std::pair<double, Point>> apexes;
  for (int f = 0; f < 4; ++f) {
    const double* face[3];
    int k = 0;
    for (int c = 0; c < 4; ++c)
      if (c != f) face[k++] = p[c];
    for (int side = 0; side < 2; ++side) {
      Point apex;
      const double bound = side == 0
                               ? quality::best_apex_wcn(face[0], face[1], face[2], apex.data())
                               : quality::best_apex_wcn(face[0], face[2], face[1], apex.data());
      if (bound < below_wcn) apexes.emplace_back(bound, apex);
    }
  }
  std::stable_sort(apexes.begin(), apexes.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& a : apexes) {
    if (static_cast<int>(points.size()) >= max_points) return;
    points.push_back(a.second);
  }

  double longest = 0;
  int e0 = 0, e1 = 1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const Vec3 d = load(p[i]) - load(p[j]);
      if (dot(d, d) > longest) {
        longest = dot(d, d);
        e0 = i;
        e1 = j;
      }
    }
  longest = std::sqrt(longest);
  Point centre;
  if (static_cast<int>(points.size()) < max_points &&
      circumcentre(p[0], p[1], p[2], p[3], centre)) {
    Point centroid;
    for (int k = 0; k < 3; ++k) centroid[k] = (p[0][k] + p[1][k] + p[2][k] + p[3][k]) / 4;
    if (norm(load(centre.data()) - load(centroid.data())) <= 2 * longest) points.push_back(centre);
  }
  if (static_cast<int>(points.size()) < max_points)
    points.push_back(
        {(p[e0][0] + p[e1][0]) / 2, (p[e0][1] + p[e1][1]) / 2, (p[e0][2] + p[e1][2]) / 2});
}

bool insert_by_cone(TetMesh& mesh, int32_t t, int32_t node, int max_cavity_tets,
                    ConeScratch& scratch) {
  std::vector<int32_t>& cavity = scratch.cavity;
  std::vector<uint8_t>& in_cavity = scratch.in_cavity;
  if (in_cavity.size() < static_cast<size_t>(mesh.tet_slot_count()))
    in_cavity.resize(static_cast<size_t>(mesh.tet_slot_count()), 0);
  cavity.assign(1, t);
  in_cavity[t] = 1;
  const int32_t region = mesh.region(t);
  bool ok = true;
  for (;;) {
    scratch.cone.clear();
    scratch.grow.clear();
    for (int32_t s : cavity) {
      const int32_t* n = mesh.tet(s);
      for (int f = 0; f < 4 && ok; ++f) {
        const int32_t nb = mesh.neighbor(s, f);
        if (nb >= 0 && in_cavity[nb >> 2]) continue;
        int32_t tet[4] = {n[0], n[1], n[2], n[3]};
        tet[f] = node;
        if (geometry::orient3d(mesh.node(tet[0]), mesh.node(tet[1]), mesh.node(tet[2]),
                               mesh.node(tet[3])) > 0) {
          scratch.cone.insert(scratch.cone.end(), tet, tet + 4);
          continue;
        }
        if (nb < 0 || mesh.face_is_boundary(s, f) || mesh.region(nb >> 2) != region)
          ok = false;
        else
          scratch.grow.push_back(nb >> 2);
      }
      if (!ok) break;
    }
    if (!ok || scratch.grow.empty()) break;
    for (int32_t s : scratch.grow)
      if (!in_cavity[s]) {
        in_cavity[s] = 1;
        cavity.push_back(s);
      }
    if (static_cast<int>(cavity.size()) > max_cavity_tets) {
      ok = false;
      break;
    }
  }
  // A tagged face between two cavity tets (reached around it) would be lost.
  for (size_t i = 0; i < cavity.size() && ok; ++i)
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = mesh.neighbor(cavity[i], f);
      if (nb >= 0 && in_cavity[nb >> 2] && mesh.face_is_boundary(cavity[i], f)) ok = false;
    }
  for (int32_t s : cavity) in_cavity[s] = 0;
  if (!ok) return false;
  mesh.replace_tets(cavity.data(), static_cast<int>(cavity.size()), scratch.cone.data(),
                    static_cast<int>(scratch.cone.size() / 4), region, kInteriorFace,
                    scratch.slots);
  return true;
}

}  // namespace tetmesh::generation
