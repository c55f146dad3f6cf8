// Boundary recovery: flips and interior Steiner points (recovery_flips.hpp), then surface
// splits with their suppression (surface_splitting.hpp).
#include "generation/boundary_recovery.hpp"

#include <vector>

#include "generation/recovery_flips.hpp"
#include "generation/steiner_suppression.hpp"
#include "generation/surface_splitting.hpp"
#include "mesh/mesh_faces.hpp"

namespace tetmesh::generation {

using recovery::edge_key;
using recovery::Recoverer;
using recovery::Target;

bool mesh_has_edge(const TetMesh& mesh, int32_t a, int32_t b, std::vector<int32_t>& star,
                   std::vector<uint8_t>& visited) {
  mesh.tets_around_node(a, star, visited);
  for (int32_t t : star)
    if (local_index(mesh.tet(t), b) >= 0) return true;
  return false;
}

bool mesh_has_face(const TetMesh& mesh, int32_t a, int32_t b, int32_t c, std::vector<int32_t>& star,
                   std::vector<uint8_t>& visited) {
  mesh.tets_around_node(a, star, visited);
  for (int32_t t : star)
    if (local_index(mesh.tet(t), b) >= 0 && local_index(mesh.tet(t), c) >= 0) return true;
  return false;
}

bool mesh_has_edge(const TetMesh& mesh, int32_t a, int32_t b) {
  std::vector<int32_t> star;
  std::vector<uint8_t> visited;
  return mesh_has_edge(mesh, a, b, star, visited);
}

bool mesh_has_face(const TetMesh& mesh, int32_t a, int32_t b, int32_t c) {
  std::vector<int32_t> star;
  std::vector<uint8_t> visited;
  return mesh_has_face(mesh, a, b, c, star, visited);
}

RecoveryStats recover_boundary(TetMesh& mesh, const std::vector<int32_t>& tris,
                               const RecoveryOptions& options) {
  Recoverer rec(mesh, options);
  const int32_t first_steiner = mesh.node_count();
  const size_t count = tris.size() / 3;
  rec.stats.triangles = static_cast<int64_t>(count);
  for (size_t i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k)
      rec.required.insert(edge_key(tris[3 * i + k], tris[3 * i + (k + 1) % 3]));
  std::vector<int32_t> missing;
  for (size_t i = 0; i < count; ++i) {
    const int32_t* t = &tris[3 * i];
    if (rec.has_face(t[0], t[1], t[2]))
      rec.recovered.insert(sorted_face(t[0], t[1], t[2]));
    else
      missing.push_back(static_cast<int32_t>(i));
  }
  rec.stats.missing_after_insertion = static_cast<int64_t>(missing.size());

  // A triangle is recovered when its three edges and then the face itself are.
  auto try_triangle = [&](int32_t i) {
    const int32_t* t = &tris[3 * static_cast<size_t>(i)];
    // Flips first; where they stop, the crossed tets re-coned from a node of the target.
    const auto recover = [&](const Target& target) {
      return rec.recover_by_flips(target) || rec.recover_by_cavity(target);
    };
    for (int k = 0; k < 3; ++k)
      if (!recover({t[k], t[(k + 1) % 3], -1})) return false;
    if (!recover({t[0], t[1], t[2]})) return false;
    rec.recovered.insert(sorted_face(t[0], t[1], t[2]));
    return true;
  };
  // Phases: flips, then Steiner points. The wider flipnm-style neighbourhood
  // (ring_edge_moves) is off: measured, it recovers more on S00 but fewer on S04, and
  // mixing both in phases was worse on both.
  std::vector<int32_t> pending = missing, next;
  for (int phase = 0; phase < 2 && !pending.empty(); ++phase) {
    const bool steiner = phase == 1;  // flips first for every triangle, then Steiner points
    for (bool progress = true; progress && !pending.empty();) {
      progress = false;
      next.clear();
      for (int32_t i : pending) {
        const int32_t* t = &tris[3 * static_cast<size_t>(i)];
        bool done = try_triangle(i), used_steiner = false;
        for (int attempt = 0; steiner && attempt < options.max_steiner_per_item && !done;
             ++attempt) {
          if (options.max_steiner_total >= 0 &&
              rec.stats.steiner_points >= options.max_steiner_total)
            break;
          Target stuck = {t[0], t[1], t[2]};
          for (int k = 0; k < 3; ++k)
            if (!rec.exists({t[k], t[(k + 1) % 3], -1})) {
              stuck = {t[k], t[(k + 1) % 3], -1};
              break;
            }
          if (!rec.add_steiner(stuck, attempt, t)) continue;
          used_steiner = true;
          done = try_triangle(i);
        }
        if (done) {
          ++(used_steiner ? rec.stats.recovered_with_steiner : rec.stats.recovered_by_flips);
          progress = true;
        } else {
          next.push_back(i);
        }
      }
      pending.swap(next);
    }
  }
  if (!pending.empty() && options.max_surface_splits != 0) {
    recover_by_surface_splits(rec, mesh, tris, pending, options);
    for (int32_t i : pending) {
      const int32_t* t = &tris[3 * static_cast<size_t>(i)];
      if (rec.has_face(t[0], t[1], t[2])) ++rec.stats.recovered_with_steiner;
    }
  }
  // A later Steiner point or flip never removes a recovered face, but check the final state.
  std::vector<int32_t> lost;
  for (size_t i = 0; i < count; ++i) {
    const int32_t* t = &tris[3 * i];
    if (!rec.has_face(t[0], t[1], t[2])) lost.push_back(static_cast<int32_t>(i));
  }
  // Every Steiner point is inside the volume now; open the flat tets they sit in.
  if (lost.empty()) {
    std::vector<int32_t> steiner;
    for (int32_t v = first_steiner; v < mesh.node_count(); ++v)
      if (mesh.node_tet(v) >= 0) steiner.push_back(v);
    rec.stats.steiner_moves = spread_steiner_points(mesh, steiner);
  }
  rec.stats.memoized_orientations = rec.orientation_memo().hits;
  rec.stats.unrecovered_triangles = lost;
  rec.stats.unrecovered = static_cast<int64_t>(lost.size());
  return rec.stats;
}

}  // namespace tetmesh::generation
