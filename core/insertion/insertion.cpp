#include "insertion/insertion.hpp"

#include <algorithm>
#include <numeric>

#include "common/geometry.hpp"
#include "common/morton.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "insertion/bounding_box.hpp"

namespace tetmesh {

namespace {

bool in_circumsphere(const TetMesh& mesh, int32_t t, const double* p) {
  const int32_t* n = mesh.tet(t);
  return geometry::insphere(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3]), p) >
         0;
}

// The floating-point sign of tet n with node f replaced by p (TetMesh::check's test).
int float_side_of_face(const TetMesh& mesh, const int32_t* n, int f, const double* p) {
  const double* q[4] = {mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])};
  q[f] = p;
  return orientation(q[0], q[1], q[2], q[3]);
}

}  // namespace

OptimizeOptions lsoi_default_options() {
  OptimizeOptions o;
  o.threshold = 0.8;
  o.cycles = 2;
  o.sweeps = 2;
  return o;
}

void PointInserter::clear_marks() {
  for (int32_t t : marked_) mark_[t] = 0;
  marked_.clear();
}

bool PointInserter::prepare(int32_t node, InsertResult& result, PointLocation& loc) {
  if (node < 0 || node >= mesh_.node_count() || mesh_.node_tet(node) >= 0) {
    result.status = InsertStatus::kNotIsolated;
    return false;
  }
  if (mark_.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    mark_.resize(static_cast<size_t>(mesh_.tet_slot_count()) + 1024, 0);
  loc = locator_.locate(mesh_, mesh_.node(node), hint_);
  result.where = loc.where;
  result.located_by_scan = loc.scanned;
  if (loc.where == Location::kOutside) {
    result.status = InsertStatus::kOutside;
    return false;
  }
  if (loc.where == Location::kOnVertex) {
    result.status = InsertStatus::kDuplicate;
    result.duplicate_of = loc.vertex;
    hint_ = loc.tet;
    return false;
  }
  return true;
}

bool PointInserter::collect_seeds(const PointLocation& loc, bool cross_protected) {
  cavity_.clear();
  const int32_t t = loc.tet;
  cavity_.push_back(t);
  mark_[t] = 1;
  marked_.push_back(t);
  bool ok = true;
  if (loc.where == Location::kOnFace) {
    const int32_t nb = mesh_.neighbor(t, loc.face);
    if (mesh_.face_is_boundary(t, loc.face)) ok = false;
    if (nb >= 0 && (ok || cross_protected)) {
      cavity_.push_back(nb >> 2);
      mark_[nb >> 2] = 1;
      marked_.push_back(nb >> 2);
    }
  } else if (loc.where == Location::kOnEdge) {
    // All tets around the edge: through faces that contain both of its nodes.
    for (size_t i = 0; i < cavity_.size(); ++i) {
      const int32_t* n = mesh_.tet(cavity_[i]);
      for (int f = 0; f < 4; ++f) {
        if (n[f] == loc.edge_a || n[f] == loc.edge_b) continue;
        if (mesh_.face_is_boundary(cavity_[i], f)) {
          ok = false;
          if (!cross_protected) continue;
        }
        const int32_t nb = mesh_.neighbor(cavity_[i], f);
        if (nb < 0 || mark_[nb >> 2] == 1) continue;
        cavity_.push_back(nb >> 2);
        mark_[nb >> 2] = 1;
        marked_.push_back(nb >> 2);
      }
    }
  }
  seed_count_ = static_cast<int>(cavity_.size());
  return ok;
}

InsertResult PointInserter::insert_bowyer_watson(int32_t node) {
  InsertResult result;
  PointLocation loc;
  if (!prepare(node, result, loc)) return result;
  if (!collect_seeds(loc, false)) {
    clear_marks();
    split_located(node, loc, result);
    return result;
  }
  const double* p = mesh_.node(node);
  // Grow across unprotected faces into tets whose circumsphere holds p.
  for (size_t i = 0; i < cavity_.size(); ++i) {
    const int32_t t = cavity_[i];
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = mesh_.neighbor(t, f);
      if (nb < 0 || mesh_.face_is_boundary(t, f) || mark_[nb >> 2] != 0) continue;
      const int32_t u = nb >> 2;
      mark_[u] = in_circumsphere(mesh_, u, p) ? 1 : 2;
      marked_.push_back(u);
      if (mark_[u] == 1) cavity_.push_back(u);
    }
  }
  // Star-shaped: drop tets with a cavity face that p does not strictly see, until none is
  // left (on a Delaunay mesh without protected faces nothing is dropped). Seed tets always
  // see their outer faces.
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = seed_count_; i < cavity_.size(); ++i) {
      const int32_t t = cavity_[i];
      if (mark_[t] != 1) continue;
      const int32_t* n = mesh_.tet(t);
      for (int f = 0; f < 4; ++f) {
        const int32_t nb = mesh_.neighbor(t, f);
        if (nb >= 0 && mark_[nb >> 2] == 1) continue;
        if (side_of_face(mesh_, n, f, p) <= 0 ||
            (require_float_positive && float_side_of_face(mesh_, n, f, p) <= 0)) {
          mark_[t] = 2;
          ++result.dropped_tets;
          changed = true;
          break;
        }
      }
    }
  }
  cavity_.erase(
      std::remove_if(cavity_.begin(), cavity_.end(), [&](int32_t t) { return mark_[t] != 1; }),
      cavity_.end());
  new_tet_nodes_.clear();
  for (int32_t t : cavity_) {
    const int32_t* n = mesh_.tet(t);
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = mesh_.neighbor(t, f);
      if (nb >= 0 && mark_[nb >> 2] == 1) continue;
      const size_t at = new_tet_nodes_.size();
      new_tet_nodes_.insert(new_tet_nodes_.end(), n, n + 4);
      new_tet_nodes_[at + f] = node;
      if (require_float_positive && float_side_of_face(mesh_, n, f, p) <= 0) {
        clear_marks();  // only a seed tet gets here: p is a hair from one of its faces
        result.status = InsertStatus::kFlat;
        return result;
      }
    }
  }
  const int32_t region = mesh_.region(cavity_[0]);
  clear_marks();
  result.cavity_tets = static_cast<int>(cavity_.size());
  result.new_tets = static_cast<int>(new_tet_nodes_.size() / 4);
  mesh_.replace_tets(cavity_.data(), result.cavity_tets, new_tet_nodes_.data(), result.new_tets,
                     region, kInteriorFace, new_slots_);
  hint_ = new_slots_[0];
  return result;
}

void PointInserter::split_located(int32_t node, const PointLocation& loc, InsertResult& result) {
  collect_seeds(loc, true);
  clear_marks();
  const int32_t region = mesh_.region(cavity_[0]);
  for (int32_t t : cavity_)
    if (mesh_.region(t) != region) {
      result.status = InsertStatus::kRegionInterface;
      return;
    }
  const double* p = mesh_.node(node);
  new_tet_nodes_.clear();
  split_tris_.clear();
  split_tags_.clear();
  bool hull_split = false;
  for (int32_t t : cavity_) {
    const int32_t* n = mesh_.tet(t);
    for (int f = 0; f < 4; ++f) {
      const int s = side_of_face(mesh_, n, f, p);
      if (s > 0) {
        const size_t at = new_tet_nodes_.size();
        new_tet_nodes_.insert(new_tet_nodes_.end(), n, n + 4);
        new_tet_nodes_[at + f] = node;
        continue;
      }
      // p on this face: an inner face of the cavity, or a boundary face being split.
      if (!mesh_.face_is_boundary(t, f)) continue;
      const int32_t nb = mesh_.neighbor(t, f);
      if (nb >= 0 && (nb >> 2) < t &&
          std::find(cavity_.begin(), cavity_.end(), nb >> 2) != cavity_.end())
        continue;  // taken from the other side
      hull_split = hull_split || nb < 0;
      const int32_t a = n[kLocalFaceNodes[f][0]], b = n[kLocalFaceNodes[f][1]],
                    c = n[kLocalFaceNodes[f][2]];
      const int32_t tri[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        // The piece opposite corner k, unless p is on the edge opposite k (then it is flat).
        if (loc.where == Location::kOnEdge && tri[k] != loc.edge_a && tri[k] != loc.edge_b)
          continue;
        int32_t piece[3] = {a, b, c};
        piece[k] = node;
        split_tris_.insert(split_tris_.end(), piece, piece + 3);
        split_tags_.push_back(mesh_.face_tag(t, f));
      }
    }
  }
  result.protected_split = !split_tags_.empty();
  result.cavity_tets = static_cast<int>(cavity_.size());
  result.new_tets = static_cast<int>(new_tet_nodes_.size() / 4);
  mesh_.replace_tets(cavity_.data(), result.cavity_tets, new_tet_nodes_.data(), result.new_tets,
                     region, hull_split ? kDefaultBoundaryTag : kInteriorFace, new_slots_);
  // Re-tags the pieces (and marks the node as a boundary node, so it never moves).
  if (result.protected_split) mesh_.set_boundary_triangles(split_tris_, split_tags_);
  hint_ = new_slots_[0];
}

InsertResult PointInserter::insert_split(int32_t node) {
  InsertResult result;
  PointLocation loc;
  if (!prepare(node, result, loc)) return result;
  clear_marks();
  split_located(node, loc, result);
  return result;
}

InsertResult PointInserter::insert_lsoi(int32_t node, const OptimizeOptions& options) {
  InsertResult result = insert_split(node);
  if (result.status != InsertStatus::kInserted) return result;
  optimize(mesh_, options);
  hint_ = mesh_.node_tet(node);  // optimize renumbers tet slots
  return result;
}

InsertResult PointInserter::insert(int32_t node, InsertMethod method,
                                   const OptimizeOptions& lsoi_options) {
  switch (method) {
    case InsertMethod::kBowyerWatson:
      return insert_bowyer_watson(node);
    case InsertMethod::kSplit:
      return insert_split(node);
    case InsertMethod::kLsoi:
      return insert_lsoi(node, lsoi_options);
  }
  fail(Status::kInvalidArgument, "unknown insertion method");
}

std::vector<int32_t> brio_order(const TetMesh& mesh, const std::vector<int32_t>& nodes,
                                uint32_t seed) {
  const size_t n = nodes.size();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.node(nodes[i])[k];
      lo[k] = i == 0 ? x : std::min(lo[k], x);
      hi[k] = i == 0 ? x : std::max(hi[k], x);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
  // Round r of a point: the number of trailing heads of coin flips, capped so the first
  // round is not tiny; the last round (r = 0) holds about half of the points.
  uint32_t state = seed ? seed : 1u;
  struct Keyed {
    int round;
    uint64_t morton;
    int32_t node;
  };
  std::vector<Keyed> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    int round = 0;
    while (round < 20 && (state >> round & 1u)) ++round;
    const double* x = mesh.node(nodes[i]);
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      code |= morton_spread_bits(morton_quantize((x[k] - lo[k]) / extent)) << k;
    }
    keyed[i] = {round, code, nodes[i]};
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    if (a.round != b.round) return a.round > b.round;
    return a.morton < b.morton;
  });
  std::vector<int32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = keyed[i].node;
  return order;
}

InsertReport insert_nodes(TetMesh& mesh, const std::vector<int32_t>& nodes, InsertMethod method,
                          const OptimizeOptions& lsoi_options) {
  InsertReport report;
  // A Delaunay mesh has about 6.5 tets a point: grow the tet arrays once, not by an eighth
  // at a time (each growth copies them and touches fresh pages).
  mesh.reserve_tet_slots(static_cast<int64_t>(mesh.tet_slot_count()) +
                         7 * static_cast<int64_t>(nodes.size()));
  PointInserter inserter(mesh);
  for (int32_t v : brio_order(mesh, nodes)) {
    const InsertResult r = inserter.insert(v, method, lsoi_options);
    report.scans += r.located_by_scan;
    switch (r.status) {
      case InsertStatus::kInserted:
        ++report.inserted;
        report.protected_splits += r.protected_split;
        report.cavity_tets += r.cavity_tets;
        break;
      case InsertStatus::kDuplicate:
        ++report.duplicates;
        break;
      case InsertStatus::kOutside:
        ++report.outside;
        break;
      case InsertStatus::kRegionInterface:
        ++report.region_interface;
        break;
      case InsertStatus::kNotIsolated:
        ++report.not_isolated;
        break;
      case InsertStatus::kFlat:
        ++report.flat;
        break;
    }
  }
  return report;
}

InsertReport insert_points(TetMesh& mesh, const std::vector<double>& points, InsertMethod method,
                           int32_t* first_node, const OptimizeOptions& lsoi_options) {
  const int32_t first = append_nodes(mesh, points);
  if (first_node) *first_node = first;
  std::vector<int32_t> nodes(points.size() / 3);
  std::iota(nodes.begin(), nodes.end(), first);
  return insert_nodes(mesh, nodes, method, lsoi_options);
}

}  // namespace tetmesh
