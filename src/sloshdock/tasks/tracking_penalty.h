// The penalty of one tracking error component of eq. 16 (docking_reward.h, planar_lab_reward.h),
// after the error was divided by its group's scale: quadratic as in the paper up to one scale
// unit, linear beyond (a Huber function, continuous with its slope), so that a far-off state
// (a tumbling start, a push) costs in proportion to its error rather than its square.
#pragma once

#include <cmath>

namespace sloshdock::tasks {

// e^2 for |e| <= 1, 2 |e| - 1 beyond.
inline double TrackingPenalty(double scaled_error) {
  const double e = std::fabs(scaled_error);
  return e <= 1.0 ? e * e : 2.0 * e - 1.0;
}

}  // namespace sloshdock::tasks
