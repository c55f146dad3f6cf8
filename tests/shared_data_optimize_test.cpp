// Cross-module: read each volume mesh of the test data (io), optimize it (topology +
// smoothing) in default and seed mode, and check every invariant the optimizer promises.
// V01 and V05 are large and live outside the tree (TETMESH_SHARED_DATA_DIR): without them
// their cases skip, naming the missing file.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#if TETMESH_HAVE_TETGEN
#include "generation/tetgen_adapter.hpp"
#endif
#include "io/mesh_io.hpp"
#include "mesh/mesh_invariants.hpp"
#include "optimize/optimize.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"

namespace tetmesh {
namespace {

struct Case {
  const char* name;
  const char* path;
  bool bundled;  // in tests/data, else an optional large input
};

const Case kCases[] = {
    {"V01_bullet", "volumes/V01_cape_bullet_inviscid/bullet-inviscid.mesh", false},
    {"V02_hand", "volumes/V02_libigl_hand/hand.mesh", true},
    {"V03_octopus", "volumes/V03_libigl_octopus_low/octopus-low.mesh", true},
    {"V04_cube_cylinder", "volumes/V04_ugawg_cube_cylinder/cube-cylinder.mesh", true},
    {"V05_brick", "volumes/V05_su2_brick_tets/mesh_brick_tets_ffd.mesh", false},
    {"V06_sphere", "volumes/V06_cgal_sphere/sphere.mesh", true},
};

std::string input_path(const Case& c) {
  return std::string(c.bundled ? TETMESH_TEST_DATA_DIR : TETMESH_SHARED_DATA_DIR) + "/" + c.path;
}

TetMesh load(const std::string& path) {
  io::MeshData d = io::read_mesh(path);
  TetMesh m = TetMesh::from_arrays(d.xyz, d.tets, d.tet_refs);
  if (!d.tris.empty()) m.set_boundary_triangles(d.tris, d.tri_tags);
  if (!d.fixed_nodes.empty()) m.set_fixed_nodes(d.fixed_nodes);
  return m;
}

class SharedVolume : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    // A bundled input must be there (its absence fails in load); an optional one may not.
    if (!GetParam().bundled && !std::ifstream(input_path(GetParam())).good())
      GTEST_SKIP() << "missing optional input " << input_path(GetParam());
  }
};

TEST_P(SharedVolume, DefaultModeKeepsInvariantsAndDoesNotWorsen) {
  TetMesh m = load(input_path(GetParam()));
  const MeshSnapshot before = snapshot(m, quality::cost);
  OptimizeOptions o;
  o.cycles = 4;
  const OptimizeReport r = optimize(m, o);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_LE(r.final_max_cost, r.initial_max_cost);
  EXPECT_DOUBLE_EQ(r.initial_max_cost, before.max_cost);
}

TEST_P(SharedVolume, SeedModeKeepsInvariantsAndDoesNotWorsen) {
  TetMesh m = load(input_path(GetParam()));
  const MeshSnapshot before = snapshot(m, quality::cost_seed);
  OptimizeOptions o;
  o.cycles = 2;
  o.mode = static_cast<int>(OptimizeMode::kSeed);
  optimize(m, o);
  EXPECT_EQ(compare_invariants(before, m, quality::cost_seed), "");
}

quality::MeshQuality quality_of(const TetMesh& m) {
  const std::vector<int32_t> tets = m.live_tet_nodes();
  return quality::mesh_quality(m.coordinates().data(), m.node_count(), tets.data(),
                               static_cast<int64_t>(tets.size() / 4));
}

// Runs the default (lexicographic) optimizer on m and checks its promise on the result itself
// (not only the report): invariants, median and p80 WCN no higher, min dihedral no lower than
// the input's, max cost not higher. Returns the report and the two qualities.
struct DistributionRun {
  OptimizeReport report;
  quality::MeshQuality in, out;
};
DistributionRun expect_distribution_no_worse(TetMesh& m) {
  DistributionRun run;
  const MeshSnapshot before = snapshot(m, quality::cost);
  run.in = quality_of(m);
  OptimizeOptions o;
  o.cycles = 4;
  run.report = optimize(m, o);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  run.out = quality_of(m);
  EXPECT_LE(run.out.wcn.median, run.in.wcn.median);
  EXPECT_LE(run.out.wcn.p80, run.in.wcn.p80);
  EXPECT_GE(run.out.min_dihedral_deg, run.in.min_dihedral_deg);
  EXPECT_LE(run.report.final_max_cost, run.report.initial_max_cost);
  return run;
}

// The lexicographic objective's promise on the shared volumes, and the report's distribution
// figures agree with the ones measured on the result.
TEST_P(SharedVolume, LexicographicObjectiveKeepsTheDistributionNoWorse) {
  TetMesh m = load(input_path(GetParam()));
  const DistributionRun run = expect_distribution_no_worse(m);
  const OptimizeReport& r = run.report;
  EXPECT_DOUBLE_EQ(r.initial_median_wcn, run.in.wcn.median);
  EXPECT_DOUBLE_EQ(r.initial_p80_wcn, run.in.wcn.p80);
  EXPECT_DOUBLE_EQ(r.initial_min_dihedral_deg, run.in.min_dihedral_deg);
  EXPECT_DOUBLE_EQ(r.final_median_wcn, run.out.wcn.median);
  EXPECT_DOUBLE_EQ(r.final_p80_wcn, run.out.wcn.p80);
  EXPECT_DOUBLE_EQ(r.final_min_dihedral_deg, run.out.min_dihedral_deg);
}

// objective = max only is the first round's optimizer: no lexicographic stage at all.
TEST_P(SharedVolume, MaxOnlyObjectiveRunsNoDistributionStage) {
  TetMesh m = load(input_path(GetParam()));
  const MeshSnapshot before = snapshot(m, quality::cost);
  OptimizeOptions o;
  o.cycles = 2;
  o.objective = static_cast<int>(OptimizeObjective::kMaxOnly);
  const OptimizeReport r = optimize(m, o);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_EQ(r.distribution_moves, 0);
  EXPECT_EQ(r.distribution_flips, 0);
  EXPECT_EQ(r.distribution_fallback, 0);
}

INSTANTIATE_TEST_SUITE_P(SharedData, SharedVolume, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.name);
                         });

#if TETMESH_HAVE_TETGEN
// The same promise on fresh TetGen -pq1.414Y meshes of bundled closed surfaces, whose worst
// tets are surface-bound (the second round's benchmark inputs, small).
class TetgenSurface : public ::testing::TestWithParam<const char*> {};

TEST_P(TetgenSurface, LexicographicObjectiveKeepsTheDistributionNoWorse) {
  const io::SurfaceData surface =
      io::read_surface(std::string(TETMESH_TEST_DATA_DIR) + "/" + GetParam());
  const io::MeshData d = generation::tetgen_tetrahedralize(surface, "pq1.414Y");
  TetMesh m = TetMesh::from_arrays(d.xyz, d.tets, d.tet_refs);
  m.set_boundary_triangles(d.tris, d.tri_tags);
  expect_distribution_no_worse(m);
}

INSTANTIATE_TEST_SUITE_P(SharedData, TetgenSurface,
                         ::testing::Values("surfaces/S02_npm_bunny/npm_bunny.off",
                                           "surfaces/S03_spot/spot.off"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return info.index == 0 ? std::string("S02_bunny")
                                                  : std::string("S03_spot");
                         });
#endif

// Regression: a tet whose four nodes are all on the boundary can only change by a flip; if
// none helps it must not stop the optimizer from improving the rest (it once stalled the
// run after two cycles at the locked tet's cost).
TEST(Regression, LockedBoundaryTetDoesNotStallTheRun) {
  TetMesh m = load(std::string(TETMESH_TEST_DATA_DIR) + "/volumes/V02_libigl_hand/hand.mesh");
  const MeshSnapshot before = snapshot(m, quality::cost);
  OptimizeOptions o;
  const OptimizeReport r = optimize(m, o);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_GE(r.cycles_run, 3);
  // WCN >= 2 count drops well below the input's 4,395.
  const quality::MeshQuality q = quality_of(m);
  EXPECT_LT(q.wcn_at_least_2, 2000);
}

}  // namespace
}  // namespace tetmesh
