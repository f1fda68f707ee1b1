// `lfd plot`: learning curves (CSV written by the online learners, see
// docs/curves.md) drawn as SVG. Files whose names differ only in a seed part
// form one group, drawn as the mean over its runs with a min..max band.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "commands.h"
#include "csv.h"
#include "handles.h"
#include "svg.h"

namespace lfd::cli {

namespace {

bool is_separator(char c) { return c == '_' || c == '-' || c == '.'; }

// Length of a seed token ("seed3", "s12", "seed_3", "seed=3") starting at
// stem[i], or 0 when there is none that ends at a separator or the end.
size_t seed_token_length(const std::string& stem, size_t i) {
  for (const char* word : {"seed", "s"}) {
    const size_t w = std::strlen(word);
    if (stem.compare(i, w, word) != 0) continue;
    size_t j = i + w;
    if (j < stem.size() && (stem[j] == '_' || stem[j] == '-' || stem[j] == '=')) ++j;
    const size_t digits = j;
    while (j < stem.size() && stem[j] >= '0' && stem[j] <= '9') ++j;
    if (j == digits) continue;
    if (j == stem.size() || is_separator(stem[j])) return j - i;
  }
  return 0;
}

// The stem without its last seed part (and the separator joining it):
// "ppo_seed0" -> "ppo", "ppo-s1" -> "ppo", "seed2_ppo" -> "ppo". Unchanged
// when there is none.
std::string without_seed(const std::string& stem) {
  for (size_t i = stem.size(); i-- > 0;) {
    if (i > 0 && !is_separator(stem[i - 1])) continue;
    const size_t n = seed_token_length(stem, i);
    if (n == 0) continue;
    if (i > 0) return stem.substr(0, i - 1) + stem.substr(i + n);
    const size_t after = i + n < stem.size() ? n + 1 : n;  // drop the separator after it
    return stem.substr(after);
  }
  return stem;
}

struct RunName {
  std::string dir;    // "" or "runs/" (with its slash)
  std::string label;  // stem without the seed part
};

RunName run_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  RunName n;
  n.dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  std::string stem = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
  n.label = without_seed(stem);
  if (n.label.empty()) n.label = "run";
  return n;
}

// One run's (x, y) points with both values present, x ascending.
struct Points {
  std::vector<double> x, y;
};

Points points_of(const CurveTable& t, size_t xc, size_t yc) {
  std::vector<std::pair<double, double>> p;
  for (const std::vector<double>& row : t.rows) {
    if (std::isfinite(row[xc]) && std::isfinite(row[yc])) p.emplace_back(row[xc], row[yc]);
  }
  std::stable_sort(p.begin(), p.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  Points out;
  for (const auto& [x, y] : p) {
    out.x.push_back(x);
    out.y.push_back(y);
  }
  return out;
}

// Linear interpolation; NaN outside the run's x range.
double value_at(const Points& p, double x) {
  if (p.x.empty() || x < p.x.front() || x > p.x.back()) return NAN;
  const size_t i = std::lower_bound(p.x.begin(), p.x.end(), x) - p.x.begin();
  if (p.x[i] == x) return p.y[i];
  const double t = (x - p.x[i - 1]) / (p.x[i] - p.x[i - 1]);
  return p.y[i - 1] + t * (p.y[i] - p.y[i - 1]);
}

// The group's line: its single run as is, or the mean over its runs on the
// union of their x values inside the range they all cover (where they
// share none, each x uses the runs that reach it), with a min..max band.
ChartSeries aggregate(size_t group, const std::vector<Points>& runs) {
  ChartSeries s;
  s.group = group;
  std::vector<const Points*> have;
  for (const Points& p : runs) {
    if (!p.x.empty()) have.push_back(&p);
  }
  if (have.empty()) return s;
  if (have.size() == 1) {
    s.x = have[0]->x;
    s.mean = have[0]->y;
    return s;
  }
  double lo = -INFINITY, hi = INFINITY;
  for (const Points* p : have) {
    lo = std::max(lo, p->x.front());
    hi = std::min(hi, p->x.back());
  }
  const bool shared = lo <= hi;
  std::vector<double> grid;
  for (const Points* p : have) {
    for (double x : p->x) {
      if (!shared || (x >= lo && x <= hi)) grid.push_back(x);
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  for (double x : grid) {
    double sum = 0, mn = INFINITY, mx = -INFINITY;
    int n = 0;
    for (const Points* p : have) {
      const double v = value_at(*p, x);
      if (std::isnan(v)) continue;
      sum += v;
      mn = std::min(mn, v);
      mx = std::max(mx, v);
      ++n;
    }
    if (n == 0) continue;
    s.x.push_back(x);
    s.mean.push_back(sum / n);
    s.low.push_back(mn);
    s.high.push_back(mx);
  }
  return s;
}

}  // namespace

int run_plot(const PlotOptions& o) {
  if (o.y.empty()) throw UsageError("--y needs at least one column name");
  for (const std::string& y : o.y) {
    if (y.empty()) throw UsageError("--y has an empty column name");
  }
  check_can_write(o.out, o.force);

  std::vector<CurveTable> tables;
  for (const std::string& f : o.files) tables.push_back(read_curve_table(f));
  for (const CurveTable& t : tables) {
    t.column(o.x);
    for (const std::string& y : o.y) t.column(y);
  }

  // Groups in order of first appearance.
  std::vector<std::string> keys;
  std::vector<RunName> names;
  std::vector<std::vector<size_t>> members;
  for (size_t i = 0; i < tables.size(); ++i) {
    const RunName n = run_name(tables[i].path);
    const std::string key = n.dir + n.label;
    const auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      names.push_back(n);
      members.push_back({i});
    } else {
      members[it - keys.begin()].push_back(i);
    }
  }
  Chart chart;
  chart.x_label = o.x;
  for (size_t g = 0; g < names.size(); ++g) {
    // The folder only when two groups would otherwise share a label.
    const bool clash = std::count_if(names.begin(), names.end(), [&](const RunName& n) {
                         return n.label == names[g].label;
                       }) > 1;
    chart.groups.push_back(clash ? names[g].dir + names[g].label : names[g].label);
  }
  if (o.title.empty()) {
    std::string ys;
    for (const std::string& y : o.y) ys += (ys.empty() ? "" : ", ") + y;
    chart.title = ys + " vs " + o.x;
  } else {
    chart.title = o.title;
  }

  for (const std::string& y : o.y) {
    ChartPanel panel;
    panel.y_label = y;
    for (size_t g = 0; g < members.size(); ++g) {
      std::vector<Points> runs;
      for (size_t i : members[g]) {
        const CurveTable& t = tables[i];
        runs.push_back(points_of(t, t.column(o.x), t.column(y)));
      }
      ChartSeries s = aggregate(g, runs);
      if (!s.x.empty()) panel.series.push_back(std::move(s));
    }
    if (panel.series.empty()) {
      throw Failure(LFD_E_INVALID_ARGUMENT,
                    "column '" + y + "' has no values (every cell is empty) in " +
                        (tables.size() == 1 ? "'" + tables[0].path + "'" : "any of the files") +
                        "; choose another with --y, e.g. --y train_return (eval_* columns are "
                        "empty when eval_every=0 or the env is a host env)");
    }
    chart.panels.push_back(std::move(panel));
  }

  write_file(o.out, render_svg(chart));
  std::printf("wrote %s: %zu group%s from %zu file%s, %zu panel%s (%s)\n", o.out.c_str(),
              chart.groups.size(), chart.groups.size() == 1 ? "" : "s", tables.size(),
              tables.size() == 1 ? "" : "s", chart.panels.size(),
              chart.panels.size() == 1 ? "" : "s", chart.title.c_str());
  return 0;
}

}  // namespace lfd::cli
