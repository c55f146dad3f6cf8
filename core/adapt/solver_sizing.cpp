#include "adapt/solver_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/format.hpp"
#include "common/geometry.hpp"
#include "common/status.hpp"
#include "sizing/dense_field.hpp"
#include "sizing/rasterize.hpp"

namespace tetmesh::adapt {

namespace {

constexpr int64_t kMargin = 2;  // voxels around the mesh's box, as the other builders

// Barycentric coordinates of p in the tet (a, b, c, d) of positive volume 6 v6.
void barycentric(const double* a, const double* b, const double* c, const double* d,
                 const double* p, double v6, double out[4]) {
  out[0] = orient3d(p, b, c, d) / v6;
  out[1] = orient3d(a, p, c, d) / v6;
  out[2] = orient3d(a, b, p, d) / v6;
  out[3] = 1.0 - out[0] - out[1] - out[2];
}

}  // namespace

std::shared_ptr<const sizing::VdbSizing> nodal_sizing(const TetMesh& mesh, const double* h,
                                                      sizing::SizingParams params) {
  sizing::validate(params);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double smallest = INFINITY, largest = 0;
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (!(std::isfinite(h[v]) && h[v] > 0))
      fail(Status::kInvalidArgument, "nodal sizing: the size of node " + std::to_string(v) +
                                         " is " + format_g(h[v]) +
                                         "; sizes must be finite and > 0");
    if (mesh.node_tet(v) < 0) continue;
    smallest = std::min(smallest, h[v]);
    largest = std::max(largest, h[v]);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.node(v)[k]);
      hi[k] = std::max(hi[k], mesh.node(v)[k]);
    }
  }
  if (!(largest > 0)) fail(Status::kInvalidArgument, "nodal sizing: the mesh has no tets");
  if (params.hmax == 0.0) params.hmax = std::max(largest, params.hmin);
  if (params.hmin > params.hmax)
    fail(Status::kInvalidArgument, "nodal sizing: hmin = " + format_g(params.hmin) +
                                       " is larger than hmax = " + format_g(params.hmax));
  smallest = std::clamp(smallest, params.hmin, params.hmax);
  params.voxel_size = sizing::choose_voxel_size(lo, hi, smallest, kMargin, params);
  sizing::DenseField field = sizing::make_dense_box(
      lo, hi, params.voxel_size, kMargin, static_cast<float>(params.hmax), params.max_voxels);
  const double dx = field.voxel_size;
  std::vector<uint8_t> covered(field.count(), 0);
  auto clamp = [&](double x) { return std::clamp(x, params.hmin, params.hmax); };
  // Linear interpolation at the voxel centres inside each tet.
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t)) continue;
    const int32_t* n = mesh.tet(t);
    const double *a = mesh.node(n[0]), *b = mesh.node(n[1]), *c = mesh.node(n[2]),
                 *d = mesh.node(n[3]);
    const double v6 = orient3d(a, b, c, d);
    if (!(v6 > 0)) continue;
    int64_t first[3], last[3];
    for (int k = 0; k < 3; ++k) {
      const double tlo = std::min({a[k], b[k], c[k], d[k]}),
                   thi = std::max({a[k], b[k], c[k], d[k]});
      first[k] = std::max<int64_t>(
          0, static_cast<int64_t>(std::ceil((tlo - field.offset[k]) / dx)) - field.lo[k]);
      last[k] = std::min<int64_t>(
          field.dims[k] - 1,
          static_cast<int64_t>(std::floor((thi - field.offset[k]) / dx)) - field.lo[k]);
    }
    for (int64_t k = first[2]; k <= last[2]; ++k)
      for (int64_t j = first[1]; j <= last[1]; ++j)
        for (int64_t i = first[0]; i <= last[0]; ++i) {
          const double p[3] = {field.offset[0] + dx * static_cast<double>(field.lo[0] + i),
                               field.offset[1] + dx * static_cast<double>(field.lo[1] + j),
                               field.offset[2] + dx * static_cast<double>(field.lo[2] + k)};
          double w[4];
          barycentric(a, b, c, d, p, v6, w);
          const double eps = -1e-12;
          if (w[0] < eps || w[1] < eps || w[2] < eps || w[3] < eps) continue;
          const size_t at = field.index(i, j, k);
          field.values[at] = static_cast<float>(
              clamp(w[0] * h[n[0]] + w[1] * h[n[1]] + w[2] * h[n[2]] + w[3] * h[n[3]]));
          covered[at] = 1;
        }
  }
  // Voxels around the nodes that no tet covers (outside a boundary): the nodes' sizes, so
  // trilinear sampling at the boundary does not reach the fill value.
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (mesh.node_tet(v) < 0) continue;
    int64_t base[3];
    for (int k = 0; k < 3; ++k)
      base[k] =
          static_cast<int64_t>(std::floor((mesh.node(v)[k] - field.offset[k]) / dx)) - field.lo[k];
    for (int corner = 0; corner < 8; ++corner) {
      const int64_t i = base[0] + (corner & 1), j = base[1] + (corner >> 1 & 1),
                    k = base[2] + (corner >> 2 & 1);
      if (i < 0 || j < 0 || k < 0 || i >= field.dims[0] || j >= field.dims[1] || k >= field.dims[2])
        continue;
      const size_t at = field.index(i, j, k);
      if (!covered[at])
        field.values[at] = std::min(field.values[at], static_cast<float>(clamp(h[v])));
    }
  }
  return sizing::VdbSizing::from_dense(std::move(field), params);
}

CallbackSizing::CallbackSizing(SizeCallback fn, void* user_data, const sizing::SizingParams& params)
    : fn_(fn), user_data_(user_data), params_(params) {
  sizing::validate(params);
  if (!fn) fail(Status::kInvalidArgument, "callback sizing: fn is null");
}

double CallbackSizing::size_at(const double p[3]) const {
  double h = 0;
  evaluate(1, p, &h);
  return h;
}

void CallbackSizing::evaluate(size_t n, const double* xyz, double* h) const {
  if (n == 0) return;
  fn_(static_cast<int64_t>(n), xyz, h, user_data_);
  const double top = params_.hmax > 0 ? params_.hmax : std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(h[i]) && h[i] > 0))
      fail(Status::kInvalidArgument,
           "callback sizing: the callback returned h = " + format_g(h[i]) + " at point (" +
               format_g(xyz[3 * i]) + ", " + format_g(xyz[3 * i + 1]) + ", " +
               format_g(xyz[3 * i + 2]) + "); sizes must be finite and > 0");
    h[i] = std::clamp(h[i], params_.hmin, top);
  }
}

double CallbackSizing::hmin() const { return params_.hmin; }
double CallbackSizing::hmax() const {
  return params_.hmax > 0 ? params_.hmax : std::numeric_limits<double>::infinity();
}

}  // namespace tetmesh::adapt
