#include "sloshdock/tasks/docking_agent_maps.h"

#include <cmath>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/tasks/docking_action_map.h"

namespace sloshdock::tasks {

namespace {
bool UsesMpc(DockingTaskKind kind) { return kind != DockingTaskKind::kStandalone; }
}  // namespace

int DockingActionDim(const DockingTaskSpec& spec) {
  return spec.action_mode == DockingActionMode::kVelocity ? 3 : 6;
}

DockingAgentMaps::DockingAgentMaps(const DockingTaskSpec& spec,
                                   const dynamics::DockingScenarioSpec& scenario,
                                   const DockingEpisode& episode)
    : spec_(spec),
      scenario_(scenario),
      model_(&episode.model()),
      fill_(episode.model().spec.slosh.fill),
      attitude_reference_(spec.attitude) {
  if (spec_.action_mode == DockingActionMode::kVelocity) {
    velocity_loop_ = std::make_unique<VelocityCommandLoop>(spec_.velocity, spec_.attitude, *model_);
  }
  if (UsesMpc(spec_.kind)) {
    controller_ = std::make_unique<mpc::MpcDockingController>(spec_.mpc, spec_.attitude, scenario_, *model_);
  }
}

void DockingAgentMaps::Begin(const DockingEpisode& episode) {
  SLOSHDOCK_ASSERT(&episode.model() == model_, "docking agent maps of another episode");
  if (controller_) controller_->Reset(episode.measured());
  attitude_reference_ = mpc::AttitudeReference(spec_.attitude);
  previous_action_.setZero();
  PrepareReference(episode);
}

void DockingAgentMaps::PrepareReference(const DockingEpisode& episode) {
  planner_iterations_ = 0;
  if (!controller_) return;
  const dynamics::TankerState& measured = episode.measured();
  mpc::Vector6 s;
  s << measured.r_rsw, measured.v_rsw;
  const bool replan = controller_->planner().ReplanDue(measured.time, s);
  const long iterations_before = controller_->planner().stats().total_iterations;
  mpc_wrench_ = controller_->Act(measured);
  planner_iterations_ = static_cast<int>(controller_->planner().stats().total_iterations - iterations_before);
  if (replan) {
    const Eigen::Quaterniond q_dock = dynamics::DockingAttitude();
    const Eigen::Vector3d theta = mpc::AttitudeErrorVector(q_dock, measured.q_rsw_body);
    const Eigen::Vector3d w_rel = dynamics::BodyRateRelativeToRsw(
        measured.q_rsw_body.toRotationMatrix(), measured.w_body, model_->orbit.mean_motion);
    attitude_reference_.Plan(measured.time, theta, w_rel);
  }
}

DockingCommand DockingAgentMaps::Command(const Eigen::Ref<const Eigen::VectorXd>& action,
                                         const DockingEpisode& episode) const {
  SLOSHDOCK_ASSERT(action.size() == DockingActionDim(spec_), "docking action size");
  for (int i = 0; i < action.size(); ++i) {
    if (std::isnan(action[i])) {
      throw InputError("action[" + std::to_string(i) + "] of task '" + TaskName(spec_.kind) + "' is NaN");
    }
  }
  const dynamics::TankerModel& model = *model_;
  const dynamics::TankerState& measured = episode.measured();
  DockingCommand c;
  Eigen::Matrix<double, 6, 1>& a = c.action;
  a.head(action.size()) = action.cwiseMax(-1.0).cwiseMin(1.0);
  const dynamics::TankerWrench& limits = model.thrusters.wrench_limit;
  // Velocity action: the inner loop's wrench. Residual: the MPC-only wrench plus the bounded
  // correction. Either is penalised as applied (it pays for every newton).
  const bool action_is_wrench = !velocity_loop_ && spec_.kind != DockingTaskKind::kResidual;
  if (velocity_loop_) {
    c.wrench = velocity_loop_->Wrench(
        measured, ShieldedVelocity(spec_.velocity, scenario_, measured.r_rsw, CommandedVelocity(spec_.velocity, a.head<3>())));
  } else if (spec_.kind == DockingTaskKind::kResidual) {
    // The taper by the port distance as navigated (the truth's without navigation errors).
    const double port_distance =
        episode.navigated()
            ? dynamics::ComputeDockingErrors(scenario_, measured, model.orbit.mean_motion).position
            : episode.monitor().last_errors().position;
    c.wrench = mpc_wrench_ + ResidualBound(spec_, port_distance) *
                                 dynamics::TankerWrenchFromAction(model, ResidualDeadband(spec_, a));
  } else {
    c.wrench = dynamics::TankerWrenchFromAction(
        model, spec_.wrench_exponent == 1.0 ? a : WrenchFromShapedAction(spec_.wrench_exponent, a));
  }
  c.normalised = action_is_wrench && spec_.wrench_exponent == 1.0
                     ? a
                     : Eigen::Matrix<double, 6, 1>(c.wrench.cwiseQuotient(limits).cwiseMax(-1.0).cwiseMin(1.0));
  return c;
}

void DockingAgentMaps::Advance(const DockingCommand& command, const DockingEpisode& episode) {
  previous_action_ = command.action;
  if (episode.running()) {
    PrepareReference(episode);
  } else {
    planner_iterations_ = 0;
  }
}

void DockingAgentMaps::SaveActions(StateWriter* out) const {
  out->Matrix(previous_action_);
  out->Matrix(mpc_wrench_);
  out->Value(planner_iterations_);
}

void DockingAgentMaps::LoadActions(StateReader* in) {
  in->Matrix("previous action", &previous_action_);
  in->Matrix("mpc wrench", &mpc_wrench_);
  planner_iterations_ = in->Value<int>("planner iterations");
}

void DockingAgentMaps::SaveGuidance(StateWriter* out) const {
  attitude_reference_.Save(out);
  out->Value(controller_ != nullptr);
  if (controller_) controller_->Save(out);
}

void DockingAgentMaps::LoadGuidance(StateReader* in) {
  attitude_reference_.Load(in);
  const bool has_controller = in->Value<bool>("controller flag");
  if (has_controller != (controller_ != nullptr)) in->Fail("controller presence differs");
  if (controller_) controller_->Load(in);
}

}  // namespace sloshdock::tasks
