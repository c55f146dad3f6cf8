// Node perturbation (seed §2.3): move a node along the descent direction of the worst tet
// around it, the step clipped by beta times the smallest inscribed radius around the node.
//
// Default mode goes past the seed: nodes are moved one at a time (Gauss-Seidel), and a
// move is kept only if the max cost of the node's star drops; otherwise the step is halved
// a few times and finally rejected. So no tet is ever inverted and the mesh's max cost
// never rises. Seed mode is the published Jacobi sweep without that guard.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh {

struct SmoothingOptions {
  int sweeps = 5;
  double beta = 0.1;
  bool seed_mode = false;
  int halvings = 6;  // default mode: step halvings before a move is rejected
};

struct SmoothingStats {
  int64_t moves = 0;  // accepted node moves
};

class Smoother {
 public:
  Smoother(TetMesh& mesh, TetCosts& costs, const SmoothingOptions& options);

  // Runs the sweeps over `nodes` (duplicates, fixed and boundary nodes are ignored).
  // Appends every tet whose node moved to touched_tets (once per run). Returns false if
  // cancelled between sweeps.
  bool run(const std::vector<int32_t>& nodes, std::vector<int32_t>& touched_tets,
           const std::function<bool()>& cancel = {});

  const SmoothingStats& stats() const { return stats_; }

 private:
  bool move_guarded(int32_t v, const int32_t* star, int count, std::vector<int32_t>& touched_tets);
  void add_touched(const int32_t* tets, int count, std::vector<int32_t>& touched_tets);
  void seed_sweep(const std::vector<int32_t>& nodes, std::vector<int32_t>& touched_tets);

  TetMesh& mesh_;
  TetCosts& costs_;
  SmoothingOptions options_;
  SmoothingStats stats_;
  std::vector<int32_t> star_;
  std::vector<int32_t> star_offsets_, star_tets_;  // stars of the marked nodes (CSR)
  std::vector<uint8_t> visited_;                   // scratch for star walks
  std::vector<uint8_t> marked_;                    // scratch for de-duplicating nodes
  std::vector<uint8_t> touched_mark_;              // tets already in this run's touched list
  std::vector<double> trial_costs_;
  std::vector<Vec3> gradients_;  // scratch: gradients of the nearly-worst tets
};

}  // namespace tetmesh
