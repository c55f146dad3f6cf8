#include "sizing/dense_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "common/format.hpp"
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
           "sizing: voxel size " + format_g(dx) + " needs more than max_voxels = " +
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
  const auto [low_it, top_it] = std::minmax_element(f.values.begin(), f.values.end());
  const double low = *low_it;
  const float top = *top_it;
  // A bucket queue (Dial's algorithm) in place of a heap: bucket b holds voxels whose value
  // lies in [low + b w, low + (b + 1) w), w = one voxel step of the slope. Within a bucket
  // the order is free; a voxel lowered again is simply queued again and expanded once per
  // value (label correcting), so the result is the same as with a strict priority order.
  const double width = slope > 0.0 ? slope : 1.0;
  const double span = (static_cast<double>(top) - low) / width;
  const size_t nbuckets = static_cast<size_t>(std::min(span, 1e7)) + 1;
  auto bucket_of = [&](float value) {
    const double b = (static_cast<double>(value) - low) / width;
    return static_cast<size_t>(std::min(std::max(b, 0.0), static_cast<double>(nbuckets - 1)));
  };
  std::vector<int32_t> source(n);
  std::vector<float> expanded(n, -1.0f);  // the value a voxel was last expanded with
  std::vector<std::vector<int32_t>> buckets(nbuckets);
  for (size_t v = 0; v < n; ++v) {
    source[v] = static_cast<int32_t>(v);
    if (f.values[v] < top) buckets[bucket_of(f.values[v])].push_back(static_cast<int32_t>(v));
  }
  const int64_t nx = f.dims[0], ny = f.dims[1], nz = f.dims[2];
  auto coords = [&](int64_t v, int64_t c[3]) {
    c[0] = v % nx;
    c[1] = (v / nx) % ny;
    c[2] = v / (nx * ny);
  };
  // The 26 neighbour steps' lengths, by (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1): the same
  // values the loop would compute, once.
  double step_length[27];
  for (int q = 0; q < 27; ++q) {
    const int dx = q % 3 - 1, dy = (q / 3) % 3 - 1, dz = q / 9 - 1;
    step_length[q] = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
  }
  for (size_t b = 0; b < nbuckets; ++b) {
    // The bucket can grow while it is processed (values lowered into it).
    for (size_t e = 0; e < buckets[b].size(); ++e) {
      const int32_t v = buckets[b][e];
      const float value = f.values[v];
      if (value == expanded[v] || bucket_of(value) != b) continue;  // done, or queued lower
      expanded[v] = value;
      const int32_t s = source[v];
      int64_t cv[3], cs[3];
      coords(v, cv);
      coords(s, cs);
      const double hv = value, hs = f.values[s];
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
            const double step = hv + slope * step_length[(dz + 1) * 9 + (dy + 1) * 3 + (dx + 1)];
            const double ex = static_cast<double>(i - cs[0]), ey = static_cast<double>(j - cs[1]),
                         ez = static_cast<double>(k - cs[2]);
            const double cone = hs + slope * std::sqrt(ex * ex + ey * ey + ez * ez);
            const bool from_source = cone <= step;
            const auto candidate = static_cast<float>(from_source ? cone : step);
            // Only a real improvement (beyond float rounding) is propagated again:
            // rounding-level changes would otherwise re-sweep whole regions.
            if (candidate < f.values[m] * (1.0f - 4e-7f)) {
              f.values[m] = candidate;
              source[m] = from_source ? s : v;
              buckets[std::max(b, bucket_of(candidate))].push_back(static_cast<int32_t>(m));
            }
          }
        }
      }
    }
    std::vector<int32_t>().swap(buckets[b]);
  }
}

}  // namespace tetmesh::sizing
