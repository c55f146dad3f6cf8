// Size conformity: the distribution of edge lengths in units of a sizing field,
// L = |e| / h(midpoint), and the fraction of edges with L in [1/sqrt2, sqrt2].
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {

inline constexpr double kMinConformRatio = 0.7071067811865476;  // 1 / sqrt2
inline constexpr double kMaxConformRatio = 1.4142135623730951;  // sqrt2

struct RatioStats {
  int64_t edges = 0;
  double min = 0, q10 = 0, q25 = 0, median = 0, q75 = 0, q90 = 0, max = 0, mean = 0;
  double within = 0;     // fraction with L in [1/sqrt2, sqrt2]
  double too_short = 0;  // fraction below 1/sqrt2
  double too_long = 0;   // fraction above sqrt2
};

// Statistics of the values (taken by value: sorted in place). All zero for no values.
RatioStats ratio_stats(std::vector<double> ratios);

// The statistics of every edge of the live tets.
RatioStats size_conformity(const TetMesh& mesh, const sizing::SizingField& sizing);

// Max WCN over the live tets (+infinity if one is inverted or flat) and the count of tets
// with nonpositive volume.
double max_wcn(const TetMesh& mesh, int64_t* inverted = nullptr);

}  // namespace tetmesh::adapt
