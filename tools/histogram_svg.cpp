#include "histogram_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace tetmesh_cli {

namespace {

// Plot area inside the SVG canvas.
constexpr double kWidth = 720, kHeight = 440;
constexpr double kLeft = 70, kRight = 40, kTop = 40, kBottom = 60;

std::string num(double v, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// A round tick step giving about `target` ticks over span.
double tick_step(double span, int target) {
  const double raw = span / target, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

}  // namespace

std::string histogram_svg(const std::vector<HistogramSeries>& series, const std::string& title) {
  // Range: 1 (the ideal tet) up to the 99th percentile of all values (at least 2, the
  // acceptable limit, at most kHistogramClip), so a few slivers do not squash the plot;
  // what lies beyond goes to the overflow bin.
  std::vector<double> all;
  for (const HistogramSeries& s : series) all.insert(all.end(), s.values.begin(), s.values.end());
  std::sort(all.begin(), all.end());  // +inf sorts last
  double top = 1.1;
  if (!all.empty()) {
    const double p99 = all[static_cast<size_t>(0.99 * static_cast<double>(all.size() - 1))];
    const double largest = all.back();
    top = std::isfinite(largest) && largest <= std::max(2.0, p99) ? largest : std::max(2.0, p99);
    top = std::min(std::max(top, 1.1), kHistogramClip);
  }
  top = std::ceil(top * 10 - 1e-9) / 10;
  const bool overflow = !all.empty() && !(all.back() <= top);
  const int bins = kHistogramBins, total_bins = bins + (overflow ? 1 : 0);
  const double bin_width = (top - 1.0) / bins;

  std::vector<std::vector<double>> freq(series.size(), std::vector<double>(total_bins, 0.0));
  double ymax = 0;
  for (size_t i = 0; i < series.size(); ++i) {
    const std::vector<double>& values = series[i].values;
    for (double v : values) {
      int b;
      if (!(v <= top))
        b = total_bins - 1;  // only with overflow; NaN and +inf included
      else
        b = std::min(bins - 1, std::max(0, static_cast<int>((v - 1.0) / bin_width)));
      freq[i][b] += 1;
    }
    for (double& f : freq[i]) {
      if (!values.empty()) f /= static_cast<double>(values.size());
      ymax = std::max(ymax, f);
    }
  }
  if (ymax <= 0) ymax = 1;
  const double ystep = tick_step(ymax, 5);
  ymax = std::ceil(ymax / ystep - 1e-9) * ystep;

  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  // The overflow bin gets its own slot right of the axis range, after a gap of one slot.
  const double slot = pw / (bins + (overflow ? 2 : 0));
  auto xb = [&](int b) { return kLeft + slot * b; };
  const double overflow_x = xb(bins + 1);
  auto y = [&](double f) { return kTop + ph * (1 - f / ymax); };

  std::string svg;
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(kWidth, 0) + "\" height=\"" +
         num(kHeight, 0) + "\" viewBox=\"0 0 " + num(kWidth, 0) + " " + num(kHeight, 0) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + num(kWidth / 2, 1) +
         "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(title) + "</text>\n";

  // Grid and y axis ticks (fraction of tets, as percent).
  for (double f = 0; f <= ymax + 1e-12; f += ystep) {
    svg += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(y(f)) + "\" x2=\"" + num(kLeft + pw) +
           "\" y2=\"" + num(y(f)) + "\" stroke=\"#e0e0e0\"/>\n";
    svg += "<text x=\"" + num(kLeft - 6) + "\" y=\"" + num(y(f) + 4) + "\" text-anchor=\"end\">" +
           num(100 * f, ystep * 100 < 1 ? 1 : 0) + "%</text>\n";
  }
  // x axis ticks at round WCN values.
  const double xstep = tick_step(top - 1.0, 8);
  for (double w = 1.0; w <= top + 1e-9; w += xstep) {
    const double x = kLeft + slot * bins * (w - 1.0) / (top - 1.0);
    if (overflow && x > overflow_x - 20) break;  // keep clear of the overflow label
    svg += "<line x1=\"" + num(x) + "\" y1=\"" + num(kTop + ph) + "\" x2=\"" + num(x) + "\" y2=\"" +
           num(kTop + ph + 5) + "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + num(x) + "\" y=\"" + num(kTop + ph + 18) + "\" text-anchor=\"middle\">" +
           num(w, xstep < 0.1 ? 2 : 1) + "</text>\n";
  }
  if (overflow)
    svg += "<text x=\"" + num(overflow_x + slot / 2) + "\" y=\"" + num(kTop + ph + 18) +
           "\" text-anchor=\"middle\">&gt;" + num(top, 1) + "</text>\n";
  svg += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(kTop + ph) + "\" x2=\"" + num(kLeft + pw) +
         "\" y2=\"" + num(kTop + ph) + "\" stroke=\"black\"/>\n";
  svg += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(kTop) + "\" x2=\"" + num(kLeft) +
         "\" y2=\"" + num(kTop + ph) + "\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + num(kLeft + pw / 2) + "\" y=\"" + num(kHeight - 18) +
         "\" text-anchor=\"middle\">weighted condition number (WCN)</text>\n";
  svg += "<text transform=\"translate(18 " + num(kTop + ph / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">relative frequency (fraction of tets)</text>\n";

  // One step outline per series, lightly filled so overlaps stay readable; the overflow
  // bin as side-by-side bars.
  for (size_t i = 0; i < series.size(); ++i) {
    std::string d = "M" + num(xb(0)) + " " + num(y(0));
    for (int b = 0; b < bins; ++b)
      d += " L" + num(xb(b)) + " " + num(y(freq[i][b])) + " L" + num(xb(b + 1)) + " " +
           num(y(freq[i][b]));
    d += " L" + num(xb(bins)) + " " + num(y(0)) + " Z";
    const std::string& color = series[i].color;
    svg += "<path d=\"" + d + "\" fill=\"" + color + "\" fill-opacity=\"0.25\" stroke=\"" + color +
           "\" stroke-width=\"1.5\"/>\n";
    if (overflow) {
      const double w = slot / static_cast<double>(series.size()), f = freq[i][bins];
      svg += "<rect x=\"" + num(overflow_x + w * static_cast<double>(i)) + "\" y=\"" + num(y(f)) +
             "\" width=\"" + num(w) + "\" height=\"" + num(y(0) - y(f)) + "\" fill=\"" + color +
             "\" fill-opacity=\"0.6\" stroke=\"" + color + "\"/>\n";
    }
  }
  // Legend, top right.
  for (size_t i = 0; i < series.size(); ++i) {
    const double ly = kTop + 10 + 20 * static_cast<double>(i), lx = kLeft + pw - 190;
    svg += "<rect x=\"" + num(lx) + "\" y=\"" + num(ly) + "\" width=\"14\" height=\"10\" fill=\"" +
           series[i].color + "\" fill-opacity=\"0.5\" stroke=\"" + series[i].color + "\"/>\n";
    svg += "<text x=\"" + num(lx + 20) + "\" y=\"" + num(ly + 9) + "\">" + escape(series[i].label) +
           " (" + std::to_string(series[i].values.size()) + " tets)</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

bool write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return false;
  out << text;
  out.close();
  return static_cast<bool>(out);
}

}  // namespace tetmesh_cli
