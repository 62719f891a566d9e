#include "sloshdock/mpc/docking/mpc_docking_controller.h"

namespace sloshdock::mpc {

MpcDockingController::MpcDockingController(const MpcSpec& mpc, const AttitudeTrackerSpec& attitude,
                                           const dynamics::DockingScenarioSpec& scenario,
                                           const dynamics::TankerModel& model)
    : mpc_spec_(mpc), scenario_(scenario), model_(model), attitude_(attitude, model) {
  Reset(dynamics::TankerState());
}

void MpcDockingController::Reset(const dynamics::TankerState&) {
  planner_ = std::make_unique<MpcPlanner>(mpc_spec_, scenario_, model_.total_mass,
                                          model_.orbit.mean_motion);
}

dynamics::TankerWrench MpcDockingController::Act(const dynamics::TankerState& state) {
  // Re-plan from the measured dry-CoM state when due.
  Vector6 s;
  s << state.r_rsw, state.v_rsw;
  if (planner_->ReplanDue(state.time, s)) planner_->Plan(state.time, s);
  // The planned force in body axes, and the torque that tracks the docking attitude.
  const Eigen::Vector3d force_body = state.q_rsw_body.conjugate() * planner_->Force(state.time);
  dynamics::TankerWrench wrench;
  wrench.head<3>() = force_body;
  wrench.tail<3>() = attitude_.Torque(state, dynamics::DockingAttitude(), force_body);
  return wrench;
}

}  // namespace sloshdock::mpc
