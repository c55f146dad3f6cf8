// Surface edge splits for the triangles flips and interior points left, then the suppression
// of their points (surface_splitting.hpp).
#include "generation/surface_splitting.hpp"

#include <array>
#include <unordered_map>

#include "common/geometry.hpp"
#include "generation/steiner_suppression.hpp"
#include "mesh/mesh_faces.hpp"

namespace tetmesh::generation::recovery {

namespace {

// The pieces of the input triangles while surface edges are split; piece i < count is
// triangle i until split.
class SurfaceSplitter {
 public:
  SurfaceSplitter(Recoverer& rec, TetMesh& mesh, const std::vector<int32_t>& tris)
      : rec_(rec), m_(mesh) {
    for (size_t i = 0; i < tris.size() / 3; ++i)
      add_piece({{tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]}, static_cast<int32_t>(i)});
    for (size_t i = 0; i < pieces_.size(); ++i) set_tag(pieces_[i].nodes, kProtected);
  }

  // Recovered pieces carry a boundary tag while points are inserted, so that Bowyer-Watson
  // cavities stop at them; interior again at the end (the caller tags the boundary).
  void untag_all() {
    for (size_t i = 0; i < pieces_.size(); ++i)
      if (alive_[i]) set_tag(pieces_[i].nodes, kInteriorFace);
  }

  bool alive(int32_t id) const { return alive_[id] != 0; }

  // Flips for the piece's edges and face; true if it is a face now.
  bool recover(int32_t id) {
    const std::array<int32_t, 3>& t = pieces_[id].nodes;
    const auto recover = [&](const Target& target) {
      return rec_.recover_by_flips(target) || rec_.recover_by_cavity(target);
    };
    for (int k = 0; k < 3; ++k)
      if (!recover({t[k], t[(k + 1) % 3], -1})) return false;
    if (!recover({t[0], t[1], t[2]})) return false;
    rec_.recovered.insert(sorted_face(t[0], t[1], t[2]));
    set_tag(t, kProtected);
    return true;
  }

  // The edge to split for a piece that flips do not recover: its longest missing edge, or
  // its longest edge if all three exist.
  std::array<int32_t, 2> edge_to_split(int32_t id) const {
    const std::array<int32_t, 3>& t = pieces_[id].nodes;
    int best = -1;
    double best_length = -1;
    for (int pass = 0; pass < 2 && best < 0; ++pass)
      for (int k = 0; k < 3; ++k) {
        const int32_t u = t[k], w = t[(k + 1) % 3];
        if (pass == 0 && rec_.has_edge(u, w)) continue;
        const double length = distance2(u, w);
        if (length > best_length) {
          best_length = length;
          best = k;
        }
      }
    return {t[best], t[(best + 1) % 3]};
  }

  // Splits surface edge (u, w) at its midpoint; the new pieces that are not faces yet go
  // to `queue`. False if the point could not be inserted.
  bool split(int32_t u, int32_t w, std::vector<int32_t>& queue) {
    const int32_t node = insert_on_edge(u, w);
    if (node < 0) return false;
    ++rec_.stats.surface_steiner_points;
    steiner_.push_back(node);
    rec_.required.erase(edge_key(u, w));
    const std::vector<int32_t> holders = pieces_of_edge_[edge_key(u, w)];
    for (int32_t id : holders) {
      if (!alive_[id]) continue;
      const SurfacePiece old = pieces_[id];
      kill(id);
      int k = 0;
      while (!((old.nodes[k] == u && old.nodes[(k + 1) % 3] == w) ||
               (old.nodes[k] == w && old.nodes[(k + 1) % 3] == u)))
        ++k;
      const int32_t x = old.nodes[k], y = old.nodes[(k + 1) % 3], z = old.nodes[(k + 2) % 3];
      for (const std::array<int32_t, 3>& nodes :
           {std::array<int32_t, 3>{x, node, z}, std::array<int32_t, 3>{node, y, z}}) {
        const int32_t child = add_piece({nodes, old.parent});
        if (rec_.has_face(nodes[0], nodes[1], nodes[2])) {
          rec_.recovered.insert(sorted_face(nodes[0], nodes[1], nodes[2]));
          set_tag(nodes, kProtected);
        } else
          queue.push_back(child);
      }
    }
    return true;
  }

  // Moves every surface Steiner point off the surface; returns how many.
  int64_t suppress_all() {
    int64_t done = 0;
    for (bool progress = true; progress;) {
      progress = false;
      for (size_t i = steiner_.size(); i-- > 0;) {
        const int32_t v = steiner_[i];
        if (v < 0) continue;
        std::vector<SurfacePiece> around;
        std::vector<int32_t> ids;
        for (int32_t id : pieces_of_node_[v])
          if (alive_[id]) {
            around.push_back(pieces_[id]);
            ids.push_back(id);
          }
        const SuppressionResult r = suppress_surface_steiner(m_, v, around);
        if (!r.ok) continue;
        rec_.stats.steiner_points += static_cast<int64_t>(r.moved_nodes.size()) - 1;
        for (int32_t id : ids) kill(id);
        for (const SurfacePiece& piece : r.merged) {
          add_piece(piece);
          rec_.recovered.insert(sorted_face(piece.nodes[0], piece.nodes[1], piece.nodes[2]));
          set_tag(piece.nodes, kProtected);
        }
        steiner_[i] = -1;
        ++done;
        progress = true;
      }
    }
    return done;
  }

 private:
  double distance2(int32_t u, int32_t w) const {
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += (m_.node(u)[k] - m_.node(w)[k]) * (m_.node(u)[k] - m_.node(w)[k]);
    return d;
  }

  static constexpr int32_t kProtected = 1;

  // The point that splits missing edge (u, w): where a mesh edge crosses it in its plane
  // (that edge is split there, so the crossing is gone: Shewchuk's and Si's segment
  // splitting), else its midpoint by Bowyer-Watson. The new node, or -1.
  int32_t insert_on_edge(int32_t u, int32_t w) {
    int32_t tet = -1, x = -1, y = -1;
    if (!rec_.has_edge(u, w) && rec_.coplanar_crossing({u, w, -1}, tet, x, y)) {
      const Vec3 a = load(m_.node(u)), d1 = load(m_.node(w)) - a;
      const Vec3 b = load(m_.node(x)), d2 = load(m_.node(y)) - b;
      // a + s d1 = b + t d2, least squares in 3D (the lines meet in exact arithmetic).
      const double a11 = dot(d1, d1), a12 = -dot(d1, d2), a22 = dot(d2, d2);
      const double r1 = dot(d1, b - a), r2 = -dot(d2, b - a);
      const double det = a11 * a22 - a12 * a12;
      if (det > 0) {
        const double s = (r1 * a22 - a12 * r2) / det;
        if (s > 0.01 && s < 0.99) {
          const Vec3 q = a + s * d1;
          const double point[3] = {q.x, q.y, q.z};
          const int32_t node = rec_.new_node(point);
          if (rec_.split_edge_at(tet, x, y, node)) return node;
          rec_.unplaced.push_back(node);
        }
      }
    }
    double mid[3];
    for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (m_.node(u)[k] + m_.node(w)[k]);
    // Split by hand, not by Bowyer-Watson: its cavities are checked exactly only, and near
    // flat ones came out with a negative floating-point volume (S12).
    const int32_t node = rec_.new_node(mid);
    if (rec_.insert_checked(node, m_.node_tet(u))) return node;
    rec_.unplaced.push_back(node);
    return -1;
  }

  // Tags face (a, b, c) if it is a face of the mesh.
  void set_tag(const std::array<int32_t, 3>& t, int32_t tag) {
    rec_.star_of(t[0], star_);
    for (int32_t s : star_) {
      const int32_t* n = m_.tet(s);
      if (local_index(n, t[1]) < 0 || local_index(n, t[2]) < 0) continue;
      int f = 0;
      while (n[f] == t[0] || n[f] == t[1] || n[f] == t[2]) ++f;
      m_.set_face_tag(4 * s + f, tag);
      return;
    }
  }

  int32_t add_piece(const SurfacePiece& piece) {
    const int32_t id = static_cast<int32_t>(pieces_.size());
    pieces_.push_back(piece);
    alive_.push_back(1);
    for (int k = 0; k < 3; ++k) {
      const int32_t a = piece.nodes[k], b = piece.nodes[(k + 1) % 3];
      pieces_of_edge_[edge_key(a, b)].push_back(id);
      pieces_of_node_[a].push_back(id);
      rec_.required.insert(edge_key(a, b));
    }
    return id;
  }

  void kill(int32_t id) {
    alive_[id] = 0;
    const std::array<int32_t, 3>& t = pieces_[id].nodes;
    rec_.recovered.erase(sorted_face(t[0], t[1], t[2]));
  }

  Recoverer& rec_;
  TetMesh& m_;
  std::vector<SurfacePiece> pieces_;
  std::vector<uint8_t> alive_;
  std::unordered_map<uint64_t, std::vector<int32_t>> pieces_of_edge_;
  std::unordered_map<int32_t, std::vector<int32_t>> pieces_of_node_;
  std::vector<int32_t> steiner_, star_;
};

}  // namespace

// The last resort for the triangles flips and interior points left: surface edge splits,
// then the suppression of every point they put on the surface.
void recover_by_surface_splits(Recoverer& rec, TetMesh& mesh, const std::vector<int32_t>& tris,
                               const std::vector<int32_t>& pending,
                               const RecoveryOptions& options) {
  SurfaceSplitter splitter(rec, mesh, tris);
  const int64_t limit = options.max_surface_splits > 0
                            ? options.max_surface_splits
                            : 64 + 4 * static_cast<int64_t>(pending.size());
  std::vector<int32_t> queue(pending.rbegin(), pending.rend());
  int64_t splits = 0;
  while (!queue.empty()) {
    const int32_t id = queue.back();
    queue.pop_back();
    if (!splitter.alive(id) || splitter.recover(id)) continue;
    if (splits >= limit) break;
    const std::array<int32_t, 2> e = splitter.edge_to_split(id);
    if (!splitter.split(e[0], e[1], queue)) continue;
    ++splits;
  }
  rec.stats.suppressed_steiner_points = splitter.suppress_all();
  rec.forget_orientations();  // suppression moved nodes
  splitter.untag_all();
}

}  // namespace tetmesh::generation::recovery
