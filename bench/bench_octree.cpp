// Build time and point count of the octree pseudo-tiling (core/generation/pseudo_tiling) on
// S09's box (ONERA M6 wing, chord ~1, in a radius-100 hemisphere), with an analytic stand-in
// for the default surface sizing: h(x) = min(hmax, h0 + 0.3 dist(x, wing box)).
//   bench_octree [h0 ...]        (default: 0.04 0.02 0.01 0.005)
// Prints one Markdown row per h0, leaf-size factor and culling of boxes outside the domain.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <vector>

#include "generation/pseudo_tiling.hpp"

namespace {

// Measured from ../shared/data/surfaces/S09_onera_m6_halfsphere_domain (all nodes; wing tags).
constexpr double kBoxLo[3] = {-99.7204, 0.0, -100.0}, kBoxHi[3] = {99.7204, 99.8457, 100.0};
constexpr double kWingLo[3] = {0.0, 0.0, -0.04865}, kWingHi[3] = {1.41466, 1.50338, 0.04864};

double distance_to_wing_box(const double* p) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double out = std::max({kWingLo[k] - p[k], 0.0, p[k] - kWingHi[k]});
    d2 += out * out;
  }
  return std::sqrt(d2);
}

// The stand-in's "no part of the domain": inside the wing box, below the symmetry plane or
// beyond the farfield sphere.
bool outside_domain(const double* lo, const double* hi) {
  bool in_wing = true;
  double near2 = 0;  // squared distance from the origin to the box
  for (int k = 0; k < 3; ++k) {
    in_wing = in_wing && lo[k] >= kWingLo[k] && hi[k] <= kWingHi[k];
    const double d = std::max({lo[k], 0.0, -hi[k]});
    near2 += d * d;
  }
  return in_wing || hi[1] < 0 || near2 > 1e4;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tetmesh::generation;
  std::vector<double> h0s = {0.04, 0.02, 0.01, 0.005};
  if (argc > 1) {
    h0s.clear();
    for (int i = 1; i < argc; ++i) h0s.push_back(std::atof(argv[i]));
  }
  const double hmax = 10;
  std::printf(
      "| h0 | factor | cull | leaves | depth | balance splits | points | kept | CPU s | "
      "ns/leaf |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (double h0 : h0s) {
    for (int config = 0; config < 3; ++config) {
      const double factor = kBccLeafSizeFactor * (config == 2 ? std::sqrt(2.0) : 1.0);
      const bool cull = config > 0;
      const SizingFunction h = [h0, hmax](const double* p) {
        return std::min(hmax, h0 + 0.3 * distance_to_wing_box(p));
      };
      // Kept: inside the hemisphere (r < 100, y > 0), outside the wing box, and at least
      // h/2 from both (a stand-in for the generator's Embree filter).
      const KeepFunction keep = keep_inside_away_from_surface(
          [](const double* p) {
            return p[1] > 0 && p[0] * p[0] + p[1] * p[1] + p[2] * p[2] < 1e4 &&
                   distance_to_wing_box(p) > 0;
          },
          [](const double* p) {
            const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            return std::min({100 - r, p[1], distance_to_wing_box(p)});
          },
          h, 0.5);
      PseudoTilingOptions options;
      options.octree.leaf_size_factor = factor;
      if (cull) options.octree.outside_domain = outside_domain;
      try {
        const std::clock_t t0 = std::clock();  // CPU time: the machine is shared
        const PseudoTiling t = pseudo_tiling(kBoxLo, kBoxHi, h, keep, options);
        const double seconds = double(std::clock() - t0) / CLOCKS_PER_SEC;
        std::printf("| %g | %.4f | %s | %lld | %d | %lld | %lld | %zu | %.3f | %.0f |\n", h0,
                    factor, cull ? "yes" : "no", static_cast<long long>(t.stats.leaves),
                    t.stats.depth, static_cast<long long>(t.stats.balance_splits),
                    static_cast<long long>(t.stats.candidates), t.leaf_side.size(), seconds,
                    1e9 * seconds / double(t.stats.leaves));
      } catch (const std::exception& e) {
        std::printf("| %g | %.4f | error: %s |\n", h0, factor, e.what());
      }
    }
  }
  return 0;
}
