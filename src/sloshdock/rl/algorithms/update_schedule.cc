#include "sloshdock/rl/algorithms/update_schedule.h"

#include <cmath>

namespace sloshdock::rl {

std::int64_t UpdatesDue(double updates_per_step, std::int64_t previous_steps, std::int64_t steps) {
  const auto owed = [updates_per_step](std::int64_t n) {
    return static_cast<std::int64_t>(std::floor(updates_per_step * static_cast<double>(n)));
  };
  return owed(steps) - owed(previous_steps);
}

}  // namespace sloshdock::rl
