// What stands between a docking agent and the episode it flies: the observation it is given and
// the wrench its action commands, with the state they carry from step to step (the MPC
// guidance of docking_mpc and docking_residual, the attitude reference, the velocity loop of
// the velocity action, the previous action). The learning tasks (docking_task.h) and a trained
// policy flown in evaluation (eval/policy_controller.h) use this one piece of code, so that a
// policy sees in evaluation exactly what it saw in training.
//
// Observation (all in SI units; the RL layer normalises it by running mean and std), of the
// measured state unless said otherwise:
//   [0, 3)   dry-CoM position error to the docked position [m, RSW]
//   [3, 6)   velocity relative to RSW [m/s, RSW] (the docking state is at rest up to the
//            small closing speed)
//   [6, 9)   attitude error: rotation vector of q_e = q_dock^-1 (x) q [rad, body]
//   [9, 12)  body rate relative to RSW [rad/s, body]
//   12       fill fraction [-]
//   [13, 19) previous action [-] (action_mode velocity: the 3 actions, then 3 zeros)
//   [19, 25) slosh force and torque of the last step [N, N m, body] (observe_slosh_loads; what
//            a tanker can estimate from its accelerometers and its commanded thrust)
//   then     the pendulum's true direction and relative rate [-, rad/s, body] (observe_pendulum,
//            off by default: a real tanker cannot measure them)
//   then, for docking_mpc and docking_residual:
//            tracking error to the reference: r - r_hat, v - v_hat [m, m/s, RSW] (6), and
//            theta - theta_hat [rad, body] (3); feed-forward: the reference's acceleration
//            [m/s^2, body] (3), its attitude theta_hat [rad, body] (3), and the MPC-only
//            controller's wrench for this step, normalised [-] (6); for docking_mpc as the
//            action that commands it (ShapedActionForWrench, the same for wrench_exponent 1).
#pragma once

#include <memory>

#include "sloshdock/common/state_archive.h"
#include "sloshdock/mpc/attitude/attitude_reference.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"
#include "sloshdock/tasks/docking_episode.h"
#include "sloshdock/tasks/docking_task_spec.h"
#include "sloshdock/tasks/velocity_command_loop.h"

namespace sloshdock::tasks {

// The observation's length for a task spec.
int DockingObservationDim(const DockingTaskSpec& spec);
// The action's length: 3 for the velocity action, else 6.
int DockingActionDim(const DockingTaskSpec& spec);

// The wrench an action commands.
struct DockingCommand {
  dynamics::TankerWrench wrench = dynamics::TankerWrench::Zero();
  // The applied wrench normalised by the axis limits (what the control penalty is charged on).
  Eigen::Matrix<double, 6, 1> normalised = Eigen::Matrix<double, 6, 1>::Zero();
  // The action clipped to [-1, 1] (zero-padded to 6): the next observation's previous action.
  Eigen::Matrix<double, 6, 1> action = Eigen::Matrix<double, 6, 1>::Zero();
};

class DockingAgentMaps {
 public:
  // For the task `spec` on `scenario` (with the mode's time limit) flying `episode` (which must
  // outlive this: the guidance plans on its nominal model).
  DockingAgentMaps(const DockingTaskSpec& spec, const dynamics::DockingScenarioSpec& scenario,
                   const DockingEpisode& episode);

  // A new episode on the same vehicle (after episode.Reset): fresh guidance and attitude
  // reference, no previous action, the first reference prepared.
  void Begin(const DockingEpisode& episode);
  // The wrench of `action` (InputError for a NaN entry, naming the task) for the coming step.
  DockingCommand Command(const Eigen::Ref<const Eigen::VectorXd>& action,
                         const DockingEpisode& episode) const;
  // After the step that `command` flew: keeps its action and, while the episode runs,
  // re-plans when due and caches the MPC-only wrench for the next step.
  void Advance(const DockingCommand& command, const DockingEpisode& episode);
  // The observation of the episode's current (measured) state.
  void WriteObservation(const DockingEpisode& episode, Eigen::Ref<Eigen::VectorXd> observation) const;

  // The MPC guidance (docking_mpc, docking_residual; null for docking) and the attitude
  // reference it plans with.
  const mpc::MpcDockingController* guidance() const { return controller_.get(); }
  const mpc::AttitudeReference& attitude_reference() const { return attitude_reference_; }
  // The QP iterations of the last re-plan check (0 at an episode's end and for docking).
  int planner_iterations() const { return planner_iterations_; }

  // The state they carry, in two parts (Task::SaveState writes them among its own): the
  // previous action, the cached MPC wrench and the planner iterations; the attitude reference
  // and the guidance.
  void SaveActions(StateWriter* out) const;
  void LoadActions(StateReader* in);
  void SaveGuidance(StateWriter* out) const;
  void LoadGuidance(StateReader* in);

 private:
  void PrepareReference(const DockingEpisode& episode);

  DockingTaskSpec spec_;
  dynamics::DockingScenarioSpec scenario_;
  const dynamics::TankerModel* model_;  // the episode's nominal vehicle
  double fill_ = 0.0;
  std::unique_ptr<mpc::MpcDockingController> controller_;
  std::unique_ptr<VelocityCommandLoop> velocity_loop_;  // action_mode velocity
  mpc::AttitudeReference attitude_reference_;
  Eigen::Matrix<double, 6, 1> previous_action_ = Eigen::Matrix<double, 6, 1>::Zero();
  dynamics::TankerWrench mpc_wrench_ = dynamics::TankerWrench::Zero();  // for the coming step
  int planner_iterations_ = 0;
};

}  // namespace sloshdock::tasks
