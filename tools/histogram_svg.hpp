// The seed's relative-frequency plot of WCN as a hand-written SVG: x = WCN bins from 1 to the
// largest value (clipped, with an overflow bin), y = fraction of tets in the bin, one step
// line per series (before in grey, after in blue), axes, labels and a legend.
#pragma once

#include <string>
#include <vector>

namespace tetmesh_cli {

struct HistogramSeries {
  std::string label;           // legend text, e.g. "before"
  std::string color;           // SVG color, e.g. "#888888"
  std::vector<double> values;  // one WCN per tet; +inf (inverted) counts as overflow
};

// The x axis never goes past this WCN; larger values go to the overflow bin.
constexpr double kHistogramClip = 4.0;
constexpr int kHistogramBins = 40;

std::string histogram_svg(const std::vector<HistogramSeries>& series, const std::string& title);

// Writes the SVG to path; false (with errno set) if the file cannot be written.
bool write_text_file(const std::string& path, const std::string& text);

}  // namespace tetmesh_cli
