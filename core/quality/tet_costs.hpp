// The cost of every tet of a mesh, kept current by whoever changes the mesh: the topological
// pass, the smoother and the optimizer share one table, so none of them recomputes another's.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

// A tet cost of four points, e.g. quality::cost or quality::cost_seed.
using TetCostFn = double (*)(const double*, const double*, const double*, const double*);

struct TetCosts {
  TetCostFn cost_fn = nullptr;
  std::vector<double> cost;  // per slot; dead slots hold -1

  double compute(const TetMesh& m, int32_t t) const {
    const int32_t* n = m.tet(t);
    return cost_fn(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]));
  }
  void refresh(const TetMesh& m, int32_t t) {
    if (cost.size() < static_cast<size_t>(m.tet_slot_count())) cost.resize(m.tet_slot_count(), -1);
    cost[t] = compute(m, t);
  }
  void refresh_all(const TetMesh& m) {
    cost.assign(m.tet_slot_count(), -1);
    for (int32_t t = 0; t < m.tet_slot_count(); ++t)
      if (m.tet_alive(t)) cost[t] = compute(m, t);
  }
  double max_cost(const TetMesh& m) const {
    double worst = 0;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t)
      if (m.tet_alive(t) && cost[t] > worst) worst = cost[t];
    return worst;
  }
};

}  // namespace tetmesh
