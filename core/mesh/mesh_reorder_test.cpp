// The reorderings on two threads (from 2^16 tets): the arrays one thread makes, bit for bit.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/mesh_builders.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {
namespace {

// A jittered box of 6 * 24^3 = 82944 tets whose origins are given by `origin_of` (-1: a tet
// made since, put last by compact_by_origin).
template <typename OriginOf>
TetMesh large_box_with_origins(const OriginOf& origin_of) {
  const MeshArrays a = structured_box_mesh(24, 24, 24, 0.2, 11);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  TetMeshSnapshot s = m.snapshot();
  s.tet_origin.resize(static_cast<size_t>(m.tet_slot_count()));
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) s.tet_origin[t] = origin_of(t);
  m.restore(std::move(s));
  return m;
}

void expect_same_on_one_and_two_threads(const TetMesh& start) {
  ASSERT_GE(start.live_tet_count(), 1 << 16);  // large enough for the second thread
  TetMesh one = start, two = start;
  one.compact_spatially(1);
  two.compact_spatially(2);
  EXPECT_TRUE(one.same_arrays(two));
  const MeshCheck c = two.check();
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_FALSE(one.same_arrays(start));  // the order did change
  one.compact_by_origin(1);
  two.compact_by_origin(2);
  EXPECT_TRUE(one.same_arrays(two));
  const MeshCheck d = two.check();
  EXPECT_TRUE(d.ok) << d.message;
  EXPECT_EQ(two.live_tet_count(), start.live_tet_count());
  EXPECT_EQ(two.coordinates(), start.coordinates());
}

TEST(TetMeshReorder, CompactionsOnTwoThreadsGiveTheOneThreadArrays) {
  // Distinct origins in reverse slot order, every seventh tet new.
  const TetMesh distinct =
      large_box_with_origins([](int32_t t) { return t % 7 == 0 ? -1 : 1000000 - t; });
  expect_same_on_one_and_two_threads(distinct);
  // Repeated origins (compact_by_origin's stable sort).
  const TetMesh repeated = large_box_with_origins([](int32_t t) { return t % 11 - 1; });
  expect_same_on_one_and_two_threads(repeated);
}

}  // namespace
}  // namespace tetmesh
