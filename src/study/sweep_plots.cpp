#include "tractionlab/study/sweep_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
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

// Sorted distinct values of a column, numerically when all are numbers.
std::vector<std::string> levels(const std::vector<MergedRow>& rows, const std::string& col) {
  std::vector<std::string> v;
  for (const auto& r : rows) {
    const std::string x = value_of(r, col);
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  }
  bool numeric = std::all_of(v.begin(), v.end(), [](const std::string& s) { return to_number(s).has_value(); });
  if (numeric) std::sort(v.begin(), v.end(), [](const std::string& a, const std::string& b) { return *to_number(a) < *to_number(b); });
  return v;
}

}  // namespace

std::vector<std::string> write_sweep_plots(const Manifest& m, const std::vector<MergedRow>& rows,
                                           const std::string& plots_dir, const std::vector<std::string>& metrics) {
  const fs::path pd(plots_dir);
  fs::create_directories(pd);
  const std::vector<std::string> arms = m.compare ? std::vector<std::string>{"on", "off"} : std::vector<std::string>{""};
  auto arm_ok = [&](const MergedRow& r, const std::string& arm) { return arm.empty() || value_of(r, "arm") == arm; };
  auto metric_of = [](const MergedRow& r, const std::string& name) -> std::optional<double> {
    auto it = r.metrics.find(name);
    return it == r.metrics.end() ? std::nullopt : to_number(it->second);
  };
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1200,480 font 'DejaVu Sans,10'\nset datafile missing 'NaN'\n";
  std::vector<std::string> files;
  auto num = [](std::optional<double> v) { return v ? shortest(*v) : std::string("NaN"); };

  for (const auto& metric : metrics) {
    if (std::none_of(rows.begin(), rows.end(), [&](const MergedRow& r) { return metric_of(r, metric).has_value(); }))
      continue;  // null everywhere (say, no run stopped): nothing to draw
    // Mean of the metric over the rows matching pred.
    auto mean = [&](auto pred) -> std::optional<double> {
      double s = 0;
      int n = 0;
      for (const auto& r : rows)
        if (pred(r))
          if (auto v = metric_of(r, metric)) s += *v, ++n;
      if (!n) return std::nullopt;
      return s / n;
    };
    if (m.grid_keys.size() >= 2) {
      const std::string kx = m.grid_keys[0], ky = m.grid_keys[1];
      const auto lx = levels(rows, kx), ly = levels(rows, ky);
      std::ostringstream dat;
      double lo = INFINITY, hi = -INFINITY, dmax = 0.0;
      for (std::size_t j = 0; j < ly.size(); ++j) {
        for (std::size_t i = 0; i < lx.size(); ++i) {
          dat << i << " " << j;
          std::vector<std::optional<double>> vals;
          for (const auto& arm : arms) {
            vals.push_back(mean([&](const MergedRow& r) { return arm_ok(r, arm) && value_of(r, kx) == lx[i] && value_of(r, ky) == ly[j]; }));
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
      const std::string kx = m.grid_keys[0];
      const auto lx = levels(rows, kx);
      std::ostringstream dat;
      for (std::size_t i = 0; i < lx.size(); ++i) {
        dat << i;
        for (const auto& arm : arms) dat << " " << num(mean([&](const MergedRow& r) { return arm_ok(r, arm) && value_of(r, kx) == lx[i]; }));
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
      double lo = INFINITY, hi = -INFINITY;
      std::size_t n = 0;
      for (const auto& r : rows)
        if (auto v = metric_of(r, metric)) lo = std::min(lo, *v), hi = std::max(hi, *v), ++n;
      const std::size_t bins = std::clamp<std::size_t>(static_cast<std::size_t>(2.0 * std::sqrt(static_cast<double>(n / arms.size()))), 8, 40);
      const double w = hi > lo ? (hi - lo) / static_cast<double>(bins) : 1.0;
      std::vector<std::vector<long>> count(arms.size(), std::vector<long>(bins, 0));
      for (const auto& r : rows)
        for (std::size_t a = 0; a < arms.size(); ++a)
          if (arm_ok(r, arms[a]))
            if (auto v = metric_of(r, metric))
              ++count[a][std::min(bins - 1, static_cast<std::size_t>((*v - lo) / w))];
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
