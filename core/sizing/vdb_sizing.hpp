// A sizing field stored as a sparse OpenVDB float grid of target edge lengths, sampled with
// trilinear interpolation. Implemented in vdb_sizing.cpp, the one translation unit that
// includes OpenVDB (its headers cost ~17 s and 0.9 GB to compile per file).
//
// Built once, immutable afterwards, and safe to sample from any number of threads: size_at()
// keeps one grid accessor per thread (thread_local, keyed by the field's id), evaluate() makes
// one accessor for the whole batch.
//
// A single grid (from_dense, from_points, read, and from_surface without grading): voxels
// whose value is below hmax are stored (active); the rest of the graded box is the
// background value hmax. Outside the graded box (the data's bounding box plus 2 voxels) the
// field grows from the box's boundary: h(p) = min(hmax, h(q) + (hgrad - 1)|p - q|), q the
// nearest point of the box, so there is no jump to hmax (slope there <= sqrt(2)(hgrad - 1)).
// Building (rasterize, clamp to [hmin, hmax], grade) happens on a dense box of at most
// params.max_voxels voxels (default 2^23): the voxel size is half the smallest size, made
// coarser until the box fits. Inside the box, for any x, y:
//   |h(x) - h(y)| <= (hgrad - 1)(|x - y| + sqrt(3) voxel)
// (exact between voxel centres; trilinear interpolation adds the voxel term).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sizing/dense_field.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::sizing {

struct Voxel {
  int32_t i = 0, j = 0, k = 0;  // grid index
  float h = 0.0f;
  bool operator==(const Voxel& o) const { return i == o.i && j == o.j && k == o.k && h == o.h; }
};

class VdbSizing final : public SizingField {
 public:
  struct Impl;  // defined in vdb_sizing.cpp

  // From a dense box: values clamped to [hmin, hmax] (hmax = 0: the box's largest value)
  // and graded when params.grade. Throws Error(kInvalidArgument) naming the voxel when a
  // value is <= 0 or NaN.
  static std::shared_ptr<const VdbSizing> from_dense(DenseField field, SizingParams params);

  // The default field of a closed surface: its local edge length at the surface, graded
  // away from it with hgrad; hmax defaults to max(bbox diagonal / 5, largest local edge
  // length). Graded with hgrad > 1 (params.multi_level, no voxel_size given) it is a sparse
  // multi-level grid of the exact graded field (cone_field.hpp): voxels of h/3 to h/1.5
  // wherever h < hmax, so a domain far larger than its finest triangles (a farfield around
  // a wing) costs voxels in proportion to the surface, not the box; max_voxels bounds each
  // level; write() stores every level, read() gives it back. Else a single grid rasterized on a
  // dense box (rasterize_surface).
  static std::shared_ptr<const VdbSizing> from_surface(const double* xyz, size_t nnodes,
                                                       const int32_t* tris, size_t ntris,
                                                       SizingParams params = {});

  // Sizes at points (e.g. the nodes of a mesh, from a solver's error estimator), splatted
  // into the grid (min over the points around a voxel) and graded; hmax defaults to the
  // largest size.
  static std::shared_ptr<const VdbSizing> from_points(const double* xyz, const double* sizes,
                                                      size_t npoints, SizingParams params = {});

  // A .vdb file holding a float grid named "size" with a uniform-scale (and translate)
  // transform. Its active values and background must be finite and > 0; hmax defaults to
  // the background. When grading, the active box grows by the distance over which the
  // smallest value reaches hmax, within max_voxels. Throws Error(kIoError) with a message
  // naming the file and what is wrong.
  static std::shared_ptr<const VdbSizing> read(const std::string& path, SizingParams params = {});

  // Writes the grid as a float grid named "size" (metadata: hmin, hgrad). Error(kIoError)
  // naming the file on failure.
  void write(const std::string& path) const;

  ~VdbSizing() override;
  VdbSizing(const VdbSizing&) = delete;
  VdbSizing& operator=(const VdbSizing&) = delete;

  // Non-finite points, and points more than 2^30 voxels away, get hmax.
  double size_at(const double p[3]) const override;
  void evaluate(size_t n, const double* xyz, double* h) const override;
  double hmin() const override;
  double hmax() const override;
  double hgrad() const override;  // infinity for an ungraded field without hgrad metadata

  double voxel_size() const;          // the finest level's for a multi-level field
  size_t active_voxels() const;       // over all levels
  size_t levels() const;              // 1 for a single grid
  std::vector<Voxel> voxels() const;  // the active voxels (finest level), sorted by (i, j, k)

  // size_at() with a fresh accessor per call (no per-thread cache): for the benchmark.
  double size_at_uncached(const double p[3]) const;

 private:
  explicit VdbSizing(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

namespace detail {
// Test support: writes a grid named `name` of the given kind holding `voxels` (values cast)
// over `background`, so tests can make bad .vdb files without including OpenVDB.
enum class GridKind { kFloat, kDouble, kInt32, kFloatSheared };
void write_test_grid(const std::string& path, const std::string& name, GridKind kind,
                     const std::vector<Voxel>& voxels, float background, double voxel_size);
}  // namespace detail

}  // namespace tetmesh::sizing
