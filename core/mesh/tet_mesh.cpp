// TetMesh storage: building from arrays (the one validation path of every input mesh), face
// adjacency, boundary tags, fixed nodes, volumes and the flat arrays back.
#include "mesh/tet_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "mesh/mesh_faces.hpp"
#include "mesh/mesh_failures.hpp"

namespace tetmesh {

namespace {

std::string nodes_string(const int32_t* n, int base) {
  return std::to_string(n[0] + base) + " " + std::to_string(n[1] + base) + " " +
         std::to_string(n[2] + base) + " " + std::to_string(n[3] + base);
}

std::string tet_volume_string(const std::vector<double>& xyz, const int32_t* n, int base) {
  const double volume =
      orient3d(&xyz[3 * n[0]], &xyz[3 * n[1]], &xyz[3 * n[2]], &xyz[3 * n[3]]) / 6.0;
  return "(nodes " + nodes_string(n, base) + ") volume " + format_g(volume);
}

// Node ids from index base `base` to 0-based, every id checked first.
void check_and_rebase_ids(std::vector<int32_t>& tets, size_t node_count, int base) {
  const size_t tet_count = tets.size() / 4;
  FailureList out_of_range, repeats;
  for (size_t t = 0; t < tet_count; ++t) {
    int32_t* n = &tets[4 * t];
    bool ok = true;
    for (int i = 0; i < 4 && ok; ++i) {
      const int64_t v = static_cast<int64_t>(n[i]) - base;
      if (v < 0 || v >= static_cast<int64_t>(node_count)) {
        out_of_range.add(static_cast<int32_t>(t),
                         "tet " + std::to_string(t + base) + " node " + std::to_string(i + base) +
                             " = " + std::to_string(n[i]) + " out of range [" +
                             std::to_string(base) + ", " +
                             std::to_string(static_cast<int64_t>(node_count) - 1 + base) + "]");
        ok = false;
      }
    }
    if (!ok) continue;
    for (int i = 0; i < 4; ++i) n[i] -= base;
    for (int i = 1; i < 4 && ok; ++i)
      for (int j = 0; j < i && ok; ++j)
        if (n[i] == n[j]) {
          repeats.add(static_cast<int32_t>(t), "tet " + std::to_string(t + base) +
                                                   " repeats node " + std::to_string(n[i] + base));
          ok = false;
        }
  }
  if (!out_of_range.empty())
    fail(Status::kInvalidArgument, out_of_range.message("tet has a node id out of range",
                                                        "tets have a node id out of range"));
  if (!repeats.empty())
    fail(Status::kInvalidMesh, repeats.message("tet repeats a node", "tets repeat a node"));
}

// One orientation for the whole mesh: zero volumes and a mix of signs are refused; a mesh
// that is negative throughout (the convention of Stellar and of some exporters) is reversed.
bool orient_consistently(const std::vector<double>& xyz, std::vector<int32_t>& tets, int base,
                         bool allow_inverted) {
  const size_t tet_count = tets.size() / 4;
  std::vector<int8_t> sign(tet_count);
  FailureList zero;
  size_t negative = 0;
  for (size_t t = 0; t < tet_count; ++t) {
    const int32_t* n = &tets[4 * t];
    sign[t] = static_cast<int8_t>(
        orientation(&xyz[3 * n[0]], &xyz[3 * n[1]], &xyz[3 * n[2]], &xyz[3 * n[3]]));
    if (sign[t] == 0)
      zero.add(static_cast<int32_t>(t),
               "tet " + std::to_string(t + base) + " " + tet_volume_string(xyz, n, base));
    negative += sign[t] < 0;
  }
  if (allow_inverted && negative < tet_count) return false;  // tangled: the tets stay as given
  if (!zero.empty())
    fail(Status::kInvalidMesh, zero.message("tet has zero volume", "tets have zero volume"));
  if (negative == tet_count) {
    for (size_t t = 0; t < tet_count; ++t) std::swap(tets[4 * t + 2], tets[4 * t + 3]);
    return true;
  }
  if (negative > 0) {
    FailureList mixed;
    for (size_t t = 0; t < tet_count; ++t)
      if (sign[t] < 0)
        mixed.add(static_cast<int32_t>(t), "tet " + std::to_string(t + base) + " " +
                                               tet_volume_string(xyz, &tets[4 * t], base));
    const std::string of = "of " + std::to_string(tet_count) + " tets ";
    fail(Status::kInvalidMesh,
         mixed.message(of + "has negative volume, the others positive (mixed orientation)",
                       of + "have negative volume, the others positive (mixed orientation)"));
  }
  return false;
}

}  // namespace

TetMesh TetMesh::from_arrays(std::vector<double> xyz, std::vector<int32_t> tets,
                             std::vector<int32_t> tet_refs, int base, bool allow_inverted) {
  if (base != 0 && base != 1)
    fail(Status::kInvalidArgument, "index base " + std::to_string(base) + " must be 0 or 1");
  if (xyz.size() % 3 != 0)
    fail(Status::kInvalidArgument, "coordinate array length is not a multiple of 3");
  if (tets.size() % 4 != 0)
    fail(Status::kInvalidArgument, "tet array length is not a multiple of 4");
  const size_t node_count = xyz.size() / 3, tet_count = tets.size() / 4;
  if (node_count == 0 || tet_count == 0)
    fail(Status::kInvalidMesh, "empty mesh: " + std::to_string(node_count) + " nodes, " +
                                   std::to_string(tet_count) + " tets");
  if (node_count > static_cast<size_t>(INT32_MAX) || tet_count > static_cast<size_t>(INT32_MAX / 4))
    fail(Status::kInvalidArgument, "mesh too large for 32-bit indices");
  if (!tet_refs.empty() && tet_refs.size() != tet_count)
    fail(Status::kInvalidArgument, "tet_refs has " + std::to_string(tet_refs.size()) +
                                       " entries for " + std::to_string(tet_count) + " tets");
  FailureList not_finite;
  for (size_t v = 0; v < node_count; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(xyz[3 * v + k])) {
        not_finite.add(-1, "node " + std::to_string(v + base) + " coordinate " + std::to_string(k) +
                               " = " + format_g(xyz[3 * v + k]));
        break;
      }
  if (!not_finite.empty())
    fail(Status::kInvalidMesh, not_finite.message("node has a non-finite coordinate",
                                                  "nodes have a non-finite coordinate"));
  check_and_rebase_ids(tets, node_count, base);
  const bool reoriented = orient_consistently(xyz, tets, base, allow_inverted);

  TetMesh m;
  m.reoriented_ = reoriented;
  m.xyz_ = std::move(xyz);
  m.tet_nodes_ = std::move(tets);
  m.tet_region_ = tet_refs.empty() ? std::vector<int32_t>(tet_count, 0) : std::move(tet_refs);
  m.tet_origin_.resize(tet_count);
  std::iota(m.tet_origin_.begin(), m.tet_origin_.end(), 0);
  m.node_fixed_.assign(node_count, 0);
  m.node_on_boundary_.assign(node_count, 0);
  m.node_tet_.assign(node_count, -1);
  for (size_t t = 0; t < tet_count; ++t)
    for (int i = 0; i < 4; ++i) m.node_tet_[m.tet_nodes_[4 * t + i]] = static_cast<int32_t>(t);
  m.rebuild_adjacency(base);
  m.check_embedding(base);
  m.mark_default_boundary();
  m.update_boundary_nodes();
  // A node's star walk must reach every tet that uses the node; where it does not, the
  // mesh is pinched at that node.
  std::vector<int32_t> incident(node_count, 0), star;
  std::vector<uint8_t> visited;
  for (size_t t = 0; t < tet_count; ++t)
    for (int i = 0; i < 4; ++i) ++incident[m.tet_nodes_[4 * t + i]];
  m.node_nonmanifold_.assign(node_count, 0);
  for (size_t v = 0; v < node_count; ++v) {
    m.tets_around_node(static_cast<int32_t>(v), star, visited);
    m.node_nonmanifold_[v] = static_cast<int32_t>(star.size()) != incident[v];
  }
  return m;
}

// Faces through for_each_face (bucketed by smallest node, O(F log d) whatever one node's
// valence; a search among the tets of a node per face was quadratic in it). Pairs are
// linked; a face in three or more tets is a non-conforming mesh.
void TetMesh::set_coordinates(const double* xyz) {
  if (undo_.log != nullptr)
    for (int32_t v = 0; v < node_count(); ++v) save_node_if_wanted(v);
  std::copy(xyz, xyz + xyz_.size(), xyz_.begin());
}

int64_t TetMesh::inverted_count() const {
  int64_t count = 0;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    const int32_t* v = tet(t);
    count += orientation(node(v[0]), node(v[1]), node(v[2]), node(v[3])) <= 0;
  }
  return count;
}

void TetMesh::rebuild_adjacency(int base) {
  tet_neighbors_.assign(4 * static_cast<size_t>(tet_slot_count()), kNoNeighbor);
  FailureList crowded;
  for_each_face(*this, [&](const FaceKey& key, const int32_t* codes, int count) {
    if (count == 2) {
      tet_neighbors_[codes[0]] = codes[1];
      tet_neighbors_[codes[1]] = codes[0];
    } else if (count > 2) {
      std::string tets;
      for (int c = 0; c < count; ++c)
        tets += (c ? ", " : "") + std::to_string((codes[c] >> 2) + base);
      crowded.add(codes[0] >> 2, "face " + face_string(key, base) + " is in tets " + tets);
    }
  });
  if (!crowded.empty())
    fail(Status::kInvalidMesh,
         crowded.message("face is shared by more than two tets (non-conforming mesh)",
                         "faces are shared by more than two tets (non-conforming mesh)"));
}

void TetMesh::check_embedding(int base) const {
  FailureList same, folded;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = tet_neighbors_[4 * t + f];
      if (nb < 0 || (nb >> 2) < t) continue;  // each pair once
      const int32_t u = nb >> 2;
      if (same_nodes(tet(t), tet(u))) {
        bool first_face_with_u = true;  // identical tets share all four faces: count once
        for (int g = 0; g < f; ++g)
          if (tet_neighbors_[4 * t + g] >= 0 && tet_neighbors_[4 * t + g] >> 2 == u)
            first_face_with_u = false;
        if (first_face_with_u)
          same.add(t, "tets " + std::to_string(t + base) + " and " + std::to_string(u + base) +
                          " (nodes " + nodes_string(tet(t), base) + ")");
        continue;
      }
      if (!faces_wound_oppositely(tet(t), f, tet(u), nb & 3))
        folded.add(t, "tets " + std::to_string(t + base) + " and " + std::to_string(u + base) +
                          " on face " + face_string(face_key(tet(t), f), base));
    }
  }
  if (!same.empty())
    fail(Status::kInvalidMesh, same.message("pair of tets has the same four nodes",
                                            "pairs of tets have the same four nodes"));
  if (!folded.empty())
    fail(Status::kInvalidMesh,
         folded.message("pair of tets lies on the same side of its shared face (folded)",
                        "pairs of tets lie on the same side of their shared face (folded)"));
}

void TetMesh::mark_default_boundary() {
  const int32_t slots = tet_slot_count();
  face_tags_.assign(4 * static_cast<size_t>(slots), kInteriorFace);
  for (int32_t t = 0; t < slots; ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = tet_neighbors_[4 * t + f];
      if (nb < 0 || tet_region_[nb >> 2] != tet_region_[t])
        face_tags_[4 * t + f] = kDefaultBoundaryTag;
    }
  }
}

void TetMesh::update_boundary_nodes() {
  std::fill(node_on_boundary_.begin(), node_on_boundary_.end(), 0);
  const int32_t slots = tet_slot_count();
  for (int32_t t = 0; t < slots; ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f)
      if (face_tags_[4 * t + f] != kInteriorFace)
        for (int i = 0; i < 3; ++i)
          node_on_boundary_[tet_nodes_[4 * t + kLocalFaceNodes[f][i]]] = 1;
  }
}

void TetMesh::set_boundary_triangles(const std::vector<int32_t>& tris,
                                     const std::vector<int32_t>& tags, int base) {
  require_no_undo_log("set_boundary_triangles");
  if (tris.size() % 3 != 0)
    fail(Status::kInvalidArgument, "triangle array length is not a multiple of 3");
  const size_t count = tris.size() / 3;
  if (!tags.empty() && tags.size() != count)
    fail(Status::kInvalidArgument, "triangle tags has " + std::to_string(tags.size()) +
                                       " entries for " + std::to_string(count) + " triangles");
  if (count == 0) {
    update_boundary_nodes();
    return;
  }
  FailureList bad;
  FaceIndex wanted;
  wanted.reserve(count);
  std::vector<uint8_t> smallest_of_wanted(node_count(), 0);
  for (size_t i = 0; i < count; ++i) {
    const int32_t a = tris[3 * i], b = tris[3 * i + 1], c = tris[3 * i + 2];
    bool ok = true;
    for (int32_t v : {a, b, c})
      if (ok && (v < 0 || v >= node_count())) {
        bad.add(-1, "triangle " + std::to_string(i + base) + " node " + std::to_string(v + base) +
                        " is out of range [" + std::to_string(base) + ", " +
                        std::to_string(node_count() - 1 + base) + "]");
        ok = false;
      }
    if (ok && (a == b || b == c || a == c)) {
      bad.add(-1, "triangle " + std::to_string(i + base) + " repeats a node");
      ok = false;
    }
    if (!ok) continue;
    const FaceKey k = sorted_face(a, b, c);
    wanted.emplace(k, -1);
    smallest_of_wanted[k[0]] = 1;
  }
  if (!bad.empty())
    fail(Status::kInvalidArgument, bad.message("triangle is invalid", "triangles are invalid"));
  // One pass over every tet face: a face hash, not a star walk from one node, so faces are
  // found behind pinched (non-manifold) nodes and in time linear in the mesh.
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceKey k = face_key(tet(t), f);
      if (!smallest_of_wanted[k[0]]) continue;
      const auto it = wanted.find(k);
      if (it != wanted.end() && it->second < 0) it->second = 4 * t + f;
    }
  }
  std::vector<int32_t> face_codes(count);
  for (size_t i = 0; i < count; ++i) {
    const FaceKey k = sorted_face(tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]);
    face_codes[i] = wanted.at(k);
    if (face_codes[i] < 0)
      bad.add(-1, "triangle " + std::to_string(i + base) + " " + face_string(k, base));
  }
  if (!bad.empty())
    fail(Status::kInvalidArgument,
         bad.message("triangle is not a face of the mesh", "triangles are not faces of the mesh"));
  for (size_t i = 0; i < count; ++i) {
    const int32_t code = face_codes[i], tag = tags.empty() ? kDefaultBoundaryTag : tags[i];
    face_tags_[code] = tag;
    const int32_t nb = tet_neighbors_[code];
    if (nb >= 0) face_tags_[nb] = tag;
  }
  update_boundary_nodes();
}

int32_t TetMesh::add_nodes(const double* xyz, int32_t n) {
  const int32_t first = node_count();
  if (n < 0 || static_cast<int64_t>(first) + n > INT32_MAX)
    throw Error(Status::kInvalidArgument, "add_nodes: node count " + std::to_string(n) +
                                              " out of range for a mesh of " +
                                              std::to_string(first) + " nodes");
  for (int32_t i = 0; i < 3 * n; ++i)
    if (!std::isfinite(xyz[i]))
      throw Error(Status::kInvalidArgument,
                  "add_nodes: coordinate of new node " + std::to_string(i / 3) + " is not finite");
  xyz_.insert(xyz_.end(), xyz, xyz + 3 * static_cast<size_t>(n));
  node_fixed_.resize(first + static_cast<size_t>(n), 0);
  node_on_boundary_.resize(first + static_cast<size_t>(n), 0);
  node_nonmanifold_.resize(first + static_cast<size_t>(n), 0);
  node_tet_.resize(first + static_cast<size_t>(n), -1);
  return first;
}

void TetMesh::set_fixed_nodes(const std::vector<int32_t>& nodes) {
  require_no_undo_log("set_fixed_nodes");
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i] < 0 || nodes[i] >= node_count())
      fail(Status::kInvalidArgument, "fixed node entry " + std::to_string(i) + " = " +
                                         std::to_string(nodes[i]) + " is out of range [0, " +
                                         std::to_string(node_count() - 1) + "]");
  std::fill(node_fixed_.begin(), node_fixed_.end(), 0);
  for (int32_t v : nodes) node_fixed_[v] = 1;
}

double TetMesh::tet_volume(int32_t t) const {
  const int32_t* n = tet(t);
  return orient3d(node(n[0]), node(n[1]), node(n[2]), node(n[3])) / 6.0;
}

double TetMesh::total_volume() const {
  // Pairwise-free but compensated (Kahan) so the conservation check is not limited by
  // summation error on 1M tets.
  double sum = 0, carry = 0;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    const double y = tet_volume(t) - carry;
    const double s = sum + y;
    carry = (s - sum) - y;
    sum = s;
  }
  return sum;
}

std::vector<int32_t> TetMesh::live_tet_nodes() const {
  std::vector<int32_t> out;
  out.reserve(4 * static_cast<size_t>(live_tet_count()));
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t)) out.insert(out.end(), tet(t), tet(t) + 4);
  return out;
}

std::vector<int32_t> TetMesh::live_tet_regions() const {
  std::vector<int32_t> out;
  out.reserve(live_tet_count());
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t)) out.push_back(tet_region_[t]);
  return out;
}

void TetMesh::boundary_faces(std::vector<int32_t>& tris, std::vector<int32_t>& tags) const {
  std::vector<std::array<int32_t, 4>> faces;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      if (face_tags_[4 * t + f] == kInteriorFace) continue;
      const int32_t nb = tet_neighbors_[4 * t + f];
      const bool same_region_inside = nb >= 0 && tet_region_[nb >> 2] == tet_region_[t];
      if (nb >= 0) {
        const int32_t u = nb >> 2;
        if (tet_region_[u] < tet_region_[t] || (same_region_inside && u < t)) continue;
      }
      std::array<int32_t, 3> tri = {tet(t)[kLocalFaceNodes[f][0]], tet(t)[kLocalFaceNodes[f][1]],
                                    tet(t)[kLocalFaceNodes[f][2]]};
      std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
      // A declared face inside one region has no outward side; give it one winding that does
      // not depend on slot numbers, which flips renumber.
      if (same_region_inside && tri[1] > tri[2]) std::swap(tri[1], tri[2]);
      faces.push_back({tri[0], tri[1], tri[2], face_tags_[4 * t + f]});
    }
  }
  std::sort(faces.begin(), faces.end());
  tris.clear();
  tags.clear();
  for (const auto& f : faces) {
    tris.insert(tris.end(), f.begin(), f.begin() + 3);
    tags.push_back(f[3]);
  }
}

}  // namespace tetmesh
