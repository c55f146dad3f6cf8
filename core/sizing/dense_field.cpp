#include "sizing/dense_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "common/status.hpp"

namespace tetmesh::sizing {

DenseField make_dense_box(const double lo[3], const double hi[3], double dx, int64_t margin,
                          float fill, int64_t max_voxels) {
  if (!(std::isfinite(dx) && dx > 0.0))
    fail(Status::kInvalidArgument, "sizing: voxel size must be finite and > 0");
  DenseField f;
  f.voxel_size = dx;
  double count = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(lo[a]) && std::isfinite(hi[a]) && lo[a] <= hi[a]))
      fail(Status::kInvalidArgument, "sizing: the box to rasterize is empty or not finite");
    const double first = std::floor(lo[a] / dx) - static_cast<double>(margin);
    const double last = std::ceil(hi[a] / dx) + static_cast<double>(margin);
    count *= last - first + 1.0;
    if (count > static_cast<double>(max_voxels))
      fail(Status::kInvalidArgument,
           "sizing: voxel size " + std::to_string(dx) + " needs more than max_voxels = " +
               std::to_string(max_voxels) + " voxels; use a larger voxel size or budget");
    f.lo[a] = static_cast<int64_t>(first);
    f.dims[a] = static_cast<int64_t>(last - first) + 1;
  }
  f.values.assign(f.count(), fill);
  return f;
}

void splat_min(DenseField& f, const double p[3], float h) {
  int64_t base[3];
  for (int a = 0; a < 3; ++a) {
    const double x = (p[a] - f.offset[a]) / f.voxel_size;
    base[a] = static_cast<int64_t>(std::floor(x)) - f.lo[a];
  }
  for (int c = 0; c < 8; ++c) {
    const int64_t i = base[0] + (c & 1), j = base[1] + ((c >> 1) & 1), k = base[2] + (c >> 2);
    if (i < 0 || j < 0 || k < 0 || i >= f.dims[0] || j >= f.dims[1] || k >= f.dims[2]) continue;
    float& v = f.values[f.index(i, j, k)];
    v = std::min(v, h);
  }
}

void grade(DenseField& f, double hgrad) {
  const size_t n = f.count();
  if (n == 0) return;
  if (n > static_cast<size_t>(INT32_MAX))  // sources are stored as 32-bit voxel indices
    fail(Status::kInvalidArgument, "sizing: more than 2^31 voxels to grade");
  const double slope = (hgrad - 1.0) * f.voxel_size;  // per unit of index distance
  const float top = *std::max_element(f.values.begin(), f.values.end());
  std::vector<int32_t> source(n);
  using Entry = std::pair<float, int32_t>;
  std::vector<Entry> heap;
  for (size_t v = 0; v < n; ++v) {
    source[v] = static_cast<int32_t>(v);
    if (f.values[v] < top) heap.emplace_back(f.values[v], static_cast<int32_t>(v));
  }
  const std::greater<Entry> later;  // min-heap on the value
  std::make_heap(heap.begin(), heap.end(), later);
  const int64_t nx = f.dims[0], ny = f.dims[1], nz = f.dims[2];
  auto coords = [&](int64_t v, int64_t c[3]) {
    c[0] = v % nx;
    c[1] = (v / nx) % ny;
    c[2] = v / (nx * ny);
  };
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [value, v] = heap.back();
    heap.pop_back();
    if (value > f.values[v]) continue;  // stale entry: lowered since it was pushed
    const int32_t s = source[v];
    int64_t cv[3], cs[3];
    coords(v, cv);
    coords(s, cs);
    const double hv = f.values[v], hs = f.values[s];
    for (int64_t dz = -1; dz <= 1; ++dz) {
      const int64_t k = cv[2] + dz;
      if (k < 0 || k >= nz) continue;
      for (int64_t dy = -1; dy <= 1; ++dy) {
        const int64_t j = cv[1] + dy;
        if (j < 0 || j >= ny) continue;
        for (int64_t dx = -1; dx <= 1; ++dx) {
          const int64_t i = cv[0] + dx;
          if (i < 0 || i >= nx || (dx == 0 && dy == 0 && dz == 0)) continue;
          const size_t m = f.index(i, j, k);
          // Cone from the neighbour's own value, and from the voxel its value came from.
          const double step =
              hv + slope * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          const double ex = static_cast<double>(i - cs[0]), ey = static_cast<double>(j - cs[1]),
                       ez = static_cast<double>(k - cs[2]);
          const double cone = hs + slope * std::sqrt(ex * ex + ey * ey + ez * ez);
          const bool from_source = cone <= step;
          const auto candidate = static_cast<float>(from_source ? cone : step);
          if (candidate < f.values[m]) {
            f.values[m] = candidate;
            source[m] = from_source ? s : v;
            heap.emplace_back(candidate, static_cast<int32_t>(m));
            std::push_heap(heap.begin(), heap.end(), later);
          }
        }
      }
    }
  }
}

}  // namespace tetmesh::sizing
