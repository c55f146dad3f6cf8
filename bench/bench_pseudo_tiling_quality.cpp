// Quality of the seed's pseudo-tiling as an initial mesh: the Delaunay tetrahedralization of
// the points (computed here by CGAL's Delaunay_triangulation_3 as a reference only; the
// library's own insertion is core/insertion) and its WCN distribution (seed's table). Shows
// how many tets are the exact BCC tet (WCN 1.0541) and how bad the 2:1 transitions are.
//   bench_pseudo_tiling_quality
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "generation/pseudo_tiling.hpp"
#include "quality/quality.hpp"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int32_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

void report(const std::string& name, const tetmesh::generation::SizingFunction& h,
            const double lo[3], const double hi[3], bool all_corners) {
  using namespace tetmesh::generation;
  PseudoTilingOptions options;
  options.close_upper_faces = true;  // the hull is the root cube
  options.all_corners = all_corners;
  const PseudoTiling t = pseudo_tiling(lo, hi, h, KeepFunction{}, options);
  const size_t n = t.leaf_side.size();
  std::vector<std::pair<Kernel::Point_3, int32_t>> points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    points.emplace_back(Kernel::Point_3(t.xyz[3 * i], t.xyz[3 * i + 1], t.xyz[3 * i + 2]),
                        int32_t(i));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Delaunay dt(points.begin(), points.end());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<int32_t> tets;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    for (int k = 0; k < 4; ++k) tets.push_back(c->vertex(k)->info());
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
      "WCN>=3 | min dihedral | Delaunay s "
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
