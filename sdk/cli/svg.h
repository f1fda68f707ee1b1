// A small SVG line-chart writer for `lfd plot`: stacked panels sharing one
// legend, each series a mean line with an optional min..max band. Pure text
// output, deterministic (fixed layout, fixed number formatting).
#ifndef LFD_SDK_CLI_SVG_H_
#define LFD_SDK_CLI_SVG_H_

#include <string>
#include <vector>

namespace lfd::cli {

struct ChartSeries {
  size_t group = 0;               // index into Chart::groups (colour, legend)
  std::vector<double> x, mean;    // the line, x ascending
  std::vector<double> low, high;  // the band (same length as x); empty = no band
};

struct ChartPanel {
  std::string y_label;
  std::vector<ChartSeries> series;
};

struct Chart {
  std::string title;
  std::string x_label;
  std::vector<std::string> groups;  // legend labels, in drawing order
  std::vector<ChartPanel> panels;   // stacked top to bottom
};

// Colour of group i: ten well-separated colours, then golden-ratio hues.
std::string group_colour(size_t i);

// Axis ticks: about `target` round values (1, 2 or 5 times a power of ten)
// covering [lo, hi]; the first and last tick enclose the range.
std::vector<double> nice_ticks(double lo, double hi, int target);

// The whole document. Elements carry classes for tools and tests:
// <g class="panel" data-y=...>, <polyline class="mean" data-group=...>,
// <polygon class="band" data-group=...>, <g class="legend"> with one
// <text class="legend-label"> per group.
std::string render_svg(const Chart& chart);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_SVG_H_
