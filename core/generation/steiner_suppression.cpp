// Moves a surface Steiner point off the surface: sectors of its star re-coned from points
// in their kernels, the pieces around it merged by ear clipping.
#include "generation/steiner_suppression.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/geometry.hpp"
#include "geometry/predicates.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"

namespace tetmesh::generation {

namespace {

// Strictly positive exactly and in the floating-point sign TetMesh::check uses.
bool positive(const double* a, const double* b, const double* c, const double* d) {
  return geometry::orient3d(a, b, c, d) > 0 && orientation(a, b, c, d) > 0;
}

// The polygon of a parent's fan around v without v, triangulated by ear clipping; false if
// the fan is not a simple chain or no ear is found.
bool merge_fan(const TetMesh& mesh, int32_t v, const std::vector<SurfacePiece>& fan,
               std::vector<SurfacePiece>& out) {
  std::map<int32_t, int32_t> next;
  std::map<int32_t, int> as_target;
  double normal[3] = {0, 0, 0};
  for (const SurfacePiece& piece : fan) {
    int k = 0;
    while (k < 3 && piece.nodes[k] != v) ++k;
    if (k == 3) return false;
    const int32_t x = piece.nodes[(k + 1) % 3], y = piece.nodes[(k + 2) % 3];
    if (!next.emplace(x, y).second) return false;
    ++as_target[y];
    const double *pv = mesh.node(v), *px = mesh.node(x), *py = mesh.node(y);
    const double e1[3] = {px[0] - pv[0], px[1] - pv[1], px[2] - pv[2]};
    const double e2[3] = {py[0] - pv[0], py[1] - pv[1], py[2] - pv[2]};
    normal[0] += e1[1] * e2[2] - e1[2] * e2[1];
    normal[1] += e1[2] * e2[0] - e1[0] * e2[2];
    normal[2] += e1[0] * e2[1] - e1[1] * e2[0];
  }
  int32_t start = next.begin()->first;
  for (const auto& [x, y] : next)
    if (!as_target.count(x)) start = x;  // an open fan (v on the parent's edge)
  std::vector<int32_t> polygon = {start};
  for (int32_t x = start; next.count(x);) {
    x = next[x];
    if (x == start) break;
    if (polygon.size() > fan.size() + 1) return false;
    polygon.push_back(x);
  }
  if (polygon.size() < 3 || polygon.size() < fan.size()) return false;
  int drop = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(normal[k]) > std::fabs(normal[drop])) drop = k;
  const auto o2 = [&](int32_t a, int32_t b, int32_t c) {
    return geometry::orient2d_projected(mesh.node(a), mesh.node(b), mesh.node(c), drop);
  };
  const int32_t* first = fan[0].nodes.data();
  const int sign = o2(first[0], first[1], first[2]);
  if (sign == 0) return false;
  while (polygon.size() > 3) {
    const size_t n = polygon.size();
    bool clipped = false;
    for (size_t i = 0; i < n && !clipped; ++i) {
      const int32_t a = polygon[(i + n - 1) % n], b = polygon[i], c = polygon[(i + 1) % n];
      if (o2(a, b, c) != sign) continue;
      bool blocked = false;
      for (int32_t q : polygon) {
        if (q == a || q == b || q == c) continue;
        if (o2(a, b, q) * sign >= 0 && o2(b, c, q) * sign >= 0 && o2(c, a, q) * sign >= 0) {
          blocked = true;
          break;
        }
      }
      if (blocked) continue;
      out.push_back({{a, b, c}, fan[0].parent});
      polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return false;
  }
  if (o2(polygon[0], polygon[1], polygon[2]) != sign) return false;
  out.push_back({{polygon[0], polygon[1], polygon[2]}, fan[0].parent});
  return true;
}

struct Sector {
  std::vector<int32_t> tets;
  // parent -> the side of its plane the sector is on, +1 or -1 for the parent's orientation;
  // decided on a piece (a face of the sector's tets), exactly: the merged triangles are in
  // that plane up to rounding, and a node of the sector may be about as close to it (S12).
  std::map<int32_t, int> wall_side;
  std::map<int32_t, int> wall_count;  // parent -> pieces bounding the sector
  std::vector<int32_t> new_nodes;     // 4 a tet; -1 stands for the new point
  double point[3];
};

}  // namespace

SuppressionResult suppress_surface_steiner(TetMesh& mesh, int32_t v,
                                           const std::vector<SurfacePiece>& around) {
  SuppressionResult result;
  if (around.empty()) return result;
  std::map<FaceKey, const SurfacePiece*> piece_of;
  std::map<int32_t, std::vector<SurfacePiece>> fans;
  for (const SurfacePiece& piece : around) {
    piece_of[sorted_face(piece.nodes[0], piece.nodes[1], piece.nodes[2])] = &piece;
    fans[piece.parent].push_back(piece);
  }
  std::vector<SurfacePiece> merged;
  for (const auto& [parent, fan] : fans)
    if (!merge_fan(mesh, v, fan, merged)) return result;

  // Sectors: tets of the star joined across faces through v that are not pieces.
  std::vector<int32_t> star;
  mesh.tets_around_node(v, star);
  std::map<int32_t, int> sector_of;
  std::vector<Sector> sectors;
  for (int32_t seed : star) {
    if (sector_of.count(seed)) continue;
    Sector sector;
    const int id = static_cast<int>(sectors.size());
    sector_of[seed] = id;
    sector.tets.push_back(seed);
    for (size_t q = 0; q < sector.tets.size(); ++q) {
      const int32_t s = sector.tets[q];
      const int32_t* n = mesh.tet(s);
      const int lv = local_index(n, v);
      for (int f = 0; f < 4; ++f) {
        if (f == lv) continue;
        const FaceKey key = face_key(n, f);
        const auto wall = piece_of.find(key);
        if (wall != piece_of.end()) {
          const SurfacePiece& piece = *wall->second;
          const int side = geometry::orient3d(mesh.node(piece.nodes[0]), mesh.node(piece.nodes[1]),
                                              mesh.node(piece.nodes[2]), mesh.node(n[f]));
          const auto known = sector.wall_side.emplace(piece.parent, side);
          if (side == 0 || known.first->second != side) return result;
          ++sector.wall_count[piece.parent];
          continue;
        }
        const int32_t nb = mesh.neighbor(s, f);
        if (nb < 0) return result;  // v on the hull: not a surface Steiner point
        if (sector_of.emplace(nb >> 2, id).second) sector.tets.push_back(nb >> 2);
      }
    }
    sectors.push_back(std::move(sector));
  }
  if (sectors.size() < 2) return result;

  const double* pv = mesh.node(v);
  for (Sector& sector : sectors) {
    // Each parent that walls the sector must wall it with its whole fan.
    for (const auto& [parent, count] : sector.wall_count)
      if (count != static_cast<int>(fans[parent].size())) return result;
    double dir[3] = {0, 0, 0}, scale = INFINITY;
    for (int32_t s : sector.tets) {
      const int32_t* n = mesh.tet(s);
      for (int i = 0; i < 4; ++i) sector.new_nodes.push_back(n[i] == v ? -1 : n[i]);
      // Distance from v to the link face opposite it.
      const int lv = local_index(n, v);
      const double *a = mesh.node(n[kLocalFaceNodes[lv][0]]),
                   *b = mesh.node(n[kLocalFaceNodes[lv][1]]),
                   *c = mesh.node(n[kLocalFaceNodes[lv][2]]);
      const Vec3 nrm = cross(load(b) - load(a), load(c) - load(a));
      const double area2 = std::sqrt(dot(nrm, nrm));
      if (area2 > 0) scale = std::min(scale, std::fabs(dot(nrm, load(pv) - load(a))) / area2);
    }
    for (const SurfacePiece& m : merged) {
      const auto side = sector.wall_side.find(m.parent);
      if (side == sector.wall_side.end()) continue;
      if (side->second > 0)
        sector.new_nodes.insert(sector.new_nodes.end(), {m.nodes[0], m.nodes[1], m.nodes[2], -1});
      else
        sector.new_nodes.insert(sector.new_nodes.end(), {m.nodes[1], m.nodes[0], m.nodes[2], -1});
    }
    for (const auto& [parent, side] : sector.wall_side) {
      const SurfacePiece& piece = fans[parent][0];
      const Vec3 a = load(mesh.node(piece.nodes[0]));
      const Vec3 nrm =
          cross(load(mesh.node(piece.nodes[1])) - a, load(mesh.node(piece.nodes[2])) - a);
      const double len = std::sqrt(dot(nrm, nrm));
      if (len == 0) return result;
      const double w = side / len;
      dir[0] += w * nrm.x;
      dir[1] += w * nrm.y;
      dir[2] += w * nrm.z;
    }
    const double dlen = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (!(dlen > 0) || !std::isfinite(scale) || !(scale > 0)) return result;
    // Candidates: along the summed normals, then towards the link's centroid.
    double centroid[3] = {0, 0, 0};
    int count = 0;
    for (int32_t x : sector.new_nodes)
      if (x >= 0) {
        for (int k = 0; k < 3; ++k) centroid[k] += mesh.node(x)[k];
        ++count;
      }
    for (int k = 0; k < 3; ++k) centroid[k] /= count;
    // Of the valid candidates, the one whose worst new tet is best: the first valid one is
    // often a hair off the surface, and the flat tets it leaves are never mended later.
    bool found = false;
    double best = INFINITY, point[3];
    // Steps scaled by the distance to the nearest link plane, then by the shortest link
    // edge down to 2^-40 of it: a flat tet at v makes the first tiny, below the rounding of
    // v's own position off the merged triangles' planes (S12).
    double reach = INFINITY;
    for (int32_t x : sector.new_nodes)
      if (x >= 0) reach = std::min(reach, norm(load(mesh.node(x)) - load(pv)));
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double t = std::pow(0.5, attempt < 24 ? attempt % 12 + 1 : attempt - 23);
      for (int k = 0; k < 3; ++k)
        point[k] = attempt < 12   ? pv[k] + t * scale * dir[k] / dlen
                   : attempt < 24 ? pv[k] + t * (centroid[k] - pv[k])
                                  : pv[k] + t * reach * dir[k] / dlen;
      double worst = 0;
      for (size_t i = 0; i < sector.new_nodes.size() && worst < best; i += 4) {
        const double* q[4];
        for (int j = 0; j < 4; ++j)
          q[j] = sector.new_nodes[i + j] < 0 ? point : mesh.node(sector.new_nodes[i + j]);
        worst = positive(q[0], q[1], q[2], q[3])
                    ? std::max(worst, quality::wcn(q[0], q[1], q[2], q[3]))
                    : INFINITY;
      }
      if (worst < best) {
        best = worst;
        found = true;
        std::copy(point, point + 3, sector.point);
      }
    }
    if (!found) return result;
  }

  // Apply in one cavity replacement: the merged triangles join the sectors' new tets.
  result.moved_nodes.push_back(v);
  std::vector<int32_t> old_tets, new_nodes, slots;
  for (size_t i = 0; i < sectors.size(); ++i) {
    Sector& sector = sectors[i];
    const int32_t node = i == 0 ? v : mesh.add_nodes(sector.point, 1);
    if (i > 0) result.moved_nodes.push_back(node);
    for (int32_t x : sector.new_nodes) new_nodes.push_back(x < 0 ? node : x);
    old_tets.insert(old_tets.end(), sector.tets.begin(), sector.tets.end());
  }
  for (int k = 0; k < 3; ++k) mesh.node(v)[k] = sectors[0].point[k];
  mesh.replace_tets(old_tets.data(), static_cast<int>(old_tets.size()), new_nodes.data(),
                    static_cast<int>(new_nodes.size() / 4), mesh.region(old_tets[0]), kInteriorFace,
                    slots);
  result.merged = std::move(merged);
  result.ok = true;
  return result;
}

namespace {

// The worst WCN of v's star with v at p, or infinity if a tet would not be positive.
double star_worst(const TetMesh& mesh, int32_t v, const std::vector<int32_t>& star,
                  const double p[3], double stop_above) {
  double worst = 0;
  for (int32_t s : star) {
    const int32_t* n = mesh.tet(s);
    const double* q[4];
    for (int i = 0; i < 4; ++i) q[i] = n[i] == v ? p : mesh.node(n[i]);
    if (!positive(q[0], q[1], q[2], q[3])) return INFINITY;
    worst = std::max(worst, quality::wcn(q[0], q[1], q[2], q[3]));
    if (worst >= stop_above) return worst;
  }
  return worst;
}

}  // namespace

int64_t spread_steiner_points(TetMesh& mesh, const std::vector<int32_t>& nodes, int rounds) {
  int64_t moves = 0;
  std::vector<int32_t> star;
  std::vector<uint8_t> visited;  // the star walk's scratch
  for (int round = 0; round < rounds; ++round) {
    int64_t moved = 0;
    for (int32_t v : nodes) {
      if (mesh.node_on_boundary(v) || mesh.node_fixed(v)) continue;
      mesh.tets_around_node(v, star, visited);
      if (star.empty()) continue;
      double centroid[3] = {0, 0, 0};
      for (int32_t s : star)
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 3; ++k) centroid[k] += mesh.node(mesh.tet(s)[i])[k];
      // The star's node centroid without v (v appears once in each tet).
      const double* pv = mesh.node(v);
      const double others = 3.0 * static_cast<double>(star.size());
      for (int k = 0; k < 3; ++k) centroid[k] = (centroid[k] - star.size() * pv[k]) / others;
      double best = star_worst(mesh, v, star, pv, INFINITY), best_point[3];
      bool found = false;
      for (int attempt = 0; attempt < 8; ++attempt) {
        const double t = std::pow(0.5, attempt);
        double p[3];
        for (int k = 0; k < 3; ++k) p[k] = pv[k] + t * (centroid[k] - pv[k]);
        const double worst = star_worst(mesh, v, star, p, best);
        if (worst < best) {
          best = worst;
          std::copy(p, p + 3, best_point);
          found = true;
        }
      }
      if (!found) continue;
      std::copy(best_point, best_point + 3, mesh.node(v));
      ++moved;
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace tetmesh::generation
