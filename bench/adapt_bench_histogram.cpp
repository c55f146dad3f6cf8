// SVG histogram of edge-length ratios (see adapt_bench_histogram.hpp).
#include "adapt_bench_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tetmesh::bench {

namespace {

constexpr double kLog2Lo = -3, kLog2Hi = 3;  // L in [1/8, 8]
constexpr int kBins = 60;
constexpr double kWidth = 720, kHeight = 420, kLeft = 70, kRight = 20, kTop = 50, kBottom = 60;

double x_of(double log2_l) {
  return kLeft + (log2_l - kLog2Lo) / (kLog2Hi - kLog2Lo) * (kWidth - kLeft - kRight);
}

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

std::vector<double> frequencies(const std::vector<double>& ratio) {
  std::vector<double> f(kBins, 0.0);
  for (double l : ratio) {
    if (!(l > 0)) continue;
    const double t = (std::log2(l) - kLog2Lo) / (kLog2Hi - kLog2Lo) * kBins;
    const int bin = std::clamp(static_cast<int>(std::floor(t)), 0, kBins - 1);
    f[static_cast<size_t>(bin)] += 1;
  }
  if (!ratio.empty())
    for (double& v : f) v /= static_cast<double>(ratio.size());
  return f;
}

double within(const std::vector<double>& ratio) {
  size_t n = 0;
  for (double l : ratio) n += l >= std::sqrt(0.5) && l <= std::sqrt(2.0);
  return ratio.empty() ? 0 : static_cast<double>(n) / static_cast<double>(ratio.size());
}

}  // namespace

std::string ratio_histogram_svg(const std::vector<RatioSeries>& series, const std::string& title) {
  std::vector<std::vector<double>> freq;
  double top = 0;
  for (const RatioSeries& s : series) {
    freq.push_back(frequencies(s.ratio));
    for (double v : freq.back()) top = std::max(top, v);
  }
  top = top > 0 ? top * 1.1 : 1;
  const double plot_h = kHeight - kTop - kBottom;
  auto y_of = [&](double v) { return kTop + plot_h * (1 - v / top); };
  std::string svg =
      fmt("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
          "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" "
          "fill=\"white\"/>\n",
          kWidth, kHeight);
  svg += "<text x=\"" + fmt("%.0f", kWidth / 2) +
         "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + title + "</text>\n";
  // The target band.
  const double band_lo = x_of(-0.5), band_hi = x_of(0.5);
  svg += fmt("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#e3f1e3\"/>\n",
             band_lo, kTop, band_hi - band_lo, plot_h);
  svg +=
      fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#3c7a3c\">[1/&#8730;2, "
          "&#8730;2]</text>\n",
          (band_lo + band_hi) / 2, kTop + 14);
  // Axes, ticks at powers of two.
  svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/>\n", kLeft,
             kTop + plot_h, kWidth - kRight, kTop + plot_h);
  svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/>\n", kLeft,
             kTop, kLeft, kTop + plot_h);
  const char* const labels[] = {"1/8", "1/4", "1/2", "1", "2", "4", "8"};
  for (int k = -3; k <= 3; ++k) {
    const double x = x_of(k);
    svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/>\n", x,
               kTop + plot_h, x, kTop + plot_h + 5);
    svg += fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", x, kTop + plot_h + 19) +
           labels[k + 3] + "</text>\n";
  }
  for (int k = 0; k <= 4; ++k) {
    const double v = top / 1.1 * k / 4, y = y_of(v);
    svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#dddddd\"/>\n",
               kLeft, y, kWidth - kRight, y);
    svg +=
        fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.3f</text>\n", kLeft - 6, y + 4, v);
  }
  svg +=
      fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">L = |e| / h (log scale; values "
          "beyond the axis in the end bins)</text>\n",
          (kLeft + kWidth - kRight) / 2, kHeight - 18);
  svg +=
      fmt("<text transform=\"translate(16 %.1f) rotate(-90)\" text-anchor=\"middle\">fraction of "
          "edges</text>\n",
          kTop + plot_h / 2);
  // One step line a series, and its legend entry with the fraction inside the band.
  for (size_t s = 0; s < series.size(); ++s) {
    std::string points;
    for (int b = 0; b < kBins; ++b) {
      const double x0 = x_of(kLog2Lo + (kLog2Hi - kLog2Lo) * b / kBins);
      const double x1 = x_of(kLog2Lo + (kLog2Hi - kLog2Lo) * (b + 1) / kBins);
      const double y = y_of(freq[s][static_cast<size_t>(b)]);
      points += fmt("%.1f,%.1f %.1f,%.1f ", x0, y, x1, y);
    }
    svg += "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" + series[s].color +
           "\" points=\"" + points + "\"/>\n";
    const double ly = kTop + 34 + 18 * static_cast<double>(s);
    svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke-width=\"3\" ",
               kWidth - kRight - 250, ly - 4, kWidth - kRight - 230, ly - 4) +
           "stroke=\"" + series[s].color + "\"/>\n";
    svg += fmt("<text x=\"%.1f\" y=\"%.1f\">", kWidth - kRight - 224, ly) + series[s].label +
           fmt(": %.0f edges, %.1f%% in the band</text>\n",
               static_cast<double>(series[s].ratio.size()), 100 * within(series[s].ratio));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace tetmesh::bench
