// A bounded lookahead at the worst tets left when a cycle stalls (issue 9): composite moves
// for a tet t that no single flip and no single node move improves.
//  - (flip, flip): a flip of a cavity next to t (not containing t) whose new tets all stay
//    below t's cost, after which a flip of t lowers the local max. The second flip is
//    evaluated on the first one's new tets without touching the mesh; only the best pair is
//    applied.
//  - (smooth the 2-ring, flip): for each flip t could make (2-3 across an interior face,
//    removal of an interior edge), the free nodes of its new tets and their free neighbours
//    (the 2-ring of t) are moved by a compass search whose objective is the flip's new tets
//    and the tets around them, never letting any tet rise to t's cost; taken with the flip
//    only if the flip then lowers the local max.
// Both are never worse for the max cost: every tet they make or change ends below t's cost
// less the tolerance. Boundary faces, boundary and fixed nodes and regions are kept (only
// interior faces and closed rings of interior edges are flipped, only movable nodes move).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh {

struct LookaheadOptions {
  double tolerance = 1e-6;  // the composite move must end below t's cost less this
  int max_ring = 12;        // largest edge ring removed
  // Stop at the first stuck tet no move fixes: then every move taken lowers the mesh's max
  // (the stuck tets are the worst, worst first), and a mesh whose worst tet is out of reach
  // is left exactly as it was.
  bool stop_at_first_failure = false;
  int smoothing_rounds = 2;  // passes over the 2-ring nodes per prospective flip
};

enum class LookaheadMove : int { kFlipFlip = 1, kSmoothFlip = 2 };

struct LookaheadStats {
  int64_t flip_flips = 0;    // (flip, flip) pairs taken (their flips are not counted elsewhere)
  int64_t smooth_flips = 0;  // (2-ring smoothing, flip) moves taken
  int64_t nodes_moved = 0;   // nodes the smoothing moves of those moved
  int64_t tets_tried = 0;
};

class Lookahead {
 public:
  Lookahead(TetMesh& mesh, TetCosts& costs, const LookaheadOptions& options);

  // Tries the tets of `stuck` still alive, worst first (ties by slot): (flip, flip) first,
  // then (smooth the 2-ring, flip). Nodes of every changed tet are appended to
  // touched_nodes; on_move is called after each move taken. Returns the moves taken.
  int64_t run(const std::vector<int32_t>& stuck, std::vector<int32_t>& touched_nodes,
              const std::function<void(LookaheadMove)>& on_move = {});

  const LookaheadStats& stats() const { return stats_; }

  // A flip: old tets (mesh slots) replaced by new tets (4 nodes each).
  struct Flip {
    double max_cost = 0;
    std::vector<int32_t> old_tets;
    std::vector<int32_t> new_nodes;
  };

 private:
  bool flip_then_flip(int32_t t, std::vector<int32_t>& touched_nodes);
  bool smooth_then_flip(int32_t t, std::vector<int32_t>& touched_nodes);
  // Flips of cavities around tet u that avoid tet `avoid`, all new tets below `bound`.
  void flips_of(int32_t u, int32_t avoid, double bound, std::vector<Flip>& out);
  // The best flip containing t whose new tets stay below bound.
  bool best_flip_of(int32_t t, double bound, Flip& best);
  // The best flip of t after `first` (not applied): cavities that `first` changed only.
  double best_second_flip(int32_t t, const Flip& first, double bound, Flip* second);
  void apply(const Flip& flip, std::vector<int32_t>& touched_nodes, std::vector<int32_t>& slots);
  bool face_flip(int32_t t, int f, double bound, Flip& out) const;
  bool edge_removal(int32_t t, int32_t a, int32_t b, int32_t avoid, double bound, Flip& out);

  TetMesh& mesh_;
  TetCosts& costs_;
  LookaheadOptions options_;
  LookaheadStats stats_;
  EdgeRing ring_;
  std::vector<int32_t> star_, slots_;
  std::vector<uint8_t> visited_;
};

}  // namespace tetmesh
