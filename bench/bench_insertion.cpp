// Point insertion benchmarks and the seed's numerical experiments (§3.2, §3.3).
//
//   bench_insertion speed N [seed]     Bowyer-Watson of N random points into a 5-tet box:
//                                      points per second, tets, Delaunay and validity check
//   bench_insertion random [runs]      §3.2: 172 random points into a recovered cube by
//                                      Bowyer-Watson and by LSOI, each then optimized;
//                                      relative-frequency histograms of WCN over all runs
//   bench_insertion refine             §3.3: interior edges of the cube split at their
//                                      midpoints by LSOI, longest first, until 172 points
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion.hpp"
#include "optimize/optimize.hpp"
#include "quality/quality.hpp"

using namespace tetmesh;

namespace {

// Peak resident set of the process (Linux reports ru_maxrss in KiB).
double peak_rss_bytes() {
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return 1024.0 * static_cast<double>(usage.ru_maxrss);
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<double> random_points(size_t n, uint32_t seed, double lo, double hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> xyz(3 * n);
  for (double& x : xyz) x = u(rng);
  return xyz;
}

int64_t non_delaunay_faces(const TetMesh& m) {
  int64_t bad = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    if (!m.tet_alive(t)) continue;
    const int32_t* n = m.tet(t);
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = m.neighbor(t, f);
      if (nb < 0 || m.face_is_boundary(t, f)) continue;
      const int32_t apex = m.tet(nb >> 2)[nb & 3];
      bad += geometry::insphere(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]),
                                m.node(apex)) >= 0;
    }
  }
  return bad;
}

int speed(size_t n, uint32_t seed) {
  TetMesh m = bounding_box_mesh(random_points(n, seed, 0, 1), 0.1);
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < m.node_count(); ++v) nodes.push_back(v);
  const double t0 = now();
  const InsertReport r = insert_nodes(m, nodes, InsertMethod::kBowyerWatson);
  const double t1 = now();
  const MeshCheck c = m.check();
  const int64_t bad = non_delaunay_faces(m);
  std::printf(
      "bowyer-watson %zu points: %.3f s, %.0f points/s, %d tets (%.0f tets/s), mean cavity %.2f "
      "tets, %lld scans, %lld duplicates, check %s, non-Delaunay faces %lld, peak RSS %.1f "
      "bytes/tet\n",
      n, t1 - t0, n / (t1 - t0), m.live_tet_count(), m.live_tet_count() / (t1 - t0),
      static_cast<double>(r.cavity_tets) / std::max<int64_t>(1, r.inserted),
      static_cast<long long>(r.scans), static_cast<long long>(r.duplicates),
      c.ok ? "ok" : c.message.c_str(), static_cast<long long>(bad),
      peak_rss_bytes() / m.live_tet_count());
  return c.ok && bad == 0 ? 0 : 1;
}

// The recovered cube of the experiments: [0,1]^3 with a k x k lattice on every face and no
// interior node, meshed by Bowyer-Watson in a larger box and cut to the cube.
TetMesh surface_cube(int k) {
  std::vector<double> pts;
  for (int i = 0; i <= k; ++i)
    for (int j = 0; j <= k; ++j)
      for (int l = 0; l <= k; ++l)
        if (i == 0 || i == k || j == 0 || j == k || l == 0 || l == k)
          pts.insert(pts.end(), {double(i) / k, double(j) / k, double(l) / k});
  TetMesh box = bounding_box_mesh(pts, 0.5);
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < box.node_count(); ++v) nodes.push_back(v);
  insert_nodes(box, nodes, InsertMethod::kBowyerWatson);
  std::vector<int32_t> kept;
  for (int32_t t = 0; t < box.tet_slot_count(); ++t) {
    if (!box.tet_alive(t)) continue;
    const int32_t* n = box.tet(t);
    bool inside = true;
    for (int i = 0; i < 4; ++i) inside = inside && n[i] >= kBoxCornerCount;
    if (inside) kept.insert(kept.end(), n, n + 4);
  }
  // Drop the box corners: renumber the cube nodes from 0.
  std::vector<double> xyz(box.coordinates().begin() + 3 * kBoxCornerCount, box.coordinates().end());
  for (int32_t& v : kept) v -= kBoxCornerCount;
  return TetMesh::from_arrays(std::move(xyz), std::move(kept), {});
}

OptimizeOptions full_cycle() {
  OptimizeOptions o;  // the seed's runs: 40 cycles of 40 sweeps
  o.cycles = 40;
  o.sweeps = 40;
  return o;
}

struct Histogram {
  static constexpr int kBins = 30;  // [1, 4) in steps of 0.1, then >= 4
  std::vector<int64_t> count = std::vector<int64_t>(kBins + 1, 0);
  int64_t total = 0;
  double max_wcn = 0;
  void add(const TetMesh& m) {
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
      if (!m.tet_alive(t)) continue;
      const int32_t* n = m.tet(t);
      const double w = quality::wcn(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]));
      const int bin = std::min(kBins, std::max(0, static_cast<int>((w - 1) / 0.1)));
      ++count[bin];
      ++total;
      max_wcn = std::max(max_wcn, w);
    }
  }
};

void print_histograms(const std::vector<std::string>& names, const std::vector<Histogram>& h) {
  std::printf("| WCN bin |");
  for (const std::string& s : names) std::printf(" %s |", s.c_str());
  std::printf("\n|---|");
  for (size_t i = 0; i < names.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (int b = 0; b <= Histogram::kBins; ++b) {
    if (b < Histogram::kBins)
      std::printf("| %.1f-%.1f |", 1 + 0.1 * b, 1.1 + 0.1 * b);
    else
      std::printf("| >= 4 |");
    for (const Histogram& x : h) std::printf(" %.4f |", static_cast<double>(x.count[b]) / x.total);
    std::printf("\n");
  }
  std::printf("| max WCN |");
  for (const Histogram& x : h) std::printf(" %.3f |", x.max_wcn);
  std::printf("\n| tets (all runs) |");
  for (const Histogram& x : h) std::printf(" %lld |", static_cast<long long>(x.total));
  std::printf("\n");
}

bool valid(const TetMesh& m, double volume, const char* what) {
  const MeshCheck c = m.check();
  if (!c.ok || std::abs(m.total_volume() - volume) > 1e-12 * volume) {
    std::fprintf(stderr, "%s: invalid mesh: %s, volume %.17g\n", what, c.message.c_str(),
                 m.total_volume());
    return false;
  }
  return true;
}

int random_experiment(int runs) {
  const TetMesh cube = surface_cube(7);
  std::printf("cube: %d surface nodes, %d tets, volume %.15g\n", cube.node_count(),
              cube.live_tet_count(), cube.total_volume());
  std::vector<Histogram> h(4);
  double seconds[2] = {0, 0};
  for (int run = 0; run < runs; ++run) {
    const std::vector<double> pts = random_points(172, 1000 + run, 0, 1);
    for (int method = 0; method < 2; ++method) {
      TetMesh m = cube;
      const double t0 = now();
      const InsertReport r =
          insert_points(m, pts, method == 0 ? InsertMethod::kBowyerWatson : InsertMethod::kLsoi);
      seconds[method] += now() - t0;
      if (r.inserted != 172 || !valid(m, 1.0, "insert")) return 1;
      h[2 * method].add(m);
      optimize(m, full_cycle());
      if (!valid(m, 1.0, "optimize")) return 1;
      h[2 * method + 1].add(m);
    }
  }
  std::printf("\n%d runs of 172 random points; insertion time per run: BW %.4f s, LSOI %.4f s\n\n",
              runs, seconds[0] / runs, seconds[1] / runs);
  print_histograms({"BW", "BW + cycle", "LSOI", "LSOI + cycle"}, h);
  return 0;
}

int refine_experiment() {
  TetMesh m = surface_cube(7);
  const double volume = m.total_volume();
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  std::vector<std::pair<int32_t, int32_t>> surface_edges;
  auto sorted_edge = [](int32_t a, int32_t b) {
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  for (size_t i = 0; i < tris.size(); i += 3)
    for (int k = 0; k < 3; ++k)
      surface_edges.push_back(sorted_edge(tris[i + k], tris[i + (k + 1) % 3]));
  std::sort(surface_edges.begin(), surface_edges.end());
  const OptimizeOptions lsoi = lsoi_default_options();
  const double t0 = now();
  for (int inserted = 0; inserted < 172; ++inserted) {
    // The longest interior edge: not an edge of the surface triangulation.
    double best = -1;
    int32_t ba = -1, bb = -1;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
      if (!m.tet_alive(t)) continue;
      const int32_t* n = m.tet(t);
      for (const auto& e : kLocalEdgeNodes) {
        const int32_t a = n[e[0]], b = n[e[1]];
        const double* p = m.node(a);
        const double* q = m.node(b);
        const double l2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                          (p[2] - q[2]) * (p[2] - q[2]);
        if (l2 <= best ||
            std::binary_search(surface_edges.begin(), surface_edges.end(), sorted_edge(a, b)))
          continue;
        best = l2;
        ba = a;
        bb = b;
      }
    }
    const double* p = m.node(ba);
    const double* q = m.node(bb);
    const int32_t v = append_nodes(m, {(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
    PointInserter ins(m);
    const InsertResult r = ins.insert_lsoi(v, lsoi);
    if (r.status != InsertStatus::kInserted || !valid(m, volume, "refine")) return 1;
  }
  const double t1 = now();
  std::vector<Histogram> h(2);
  h[0].add(m);
  optimize(m, full_cycle());
  if (!valid(m, volume, "optimize")) return 1;
  h[1].add(m);
  std::printf("edge refinement by LSOI: 172 midpoints in %.3f s, %d nodes, %d tets\n\n", t1 - t0,
              m.node_count(), m.live_tet_count());
  print_histograms({"LSOI refine", "+ cycle"}, h);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "speed" && argc > 2)
      return speed(std::strtoull(argv[2], nullptr, 10),
                   argc > 3 ? static_cast<uint32_t>(std::atoi(argv[3])) : 1u);
    if (mode == "random") return random_experiment(argc > 2 ? std::atoi(argv[2]) : 100);
    if (mode == "refine") return refine_experiment();
    std::fprintf(stderr, "usage: %s speed N [seed] | random [runs] | refine\n", argv[0]);
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
