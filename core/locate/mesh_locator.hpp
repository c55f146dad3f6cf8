// Point location in a TetMesh, with the answer for points outside: the nearest point of the
// mesh's hull. A snapshot of the mesh (coordinates, live tets in slot order, adjacency and
// boundary triangles are copied), immutable afterwards, so one locator serves any number of
// threads and outlives changes to the mesh it was built from.
//
// Two strategies, both decided in double precision: a walk through face adjacency from a
// hint tet (cheap when consecutive queries are close, e.g. nodes that are close in memory),
// and the Embree BVH of TetLocator (independent of any hint). locate_many sorts a large batch
// along a Morton curve, walks from the last hit and falls back to the BVH when the walk leaves
// the mesh or takes too many steps. The BVHs are built on first use.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "locate/surface_bvh.hpp"
#include "locate/tet_locator.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::locate {

struct Location {
  int32_t tet = -1;              // index among the live tets in slot order (never -1 on return)
  std::array<double, 4> bary{};  // of the point (inside) or of the nearest hull point (outside)
  double distance = 0;           // 0 inside (within the tolerance), else to the nearest hull point
};

// The nearest point of a set of boundary triangles.
struct SurfaceLocation {
  std::array<int32_t, 3> nodes{};  // the triangle's nodes
  std::array<double, 3> bary{};    // of the nearest point in that triangle
  double distance = 0;
};

enum class LocateStrategy {
  kAuto,       // a large batch is sorted along a Morton curve, then as kInOrder
  kInOrder,    // walk from the last hit (budget by distance), else the BVH
  kBvhOnly,    // the BVH for every point
  kWalkFirst,  // always walk from the last hit first, without a step limit (benchmarks)
};

class MeshLocator {
 public:
  // with_tagged_surfaces: also index the boundary triangles by tag, for nearest_on_tag.
  // Throws Error(kInvalidArgument) for a mesh without tets.
  explicit MeshLocator(const TetMesh& mesh, bool with_tagged_surfaces = false);
  ~MeshLocator();
  MeshLocator(const MeshLocator&) = delete;
  MeshLocator& operator=(const MeshLocator&) = delete;

  // The tet holding p (barycentrics >= -tolerance), searched by a walk from `hint` first
  // when hint >= 0; for a point in no tet, the hull point nearest to p.
  Location locate(const double* p, int32_t hint = -1) const;
  // n points (3n coordinates), answers in the order of the points (see LocateStrategy).
  void locate_many(size_t n, const double* xyz, Location* out,
                   LocateStrategy strategy = LocateStrategy::kAuto) const;

  // Whether some boundary triangle carries `tag` (needs with_tagged_surfaces).
  bool has_tag(int32_t tag) const { return tagged_.count(tag) != 0; }
  // The nearest point of p on the boundary triangles with `tag`; has_tag(tag) must hold.
  SurfaceLocation nearest_on_tag(int32_t tag, const double* p) const;

  int32_t tet_count() const { return static_cast<int32_t>(tets_.size() / 4); }
  const int32_t* tet(int32_t t) const { return &tets_[4 * static_cast<size_t>(t)]; }
  const double* node(int32_t v) const { return &xyz_[3 * static_cast<size_t>(v)]; }
  double diagonal() const { return diagonal_; }
  // Whether the tet BVH exists yet (it is built by the first query a walk cannot answer).
  bool tet_bvh_built() const { return bvh_built_.load(std::memory_order_acquire); }

  // Barycentric tolerance: a point whose smallest coordinate is >= -kTolerance is inside.
  static constexpr double kTolerance = 1e-12;
  // kAuto sorts batches of at least this many points.
  static constexpr size_t kSortAbove = 256;
  // kAuto locates a sorted batch in runs of this many points, in parallel.
  static constexpr size_t kRunLength = 16384;

 private:
  struct Surface {
    std::vector<int32_t> tris;   // 3 node ids a triangle
    std::vector<int32_t> owner;  // a tet having the triangle as a face
    mutable std::once_flag once;
    mutable std::unique_ptr<SurfaceBvh> bvh;  // built on first use
  };
  const TetLocator& tet_bvh() const;
  const SurfaceBvh& surface_bvh(const Surface& s) const;
  std::array<double, 4> bary(const double* p, int32_t t) const;
  // A walk of at most max_steps steps from tet `start`; false when it leaves the mesh.
  // steps_taken, when given, is incremented by the steps walked.
  bool walk(const double* p, int32_t start, int max_steps, Location& out,
            int64_t* steps_taken = nullptr) const;
  // Steps worth walking from the last hit at `previous` to p, rather than asking the BVH.
  int walk_budget(const double* p, const double* previous) const;
  // Points order[begin..end) (or begin..end when order is null) in that order, each walking
  // from the last one's answer.
  void locate_run(const size_t* order, size_t begin, size_t end, const double* xyz, Location* out,
                  LocateStrategy strategy, int64_t without_bvh_limit) const;
  // Steps worth walking to a batch's first point from the middle tet.
  int first_walk_budget() const;
  Location nearest_on_hull(const double* p) const;

  std::vector<double> xyz_;
  std::vector<int32_t> tets_;
  std::vector<int32_t> neighbors_;  // 4 a tet: neighbor index, -1 on the hull
  double diagonal_ = 0;
  double step_length_ = 0;                 // edge of a regular tet of the mean volume
  double lo_[3] = {0, 0, 0}, extent_ = 0;  // bounding box corner and largest extent
  mutable std::once_flag bvh_once_;
  mutable std::unique_ptr<TetLocator> bvh_;  // built on first use
  mutable std::atomic<bool> bvh_built_{false};
  Surface hull_;
  std::map<int32_t, Surface> tagged_;
};

}  // namespace tetmesh::locate
