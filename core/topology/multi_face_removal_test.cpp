#include "topology/multi_face_removal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_invariants.hpp"
#include "quality/quality.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh {
namespace {

// A convex n-gon u_0..u_{n-1} (radius 1, z = 0) fanned from u_0, between p = (0, 0, -h)
// (node 0) and q = (0, 0, h) (node 1): 2 (n - 2) tets whose n - 2 polygon triangles are all
// sandwiched between p and q. Their best replacement is the n tets around the edge pq.
TetMesh sandwiched_fan(int n, double h) {
  std::vector<double> xyz = {0, 0, -h, 0, 0, h};
  for (int i = 0; i < n; ++i) {
    const double angle = 2 * M_PI * i / n;
    xyz.insert(xyz.end(), {std::cos(angle), std::sin(angle), 0.0});
  }
  std::vector<int32_t> tets;
  for (int i = 1; i + 1 < n; ++i) {
    const int32_t a = 2, b = 2 + i, c = 3 + i;  // counter-clockwise seen from q
    tets.insert(tets.end(), {a, b, c, 1});
    tets.insert(tets.end(), {a, c, b, 0});
  }
  return TetMesh::from_arrays(xyz, tets, {});
}

TetCosts costs_of(const TetMesh& m) {
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  return costs;
}

// The face of tet t opposite node p.
int face_opposite(const TetMesh& m, int32_t t, int32_t p) {
  for (int k = 0; k < 4; ++k)
    if (m.tet(t)[k] == p) return k;
  return -1;
}

void apply(TetMesh& m, const MultiFaceRemoval& r) {
  std::vector<int32_t> slots;
  m.replace_tets(r.old_tets.data(), static_cast<int>(r.old_tets.size()), r.new_nodes.data(),
                 static_cast<int>(r.new_nodes.size() / 4), m.region(r.old_tets[0]), kInteriorFace,
                 slots);
}

TEST(MultiFaceRemoval, ReplacesTheWholeSandwichedFanByTheTetsAroundTheNewEdge) {
  TetMesh m = sandwiched_fan(6, 0.5);
  const MeshSnapshot before = snapshot(m, quality::cost);
  const TetCosts costs = costs_of(m);
  const double old_max = costs.max_cost(m);
  MultiFaceRemoval r;
  // Tet 1 is {u0, u2, u1, p}: its face opposite p is the first fan triangle.
  ASSERT_TRUE(find_multi_face_removal(m, costs, 1, face_opposite(m, 1, 0), old_max, 8, r));
  EXPECT_EQ(r.old_tets.size(), 8u);        // all 4 triangles of the fan
  EXPECT_EQ(r.new_nodes.size(), 6u * 4u);  // one tet per hexagon edge
  EXPECT_LT(r.max_cost, old_max);
  apply(m, r);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_EQ(m.live_tet_count(), 6);
  const TetCosts after = costs_of(m);
  EXPECT_DOUBLE_EQ(after.max_cost(m), r.max_cost);
  // Every new tet holds the edge pq.
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      const int32_t* n = m.tet(t);
      EXPECT_NE(std::find(n, n + 4, 0), n + 4);
      EXPECT_NE(std::find(n, n + 4, 1), n + 4);
    }
}

// The single flips of the worst-first pass (2-3, 3-2, 4-4, ring removals) cannot reach what
// one multi-face removal does on this fan: the case the move exists for.
TEST(MultiFaceRemoval, ReachesAMaxCostThatSingleFlipsDoNot) {
  TetMesh flipped = sandwiched_fan(7, 0.5);
  TetCosts costs = costs_of(flipped);
  const MeshSnapshot before = snapshot(flipped, quality::cost);
  TopologyOptions single_flips;
  single_flips.multi_face_depth = 0;
  TopologyPass pass(flipped, costs, single_flips);
  std::vector<int32_t> all, touched;
  for (int32_t t = 0; t < flipped.tet_slot_count(); ++t) all.push_back(t);
  pass.run(all, touched);
  EXPECT_EQ(compare_invariants(before, flipped, quality::cost), "");
  const double by_flips = costs.max_cost(flipped);

  TetMesh removed = sandwiched_fan(7, 0.5);
  const TetCosts fan_costs = costs_of(removed);
  MultiFaceRemoval r;
  ASSERT_TRUE(find_multi_face_removal(removed, fan_costs, 1, face_opposite(removed, 1, 0),
                                      fan_costs.max_cost(removed), 8, r));
  apply(removed, r);
  EXPECT_EQ(compare_invariants(before, removed, quality::cost), "");
  // No single flip improves the fan at all (max WCN stays 2.94); the removal reaches 1.05.
  EXPECT_DOUBLE_EQ(by_flips, before.max_cost);
  EXPECT_LT(1 / (1 - costs_of(removed).max_cost(removed)), 1.06);

  // The worst-first pass finds it by itself with multi-face removal on (the default).
  TetMesh passed = sandwiched_fan(7, 0.5);
  TetCosts pass_costs = costs_of(passed);
  TopologyPass with_removal(passed, pass_costs, TopologyOptions{});
  with_removal.run(all, touched);
  EXPECT_EQ(compare_invariants(before, passed, quality::cost), "");
  EXPECT_EQ(with_removal.stats().multi_face_removals, 1);
  EXPECT_LT(1 / (1 - pass_costs.max_cost(passed)), 1.06);
}

// Depth 1 allows only the starting triangle: the 2-3 flip. On the pentagon's fan pq crosses
// the middle triangle (u0, u2, u3), held by tets 2 and 3.
TEST(MultiFaceRemoval, DepthOneIsTheTwoThreeFlip) {
  TetMesh m = sandwiched_fan(5, 0.5);
  const TetCosts costs = costs_of(m);
  MultiFaceRemoval r;
  ASSERT_TRUE(find_multi_face_removal(m, costs, 3, face_opposite(m, 3, 0), 1.0, 1, r));
  EXPECT_EQ(r.old_tets.size(), 2u);
  EXPECT_EQ(r.new_nodes.size(), 3u * 4u);
}

// A declared boundary triangle inside the fan is never removed: G stops in front of it.
TEST(MultiFaceRemoval, KeepsADeclaredBoundaryTriangle) {
  TetMesh m = sandwiched_fan(6, 0.5);
  // The second fan triangle (u0, u2, u3) = nodes (2, 4, 5), declared as a surface.
  m.set_boundary_triangles({2, 4, 5}, {7});
  const MeshSnapshot before = snapshot(m, quality::cost);
  const TetCosts costs = costs_of(m);
  MultiFaceRemoval r;
  if (find_multi_face_removal(m, costs, 1, face_opposite(m, 1, 0), 1.0, 8, r)) {
    EXPECT_EQ(r.old_tets.size(), 2u);  // only the first triangle's tets
    apply(m, r);
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  }
  // The declared triangle itself cannot be the starting face.
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f)
      if (m.tet_alive(t) && m.face_is_boundary(t, f)) {
        EXPECT_FALSE(find_multi_face_removal(m, costs, t, f, 1.0, 8, r));
      }
}

// The bound is strict: no removal is offered that does not beat it.
TEST(MultiFaceRemoval, RefusesWhatDoesNotBeatTheBound) {
  TetMesh m = sandwiched_fan(6, 0.5);
  const TetCosts costs = costs_of(m);
  MultiFaceRemoval r;
  ASSERT_TRUE(find_multi_face_removal(m, costs, 1, face_opposite(m, 1, 0), 1.0, 8, r));
  EXPECT_FALSE(find_multi_face_removal(m, costs, 1, face_opposite(m, 1, 0), r.max_cost, 8, r));
}

// The search reuses the 2-3 flip's tet costs of the same face for its first closing tets:
// with them (all three, or only those face_flip_tets computed before stopping) it must find
// what it finds without them, bit for bit, from every face of a jittered box.
TEST(MultiFaceRemoval, ReusedFaceFlipCostsGiveTheSameRemoval) {
  MeshArrays arrays = structured_box_mesh(3, 3, 3, 0.35, 11);
  TetMesh m = TetMesh::from_arrays(arrays.xyz, arrays.tets, arrays.tet_refs);
  const TetCosts costs = costs_of(m);
  int found = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = m.neighbor(t, f);
      if (nb < 0 || m.face_is_boundary(t, f)) continue;
      const double old_max = std::max(costs.cost[t], costs.cost[nb >> 2]);
      for (double flip_bound : {std::numeric_limits<double>::infinity(), 0.5 * old_max})
        for (double bound : {1.0, old_max}) {
          double flip_costs[3] = {NAN, NAN, NAN};
          int32_t nodes[12];
          double worst = 0;
          face_flip_tets(m, costs.cost_fn, t, f, nb, flip_bound, nodes, worst, flip_costs);
          MultiFaceRemoval plain, reused;
          const bool ok = find_multi_face_removal(m, costs, t, f, bound, 3, plain);
          ASSERT_EQ(find_multi_face_removal(m, costs, t, f, bound, 3, reused, flip_costs), ok);
          if (!ok) continue;
          ++found;
          EXPECT_EQ(std::memcmp(&plain.max_cost, &reused.max_cost, sizeof(double)), 0);
          EXPECT_EQ(plain.old_tets, reused.old_tets);
          EXPECT_EQ(plain.new_nodes, reused.new_nodes);
        }
    }
  EXPECT_GT(found, 0);
}

}  // namespace
}  // namespace tetmesh
