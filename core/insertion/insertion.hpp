// Point insertion into a TetMesh (seed §2.5.1).
//  - Bowyer-Watson: the cavity of tets whose circumsphere contains the point (exact insphere
//    with symbolic perturbation, so cospherical lattices work), grown from the located tets
//    across unprotected faces only, shrunk until every cavity face is seen from the point,
//    then re-filled with tets joining the point to the cavity faces.
//  - Lawson split: the tet (1-4), face (2-6) or edge (n-2n) holding the point is split.
//    A protected (tagged boundary) face or edge through the point is split into pieces that
//    keep its tag. LSOI = split followed by the convergence cycle (core/optimize).
// Nodes are inserted by id: a node must exist and be isolated (node_tet == -1); see
// bounding_box_mesh and TetMesh::add_nodes.
#pragma once

#include <cstdint>
#include <vector>

#include "insertion/point_location.hpp"
#include "mesh/tet_mesh.hpp"
#include "optimize/optimize.hpp"

namespace tetmesh {

enum class InsertStatus : int {
  kInserted = 0,
  kDuplicate = 1,        // the point equals node `duplicate_of`: not inserted
  kOutside = 2,          // in no tet of the mesh: not inserted
  kRegionInterface = 3,  // on a face or edge between two regions: not inserted
  kNotIsolated = 4,      // the node already has tets (or is out of range): not inserted
  kFlat = 5,  // with require_float_positive: a new tet would not be positive in floating point
};

struct InsertResult {
  InsertStatus status = InsertStatus::kInserted;
  Location where = Location::kOutside;  // where the point was found
  int32_t duplicate_of = -1;
  int cavity_tets = 0;           // tets removed
  int new_tets = 0;              // tets created
  int dropped_tets = 0;          // Bowyer-Watson: dropped from the cavity to keep it star-shaped
  bool protected_split = false;  // split a protected face/edge (Bowyer-Watson falls back to it)
  bool located_by_scan = false;
};

enum class InsertMethod : int { kBowyerWatson = 0, kSplit = 1, kLsoi = 2 };

// Options of the cycle LSOI runs after each split; the seed's threshold is 0.8 on cost.
OptimizeOptions lsoi_default_options();

// Holds the walk state and the reusable cavity buffers: no allocation per insertion once
// the buffers have grown. The mesh must outlive the inserter.
class PointInserter {
 public:
  explicit PointInserter(TetMesh& mesh) : mesh_(mesh) {}

  InsertResult insert_bowyer_watson(int32_t node);
  InsertResult insert_split(int32_t node);
  InsertResult insert_lsoi(int32_t node, const OptimizeOptions& options);
  InsertResult insert(int32_t node, InsertMethod method,
                      const OptimizeOptions& lsoi_options = lsoi_default_options());

  // Where the next walk starts (the last insertion's tets by default).
  void set_hint(int32_t tet) { hint_ = tet; }

  // Bowyer-Watson also drops cavity tets whose new tet would not be positive in floating
  // point (TetMesh::check's sign), and refuses the point (kFlat) if a tet holding it would
  // make one. Off by default: an exactly positive but rounded-flat tet among the surface
  // nodes is what boundary recovery flips away; points inserted after it must not make one.
  bool require_float_positive = false;

 private:
  bool prepare(int32_t node, InsertResult& result, PointLocation& loc);
  // Tets whose closure holds the located point; false if a protected face or edge holds it.
  bool collect_seeds(const PointLocation& loc, bool cross_protected);
  void split_located(int32_t node, const PointLocation& loc, InsertResult& result);
  void clear_marks();

  TetMesh& mesh_;
  PointLocator locator_;
  int32_t hint_ = -1;
  std::vector<uint8_t> mark_;    // per tet slot: 1 in cavity, 2 tested and rejected
  std::vector<int32_t> marked_;  // slots with a non-zero mark
  std::vector<int32_t> cavity_, new_tet_nodes_, new_slots_;
  int seed_count_ = 0;  // cavity_[0..seed_count_) hold the point
  std::vector<int32_t> split_tris_, split_tags_;
};

struct InsertReport {
  int64_t inserted = 0, duplicates = 0, outside = 0, region_interface = 0, not_isolated = 0,
          flat = 0;
  int64_t protected_splits = 0, scans = 0;
  int64_t cavity_tets = 0;  // summed
};

// A Biased Randomized Insertion Order: rounds of doubling size in random membership, each
// sorted along a Morton curve, so walks are short and the expected cavity size stays O(1).
std::vector<int32_t> brio_order(const TetMesh& mesh, const std::vector<int32_t>& nodes,
                                uint32_t seed = 1);

// Inserts the given isolated nodes in BRIO order.
InsertReport insert_nodes(TetMesh& mesh, const std::vector<int32_t>& nodes, InsertMethod method,
                          const OptimizeOptions& lsoi_options = lsoi_default_options());

// Appends the points (3 doubles each) as nodes (TetMesh::add_nodes) and inserts them;
// *first_node receives the id of the first appended point when not null.
InsertReport insert_points(TetMesh& mesh, const std::vector<double>& points,
                           InsertMethod method = InsertMethod::kBowyerWatson,
                           int32_t* first_node = nullptr,
                           const OptimizeOptions& lsoi_options = lsoi_default_options());

}  // namespace tetmesh
