#include "adapt/adapt.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adapt/adapt_test_util.hpp"
#include "common/status.hpp"
#include "mesh/mesh_faces.hpp"
#include "mesh/mesh_test_util.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::area_by_tag;
using adapt_test::expect_maps_near;
using adapt_test::LinearSizing;
using adapt_test::tagged_box;
using adapt_test::volume_by_region;

struct Input {
  TetMesh mesh;
  std::vector<double> xyz;
  std::vector<int32_t> tets;
};

Input input_box(int n, double jitter, bool two_regions = false) {
  Input in{tagged_box(n, jitter, two_regions), {}, {}};
  in.xyz = in.mesh.coordinates();
  in.tets = in.mesh.live_tet_nodes();
  return in;
}

// Origins are consistent: a surviving boundary or fixed node has its input coordinates, a
// surviving tet has its input tet's nodes.
void expect_origins(const TetMesh& m, const Input& in, const std::vector<int32_t>& node_origin) {
  ASSERT_EQ(node_origin.size(), static_cast<size_t>(m.node_count()));
  for (int32_t v = 0; v < m.node_count(); ++v) {
    const int32_t o = node_origin[v];
    if (o < 0) continue;
    ASSERT_LT(o, static_cast<int32_t>(in.xyz.size() / 3));
    if (m.node_on_boundary(v) || m.node_fixed(v)) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(m.node(v)[k], in.xyz[3 * o + k]) << "node " << v;
    }
  }
  int32_t last_origin = -1;
  bool new_seen = false;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    ASSERT_TRUE(m.tet_alive(t));
    const int32_t o = m.tet_origin(t);
    if (o < 0) {
      new_seen = true;
      continue;
    }
    ASSERT_FALSE(new_seen) << "kept tets come first";
    ASSERT_GT(o, last_origin) << "kept tets keep their relative order";
    last_origin = o;
    int32_t mapped[4];
    for (int i = 0; i < 4; ++i) mapped[i] = node_origin[m.tet(t)[i]];
    ASSERT_TRUE(same_nodes(mapped, &in.tets[4 * o])) << "tet " << t;
  }
}

// What every adapted mesh keeps: valid, region volumes and tag areas as before, origins
// consistent with the input.
void expect_adapt_invariants(const Input& in, const std::map<int32_t, double>& volumes,
                             const std::map<int32_t, double>& areas,
                             const std::vector<int32_t>& origin) {
  const MeshCheck c = in.mesh.check();
  ASSERT_TRUE(c.ok) << c.message;
  expect_maps_near(volumes, volume_by_region(in.mesh), 1e-11);
  expect_maps_near(areas, area_by_tag(in.mesh), 1e-11);
  expect_origins(in.mesh, in, origin);
}

TEST(AdaptToSize, GradedSizeFromACoarseGridConverges) {
  Input in = input_box(4, 0.1);
  const auto volumes = volume_by_region(in.mesh);
  const auto areas = area_by_tag(in.mesh);
  const LinearSizing h(0.35, 0.2, 2, 4.0);
  std::vector<int32_t> origin;
  const AdaptReport r = adapt_to_size(in.mesh, h, AdaptOptions{}, &origin);
  expect_adapt_invariants(in, volumes, areas, origin);
  EXPECT_LE(r.passes, AdaptOptions{}.max_passes);
  EXPECT_GT(r.splits, 0);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_GT(r.after.within, r.before.within);
  EXPECT_GT(r.after.within, 0.8);
  EXPECT_LT(r.after.max, 2.0);
  EXPECT_EQ(r.tets_after, in.mesh.live_tet_count());
  EXPECT_EQ(r.nodes_after, in.mesh.node_count());
  EXPECT_TRUE(std::isfinite(r.max_wcn_after));
  EXPECT_GE(r.seconds, 0.0);
}

// The per-pass cycle on the changed stars (the default) and the whole-mesh one both keep
// every invariant and reach the size.
TEST(AdaptToSize, LocalAndWholeMeshPassCyclesBothKeepTheInvariants) {
  for (const bool local : {true, false}) {
    Input in = input_box(4, 0.1, true);
    const auto volumes = volume_by_region(in.mesh);
    const auto areas = area_by_tag(in.mesh);
    AdaptOptions options;
    options.local_pass_cycle = local;
    std::vector<int32_t> origin;
    const AdaptReport r = adapt_to_size(in.mesh, LinearSizing(0.3, 0.3, 0, 4.0), options, &origin);
    expect_adapt_invariants(in, volumes, areas, origin);
    EXPECT_EQ(r.inverted_after, 0);
    EXPECT_GT(r.splits, 0);
    EXPECT_GT(r.flips, 0) << "local " << local;
    EXPECT_GT(r.after.within, 0.8) << "local " << local;
    EXPECT_LE(r.quality_collapses, r.collapses);
  }
}

TEST(AdaptToSize, CoarseningAFineMeshCollapsesAndKeepsTheBox) {
  Input in = input_box(6, 0.0, true);
  const auto volumes = volume_by_region(in.mesh);
  const auto areas = area_by_tag(in.mesh);
  std::vector<int32_t> origin;
  const AdaptReport r = adapt_to_size(in.mesh, sizing::UniformSizing(2.2), AdaptOptions{}, &origin);
  const MeshCheck c = in.mesh.check();
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_GT(r.collapses, 0);
  EXPECT_GT(r.boundary_collapses, 0);
  EXPECT_LT(r.nodes_after, r.nodes_before);
  expect_maps_near(volumes, volume_by_region(in.mesh), 1e-11);
  expect_maps_near(areas, area_by_tag(in.mesh), 1e-11);
  expect_origins(in.mesh, in, origin);
  EXPECT_GT(r.after.within, r.before.within);
}

TEST(AdaptToSize, CollapseRelocationIsReportedAndCanBeTurnedOff) {
  for (const bool relocate : {true, false}) {
    // One region: a jittered grid's interface would not be planar.
    Input in = input_box(6, 0.2);
    const auto volumes = volume_by_region(in.mesh);
    AdaptOptions options;
    options.collapse_relocate = relocate;
    std::vector<int32_t> origin;
    const AdaptReport r = adapt_to_size(in.mesh, sizing::UniformSizing(2.0), options, &origin);
    const MeshCheck c = in.mesh.check();
    ASSERT_TRUE(c.ok) << c.message;
    EXPECT_GT(r.collapses, 0);
    if (relocate) {
      EXPECT_GT(r.relocated_collapses, 0);
    } else {
      EXPECT_EQ(r.relocated_collapses, 0);
    }
    EXPECT_LE(r.relocated_collapses, r.collapses);
    EXPECT_EQ(r.inverted_after, 0);
    expect_maps_near(volumes, volume_by_region(in.mesh), 1e-11);
    expect_origins(in.mesh, in, origin);
    EXPECT_GE(r.seconds, r.seconds_split + r.seconds_collapse + r.seconds_pass_optimize +
                             r.seconds_final_optimize - 1e-9);
  }
}

TEST(AdaptToSize, ProgressCanCancelAfterAPass) {
  Input in = input_box(3, 0.1);
  int calls = 0;
  const AdaptReport r = adapt_to_size(in.mesh, sizing::UniformSizing(0.3), AdaptOptions{}, nullptr,
                                      [&](const AdaptProgress& p) {
                                        ++calls;
                                        EXPECT_EQ(p.pass, 1);
                                        return true;
                                      });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(r.stop, AdaptStop::kCancelled);
  EXPECT_EQ(r.passes, 1);
  EXPECT_TRUE(in.mesh.check().ok);
}

// Each pass reports the edges out of range it started from: at least the long edges it
// left, and on a graded refinement of a coarse grid, fewer at the last pass than at the first.
TEST(AdaptToSize, ProgressReportsTheEdgesOutOfRangeOfEachPass) {
  Input in = input_box(6, 0.1);
  const auto volumes = volume_by_region(in.mesh);
  const auto areas = area_by_tag(in.mesh);
  std::vector<AdaptProgress> passes;
  std::vector<int32_t> origin;
  const AdaptReport r = adapt_to_size(in.mesh, LinearSizing(0.4, 0.2, 0, 6.0), AdaptOptions{},
                                      &origin, [&](const AdaptProgress& p) {
                                        passes.push_back(p);
                                        return false;
                                      });
  expect_adapt_invariants(in, volumes, areas, origin);
  EXPECT_EQ(r.inverted_after, 0);
  ASSERT_EQ(passes.size(), static_cast<size_t>(r.passes));
  ASSERT_GE(passes.size(), 2u);
  for (const AdaptProgress& p : passes) {
    EXPECT_GE(p.out_of_range, p.long_edges_left) << "pass " << p.pass;
    EXPECT_GT(p.out_of_range, 0) << "a pass that changed the mesh had edges out of range";
  }
  EXPECT_LT(passes.back().out_of_range, passes.front().out_of_range);
}

TEST(AdaptToSize, PassLimitBoundsTheLoop) {
  Input in = input_box(2, 0.0);
  AdaptOptions options;
  options.max_passes = 1;
  const AdaptReport r = adapt_to_size(in.mesh, sizing::UniformSizing(0.1), options);
  EXPECT_EQ(r.stop, AdaptStop::kPassLimit) << adapt_stop_name(r.stop);
  EXPECT_EQ(r.passes, 1);
  EXPECT_TRUE(in.mesh.check().ok);
}

// The pass cycle takes final_optimize's threads unless the caller set its own, and the mesh
// is the same for any count (a 12^3 box refined 2x: regions above the threaded size).
TEST(AdaptToSize, PassCycleThreadsAreTheCallersWhenSetAndTheResultIsTheSame) {
  AdaptOptions options;
  options.final_optimize.threads = 2;
  EXPECT_EQ(pass_cycle_threads(options), 2);
  options.pass_cycle.threads = 3;
  EXPECT_EQ(pass_cycle_threads(options), 3);
  options.pass_cycle.threads = 0;
  EXPECT_EQ(pass_cycle_threads(options), 0);
  std::vector<double> xyz_one;
  std::vector<int32_t> tets_one;
  for (const int threads : {1, 3}) {
    Input in = input_box(12, 0.1);
    const auto volumes = volume_by_region(in.mesh);
    AdaptOptions o;
    o.final_optimize.threads = 1;
    o.pass_cycle.threads = threads;
    o.max_passes = 2;
    const AdaptReport r = adapt_to_size(in.mesh, sizing::UniformSizing(0.5), o);
    const MeshCheck c = in.mesh.check();
    ASSERT_TRUE(c.ok) << c.message;
    EXPECT_EQ(r.inverted_after, 0);
    expect_maps_near(volumes, volume_by_region(in.mesh), 1e-11);
    if (threads == 1) {
      xyz_one = in.mesh.coordinates();
      tets_one = in.mesh.live_tet_nodes();
      continue;
    }
    EXPECT_EQ(in.mesh.coordinates(), xyz_one);
    EXPECT_EQ(in.mesh.live_tet_nodes(), tets_one);
  }
}

TEST(AdaptToSize, BadOptionsNameTheOption) {
  Input in = input_box(1, 0.0);
  AdaptOptions options;
  options.hausd = -1;
  EXPECT_NE(
      message_of([&] { adapt_to_size(in.mesh, sizing::UniformSizing(1), options); }).find("hausd"),
      std::string::npos);
  options = AdaptOptions{};
  options.min_ratio = 0.9;
  EXPECT_EQ(status_of([&] { adapt_to_size(in.mesh, sizing::UniformSizing(1), options); }),
            Status::kInvalidArgument);
  options = AdaptOptions{};
  options.final_distribution_rounds = -1;
  EXPECT_NE(message_of([&] {
              adapt_to_size(in.mesh, sizing::UniformSizing(1), options);
            }).find("final_distribution_rounds"),
            std::string::npos);
  options = AdaptOptions{};
  options.pass_cycle.threads = -2;
  EXPECT_NE(message_of([&] {
              adapt_to_size(in.mesh, sizing::UniformSizing(1), options);
            }).find("pass_cycle.threads"),
            std::string::npos);
  options = AdaptOptions{};
  options.max_passes = -2;
  EXPECT_EQ(status_of([&] { adapt_to_size(in.mesh, sizing::UniformSizing(1), options); }),
            Status::kInvalidArgument);
}

}  // namespace
}  // namespace tetmesh::adapt
