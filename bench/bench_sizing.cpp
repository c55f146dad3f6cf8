// Sizing field benchmark: build time of the default field of each surface given, and the
// sampling throughput of batch evaluate (one accessor per call) against size_at (one
// accessor per thread, thread_local) and against a fresh accessor per point.
// Usage: bench_sizing SURFACE... [--points N] [--max-voxels N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/status.hpp"
#include "io/mesh_io.hpp"
#include "sizing/vdb_sizing.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tetmesh;
  std::vector<std::string> files;
  size_t npoints = 2000000;
  sizing::SizingParams params;
  bool compare = false;  // also build the dense-box field and print the ratio of the two
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--points" && i + 1 < argc) {
      npoints = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--dense") {
      params.multi_level = false;
    } else if (a == "--compare") {
      compare = true;
    } else if (a == "--max-voxels" && i + 1 < argc) {
      params.max_voxels = std::strtoll(argv[++i], nullptr, 10);
    } else {
      files.push_back(a);
    }
  }
  try {
    for (const std::string& file : files) {
      const io::SurfaceData s = io::read_surface(file);
      const size_t nn = s.xyz.size() / 3, nt = s.tris.size() / 3;
      auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();  // CPU time too: the machine is shared
      auto field = sizing::VdbSizing::from_surface(s.xyz.data(), nn, s.tris.data(), nt, params);
      const double build = seconds_since(t0);
      const double build_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      std::printf(
          "%s: %zu triangles, build %.3f s wall, %.3f s CPU, voxel %.4g, %zu active "
          "voxels, h in [%.4g, %.4g]\n",
          file.c_str(), nt, build, build_cpu, field->voxel_size(), field->active_voxels(),
          field->hmin(), field->hmax());
      std::printf("  %zu levels\n", field->levels());
      if (compare) {
        sizing::SizingParams dense = params;
        dense.multi_level = false;
        auto other = sizing::VdbSizing::from_surface(s.xyz.data(), nn, s.tris.data(), nt, dense);
        // Ratio at the nodes and at points pushed off the surface along random directions.
        std::mt19937 rng(2);
        std::normal_distribution<double> normal(0.0, 1.0);
        for (double away : {0.0, 1.0, 4.0}) {
          std::vector<double> ratio;
          for (size_t v = 0; v < nn; v += 1 + nn / 20000) {
            double p[3], d[3], len = 0.0;
            for (int a = 0; a < 3; ++a) d[a] = normal(rng), len += d[a] * d[a];
            const double h0 = other->size_at(&s.xyz[3 * v]);
            for (int a = 0; a < 3; ++a) p[a] = s.xyz[3 * v + a] + away * h0 * d[a] / std::sqrt(len);
            ratio.push_back(field->size_at(p) / other->size_at(p));
          }
          std::sort(ratio.begin(), ratio.end());
          std::printf(
              "  multi-level / dense at %.0f h off the nodes: min %.3f p10 %.3f median %.3f p90 "
              "%.3f max %.3f\n",
              away, ratio.front(), ratio[ratio.size() / 10], ratio[ratio.size() / 2],
              ratio[ratio.size() * 9 / 10], ratio.back());
        }
      }
      double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
      for (size_t v = 0; v < nn; ++v)
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], s.xyz[3 * v + a]);
          hi[a] = std::max(hi[a], s.xyz[3 * v + a]);
        }
      // Points in the bounding box, in random order (worst case for accessor caching) and
      // sorted along x then y then z in small blocks (like mesh nodes).
      std::mt19937 rng(1);
      std::vector<double> xyz(3 * npoints), h(npoints);
      for (size_t i = 0; i < npoints; ++i)
        for (int a = 0; a < 3; ++a)
          xyz[3 * i + a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
      std::vector<double> sorted = xyz;
      {
        std::vector<size_t> order(npoints);
        for (size_t i = 0; i < npoints; ++i) order[i] = i;
        const double cell = field->voxel_size() * 8.0;
        auto key = [&](size_t i) {
          return std::make_tuple(static_cast<long>((xyz[3 * i + 2] - lo[2]) / cell),
                                 static_cast<long>((xyz[3 * i + 1] - lo[1]) / cell),
                                 static_cast<long>((xyz[3 * i] - lo[0]) / cell));
        };
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(a) < key(b); });
        for (size_t i = 0; i < npoints; ++i)
          for (int a = 0; a < 3; ++a) sorted[3 * i + a] = xyz[3 * order[i] + a];
      }
      for (int pass = 0; pass < 2; ++pass) {
        const std::vector<double>& pts = pass == 0 ? xyz : sorted;
        const char* name = pass == 0 ? "random" : "blocked";
        t0 = std::chrono::steady_clock::now();
        field->evaluate(npoints, pts.data(), h.data());
        const double batch = seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        for (size_t i = 0; i < npoints; ++i) h[i] = field->size_at(&pts[3 * i]);
        const double cached = seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        for (size_t i = 0; i < npoints; ++i) h[i] = field->size_at_uncached(&pts[3 * i]);
        const double fresh = seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> threads;
        const size_t half = npoints / 2;
        for (int t = 0; t < 2; ++t)
          threads.emplace_back([&, t] {
            field->evaluate(t == 0 ? half : npoints - half, pts.data() + 3 * (t ? half : 0),
                            h.data() + (t ? half : 0));
          });
        for (auto& th : threads) th.join();
        const double two = seconds_since(t0);
        std::printf(
            "  %s points: evaluate %.2f M/s, size_at (thread_local accessor) %.2f M/s, "
            "fresh accessor per point %.2f M/s, evaluate on 2 threads %.2f M/s\n",
            name, npoints / batch / 1e6, npoints / cached / 1e6, npoints / fresh / 1e6,
            npoints / two / 1e6);
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_sizing: %s\n", e.what());
    return 1;
  }
  return 0;
}
