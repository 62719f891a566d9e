// A docking controller behind navigation errors (tanker_faults.h): it is given the measured
// state, the truth plus the episode's noise and bias, instead of the truth itself.
#pragma once

#include "sloshdock/dynamics/docking/docking_episode.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"

namespace sloshdock::dynamics {

class NavigatedController : public DockingController {
 public:
  // `inner` must outlive this; `navigation` is the episode's (NavigationErrors(spec, seed)).
  NavigatedController(DockingController* inner, const NavigationErrors& navigation)
      : inner_(inner), navigation_(navigation) {}
  void Reset(const TankerState& initial) override {
    measured_ = navigation_.Measure(initial);
    inner_->Reset(measured_);
    first_ = true;
  }
  TankerWrench Act(const TankerState& state) override {
    // The first step sees the measurement Reset drew (one draw per control step).
    if (!first_) measured_ = navigation_.Measure(state);
    first_ = false;
    return inner_->Act(measured_);
  }

 private:
  DockingController* inner_;
  NavigationErrors navigation_;
  TankerState measured_;
  bool first_ = true;
};

}  // namespace sloshdock::dynamics
