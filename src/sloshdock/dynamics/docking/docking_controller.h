// A docking state-feedback controller: the commanded body wrench for the state it is given at
// the start of each control step. A docking episode (tasks/docking_episode.h) gives it the
// measured state, the truth seen through the episode's navigation errors.
#pragma once

#include "sloshdock/dynamics/tanker/tanker_state.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"

namespace sloshdock::dynamics {

class DockingController {
 public:
  virtual ~DockingController() = default;
  // Called once before the first step, with the (measured) start.
  virtual void Reset(const TankerState& initial) = 0;
  // The commanded wrench [N; N m about the dry CoM] for the coming control step.
  virtual TankerWrench Act(const TankerState& state) = 0;
};

}  // namespace sloshdock::dynamics
