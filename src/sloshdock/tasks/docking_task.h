// The 6-DOF docking tasks of the paper (sections IV.C and V), behind the Task interface:
//
//   docking           standalone RL: the agent commands a velocity that a fixed inner loop
//                     tracks (task.action_mode velocity, the default; velocity_command_loop.h)
//                     or the normalised body wrench through the thruster PWM (wrench, the
//                     paper's action); reward eq. 15 (Table IV weights).
//   docking_mpc       RL-MPC: the same vehicle, with the MPC planner re-planned from the
//                     current state every mpc.replan_period providing the reference s_hat(t),
//                     s_hat'(t) (and an attitude reference, mpc/attitude/attitude_reference.h); reward
//                     eq. 16; the observation adds the tracking error and the reference's
//                     feed-forward.
//   docking_residual  beyond the paper: the MPC-only controller's wrench plus the agent's
//                     bounded correction (residual_fraction of each axis limit, tapered to
//                     zero at the port, see ResidualBound); reward eq. 16.
//
// A task is the docking episode (docking_episode.h: the truth with its faults, the navigation
// errors, the PWM and the judge) with the agent's maps (docking_agent_maps.h: observation and
// action) and the reward (docking_reward.h). Each control step (1 s): action -> wrench -> the
// episode's step -> reward -> observation. An episode starts from the random state of
// docs/physics.md 5 drawn from the task's generator (Rng(seed) then SampleDockingInitialState,
// exactly as `sloshdock dock` draws it, so every controller flies the same episode for a seed),
// then the fill: task.fill when it is set, else uniform in [fill_min, fill_max].
//
// Info: "success", "outcome" (the DockingOutcome as a number, ToString for its name), the
// fourteen reward terms of docking_reward.h, the contact metrics, the step impulse, the running
// control effort, the slosh force magnitude, the largest constraint violation, the fill, and
// the planner's iterations in this step (0 for docking).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sloshdock/common/rng.h"
#include "sloshdock/tasks/docking_action_map.h"
#include "sloshdock/tasks/docking_agent_maps.h"
#include "sloshdock/tasks/docking_episode.h"
#include "sloshdock/tasks/docking_task_spec.h"
#include "sloshdock/tasks/task.h"

namespace sloshdock::tasks {

class DockingTask : public Task {
 public:
  // Validates the spec (InputError naming the field).
  explicit DockingTask(const DockingTaskSpec& spec);

  std::string name() const override { return TaskName(spec_.kind); }
  const BoxSpace& observation_space() const override { return observation_space_; }
  const BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return max_episode_steps_; }

  void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) override;
  StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                   Eigen::Ref<Eigen::VectorXd> observation,
                   Eigen::Ref<Eigen::VectorXd> info) override;
  std::string SaveState() const override;
  void LoadState(const std::string& state) override;
  std::unique_ptr<Task> Clone() const override;
  std::string ConfigYaml() const override { return DockingTaskSpecToYaml(spec_); }
  // docking_mpc: the MPC-only controller's normalised wrench (the observation's last 6
  // entries); -1 for docking and docking_residual (whose action is a correction).
  int guide_action_offset() const override;
  void SetTrainingProgress(double progress) override;

  const DockingTaskSpec& spec() const { return spec_; }
  // The scenario its episodes fly (the spec's, with the mode's time limit).
  const dynamics::DockingScenarioSpec& scenario() const { return scenario_; }
  // The episode in flight (or the last one).
  const DockingEpisode& episode() const { return *episode_; }
  // The nominal vehicle (what the agent and the MPC know) and the truth (faults applied; the
  // nominal one without truth faults).
  const dynamics::TankerModel& model() const { return episode_->model(); }
  const dynamics::TankerModel& truth_model() const { return episode_->truth_model(); }
  const dynamics::TankerState& state() const { return episode_->state(); }
  double fill() const { return fill_; }
  // The episode's judgement so far (the final metrics once Step reported an end).
  const dynamics::DockingEpisodeMetrics& metrics() const { return episode_->metrics(); }
  const dynamics::TankerStepOutput& last_step_output() const { return episode_->last_step_output(); }
  const dynamics::DockingMonitor& monitor() const { return episode_->monitor(); }
  // The planner (docking_mpc, docking_residual; null for docking).
  const mpc::MpcDockingController* controller() const { return maps_->guidance(); }
  // Index of an info value by name (asserts that it exists).
  int InfoIndex(const std::string& info_name) const;

 private:
  // (Re)builds the episode and the agent's maps for `fill` and the slosh scales (m1, L1,
  // damping multipliers); kept when both are the current ones.
  void BuildForFill(double fill, const Eigen::Vector3d& slosh_scales = Eigen::Vector3d::Ones());

  DockingTaskSpec spec_;
  dynamics::DockingScenarioSpec scenario_;  // with the mode's time limit
  double time_limit_ = 0.0;
  int max_episode_steps_ = 0;
  BoxSpace observation_space_;
  BoxSpace action_space_;
  std::vector<std::string> info_names_;

  // Episode state.
  Rng rng_{0};
  double fill_ = 0.0;
  Eigen::Vector3d slosh_scales_ = Eigen::Vector3d::Ones();  // m1, L1, zeta multipliers of the episode
  double training_progress_ = 1.0;  // the curriculum's p (SetTrainingProgress)
  std::unique_ptr<DockingEpisode> episode_;  // stable address: the maps refer to its model
  std::unique_ptr<DockingAgentMaps> maps_;
  int elapsed_steps_ = 0;
  bool episode_running_ = false;
};

}  // namespace sloshdock::tasks
