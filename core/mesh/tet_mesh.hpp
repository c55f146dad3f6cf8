// TetMesh: struct-of-arrays tetrahedral mesh with face adjacency, region references,
// tagged boundary faces, fixed-node flags and a free list of dead tet slots.
//
// Conventions
//  - nodes and tets are 0-based; a tet slot t owns tet_nodes[4t..4t+3], positive
//    orientation: orient3d(v0, v1, v2, v3) > 0. A dead slot has tet_nodes[4t] == -1.
//  - local face f is opposite local vertex f; kLocalFaceNodes lists its nodes so that
//    the face normal points out of the tet.
//  - neighbor code of face (t, f) is 4*t' + f' of the tet on the other side, or -1 (hull).
//  - every face on the boundary carries a tag (face_tag != kInteriorFace): hull faces,
//    faces between different region references, and triangles the caller declared.
//    Edges of boundary faces are protected; boundary nodes never move.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tetmesh {

inline constexpr int32_t kNoNeighbor = -1;
inline constexpr int32_t kInteriorFace = INT32_MIN;
inline constexpr int32_t kDefaultBoundaryTag = 0;

inline constexpr int kLocalFaceNodes[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
inline constexpr int kLocalEdgeNodes[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

// Tets around an edge (a, b) in rotation order. For a closed ring (interior edge, no
// boundary face touches it) tets[i] = {a, b, ring[i], ring[i+1 mod n]} as a node set and
// ring.size() == tets.size(). For an open ring (the edge lies on the boundary)
// ring.size() == tets.size() + 1, ring.front() and ring.back() are the apexes of the two
// boundary faces that end the ring. Orientation: orient3d(a, b, ring[i], ring[i+1]) > 0.
struct EdgeRing {
  int32_t a = -1, b = -1;
  std::vector<int32_t> tets;
  std::vector<int32_t> ring;
  bool closed = false;
  // Only for open rings: the boundary faces (neighbor codes 4t+f) at each end.
  int32_t first_face = -1, last_face = -1;
};

// A mesh's state in about half the memory of a copy: no face adjacency (rebuilt on restore)
// and the tags of boundary faces only. What the optimizer's fallbacks and the C API's strong
// guarantee put back (a full copy of a 1M-tet mesh is 60 MB; this is about 30).
struct TetMeshSnapshot {
  std::vector<double> xyz;
  std::vector<int32_t> tet_nodes, free_slots, node_tet;
  // Per slot, or one value for every slot (tet_region) and empty for origin t at slot t
  // (tet_origin): the common cases take no memory.
  std::vector<int32_t> tet_region, tet_origin;
  std::vector<uint8_t> node_fixed, node_on_boundary, node_nonmanifold;
  std::vector<int32_t> boundary_codes, boundary_tags;  // faces 4 t + f not kInteriorFace
  bool reoriented = false;
};

struct MeshCheck {
  bool ok = true;
  int32_t tet = -1;     // first offending tet slot, -1 if none or not tet-specific
  int64_t count = 0;    // how many elements fail
  std::string message;  // the count and the first few failures
};

// The undo log of a TetMesh (TetMesh::start_undo_log): the value each tet slot and node had
// at the start, saved the first time the mesh writes it, so that a try (an insertion and the
// flips and smoothing after it) is taken back in time proportional to what it changed. A copy
// of the whole mesh per try cost O(mesh): about 400 MB for 6M tets. The caller owns the log,
// so its buffers serve every try.
class TetMeshUndoLog {
 public:
  // Slots below start_tet_slot_count() written since the start (killed, reused, a neighbour
  // link or a tag changed), each once, in the order first written. Slots from
  // start_tet_slot_count() on were appended since.
  const std::vector<int32_t>& written_tet_slots() const { return slots_; }
  // Nodes below start_node_count() written since the start, or handed out for writing by the
  // non-const TetMesh::node(v) (so a superset of the moved nodes), each once. Nodes from
  // start_node_count() on were added since.
  const std::vector<int32_t>& written_nodes() const { return nodes_; }
  int32_t start_tet_slot_count() const { return slot_count_; }
  int32_t start_node_count() const { return node_count_; }

 private:
  friend class TetMesh;
  struct SlotRecord {
    int32_t nodes[4], neighbors[4], tags[4], region, origin;
  };
  struct NodeRecord {
    double xyz[3];
    int32_t tet;
    uint8_t fixed, on_boundary, nonmanifold;
  };
  bool wants_slot(int32_t t) const { return t < slot_count_ && slot_stamp_[t] != stamp_; }
  bool wants_node(int32_t v) const { return v < node_count_ && node_stamp_[v] != stamp_; }

  // A slot or node is saved once per start: its stamp is then the start's.
  uint32_t stamp_ = 0;
  std::vector<uint32_t> slot_stamp_, node_stamp_;
  std::vector<int32_t> slots_, nodes_;
  std::vector<SlotRecord> slot_records_;
  std::vector<NodeRecord> node_records_;
  // The free list below free_low_ is untouched; the entries popped from under it, in the order
  // popped, are what rollback puts back above it.
  size_t free_low_ = 0;
  std::vector<int32_t> popped_free_;
  int32_t slot_count_ = 0, node_count_ = 0;
};

class TetMesh {
 public:
  TetMesh() = default;

  // Builds a mesh from arrays whose node ids are in index base `index_base` (0 or 1; the
  // mesh itself is 0-based). The one validation path of every mesh that enters tetmesh:
  // finite coordinates, node ids in range, four distinct nodes per tet, nonzero volumes
  // (computed scale-free), one orientation (all negative: reoriented, see reoriented()),
  // no face in more than two tets, and the embedding: the two tets of an interior face on
  // opposite sides of it, no two tets with the same four nodes. tet_refs may be empty (all
  // 0). Throws Error(kInvalidMesh) whose message counts the failing elements and names the
  // first ones, with ids in index_base. allow_inverted (a tangled mesh, e.g. after a boundary
  // moved): tets with negative or zero volume are kept as given, as inverted tets (only a
  // mesh with every tet negative is still reoriented); the combinatorial checks still apply.
  static TetMesh from_arrays(std::vector<double> xyz, std::vector<int32_t> tets,
                             std::vector<int32_t> tet_refs, int index_base = 0,
                             bool allow_inverted = false);
  // True if from_arrays found every tet negatively oriented and reversed them all.
  bool reoriented() const { return reoriented_; }

  // Declares boundary triangles (0-based node triples, any winding) with tags (empty: 0).
  // Every triangle must be a face of the mesh (found through a face hash over all tets, so
  // pinched nodes and high valences cost nothing extra). Declared tags replace default tags
  // of hull and region-interface faces; other hull/interface faces keep kDefaultBoundaryTag.
  // Messages name ids in index base `message_base`. Strong guarantee: on error the mesh is
  // unchanged.
  void set_boundary_triangles(const std::vector<int32_t>& tris, const std::vector<int32_t>& tags,
                              int message_base = 0);
  // Replaces the set of user-fixed nodes. Strong guarantee.
  void set_fixed_nodes(const std::vector<int32_t>& nodes);
  // Appends n isolated nodes (no tet, not fixed, not on the boundary) with coordinates
  // xyz[3i..3i+2], amortized O(n); returns the id of the first. Insertion gives them tets.
  // Throws Error(kInvalidArgument) for non-finite coordinates or a node count past INT32_MAX.
  int32_t add_nodes(const double* xyz, int32_t n);

  // Makes room for `slots` tet slots in all, so a batch that adds many tets (point insertion)
  // grows the arrays once instead of by an eighth at a time.
  void reserve_tet_slots(int64_t slots);

  // Replaces every coordinate (3 * node_count() finite values, not checked here). Tets may
  // become inverted: the connectivity, tags and flags stay, check(false) still holds.
  void set_coordinates(const double* xyz);
  // Live tets whose orientation is not positive (inverted or flat).
  int64_t inverted_count() const;

  // Sizes
  int32_t node_count() const { return static_cast<int32_t>(node_fixed_.size()); }
  int32_t tet_slot_count() const { return static_cast<int32_t>(tet_region_.size()); }
  int32_t live_tet_count() const {
    return tet_slot_count() - static_cast<int32_t>(free_slots_.size());
  }

  // Element access
  bool tet_alive(int32_t t) const { return tet_nodes_[4 * t] >= 0; }
  const int32_t* tet(int32_t t) const { return &tet_nodes_[4 * t]; }
  int32_t region(int32_t t) const { return tet_region_[t]; }
  int32_t neighbor(int32_t t, int f) const { return tet_neighbors_[4 * t + f]; }
  int32_t face_tag(int32_t t, int f) const { return face_tags_[4 * t + f]; }
  bool face_is_boundary(int32_t t, int f) const { return face_tags_[4 * t + f] != kInteriorFace; }

  const double* node(int32_t v) const { return &xyz_[3 * v]; }
  double* node(int32_t v) {
    if (undo_.log != nullptr && undo_.log->wants_node(v)) save_node(v);
    return &xyz_[3 * v];
  }
  const std::vector<double>& coordinates() const { return xyz_; }
  bool node_fixed(int32_t v) const { return node_fixed_[v] != 0; }
  bool node_on_boundary(int32_t v) const { return node_on_boundary_[v] != 0; }
  bool node_movable(int32_t v) const { return node_fixed_[v] == 0 && node_on_boundary_[v] == 0; }
  // True if the tets around v are not all connected through faces that contain v (two
  // parts of the mesh touch at v or along an edge through v). Such nodes are always on the
  // boundary; boundary flips leave their edges alone.
  bool node_nonmanifold(int32_t v) const { return node_nonmanifold_[v] != 0; }
  // One live tet incident to v, or -1 for an isolated node.
  int32_t node_tet(int32_t v) const { return node_tet_[v]; }

  // Geometry
  double tet_volume(int32_t t) const;
  double total_volume() const;

  // Star queries (walk through face adjacency from node_tet).
  void tets_around_node(int32_t v, std::vector<int32_t>& out) const;
  // Same, faster for hot loops: `visited` is caller scratch of at least tet_slot_count()
  // zero bytes, and is all zero again on return.
  void tets_around_node(int32_t v, std::vector<int32_t>& out, std::vector<uint8_t>& visited) const;
  // Ring of edge (a, b) starting from tet t that contains both nodes. With
  // closed_only, the walk gives up (out.closed == false, out incomplete) as soon as it meets
  // a boundary face or passes max_tets tets: the cheap answer for interior edge removal.
  void edge_ring(int32_t t, int32_t a, int32_t b, EdgeRing& out, bool closed_only = false,
                 int max_tets = INT32_MAX) const;

  // Replaces the live tets `old_tets` (a connected cavity) by new tets given as 4 node ids
  // each, in positive orientation, all with region `region`. Faces of new tets that match
  // an external face of the cavity take over its neighbor link and tag; faces shared by two
  // new tets become interior. A face matching neither becomes a hull face with
  // `unmatched_face_tag`; if that is kInteriorFace, an unmatched face is an internal error
  // (and so is an external face left unmatched). Updates node_tet. Writes the new slots
  // (reused from the free list first) to new_slots.
  void replace_tets(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                    int new_count, int32_t region, int32_t unmatched_face_tag,
                    std::vector<int32_t>& new_slots);
  // Same, with a region per new tet (regions[i] for new tet i): the cavity of an edge on a
  // region interface. Faces between new tets of different regions come out interior; the
  // caller tags them (set_face_tag) before the mesh is checked.
  void replace_tets(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                    int new_count, const int32_t* regions, int32_t unmatched_face_tag,
                    std::vector<int32_t>& new_slots);
  // Sets the tag of face `code` (4 t + f of a live tet) and of its twin across the face; a
  // boundary tag also marks the face's three nodes as boundary nodes. For cavity operations
  // that split a tagged face into pieces (edge split on the surface).
  void set_face_tag(int32_t code, int32_t tag);

  // Where each tet slot came from: the slot it had at the last reset_tet_origins() (at
  // from_arrays: its index in the input), or -1 for a tet made since by replace_tets (a flip,
  // split, collapse or insertion). compact and compact_spatially carry it along.
  int32_t tet_origin(int32_t t) const { return tet_origin_[t]; }
  void reset_tet_origins();
  // Compacts with the tets that kept an origin first, in increasing origin (so untouched tets
  // keep their relative order), then the new tets in slot order.
  void compact_by_origin();
  // Removes the nodes that no live tet holds (an edge collapse leaves them) and renumbers the
  // others in order; returns the old id of each remaining node.
  std::vector<int32_t> drop_isolated_nodes();

  // Moves live tets to slots 0..n-1 (keeping their order) and drops the free list.
  void compact();
  // Same, ordering the tets along a Morton curve of their centroids, so that neighbors sit
  // in nearby slots (cache locality for star walks and ring rotations).
  void compact_spatially();
  // Renumbers the nodes: node v becomes new_id[v] (a permutation). Coordinates, flags and
  // tets follow; nothing else changes.
  void renumber_nodes(const std::vector<int32_t>& new_id);
  // A permutation of the nodes along a Morton curve, for renumber_nodes.
  std::vector<int32_t> spatial_node_order() const;

  // Live tets as flat 0-based arrays (slot order), and their region refs.
  std::vector<int32_t> live_tet_nodes() const;
  std::vector<int32_t> live_tet_regions() const;
  // Boundary faces as node triples and tags, each once: hull faces wound outward, region
  // interfaces outward from the smaller region, declared faces inside one region with their
  // nodes in ascending order after the smallest. Sorted, so two meshes can be compared.
  void boundary_faces(std::vector<int32_t>& tris, std::vector<int32_t>& tags) const;

  // The state of the mesh, and the mesh back from it: restore gives the same arrays (every
  // live slot's nodes, neighbors, tags, region, origin; node flags, node_tet, free list).
  // Strong guarantee: if restore throws (out of memory rebuilding the adjacency), *this and
  // s are unchanged; otherwise s is left empty.
  TetMeshSnapshot snapshot() const;
  void restore(TetMeshSnapshot&& s);

  // Validity: live slots have distinct in-range nodes, positive volume (unless
  // !require_positive; the sign is computed scale-free), symmetric adjacency matching shared
  // faces, no face shared by three tets, the embedding (a shared face wound oppositely in
  // its two tets, i.e. they lie on opposite sides; no two tets on the same four nodes), equal
  // tags on both sides, region changes only across boundary faces, node_tet incident, free
  // list consistent. The message counts the failing elements, ids in index base `base`.
  // `threads` >= 2: the per-tet tests of the second half of the slots run on a second thread
  // (the result is the same).
  MeshCheck check(bool require_positive = true, int base = 0, int threads = 1) const;

  // Undo log. From start_undo_log(log) on, the mesh saves in `log` the state of every slot and
  // node before it first writes it (replace_tets, set_face_tag, add_nodes, set_coordinates,
  // the non-const node(v)). rollback_undo_log() then puts back every array as it was at the
  // start: dead slots' contents, the free list in its order, the slot and node counts, the
  // coordinates bit for bit; stop_undo_log() keeps the changes. Either ends the logging, in
  // time proportional to what changed. While logging, the mutators that rewrite whole arrays
  // (compact*, renumber_nodes, drop_isolated_nodes, reset_tet_origins, set_boundary_triangles,
  // set_fixed_nodes, restore) fail with kInternal. Single-threaded: a logging mesh is written by
  // one thread. A pointer from node(v) taken before the start is not watched. A copy of the
  // mesh does not log, and a mesh assigned to stops logging (without rollback). Off, the cost
  // is a null test in node(v) and in a cavity replacement.
  void start_undo_log(TetMeshUndoLog& log);
  void rollback_undo_log();
  void stop_undo_log();
  bool logging_undo() const { return undo_.log != nullptr; }
  // Every array equal to other's element by element, dead slots and the free list's order
  // included, coordinates bit for bit: the two meshes answer every operation the same way.
  bool same_arrays(const TetMesh& other) const;

 private:
  void rebuild_adjacency(int base);      // throws on faces in three tets (ids in base)
  void check_embedding(int base) const;  // throws on folded or identical tet pairs
  void compact_in_order(const std::vector<int32_t>& order);  // order: live slots
  void mark_default_boundary();
  void update_boundary_nodes();
  int32_t allocate_slot();
  // Undo log: save a slot or node's state (the caller checked wants_slot / wants_node), and
  // fail when a whole-array mutator runs while logging.
  void save_slot(int32_t t);
  void save_node(int32_t v);
  void save_slot_if_wanted(int32_t t) {
    if (undo_.log != nullptr && undo_.log->wants_slot(t)) save_slot(t);
  }
  void save_node_if_wanted(int32_t v) {
    if (undo_.log != nullptr && undo_.log->wants_node(v)) save_node(v);
  }
  void require_no_undo_log(const char* operation) const;
  // replace_tets with one region, or one per new tet when `regions` is not null.
  void replace_cavity(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                      int new_count, int32_t region, const int32_t* regions,
                      int32_t unmatched_face_tag, std::vector<int32_t>& new_slots);

  std::vector<double> xyz_;
  std::vector<int32_t> tet_nodes_;
  std::vector<int32_t> tet_neighbors_;
  std::vector<int32_t> face_tags_;
  std::vector<int32_t> tet_region_;
  std::vector<int32_t> tet_origin_;
  std::vector<int32_t> free_slots_;
  std::vector<int32_t> node_tet_;
  std::vector<uint8_t> node_fixed_;
  std::vector<uint8_t> node_on_boundary_;
  std::vector<uint8_t> node_nonmanifold_;
  bool reoriented_ = false;
  // The log being written, or null. Not copied: a copy of a logging mesh does not log, and
  // an assignment ends the target's logging.
  struct UndoLink {
    TetMeshUndoLog* log = nullptr;
    UndoLink() = default;
    UndoLink(const UndoLink&) noexcept {}
    UndoLink& operator=(const UndoLink&) noexcept {
      log = nullptr;
      return *this;
    }
  } undo_;
};

}  // namespace tetmesh
