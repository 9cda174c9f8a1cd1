#include "tractionlab/scenario/schedule.hpp"

#include <algorithm>

namespace tl {

double Schedule::operator()(double x) const {
  if (points.empty()) return 0.0;
  if (x <= points.front().first) return points.front().second;
  if (x >= points.back().first) return points.back().second;
  // First breakpoint strictly after x; x lies in [it-1, it).
  auto it = std::upper_bound(points.begin(), points.end(), x,
                             [](double v, const std::pair<double, double>& p) { return v < p.first; });
  const auto& a = *(it - 1);
  if (kind == Kind::Constant) return a.second;
  const auto& b = *it;
  return a.second + (b.second - a.second) * (x - a.first) / (b.first - a.first);
}

double Schedule::operator()(double x, std::size_t& cursor) const {
  // The last call's segment [x_i, x_{i+1}) first (x_0 itself is the hold before the first
  // breakpoint, as below): the value of the plain call, whose search ends in that segment.
  const std::size_t i0 = cursor;
  if (i0 + 1 < points.size() && points[i0].first <= x && x < points[i0 + 1].first && (i0 > 0 || points[0].first < x)) {
    const auto& a = points[i0];
    if (kind == Kind::Constant) return a.second;
    const auto& b = points[i0 + 1];
    return a.second + (b.second - a.second) * (x - a.first) / (b.first - a.first);
  }
  if (points.empty()) return 0.0;
  if (x <= points.front().first) return points.front().second;
  if (x >= points.back().first) return points.back().second;
  // x lies in [i, i+1): the segment the plain call finds (the first breakpoint strictly
  // after x is i+1).
  auto it = std::upper_bound(points.begin(), points.end(), x,
                             [](double v, const std::pair<double, double>& p) { return v < p.first; });
  const std::size_t i = static_cast<std::size_t>(it - points.begin()) - 1;
  cursor = i;
  const auto& a = points[i];
  if (kind == Kind::Constant) return a.second;
  const auto& b = points[i + 1];
  return a.second + (b.second - a.second) * (x - a.first) / (b.first - a.first);
}

}  // namespace tl
