#include "mesh/mesh_invariants.hpp"

#include <cmath>
#include <cstring>

#include "mesh/mesh_failures.hpp"

namespace tetmesh {

namespace {

double max_cost_of(const TetMesh& m,
                   double (*cost_fn)(const double*, const double*, const double*, const double*)) {
  double worst = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    if (!m.tet_alive(t)) continue;
    const int32_t* n = m.tet(t);
    const double c = cost_fn(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]));
    if (c > worst) worst = c;
  }
  return worst;
}

std::vector<double> pinned_coordinates(const TetMesh& m) {
  std::vector<double> out;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (!m.node_movable(v)) out.insert(out.end(), m.node(v), m.node(v) + 3);
  return out;
}

}  // namespace

MeshSnapshot snapshot(const TetMesh& mesh, double (*cost_fn)(const double*, const double*,
                                                             const double*, const double*)) {
  MeshSnapshot s;
  mesh.boundary_faces(s.boundary_tris, s.boundary_tags);
  s.fixed_coordinates = pinned_coordinates(mesh);
  s.node_count = mesh.node_count();
  s.volume = mesh.total_volume();
  s.max_cost = max_cost_of(mesh, cost_fn);
  return s;
}

std::string compare_invariants(const MeshSnapshot& before, const TetMesh& after,
                               double (*cost_fn)(const double*, const double*, const double*,
                                                 const double*),
                               double volume_tolerance) {
  const MeshCheck check = after.check();
  if (!check.ok) return "invalid mesh: " + check.message;
  if (after.node_count() != before.node_count) return "node count changed";
  std::vector<int32_t> tris, tags;
  after.boundary_faces(tris, tags);
  if (tris != before.boundary_tris || tags != before.boundary_tags)
    return "boundary triangles changed";
  const std::vector<double> pinned = pinned_coordinates(after);
  if (pinned.size() != before.fixed_coordinates.size() ||
      (!pinned.empty() && std::memcmp(pinned.data(), before.fixed_coordinates.data(),
                                      pinned.size() * sizeof(double)) != 0))
    return "a fixed or boundary node moved";
  const double volume = after.total_volume();
  if (std::fabs(volume - before.volume) > volume_tolerance * std::fabs(before.volume))
    return "volume changed from " + format_g(before.volume) + " to " + format_g(volume);
  const double max_cost = max_cost_of(after, cost_fn);
  if (max_cost > before.max_cost)
    return "max cost rose from " + format_g(before.max_cost) + " to " + format_g(max_cost);
  return "";
}

}  // namespace tetmesh
