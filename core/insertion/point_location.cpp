#include "insertion/point_location.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/predicates.hpp"

namespace tetmesh {

int side_of_face(const TetMesh& mesh, const int32_t* n, int f, const double* p) {
  const double* q[4] = {mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])};
  q[f] = p;
  return geometry::orient3d(q[0], q[1], q[2], q[3]);
}

bool classify_in_tet(const TetMesh& mesh, int32_t t, const double* p, PointLocation& out) {
  const int32_t* n = mesh.tet(t);
  int zero[4], zeros = 0;
  for (int f = 0; f < 4; ++f) {
    const int s = side_of_face(mesh, n, f, p);
    if (s < 0) return false;
    if (s == 0) zero[zeros++] = f;
  }
  out.tet = t;
  if (zeros == 0) {
    out.where = Location::kInside;
  } else if (zeros == 1) {
    out.where = Location::kOnFace;
    out.face = zero[0];
  } else if (zeros == 2) {
    // On both planes: on the line of the edge made of the two other vertices.
    out.where = Location::kOnEdge;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      if (i != zero[0] && i != zero[1]) (k++ == 0 ? out.edge_a : out.edge_b) = n[i];
  } else {
    out.where = Location::kOnVertex;
    out.vertex = n[6 - zero[0] - zero[1] - zero[2]];
  }
  return true;
}

PointLocation PointLocator::locate(const TetMesh& mesh, const double* p, int32_t hint) {
  PointLocation out;
  int32_t t = hint;
  if (t < 0 || t >= mesh.tet_slot_count() || !mesh.tet_alive(t)) {
    t = -1;
    for (int32_t s = 0; s < mesh.tet_slot_count() && t < 0; ++s)
      if (mesh.tet_alive(s)) t = s;
    if (t < 0) return out;
  }
  // A walk through a Delaunay mesh takes O(n^(1/3)) steps from a random start; this limit
  // only catches cycling on a badly shaped mesh.
  const int limit =
      64 + 8 * static_cast<int>(std::cbrt(static_cast<double>(mesh.live_tet_count())));
  int32_t previous = -1;
  for (int step = 0; step < limit; ++step) {
    out.steps = step + 1;
    const int32_t* n = mesh.tet(t);
    const int start = static_cast<int>(next() & 3u);
    int32_t go = -2;
    for (int i = 0; i < 4 && go == -2; ++i) {
      const int f = (start + i) & 3;
      const int32_t nb = mesh.neighbor(t, f);
      // The face we came through faces away from p already (we crossed it towards p).
      if (nb >= 0 && (nb >> 2) == previous) continue;
      if (side_of_face(mesh, n, f, p) < 0) go = nb;
    }
    if (go == -2) {
      if (classify_in_tet(mesh, t, p, out)) return out;
      break;  // only the face we came through separates: cannot happen with exact signs
    }
    if (go < 0) break;  // left the hull: the mesh may be non-convex, scan
    previous = t;
    t = go >> 2;
  }
  out = PointLocation{};
  out.scanned = true;
  for (int32_t s = 0; s < mesh.tet_slot_count(); ++s)
    if (mesh.tet_alive(s) && classify_in_tet(mesh, s, p, out)) {
      out.scanned = true;
      return out;
    }
  out.where = Location::kOutside;
  return out;
}

}  // namespace tetmesh
