#include "generation/octree.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "common/status.hpp"

namespace tetmesh::generation {

OctreeRoot cubic_root(const double lo[3], const double hi[3], double margin) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || hi[k] < lo[k]) {
      fail(Status::kInvalidArgument, "cubic_root: the box [lo, hi] is empty or not finite");
    }
  }
  if (!(margin >= 0) || !std::isfinite(margin)) {
    fail(Status::kInvalidArgument, "cubic_root: margin must be finite and >= 0");
  }
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
  if (extent == 0) extent = 1;
  OctreeRoot root;
  root.side = extent * (1 + 2 * margin);
  for (int k = 0; k < 3; ++k) root.origin[k] = 0.5 * (lo[k] + hi[k]) - 0.5 * root.side;
  return root;
}

Octree::Octree(const OctreeRoot& root, int max_depth) : root_(root), max_depth_(max_depth) {
  if (max_depth < 1 || max_depth > kMaxDepth) {
    fail(Status::kInvalidArgument, "octree: max_depth = " + std::to_string(max_depth) +
                                       " is outside 1.." + std::to_string(kMaxDepth));
  }
  if (!(root.side > 0) || !std::isfinite(root.side) || !std::isfinite(root.origin[0]) ||
      !std::isfinite(root.origin[1]) || !std::isfinite(root.origin[2])) {
    fail(Status::kInvalidArgument, "octree: the root must have a finite origin and side > 0");
  }
  nodes_.push_back(Node{0, 0, 0, -1, -1, 0, Origin::kRoot});
}

void Octree::to_world(double lx, double ly, double lz, double p[3]) const {
  const double unit = root_.side / extent();
  p[0] = root_.origin[0] + lx * unit;
  p[1] = root_.origin[1] + ly * unit;
  p[2] = root_.origin[2] + lz * unit;
}

void Octree::centre(const Node& node, double p[3]) const {
  const double half = 0.5 * double(lattice_side(node.level));
  to_world(node.x + half, node.y + half, node.z + half, p);
}

void Octree::box(const Node& node, double lo[3], double hi[3]) const {
  const double side = double(lattice_side(node.level));
  to_world(node.x, node.y, node.z, lo);
  to_world(node.x + side, node.y + side, node.z + side, hi);
}

void Octree::check_leaf_budget(int64_t max_leaves) const {
  if (leaf_count_ + 7 > max_leaves) {
    fail(Status::kOutOfMemory, "octree: more than max_leaves = " + std::to_string(max_leaves) +
                                   " leaves; raise hmin or lower max_depth");
  }
  if (nodes_.size() + 8 > size_t(INT32_MAX)) {
    fail(Status::kOutOfMemory, "octree: more than 2^31 nodes");
  }
}

void Octree::split(int32_t node, Origin origin) {
  const Node parent = nodes_[size_t(node)];
  if (parent.first_child >= 0 || parent.level >= max_depth_) {
    fail(Status::kInternal, "octree: split of a non-leaf or finest-level node");
  }
  const uint32_t half = lattice_side(parent.level + 1);
  const auto first = int32_t(nodes_.size());
  for (uint32_t k = 0; k < 8; ++k) {
    nodes_.push_back(Node{parent.x + (k & 1) * half, parent.y + (k >> 1 & 1) * half,
                          parent.z + (k >> 2 & 1) * half, -1, node, uint8_t(parent.level + 1),
                          origin});
  }
  nodes_[size_t(node)].first_child = first;
  leaf_count_ += 7;
}

int32_t Octree::find_leaf(uint32_t x, uint32_t y, uint32_t z) const {
  int32_t at = 0;
  while (nodes_[size_t(at)].first_child >= 0) {
    const Node& n = nodes_[size_t(at)];
    const uint32_t half = lattice_side(n.level + 1);
    const int k = int(x - n.x >= half) | int(y - n.y >= half) << 1 | int(z - n.z >= half) << 2;
    at = n.first_child + k;
  }
  return at;
}

std::vector<int32_t> Octree::leaves() const {
  std::vector<int32_t> out;
  out.reserve(size_t(leaf_count_));
  std::vector<int32_t> stack{0};
  while (!stack.empty()) {
    const int32_t at = stack.back();
    stack.pop_back();
    const int32_t child = nodes_[size_t(at)].first_child;
    if (child < 0) {
      out.push_back(at);
    } else {
      for (int k = 7; k >= 0; --k) stack.push_back(child + k);  // child 0 pops first
    }
  }
  return out;
}

int64_t Octree::refine(const SizingFunction& h, double factor, int64_t max_leaves,
                       const BoxFunction& outside_domain) {
  std::vector<int32_t> all = leaves();
  return refine(h, factor, max_leaves, outside_domain, std::move(all));
}

int64_t Octree::refine(const SizingFunction& h, double factor, int64_t max_leaves,
                       const BoxFunction& outside_domain, std::vector<int32_t> worklist) {
  if (!(factor > 0) || !std::isfinite(factor)) {
    fail(Status::kInvalidArgument, "octree: leaf_size_factor must be finite and > 0");
  }
  int64_t splits = 0;
  while (!worklist.empty()) {
    const int32_t at = worklist.back();
    worklist.pop_back();
    const Node n = nodes_[size_t(at)];
    if (n.first_child >= 0 || n.level >= max_depth_) continue;
    double c[3];
    centre(n, c);
    const double target = h(c);
    if (!(target > 0)) {
      std::ostringstream msg;
      msg << "sizing field gives h = " << target << " at (" << c[0] << ", " << c[1] << ", " << c[2]
          << "); h must be > 0";
      fail(Status::kInvalidArgument, msg.str());
    }
    if (world_side(n.level) > factor * target) {
      if (outside_domain) {
        double lo[3], hi[3];
        box(n, lo, hi);
        if (outside_domain(lo, hi)) continue;
      }
      check_leaf_budget(max_leaves);
      split(at, Origin::kSizing);
      const int32_t first = nodes_[size_t(at)].first_child;
      for (int k = 0; k < 8; ++k) worklist.push_back(first + k);
      ++splits;
    }
  }
  return splits;
}

int64_t Octree::balance(int64_t max_leaves, std::vector<int32_t>* created) {
  // Balanced 2:1 over the 26 neighbours <=> every split node P has its 26 same-size
  // neighbour cells as nodes (a coarser leaf touching P touches one of P's children). So one
  // check per split node rather than per leaf. Finest first: the splits made for level k
  // nodes are of nodes coarser than k, checked at their own (later) stage, and only refine.
  std::vector<std::vector<int32_t>> split_by_level(size_t(max_depth_) + 1);
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].first_child >= 0) split_by_level[nodes_[i].level].push_back(int32_t(i));
  }
  const int64_t limit = int64_t(extent());
  int64_t splits = 0;
  for (int level = max_depth_ - 1; level >= 1; --level) {
    const std::vector<int32_t>& stage = split_by_level[size_t(level)];
    for (size_t i = 0; i < stage.size(); ++i) {  // stage does not grow during its own pass
      const int32_t self = stage[i];
      const Node n = nodes_[size_t(self)];
      const int64_t s = lattice_side(level);
      for (int d = 0; d < 27; ++d) {
        if (d == 13) continue;  // (0, 0, 0): the node itself
        const int64_t q[3] = {n.x + (d % 3 - 1) * s, n.y + (d / 3 % 3 - 1) * s,
                              n.z + (d / 9 - 1) * s};
        if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= limit || q[1] >= limit || q[2] >= limit) {
          continue;
        }
        // Up to the first ancestor holding q (usually a level or two), then down to `level`.
        int32_t at = self;
        for (;;) {
          const Node& a = nodes_[size_t(at)];
          const int64_t side = lattice_side(a.level);
          if (q[0] >= a.x && q[1] >= a.y && q[2] >= a.z && q[0] - a.x < side && q[1] - a.y < side &&
              q[2] - a.z < side) {
            break;
          }
          at = a.parent;
        }
        while (nodes_[size_t(at)].level < level) {
          if (nodes_[size_t(at)].first_child < 0) {
            check_leaf_budget(max_leaves);
            split(at, Origin::kBalance);
            ++splits;
            split_by_level[nodes_[size_t(at)].level].push_back(at);
            if (created) {
              for (int k = 0; k < 8; ++k) created->push_back(nodes_[size_t(at)].first_child + k);
            }
          }
          const Node& m = nodes_[size_t(at)];
          const uint32_t half = lattice_side(m.level + 1);
          const int k =
              int(q[0] - m.x >= half) | int(q[1] - m.y >= half) << 1 | int(q[2] - m.z >= half) << 2;
          at = m.first_child + k;
        }
      }
    }
  }
  return splits;
}

Octree Octree::build(const OctreeRoot& root, const SizingFunction& h,
                     const OctreeOptions& options) {
  if (!h) fail(Status::kInvalidArgument, "octree: no sizing function");
  if (options.max_leaves < 1) fail(Status::kInvalidArgument, "octree: max_leaves must be >= 1");
  Octree tree(root, options.max_depth);
  tree.refine(h, options.leaf_size_factor, options.max_leaves, options.outside_domain);
  for (;;) {
    std::vector<int32_t> created;
    if (tree.balance(options.max_leaves, &created) == 0) break;
    if (tree.refine(h, options.leaf_size_factor, options.max_leaves, options.outside_domain,
                    std::move(created)) == 0) {
      break;
    }
  }
  return tree;
}

}  // namespace tetmesh::generation
