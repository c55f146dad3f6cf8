#include "adapt/long_edges.hpp"

#include <algorithm>
#include <cmath>

#include "adapt/mesh_edges.hpp"

namespace tetmesh::adapt {

namespace {

// L of edge (a, b) at size h, computed as edge_ratios does (bit-identical).
double ratio_of(const TetMesh& mesh, int32_t a, int32_t b, double h) {
  const double *p = mesh.node(a), *q = mesh.node(b);
  const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz) / h;
}

}  // namespace

void LongEdgeSet::sort_edges() {
  std::sort(edges_.begin(), edges_.end(), [](const LongEdge& x, const LongEdge& y) {
    if (x.ratio != y.ratio) return x.ratio > y.ratio;
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
}

double LongEdgeSet::rebuild(const TetMesh& mesh, const sizing::SizingField& sizing) {
  ++rebuilds_;
  const std::vector<MeshEdge> all = unique_edges(mesh);
  const std::vector<double> ratios = edge_ratios(mesh, all, sizing);
  edges_.clear();
  double max = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    max = std::max(max, ratios[i]);
    if (ratios[i] > max_ratio_) edges_.push_back({all[i].a, all[i].b, all[i].tet, ratios[i]});
  }
  sort_edges();
  return max;
}

void LongEdgeSet::update(const TetMesh& mesh, const sizing::SizingField& sizing,
                         const std::vector<int32_t>& touched) {
  const int32_t nodes = mesh.node_count();
  if (dirty_.size() < static_cast<size_t>(nodes)) dirty_.resize(static_cast<size_t>(nodes), 0);
  if (smallest_tet_.size() < static_cast<size_t>(nodes))
    smallest_tet_.resize(static_cast<size_t>(nodes), -1);
  dirty_nodes_.clear();
  for (int32_t v : touched) {
    if (v < 0 || v >= nodes || dirty_[v]) continue;
    dirty_[v] = 1;
    dirty_nodes_.push_back(v);
  }
  auto clear_marks = [&] {
    for (int32_t v : dirty_nodes_) dirty_[v] = 0;
  };
  bool full = static_cast<double>(dirty_nodes_.size()) > rebuild_fraction_ * nodes;
  for (int32_t v : dirty_nodes_) full = full || (mesh.node_tet(v) >= 0 && mesh.node_nonmanifold(v));
  if (full) {
    clear_marks();
    rebuild(mesh, sizing);
    return;
  }
  // Entries at an untouched pair of nodes are still exact; the others are measured again.
  edges_.erase(std::remove_if(edges_.begin(), edges_.end(),
                              [&](const LongEdge& e) { return dirty_[e.a] || dirty_[e.b]; }),
               edges_.end());
  fresh_.clear();
  for (int32_t v : dirty_nodes_) {
    if (mesh.node_tet(v) < 0) continue;
    mesh.tets_around_node(v, star_, visited_);
    // The smallest tet per other node, as unique_edges keeps (a node-indexed slot, not a
    // sort of the star's (node, tet) pairs).
    others_.clear();
    for (int32_t t : star_) {
      const int32_t* n = mesh.tet(t);
      for (int k = 0; k < 4; ++k) {
        const int32_t w = n[k];
        // An edge between two touched nodes is measured once, from its larger node.
        if (w == v || (dirty_[w] && w < v)) continue;
        if (smallest_tet_[w] < 0) {
          others_.push_back(w);
          smallest_tet_[w] = t;
        } else {
          smallest_tet_[w] = std::min(smallest_tet_[w], t);
        }
      }
    }
    for (int32_t w : others_) {
      fresh_.push_back({std::min(v, w), std::max(v, w), smallest_tet_[w], 0});
      smallest_tet_[w] = -1;
    }
  }
  clear_marks();
  mid_.resize(3 * fresh_.size());
  h_.resize(fresh_.size());
  for (size_t i = 0; i < fresh_.size(); ++i)
    edge_midpoint(mesh, fresh_[i].a, fresh_[i].b, &mid_[3 * i]);
  sizing.evaluate(fresh_.size(), mid_.data(), h_.data());
  for (size_t i = 0; i < fresh_.size(); ++i) {
    LongEdge& e = fresh_[i];
    e.ratio = ratio_of(mesh, e.a, e.b, h_[i]);
    if (e.ratio > max_ratio_) edges_.push_back(e);
  }
  sort_edges();
}

}  // namespace tetmesh::adapt
