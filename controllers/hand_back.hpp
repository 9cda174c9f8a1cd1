// What the baseline laws (rule_based, bang_bang) share for `latch_hand_back`: once v* falls
// below min_speed during one brake application the law stays off until the driver's demand is
// released (a stale wheel reading above min_speed would otherwise re-engage it).
#pragma once

namespace tl::ctrl {

/// Updates the latch `handed_back` for this tick and returns it: cleared when the demand is
/// released (demand <= min_demand), set when a law that was regulating on the last tick
/// (`was_active`) sees v* below min_speed.
inline bool handed_back_now(bool& handed_back, bool was_active, double demand, double min_demand, double vstar,
                            double min_speed) {
  if (demand <= min_demand) handed_back = false;
  else if (vstar < min_speed && was_active) handed_back = true;
  return handed_back;
}

}  // namespace tl::ctrl
