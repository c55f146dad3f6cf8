// Surface validation and feature detection. See surface_check.hpp.
#include "surface/surface_check.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "geometry/triangle_intersection.hpp"
#include "locate/surface_bvh.hpp"

namespace tetmesh::surface {
namespace {

// Collects the offenders of one kind of defect; the message names the first few.
class Offenders {
 public:
  Offenders(std::string what, size_t max_listed) : what_(std::move(what)), max_(max_listed) {}
  void add(const std::string& item) {
    if (count_ < max_) items_.push_back(item);
    ++count_;
  }
  size_t count() const { return count_; }
  // "3 open edges (used by one triangle): a, b, c" with "... and N more".
  void append_to(std::string& message) const {
    if (count_ == 0) return;
    if (!message.empty()) message += "; ";
    message += std::to_string(count_) + " " + what_ + ": ";
    for (size_t i = 0; i < items_.size(); ++i) message += (i ? ", " : "") + items_[i];
    if (count_ > items_.size())
      message += ", and " + std::to_string(count_ - items_.size()) + " more";
  }

 private:
  std::string what_;
  size_t max_;
  size_t count_ = 0;
  std::vector<std::string> items_;
};

[[noreturn]] void invalid(const std::string& message) {
  fail(Status::kInvalidMesh, "surface: " + message);
}

void throw_if_any(std::initializer_list<const Offenders*> kinds) {
  std::string message;
  for (const Offenders* k : kinds) k->append_to(message);
  if (!message.empty()) invalid(message);
}

struct UnionFind {
  std::vector<int64_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int64_t find(int64_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int64_t a, int64_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// One directed use of an edge by a triangle.
struct HalfEdge {
  int32_t lo, hi;  // node ids, lo < hi
  int32_t tri;
  bool forward;  // the triangle walks lo -> hi
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : tri < o.tri);
  }
};

struct Edge {
  int32_t lo, hi, t0, t1;  // the two triangles of a manifold edge
};

class Checker {
 public:
  Checker(const io::SurfaceData& s, const CheckOptions& o)
      : s_(s), o_(o), nn_(s.xyz.size() / 3), nt_(s.tris.size() / 3) {}

  SurfaceInfo run() {
    check_arrays();
    check_coordinates();
    check_triangles();
    check_edges();
    if (o_.manifold) check_vertices();
    SurfaceInfo info;
    find_shells(info);
    if (o_.self_intersections) check_self_intersections();
    find_features(info);
    return info;
  }

 private:
  std::string node(int64_t v) const { return std::to_string(v + o_.index_base); }
  std::string tri(int64_t t) const { return "triangle " + std::to_string(t + o_.index_base); }
  std::string edge(int32_t a, int32_t b) const { return "edge (" + node(a) + ", " + node(b) + ")"; }
  const double* x(int32_t v) const { return s_.xyz.data() + 3 * static_cast<size_t>(v); }
  const int32_t* t(size_t i) const { return s_.tris.data() + 3 * i; }

  void check_arrays() {
    if (s_.xyz.size() % 3 != 0) invalid("coordinate array size is not a multiple of 3");
    if (s_.tris.size() % 3 != 0) invalid("triangle array size is not a multiple of 3");
    if (nn_ > static_cast<size_t>(INT32_MAX) || nt_ > static_cast<size_t>(INT32_MAX) / 3) {
      invalid("too many nodes or triangles");
    }
    if (!s_.tri_tags.empty() && s_.tri_tags.size() != nt_) {
      invalid(std::to_string(s_.tri_tags.size()) + " triangle tags for " + std::to_string(nt_) +
              " triangles (must be 0 or equal)");
    }
    if (nt_ < 4) {
      invalid("a closed surface needs at least 4 triangles, this one has " + std::to_string(nt_));
    }
    if (nn_ < 4) {
      invalid("a closed surface needs at least 4 nodes, this one has " + std::to_string(nn_));
    }
  }

  void check_coordinates() {
    Offenders bad("nodes with non-finite or too large coordinates (|x| > 1e100)", o_.max_listed);
    for (size_t i = 0; i < s_.xyz.size(); i += 3) {
      const double* p = &s_.xyz[i];
      if (!(std::fabs(p[0]) <= kMaxAbsCoordinate && std::fabs(p[1]) <= kMaxAbsCoordinate &&
            std::fabs(p[2]) <= kMaxAbsCoordinate)) {
        std::ostringstream os;
        os.precision(3);
        os << "node " << node(static_cast<int64_t>(i / 3)) << " (" << p[0] << ", " << p[1] << ", "
           << p[2] << ")";
        bad.add(os.str());
      }
    }
    throw_if_any({&bad});
    for (int k = 0; k < 3; ++k) {
      double lo = s_.xyz[k], hi = s_.xyz[k];
      for (size_t i = 0; i < nn_; ++i) {
        lo = std::min(lo, s_.xyz[3 * i + k]);
        hi = std::max(hi, s_.xyz[3 * i + k]);
      }
      if (!(hi > lo)) {
        std::ostringstream os;
        os << "the bounding box has zero extent along "
           << "xyz"[k] << " (every node has "
           << "xyz"[k] << " = " << lo << "): the surface encloses no volume";
        invalid(os.str());
      }
    }
  }

  void check_triangles() {
    Offenders range("triangles with a node id out of range [" + node(0) + ", " +
                        node(static_cast<int64_t>(nn_)) + ")",
                    o_.max_listed);
    for (size_t i = 0; i < nt_; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (t(i)[k] < 0 || static_cast<size_t>(t(i)[k]) >= nn_) {
          range.add(tri(i) + " (node " + node(t(i)[k]) + ")");
          break;
        }
      }
    }
    throw_if_any({&range});
    Offenders repeated("degenerate triangles (a repeated node)", o_.max_listed);
    Offenders flat("degenerate triangles (zero area: collinear nodes)", o_.max_listed);
    for (size_t i = 0; i < nt_; ++i) {
      const int32_t* v = t(i);
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
        repeated.add(tri(i) + " (" + node(v[0]) + ", " + node(v[1]) + ", " + node(v[2]) + ")");
      } else if (geometry::collinear(x(v[0]), x(v[1]), x(v[2]))) {
        flat.add(tri(i) + " (" + node(v[0]) + ", " + node(v[1]) + ", " + node(v[2]) + ")");
      }
    }
    throw_if_any({&repeated, &flat});
  }

  void check_edges() {
    std::vector<HalfEdge> half;
    half.reserve(3 * nt_);
    for (size_t i = 0; i < nt_; ++i) {
      for (int k = 0; k < 3; ++k) {
        const int32_t a = t(i)[k], b = t(i)[(k + 1) % 3];
        half.push_back({std::min(a, b), std::max(a, b), static_cast<int32_t>(i), a < b});
      }
    }
    std::sort(half.begin(), half.end());
    Offenders open("open edges (used by one triangle)", o_.max_listed);
    Offenders nonmanifold("non-manifold edges (used by more than two triangles)", o_.max_listed);
    Offenders flipped("edges used twice in the same direction (inconsistent orientation)",
                      o_.max_listed);
    for (size_t i = 0; i < half.size();) {
      size_t j = i;
      while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
      const std::string e = edge(half[i].lo, half[i].hi);
      if (j - i == 1) {
        open.add(e + " of " + tri(half[i].tri));
      } else if (j - i > 2 && !o_.manifold) {
        // An interface between regions: a ridge, and it joins its triangles in one shell.
        for (size_t k = i + 1; k < j; ++k)
          junctions_.push_back({half[i].lo, half[i].hi, half[i].tri, half[k].tri});
      } else if (j - i > 2) {
        std::string list;
        for (size_t k = i; k < j && k < i + 4; ++k)
          list += (k > i ? ", " : "") + std::to_string(half[k].tri + o_.index_base);
        if (j - i > 4) list += ", ...";
        nonmanifold.add(e + " in " + std::to_string(j - i) + " triangles (" + list + ")");
      } else if (half[i].forward == half[i + 1].forward && o_.manifold) {
        flipped.add(e + " of " + tri(half[i].tri) + " and " + tri(half[i + 1].tri));
      } else {
        edges_.push_back({half[i].lo, half[i].hi, half[i].tri, half[i + 1].tri});
      }
      i = j;
    }
    throw_if_any({&open, &nonmanifold, &flipped});
  }

  // Each vertex's triangles must form one fan: corners (triangle, vertex) are joined across
  // every edge, and a vertex with more than one group of corners is pinched.
  void check_vertices() {
    UnionFind corners(3 * nt_);
    const auto corner = [&](int32_t tri_id, int32_t v) -> int64_t {
      const int32_t* w = t(static_cast<size_t>(tri_id));
      const int k = w[0] == v ? 0 : (w[1] == v ? 1 : 2);
      return 3 * static_cast<int64_t>(tri_id) + k;
    };
    for (const Edge& e : edges_) {
      corners.unite(corner(e.t0, e.lo), corner(e.t1, e.lo));
      corners.unite(corner(e.t0, e.hi), corner(e.t1, e.hi));
    }
    std::vector<int64_t> root_of(nn_, -1);
    std::vector<char> reported(nn_, 0);
    Offenders pinched("non-manifold nodes (their triangles form more than one fan)", o_.max_listed);
    for (size_t i = 0; i < nt_; ++i) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = t(i)[k];
        const int64_t r = corners.find(3 * static_cast<int64_t>(i) + k);
        if (root_of[v] < 0) {
          root_of[v] = r;
        } else if (root_of[v] != r && !reported[v]) {
          reported[v] = 1;
          pinched.add("node " + node(v));
        }
      }
    }
    throw_if_any({&pinched});
  }

  void find_shells(SurfaceInfo& info) {
    UnionFind shells(nt_);
    for (const Edge& e : edges_) shells.unite(e.t0, e.t1);
    for (const Edge& e : junctions_) shells.unite(e.t0, e.t1);
    info.shell_of_triangle.assign(nt_, -1);
    std::vector<int32_t> id(nt_, -1);
    for (size_t i = 0; i < nt_; ++i) {
      const int64_t r = shells.find(static_cast<int64_t>(i));
      if (id[r] < 0) id[r] = info.shells++;
      info.shell_of_triangle[i] = id[r];
    }
    // Signed volumes about the box centre (less cancellation than about the origin).
    double c[3] = {0, 0, 0};
    for (size_t i = 0; i < nn_; ++i) {
      for (int k = 0; k < 3; ++k) c[k] += s_.xyz[3 * i + k] / static_cast<double>(nn_);
    }
    info.shell_volume.assign(info.shells, 0.0);
    for (size_t i = 0; i < nt_; ++i) {
      info.shell_volume[info.shell_of_triangle[i]] +=
          tetmesh::orient3d(c, x(t(i)[0]), x(t(i)[1]), x(t(i)[2])) / 6.0;
    }
  }

  void check_self_intersections() {
    const locate::SurfaceBvh bvh(s_.xyz.data(), nn_, s_.tris.data(), nt_);
    Offenders crossing("pairs of intersecting triangles", o_.max_listed);
    for (const auto& [a, b] : bvh.overlapping_pairs()) {
      const double* pa[3] = {x(t(a)[0]), x(t(a)[1]), x(t(a)[2])};
      const double* pb[3] = {x(t(b)[0]), x(t(b)[1]), x(t(b)[2])};
      if (geometry::triangles_improperly_intersect(pa, t(a), pb, t(b))) {
        crossing.add("triangles " + std::to_string(a + o_.index_base) + " and " +
                     std::to_string(b + o_.index_base));
      }
    }
    throw_if_any({&crossing});
  }

  Vec3 unit_normal(int32_t i) const {
    const int32_t* v = t(static_cast<size_t>(i));
    const Vec3 n = cross(load(x(v[1])) - load(x(v[0])), load(x(v[2])) - load(x(v[0])));
    return (1.0 / norm(n)) * n;
  }

  void find_features(SurfaceInfo& info) {
    const double cos_limit = std::cos(o_.feature_angle_deg * (3.14159265358979323846 / 180.0));
    std::vector<std::vector<int32_t>> ridge_neighbours(nn_);
    for (const Edge& e : edges_) {
      const bool tags_differ = !s_.tri_tags.empty() && s_.tri_tags[e.t0] != s_.tri_tags[e.t1];
      if (tags_differ || dot(unit_normal(e.t0), unit_normal(e.t1)) < cos_limit) {
        info.ridges.push_back({e.lo, e.hi});
        ridge_neighbours[e.lo].push_back(e.hi);
        ridge_neighbours[e.hi].push_back(e.lo);
      }
    }
    for (size_t i = 0; i < junctions_.size(); ++i) {
      const Edge& e = junctions_[i];
      if (i > 0 && junctions_[i - 1].lo == e.lo && junctions_[i - 1].hi == e.hi) continue;
      info.ridges.push_back({e.lo, e.hi});
      ridge_neighbours[e.lo].push_back(e.hi);
      ridge_neighbours[e.hi].push_back(e.lo);
    }
    for (size_t v = 0; v < nn_; ++v) {
      const auto& nb = ridge_neighbours[v];
      bool corner = !nb.empty() && nb.size() != 2;
      if (nb.size() == 2) {  // a ridge passing through: a corner where it turns sharply
        const Vec3 p = load(x(static_cast<int32_t>(v)));
        const Vec3 d0 = load(x(nb[0])) - p, d1 = load(x(nb[1])) - p;
        corner = -dot(d0, d1) / (norm(d0) * norm(d1)) < cos_limit;
      }
      if (corner) info.corners.push_back(static_cast<int32_t>(v));
    }
  }

  const io::SurfaceData& s_;
  const CheckOptions& o_;
  size_t nn_, nt_;
  std::vector<Edge> edges_;      // the edges of two triangles, once each
  std::vector<Edge> junctions_;  // edges of more (manifold = false only): pairs of triangles
};

}  // namespace

SurfaceInfo check_surface(const io::SurfaceData& surface, const CheckOptions& options) {
  return Checker(surface, options).run();
}

}  // namespace tetmesh::surface
