#include "sizing/cone_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_set>

#include "common/status.hpp"
#include "sizing/rasterize.hpp"

namespace tetmesh::sizing {
namespace {

constexpr int32_t kLeafSources = 8;

double distance(const double a[3], const double b[3]) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double box_distance(const double lo[3], const double hi[3], const double p[3]) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double e = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

}  // namespace

ConeField::ConeField(std::vector<Source> sources, double slope)
    : sources_(std::move(sources)), slope_(slope) {
  if (!(std::isfinite(slope) && slope >= 0.0))
    fail(Status::kInvalidArgument, "cone field: the slope must be finite and >= 0");
  if (sources_.empty()) fail(Status::kInvalidArgument, "cone field: no sources");
  if (sources_.size() > static_cast<size_t>(INT32_MAX / 2))
    fail(Status::kInvalidArgument, "cone field: more than 2^30 sources");
  smallest_ = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < sources_.size(); ++i) {
    const Source& s = sources_[i];
    if (!(std::isfinite(s.x[0]) && std::isfinite(s.x[1]) && std::isfinite(s.x[2]) &&
          std::isfinite(s.h) && s.h > 0.0))
      fail(Status::kInvalidArgument,
           "cone field: source " + std::to_string(i) + " is not finite or has size <= 0");
    smallest_ = std::min(smallest_, s.h);
  }
  nodes_.reserve(2 * sources_.size() / kLeafSources + 2);
  build(0, static_cast<int32_t>(sources_.size()));
  for (int a = 0; a < 3; ++a) {
    lo_[a] = nodes_[0].lo[a];
    hi_[a] = nodes_[0].hi[a];
  }
}

int32_t ConeField::build(int32_t begin, int32_t end) {
  const auto id = static_cast<int32_t>(nodes_.size());
  nodes_.push_back({});
  Node n;
  n.begin = begin;
  n.end = end;
  n.hmin = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    n.lo[a] = std::numeric_limits<double>::infinity();
    n.hi[a] = -n.lo[a];
  }
  for (int32_t i = begin; i < end; ++i) {
    n.hmin = std::min(n.hmin, sources_[i].h);
    for (int a = 0; a < 3; ++a) {
      n.lo[a] = std::min(n.lo[a], sources_[i].x[a]);
      n.hi[a] = std::max(n.hi[a], sources_[i].x[a]);
    }
  }
  if (end - begin > kLeafSources) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (n.hi[a] - n.lo[a] > n.hi[axis] - n.lo[axis]) axis = a;
    const int32_t mid = begin + (end - begin) / 2;
    std::nth_element(sources_.begin() + begin, sources_.begin() + mid, sources_.begin() + end,
                     [axis](const Source& a, const Source& b) { return a.x[axis] < b.x[axis]; });
    n.left = build(begin, mid);
    n.right = build(mid, end);
  }
  nodes_[id] = n;
  return id;
}

double ConeField::value(const double p[3], double bound, int32_t hint, int32_t* which) const {
  double best = bound;
  int32_t best_source = -1;
  if (hint >= 0 && static_cast<size_t>(hint) < sources_.size()) {
    const double c = sources_[hint].h + slope_ * distance(p, sources_[hint].x);
    if (c < best) {
      best = c;
      best_source = hint;
    }
  }
  // Depth-first, nearer bound first; a fixed stack suffices (the tree is balanced).
  int32_t stack[128];
  double stack_bound[128];
  int top = 0;
  stack[top] = 0;
  stack_bound[top++] = nodes_[0].hmin + slope_ * box_distance(nodes_[0].lo, nodes_[0].hi, p);
  while (top > 0) {
    --top;
    if (stack_bound[top] >= best) continue;
    const Node& n = nodes_[stack[top]];
    if (n.left < 0) {
      for (int32_t i = n.begin; i < n.end; ++i) {
        const double c = sources_[i].h + slope_ * distance(p, sources_[i].x);
        if (c < best) {
          best = c;
          best_source = i;
        }
      }
      continue;
    }
    const Node& l = nodes_[n.left];
    const Node& r = nodes_[n.right];
    const double bl = l.hmin + slope_ * box_distance(l.lo, l.hi, p);
    const double br = r.hmin + slope_ * box_distance(r.lo, r.hi, p);
    // Push the farther child first so that the nearer one is searched first.
    if (bl <= br) {
      if (br < best) stack[top] = n.right, stack_bound[top++] = br;
      if (bl < best) stack[top] = n.left, stack_bound[top++] = bl;
    } else {
      if (bl < best) stack[top] = n.left, stack_bound[top++] = bl;
      if (br < best) stack[top] = n.right, stack_bound[top++] = br;
    }
  }
  if (which) *which = best_source;
  return best;
}

std::vector<ConeField::Source> surface_sources(const double* xyz, size_t nnodes,
                                               const int32_t* tris, size_t ntris, double hmin,
                                               double hmax) {
  std::vector<double> size = node_edge_lengths(xyz, nnodes, tris, ntris);
  std::vector<uint8_t> used(nnodes, 0);
  for (size_t i = 0; i < 3 * ntris; ++i) used[tris[i]] = 1;
  std::vector<ConeField::Source> out;
  out.reserve(nnodes + 3 * ntris);
  for (size_t v = 0; v < nnodes; ++v) {
    if (!used[v]) continue;
    size[v] = std::clamp(size[v], hmin, hmax > 0.0 ? hmax : size[v]);
    out.push_back({{xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]}, size[v]});
  }
  auto add = [&](const int32_t* n, double w0, double w1) {
    const double w2 = 1.0 - w0 - w1;
    ConeField::Source s;
    for (int a = 0; a < 3; ++a)
      s.x[a] = w0 * xyz[3 * n[0] + a] + w1 * xyz[3 * n[1] + a] + w2 * xyz[3 * n[2] + a];
    s.h = w0 * size[n[0]] + w1 * size[n[1]] + w2 * size[n[2]];
    out.push_back(s);
  };
  // Samples closer than the smallest size at the nodes (at most 256 a side).
  auto divisions = [&](double length, double h) {
    return static_cast<int>(std::clamp(std::ceil(length / h), 1.0, 256.0));
  };
  std::unordered_set<uint64_t> sampled_edges;
  sampled_edges.reserve(2 * ntris);
  for (size_t t = 0; t < ntris; ++t) {
    const int32_t* n = tris + 3 * t;
    const double* p[3] = {xyz + 3 * n[0], xyz + 3 * n[1], xyz + 3 * n[2]};
    const double smallest = std::min({size[n[0]], size[n[1]], size[n[2]]});
    double longest = 0.0;
    for (int c = 0; c < 3; ++c) {
      const int32_t a = n[c], b = n[(c + 1) % 3];
      const double length = distance(p[c], p[(c + 1) % 3]);
      longest = std::max(longest, length);
      const uint64_t key =
          (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
      if (!sampled_edges.insert(key).second) continue;
      const int m = divisions(length, std::min(size[a], size[b]));
      const int32_t edge[3] = {a, b, a};
      for (int i = 1; i < m; ++i) {
        const double t = static_cast<double>(i) / m;
        add(edge, 1.0 - t, t);
      }
    }
    const int m = std::min(64, divisions(longest, smallest));
    for (int i = 1; i < m; ++i)
      for (int j = 1; i + j < m; ++j)
        add(n, static_cast<double>(i) / m, static_cast<double>(j) / m);
  }
  return out;
}

}  // namespace tetmesh::sizing
