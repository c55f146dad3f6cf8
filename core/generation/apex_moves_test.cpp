#include "generation/apex_moves.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "generation/coned_box_test_util.hpp"
#include "quality/quality.hpp"

namespace tetmesh::generation {
namespace {

using test_util::coned_box;
using test_util::tagged_boundary;
using Tri = test_util::TaggedTriangle;

TetCosts costs_of(const TetMesh& m) {
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  return costs;
}

// An inner node far off the centre of a 4:1 box: the tets on the far end's faces are the
// worst, and moving the node towards their faces' best apexes lowers the max.
TEST(ApexMoves, AnOffCentreApexMovesTowardsTheWorstFacesBestApexAndTheMaxFalls) {
  const double inner[3] = {0.6, 0.3, 0.35};
  TetMesh m = coned_box(4.0, inner);
  const std::vector<double> before_xyz = m.coordinates();
  const std::set<Tri> boundary = tagged_boundary(m);
  const std::vector<int32_t> tets = m.live_tet_nodes();
  const double volume = m.total_volume();
  const double before = quality::max_tet_wcn(m);
  TetCosts costs = costs_of(m);
  ApexMoveOptions o;
  o.target_wcn = 1.0;
  const ApexMoveReport r = move_apexes_to_best(m, costs, o);
  EXPECT_GE(r.moves, 1);
  EXPECT_NEAR(r.max_wcn_before, before, 1e-12 * before);
  EXPECT_LT(r.max_wcn_after, 0.9 * before);
  EXPECT_NEAR(r.max_wcn_after, quality::max_tet_wcn(m), 1e-12 * before);
  EXPECT_TRUE(m.check().ok);
  EXPECT_TRUE(std::equal(before_xyz.begin(), before_xyz.begin() + 24, m.coordinates().begin()))
      << "a corner moved";
  EXPECT_EQ(m.live_tet_nodes(), tets);
  EXPECT_EQ(tagged_boundary(m), boundary);
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    ASSERT_GT(m.tet_volume(t), 0) << "tet " << t;
  }
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
  // The costs are current.
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) EXPECT_EQ(costs.cost[t], costs.compute(m, t));
}

// Without the line search, the plateau's Nelder-Mead moves alone lower the max: the worst
// tet's one movable node is moved on its star's max cost.
TEST(ApexMoves, PlateauMovesLowerTheMaxWhereNoLineSearchRuns) {
  const double inner[3] = {0.6, 0.3, 0.35};
  TetMesh m = coned_box(4.0, inner);
  const std::vector<double> before_xyz = m.coordinates();
  const double volume = m.total_volume();
  TetCosts costs = costs_of(m);
  ApexMoveOptions o;
  o.target_wcn = 1.0;
  o.rounds = 0;
  const ApexMoveReport r = move_apexes_to_best(m, costs, o);
  EXPECT_EQ(r.moves, 0);
  EXPECT_GE(r.joint_moves, 1);
  EXPECT_LT(r.max_wcn_after, 0.9 * r.max_wcn_before);
  EXPECT_NEAR(r.max_wcn_after, quality::max_tet_wcn(m), 1e-12 * r.max_wcn_before);
  EXPECT_TRUE(m.check().ok);
  EXPECT_TRUE(std::equal(before_xyz.begin(), before_xyz.begin() + 24, m.coordinates().begin()));
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    ASSERT_GT(m.tet_volume(t), 0) << "tet " << t;
  }
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
}

double mesh_min_dihedral(const TetMesh& m) {
  double lowest = 180;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    const int32_t* n = m.tet(t);
    double a[6];
    quality::dihedral_angles(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]), a);
    lowest = std::min(lowest, *std::min_element(a, a + 6));
  }
  return lowest;
}

// With keep_min_dihedral the smallest angle does not fall (on this box the free moves raise
// it too; S00 is the case where they lower it, 1.530 -> 1.381 degrees).
TEST(ApexMoves, KeepMinDihedralKeepsTheSmallestAngle) {
  const double inner[3] = {0.6, 0.3, 0.35};
  TetMesh kept_mesh = coned_box(4.0, inner);
  const double before = mesh_min_dihedral(kept_mesh);
  TetCosts kept_costs = costs_of(kept_mesh);
  ApexMoveOptions o;
  o.target_wcn = 1.0;
  o.keep_min_dihedral = true;
  const ApexMoveReport r = move_apexes_to_best(kept_mesh, kept_costs, o);
  EXPECT_GE(mesh_min_dihedral(kept_mesh), before);
  EXPECT_LE(r.max_wcn_after, r.max_wcn_before);
  EXPECT_GE(r.moves, 1);
  EXPECT_TRUE(kept_mesh.check().ok);
}

// At the unit cube's centre every move raises some tet of the one star: nothing moves, and
// the mesh is the one given, bit for bit.
TEST(ApexMoves, AMoveThatRaisesTheStarsMaxIsNotMade) {
  const double centre[3] = {0.5, 0.5, 0.5};
  TetMesh m = coned_box(1.0, centre);
  const std::vector<double> xyz = m.coordinates();
  TetCosts costs = costs_of(m);
  ApexMoveOptions o;
  o.target_wcn = 1.0;
  const ApexMoveReport r = move_apexes_to_best(m, costs, o);
  EXPECT_EQ(r.candidates, 12);
  EXPECT_EQ(r.moves, 0);
  EXPECT_EQ(r.rounds, 1);
  EXPECT_EQ(m.coordinates(), xyz);
}

TEST(ApexMoves, BadOptionsAreRefusedNamingThem) {
  const double centre[3] = {0.5, 0.5, 0.5};
  TetMesh m = coned_box(1.0, centre);
  TetCosts costs = costs_of(m);
  ApexMoveOptions o;
  o.halvings = -1;
  try {
    move_apexes_to_best(m, costs, o);
    FAIL() << "halvings -1 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("halvings"), std::string::npos);
  }
}

}  // namespace
}  // namespace tetmesh::generation
