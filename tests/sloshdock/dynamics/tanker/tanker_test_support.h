// Helpers shared by the tanker physics tests: a spec for a given fill and a loop that runs
// the model under a constant command.
#pragma once

#include <functional>

#include "sloshdock/dynamics/tanker/tanker_step.h"

namespace sloshdock::dynamics::testing {

// Default tanker at `fill`, ideal actuation, orbital terms off unless `orbit` says otherwise.
inline TankerSpec TestTankerSpec(double fill, OrbitModelKind orbit = OrbitModelKind::kInertial) {
  TankerSpec spec;
  spec.slosh.fill = fill;
  spec.orbit.model = orbit;
  spec.actuation = ActuationKind::kIdeal;
  return spec;
}

// Runs `steps` control steps under a constant commanded wrench, calling `observe` after each.
inline void RunConstantCommand(const TankerModel& model, const TankerWrench& command, int steps,
                               TankerState* state,
                               const std::function<void(const TankerState&,
                                                        const TankerStepOutput&)>& observe) {
  TankerStepOutput out;
  for (int k = 0; k < steps; ++k) {
    StepTanker(model, command, state, &out);
    if (observe) observe(*state, out);
  }
}

}  // namespace sloshdock::dynamics::testing
