// SVG line charts for `lfd plot` (see svg.h).
#include "svg.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "table.h"

namespace lfd::cli {

namespace {

// Layout in SVG user units (pixels).
constexpr double kLeft = 84;  // room for the y tick labels and the y label
constexpr double kPlotW = 540;
constexpr double kPlotH = 240;
constexpr double kTitleH = 44;
constexpr double kPanelGap = 76;  // x tick labels and the x label below each panel
constexpr double kLegendGap = 28;

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double v) {
  if (std::fabs(v) < 0.005) v = 0;  // no "-0.00"
  return format("%.2f", v);
}

// Tick texts with as many decimals as the step needs; an axis of large
// values gets a k / M / G suffix on every tick (1000000 steps reads "1M").
std::vector<std::string> tick_texts(const std::vector<double>& ticks) {
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  double big = 0;
  for (double t : ticks) big = std::max(big, std::fabs(t));
  const char* suffix = "";
  double scale = 1;
  if (big >= 1e9 && step >= 1e8) {
    scale = 1e9, suffix = "G";
  } else if (big >= 1e6 && step >= 1e5) {
    scale = 1e6, suffix = "M";
  } else if (big >= 1e4 && step >= 1e2) {
    scale = 1e3, suffix = "k";
  }
  const double s = step / scale;
  int decimals = 0;
  if (s < 1) decimals = std::min(12, static_cast<int>(std::ceil(-std::log10(s) - 1e-9)));
  std::vector<std::string> out;
  for (double t : ticks) {
    if (std::fabs(t) < step * 1e-9) t = 0;  // no "-0"
    out.push_back(format("%.*f%s", decimals, t / scale, t == 0 ? "" : suffix));
  }
  return out;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

struct Axis {
  std::vector<double> ticks;
  double lo = 0, hi = 1;
  // tight: the axis spans exactly the data (the x axis: steps past the last
  // row would read as training that did not happen), with the nice ticks
  // that fall inside; otherwise it widens to the nice ticks around the data.
  Axis(Range r, bool tight) {
    if (r.empty()) r.lo = 0, r.hi = 1;
    ticks = nice_ticks(r.lo, r.hi, 5);
    lo = ticks.front();
    hi = ticks.back();
    if (tight && r.hi > r.lo) {
      lo = r.lo;
      hi = r.hi;
      const double eps = 1e-9 * (hi - lo);
      std::vector<double> inside;
      for (double t : ticks)
        if (t >= lo - eps && t <= hi + eps) inside.push_back(t);
      ticks = inside;
    }
  }
  double frac(double v) const { return (v - lo) / (hi - lo); }
};

// A column name as an axis label: "eval_return" reads "eval return".
std::string readable(std::string name) {
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

}  // namespace

std::string group_colour(size_t i) {
  static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  if (i < 10) return kColours[i];
  // Golden-ratio steps around the hue circle, at medium saturation/lightness.
  const double h = std::fmod(0.11 + 0.618033988749895 * static_cast<double>(i), 1.0) * 6;
  const double c = 0.55, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = 0.2;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  auto byte = [&](double v) { return static_cast<int>(std::lround((v + m) * 255)); };
  return format("#%02x%02x%02x", byte(r), byte(g), byte(b));
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double d = lo != 0 ? std::fabs(lo) * 0.1 : 1;
    lo -= d;
    hi += d;
  }
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
  const double first = std::floor(lo / step + 1e-9) * step;
  const double last = std::ceil(hi / step - 1e-9) * step;
  const long n = std::lround((last - first) / step);
  std::vector<double> ticks;
  for (long k = 0; k <= std::max(n, 1L); ++k)
    ticks.push_back(first + static_cast<double>(k) * step);
  return ticks;
}

std::string render_svg(const Chart& chart) {
  size_t longest = 0;
  for (const std::string& g : chart.groups) longest = std::max(longest, g.size());
  const double legend_x = kLeft + kPlotW + kLegendGap;
  const double width =
      std::ceil(legend_x + std::max(150.0, 34 + 7.0 * static_cast<double>(longest)) + 12);
  const double panel_h = kPlotH + kPanelGap;
  // Tall enough for the panels and for the legend (20 per entry, two note lines).
  const double height =
      std::max(kTitleH + panel_h * static_cast<double>(std::max<size_t>(chart.panels.size(), 1)),
               kTitleH + 20 * static_cast<double>(chart.groups.size()) + 48) +
      8;

  Range xr;
  for (const ChartPanel& p : chart.panels) {
    for (const ChartSeries& s : p.series) {
      for (double v : s.x) xr.add(v);
    }
  }
  const Axis xa(xr, /*tight=*/true);

  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%s\" "
      "height=\"%s\" viewBox=\"0 0 %s %s\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n",
      num(width).c_str(), num(height).c_str(), num(width).c_str(), num(height).c_str());
  o += "<title>" + escape(chart.title) + "</title>\n";
  o += format("<rect x=\"0\" y=\"0\" width=\"%s\" height=\"%s\" fill=\"white\"/>\n",
              num(width).c_str(), num(height).c_str());
  o += format(
      "<text class=\"title\" x=\"%s\" y=\"28\" text-anchor=\"middle\" font-size=\"16\" "
      "font-weight=\"bold\">%s</text>\n",
      num(kLeft + kPlotW / 2).c_str(), escape(chart.title).c_str());

  for (size_t pi = 0; pi < chart.panels.size(); ++pi) {
    const ChartPanel& p = chart.panels[pi];
    const double top = kTitleH + panel_h * static_cast<double>(pi);
    const double bottom = top + kPlotH, right = kLeft + kPlotW;
    Range yr;
    for (const ChartSeries& s : p.series) {
      for (double v : s.mean) yr.add(v);
      for (double v : s.low) yr.add(v);
      for (double v : s.high) yr.add(v);
    }
    const Axis ya(yr, /*tight=*/false);
    auto px = [&](double v) { return kLeft + xa.frac(v) * kPlotW; };
    auto py = [&](double v) { return bottom - ya.frac(v) * kPlotH; };

    o += "<g class=\"panel\" data-y=\"" + escape(p.y_label) + "\">\n";
    o += format(
        "<rect class=\"frame\" x=\"%s\" y=\"%s\" width=\"%s\" height=\"%s\" "
        "fill=\"none\" stroke=\"#444444\"/>\n",
        num(kLeft).c_str(), num(top).c_str(), num(kPlotW).c_str(), num(kPlotH).c_str());
    o += "<g class=\"x-axis\">\n";
    const std::vector<std::string> xt = tick_texts(xa.ticks), yt = tick_texts(ya.ticks);
    for (size_t k = 0; k < xa.ticks.size(); ++k) {
      const double t = xa.ticks[k];
      const std::string x = num(px(t));
      o += format("<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"#e6e6e6\"/>\n", x.c_str(),
                  num(top).c_str(), x.c_str(), num(bottom).c_str());
      o += format("<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"#444444\"/>\n", x.c_str(),
                  num(bottom).c_str(), x.c_str(), num(bottom + 5).c_str());
      o += format("<text class=\"tick\" x=\"%s\" y=\"%s\" text-anchor=\"middle\">%s</text>\n",
                  x.c_str(), num(bottom + 18).c_str(), escape(xt[k]).c_str());
    }
    o += format("<text class=\"axis-label\" x=\"%s\" y=\"%s\" text-anchor=\"middle\">%s</text>\n",
                num(kLeft + kPlotW / 2).c_str(), num(bottom + 38).c_str(),
                escape(readable(chart.x_label)).c_str());
    o += "</g>\n<g class=\"y-axis\">\n";
    for (size_t k = 0; k < ya.ticks.size(); ++k) {
      const double t = ya.ticks[k];
      const std::string y = num(py(t));
      o += format("<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"#e6e6e6\"/>\n",
                  num(kLeft).c_str(), y.c_str(), num(right).c_str(), y.c_str());
      o += format("<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"#444444\"/>\n",
                  num(kLeft - 5).c_str(), y.c_str(), num(kLeft).c_str(), y.c_str());
      o += format("<text class=\"tick\" x=\"%s\" y=\"%s\" text-anchor=\"end\">%s</text>\n",
                  num(kLeft - 8).c_str(), num(py(t) + 4).c_str(), escape(yt[k]).c_str());
    }
    const double ly = top + kPlotH / 2, lx = 18;
    o += format(
        "<text class=\"axis-label\" x=\"%s\" y=\"%s\" text-anchor=\"middle\" "
        "transform=\"rotate(-90 %s %s)\">%s</text>\n",
        num(lx).c_str(), num(ly).c_str(), num(lx).c_str(), num(ly).c_str(),
        escape(readable(p.y_label)).c_str());
    o += "</g>\n";

    // Bands under every line.
    for (const ChartSeries& s : p.series) {
      if (s.low.empty() || s.x.empty()) continue;
      const std::string colour = group_colour(s.group);
      std::string pts;
      for (size_t i = 0; i < s.x.size(); ++i) {
        pts += (i ? " " : "") + num(px(s.x[i])) + "," + num(py(s.high[i]));
      }
      for (size_t i = s.x.size(); i-- > 0;) pts += " " + num(px(s.x[i])) + "," + num(py(s.low[i]));
      o += format(
          "<polygon class=\"band\" data-group=\"%s\" points=\"%s\" fill=\"%s\" "
          "fill-opacity=\"0.2\" stroke=\"none\"/>\n",
          escape(chart.groups[s.group]).c_str(), pts.c_str(), colour.c_str());
    }
    for (const ChartSeries& s : p.series) {
      if (s.x.empty()) continue;
      const std::string colour = group_colour(s.group);
      std::string pts;
      for (size_t i = 0; i < s.x.size(); ++i) {
        pts += (i ? " " : "") + num(px(s.x[i])) + "," + num(py(s.mean[i]));
      }
      o += format(
          "<polyline class=\"mean\" data-group=\"%s\" points=\"%s\" fill=\"none\" "
          "stroke=\"%s\" stroke-width=\"2\" stroke-linejoin=\"round\"/>\n",
          escape(chart.groups[s.group]).c_str(), pts.c_str(), colour.c_str());
      if (s.x.size() == 1) {  // a lone point has no line to show
        o += format("<circle class=\"marker\" cx=\"%s\" cy=\"%s\" r=\"3\" fill=\"%s\"/>\n",
                    num(px(s.x[0])).c_str(), num(py(s.mean[0])).c_str(), colour.c_str());
      }
    }
    o += "</g>\n";
  }

  o += "<g class=\"legend\">\n";
  bool any_band = false;
  for (const ChartPanel& p : chart.panels) {
    for (const ChartSeries& s : p.series) any_band = any_band || !s.low.empty();
  }
  double y = kTitleH + 12;
  for (size_t g = 0; g < chart.groups.size(); ++g, y += 20) {
    const std::string colour = group_colour(g);
    o += format(
        "<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"%s\" "
        "stroke-width=\"2.5\"/>\n",
        num(legend_x).c_str(), num(y).c_str(), num(legend_x + 24).c_str(), num(y).c_str(),
        colour.c_str());
    o += format("<text class=\"legend-label\" x=\"%s\" y=\"%s\">%s</text>\n",
                num(legend_x + 30).c_str(), num(y + 4).c_str(), escape(chart.groups[g]).c_str());
  }
  if (any_band) {
    o += format(
        "<text class=\"legend-note\" x=\"%s\" y=\"%s\" fill=\"#666666\" "
        "font-size=\"11\">lines: mean over seeds</text>\n",
        num(legend_x).c_str(), num(y + 6).c_str());
    o += format(
        "<text class=\"legend-note\" x=\"%s\" y=\"%s\" fill=\"#666666\" "
        "font-size=\"11\">shaded: min..max</text>\n",
        num(legend_x).c_str(), num(y + 20).c_str());
  }
  o += "</g>\n</svg>\n";
  return o;
}

}  // namespace lfd::cli
