#include "tractionlab/study/sweep_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <sstream>

#include "sweep_text.hpp"
#include "tractionlab/io/format.hpp"
#include "tractionlab/report/gnuplot.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

using detail::to_number;
using io::shortest;
using report::gp_quote;

namespace {

std::string value_of(const MergedRow& r, const std::string& col) {
  for (const auto& [k, v] : r.run.values)
    if (k == col) return v;
  return "";
}

// Sorted distinct values of a column (in first appearance order, then numerically
// when all are numbers).
void sort_levels(std::vector<std::string>& v) {
  bool numeric = std::all_of(v.begin(), v.end(), [](const std::string& s) { return to_number(s).has_value(); });
  if (numeric) std::sort(v.begin(), v.end(), [](const std::string& a, const std::string& b) { return *to_number(a) < *to_number(b); });
}

struct Acc {
  double s = 0.0;
  int n = 0;
  std::optional<double> mean() const { return n ? std::optional<double>(s / n) : std::nullopt; }
};

}  // namespace

std::vector<std::string> write_sweep_plots(const Manifest& m, RowSource& src, const std::string& plots_dir,
                                           const std::vector<std::string>& metrics) {
  const fs::path pd(plots_dir);
  fs::create_directories(pd);
  const std::vector<std::string> arms = m.compare ? std::vector<std::string>{"on", "off"} : std::vector<std::string>{""};
  auto metric_of = [](const MergedRow& r, const std::string& name) -> std::optional<double> {
    auto it = r.metrics.find(name);
    return it == r.metrics.end() ? std::nullopt : to_number(it->second);
  };
  // One pass: the grid keys' levels, and for each metric whether any run has it, the
  // sums of its cells (x level, y level, arm) in row order, and its range.
  const std::string kx = m.grid_keys.size() >= 1 ? m.grid_keys[0] : "", ky = m.grid_keys.size() >= 2 ? m.grid_keys[1] : "";
  std::vector<std::string> lx, ly;
  std::set<std::string> seen_x, seen_y;
  struct PerMetric {
    bool any = false;
    std::map<std::tuple<std::string, std::string, std::string>, Acc> cells;
    double lo = INFINITY, hi = -INFINITY;
    std::size_t n = 0;
  };
  std::map<std::string, PerMetric> pm;
  for (const auto& metric : metrics) pm[metric];
  src.for_each([&](const MergedRow& r) {
    const std::string x = kx.empty() ? "" : value_of(r, kx), y = ky.empty() ? "" : value_of(r, ky);
    if (!kx.empty() && seen_x.insert(x).second) lx.push_back(x);
    if (!ky.empty() && seen_y.insert(y).second) ly.push_back(y);
    const std::string arm = m.compare ? value_of(r, "arm") : "";
    for (auto& [metric, a] : pm) {
      const auto v = metric_of(r, metric);
      if (!v) continue;
      a.any = true;
      Acc& c = a.cells[{x, y, arm}];
      c.s += *v, ++c.n;
      a.lo = std::min(a.lo, *v), a.hi = std::max(a.hi, *v), ++a.n;
    }
  });
  sort_levels(lx);
  sort_levels(ly);
  auto cell = [&](const PerMetric& a, const std::string& x, const std::string& y, const std::string& arm) -> std::optional<double> {
    if (!arm.empty()) {
      auto it = a.cells.find({x, y, arm});
      return it == a.cells.end() ? std::nullopt : it->second.mean();
    }
    // No arms: every row is in the cell (the arm is "" in the key).
    auto it = a.cells.find({x, y, ""});
    return it == a.cells.end() ? std::nullopt : it->second.mean();
  };
  // Histograms (Monte Carlo): a second pass once each metric's range is known.
  std::map<std::string, std::vector<std::vector<long>>> hist;
  std::map<std::string, std::pair<std::size_t, double>> hist_bins;  // bins, width
  if (!m.vary_keys.empty()) {
    for (auto& [metric, a] : pm) {
      if (!a.any) continue;
      const std::size_t bins = std::clamp<std::size_t>(static_cast<std::size_t>(2.0 * std::sqrt(static_cast<double>(a.n / arms.size()))), 8, 40);
      const double w = a.hi > a.lo ? (a.hi - a.lo) / static_cast<double>(bins) : 1.0;
      hist_bins[metric] = {bins, w};
      hist[metric].assign(arms.size(), std::vector<long>(bins, 0));
    }
    if (!hist.empty())
      src.for_each([&](const MergedRow& r) {
        const std::string arm = m.compare ? value_of(r, "arm") : "";
        for (auto& [metric, count] : hist) {
          const auto v = metric_of(r, metric);
          if (!v) continue;
          const auto [bins, w] = hist_bins[metric];
          const double lo = pm[metric].lo;
          for (std::size_t a = 0; a < arms.size(); ++a)
            if (arms[a].empty() || arm == arms[a]) ++count[a][std::min(bins - 1, static_cast<std::size_t>((*v - lo) / w))];
        }
      });
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1200,480 font 'DejaVu Sans,10'\nset datafile missing 'NaN'\n";
  std::vector<std::string> files;
  auto num = [](std::optional<double> v) { return v ? shortest(*v) : std::string("NaN"); };

  for (const auto& metric : metrics) {
    const PerMetric& pa = pm[metric];
    if (!pa.any) continue;  // null everywhere (say, no run stopped): nothing to draw
    if (m.grid_keys.size() >= 2) {
      std::ostringstream dat;
      double lo = INFINITY, hi = -INFINITY, dmax = 0.0;
      for (std::size_t j = 0; j < ly.size(); ++j) {
        for (std::size_t i = 0; i < lx.size(); ++i) {
          dat << i << " " << j;
          std::vector<std::optional<double>> vals;
          for (const auto& arm : arms) {
            vals.push_back(cell(pa, lx[i], ly[j], arm));
            if (vals.back()) lo = std::min(lo, *vals.back()), hi = std::max(hi, *vals.back());
            dat << " " << num(vals.back());
          }
          if (m.compare) {
            const auto d = vals[0] && vals[1] ? std::optional<double>(*vals[0] - *vals[1]) : std::nullopt;
            if (d) dmax = std::max(dmax, std::abs(*d));
            dat << " " << num(d);
          }
          dat << "\n";
        }
        dat << "\n";
      }
      const std::string base = "heatmap_" + metric;
      io::write_file_atomic((pd / (base + ".dat")).string(), dat.str(), io::Writers::Shared);
      std::string xt, yt;
      for (std::size_t i = 0; i < lx.size(); ++i) xt += (i ? ", " : "") + gp_quote(lx[i]) + " " + std::to_string(i);
      for (std::size_t j = 0; j < ly.size(); ++j) yt += (j ? ", " : "") + gp_quote(ly[j]) + " " + std::to_string(j);
      const std::string df = gp_quote((pd / (base + ".dat")).string());
      gp << "set output " << gp_quote((pd / (base + ".png")).string()) << "\nreset\n";
      gp << "set xtics (" << xt << ") rotate by 45 right\nset ytics (" << yt << ")\nset xlabel " << gp_quote(kx)
         << "\nset ylabel " << gp_quote(ky) << "\nset palette rgbformulae 33,13,10\n";
      gp << "set xrange [-0.5:" << lx.size() << "-0.5]\nset yrange [-0.5:" << ly.size() << "-0.5]\n";
      gp << "set multiplot layout 1," << (m.compare ? 3 : 1) << " title " << gp_quote(metric + " over " + kx + " x " + ky + " (mean over the other axes)") << "\n";
      for (std::size_t a = 0; a < arms.size(); ++a) {
        if (std::isfinite(lo)) gp << "set cbrange [" << shortest(lo) << ":" << shortest(hi == lo ? hi + 1 : hi) << "]\n";
        gp << "set title " << gp_quote(m.compare ? (arms[a] == "on" ? "ABS on (as written)" : "ABS off (controller none)") : metric) << "\n";
        gp << "plot " << df << " u 1:2:" << 3 + a << " w image notitle, " << df << " u 1:2:(sprintf('%.3g', $" << 3 + a
           << ")) w labels font ',8' notitle\n";
      }
      if (m.compare) {
        gp << "set cbrange [" << shortest(-std::max(dmax, 1e-12)) << ":" << shortest(std::max(dmax, 1e-12))
           << "]\nset palette defined (-1 'blue', 0 'white', 1 'red')\nset title 'on - off'\n";
        gp << "plot " << df << " u 1:2:5 w image notitle, " << df << " u 1:2:(sprintf('%.3g', $5)) w labels font ',8' notitle\n";
      }
      gp << "unset multiplot\n";
      files.push_back(base + ".png");
    } else if (m.grid_keys.size() == 1) {
      std::ostringstream dat;
      for (std::size_t i = 0; i < lx.size(); ++i) {
        dat << i;
        for (const auto& arm : arms) dat << " " << num(cell(pa, lx[i], "", arm));
        dat << "\n";
      }
      const std::string base = "line_" + metric;
      io::write_file_atomic((pd / (base + ".dat")).string(), dat.str(), io::Writers::Shared);
      std::string xt;
      for (std::size_t i = 0; i < lx.size(); ++i) xt += (i ? ", " : "") + gp_quote(lx[i]) + " " + std::to_string(i);
      const std::string df = gp_quote((pd / (base + ".dat")).string());
      gp << "set output " << gp_quote((pd / (base + ".png")).string()) << "\nreset\nset grid\n";
      gp << "set xtics (" << xt << ")\nset xlabel " << gp_quote(kx) << "\nset ylabel " << gp_quote(metric) << "\n";
      gp << "plot ";
      for (std::size_t a = 0; a < arms.size(); ++a)
        gp << (a ? ", " : "") << df << " u 1:" << 2 + a << " w lp lw 2 t "
           << gp_quote(m.compare ? (arms[a] == "on" ? "ABS on" : "ABS off") : metric);
      gp << "\n";
      files.push_back(base + ".png");
    }
    if (!m.vary_keys.empty()) {
      // Histogram of the Monte Carlo samples, one bar set per arm, common bins.
      const double lo = pa.lo;
      const std::size_t n = pa.n;
      const auto [bins, w] = hist_bins[metric];
      const auto& count = hist[metric];
      std::ostringstream dat;
      for (std::size_t b = 0; b < bins; ++b) {
        dat << shortest(lo + (static_cast<double>(b) + 0.5) * w);
        for (std::size_t a = 0; a < arms.size(); ++a) dat << " " << count[a][b];
        dat << "\n";
      }
      const std::string base = "hist_" + metric;
      io::write_file_atomic((pd / (base + ".dat")).string(), dat.str(), io::Writers::Shared);
      const std::string df = gp_quote((pd / (base + ".dat")).string());
      gp << "set output " << gp_quote((pd / (base + ".png")).string()) << "\nreset\nset grid\nset style fill transparent solid 0.5\n";
      gp << "set xlabel " << gp_quote(metric) << "\nset ylabel 'runs'\nset boxwidth " << shortest(w) << "\n";
      gp << "set title " << gp_quote(metric + ": " + std::to_string(n / arms.size()) + " samples over " + [&] {
        std::string s;
        for (const auto& k : m.vary_keys) s += (s.empty() ? "" : ", ") + k;
        return s;
      }()) << "\nplot ";
      for (std::size_t a = 0; a < arms.size(); ++a)
        gp << (a ? ", " : "") << df << " u 1:" << 2 + a << " w boxes t "
           << gp_quote(m.compare ? (arms[a] == "on" ? "ABS on" : "ABS off") : metric);
      gp << "\n";
      files.push_back(base + ".png");
    }
  }
  gp << "unset output\n";
  if (files.empty()) return files;
  report::run_gnuplot(pd.string(), "sweep.gp", gp.str(), io::Writers::Shared);
  return files;
}

}  // namespace tl::sweep
