// Point location and field transfer on a ~1M-tet grid mesh: the Embree BVH alone against a
// walk from the last hit, for random points and for points close in memory, and the
// transfer of 5 nodal fields onto a second ~1M-tet mesh. Run by hand:
//
//   locate_bench [N]   (N^3 cells of 6 tets; default 55, 998k tets)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "locate/mesh_locator.hpp"
#include "mesh/tet_mesh.hpp"
#include "transfer/field_transfer.hpp"

using namespace tetmesh;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The unit cube in n^3 cells of 6 Kuhn tets, interior nodes jittered by up to 0.2 cells.
TetMesh grid(int n, uint32_t seed) {
  std::vector<double> xyz;
  std::vector<int32_t> tets;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const auto id = [n](int i, int j, int k) { return int32_t((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const int c[3] = {i, j, k};
        for (const int x : c) {
          const bool hull = i == 0 || j == 0 || k == 0 || i == n || j == n || k == n;
          xyz.push_back((x + (hull ? 0.0 : u(rng))) / n);
        }
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& perm : perms) {
          int c[3] = {i, j, k};
          tets.push_back(id(c[0], c[1], c[2]));
          for (int step = 0; step < 3; ++step) {
            ++c[perm[step]];
            tets.push_back(id(c[0], c[1], c[2]));
          }
        }
  for (size_t t = 0; t < tets.size() / 4; ++t) {  // Kuhn tets alternate in orientation
    const int32_t* v = &tets[4 * t];
    if (orient3d(&xyz[3 * v[0]], &xyz[3 * v[1]], &xyz[3 * v[2]], &xyz[3 * v[3]]) < 0)
      std::swap(tets[4 * t + 2], tets[4 * t + 3]);
  }
  return TetMesh::from_arrays(std::move(xyz), std::move(tets), {});
}

void run(const char* label, const locate::MeshLocator& loc, const std::vector<double>& pts,
         locate::LocateStrategy strategy) {
  std::vector<locate::Location> out(pts.size() / 3);
  const double t0 = now();
  loc.locate_many(out.size(), pts.data(), out.data(), strategy);
  const double t = now() - t0;
  size_t outside = 0;
  for (const auto& l : out) outside += l.distance > 0;
  std::printf("| %s | %zu | %.3f | %.0f | %zu |\n", label, out.size(), t,
              out.size() / t / 1e6 * 1e6, outside);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 55;
  double t0 = now();
  const TetMesh mesh = grid(n, 1);
  std::printf("mesh: %d tets, %d nodes (%.2f s to build)\n", mesh.live_tet_count(),
              mesh.node_count(), now() - t0);
  t0 = now();
  const locate::MeshLocator loc(mesh);
  std::printf("locator snapshot: %.3f s (the BVHs are built on first use)\n", now() - t0);
  t0 = now();
  const double probe[3] = {0.5, 0.5, 0.5};
  loc.locate(probe);  // builds the tet BVH
  std::printf("tet BVH build: %.3f s\n\n", now() - t0);

  const size_t count = 1000000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1), wide(-0.05, 1.05);
  std::vector<double> random(3 * count), wide_random(3 * count), coherent(3 * count);
  for (size_t i = 0; i < 3 * count; ++i) random[i] = u(rng), wide_random[i] = wide(rng);
  // Close in memory: a jittered lattice scanned row by row (like nodes of another mesh).
  const int m = 100;
  for (size_t i = 0; i < count; ++i) {
    const size_t a = i % m, b = (i / m) % m, c = i / (m * m);
    coherent[3 * i] = (a + 0.5 + 0.3 * (u(rng) - 0.5)) / m;
    coherent[3 * i + 1] = (b + 0.5 + 0.3 * (u(rng) - 0.5)) / m;
    coherent[3 * i + 2] = (c + 0.5 + 0.3 * (u(rng) - 0.5)) / m;
  }
  std::printf("| points, strategy | n | seconds | points/s | outside |\n|---|---|---|---|---|\n");
  run("random, BVH only", loc, random, locate::LocateStrategy::kBvhOnly);
  run("random, in order (walk to near points, BVH fallback)", loc, random,
      locate::LocateStrategy::kInOrder);
  run("random, auto (Morton-sorted batch, then in order)", loc, random,
      locate::LocateStrategy::kAuto);
  run("random 25% outside, BVH only", loc, wide_random, locate::LocateStrategy::kBvhOnly);
  run("random 25% outside, auto", loc, wide_random, locate::LocateStrategy::kAuto);
  run("coherent, BVH only", loc, coherent, locate::LocateStrategy::kBvhOnly);
  run("coherent, in order", loc, coherent, locate::LocateStrategy::kInOrder);
  run("coherent, auto", loc, coherent, locate::LocateStrategy::kAuto);
  run("coherent, walk only (no step limit)", loc, coherent, locate::LocateStrategy::kWalkFirst);

  // 5 nodal fields onto a second mesh of about the same size (a different jitter).
  const TetMesh target = grid(n, 2);
  std::vector<double> src(5 * static_cast<size_t>(mesh.node_count()));
  for (int32_t v = 0; v < mesh.node_count(); ++v)
    for (int c = 0; c < 5; ++c) src[5 * static_cast<size_t>(v) + c] = mesh.node(v)[c % 3] * (c + 1);
  std::vector<double> dst(5 * static_cast<size_t>(target.node_count()));
  t0 = now();
  const locate::MeshLocator old(mesh, true);
  const double built = now() - t0;
  const int64_t outside = transfer::transfer_nodal(old, target, 5, src.data(), dst.data());
  const double total = now() - t0;
  std::printf(
      "\ntransfer of 5 nodal fields onto %d tets (%d nodes): %.3f s (locator with tagged "
      "surfaces %.3f s), %lld outside, tet BVH built: %s\n",
      target.live_tet_count(), target.node_count(), total, built, static_cast<long long>(outside),
      old.tet_bvh_built() ? "yes" : "no");
  return 0;
}
