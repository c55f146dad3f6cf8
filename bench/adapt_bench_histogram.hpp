// The SVG histogram of adapt_bench: the distribution of the edge-length ratio L = |e| / h
// before and after adaptation, on a log2 axis with the target band [1/sqrt2, sqrt2] shaded.
#pragma once

#include <string>
#include <vector>

namespace tetmesh::bench {

struct RatioSeries {
  std::string label;          // legend text, e.g. "input"
  std::string color;          // SVG color
  std::vector<double> ratio;  // one L an edge
};

// The SVG document: relative frequency per bin (bins of equal width in log2 L over
// [1/8, 8], values outside counted in the end bins), one step line a series.
std::string ratio_histogram_svg(const std::vector<RatioSeries>& series, const std::string& title);

}  // namespace tetmesh::bench
