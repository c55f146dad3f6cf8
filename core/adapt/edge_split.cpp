#include "adapt/edge_split.hpp"

#include <algorithm>

#include "geometry/predicates.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

bool gather_edge_cavity(const TetMesh& mesh, int32_t t, int32_t a, int32_t b, EdgeCavity& cavity,
                        std::vector<uint8_t>& mark, std::vector<int32_t>& marked) {
  cavity.a = a;
  cavity.b = b;
  cavity.tets.clear();
  cavity.tagged = false;
  cavity.pinched = mesh.node_nonmanifold(a) && mesh.node_nonmanifold(b);
  const size_t marked_before = marked.size();
  auto undo = [&] {
    for (size_t i = marked_before; i < marked.size(); ++i) mark[marked[i]] = 0;
    marked.resize(marked_before);
    return false;
  };
  if (mark[t]) return false;
  mark[t] = 1;
  marked.push_back(t);
  cavity.tets.push_back(t);
  for (size_t i = 0; i < cavity.tets.size(); ++i) {
    const int32_t u = cavity.tets[i];
    const int32_t* n = mesh.tet(u);
    for (int f = 0; f < 4; ++f) {
      if (n[f] == a || n[f] == b) continue;  // faces opposite the other two nodes hold (a, b)
      if (mesh.face_is_boundary(u, f)) cavity.tagged = true;
      const int32_t nb = mesh.neighbor(u, f);
      if (nb < 0) continue;
      const int32_t w = nb >> 2;
      if (std::find(cavity.tets.begin(), cavity.tets.end(), w) != cavity.tets.end()) continue;
      if (mark[w]) return undo();
      mark[w] = 1;
      marked.push_back(w);
      cavity.tets.push_back(w);
    }
  }
  return true;
}

bool split_keeps_validity(const TetMesh& mesh, const EdgeCavity& cavity, const double p[3]) {
  for (int32_t t : cavity.tets) {
    const int32_t* n = mesh.tet(t);
    for (int32_t replaced : {cavity.a, cavity.b}) {
      const double* x[4];
      for (int i = 0; i < 4; ++i) x[i] = n[i] == replaced ? p : mesh.node(n[i]);
      if (geometry::orient3d(x[0], x[1], x[2], x[3]) <= 0) return false;
    }
  }
  return true;
}

SplitShape split_shape(const TetMesh& mesh, const EdgeCavity& cavity, const double p[3]) {
  SplitShape shape;
  for (int32_t t : cavity.tets) {
    const int32_t* n = mesh.tet(t);
    const double* x[4] = {mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])};
    shape.worst_parent = std::max(shape.worst_parent, quality::wcn(x[0], x[1], x[2], x[3]));
    for (int32_t replaced : {cavity.a, cavity.b}) {
      const int i = local_index(n, replaced);
      const double* keep = x[i];
      x[i] = p;
      shape.worst_piece = std::max(shape.worst_piece, quality::wcn(x[0], x[1], x[2], x[3]));
      x[i] = keep;
    }
  }
  return shape;
}

double worst_split_piece(const TetMesh& mesh, const EdgeCavity& cavity, const double p[3]) {
  double worst = 0;
  for (int32_t t : cavity.tets) {
    const int32_t* n = mesh.tet(t);
    const double* x[4] = {mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])};
    for (int32_t replaced : {cavity.a, cavity.b}) {
      const int i = local_index(n, replaced);
      const double* keep = x[i];
      x[i] = p;
      worst = std::max(worst, quality::wcn(x[0], x[1], x[2], x[3]));
      x[i] = keep;
    }
  }
  return worst;
}

bool split_shape_acceptable(const SplitShape& shape, double flat_limit) {
  return shape.worst_piece <= flat_limit || shape.worst_piece <= shape.worst_parent;
}

void split_edge(TetMesh& mesh, const EdgeCavity& cavity, int32_t m, SplitScratch& s) {
  const int count = static_cast<int>(cavity.tets.size());
  s.new_nodes.clear();
  s.regions.clear();
  s.tagged_faces.clear();
  s.tags.clear();
  bool hull = false;
  for (int i = 0; i < count; ++i) {
    const int32_t t = cavity.tets[i];
    const int32_t* n = mesh.tet(t);
    for (int32_t replaced : {cavity.a, cavity.b}) {
      const size_t at = s.new_nodes.size();
      s.new_nodes.insert(s.new_nodes.end(), n, n + 4);
      s.new_nodes[at + local_index(n, replaced)] = m;
      s.regions.push_back(mesh.region(t));
    }
    // The local index of a face is kept by both pieces: face f of the old tet is cut into
    // face f of each piece.
    for (int f = 0; f < 4; ++f) {
      if (n[f] == cavity.a || n[f] == cavity.b || !mesh.face_is_boundary(t, f)) continue;
      hull = hull || mesh.neighbor(t, f) < 0;
      s.tagged_faces.push_back(4 * i + f);
      s.tags.push_back(mesh.face_tag(t, f));
    }
  }
  mesh.replace_tets(cavity.tets.data(), count, s.new_nodes.data(), 2 * count, s.regions.data(),
                    hull ? kDefaultBoundaryTag : kInteriorFace, s.slots);
  for (size_t k = 0; k < s.tagged_faces.size(); ++k) {
    const int i = s.tagged_faces[k] >> 2, f = s.tagged_faces[k] & 3;
    mesh.set_face_tag(4 * s.slots[2 * i] + f, s.tags[k]);
    mesh.set_face_tag(4 * s.slots[2 * i + 1] + f, s.tags[k]);
  }
}

}  // namespace tetmesh::adapt
