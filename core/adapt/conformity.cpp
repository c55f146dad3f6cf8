#include "adapt/conformity.hpp"

#include <algorithm>
#include <cmath>

#include "adapt/mesh_edges.hpp"
#include "geometry/predicates.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

RatioStats ratio_stats(std::vector<double> ratios) {
  RatioStats s;
  if (ratios.empty()) return s;
  std::sort(ratios.begin(), ratios.end());
  const size_t n = ratios.size();
  s.edges = static_cast<int64_t>(n);
  // Quantile q by linear interpolation between order statistics.
  auto quantile = [&](double q) {
    const double at = q * static_cast<double>(n - 1);
    const size_t i = static_cast<size_t>(at);
    const double frac = at - static_cast<double>(i);
    return i + 1 < n ? ratios[i] + frac * (ratios[i + 1] - ratios[i]) : ratios[i];
  };
  s.min = ratios.front();
  s.max = ratios.back();
  s.q10 = quantile(0.10);
  s.q25 = quantile(0.25);
  s.median = quantile(0.5);
  s.q75 = quantile(0.75);
  s.q90 = quantile(0.90);
  double sum = 0;
  int64_t low = 0, high = 0;
  for (double r : ratios) {
    sum += r;
    low += r < kMinConformRatio;
    high += r > kMaxConformRatio;
  }
  s.mean = sum / static_cast<double>(n);
  s.too_short = static_cast<double>(low) / static_cast<double>(n);
  s.too_long = static_cast<double>(high) / static_cast<double>(n);
  s.within = static_cast<double>(static_cast<int64_t>(n) - low - high) / static_cast<double>(n);
  return s;
}

RatioStats size_conformity(const TetMesh& mesh, const sizing::SizingField& sizing) {
  return ratio_stats(edge_ratios(mesh, unique_edges(mesh), sizing));
}

double max_wcn(const TetMesh& mesh, int64_t* inverted) {
  double worst = 0;
  int64_t bad = 0;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t)) continue;
    const int32_t* n = mesh.tet(t);
    const double *p0 = mesh.node(n[0]), *p1 = mesh.node(n[1]), *p2 = mesh.node(n[2]),
                 *p3 = mesh.node(n[3]);
    if (geometry::orient3d(p0, p1, p2, p3) <= 0) {
      ++bad;
      worst = INFINITY;
      continue;
    }
    worst = std::max(worst, quality::wcn(p0, p1, p2, p3));
  }
  if (inverted) *inverted = bad;
  return worst;
}

}  // namespace tetmesh::adapt
