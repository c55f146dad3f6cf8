// Boundary recovery's first two means (seed §2.5.3): a missing edge or triangle is made a face
// of the mesh by flips that strictly lower the count of mesh faces and edges crossing it,
// else by a Steiner point inside a tet it crosses. Internal to boundary_recovery.cpp and
// surface_splitting.cpp.
#pragma once

#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "generation/boundary_recovery.hpp"
#include "generation/orientation_memo.hpp"
#include "insertion/point_location.hpp"
#include "mesh/mesh_faces.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation::recovery {

inline uint64_t edge_key(int32_t a, int32_t b) {
  if (a > b) std::swap(a, b);
  return static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32 | static_cast<uint32_t>(b);
}

// What must become a face (c >= 0) or an edge (c < 0) of the mesh.
struct Target {
  int32_t a, b, c;
  bool face() const { return c >= 0; }
};

// A crossed element: a face (tet, local face) or an edge (tet, two nodes).
struct Crossing {
  int32_t tet;
  int face;  // -1 for an edge
  int32_t u, v;
};

class Recoverer {
 public:
  Recoverer(TetMesh& mesh, const RecoveryOptions& options) : m_(mesh), options_(options) {}

  std::unordered_set<uint64_t> required;
  bool ring_edge_moves = false;
  std::unordered_set<FaceKey, FaceKeyHash> recovered;
  RecoveryStats stats;
  // Call after moving a node that the recoverer may have seen (its memo is by node ids).
  void forget_orientations() { memo_.forget_all(); }
  const OrientationMemo& orientation_memo() const { return memo_; }
  // A node at q for a split: one a refused split left isolated, else a new one. A node
  // whose split is refused goes back with `unplaced.push_back`.
  int32_t new_node(const double q[3]);
  std::vector<int32_t> unplaced;

  // Flips until the target exists or no flip lowers its crossing count.
  bool recover_by_flips(const Target& t);

  // A Steiner point near the target: its centre (midpoint of the edge, centroid of the
  // triangle) pulled towards the centroid of the tet holding it (first attempt) or of a
  // tet the target crosses (later ones). Only a point strictly inside a tet is used, so the
  // 1-4 split never touches a recovered face. With `triangle` (3 nodes: the input triangle
  // being recovered), the point keeps a height over its plane (see keep_off_plane).
  bool add_steiner(const Target& t, int attempt, const int32_t* triangle = nullptr);

  // The tets the target crosses (grown while needed) re-coned from one of its nodes, so the
  // target appears without a Steiner point (cavity_retetrahedralization.cpp): for the
  // crossings no sequence of single flips removes. False, with the mesh unchanged, if no
  // node of the target sees the whole cavity, or the cavity would remove a recovered face
  // or a required edge.
  bool recover_by_cavity(const Target& t);

  // A mesh edge that crosses the missing edge t in its plane (tet, x, y); false if none.
  bool coplanar_crossing(const Target& t, int32_t& tet, int32_t& x, int32_t& y);

  // Splits edge (x, y) of tet at the new node `node` (near the edge): every tet around it
  // in two. False, with the mesh unchanged, if the ring is open or a new tet is not
  // positive.
  bool split_edge_at(int32_t tet, int32_t x, int32_t y, int32_t node);

  // Splits face `face` of tet (and its twin) at the new node `node` (near the face): both
  // tets in three. False, with the mesh unchanged, on the hull or if a new tet is not
  // positive.
  bool split_face_at(int32_t tet, int face, int32_t node);

  // Puts the isolated node `node` into the tet, face or edge that holds it (split 1-4,
  // 2-6 or n-2n); false, with the mesh unchanged, if a new tet would not be positive.
  bool insert_checked(int32_t node, int32_t hint);

  bool exists(const Target& t);
  // Star walks with this recoverer's scratch (large stars stay linear).
  bool has_face(int32_t a, int32_t b, int32_t c) {
    return mesh_has_face(m_, a, b, c, probe_, visited_);
  }
  bool has_edge(int32_t a, int32_t b) { return mesh_has_edge(m_, a, b, probe_, visited_); }
  void star_of(int32_t v, std::vector<int32_t>& out) const {
    m_.tets_around_node(v, out, visited_);
  }

 private:
  const double* p(int32_t v) const { return m_.node(v); }
  // geometry::orient3d on nodes, through the memo. Inline: it is called 100 million times
  // on S01, and as a call it cost 33 instructions besides the filter.
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
    if (!options_.memoize_orientations) return geometry::orient3d(p(a), p(b), p(c), p(d));
    return memo_.orient3d(a, b, c, d, p(a), p(b), p(c), p(d));
  }
  // Replaces every old tet by copies with one of its `replaced` nodes set to `node`.
  bool split_at(const std::vector<int32_t>& old, const std::vector<int32_t>& replaced,
                int32_t node);
  // A new tet must be positive exactly and in the floating-point sign TetMesh::check uses.
  bool positive(int32_t a, int32_t b, int32_t c, int32_t d) const;

  // The open segment (a, b) crosses the open triangle (u, v, w) at one point.
  bool segment_crosses_triangle(int32_t a, int32_t b, int32_t u, int32_t v, int32_t w) const;

  // The open segments (a, b) and (u, v) cross at one point (coplanar, not collinear).
  bool segments_cross(int32_t a, int32_t b, int32_t u, int32_t v) const;

  // Does this face / edge count against the target?
  int face_cost(const Target& t, int32_t x, int32_t y, int32_t z) const;
  int edge_cost(const Target& t, int32_t x, int32_t y) const;

  // Crossed faces and edges, by a search over tets from the star of t.a that expands only
  // tets holding a crossed element (that set is connected through faces). Each face and
  // edge is evaluated once per collect (collect_cache_ below); the order of crossings_ and
  // hit_ is that of evaluating every face and edge of every visited tet.
  void collect(const Target& t);

  // face_cost / edge_cost through the per-collect caches (same results).
  int cached_face_cost(const Target& t, int32_t u, int32_t v, int32_t w);
  int cached_edge_cost(const Target& t, int32_t x, int32_t y);
  // orient(t.a, t.b, x, y) for a segment target, cached by edge (sign by direction).
  int target_edge_orient(const Target& t, int32_t x, int32_t y);
  // orient(t.a, t.b, t.c, x) for a face target, cached by node.
  int target_plane_side(const Target& t, int32_t x);
  // The open segments (a, b) and (u, v), coplanar with no shared node, cross at one point.
  bool coplanar_segments_cross(int32_t a, int32_t b, int32_t u, int32_t v) const;

  // Per-collect memo of the target's tests by edge and by node: within one collect the
  // triangles on an edge share its orient(a, b, x, y), an edge is in many visited tets and a
  // node in many edges. Entries are valid in the current epoch only (a new one per collect).
  struct EdgeEntry {
    uint64_t key;
    uint32_t epoch;
    int8_t orient;  // orient(t.a, t.b, min, max), kUnknownSign if not yet computed
  };
  static constexpr int8_t kUnknownSign = 2;
  EdgeEntry& edge_entry(int32_t x, int32_t y);
  std::vector<EdgeEntry> edge_table_;
  size_t edge_table_used_ = 0;
  uint32_t cache_epoch_ = 0;
  std::vector<uint32_t> side_epoch_;
  std::vector<int8_t> side_;
  std::vector<int8_t> face_cost_of_;  // by tet * 4 + face, for tets collect has processed

  // A flip described by nodes, so it stays meaningful after other flips renumber slots:
  // a 2-3 flip of face (x, y, z), or the removal of edge (x, y) by a ring triangulation.
  struct Move {
    int delta = 0;
    bool edge_removal = false;
    int32_t x = -1, y = -1, z = -1;
    std::vector<int32_t> new_nodes;
    std::vector<uint64_t> created;  // keys of the edges it creates
  };

  void face_flip_move(const Target& t, int32_t tet, int face, std::vector<Move>& moves);

  // Fills ring_ for edge (u, v) of tet; false if the edge may not or cannot be removed.
  bool removable_ring(int32_t tet, int32_t u, int32_t v);

  void edge_removal_move(const Target& t, int32_t tet, int32_t u, int32_t v,
                         std::vector<Move>& moves);

  // Every flip of a crossed element; with `around`, also the 2-3 flips of the faces around
  // crossed edges (they shrink the edge's ring, so that its removal may become possible).
  void gather_moves(const Target& t, bool around, std::vector<Move>& moves);

  // The tets a move replaces, found from its nodes in the current mesh; false if gone.
  bool old_tets_of(const Move& m, std::vector<int32_t>& old);

  // Faces that appear once among the tets (4 node ids each), sorted.
  static std::vector<FaceKey> hull_faces(const std::vector<int32_t>& nodes);
  // The move still fits the mesh: its new tets fill exactly the old tets' cavity.
  bool same_hull(const std::vector<int32_t>& old, const std::vector<int32_t>& new_nodes) const;

  // Applies the move; the replaced tets' nodes go to undo_nodes, the new slots to slots_.
  bool apply(const Move& m, std::vector<int32_t>& undo_nodes);

  // Puts back the tets a move replaced. Its new tets are found by their nodes: a nested
  // move that was undone in between may have put them in other slots.
  void undo(const Move& m, const std::vector<int32_t>& undo_nodes);

  static const Move* best_of(const std::vector<Move>& moves);

  // One step: the best flip that lowers the crossing count, else a sequence of up to
  // `depth` flips that lowers it in sum (the first ones may raise it), else false. A failed
  // sequence is undone.
  bool flip_best(const Target& t, int depth, int raised);

  // Cones the cavity `cavity_` from `apex` (growing it across faces the apex does not see);
  // false, with the mesh unchanged, if that fails or the target is still missing.
  bool cone_cavity(const Target& t, int32_t apex);

  TetMesh& m_;
  RecoveryOptions options_;
  std::vector<int32_t> cavity_;
  std::vector<uint8_t> in_cavity_;  // all zero between uses
  std::vector<Crossing> crossings_;
  std::vector<int32_t> hit_, queue_, slots_, star_, old_, probe_;
  mutable std::vector<uint8_t> visited_;  // all zero between uses
  // Node coordinates stay put while the recoverer works (Steiner points are new nodes),
  // except a reused unplaced node (new_node() forgets the memo then) and the surface
  // points suppression moves (recover_by_surface_splits forgets it after).
  mutable OrientationMemo memo_;
  PointLocator locator_;
  std::unordered_set<uint64_t> removed_;  // edges removed by neutral flips of this target
  int neutral_left_ = 0;
  EdgeRing ring_;
  std::vector<int> dp_cost_, dp_split_, dp_diagonal_;  // the ring triangulation's interval tables
};

}  // namespace tetmesh::generation::recovery
