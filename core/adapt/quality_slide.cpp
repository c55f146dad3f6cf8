#include "adapt/quality_slide.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "common/geometry.hpp"
#include "geometry/predicates.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

namespace {

Vec3 unit(const Vec3& a) {
  const double l = norm(a);
  return l > 0 ? (1.0 / l) * a : Vec3{0, 0, 0};
}

// The directions a node may move in, kept to the surface it lies on.
struct Freedom {
  std::vector<Vec3> directions;  // empty: the node stays
};

// A plane of tagged faces around the node, with their tag.
struct FacePlane {
  Vec3 normal;
  int32_t tag;
  std::vector<int32_t> nodes;  // the other nodes of its faces
};

class Slider {
 public:
  Slider(TetMesh& mesh, double flatness, double margin)
      : mesh_(mesh), flatness_(flatness), margin_(margin) {}

  // Tries to move v; true if it moved.
  bool try_node(int32_t v, bool& on_boundary);

 private:
  Freedom freedom_of(int32_t v);
  double star_max(int32_t v, const Vec3& p) const;

  TetMesh& mesh_;
  double flatness_, margin_;
  std::vector<int32_t> star_;
  std::vector<FacePlane> planes_;
};

double Slider::star_max(int32_t v, const Vec3& p) const {
  const double point[3] = {p.x, p.y, p.z};
  double worst = 0;
  for (int32_t t : star_) {
    const int32_t* n = mesh_.tet(t);
    const double* q[4];
    for (int i = 0; i < 4; ++i) q[i] = n[i] == v ? point : mesh_.node(n[i]);
    worst = std::max(worst, quality::wcn(q[0], q[1], q[2], q[3]));
    if (!(worst < HUGE_VAL)) return HUGE_VAL;
  }
  return worst;
}

Freedom Slider::freedom_of(int32_t v) {
  Freedom f;
  if (mesh_.node_fixed(v) || mesh_.node_nonmanifold(v)) return f;
  if (!mesh_.node_on_boundary(v)) {
    for (int k = 0; k < 3; ++k) {
      Vec3 e{0, 0, 0};
      (k == 0 ? e.x : k == 1 ? e.y : e.z) = 1;
      f.directions.push_back(e);
      f.directions.push_back(-1.0 * e);
    }
    for (int sx = -1; sx <= 1; sx += 2)
      for (int sy = -1; sy <= 1; sy += 2)
        for (int sz = -1; sz <= 1; sz += 2)
          f.directions.push_back(unit(Vec3{double(sx), double(sy), double(sz)}));
    return f;
  }
  const Vec3 x = load(mesh_.node(v));
  double scale = 0;
  for (int32_t t : star_)
    for (int i = 0; i < 4; ++i)
      scale = std::max(scale, norm(load(mesh_.node(mesh_.tet(t)[i])) - x));
  const double tol = flatness_ * scale;
  // Group the tagged faces around v by (plane, tag).
  planes_.clear();
  for (int32_t t : star_) {
    const int32_t* n = mesh_.tet(t);
    for (int face = 0; face < 4; ++face) {
      if (!mesh_.face_is_boundary(t, face)) continue;
      int32_t other[2], count = 0;
      bool has_v = false;
      for (int i = 0; i < 3; ++i) {
        const int32_t u = n[kLocalFaceNodes[face][i]];
        if (u == v)
          has_v = true;
        else if (count < 2)
          other[count++] = u;
      }
      if (!has_v || count != 2) continue;
      const Vec3 a = load(mesh_.node(other[0])) - x, b = load(mesh_.node(other[1])) - x;
      const int32_t tag = mesh_.face_tag(t, face);
      FacePlane* home = nullptr;
      for (FacePlane& plane : planes_)
        if (plane.tag == tag && std::fabs(dot(plane.normal, a)) <= tol &&
            std::fabs(dot(plane.normal, b)) <= tol) {
          home = &plane;
          break;
        }
      if (!home) {
        const Vec3 normal = unit(cross(a, b));
        if (norm(normal) == 0) return f;  // a degenerate face: stay
        planes_.push_back({normal, tag, {}});
        home = &planes_.back();
      }
      home->nodes.push_back(other[0]);
      home->nodes.push_back(other[1]);
    }
  }
  if (planes_.size() == 1) {
    const Vec3 n = planes_[0].normal;
    const Vec3 helper = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 u = unit(cross(n, helper)), w = cross(n, u);
    for (int k = 0; k < 8; ++k) {
      const double angle = k * 3.14159265358979323846 / 4;
      f.directions.push_back(std::cos(angle) * u + std::sin(angle) * w);
    }
    return f;
  }
  if (planes_.size() != 2) return f;  // a corner
  // The ridge edges: to the nodes in faces of both planes. Exactly two, on one line with v.
  std::vector<int32_t> ridge;
  for (int32_t u : planes_[0].nodes)
    if (std::find(planes_[1].nodes.begin(), planes_[1].nodes.end(), u) != planes_[1].nodes.end() &&
        std::find(ridge.begin(), ridge.end(), u) == ridge.end())
      ridge.push_back(u);
  if (ridge.size() != 2) return f;
  const Vec3 a = load(mesh_.node(ridge[0])) - x, b = load(mesh_.node(ridge[1])) - x;
  if (!(dot(a, b) < 0) || norm(cross(a, b)) > tol * (norm(a) + norm(b))) return f;
  const Vec3 d = unit(b - a);
  f.directions.push_back(d);
  f.directions.push_back(-1.0 * d);
  return f;
}

bool Slider::try_node(int32_t v, bool& on_boundary) {
  on_boundary = mesh_.node_on_boundary(v);
  if (mesh_.node_tet(v) < 0) return false;
  mesh_.tets_around_node(v, star_);
  const Freedom f = freedom_of(v);
  if (f.directions.empty()) return false;
  const Vec3 start = load(mesh_.node(v));
  double shortest = INFINITY;
  for (int32_t t : star_)
    for (int i = 0; i < 4; ++i) {
      const int32_t u = mesh_.tet(t)[i];
      if (u != v) shortest = std::min(shortest, norm(load(mesh_.node(u)) - start));
    }
  const double initial = star_max(v, start);
  Vec3 p = start;
  double current = initial;
  const double first_step = 0.25 * shortest;
  // Compass search: the best direction at this step, else half the step.
  for (double step = first_step; step > 1e-4 * first_step;) {
    double best = current;
    Vec3 best_point = p;
    for (const Vec3& d : f.directions) {
      const Vec3 q = p + step * d;
      const double value = star_max(v, q);
      if (value < best) {
        best = value;
        best_point = q;
      }
    }
    if (best < current) {
      current = best;
      p = best_point;
    } else {
      step *= 0.5;
    }
  }
  if (!(current < initial * (1 - margin_))) return false;
  // Exact validity at the new position.
  const double point[3] = {p.x, p.y, p.z};
  for (int32_t t : star_) {
    const int32_t* n = mesh_.tet(t);
    const double* q[4];
    for (int i = 0; i < 4; ++i) q[i] = n[i] == v ? point : mesh_.node(n[i]);
    if (geometry::orient3d(q[0], q[1], q[2], q[3]) <= 0) return false;
  }
  double* node = mesh_.node(v);
  node[0] = p.x;
  node[1] = p.y;
  node[2] = p.z;
  return true;
}

}  // namespace

QualitySlideReport slide_for_quality(TetMesh& mesh, const std::vector<int32_t>& bad_tets,
                                     double flatness, double margin) {
  QualitySlideReport report;
  const std::vector<std::pair<double, int32_t>> order =
      quality::live_tets_worst_first(mesh, bad_tets);
  std::vector<uint8_t> tried(static_cast<size_t>(mesh.node_count()), 0);
  Slider slider(mesh, flatness, margin);
  for (const auto& entry : order) {
    const int32_t t = entry.second;
    if (!mesh.tet_alive(t)) continue;
    int32_t nodes[4];
    std::copy(mesh.tet(t), mesh.tet(t) + 4, nodes);
    for (int32_t v : nodes) {
      if (tried[v]) continue;
      tried[v] = 1;
      ++report.tried;
      bool on_boundary = false;
      if (!slider.try_node(v, on_boundary)) continue;
      ++report.moves;
      if (on_boundary) ++report.boundary_moves;
      report.moved.push_back(v);
    }
  }
  return report;
}

}  // namespace tetmesh::adapt
