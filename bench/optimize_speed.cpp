// Times the optimizer alone on one mesh file and prints one line of key=value figures: tets,
// optimize wall and CPU seconds, peak RSS, max/median/p80 WCN and min dihedral before and
// after, node moves and flips. With `log=1` the optimizer's debug log (seconds per stage and
// per cycle) goes to stderr. One input per process, so the peak memory is its own.
//
//   optimize_speed IN.mesh|IN.1.ele [log=1] [key=value ...]   (keys of optimize/options.cpp)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "common/status.hpp"
#include "io/mesh_io.hpp"
#include "optimize/optimize.hpp"
#include "quality/statistics.hpp"

using namespace tetmesh;

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_now() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

quality::MeshQuality quality_of(const TetMesh& m) {
  const std::vector<int32_t> tets = m.live_tet_nodes();
  return quality::mesh_quality(m.coordinates().data(), m.node_count(), tets.data(),
                               static_cast<int64_t>(tets.size() / 4));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IN.mesh [log=1] [key=value ...]\n", argv[0]);
    return 2;
  }
  try {
    OptimizeOptions options;
    bool log_stages = false;
    for (int i = 2; i < argc; ++i) {
      const char* eq = std::strchr(argv[i], '=');
      if (!eq) {
        std::fprintf(stderr, "not key=value: %s\n", argv[i]);
        return 2;
      }
      const std::string key(argv[i], static_cast<size_t>(eq - argv[i]));
      if (key == "log") {
        log_stages = std::stoi(eq + 1) != 0;
        continue;
      }
      set_option(options, key, std::stod(eq + 1));
    }
    io::MeshData data = io::read_mesh(argv[1]);
    // Moved in, so the peak memory is the optimizer's, not a second copy of the input's.
    TetMesh mesh =
        TetMesh::from_arrays(std::move(data.xyz), std::move(data.tets), std::move(data.tet_refs));
    if (!data.tris.empty()) mesh.set_boundary_triangles(data.tris, data.tri_tags);
    if (!data.fixed_nodes.empty()) mesh.set_fixed_nodes(data.fixed_nodes);
    const quality::MeshQuality q0 = quality_of(mesh);
    LogFn log;
    if (log_stages)
      log = [](LogLevel, const std::string& message) {
        std::fprintf(stderr, "%s\n", message.c_str());
      };
    const double wall0 = wall_now(), cpu0 = cpu_now();
    const OptimizeReport r = optimize(mesh, options, {}, log);
    const double wall1 = wall_now(), cpu1 = cpu_now();
    const quality::MeshQuality q1 = quality_of(mesh);
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    std::printf(
        "tets=%lld nodes=%lld threads=%d wall=%.3f cpu=%.3f rss_kb=%ld "
        "max0=%.4f med0=%.4f p80_0=%.4f mindih0=%.2f max=%.4f med=%.4f p80=%.4f mindih=%.2f "
        "moves=%lld flips=%lld cycles=%d\n",
        static_cast<long long>(q0.tet_count), static_cast<long long>(q0.node_count),
        options.threads, wall1 - wall0, cpu1 - cpu0, u.ru_maxrss, q0.wcn.max, q0.wcn.median,
        q0.wcn.p80, q0.min_dihedral_deg, q1.wcn.max, q1.wcn.median, q1.wcn.p80, q1.min_dihedral_deg,
        static_cast<long long>(r.node_moves),
        static_cast<long long>(r.flips_2_3 + r.flips_3_2 + r.flips_4_4 + r.edge_removals +
                               r.boundary_flips + r.multi_face_removals),
        r.cycles_run);
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
