// Time (or distance) schedules given as breakpoints in a scenario file.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace tl {

/// A function of one variable through breakpoints (x_i, y_i), x strictly increasing.
/// Before the first breakpoint it holds y_0, after the last it holds y_n.
struct Schedule {
  enum class Kind {
    Linear,    ///< linear between breakpoints (driver torques)
    Constant,  ///< piecewise constant: y_i from x_i until x_{i+1} (road friction)
  };
  Kind kind = Kind::Linear;
  std::vector<std::pair<double, double>> points;  ///< (x, y); a single point is a constant

  static Schedule constant(double y) { return Schedule{Kind::Constant, {{0.0, y}}}; }
  double operator()(double x) const;
  /// The same value, bit for bit, with a caller's cursor: the index of the segment the last
  /// call fell in, tried first (a time schedule read every step stays in one segment for
  /// many steps); a miss searches as the plain call does and moves the cursor there.
  double operator()(double x, std::size_t& cursor) const;
  bool is_constant() const { return points.size() <= 1; }
};

}  // namespace tl
