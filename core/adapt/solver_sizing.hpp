// Sizing fields from solver data.
//  - nodal_sizing: a size per node of a mesh (an error estimator's output) becomes an OpenVDB
//    grid: the sizes are interpolated linearly over each tet at the voxel centres inside it
//    (voxels just outside the mesh take the size of the nearest nodes), clamped to
//    [hmin, hmax] and graded with hgrad (VdbSizing::from_dense).
//  - CallbackSizing: h from a user function fn(n, xyz, h, user_data), checked on each call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "mesh/tet_mesh.hpp"
#include "sizing/sizing_field.hpp"
#include "sizing/vdb_sizing.hpp"

namespace tetmesh::adapt {

// h[v] for every node v of the mesh. Throws Error(kInvalidArgument) naming the node when a
// size is <= 0 or not finite, and for bad params.
std::shared_ptr<const sizing::VdbSizing> nodal_sizing(const TetMesh& mesh, const double* h,
                                                      sizing::SizingParams params);

using SizeCallback = void (*)(int64_t n, const double* xyz, double* h, void* user_data);

// Calls fn for every batch. Values are clamped to [hmin, hmax] of params (when set);
// a value <= 0 or NaN throws Error(kInvalidArgument) naming the point. hgrad() is the
// params' hgrad, which the callback is trusted to satisfy. Thread safety is the callback's.
class CallbackSizing final : public sizing::SizingField {
 public:
  CallbackSizing(SizeCallback fn, void* user_data, const sizing::SizingParams& params);
  double size_at(const double p[3]) const override;
  void evaluate(size_t n, const double* xyz, double* h) const override;
  double hmin() const override;
  double hmax() const override;
  double hgrad() const override { return params_.hgrad; }

 private:
  SizeCallback fn_;
  void* user_data_;
  sizing::SizingParams params_;
};

}  // namespace tetmesh::adapt
