#include "generation/apex_insertion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "generation/coned_box_test_util.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"

namespace tetmesh::generation {
namespace {

using test_util::box_corners;
using test_util::tagged_boundary;
using Tri = test_util::TaggedTriangle;

// A box of 6 tets around its long diagonal (corners only).
TetMesh long_box(double length = 3.0) {
  return test_util::tagged_box_mesh(box_corners(length), {0, 1, 3, 7, 0, 3, 2, 7, 0, 2, 6, 7,
                                                          0, 6, 4, 7, 0, 4, 5, 7, 0, 5, 1, 7});
}

// The unit cube coned from one interior node a hair above its bottom face: the two bottom
// tets are flat, and each bottom face's best apex is a point of the cube's interior.
TetMesh cube_with_a_low_apex() {
  const double low[3] = {0.5, 0.5, 0.05};
  return test_util::coned_box(1.0, low);
}

TEST(ApexInsertion, PointAtTheBestApexOfAFlatBoundaryTetIsKeptAndTheBoundaryStays) {
  TetMesh m = cube_with_a_low_apex();
  const std::vector<double> surface_xyz = m.coordinates();
  const std::set<Tri> boundary = tagged_boundary(m);
  const double volume = m.total_volume();
  const double before = quality::max_tet_wcn(m);
  const ApexInsertionReport r = insert_boundary_apexes(m);
  EXPECT_EQ(r.candidates, 2);  // the two flat bottom tets
  EXPECT_GE(r.tried, 1);
  EXPECT_GE(r.kept, 1);
  EXPECT_EQ(r.above_before, 2);
  EXPECT_EQ(r.above_after, 0);
  EXPECT_LT(r.max_wcn_after, 2.0);
  EXPECT_NEAR(r.max_wcn_before, before, 1e-9 * before);
  EXPECT_NEAR(r.max_wcn_after, quality::max_tet_wcn(m), 1e-9 * before);
  const MeshCheck check = m.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_EQ(m.node_count(), 9 + r.kept);
  EXPECT_TRUE(std::equal(surface_xyz.begin(), surface_xyz.begin() + 24, m.coordinates().begin()))
      << "the cube's corners moved";
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      ASSERT_GT(m.tet_volume(t), 0) << "tet " << t;
    }
  EXPECT_EQ(tagged_boundary(m), boundary);
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
}

// With a target below what the cube's tets can reach, the point at the flat tet's best apex
// leaves more tets above the target than there were: the count rule alone undoes it, and
// count_rise_min_drop keeps it because the mesh's worst tet falls far. Both ways the log
// takes the decisions of whole-mesh copies.
TEST(ApexInsertion, TryThatRaisesTheCountIsKeptOnlyForAMuchLowerWorstTet) {
  const TetMesh start = cube_with_a_low_apex();
  ApexInsertionOptions o;
  o.target_wcn = 1.02;
  o.count_rise_min_drop = 0;
  TetMesh strict = start;
  const ApexInsertionReport s = insert_boundary_apexes(strict, o);
  EXPECT_GE(s.tried, 1);
  EXPECT_EQ(s.kept, 0);
  EXPECT_TRUE(strict.same_arrays(start));

  o.count_rise_min_drop = 0.05;
  TetMesh relaxed = start, by_copy = start;
  const ApexInsertionReport r = insert_boundary_apexes(relaxed, o);
  EXPECT_GE(r.kept, 1);
  EXPECT_GT(r.above_after, r.above_before);
  EXPECT_LE(r.max_wcn_after, 0.95 * r.max_wcn_before);
  EXPECT_NEAR(r.max_wcn_after, quality::max_tet_wcn(relaxed), 1e-9 * r.max_wcn_after);
  const MeshCheck check = relaxed.check();
  EXPECT_TRUE(check.ok) << check.message;
  for (int32_t t = 0; t < relaxed.tet_slot_count(); ++t)
    if (relaxed.tet_alive(t)) {
      ASSERT_GT(relaxed.tet_volume(t), 0) << "tet " << t;
    }
  EXPECT_EQ(tagged_boundary(relaxed), tagged_boundary(start));
  EXPECT_NEAR(relaxed.total_volume(), start.total_volume(), 1e-12 * start.total_volume());
  EXPECT_TRUE(std::equal(start.coordinates().begin(), start.coordinates().begin() + 24,
                         relaxed.coordinates().begin()))
      << "the cube's corners moved";

  o.undo_by_copy = true;
  const ApexInsertionReport c = insert_boundary_apexes(by_copy, o);
  EXPECT_EQ(r.kept, c.kept);
  EXPECT_EQ(r.above_after, c.above_after);
  EXPECT_TRUE(relaxed.same_arrays(by_copy));
}

TEST(ApexInsertion, NothingAboveTheTargetLeavesTheMeshAsItWas) {
  TetMesh m = long_box();
  const std::vector<double> xyz = m.coordinates();
  const std::vector<int32_t> tets = m.live_tet_nodes();
  ApexInsertionOptions o;
  o.target_wcn = 1e6;
  const ApexInsertionReport r = insert_boundary_apexes(m, o);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_EQ(r.kept, 0);
  EXPECT_EQ(m.coordinates(), xyz);
  EXPECT_EQ(m.live_tet_nodes(), tets);
}

// The unit cube's 6 corner tets (WCN 1.29): a point at any face's best apex only makes
// worse tets, so every try is undone and the mesh is the one given, bit for bit.
TEST(ApexInsertion, TriesThatDoNotHelpAreUndoneExactly) {
  TetMesh m = long_box(1.0);
  const std::vector<double> xyz = m.coordinates();
  const std::vector<int32_t> tets = m.live_tet_nodes();
  ApexInsertionOptions o;
  o.target_wcn = 1.2;
  const ApexInsertionReport r = insert_boundary_apexes(m, o);
  EXPECT_EQ(r.candidates, 6);
  EXPECT_EQ(r.tried - r.interior_tried, 6);  // the boundary apexes; then the second pass's
  EXPECT_EQ(r.kept, 0);
  EXPECT_EQ(r.above_after, r.above_before);
  EXPECT_EQ(m.coordinates(), xyz);
  EXPECT_EQ(m.live_tet_nodes(), tets);
  EXPECT_TRUE(m.check().ok);
}

// A jittered grid whose boundary tets are all above the target: many tries, some kept and some
// undone, then the cleanup cycle. The undo log and the ledger of touched tets must take the
// decisions the whole-mesh copies and rescans take, to the last array element.
TEST(ApexInsertion, UndoLogTakesTheDecisionsOfWholeMeshCopies) {
  const MeshArrays a = structured_box_mesh(5, 4, 3, 0.3, 7);
  const TetMesh start = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  ApexInsertionOptions o;
  o.target_wcn = 1.3;
  o.bound_fraction = 1.0;
  o.max_failures_in_a_row = 40;
  TetMesh by_log = start, by_copy = start;
  const ApexInsertionReport r = insert_boundary_apexes(by_log, o);
  o.undo_by_copy = true;
  const ApexInsertionReport c = insert_boundary_apexes(by_copy, o);
  EXPECT_GE(r.kept, 2);
  EXPECT_GE(r.tried - r.kept, 2);
  EXPECT_EQ(r.candidates, c.candidates);
  EXPECT_EQ(r.not_inserted, c.not_inserted);
  EXPECT_EQ(r.tried, c.tried);
  EXPECT_EQ(r.kept, c.kept);
  EXPECT_EQ(r.cleanup_kept, c.cleanup_kept);
  EXPECT_EQ(r.above_before, c.above_before);
  EXPECT_EQ(r.above_after, c.above_after);
  EXPECT_EQ(r.max_wcn_after, c.max_wcn_after);
  EXPECT_TRUE(by_log.same_arrays(by_copy));
  EXPECT_FALSE(by_log.logging_undo());
  const MeshCheck check = by_log.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_NEAR(by_log.total_volume(), start.total_volume(), 1e-12 * start.total_volume());
  EXPECT_EQ(tagged_boundary(by_log), tagged_boundary(start));
}

TEST(ApexInsertion, BadOptionsAreRefusedNamingThem) {
  TetMesh m = long_box();
  ApexInsertionOptions o;
  o.target_wcn = 0.5;
  try {
    insert_boundary_apexes(m, o);
    FAIL() << "target_wcn 0.5 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("target_wcn"), std::string::npos);
  }
  o = ApexInsertionOptions();
  o.count_rise_min_drop = 1.0;
  try {
    insert_boundary_apexes(m, o);
    FAIL() << "count_rise_min_drop 1 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("count_rise_min_drop"), std::string::npos);
  }
}

}  // namespace
}  // namespace tetmesh::generation
