// The size-conformity protocol of issue 8 (bench, run by hand, not a test):
//   adapt_bench v05|v04 IN.mesh [passes] [OUT.mesh|-] [key=value ...]
//   adapt_bench uniform IN.mesh|IN.1.ele [passes] [OUT.mesh|-] h=H [key=value ...]
// (uniform: issue 8's speed case, a constant size H used directly, no nodal sizing; e.g.
// TetGen's 150k-tet sphere with H half its mean edge length, about 8x the tets.)
// keys: threads (of the optimizers; the pass cycles' too unless cycle_threads), final_distribution
// (rounds), verbose (1: splits and collapses of every pass), collapse_max_wcn, collapse_rounds,
// max_passes, hgrad (of the nodal sizing), local_cycle (0: the whole-mesh cycle after each pass),
// cycle_rings, cycle_cycles, quality_rounds, quality_max_ratio, cycle_threshold, cycle_sweeps,
// cycle_distribution (rounds), cycle_distribution_flips, cycle_distribution_gain,
// cycle_distribution_skip (of the local cycle), and svg=FILE.svg: the histogram of L before and
// after every pass (adapt_bench_histogram.hpp). The analytic size (coordinates normalized to [0,1]
// by the bounding box, h scaled by its largest extent D) is given at the input's nodes, made into a
// nodal sizing (OpenVDB grid, graded with hgrad 1.3), and the mesh is adapted; for more passes the
// sizes are re-evaluated at the new nodes each time. Conformity is measured against the analytic h.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "adapt/adapt.hpp"
#include "adapt/conformity.hpp"
#include "adapt/mesh_edges.hpp"
#include "adapt/solver_sizing.hpp"
#include "adapt_bench_histogram.hpp"
#include "common/status.hpp"
#include "io/mesh_io.hpp"
#include "quality/quality.hpp"

using namespace tetmesh;

namespace {

struct Box {
  double lo[3], hi[3], d;
};

Box box_of(const std::vector<double>& xyz) {
  Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}, 0};
  for (size_t i = 0; i < xyz.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], xyz[i + k]);
      b.hi[k] = std::max(b.hi[k], xyz[i + k]);
    }
  for (int k = 0; k < 3; ++k) b.d = std::max(b.d, b.hi[k] - b.lo[k]);
  return b;
}

// The analytic field of a case, in the input's box.
class CaseSizing final : public sizing::SizingField {
 public:
  CaseSizing(bool v04, const Box& box) : v04_(v04), box_(box) {}
  double size_at(const double p[3]) const override {
    double u[3];
    for (int k = 0; k < 3; ++k) u[k] = (p[k] - box_.lo[k]) / (box_.hi[k] - box_.lo[k]);
    if (v04_) return box_.d * (0.01 + 0.1 * std::min(1.0, std::fabs(u[0] - 0.5) / 0.5));
    return box_.d * (0.02 + 0.18 * std::clamp(u[2], 0.0, 1.0));
  }
  double hmin() const override { return box_.d * (v04_ ? 0.01 : 0.02); }
  double hmax() const override { return box_.d * (v04_ ? 0.11 : 0.2); }
  double hgrad() const override { return v04_ ? 1.2 : 1.18; }

 private:
  bool v04_;
  Box box_;
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: adapt_bench v05|v04|uniform IN.mesh [passes] [OUT.mesh]\n");
    return 2;
  }
  const bool v04 = std::strcmp(argv[1], "v04") == 0;
  const bool uniform = std::strcmp(argv[1], "uniform") == 0;
  double uniform_h = 0;
  const int passes = argc > 3 ? std::atoi(argv[3]) : 1;
  adapt::AdaptOptions options;
  double hgrad = 1.3;
  std::string svg_path;
  bool print_passes = false;
  for (int i = 5; i < argc; ++i) {
    const std::string kv = argv[i];
    const size_t eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    const double value = eq == std::string::npos ? 0 : std::atof(kv.c_str() + eq + 1);
    if (key == "verbose")
      print_passes = value != 0;
    else if (key == "h")
      uniform_h = value;
    else if (key == "final_distribution")
      options.final_distribution_rounds = static_cast<int>(value);
    else if (key == "threads")
      options.final_optimize.threads = options.pass_optimize.threads = static_cast<int>(value);
    else if (key == "cycle_threads")
      options.pass_cycle.threads = static_cast<int>(value);
    else if (key == "svg")
      svg_path = kv.substr(eq + 1);
    else if (key == "collapse_max_wcn")
      options.collapse_max_wcn = value;
    else if (key == "collapse_rounds")
      options.collapse_rounds = static_cast<int>(value);
    else if (key == "max_passes")
      options.max_passes = static_cast<int>(value);
    else if (key == "hgrad")
      hgrad = value;
    else if (key == "pass_threshold")
      options.pass_optimize.threshold = value;
    else if (key == "pass_cycles")
      options.pass_optimize.cycles = static_cast<int>(value);
    else if (key == "pass_objective")
      options.pass_optimize.objective = static_cast<int>(value);
    else if (key == "final_objective")
      options.final_optimize.objective = static_cast<int>(value);
    else if (key == "pass_optimize_fraction")
      options.pass_optimize_fraction = value;
    else if (key == "local_cycle")
      options.local_pass_cycle = value != 0;
    else if (key == "cycle_rings")
      options.pass_cycle.rings = static_cast<int>(value);
    else if (key == "cycle_cycles")
      options.pass_cycle.cycles = static_cast<int>(value);
    else if (key == "cycle_distribution")
      options.pass_cycle.distribution_rounds = static_cast<int>(value);
    else if (key == "cycle_distribution_flips")
      options.pass_cycle.distribution_flips = value != 0;
    else if (key == "cycle_distribution_gain")
      options.pass_cycle.distribution_gain = value;
    else if (key == "cycle_distribution_skip")
      options.pass_cycle.distribution_skip_below = value;
    else if (key == "quality_max_ratio")
      options.quality_max_ratio = value;
    else if (key == "split_rounds")
      options.split_rounds = static_cast<int>(value);
    else if (key == "quality_rounds")
      options.quality_rounds = static_cast<int>(value);
    else if (key == "cycle_sweeps")
      options.pass_cycle.sweeps = static_cast<int>(value);
    else if (key == "cycle_threshold")
      options.pass_cycle.threshold = value;
    else if (key == "collapse_relocate")
      options.collapse_relocate = value != 0;
    else {
      std::fprintf(stderr, "adapt_bench: unknown key '%s'\n", key.c_str());
      return 2;
    }
  }
  if (uniform && !(uniform_h > 0)) {
    std::fprintf(stderr, "adapt_bench: the uniform case needs h=H > 0\n");
    return 2;
  }
  try {
    io::MeshData data = io::read_mesh(argv[2]);
    const Box box = box_of(data.xyz);
    TetMesh mesh = TetMesh::from_arrays(data.xyz, data.tets, data.tet_refs);
    if (!data.tris.empty()) mesh.set_boundary_triangles(data.tris, data.tri_tags);
    if (!data.fixed_nodes.empty()) mesh.set_fixed_nodes(data.fixed_nodes);
    const CaseSizing analytic(v04, box);
    const sizing::UniformSizing constant(uniform ? uniform_h : 1.0);
    const sizing::SizingField& exact =
        uniform ? static_cast<const sizing::SizingField&>(constant) : analytic;
    const adapt::RatioStats first = adapt::size_conformity(mesh, exact);
    static const char* const kColors[] = {"#808080", "#1f5fbf", "#d0402b", "#2b9d3c", "#8e44ad"};
    std::vector<bench::RatioSeries> histogram;
    auto add_series = [&](const std::string& label) {
      if (svg_path.empty()) return;
      histogram.push_back({label, kColors[histogram.size() % 5],
                           adapt::edge_ratios(mesh, adapt::unique_edges(mesh), exact)});
    };
    add_series("input");
    std::printf(
        "| case | pass | tets | within [1/sqrt2, sqrt2] | L min | L q10 | L median | L q90 | "
        "L max | max WCN | splits | collapses | flips | passes | stop | seconds |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::printf(
        "| %s | input | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | | | | | | |\n",
        argv[1], mesh.live_tet_count(), first.within, first.min, first.q10, first.median, first.q90,
        first.max, adapt::max_wcn(mesh));
    double total = 0;
    for (int pass = 1; pass <= passes; ++pass) {
      const double t0 = now();
      std::vector<double> h(mesh.node_count());
      exact.evaluate(h.size(), mesh.coordinates().data(), h.data());
      sizing::SizingParams params;
      params.hgrad = hgrad;
      const auto nodal_grid = uniform ? nullptr : adapt::nodal_sizing(mesh, h.data(), params);
      const sizing::SizingField* nodal = uniform ? &exact : nodal_grid.get();
      if (std::getenv("ADAPT_BENCH_SIZE_CHECK")) {
        // How far the nodal sizing is from the analytic one, at points spread over the box.
        std::vector<double> q;
        for (int i = 0; i < 20000; ++i) {
          const double p[3] = {
              box.lo[0] + (box.hi[0] - box.lo[0]) * std::fmod(i * 0.6180339887, 1.0),
              box.lo[1] + (box.hi[1] - box.lo[1]) * std::fmod(i * 0.7548776662, 1.0),
              box.lo[2] + (box.hi[2] - box.lo[2]) * std::fmod(i * 0.5698402910, 1.0)};
          q.push_back(nodal->size_at(p) / exact.size_at(p));
        }
        std::sort(q.begin(), q.end());
        std::printf("nodal / analytic h: min %.3f q10 %.3f median %.3f q90 %.3f max %.3f\n", q[0],
                    q[q.size() / 10], q[q.size() / 2], q[q.size() * 9 / 10], q.back());
      }
      int64_t last_splits = 0, last_collapses = 0;
      auto verbose = [&](const adapt::AdaptProgress& p) {
        std::printf(
            "  pass %d: %lld splits, %lld collapses, %lld tets, %.2f s; cycle: %lld region tets, "
            "%lld flips, %lld moves, %.2f s; %lld long left, %lld out of range\n",
            p.pass, static_cast<long long>(p.splits - last_splits),
            static_cast<long long>(p.collapses - last_collapses), static_cast<long long>(p.tets),
            p.seconds, static_cast<long long>(p.cycle_region_tets),
            static_cast<long long>(p.cycle_flips), static_cast<long long>(p.cycle_moves),
            p.cycle_seconds, static_cast<long long>(p.long_edges_left),
            static_cast<long long>(p.out_of_range));
        last_splits = p.splits;
        last_collapses = p.collapses;
        return false;
      };
      const adapt::AdaptReport r =
          print_passes ? adapt::adapt_to_size(mesh, *nodal, options, nullptr, verbose)
                       : adapt::adapt_to_size(mesh, *nodal, options);
      const double seconds = now() - t0;
      total += seconds;
      const adapt::RatioStats s = adapt::size_conformity(mesh, exact);
      const MeshCheck c = mesh.check();
      std::printf(
          "| %s | %d | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %lld | %lld | %lld | "
          "%d | %s%s | %.2f |\n",
          argv[1], pass, mesh.live_tet_count(), s.within, s.min, s.q10, s.median, s.q90, s.max,
          r.max_wcn_after, static_cast<long long>(r.splits), static_cast<long long>(r.collapses),
          static_cast<long long>(r.flips), r.passes, adapt::adapt_stop_name(r.stop),
          c.ok ? "" : " INVALID", seconds);
      std::printf(
          "collapse rejections in the last pass: topology %lld, quality %lld, length %lld, "
          "surface %lld\n",
          static_cast<long long>(r.collapse_rejected_by[0]),
          static_cast<long long>(r.collapse_rejected_by[1]),
          static_cast<long long>(r.collapse_rejected_by[2]),
          static_cast<long long>(r.collapse_rejected_by[3]));
      std::printf("against the nodal sizing: within %.3f, L min %.3f, q10 %.3f\n", r.after.within,
                  r.after.min, r.after.q10);
      {
        // The tets above WCN 2, by how many of their nodes are on the boundary.
        int64_t by_boundary_nodes[5] = {0, 0, 0, 0, 0};
        for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
          if (!mesh.tet_alive(t)) continue;
          const int32_t* n = mesh.tet(t);
          if (quality::wcn(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])) <=
              2.0)
            continue;
          int on = 0;
          for (int i = 0; i < 4; ++i) on += mesh.node_on_boundary(n[i]);
          ++by_boundary_nodes[on];
        }
        std::printf("tets above WCN 2 by boundary nodes 0..4: %lld %lld %lld %lld %lld\n",
                    static_cast<long long>(by_boundary_nodes[0]),
                    static_cast<long long>(by_boundary_nodes[1]),
                    static_cast<long long>(by_boundary_nodes[2]),
                    static_cast<long long>(by_boundary_nodes[3]),
                    static_cast<long long>(by_boundary_nodes[4]));
      }
      std::printf(
          "seconds: split %.2f, collapse %.2f, pass optimize %.2f, quality %.2f (%lld "
          "collapses), final optimize %.2f\n",
          r.seconds_split, r.seconds_collapse, r.seconds_pass_optimize, r.seconds_quality,
          static_cast<long long>(r.quality_collapses), r.seconds_final_optimize);
      std::fflush(stdout);
      add_series("after pass " + std::to_string(pass));
    }
    // CPU time of the process (all threads): under load from other processes, wall time is not
    // comparable between runs.
    std::printf("total %.2f s wall, %.2f s CPU\n", total,
                static_cast<double>(std::clock()) / CLOCKS_PER_SEC);
    if (!svg_path.empty()) {
      const std::string name = std::string(argv[1]) == "v04" ? "V04 cube-cylinder" : "V05 brick";
      std::FILE* f = std::fopen(svg_path.c_str(), "w");
      if (!f) throw Error(Status::kIoError, "cannot write '" + svg_path + "'");
      const std::string svg = bench::ratio_histogram_svg(
          histogram, name + ": edge-length ratio L before and after adaptation");
      std::fputs(svg.c_str(), f);
      std::fclose(f);
      std::printf("wrote %s\n", svg_path.c_str());
    }
    if (argc > 4 && std::strcmp(argv[4], "-") != 0) {
      io::MeshData out;
      out.xyz = mesh.coordinates();
      out.tets = mesh.live_tet_nodes();
      out.tet_refs = mesh.live_tet_regions();
      mesh.boundary_faces(out.tris, out.tri_tags);
      io::write_mesh(argv[4], out);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "adapt_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
