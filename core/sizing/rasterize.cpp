#include "sizing/rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/format.hpp"
#include "common/status.hpp"

namespace tetmesh::sizing {
namespace {

constexpr int64_t kMargin = 2;

void bounding_box(const double* xyz, size_t n, double lo[3], double hi[3]) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -lo[a];
  }
  for (size_t v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) {
      const double x = xyz[3 * v + a];
      if (!std::isfinite(x))
        fail(Status::kInvalidArgument, "sizing: coordinate " + std::to_string(a) + " of point " +
                                           std::to_string(v) + " is not finite");
      lo[a] = std::min(lo[a], x);
      hi[a] = std::max(hi[a], x);
    }
}

double box_voxels(const double lo[3], const double hi[3], double dx, int64_t margin) {
  double count = 1.0;
  for (int a = 0; a < 3; ++a)
    count *=
        std::ceil(hi[a] / dx) - std::floor(lo[a] / dx) + 2.0 * static_cast<double>(margin) + 1.0;
  return count;
}

}  // namespace

std::vector<double> node_edge_lengths(const double* xyz, size_t nnodes, const int32_t* tris,
                                      size_t ntris) {
  std::vector<double> sum(nnodes, 0.0);
  std::vector<int32_t> count(nnodes, 0);
  for (size_t t = 0; t < ntris; ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t v = tris[3 * t + c];
      if (v < 0 || static_cast<size_t>(v) >= nnodes)
        fail(Status::kInvalidArgument, "sizing: triangle " + std::to_string(t) + " has node id " +
                                           std::to_string(v) + " out of range [0, " +
                                           std::to_string(nnodes) + ")");
    }
    for (int c = 0; c < 3; ++c) {
      const int32_t a = tris[3 * t + c], b = tris[3 * t + (c + 1) % 3];
      const double* pa = xyz + 3 * a;
      const double* pb = xyz + 3 * b;
      const double len =
          std::sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
                    (pa[2] - pb[2]) * (pa[2] - pb[2]));
      sum[a] += len;
      sum[b] += len;
      ++count[a];
      ++count[b];
    }
  }
  for (size_t v = 0; v < nnodes; ++v) sum[v] = count[v] > 0 ? sum[v] / count[v] : 0.0;
  return sum;
}

double choose_voxel_size(const double lo[3], const double hi[3], double hsmall, int64_t margin,
                         const SizingParams& params) {
  if (params.voxel_size > 0.0) return params.voxel_size;
  double dx = hsmall / 2.0;
  if (!(dx > 0.0)) {  // no size information: one voxel per hundredth of the box's extent
    dx = 0.0;
    for (int a = 0; a < 3; ++a) dx = std::max(dx, (hi[a] - lo[a]) / 100.0);
    if (!(dx > 0.0)) dx = 1.0;
  }
  while (box_voxels(lo, hi, dx, margin) > static_cast<double>(params.max_voxels)) dx *= 1.05;
  return dx;
}

DenseField rasterize_surface(const double* xyz, size_t nnodes, const int32_t* tris, size_t ntris,
                             SizingParams& params) {
  validate(params);
  if (ntris == 0) fail(Status::kInvalidArgument, "sizing: the surface has no triangles");
  std::vector<double> node_size = node_edge_lengths(xyz, nnodes, tris, ntris);
  double lo[3], hi[3];
  bounding_box(xyz, nnodes, lo, hi);
  const double diagonal =
      std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (double h : node_size)
    if (h > 0.0) {
      smallest = std::min(smallest, h);
      largest = std::max(largest, h);
    }
  if (!(largest > 0.0)) fail(Status::kInvalidArgument, "sizing: every surface edge has length 0");
  if (params.hmax == 0.0) params.hmax = std::max(diagonal / 5.0, std::max(largest, params.hmin));
  for (double& h : node_size) h = std::clamp(h, params.hmin, params.hmax);
  smallest = std::clamp(smallest, params.hmin, params.hmax);
  params.voxel_size = choose_voxel_size(lo, hi, smallest, kMargin, params);
  const double dx = params.voxel_size;
  DenseField field =
      make_dense_box(lo, hi, dx, kMargin, static_cast<float>(params.hmax), params.max_voxels);
  for (size_t t = 0; t < ntris; ++t) {
    const int32_t* tri = tris + 3 * t;
    const double* p[3] = {xyz + 3 * tri[0], xyz + 3 * tri[1], xyz + 3 * tri[2]};
    double longest = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double* a = p[c];
      const double* b = p[(c + 1) % 3];
      longest = std::max(longest,
                         std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                   (a[2] - b[2]) * (a[2] - b[2])));
    }
    const int m = std::max(1, static_cast<int>(std::ceil(longest / (0.5 * dx))));
    for (int i = 0; i <= m; ++i)
      for (int j = 0; i + j <= m; ++j) {
        const double w0 = static_cast<double>(i) / m, w1 = static_cast<double>(j) / m;
        const double w2 = 1.0 - w0 - w1;
        double q[3];
        for (int a = 0; a < 3; ++a) q[a] = w0 * p[0][a] + w1 * p[1][a] + w2 * p[2][a];
        const double h = w0 * node_size[tri[0]] + w1 * node_size[tri[1]] + w2 * node_size[tri[2]];
        splat_min(field, q, static_cast<float>(h));
      }
  }
  return field;
}

DenseField rasterize_points(const double* xyz, const double* sizes, size_t npoints,
                            SizingParams& params) {
  validate(params);
  if (npoints == 0) fail(Status::kInvalidArgument, "sizing: no points with sizes given");
  double lo[3], hi[3];
  bounding_box(xyz, npoints, lo, hi);
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (size_t v = 0; v < npoints; ++v) {
    if (!(std::isfinite(sizes[v]) && sizes[v] > 0.0))
      fail(Status::kInvalidArgument, "sizing: the size of point " + std::to_string(v) + " is " +
                                         format_g(sizes[v]) + "; sizes must be finite and > 0");
    smallest = std::min(smallest, sizes[v]);
    largest = std::max(largest, sizes[v]);
  }
  if (params.hmax == 0.0) params.hmax = std::max(largest, params.hmin);
  smallest = std::clamp(smallest, params.hmin, params.hmax);
  params.voxel_size = choose_voxel_size(lo, hi, smallest, kMargin, params);
  DenseField field = make_dense_box(lo, hi, params.voxel_size, kMargin,
                                    static_cast<float>(params.hmax), params.max_voxels);
  for (size_t v = 0; v < npoints; ++v)
    splat_min(field, xyz + 3 * v,
              static_cast<float>(std::clamp(sizes[v], params.hmin, params.hmax)));
  return field;
}

}  // namespace tetmesh::sizing
