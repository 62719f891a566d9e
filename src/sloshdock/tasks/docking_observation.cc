// The docking agents' observation (layout in docking_agent_maps.h).
#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/tasks/docking_action_map.h"
#include "sloshdock/tasks/docking_agent_maps.h"

namespace sloshdock::tasks {

namespace {
constexpr int kBaseObservation = 25;   // up to and including the slosh loads
constexpr int kPendulumObservation = 6;
constexpr int kMpcObservation = 21;
}  // namespace

int DockingObservationDim(const DockingTaskSpec& spec) {
  return kBaseObservation + (spec.observe_pendulum ? kPendulumObservation : 0) +
         (spec.kind != DockingTaskKind::kStandalone ? kMpcObservation : 0);
}

void DockingAgentMaps::WriteObservation(const DockingEpisode& episode,
                                        Eigen::Ref<Eigen::VectorXd> o) const {
  SLOSHDOCK_ASSERT(o.size() == DockingObservationDim(spec_), "docking observation size");
  const dynamics::TankerModel& model = *model_;
  const dynamics::TankerState& measured = episode.measured();
  const dynamics::TankerStepOutput& step_output = episode.last_step_output();
  const Eigen::Quaterniond q_dock = dynamics::DockingAttitude();
  const Eigen::Matrix3d c_rsw_body = measured.q_rsw_body.toRotationMatrix();
  const Eigen::Vector3d theta = mpc::AttitudeErrorVector(q_dock, measured.q_rsw_body);
  int i = 0;
  o.segment<3>(i) = measured.r_rsw - dynamics::DockedPosition(scenario_);
  i += 3;
  o.segment<3>(i) = measured.v_rsw;
  i += 3;
  o.segment<3>(i) = theta;
  i += 3;
  o.segment<3>(i) = dynamics::BodyRateRelativeToRsw(c_rsw_body, measured.w_body, model.orbit.mean_motion);
  i += 3;
  o[i++] = fill_;
  o.segment<6>(i) = previous_action_;
  i += 6;
  if (spec_.observe_slosh_loads) {
    o.segment<3>(i) = step_output.slosh_mean.force_body;
    o.segment<3>(i + 3) = step_output.slosh_mean.torque_body;
  } else {
    o.segment<6>(i).setZero();
  }
  i += 6;
  if (spec_.observe_pendulum) {
    o.segment<3>(i) = episode.state().pendulum_direction_body;
    o.segment<3>(i + 3) = dynamics::PendulumRelativeRate(episode.state());
    i += kPendulumObservation;
  }
  if (controller_) {
    mpc::Vector6 s_hat, s_hat_dot;
    controller_->planner().Reference(measured.time, &s_hat, &s_hat_dot);
    mpc::AttitudeReferenceSample attitude;
    attitude_reference_.Evaluate(measured.time, &attitude);
    o.segment<3>(i) = measured.r_rsw - s_hat.head<3>();
    o.segment<3>(i + 3) = measured.v_rsw - s_hat.tail<3>();
    o.segment<3>(i + 6) = theta - attitude.theta;
    o.segment<3>(i + 9) = c_rsw_body.transpose() * s_hat_dot.tail<3>();
    o.segment<3>(i + 12) = attitude.theta;
    const Eigen::Matrix<double, 6, 1> mpc_normalised = mpc_wrench_.cwiseQuotient(model.thrusters.wrench_limit);
    o.segment<6>(i + 15) = spec_.wrench_exponent == 1.0
                               ? mpc_normalised
                               : ShapedActionForWrench(spec_.wrench_exponent, mpc_normalised);
    i += kMpcObservation;
  }
  SLOSHDOCK_ASSERT(i == o.size(), "docking observation layout");
}

}  // namespace sloshdock::tasks
