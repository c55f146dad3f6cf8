// Time of the surface validation (core/surface) on surface files, e.g. the shared S00-S12:
//   bench_surface_check ../shared/data/surfaces/*/*.off
// Prints triangles, shells, ridges, corners and the time with and without the
// self-intersection check (Embree candidates + exact tests).
#include <chrono>
#include <cstdio>
#include <exception>

#include "io/mesh_io.hpp"
#include "surface/surface_check.hpp"

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  std::printf("%-60s %9s %6s %7s %7s %9s %9s\n", "surface", "triangles", "shells", "ridges",
              "corners", "topo s", "full s");
  for (int i = 1; i < argc; ++i) {
    try {
      const tetmesh::io::SurfaceData s = tetmesh::io::read_surface(argv[i]);
      tetmesh::surface::CheckOptions topo;
      topo.self_intersections = false;
      const auto t0 = Clock::now();
      tetmesh::surface::check_surface(s, topo);
      const auto t1 = Clock::now();
      const tetmesh::surface::SurfaceInfo info = tetmesh::surface::check_surface(s);
      const auto t2 = Clock::now();
      std::printf("%-60s %9zu %6d %7zu %7zu %9.3f %9.3f\n", argv[i], s.tris.size() / 3, info.shells,
                  info.ridges.size(), info.corners.size(),
                  std::chrono::duration<double>(t1 - t0).count(),
                  std::chrono::duration<double>(t2 - t1).count());
    } catch (const std::exception& e) {
      std::printf("%-60s error: %s\n", argv[i], e.what());
    }
  }
  return 0;
}
