#include "sizing/sizing_field.hpp"

#include <cmath>
#include <string>

#include "common/format.hpp"
#include "common/status.hpp"

namespace tetmesh::sizing {

void SizingField::evaluate(size_t n, const double* xyz, double* h) const {
  for (size_t i = 0; i < n; ++i) h[i] = size_at(xyz + 3 * i);
}

UniformSizing::UniformSizing(double h) : h_(h) {
  if (!(std::isfinite(h) && h > 0.0))
    fail(Status::kInvalidArgument,
         "uniform sizing: the size must be finite and > 0, got " + format_g(h));
}

double UniformSizing::size_at(const double*) const { return h_; }

void UniformSizing::evaluate(size_t n, const double*, double* h) const {
  for (size_t i = 0; i < n; ++i) h[i] = h_;
}

void validate(const SizingParams& p) {
  auto bad = [](const char* name, double v, const char* rule) {
    fail(Status::kInvalidArgument,
         std::string("sizing: ") + name + " = " + format_g(v) + " " + rule);
  };
  if (!(std::isfinite(p.hmin) && p.hmin >= 0.0)) bad("hmin", p.hmin, "must be finite and >= 0");
  if (!(std::isfinite(p.hmax) && p.hmax >= 0.0)) bad("hmax", p.hmax, "must be finite and >= 0");
  if (p.hmax > 0.0 && p.hmin > p.hmax) bad("hmin", p.hmin, "is larger than hmax");
  if (!(std::isfinite(p.hgrad) && p.hgrad >= 1.0)) bad("hgrad", p.hgrad, "must be finite and >= 1");
  if (!(std::isfinite(p.voxel_size) && p.voxel_size >= 0.0))
    bad("voxel_size", p.voxel_size, "must be finite and >= 0");
  if (p.max_voxels < 8 || p.max_voxels > (int64_t{1} << 30))
    bad("max_voxels", static_cast<double>(p.max_voxels), "must be in [8, 2^30]");
  if (p.threads < 0 || p.threads > 256)
    bad("threads", static_cast<double>(p.threads), "must be in [0, 256]");
}

}  // namespace tetmesh::sizing
