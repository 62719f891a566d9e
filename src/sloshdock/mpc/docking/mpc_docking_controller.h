// The MPC-only docking controller, the baseline every RL method is compared against: the MPC
// plan's force (re-planned from the measured state), the LQR attitude tracker, and the tanker's
// thruster PWM (inside StepTanker).
#pragma once

#include "sloshdock/dynamics/docking/docking_controller.h"
#include "sloshdock/dynamics/docking/docking_monitor.h"
#include "sloshdock/mpc/attitude/attitude_tracker.h"
#include "sloshdock/mpc/docking/mpc_planner.h"

namespace sloshdock::mpc {

class MpcDockingController : public dynamics::DockingController {
 public:
  MpcDockingController(const MpcSpec& mpc, const AttitudeTrackerSpec& attitude,
                       const dynamics::DockingScenarioSpec& scenario,
                       const dynamics::TankerModel& model);

  void Reset(const dynamics::TankerState& initial) override;
  dynamics::TankerWrench Act(const dynamics::TankerState& state) override;

  const MpcPlanner& planner() const { return *planner_; }
  const AttitudeTracker& attitude_tracker() const { return attitude_; }

  // The planner's state (the tracker has none), for bit-identical resume.
  void Save(StateWriter* out) const { planner_->Save(out); }
  void Load(StateReader* in) { planner_->Load(in); }

 private:
  MpcSpec mpc_spec_;
  dynamics::DockingScenarioSpec scenario_;
  const dynamics::TankerModel& model_;
  AttitudeTracker attitude_;
  std::unique_ptr<MpcPlanner> planner_;
};

}  // namespace sloshdock::mpc
