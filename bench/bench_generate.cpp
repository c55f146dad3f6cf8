// One row of the generation benchmark of issue 7: meshes a closed surface with the default
// sizing field by one method and prints the measured quantities as one Markdown table row.
// One method a process, so that the peak resident memory (getrusage) belongs to that run.
//   bench_generate SURFACE [TAGS] seed|tetgen|tetgen+opt|tetgen-mesher
// seed: generate_mesh with the seed's pipeline; tetgen: TetGen -pq1.414 alone; tetgen+opt:
// the same followed by tetmesh's optimizer; tetgen-mesher: generate_mesh's TetGen path.
// Columns: surface, method, triangles recovered with their tags / all, inverted tets, relative
// volume error against the surface's enclosed volume, max WCN, the surface's WCN bound, tets
// with >= 3 boundary faces, min dihedral, nodes, tets, seconds, tets/s, peak bytes per tet.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "generation/generate.hpp"
#if TETMESH_HAVE_TETGEN
#include "generation/tetgen_adapter.hpp"
#endif
#include "io/mesh_io.hpp"
#include "mesh/tet_mesh.hpp"
#include "optimize/optimize.hpp"
#include "quality/quality.hpp"
#include "quality/surface_bound.hpp"
#include "surface/surface_check.hpp"
#include "surface/surface_tags.hpp"

namespace {

using Triple = std::array<int32_t, 3>;

Triple sorted(const int32_t* v) {
  Triple t = {v[0], v[1], v[2]};
  std::sort(t.begin(), t.end());
  return t;
}

struct TripleHash {
  size_t operator()(const Triple& t) const {
    return (static_cast<size_t>(t[0]) * 73856093u) ^ (static_cast<size_t>(t[1]) * 19349663u) ^
           (static_cast<size_t>(t[2]) * 83492791u);
  }
};

struct PointHash {
  size_t operator()(const std::array<double, 3>& p) const {
    size_t h = 0;
    for (double x : p) {
      uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = h * 1000003u ^ static_cast<size_t>(bits ^ (bits >> 29));
    }
    return h;
  }
};

// The volume the mesh must fill: the signed volumes of the shells, where a positively
// oriented shell inside another one (Cart3D's bodies, S04/S06) bounds a region already
// counted in the outer shell.
double enclosed_volume(const tetmesh::io::SurfaceData& s) {
  tetmesh::surface::CheckOptions options;
  options.self_intersections = false;
  const tetmesh::surface::SurfaceInfo info = tetmesh::surface::check_surface(s, options);
  const int32_t shells = info.shells;
  std::vector<std::array<double, 6>> box(shells, {1e300, 1e300, 1e300, -1e300, -1e300, -1e300});
  for (size_t t = 0; t < s.tris.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        const double x = s.xyz[3 * s.tris[3 * t + k] + c];
        auto& b = box[info.shell_of_triangle[t]];
        b[c] = std::min(b[c], x);
        b[c + 3] = std::max(b[c + 3], x);
      }
  double v = 0;
  for (int32_t i = 0; i < shells; ++i) {
    bool nested = false;
    for (int32_t j = 0; j < shells && !nested; ++j) {
      if (j == i || info.shell_volume[j] <= 0 || info.shell_volume[i] <= 0) continue;
      bool inside = true;
      for (int c = 0; c < 3; ++c)
        inside = inside && box[i][c] >= box[j][c] && box[i][c + 3] <= box[j][c + 3];
      nested = inside;
    }
    if (!nested) v += info.shell_volume[i];
  }
  return v;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: bench_generate SURFACE [TAGS] seed|tetgen|tetgen+opt|tetgen-mesher\n");
    return 2;
  }
  const std::string path = argv[1];
  const std::string method = argv[argc - 1];
  try {
    tetmesh::io::SurfaceData surface = tetmesh::io::read_surface(path);
    const size_t ntri = surface.tris.size() / 3;
    if (argc > 3) surface.tri_tags = tetmesh::surface::read_tags(argv[2], ntri);
    if (surface.tri_tags.size() != ntri) surface.tri_tags.assign(ntri, 0);

    const auto t0 = std::chrono::steady_clock::now();
    tetmesh::io::MeshData mesh;
    if (method == "seed" || method == "tetgen-mesher") {
      tetmesh::generation::GenerateOptions options;
      if (method != "seed") options.mesher = tetmesh::generation::Mesher::kTetGen;
      tetmesh::generation::GenerateReport report;
      // The pipeline's info messages (recovery, apex points) on stderr too.
      const tetmesh::LogFn log = [](tetmesh::LogLevel level, const std::string& message) {
        if (level <= tetmesh::LogLevel::kInfo) std::fprintf(stderr, "%s\n", message.c_str());
      };
      mesh = tetmesh::generation::generate_mesh(surface, nullptr, options, &report, {}, log);
      // The stages on stderr (the table row stays alone on stdout): wall and CPU seconds.
      for (const auto& st : report.stages)
        std::fprintf(stderr, "stage %-20s %9.3f s wall %9.3f s cpu\n", st.name.c_str(), st.seconds,
                     st.cpu_seconds);
#if TETMESH_HAVE_TETGEN
    } else if (method == "tetgen" || method == "tetgen+opt") {
      mesh = tetmesh::generation::tetgen_tetrahedralize(surface, "pq1.414");
      if (method == "tetgen+opt") {
        tetmesh::TetMesh m = tetmesh::TetMesh::from_arrays(mesh.xyz, mesh.tets, mesh.tet_refs);
        m.set_boundary_triangles(mesh.tris, mesh.tri_tags);
        tetmesh::optimize(m, tetmesh::OptimizeOptions());
        m.compact();
        mesh.xyz = m.coordinates();
        mesh.tets = m.live_tet_nodes();
        m.boundary_faces(mesh.tris, mesh.tri_tags);
      }
#endif
    } else {
      std::fprintf(stderr, "bench_generate: unknown method '%s'\n", method.c_str());
      return 2;
    }
    const double seconds = seconds_since(t0);

    // Input triangles found among the output's boundary faces with the same tag, matching
    // nodes by their exact coordinates.
    std::unordered_map<std::array<double, 3>, int32_t, PointHash> node_of;
    for (size_t v = 0; v < mesh.xyz.size() / 3; ++v)
      node_of.emplace(
          std::array<double, 3>{mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]},
          static_cast<int32_t>(v));
    std::unordered_map<Triple, int32_t, TripleHash> boundary;
    for (size_t t = 0; t < mesh.tris.size() / 3; ++t)
      boundary.emplace(sorted(&mesh.tris[3 * t]), mesh.tri_tags.empty() ? 0 : mesh.tri_tags[t]);
    int64_t recovered = 0;
    for (size_t t = 0; t < ntri; ++t) {
      int32_t v[3];
      bool all = true;
      for (int k = 0; k < 3; ++k) {
        const double* p = &surface.xyz[3 * surface.tris[3 * t + k]];
        auto it = node_of.find({p[0], p[1], p[2]});
        all = all && it != node_of.end();
        v[k] = all ? it->second : -1;
      }
      if (!all) continue;
      auto it = boundary.find(sorted(v));
      recovered += it != boundary.end() && it->second == surface.tri_tags[t];
    }

    const size_t ntets = mesh.tets.size() / 4;
    int64_t inverted = 0, forced = 0;
    double volume = 0, max_wcn = 1, min_dihedral = 180;
    for (size_t t = 0; t < ntets; ++t) {
      const int32_t* n = &mesh.tets[4 * t];
      const double *a = &mesh.xyz[3 * n[0]], *b = &mesh.xyz[3 * n[1]], *c = &mesh.xyz[3 * n[2]],
                   *d = &mesh.xyz[3 * n[3]];
      const double vol = tetmesh::tet_volume(a, b, c, d);
      volume += vol;
      if (vol <= 0) ++inverted;
      max_wcn = std::max(max_wcn, tetmesh::quality::wcn(a, b, c, d));
      double angles[6];
      tetmesh::quality::dihedral_angles(a, b, c, d, angles);
      min_dihedral = std::min(min_dihedral, *std::min_element(angles, angles + 6));
      const int32_t faces[4][3] = {
          {n[1], n[2], n[3]}, {n[0], n[2], n[3]}, {n[0], n[1], n[3]}, {n[0], n[1], n[2]}};
      int on_boundary = 0;
      for (const auto& f : faces) on_boundary += boundary.count(sorted(f)) != 0;
      forced += on_boundary >= 3;
    }
    const double enclosed = enclosed_volume(surface);
    const tetmesh::quality::SurfaceBound bound =
        tetmesh::quality::surface_wcn_bound(surface.xyz.data(), surface.tris.data(), ntri);

    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    const double peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;
    std::string name = path.substr(path.find_last_of('/') + 1);
    std::printf(
        "| %s | %s | %lld/%zu | %lld | %.1e | %.3f | %.3f | %lld | %.2f | %zu | %zu | %.2f | %.0f "
        "| %.0f |\n",
        name.c_str(), method.c_str(), static_cast<long long>(recovered), ntri,
        static_cast<long long>(inverted), std::fabs(volume - enclosed) / std::fabs(enclosed),
        max_wcn, bound.bound, static_cast<long long>(forced), min_dihedral, mesh.xyz.size() / 3,
        ntets, seconds, seconds > 0 ? ntets / seconds : 0.0,
        ntets ? peak_bytes / static_cast<double>(ntets) : 0.0);
  } catch (const tetmesh::Error& e) {
    std::string name = path.substr(path.find_last_of('/') + 1);
    std::string what = e.what();
    if (what.size() > 160) what = what.substr(0, 160) + "...";
    std::printf("| %s | %s | failed: %s |||||||||||\n", name.c_str(), method.c_str(), what.c_str());
    return 1;
  }
  return 0;
}
