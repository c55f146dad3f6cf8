// Quality of the seed's pseudo-tiling as an initial mesh: the Delaunay tetrahedralization of
// the points by the library's own Bowyer-Watson insertion (core/insertion) in a bounding box,
// keeping the tets inside the root cube, and its WCN distribution (seed's table). Shows
// how many tets are the exact BCC tet (WCN 1.0541) and how bad the 2:1 transitions are.
//   bench_pseudo_tiling_quality
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "generation/pseudo_tiling.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"

namespace {

void report(const std::string& name, const tetmesh::generation::SizingFunction& h,
            const double lo[3], const double hi[3], bool all_corners) {
  using namespace tetmesh::generation;
  PseudoTilingOptions options;
  options.close_upper_faces = true;  // the hull is the root cube
  options.all_corners = all_corners;
  const PseudoTiling t = pseudo_tiling(lo, hi, h, KeepFunction{}, options);
  const size_t n = t.leaf_side.size();
  const auto t0 = std::chrono::steady_clock::now();
  tetmesh::TetMesh mesh = tetmesh::bounding_box_mesh(t.xyz, 0.1);
  std::vector<int32_t> nodes(n);
  for (size_t i = 0; i < n; ++i) nodes[i] = tetmesh::kBoxCornerCount + int32_t(i);
  tetmesh::insert_nodes(mesh, nodes, tetmesh::InsertMethod::kBowyerWatson);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The points hold the root cube's corners (close_upper_faces), so the tets with a box
  // corner lie outside it; the others are the Delaunay tets of the points.
  std::vector<int32_t> tets;
  for (int32_t s = 0; s < mesh.tet_slot_count(); ++s) {
    if (!mesh.tet_alive(s)) continue;
    const int32_t* v = mesh.tet(s);
    if (*std::min_element(v, v + 4) < tetmesh::kBoxCornerCount) continue;
    for (int k = 0; k < 4; ++k) tets.push_back(v[k] - tetmesh::kBoxCornerCount);
  }
  const int64_t tet_count = int64_t(tets.size() / 4);
  std::vector<double> wcn;
  tetmesh::quality::per_tet_wcn(t.xyz.data(), tets.data(), tet_count, wcn);
  int64_t bcc = 0, above2 = 0, above3 = 0;
  for (double w : wcn) {
    bcc += std::abs(w - 1.0540925533894596) < 1e-9 ? 1 : 0;
    above2 += w >= 2 ? 1 : 0;
    above3 += w >= 3 ? 1 : 0;
  }
  const tetmesh::quality::MeshQuality q =
      tetmesh::quality::mesh_quality(t.xyz.data(), int64_t(n), tets.data(), tet_count);
  std::printf(
      "| %s | %s | %zu | %lld | %lld | %.1f%% | %.3f | %.3f | %.3f | %lld | %lld | %.1f | %.2f |\n",
      name.c_str(), all_corners ? "all" : "lower", n, static_cast<long long>(t.stats.leaves),
      static_cast<long long>(tet_count), 100.0 * double(bcc) / double(tet_count), q.wcn.median,
      q.wcn.p80, q.wcn.max, static_cast<long long>(above2), static_cast<long long>(above3),
      q.min_dihedral_deg, seconds);
}

double distance_to_box(const double* p, const double* lo, const double* hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double out = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d2 += out * out;
  }
  return std::sqrt(d2);
}

}  // namespace

void report_both(const std::string& name, const tetmesh::generation::SizingFunction& h,
                 const double lo[3], const double hi[3]) {
  report(name, h, lo, hi, false);
  report(name, h, lo, hi, true);
}

int main() {
  std::printf(
      "| field | corners | points | leaves | tets | BCC tets | median WCN | p80 | max WCN | WCN>=2 "
      "| "
      "WCN>=3 | min dihedral | Bowyer-Watson s "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  report_both(
      "uniform h = 0.05", [](const double*) { return 0.05; }, lo, hi);
  report_both(
      "h = 0.002 + 0.3 r (point source)",
      [](const double* p) {
        const double dx = p[0] - 0.3, dy = p[1] - 0.6, dz = p[2] - 0.45;
        return 0.002 + 0.3 * std::sqrt(dx * dx + dy * dy + dz * dz);
      },
      lo, hi);
  report_both(
      "h = 0.01 + 0.6 |x - 0.37| (plane)",
      [](const double* p) { return 0.01 + 0.6 * std::abs(p[0] - 0.37); }, lo, hi);
  // S09 stand-in (see bench_octree.cpp), coarser near the wing to stay small.
  const double box_lo[3] = {-99.7204, 0.0, -100.0}, box_hi[3] = {99.7204, 99.8457, 100.0};
  const double wing_lo[3] = {0.0, 0.0, -0.04865}, wing_hi[3] = {1.41466, 1.50338, 0.04864};
  report_both(
      "S09 stand-in, h0 = 0.04",
      [&](const double* p) {
        return std::min(10.0, 0.04 + 0.3 * distance_to_box(p, wing_lo, wing_hi));
      },
      box_lo, box_hi);
  return 0;
}
