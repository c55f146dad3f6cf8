#include "insertion/bounding_box.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/status.hpp"
#include "geometry/predicates.hpp"

namespace tetmesh {

TetMesh bounding_box_mesh(const std::vector<double>& points, double margin, BoxSplit split) {
  if (points.size() % 3 != 0)
    fail(Status::kInvalidArgument, "point array length is not a multiple of 3");
  if (!(margin > 0) || !std::isfinite(margin))
    fail(Status::kInvalidArgument, "bounding box margin must be finite and > 0");
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  const size_t n = points.size() / 3;
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double x = points[3 * i + k];
      if (!std::isfinite(x))
        fail(Status::kInvalidArgument,
             "point " + std::to_string(i) + " has a non-finite coordinate");
      lo[k] = i == 0 ? x : std::min(lo[k], x);
      hi[k] = i == 0 ? x : std::max(hi[k], x);
    }
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(extent > 0)) extent = 1;
  const double gap = margin * extent;
  std::vector<double> xyz;
  xyz.reserve(3 * (kBoxCornerCount + n));
  for (int c = 0; c < kBoxCornerCount; ++c)
    for (int k = 0; k < 3; ++k) xyz.push_back((c >> k) & 1 ? hi[k] + gap : lo[k] - gap);
  xyz.insert(xyz.end(), points.begin(), points.end());
  std::vector<int32_t> tets;
  if (split == BoxSplit::kFiveTets) {
    // Four corner tets cut off the corners 0, 3, 5, 6; the middle tet is 1, 2, 4, 7.
    tets = {0, 1, 2, 4, 3, 2, 1, 7, 5, 4, 7, 1, 6, 7, 4, 2, 1, 2, 4, 7};
  } else {
    // The corners are cospherical: the Delaunay tets are the non-flat corner quadruples
    // whose perturbed circumsphere holds no other corner.
    for (int a = 0; a < 8; ++a)
      for (int b = a + 1; b < 8; ++b)
        for (int c = b + 1; c < 8; ++c)
          for (int d = c + 1; d < 8; ++d) {
            int32_t q[4] = {a, b, c, d};
            const int o = geometry::orient3d(&xyz[3 * a], &xyz[3 * b], &xyz[3 * c], &xyz[3 * d]);
            if (o == 0) continue;
            if (o < 0) std::swap(q[2], q[3]);
            bool empty = true;
            for (int e = 0; e < 8 && empty; ++e)
              if (e != a && e != b && e != c && e != d)
                empty = geometry::insphere(&xyz[3 * q[0]], &xyz[3 * q[1]], &xyz[3 * q[2]],
                                           &xyz[3 * q[3]], &xyz[3 * e]) < 0;
            if (empty) tets.insert(tets.end(), q, q + 4);
          }
  }
  for (size_t t = 0; t < tets.size(); t += 4)
    if (geometry::orient3d(&xyz[3 * tets[t]], &xyz[3 * tets[t + 1]], &xyz[3 * tets[t + 2]],
                           &xyz[3 * tets[t + 3]]) < 0)
      std::swap(tets[t + 2], tets[t + 3]);
  return TetMesh::from_arrays(std::move(xyz), std::move(tets), {});
}

int32_t append_nodes(TetMesh& mesh, const std::vector<double>& xyz) {
  if (xyz.size() % 3 != 0)
    fail(Status::kInvalidArgument, "appended coordinate array length is not a multiple of 3");
  return mesh.add_nodes(xyz.data(), static_cast<int32_t>(xyz.size() / 3));
}

}  // namespace tetmesh
