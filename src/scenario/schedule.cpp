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

}  // namespace tl
