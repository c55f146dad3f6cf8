#include "generation/pseudo_tiling.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/status.hpp"

namespace tetmesh::generation {

namespace {

// A point on the doubled lattice (leaf centres of the finest level land on odd coordinates).
struct LatticePoint {
  uint32_t c[3];
  double side;  // world side of the smallest leaf that emitted it
  uint8_t is_centre;
};

// True when the highest set bit of a is below the highest set bit of b.
bool msb_less(uint32_t a, uint32_t b) { return a < b && a < (a ^ b); }

}  // namespace

bool morton_less(const uint32_t a[3], const uint32_t b[3]) {
  // The axis with the highest differing bit decides; on a tie z outranks y outranks x.
  int axis = 2;
  uint32_t top = a[2] ^ b[2];
  for (int k = 1; k >= 0; --k) {
    const uint32_t diff = a[k] ^ b[k];
    if (msb_less(top, diff)) {
      top = diff;
      axis = k;
    }
  }
  return a[axis] < b[axis];
}

PseudoTiling pseudo_tiling_points(const Octree& tree, const KeepFunction& keep,
                                  const PseudoTilingOptions& options) {
  const std::vector<int32_t> leaves = tree.leaves();
  const auto top = uint32_t(uint64_t(2) << tree.max_depth());  // upper faces, doubled units
  std::vector<LatticePoint> points;
  points.reserve(2 * leaves.size());
  PseudoTiling out;
  out.root = tree.root();
  for (int32_t leaf : leaves) {
    const Octree::Node& n = tree.nodes()[size_t(leaf)];
    const uint32_t s = tree.lattice_side(n.level);  // = half the side in doubled units
    const double side = tree.world_side(n.level);
    const uint32_t x = 2 * n.x, y = 2 * n.y, z = 2 * n.z;
    points.push_back(LatticePoint{{x, y, z}, side, 0});
    points.push_back(LatticePoint{{x + s, y + s, z + s}, side, 1});
    if (options.all_corners ||
        (options.close_upper_faces && (x + 2 * s == top || y + 2 * s == top || z + 2 * s == top))) {
      for (uint32_t k = 1; k < 8; ++k) {
        const uint32_t c[3] = {x + (k & 1) * 2 * s, y + (k >> 1 & 1) * 2 * s,
                               z + (k >> 2 & 1) * 2 * s};
        if (options.all_corners || c[0] == top || c[1] == top || c[2] == top) {
          points.push_back(LatticePoint{{c[0], c[1], c[2]}, side, 0});
        }
      }
    }
    out.stats.depth = std::max(out.stats.depth, int(n.level));
  }
  out.stats.leaves = int64_t(leaves.size());
  for (const Octree::Node& n : tree.nodes()) {
    if (n.first_child < 0) continue;
    const Octree::Origin why = tree.nodes()[size_t(n.first_child)].origin;
    (why == Octree::Origin::kBalance ? out.stats.balance_splits : out.stats.sizing_splits)++;
  }

  std::sort(points.begin(), points.end(),
            [](const LatticePoint& a, const LatticePoint& b) { return morton_less(a.c, b.c); });
  // Exact deduplication on the integer coordinates; a shared point keeps the smallest side.
  size_t distinct = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (distinct > 0 && std::equal(points[i].c, points[i].c + 3, points[distinct - 1].c)) {
      points[distinct - 1].side = std::min(points[distinct - 1].side, points[i].side);
    } else {
      points[distinct++] = points[i];
    }
  }
  points.resize(distinct);
  out.stats.candidates = int64_t(distinct);

  out.xyz.reserve(3 * distinct);
  out.leaf_side.reserve(distinct);
  out.is_centre.reserve(distinct);
  for (const LatticePoint& q : points) {
    double p[3];
    tree.to_world(0.5 * q.c[0], 0.5 * q.c[1], 0.5 * q.c[2], p);
    if (keep && !keep(p)) {
      ++out.stats.dropped;
      continue;
    }
    out.xyz.insert(out.xyz.end(), p, p + 3);
    out.leaf_side.push_back(q.side);
    out.is_centre.push_back(q.is_centre);
  }
  return out;
}

PseudoTiling pseudo_tiling(const double lo[3], const double hi[3], const SizingFunction& h,
                           const KeepFunction& keep, const PseudoTilingOptions& options) {
  const OctreeRoot root = cubic_root(lo, hi, options.margin);
  const Octree tree = Octree::build(root, h, options.octree);
  return pseudo_tiling_points(tree, keep, options);
}

KeepFunction keep_inside_away_from_surface(std::function<bool(const double p[3])> inside,
                                           std::function<double(const double p[3])> distance,
                                           SizingFunction h, double fraction) {
  if (!inside || !distance || !h || !(fraction >= 0)) {
    fail(Status::kInvalidArgument,
         "keep_inside_away_from_surface: needs inside, distance, h and a fraction >= 0");
  }
  // The last point whose side and distance were both computed. The ball of that radius
  // around it holds no surface, so a point q at gap g from it is on its side when g < d, and
  // d - g <= distance(q) <= d + g. Along the Morton order the next point is usually a leaf
  // side away, so most points far from the surface need neither query (S09: two thirds of
  // the filter's time were the closest-point queries, the rest the inside tests). The bounds
  // keep a relative margin of 1e-9 over the rounding of the distances, so the answers are
  // the plain test's.
  struct Known {
    double p[3] = {0, 0, 0};
    double distance = -1;  // < 0: none yet
    bool inside = false;
  };
  return [inside = std::move(inside), distance = std::move(distance), h = std::move(h), fraction,
          known = Known{}](const double p[3]) mutable {
    if (known.distance > 0) {
      const double dx = p[0] - known.p[0], dy = p[1] - known.p[1], dz = p[2] - known.p[2];
      const double gap = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double margin = 1e-9 * (known.distance + gap);
      if (gap + margin < known.distance) {  // on the known point's side
        if (!known.inside) return false;
        const double need = fraction * h(p);
        if (known.distance - gap - margin >= need) return true;
        if (known.distance + gap + margin < need) return false;
        const double d = distance(p);
        known = Known{{p[0], p[1], p[2]}, d, true};
        return d >= need;
      }
    }
    const bool in = inside(p);
    // An outside point's distance is measured too, so that the outside points after it can
    // skip both queries.
    const double d = distance(p);
    known = Known{{p[0], p[1], p[2]}, d, in};
    return in && d >= fraction * h(p);
  };
}

}  // namespace tetmesh::generation
