// Optimizes one mesh file end to end (read, optimize, write) and prints the seed-style
// quality rows before and after, time, tets per second, peak memory and the invariant
// check, as a Markdown table. Run one input per process so the peak memory is its own.
//
//   bench_optimize IN.mesh [OUT.mesh] [key=value ...]   (keys of optimize/options.cpp)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/status.hpp"
#include "io/mesh_io.hpp"
#include "mesh/mesh_invariants.hpp"
#include "optimize/optimize.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"

using namespace tetmesh;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void print_rows(const char* label, const quality::MeshQuality& q) {
  const auto& w = q.wcn;
  const auto& a = q.aspect_ratio;
  std::printf(
      "| %s WCN | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %lld | %lld | %.2f | %.2f | "
      "%lld | %lld |\n",
      label, w.min, w.p20, w.p40, w.median, w.p60, w.p80, w.max,
      static_cast<long long>(q.node_count), static_cast<long long>(q.tet_count), q.min_dihedral_deg,
      q.max_dihedral_deg, static_cast<long long>(q.wcn_at_least_2),
      static_cast<long long>(q.inverted));
  std::printf("| %s AR | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | | | | | | |\n", label,
              a.min, a.p20, a.p40, a.median, a.p60, a.p80, a.max);
}

quality::MeshQuality quality_of(const TetMesh& m) {
  const std::vector<int32_t> tets = m.live_tet_nodes();
  return quality::mesh_quality(m.coordinates().data(), m.node_count(), tets.data(),
                               static_cast<int64_t>(tets.size() / 4));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IN.mesh [OUT.mesh] [key=value ...]\n", argv[0]);
    return 2;
  }
  try {
    std::string out_path;
    OptimizeOptions options;
    for (int i = 2; i < argc; ++i) {
      const char* eq = std::strchr(argv[i], '=');
      if (!eq) {
        out_path = argv[i];
        continue;
      }
      set_option(options, std::string(argv[i], static_cast<size_t>(eq - argv[i])),
                 std::stod(eq + 1));
    }
    const double t0 = now();
    io::MeshData data = io::read_mesh(argv[1]);
    TetMesh mesh = TetMesh::from_arrays(data.xyz, data.tets, data.tet_refs);
    if (!data.tris.empty()) mesh.set_boundary_triangles(data.tris, data.tri_tags);
    if (!data.fixed_nodes.empty()) mesh.set_fixed_nodes(data.fixed_nodes);
    const double t_read = now();
    const auto cost_fn = options.mode == 1 ? quality::cost_seed : quality::cost;
    const MeshSnapshot before = snapshot(mesh, cost_fn);
    const quality::MeshQuality q0 = quality_of(mesh);
    const double t_opt0 = now();
    const OptimizeReport r = optimize(mesh, options);
    const double t_opt1 = now();
    if (!out_path.empty()) {
      io::MeshData out;
      out.xyz = mesh.coordinates();
      out.tets = mesh.live_tet_nodes();
      out.tet_refs = mesh.live_tet_regions();
      mesh.boundary_faces(out.tris, out.tri_tags);
      out.fixed_nodes = data.fixed_nodes;
      io::write_mesh(out_path, out);
    }
    const double t_end = now();
    const std::string invariants = compare_invariants(before, mesh, cost_fn);
    const quality::MeshQuality q1 = quality_of(mesh);
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    const double total = (t_read - t0) + (t_opt1 - t_opt0) + (t_end - t_opt1);
    std::printf("\n**%s** (mode %s)\n\n", argv[1], options.mode == 1 ? "seed" : "default");
    std::printf(
        "| | min | 20th | 40th | median | 60th | 80th | max | nodes | tets | min dih | max dih | "
        "WCN>=2 | inverted |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    print_rows("before", q0);
    print_rows("after", q1);
    std::printf(
        "\n| read s | optimize s | write s | end-to-end s | tets/s | peak MB | bytes/tet | flips "
        "2-3/3-2/4-4/ring/bdry | moves | cycles | stop | invariants |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::printf(
        "| %.3f | %.3f | %.3f | %.3f | %.0f | %.1f | %.0f | %lld/%lld/%lld/%lld/%lld | %lld | %d | "
        "%s | %s |\n",
        t_read - t0, t_opt1 - t_opt0, t_end - t_opt1, total, q0.tet_count / total,
        usage.ru_maxrss / 1024.0, usage.ru_maxrss * 1024.0 / q0.tet_count,
        static_cast<long long>(r.flips_2_3), static_cast<long long>(r.flips_3_2),
        static_cast<long long>(r.flips_4_4), static_cast<long long>(r.edge_removals),
        static_cast<long long>(r.boundary_flips), static_cast<long long>(r.node_moves),
        r.cycles_run, stop_reason_name(r.stop_reason),
        invariants.empty() ? "ok" : invariants.c_str());
    static const char* const kMoves[] = {"none", "flip", "smoothing", "node move + flip"};
    std::printf(
        "\nnode move + flip: %lld, distribution stage: %lld moves %lld flips, input restored: %d, "
        "max last lowered by: %s\n",
        static_cast<long long>(r.node_move_flips), static_cast<long long>(r.distribution_moves),
        static_cast<long long>(r.distribution_flips), r.distribution_fallback,
        kMoves[static_cast<int>(r.last_improvement)]);
    return invariants.empty() ? 0 : 1;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
