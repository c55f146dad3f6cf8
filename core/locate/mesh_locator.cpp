// MeshLocator: walk, BVH fallback and nearest hull point (see mesh_locator.hpp).
#include "locate/mesh_locator.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "common/morton.hpp"
#include "common/status.hpp"

namespace tetmesh::locate {
namespace {

// A walk longer than this costs more than the BVH query it tries to save.
constexpr int kAutoWalkSteps = 48;

// Barycentrics of point x in triangle (a, b, c) (x on or near its plane), clamped to the
// triangle and summing to 1.
std::array<double, 3> triangle_bary(const double* x, const double* a, const double* b,
                                    const double* c) {
  const Vec3 e0 = load(b) - load(a), e1 = load(c) - load(a), d = load(x) - load(a);
  const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1);
  const double d20 = dot(d, e0), d21 = dot(d, e1);
  const double denom = d00 * d11 - d01 * d01;
  if (!(denom > 0)) return {1.0, 0.0, 0.0};  // degenerate triangle: its first node
  double v = (d11 * d20 - d01 * d21) / denom, w = (d00 * d21 - d01 * d20) / denom;
  v = std::clamp(v, 0.0, 1.0);
  w = std::clamp(w, 0.0, 1.0);
  if (v + w > 1) {
    const double s = v + w;
    v /= s;
    w /= s;
  }
  return {1.0 - v - w, v, w};
}

}  // namespace

MeshLocator::MeshLocator(const TetMesh& mesh, bool with_tagged_surfaces) {
  const int32_t slots = mesh.tet_slot_count();
  std::vector<int32_t> index(static_cast<size_t>(slots), -1);
  int32_t count = 0;
  for (int32_t t = 0; t < slots; ++t)
    if (mesh.tet_alive(t)) index[static_cast<size_t>(t)] = count++;
  if (count == 0) fail(Status::kInvalidArgument, "mesh locator: the mesh has no tets");
  xyz_ = mesh.coordinates();
  tets_.resize(4 * static_cast<size_t>(count));
  neighbors_.resize(4 * static_cast<size_t>(count));
  for (int32_t t = 0; t < slots; ++t) {
    const int32_t i = index[static_cast<size_t>(t)];
    if (i < 0) continue;
    for (int f = 0; f < 4; ++f) {
      tets_[4 * static_cast<size_t>(i) + f] = mesh.tet(t)[f];
      const int32_t code = mesh.neighbor(t, f);
      neighbors_[4 * static_cast<size_t>(i) + f] = code < 0 ? -1 : index[code / 4];
      const bool hull = code < 0;
      const bool tagged = with_tagged_surfaces && mesh.face_is_boundary(t, f) &&
                          (hull || index[code / 4] > i);  // an interior face once
      if (!hull && !tagged) continue;
      const int32_t tri[3] = {mesh.tet(t)[kLocalFaceNodes[f][0]],
                              mesh.tet(t)[kLocalFaceNodes[f][1]],
                              mesh.tet(t)[kLocalFaceNodes[f][2]]};
      const int32_t owner = 4 * i + f;
      if (hull) {
        hull_.tris.insert(hull_.tris.end(), tri, tri + 3);
        hull_.owner.push_back(owner);
      }
      if (tagged) {
        Surface& s = tagged_[mesh.face_tag(t, f)];
        s.tris.insert(s.tris.end(), tri, tri + 3);
        s.owner.push_back(owner);
      }
    }
  }
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (const int32_t v : tets_)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], node(v)[k]);
      hi[k] = std::max(hi[k], node(v)[k]);
    }
  diagonal_ = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
  // The edge length of a regular tet of the mean volume: the scale of one walk step.
  double volume = 0;
  for (int32_t t = 0; t < count; ++t) {
    const int32_t* v = tet(t);
    volume += std::fabs(orient3d(node(v[0]), node(v[1]), node(v[2]), node(v[3]))) / 6;
  }
  step_length_ = std::cbrt(6 * std::sqrt(2.0) * volume / count);
  for (int k = 0; k < 3; ++k) lo_[k] = lo[k];
  extent_ = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

// The BVHs are built on first use (std::call_once: safe from several threads): a transfer
// between close meshes may never need one, and the builds are most of a locator's cost.
const TetLocator& MeshLocator::tet_bvh() const {
  // Isolated: a thread waiting inside the build must not pick up another run of
  // locate_many, which would re-enter this call_once.
  std::call_once(bvh_once_, [this] {
    tbb::this_task_arena::isolate([this] {
      bvh_ = std::make_unique<TetLocator>(xyz_.data(), xyz_.size() / 3, tets_.data(),
                                          tets_.size() / 4);
    });
    bvh_built_.store(true, std::memory_order_release);
  });
  return *bvh_;
}

const SurfaceBvh& MeshLocator::surface_bvh(const Surface& s) const {
  std::call_once(s.once, [this, &s] {
    tbb::this_task_arena::isolate([this, &s] {
      s.bvh = std::make_unique<SurfaceBvh>(xyz_.data(), xyz_.size() / 3, s.tris.data(),
                                           s.tris.size() / 3);
    });
  });
  return *s.bvh;
}

MeshLocator::~MeshLocator() = default;

std::array<double, 4> MeshLocator::bary(const double* p, int32_t t) const {
  const int32_t* v = tet(t);
  const double *a = node(v[0]), *b = node(v[1]), *c = node(v[2]), *d = node(v[3]);
  const double total = orient3d(a, b, c, d);
  if (total == 0) return {-1, -1, -1, -1};  // a flat tet holds nothing
  return {orient3d(p, b, c, d) / total, orient3d(a, p, c, d) / total, orient3d(a, b, p, d) / total,
          orient3d(a, b, c, p) / total};
}

bool MeshLocator::walk(const double* p, int32_t start, int max_steps, Location& out,
                       int64_t* steps_taken) const {
  int32_t t = start;
  for (int step = 0; step < max_steps; ++step) {
    if (steps_taken) ++*steps_taken;
    const std::array<double, 4> b = bary(p, t);
    int worst = 0;
    for (int f = 1; f < 4; ++f)
      if (b[f] < b[worst]) worst = f;
    if (b[worst] >= -kTolerance) {
      out = {t, b, 0.0};
      return true;
    }
    // Across the face opposite the most negative coordinate: p lies beyond it.
    const int32_t next = neighbors_[4 * static_cast<size_t>(t) + worst];
    if (next < 0) return false;
    t = next;
  }
  return false;
}

Location MeshLocator::nearest_on_hull(const double* p) const {
  const ClosestPoint c = surface_bvh(hull_).closest(p);
  const int32_t code = hull_.owner[static_cast<size_t>(c.triangle)];
  const int32_t t = code / 4, f = code % 4;
  const int32_t* tri = &hull_.tris[3 * static_cast<size_t>(c.triangle)];
  const std::array<double, 3> tb =
      triangle_bary(c.point.data(), node(tri[0]), node(tri[1]), node(tri[2]));
  Location out;
  out.tet = t;
  out.bary = {0, 0, 0, 0};
  for (int j = 0; j < 3; ++j) out.bary[kLocalFaceNodes[f][j]] = tb[j];
  out.distance = c.distance;
  return out;
}

Location MeshLocator::locate(const double* p, int32_t hint) const {
  Location out;
  if (hint >= 0 && hint < tet_count() && walk(p, hint, kAutoWalkSteps, out)) return out;
  const TetHit hit = tet_bvh().locate(p, kTolerance);
  if (hit.tet >= 0) return {hit.tet, hit.bary, 0.0};
  return nearest_on_hull(p);
}

void MeshLocator::locate_many(size_t n, const double* xyz, Location* out,
                              LocateStrategy strategy) const {
  if (strategy != LocateStrategy::kAuto || n < kSortAbove) {
    locate_run(nullptr, 0, n, xyz, out, strategy, 4 * static_cast<int64_t>(tet_count()));
    return;
  }
  // A large batch in Morton order of the points: consecutive points are then close, and
  // the walk from the last hit wins over the BVH whatever order the caller had.
  std::vector<std::pair<uint64_t, size_t>> keys(n);
  const double scale = extent_ > 0 ? 1.0 / extent_ : 0.0;
  for (size_t i = 0; i < n; ++i) {
    uint64_t key = 0;
    for (int k = 0; k < 3; ++k)
      key |= morton_spread_bits(morton_quantize((xyz[3 * i + k] - lo_[k]) * scale)) << k;
    keys[i] = {key, i};
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = keys[i].second;
  // Runs of a fixed length, each walking from its own first point, in parallel: the answers
  // depend on the run boundaries only, never on the thread count.
  const size_t runs = (n + kRunLength - 1) / kRunLength;
  const int64_t per_run_limit =
      4 * static_cast<int64_t>(tet_count()) / static_cast<int64_t>(runs) + first_walk_budget();
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, runs, 1), [&](const tbb::blocked_range<size_t>& range) {
        for (size_t run = range.begin(); run < range.end(); ++run)
          locate_run(order.data(), run * kRunLength, std::min(n, (run + 1) * kRunLength), xyz, out,
                     strategy, per_run_limit);
      });
}

void MeshLocator::locate_run(const size_t* order, size_t begin, size_t end, const double* xyz,
                             Location* out, LocateStrategy strategy,
                             int64_t without_bvh_limit) const {
  int32_t last = -1;
  const double* previous = nullptr;
  // Steps walked while the BVH does not exist, up to without_bvh_limit: its build costs
  // about as much as 5 steps a tet.
  int64_t walked_without_bvh = 0;
  for (size_t r = begin; r < end; ++r) {
    const size_t i = order ? order[r] : r;
    const double* p = xyz + 3 * i;
    // A walk from the last hit with a budget that grows with the distance to the previous
    // point: a step costs a few orient3d, a BVH query some dozens of them.
    int32_t start = strategy == LocateStrategy::kBvhOnly ? -1 : last;
    int steps = strategy == LocateStrategy::kWalkFirst ? tet_count()
                : previous                             ? walk_budget(p, previous)
                                                       : 0;
    // A first failed walk costs the tet BVH's build (some 0.5 us a tet), so walks get a
    // budget of a few mesh diameters, the first one from the middle tet, up to a total of
    // about that cost; a transfer between meshes of one convex domain then never builds it.
    // (Not conditioned on whether the BVH exists: the answers must not depend on timing.)
    const bool no_bvh =
        strategy != LocateStrategy::kBvhOnly && walked_without_bvh < without_bvh_limit;
    if (no_bvh) {
      if (start < 0) start = tet_count() / 2;
      steps = std::max(steps, first_walk_budget());
    }
    previous = p;
    if (start >= 0 && steps > 0 &&
        walk(p, start, steps, out[i], no_bvh ? &walked_without_bvh : nullptr)) {
      last = out[i].tet;
      continue;
    }
    out[i] = locate(p);
    // An outside point's answer is the hull tet nearest to it: near the next point too.
    last = out[i].tet;
  }
}

int MeshLocator::first_walk_budget() const {
  return kAutoWalkSteps + static_cast<int>(8 * std::cbrt(static_cast<double>(tet_count())));
}

int MeshLocator::walk_budget(const double* p, const double* previous) const {
  const double d = norm(load(p) - load(previous));
  const double cap = kAutoWalkSteps + 2 * std::cbrt(static_cast<double>(tet_count()));
  return static_cast<int>(std::min(cap, 16 + 3 * d / step_length_));
}

SurfaceLocation MeshLocator::nearest_on_tag(int32_t tag, const double* p) const {
  const auto it = tagged_.find(tag);
  if (it == tagged_.end())
    fail(Status::kInternal, "mesh locator: no boundary triangle has tag " + std::to_string(tag));
  const Surface& s = it->second;
  const ClosestPoint c = surface_bvh(s).closest(p);
  SurfaceLocation out;
  const int32_t* tri = &s.tris[3 * static_cast<size_t>(c.triangle)];
  out.nodes = {tri[0], tri[1], tri[2]};
  out.bary = triangle_bary(c.point.data(), node(tri[0]), node(tri[1]), node(tri[2]));
  out.distance = c.distance;
  return out;
}

}  // namespace tetmesh::locate
