// The road surface: a plane (flat, or with a grade along x), friction mu as a
// function of time and of the position on the road.
#pragma once

#include <cmath>
#include <vector>

#include "tractionlab/scenario/schedule.hpp"

namespace tl {

/// A friction area on the road; later areas win over earlier ones.
struct FrictionArea {
  enum class Kind {
    Rectangle,     ///< x in [x0, x1), y in [y0, y1): mu
    Split,         ///< x in [x0, x1): mu_left for y > y_split, mu_right for y <= y_split
    Checkerboard,  ///< x in [x0, x1), y in [y0, y1): squares of `size`, mu and mu_b alternating
  };
  Kind kind = Kind::Rectangle;
  double x0 = -1e300, x1 = 1e300;  ///< m
  double y0 = -1e300, y1 = 1e300;  ///< m (left positive)
  double mu = 1.0;                 ///< 1 (Split: left side)
  double mu_b = 1.0;               ///< 1 (Split: right side; Checkerboard: the other squares)
  double y_split = 0.0;            ///< m
  double size = 5.0;               ///< m
};

struct Road {
  Schedule mu_time = Schedule::constant(1.0);  ///< mu(t), piecewise constant in time, 1
  bool has_zones = false;
  Schedule mu_zones;                           ///< mu(x) along the road, piecewise constant, 1 (overrides mu_time)
  std::vector<FrictionArea> areas;             ///< override both where they apply, the last one first
  double grade = 0.0;                          ///< rise per metre along +x (0.1 = 10 % uphill), 1

  /// Friction under a contact point at (x, y) (m) at time t (s).
  double mu(double t, double x, double y = 0.0) const {
    for (auto it = areas.rbegin(); it != areas.rend(); ++it) {
      const FrictionArea& a = *it;
      if (x < a.x0 || x >= a.x1) continue;
      switch (a.kind) {
        case FrictionArea::Kind::Rectangle:
          if (y >= a.y0 && y < a.y1) return a.mu;
          break;
        case FrictionArea::Kind::Split:
          return y > a.y_split ? a.mu : a.mu_b;
        case FrictionArea::Kind::Checkerboard:
          if (y >= a.y0 && y < a.y1) {
            // The parity of the cell's index, in floating point: no integer conversion
            // that a tiny size or a far point could overflow (the loader also bounds
            // the cells along a side to 1e9).
            const double cells = std::floor((x - a.x0) / a.size) + std::floor((y - a.y0) / a.size);
            return std::fmod(cells, 2.0) == 0.0 ? a.mu : a.mu_b;
          }
          break;
      }
    }
    return has_zones ? mu_zones(x) : mu_time(t);
  }
  /// The same value, bit for bit, with a caller's cursor into the schedule it reads
  /// (Schedule's cursor call; the areas, where there are any, as above).
  double mu(double t, double x, double y, std::size_t& cursor) const {
    if (!areas.empty()) return mu(t, x, y);
    return has_zones ? mu_zones(x, cursor) : mu_time(t, cursor);
  }
};

}  // namespace tl
