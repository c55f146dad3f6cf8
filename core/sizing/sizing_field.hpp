// Target edge length fields h(x) that drive mesh generation and adaptation.
//
// A SizingField is immutable once built: size_at() and evaluate() are const and safe to call
// from any number of threads at once, so one field can back a C handle shared across threads.
// Every field reports the bounds of the values it returns (hmin, hmax) and the gradation it
// satisfies (hgrad: |h(x) - h(y)| <= (hgrad - 1) |x - y|).
#pragma once

#include <cstddef>
#include <cstdint>

namespace tetmesh::sizing {

class SizingField {
 public:
  virtual ~SizingField() = default;

  // The target edge length at p (world coordinates), > 0 and finite for every p.
  virtual double size_at(const double p[3]) const = 0;
  // h[i] = size_at(xyz + 3 i) for i < n. Fields override it when a batch is cheaper.
  virtual void evaluate(size_t n, const double* xyz, double* h) const;

  virtual double hmin() const = 0;   // no value returned is smaller
  virtual double hmax() const = 0;   // no value returned is larger
  virtual double hgrad() const = 0;  // gradation factor g >= 1 the field satisfies
};

// h(x) = h everywhere (hmin = hmax = h, hgrad = 1).
class UniformSizing final : public SizingField {
 public:
  // Throws Error(kInvalidArgument) unless h is finite and > 0.
  explicit UniformSizing(double h);
  double size_at(const double p[3]) const override;
  void evaluate(size_t n, const double* xyz, double* h) const override;
  double hmin() const override { return h_; }
  double hmax() const override { return h_; }
  double hgrad() const override { return 1.0; }

 private:
  double h_;
};

// Options shared by the grid-based fields (VdbSizing). 0 means "choose".
struct SizingParams {
  double hmin = 0.0;   // floor of every value (0: no floor beyond the data)
  double hmax = 0.0;   // cap, and the value outside the grid (0: per builder, see vdb_sizing.hpp)
  double hgrad = 1.3;  // gradation factor g >= 1, like MMG's -hgrad
  bool grade = true;   // enforce h(x) <= h(y) + (g - 1)|x - y| on the grid
  double voxel_size = 0.0;                // 0: chosen by the builder
  int64_t max_voxels = int64_t{1} << 23;  // bound on the voxels of the working box
  // VdbSizing::from_surface: the sparse multi-level grid of the exact graded field (when
  // graded with hgrad > 1 and no voxel_size is given); false: the single dense-box grid.
  bool multi_level = true;
  // Threads of the multi-level build (0: the hardware concurrency, at most 8). The grid is
  // the same for any count.
  int threads = 0;
};

// Throws Error(kInvalidArgument) naming the parameter when a value is out of range
// (negative or NaN sizes, hmin > hmax, hgrad < 1, max_voxels < 8).
void validate(const SizingParams& params);

}  // namespace tetmesh::sizing
