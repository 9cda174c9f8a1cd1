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
  if (points.empty()) return 0.0;
  if (x <= points.front().first) return points.front().second;
  if (x >= points.back().first) return points.back().second;
  // x lies in [i, i+1): the segment the plain call finds (the first breakpoint strictly
  // after x is i+1), found here by the cursor when x is still in the last call's segment.
  std::size_t i = cursor;
  if (!(i + 1 < points.size() && points[i].first <= x && x < points[i + 1].first)) {
    auto it = std::upper_bound(points.begin(), points.end(), x,
                               [](double v, const std::pair<double, double>& p) { return v < p.first; });
    i = static_cast<std::size_t>(it - points.begin()) - 1;
    cursor = i;
  }
  const auto& a = points[i];
  if (kind == Kind::Constant) return a.second;
  const auto& b = points[i + 1];
  return a.second + (b.second - a.second) * (x - a.first) / (b.first - a.first);
}

}  // namespace tl
