#include "adapt/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "adapt/mesh_edges.hpp"
#include "common/geometry.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

namespace {

// Distance from p to the triangle (a, b, c): the closest point is in the face, on an edge or
// at a corner (Voronoi regions of the triangle, barycentric tests).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(p - (a + (d1 / (d1 - d3)) * ab));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(p - (a + (d2 / (d2 - d6)) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return norm(p - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)));
  const double denom = 1.0 / (va + vb + vc);
  return norm(p - (a + (vb * denom) * ab + (vc * denom) * ac));
}

Vec3 triangle_normal(const double* a, const double* b, const double* c) {
  return cross(load(b) - load(a), load(c) - load(a));
}

// A tagged face around the collapsing node, with its winding as one of its tets sees it.
struct SurfaceFace {
  FaceKey key;
  int32_t nodes[3];
  int32_t tag;
};

struct Scratch {
  std::vector<int32_t> star_a, star_b, deleted, kept;
  std::vector<uint8_t> visited;
  std::vector<int32_t> adjacent_a, in_deleted, new_nodes, regions, slots;
  std::vector<FaceKey> outside_faces, allowed_faces;
  std::vector<SurfaceFace> surface;
  std::vector<int32_t> tagged_faces, tags;  // 4 * kept index + f, and the tag
  std::vector<double> mid;
};

bool contains_node(const SurfaceFace& f, int32_t x) {
  return f.nodes[0] == x || f.nodes[1] == x || f.nodes[2] == x;
}

// True if the face's winding goes from a straight to x.
bool runs_forward(const SurfaceFace& f, int32_t a, int32_t x) {
  for (int i = 0; i < 3; ++i)
    if (f.nodes[i] == a) return f.nodes[(i + 1) % 3] == x;
  return false;
}

bool contains(const std::vector<int32_t>& v, int32_t x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool any_marked(const std::vector<int32_t>& tets, const std::vector<uint8_t>& mark) {
  for (int32_t t : tets)
    if (mark[t]) return true;
  return false;
}

enum class Verdict { kOk, kConflict, kRejected };

class Collapser {
 public:
  Collapser(TetMesh& mesh, const sizing::SizingField& sizing, const CollapseOptions& options)
      : mesh_(mesh), sizing_(sizing), options_(options) {
    cos_ridge_ = std::cos(options.ridge_angle_deg * 3.14159265358979323846 / 180.0);
  }

  // Checks the collapse of a into b; on kOk, s_ holds the plan and new_max_wcn_ its quality.
  Verdict evaluate(int32_t a, int32_t b, const std::vector<uint8_t>& mark);
  // With touched_nodes (one flag a node): flags the nodes whose stars the collapse changes.
  void apply(int32_t a, int32_t b, std::vector<uint8_t>& mark,
             std::vector<uint8_t>* touched_nodes = nullptr);
  // > 0: every new tet must have a WCN at most this (instead of max(max_wcn, old stars)).
  void set_bound(double bound) { bound_override_ = bound; }
  double new_max_wcn() const { return new_max_wcn_; }
  bool relocates() const { return relocate_; }
  // Why the last evaluate() rejected: one of the kWhy* below.
  int why() const { return why_; }
  static constexpr int kWhyTopology = 0, kWhyQuality = 1, kWhyLength = 2, kWhySurface = 3;

 private:
  bool surface_allows(int32_t a, int32_t b);
  bool link_holds(int32_t a, int32_t b);
  // Max WCN of the new tets with b at p (and b's other tets moved along when moved_b);
  // INFINITY if one is not positive or exceeds bound.
  double star_quality(int32_t a, int32_t b, const double* p, bool moved_b, double bound);
  bool lengths_fit(int32_t a, int32_t b, const double* p, bool moved_b);

  TetMesh& mesh_;
  const sizing::SizingField& sizing_;
  const CollapseOptions& options_;
  double cos_ridge_ = 0;
  double new_max_wcn_ = 0;
  double bound_override_ = 0;
  bool relocate_ = false;
  double target_[3] = {0, 0, 0};
  int why_ = kWhyTopology;
  Scratch s_;
  Verdict reject(int why) {
    why_ = why;
    return Verdict::kRejected;
  }
};

Verdict Collapser::evaluate(int32_t a, int32_t b, const std::vector<uint8_t>& mark) {
  why_ = kWhyTopology;
  if (mesh_.node_fixed(a) || mesh_.node_nonmanifold(a) || mesh_.node_nonmanifold(b))
    return Verdict::kRejected;
  if (mesh_.node_on_boundary(a) && (!options_.collapse_boundary || !mesh_.node_on_boundary(b)))
    return Verdict::kRejected;
  if (s_.visited.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    s_.visited.resize(static_cast<size_t>(mesh_.tet_slot_count()) + 1024, 0);
  mesh_.tets_around_node(a, s_.star_a, s_.visited);
  if (any_marked(s_.star_a, mark)) return Verdict::kConflict;
  mesh_.tets_around_node(b, s_.star_b, s_.visited);
  if (any_marked(s_.star_b, mark)) return Verdict::kConflict;
  s_.deleted.clear();
  s_.kept.clear();
  for (int32_t t : s_.star_a)
    (local_index(mesh_.tet(t), b) >= 0 ? s_.deleted : s_.kept).push_back(t);
  if (s_.deleted.empty() || s_.kept.empty()) return Verdict::kRejected;
  // The removed tets: no fixed node, and the two faces that merge (opposite a and b) untagged.
  for (int32_t t : s_.deleted) {
    const int32_t* n = mesh_.tet(t);
    for (int i = 0; i < 4; ++i) {
      if (mesh_.node_fixed(n[i])) return Verdict::kRejected;
      if ((n[i] == a || n[i] == b) && mesh_.face_is_boundary(t, i)) return Verdict::kRejected;
    }
  }
  // New tets: positive, and no worse than the bound: max(max_wcn, the old stars' max WCN).
  const bool movable = options_.relocate && !mesh_.node_fixed(b) && !mesh_.node_on_boundary(a) &&
                       !mesh_.node_on_boundary(b);
  // The old stars' max is needed only when a new tet exceeds max_wcn (rare: most stars are
  // below it), so a check first runs at max_wcn and, if that fails, again at the full bound.
  // star_quality at a lower bound gives the same value whenever it passes, so the verdicts
  // are the ones the full bound gives.
  double bound = bound_override_ > 0 ? bound_override_ : options_.max_wcn;
  bool bound_final = bound_override_ > 0;
  auto full_bound = [&] {
    if (bound_final) return false;
    bound_final = true;
    double old_max = 0;
    for (const std::vector<int32_t>* star : {&s_.star_a, &s_.star_b}) {
      if (star == &s_.star_b && !movable) break;
      for (int32_t t : *star) {
        const int32_t* n = mesh_.tet(t);
        old_max = std::max(old_max, quality::wcn(mesh_.node(n[0]), mesh_.node(n[1]),
                                                 mesh_.node(n[2]), mesh_.node(n[3])));
      }
    }
    if (!(old_max > bound)) return false;
    bound = old_max;
    return true;  // the bound rose: a failed check may pass now
  };
  // New edges (b, x): the nodes of a's kept tets.
  s_.adjacent_a.clear();
  for (int32_t t : s_.kept)
    for (int i = 0; i < 4; ++i) {
      const int32_t x = mesh_.tet(t)[i];
      if (x != a && !contains(s_.adjacent_a, x)) s_.adjacent_a.push_back(x);
    }
  relocate_ = false;
  const double* pb = mesh_.node(b);
  new_max_wcn_ = star_quality(a, b, pb, false, bound);
  if (!std::isfinite(new_max_wcn_) && full_bound())
    new_max_wcn_ = star_quality(a, b, pb, false, bound);
  const bool stays_fits = std::isfinite(new_max_wcn_) && lengths_fit(a, b, pb, false);
  if (movable) {
    double mid[3];
    for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (mesh_.node(a)[k] + pb[k]);
    double moved = star_quality(a, b, mid, true, stays_fits ? new_max_wcn_ : bound);
    if (!stays_fits && !std::isfinite(moved) && full_bound())
      moved = star_quality(a, b, mid, true, bound);
    if (std::isfinite(moved) && (!stays_fits || moved < new_max_wcn_) &&
        lengths_fit(a, b, mid, true)) {
      relocate_ = true;
      new_max_wcn_ = moved;
      std::copy(mid, mid + 3, target_);
    }
  }
  if (!relocate_ && !stays_fits)
    return reject(std::isfinite(new_max_wcn_) ? kWhyLength : kWhyQuality);
  if (!link_holds(a, b)) return reject(kWhyTopology);
  if (mesh_.node_on_boundary(a) && !surface_allows(a, b)) return reject(kWhySurface);
  return Verdict::kOk;
}

double Collapser::star_quality(int32_t a, int32_t b, const double* p, bool moved_b, double bound) {
  double worst = 0;
  auto check = [&](const int32_t* n) {
    const double* x[4];
    for (int i = 0; i < 4; ++i) x[i] = (n[i] == a || n[i] == b) ? p : mesh_.node(n[i]);
    if (geometry::orient3d(x[0], x[1], x[2], x[3]) <= 0) return false;
    worst = std::max(worst, quality::wcn(x[0], x[1], x[2], x[3]));
    return worst <= bound;
  };
  for (int32_t t : s_.kept)
    if (!check(mesh_.tet(t))) return INFINITY;
  if (moved_b)
    for (int32_t t : s_.star_b)
      if (local_index(mesh_.tet(t), a) < 0 && !check(mesh_.tet(t))) return INFINITY;
  return worst;
}

bool Collapser::lengths_fit(int32_t a, int32_t b, const double* p, bool moved_b) {
  auto fits = [&](int32_t x) {
    double m[3];
    for (int k = 0; k < 3; ++k) m[k] = 0.5 * (p[k] + mesh_.node(x)[k]);
    return norm(load(p) - load(mesh_.node(x))) <= options_.max_ratio * sizing_.size_at(m);
  };
  for (int32_t x : s_.adjacent_a)
    if (x != b && !fits(x)) return false;
  if (moved_b)
    for (int32_t t : s_.star_b)
      for (int i = 0; i < 4; ++i) {
        const int32_t x = mesh_.tet(t)[i];
        if (x != a && x != b && !contains(s_.adjacent_a, x) && !fits(x)) return false;
      }
  return true;
}

// Lk(a) ∩ Lk(b) = Lk(ab): a node adjacent to both is in a removed tet, and a face (b, x, y)
// the collapse creates inside the new star exists nowhere else.
bool Collapser::link_holds(int32_t a, int32_t b) {
  s_.in_deleted.clear();
  for (int32_t t : s_.deleted)
    for (int i = 0; i < 4; ++i)
      if (!contains(s_.in_deleted, mesh_.tet(t)[i])) s_.in_deleted.push_back(mesh_.tet(t)[i]);
  s_.outside_faces.clear();
  for (int32_t t : s_.star_b) {
    if (contains(s_.star_a, t)) continue;
    const int32_t* n = mesh_.tet(t);
    for (int i = 0; i < 4; ++i) {
      if (n[i] == b) continue;
      if (contains(s_.adjacent_a, n[i]) && !contains(s_.in_deleted, n[i])) return false;
    }
    const int ib = local_index(n, b);
    for (int f = 0; f < 4; ++f)
      if (f != ib) s_.outside_faces.push_back(face_key(n, f));
  }
  s_.allowed_faces.clear();
  for (int32_t t : s_.deleted)
    s_.allowed_faces.push_back(face_key(mesh_.tet(t), local_index(mesh_.tet(t), a)));
  for (int32_t t : s_.kept) {
    int32_t n[4];
    std::copy(mesh_.tet(t), mesh_.tet(t) + 4, n);
    const int ia = local_index(n, a);
    if (ia < 0) return false;  // never: kept tets hold a
    n[ia] = b;
    for (int f = 0; f < 4; ++f) {
      if (f == ia) continue;
      const FaceKey k = face_key(n, f);
      if (std::find(s_.outside_faces.begin(), s_.outside_faces.end(), k) !=
              s_.outside_faces.end() &&
          std::find(s_.allowed_faces.begin(), s_.allowed_faces.end(), k) == s_.allowed_faces.end())
        return false;
    }
  }
  return true;
}

// The surface around a: corners stay, ridges are kept, tags are kept, the new triangles stay
// within hausd of a and turn by less than the ridge angle.
bool Collapser::surface_allows(int32_t a, int32_t b) {
  s_.surface.clear();
  for (int32_t t : s_.star_a) {
    const int32_t* n = mesh_.tet(t);
    const int ia = local_index(n, a);
    for (int f = 0; f < 4; ++f) {
      if (f == ia || !mesh_.face_is_boundary(t, f)) continue;
      const FaceKey k = face_key(n, f);
      bool seen = false;
      for (const SurfaceFace& sf : s_.surface) seen = seen || sf.key == k;
      if (seen) continue;
      s_.surface.push_back(
          {k,
           {n[kLocalFaceNodes[f][0]], n[kLocalFaceNodes[f][1]], n[kLocalFaceNodes[f][2]]},
           mesh_.face_tag(t, f)});
    }
  }
  // Surface edges (a, x): a ridge where the faces are not two, differ in tag or bend.
  int ridges = 0;
  bool ab_on_surface = false, ab_ridge = false;
  s_.adjacent_a.clear();
  for (const SurfaceFace& sf : s_.surface)
    for (int32_t x : sf.nodes)
      if (x != a && !contains(s_.adjacent_a, x)) s_.adjacent_a.push_back(x);
  for (int32_t x : s_.adjacent_a) {
    const SurfaceFace* faces[3];
    int count = 0;
    for (const SurfaceFace& sf : s_.surface)
      if (contains_node(sf, x) && count++ < 3) faces[count - 1] = &sf;
    bool ridge = count != 2;
    if (!ridge) {
      ridge = faces[0]->tag != faces[1]->tag;
      Vec3 n0 = triangle_normal(mesh_.node(faces[0]->nodes[0]), mesh_.node(faces[0]->nodes[1]),
                                mesh_.node(faces[0]->nodes[2]));
      Vec3 n1 = triangle_normal(mesh_.node(faces[1]->nodes[0]), mesh_.node(faces[1]->nodes[1]),
                                mesh_.node(faces[1]->nodes[2]));
      // Consistently wound neighbors run along their shared edge in opposite directions.
      if (runs_forward(*faces[0], a, x) == runs_forward(*faces[1], a, x)) n1 = -1.0 * n1;
      const double l = norm(n0) * norm(n1);
      ridge = ridge || !(l > 0) || dot(n0, n1) < cos_ridge_ * l;
    }
    ridges += ridge;
    if (x == b) {
      ab_on_surface = true;
      ab_ridge = ridge;
    }
  }
  if (!ab_on_surface) return false;
  if (ridges == 2 ? !ab_ridge : ridges != 0) return false;
  // The new triangles (b in place of a): same tags (kept by position), close, not turned.
  const Vec3 pa = load(mesh_.node(a));
  double distance = INFINITY;
  for (const SurfaceFace& sf : s_.surface) {
    if (contains_node(sf, b)) continue;
    const double* x[3];
    for (int i = 0; i < 3; ++i) x[i] = mesh_.node(sf.nodes[i] == a ? b : sf.nodes[i]);
    const Vec3 n_old =
        triangle_normal(mesh_.node(sf.nodes[0]), mesh_.node(sf.nodes[1]), mesh_.node(sf.nodes[2]));
    const Vec3 n_new = triangle_normal(x[0], x[1], x[2]);
    const double l = norm(n_old) * norm(n_new);
    if (!(l > 0) || dot(n_old, n_new) < cos_ridge_ * l) return false;
    distance = std::min(distance, point_triangle_distance(pa, load(x[0]), load(x[1]), load(x[2])));
  }
  return distance <= options_.hausd;
}

void Collapser::apply(int32_t a, int32_t b, std::vector<uint8_t>& mark,
                      std::vector<uint8_t>* touched_nodes) {
  // A tet of a node's star is marked (now or as a new slot) exactly when the node is in one
  // of the marked stars: the nodes of those stars are the ones whose checks may change.
  if (touched_nodes)
    for (const std::vector<int32_t>* star : {&s_.star_a, &s_.star_b})
      for (int32_t t : *star)
        for (int i = 0; i < 4; ++i) (*touched_nodes)[mesh_.tet(t)[i]] = 1;
  s_.new_nodes.clear();
  s_.regions.clear();
  s_.tagged_faces.clear();
  s_.tags.clear();
  bool hull = false;
  for (size_t i = 0; i < s_.kept.size(); ++i) {
    const int32_t t = s_.kept[i];
    const int32_t* n = mesh_.tet(t);
    const int ia = local_index(n, a);
    const size_t at = s_.new_nodes.size();
    s_.new_nodes.insert(s_.new_nodes.end(), n, n + 4);
    s_.new_nodes[at + ia] = b;
    s_.regions.push_back(mesh_.region(t));
    for (int f = 0; f < 4; ++f) {
      if (f == ia || !mesh_.face_is_boundary(t, f)) continue;
      hull = hull || mesh_.neighbor(t, f) < 0;
      s_.tagged_faces.push_back(static_cast<int32_t>(4 * i + f));
      s_.tags.push_back(mesh_.face_tag(t, f));
    }
  }
  for (int32_t t : s_.star_a) mark[t] = 1;
  for (int32_t t : s_.star_b) mark[t] = 1;
  if (relocate_) std::copy(target_, target_ + 3, mesh_.node(b));
  mesh_.replace_tets(s_.star_a.data(), static_cast<int>(s_.star_a.size()), s_.new_nodes.data(),
                     static_cast<int>(s_.kept.size()), s_.regions.data(),
                     hull ? kDefaultBoundaryTag : kInteriorFace, s_.slots);
  if (mark.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    mark.resize(static_cast<size_t>(mesh_.tet_slot_count()), 0);
  for (int32_t t : s_.slots) mark[t] = 1;
  for (size_t k = 0; k < s_.tagged_faces.size(); ++k)
    mesh_.set_face_tag(4 * s_.slots[s_.tagged_faces[k] >> 2] + (s_.tagged_faces[k] & 3),
                       s_.tags[k]);
}

// Applies the collapse of a into b that the last evaluate() planned, and counts it.
void apply_and_count(Collapser& collapser, const TetMesh& mesh, int32_t a, int32_t b,
                     std::vector<uint8_t>& mark, CollapseReport& report,
                     std::vector<uint8_t>* touched_nodes = nullptr) {
  const bool on_boundary = mesh.node_on_boundary(a);
  report.relocated += collapser.relocates();
  collapser.apply(a, b, mark, touched_nodes);
  report.survivors.push_back(b);
  ++report.collapses;
  report.boundary_collapses += on_boundary;
}

}  // namespace

CollapseReport collapse_for_quality(TetMesh& mesh, const sizing::SizingField& sizing,
                                    const CollapseOptions& options,
                                    const std::vector<int32_t>& bad_tets, double margin) {
  CollapseReport report;
  const std::vector<std::pair<double, int32_t>> order =
      quality::live_tets_worst_first(mesh, bad_tets);
  std::vector<uint8_t> mark(static_cast<size_t>(mesh.tet_slot_count()), 0);
  Collapser collapser(mesh, sizing, options);
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& [worst, t] : order) {
    if (t >= static_cast<int32_t>(mark.size()) || mark[t] || !mesh.tet_alive(t)) {
      ++report.conflicts;
      continue;
    }
    ++report.short_edges;  // here: the tets tried
    // Every new tet must beat the bad tet (which the collapse removes: it holds the edge).
    collapser.set_bound(worst - margin);
    int32_t best_a = -1, best_b = -1;
    double best = INFINITY;
    bool conflict = false;
    for (const auto& e : kEdges)
      for (int dir = 0; dir < 2; ++dir) {
        const int32_t a = mesh.tet(t)[e[dir]], b = mesh.tet(t)[e[1 - dir]];
        const Verdict v = collapser.evaluate(a, b, mark);
        conflict = conflict || v == Verdict::kConflict;
        if (v == Verdict::kOk && collapser.new_max_wcn() < best) {
          best = collapser.new_max_wcn();
          best_a = a;
          best_b = b;
        }
      }
    if (best_a < 0) {
      ++(conflict ? report.conflicts : report.rejected);
      continue;
    }
    collapser.evaluate(best_a, best_b, mark);  // the plan of the chosen one
    apply_and_count(collapser, mesh, best_a, best_b, mark, report);
  }
  return report;
}

CollapseReport collapse_pass(TetMesh& mesh, const sizing::SizingField& sizing,
                             const CollapseOptions& options) {
  return collapse_candidates(mesh, sizing, options, unique_edges(mesh));
}

CollapseReport collapse_candidates(TetMesh& mesh, const sizing::SizingField& sizing,
                                   const CollapseOptions& options,
                                   const std::vector<MeshEdge>& candidates,
                                   const std::vector<int8_t>* settled) {
  if (settled && settled->size() != candidates.size())
    fail(Status::kInvalidArgument, "collapse: settled must have one entry per candidate edge");
  CollapseReport report;
  std::vector<MeshEdge> edges;
  std::vector<int8_t> settled_why;  // per entry of edges
  edges.reserve(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const MeshEdge& e = candidates[i];
    if (mesh.node_tet(e.a) < 0 || mesh.node_tet(e.b) < 0) continue;
    edges.push_back(e);
    settled_why.push_back(settled ? (*settled)[i] : -1);
  }
  const std::vector<double> ratios = edge_ratios(mesh, edges, sizing);
  std::vector<size_t> order;
  for (size_t i = 0; i < edges.size(); ++i)
    if (ratios[i] < options.min_ratio) order.push_back(i);
  report.short_edges = static_cast<int64_t>(order.size());
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    return ratios[x] != ratios[y] ? ratios[x] < ratios[y] : x < y;
  });
  std::vector<uint8_t> mark(static_cast<size_t>(mesh.tet_slot_count()), 0);
  // Nodes whose stars this round's collapses changed (collapses only remove nodes).
  std::vector<uint8_t> touched(static_cast<size_t>(mesh.node_count()), 0);
  Collapser collapser(mesh, sizing, options);
  for (size_t i : order) {
    const int32_t a = edges[i].a, b = edges[i].b;
    if (mesh.node_tet(a) < 0 || mesh.node_tet(b) < 0) {
      ++report.conflicts;
      continue;
    }
    report.left.push_back(edges[i]);  // taken back below if it collapses
    // A collapse's checks read only the stars of a and b: untouched since the rejection
    // (and unmarked, so no conflict either), they reject again.
    if (settled_why[i] >= 0 && !touched[a] && !touched[b]) {
      ++report.rejected;
      ++report.rejected_by[settled_why[i]];
      report.left_settled.push_back(settled_why[i]);
      continue;
    }
    // The better of the two directions that pass. The forward one, which ties go to, is
    // evaluated last, so that its plan is the one held when it is chosen.
    const Verdict backward = collapser.evaluate(b, a, mark);
    const double backward_wcn = collapser.new_max_wcn();
    const int backward_why = collapser.why();
    const Verdict forward = collapser.evaluate(a, b, mark);
    if (forward == Verdict::kConflict || backward == Verdict::kConflict) {
      ++report.conflicts;
      report.left_settled.push_back(-1);
      continue;
    }
    if (forward != Verdict::kOk && backward != Verdict::kOk) {
      ++report.rejected;
      // The reason of the direction that got further.
      const int why = std::max(collapser.why(), backward_why);
      ++report.rejected_by[why];
      report.left_settled.push_back(static_cast<int8_t>(why));
      continue;
    }
    const bool use_backward = backward == Verdict::kOk &&
                              (forward != Verdict::kOk || backward_wcn < collapser.new_max_wcn());
    const int32_t removed = use_backward ? b : a, target = use_backward ? a : b;
    if (use_backward) collapser.evaluate(b, a, mark);  // the plan of the chosen direction
    report.left.pop_back();
    apply_and_count(collapser, mesh, removed, target, mark, report, &touched);
  }
  // A rejection stands only if no later collapse of the round touched the edge's stars.
  for (size_t k = 0; k < report.left.size(); ++k)
    if (touched[report.left[k].a] || touched[report.left[k].b]) report.left_settled[k] = -1;
  return report;
}

}  // namespace tetmesh::adapt
