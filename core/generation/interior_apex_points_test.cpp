#include "generation/interior_apex_points.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "generation/apex_insertion.hpp"
#include "generation/coned_box_test_util.hpp"
#include "insertion/insertion.hpp"
#include "quality/quality.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh::generation {
namespace {

using test_util::box_corners;
using test_util::tagged_boundary;

// The box (2, 1, 1) of 6 tets, then by Bowyer-Watson a sliver of four fixed nodes at its
// centre: two edges of length 0.2 crossing 2 h apart, so four nearly cospherical nodes whose
// tet is far from the surface, has no boundary face and no node the optimizer may move
// (S07's poles: a flat tet of nodes on the cavity sphere). Nodes 8..11 are the sliver's.
TetMesh box_with_a_fixed_interior_sliver(double h = 0.0005) {
  TetMesh m = test_util::tagged_box_mesh(
      box_corners(2.0), {0, 1, 3, 7, 0, 3, 2, 7, 0, 2, 6, 7, 0, 6, 4, 7, 0, 4, 5, 7, 0, 5, 1, 7});
  const std::vector<double> sliver = {0.9, 0.5, 0.5 + h, 1.1, 0.5, 0.5 + h,
                                      1.0, 0.4, 0.5 - h, 1.0, 0.6, 0.5 - h};
  insert_points(m, sliver, InsertMethod::kBowyerWatson);
  m.set_fixed_nodes({8, 9, 10, 11});
  return m;
}

// The worst tet of m and whether it has a boundary face.
int32_t worst_tet(const TetMesh& m) {
  int32_t worst = -1;
  double worst_wcn = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t) && quality::tet_wcn(m, t) > worst_wcn) {
      worst_wcn = quality::tet_wcn(m, t);
      worst = t;
    }
  return worst;
}

TEST(InteriorApexPoints, WorstTetWithNoBoundaryFaceIsImprovedOnlyByTheSecondPass) {
  const TetMesh start = box_with_a_fixed_interior_sliver();
  const int32_t sliver = worst_tet(start);
  ASSERT_GE(sliver, 0);
  std::vector<int32_t> sliver_nodes(start.tet(sliver), start.tet(sliver) + 4);
  std::sort(sliver_nodes.begin(), sliver_nodes.end());
  ASSERT_EQ(sliver_nodes, (std::vector<int32_t>{8, 9, 10, 11})) << "the sliver is not the worst";
  for (int f = 0; f < 4; ++f) ASSERT_FALSE(start.face_is_boundary(sliver, f));
  const double before = quality::max_tet_wcn(start);
  ASSERT_GT(before, 20.0);

  ApexInsertionOptions o;
  o.interior_points = false;
  TetMesh boundary_only = start;
  const ApexInsertionReport b = insert_boundary_apexes(boundary_only, o);
  EXPECT_EQ(b.kept, 0);
  EXPECT_EQ(b.max_wcn_after, b.max_wcn_before);
  EXPECT_TRUE(boundary_only.same_arrays(start));

  o.interior_points = true;
  TetMesh m = start;
  const ApexInsertionReport r = insert_boundary_apexes(m, o);
  EXPECT_GE(r.interior_candidates, 1);
  EXPECT_GE(r.interior_kept, 1);
  EXPECT_LE(r.max_wcn_after, 0.5 * before);
  EXPECT_NEAR(r.max_wcn_after, quality::max_tet_wcn(m), 1e-9 * before);
  // Invariants: a valid mesh, every tet positive, the boundary and the fixed and boundary
  // nodes as they were bit for bit, the volume kept.
  const MeshCheck check = m.check();
  EXPECT_TRUE(check.ok) << check.message;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      ASSERT_GT(m.tet_volume(t), 0) << "tet " << t;
    }
  EXPECT_EQ(tagged_boundary(m), tagged_boundary(start));
  EXPECT_TRUE(std::equal(start.coordinates().begin(), start.coordinates().begin() + 3 * 12,
                         m.coordinates().begin()))
      << "a corner or a fixed node moved";
  EXPECT_NEAR(m.total_volume(), start.total_volume(), 1e-12 * start.total_volume());

  // The undo log and whole-mesh copies take the same decisions in the second pass too.
  o.undo_by_copy = true;
  TetMesh by_copy = start;
  const ApexInsertionReport c = insert_boundary_apexes(by_copy, o);
  EXPECT_EQ(c.interior_kept, r.interior_kept);
  EXPECT_TRUE(by_copy.same_arrays(m));
}

// Every candidate point the cone accepts takes the sliver away and leaves a valid mesh with
// the same boundary and volume; a point it refuses leaves the sliver where it was.
TEST(InteriorApexPoints, ConeTakesTheTetForAPointItsCavitySees) {
  TetMesh m = box_with_a_fixed_interior_sliver();
  const int32_t sliver = worst_tet(m);
  const double volume = m.total_volume();
  const int32_t tets_before = m.live_tet_count();
  std::vector<std::array<double, 3>> points;
  interior_candidate_points(m, sliver, 1e300, 10, points);
  ASSERT_FALSE(points.empty());
  ConeScratch scratch;
  int inserted = 0;
  for (const auto& p : points) {
    TetMesh copy = m;
    const int32_t node = copy.add_nodes(p.data(), 1);
    if (!insert_by_cone(copy, sliver, node, 64, scratch)) {
      EXPECT_TRUE(copy.tet_alive(sliver));
      continue;
    }
    ++inserted;
    EXPECT_FALSE(copy.tet_alive(sliver) &&
                 std::is_permutation(copy.tet(sliver), copy.tet(sliver) + 4, m.tet(sliver)));
    EXPECT_GT(copy.live_tet_count(), tets_before);
    const MeshCheck check = copy.check();
    EXPECT_TRUE(check.ok) << check.message;
    for (int32_t t = 0; t < copy.tet_slot_count(); ++t)
      if (copy.tet_alive(t)) {
        ASSERT_GT(copy.tet_volume(t), 0) << "tet " << t;
      }
    EXPECT_NEAR(copy.total_volume(), volume, 1e-12 * volume);
    EXPECT_EQ(tagged_boundary(copy), tagged_boundary(m));
  }
  EXPECT_GE(inserted, 1);
}

}  // namespace
}  // namespace tetmesh::generation
