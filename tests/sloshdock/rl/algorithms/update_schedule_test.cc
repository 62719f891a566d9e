// The gradient-step schedule of SAC (update_schedule.h): an integer rate gives exactly that
// many steps per environment step (the schedule before fractional rates existed), a fraction
// spreads its steps evenly, and any split of the step counter into vector steps makes the same
// total, which is what makes a resumed or multi-copy run agree with the count floor(u * steps).
#include "sloshdock/rl/algorithms/update_schedule.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace sloshdock::rl {
namespace {

TEST(UpdateSchedule, AnIntegerRateMakesThatManyStepsPerEnvironmentStep) {
  EXPECT_EQ(UpdatesDue(1.0, 0, 1), 1);
  EXPECT_EQ(UpdatesDue(1.0, 996, 1000), 4);
  EXPECT_EQ(UpdatesDue(3.0, 10, 14), 12);
  EXPECT_EQ(UpdatesDue(1.0, 299999, 300000), 1);
}

TEST(UpdateSchedule, AQuarterRateMakesOneStepEveryFourEnvironmentSteps) {
  std::vector<std::int64_t> due;
  for (std::int64_t steps = 1; steps <= 12; ++steps) due.push_back(UpdatesDue(0.25, steps - 1, steps));
  EXPECT_EQ(due, (std::vector<std::int64_t>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  // Four copies per vector step: one gradient step per vector step.
  for (std::int64_t steps = 4; steps <= 400; steps += 4) {
    EXPECT_EQ(UpdatesDue(0.25, steps - 4, steps), 1) << steps;
  }
}

TEST(UpdateSchedule, EverySplitOfTheCounterMakesTheSameTotal) {
  for (const double rate : {0.25, 1.0 / 3.0, 0.7, 1.0, 2.0}) {
    for (const int stride : {1, 3, 4, 7}) {
      std::int64_t total = 0;
      std::int64_t steps = 0;
      while (steps < 2100) {
        total += UpdatesDue(rate, steps, steps + stride);
        steps += stride;
      }
      EXPECT_EQ(total, UpdatesDue(rate, 0, steps)) << rate << " stride " << stride;
      EXPECT_NEAR(static_cast<double>(total), rate * steps, 1.0) << rate << " stride " << stride;
    }
  }
}

}  // namespace
}  // namespace sloshdock::rl
