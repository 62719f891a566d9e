// The planar Zero-G lab tasks (docs/physics.md section 6, paper section V.A), behind the Task
// interface:
//
//   planar_lab      standalone RL: the agent commands the normalised body wrench of the 3-DOF
//                   platform; reward eq. 15 without the slosh terms (planar_lab_reward.h).
//   planar_lab_mpc  RL-MPC: the same platform with the planar MPC (mpc/planar/planar_mpc.h) re-planned
//                   from the measured state every mpc.replan_period; reward eq. 16; the
//                   observation adds the tracking error and the MPC's feed-forward.
//
// Platform: dynamics::PlanarPlatformModel, all lab effects on by default, control step 0.1 s,
// PWM on the eight thrusters (task.actuation: thrusters | ideal). Reset draws from the task's
// generator, in this order: start position, heading, velocity, turn rate, floor slope
// (ResetPlanarPlatformState), then in test mode the pushes. Train mode runs task.train_duration,
// truncated at the end; test mode task.test_duration with pushes.count velocity jumps, each at
// the control instant that ends a step, after its reward and unseen by that instant's
// measurement. An episode terminates (a failure) when the platform centre leaves the floor or
// the state becomes non-finite. Success ("success" = 1 at the last step): the true state is
// stable (dynamics::IsPlanarStable) at the end (train), or after every push before the next
// one or the end, without termination (test). Distributions and push schedule: docs/tasks.md,
// "Planar lab tasks".
//
// Action: the normalised body wrench a in [-1, 1]^3 (clipped), commanded wrench a .*
// wrench_limit = a .* [2 sqrt(2) F, 2 sqrt(2) F, 4 sqrt(2) arm F] (PlanarThrusterLayout).
//
// Observation (measured, lab frame unless said otherwise; the RL layer normalises it):
//   [0, 3)   pose error [x, y, theta] [m, m, rad], theta wrapped to (-pi, pi]
//   [3, 5)   sin theta, cos theta [-]
//   [5, 8)   velocity [vx, vy, omega] [m/s, m/s, rad/s]
//   [8, 11)  previous action [-]
//   then, for planar_lab_mpc:
//   [11, 17) tracking error x - x_hat(t) to the plan valid during the last step, before the
//            re-plan (theta difference wrapped) [m, m, rad, m/s, m/s, rad/s]; 0 after a reset
//   [17, 20) feed-forward: the new plan's wrench for the coming step, body axes at the measured
//            heading, normalised by wrench_limit [-] (what MpcAction() commands)
//
// Info values: reward_control, reward_rotation, reward_position, (reward_tracking),
// reward_failure (-failure_penalty on the step that leaves the floor), success,
// stable (the true state after the step and any push), push (1 on the step ending at a push),
// impulse (thruster impulse of the step [N s]), position_error [m], rotation_error_deg [deg],
// speed [m/s], rate_deg [deg/s] (of the true state at the end of the step, after any push), time
// [s] (at the end of the step), saturated (the command exceeded the thrusters' wrench set).
//
// Nothing allocates inside Reset() or Step() once the task is built (the planner is set up by
// the constructor). SaveState()/LoadState() use common/state_archive.h.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/planar/planar_platform.h"
#include "sloshdock/mpc/planar/planar_mpc.h"
#include "sloshdock/tasks/planar_lab_reward.h"
#include "sloshdock/tasks/task.h"

namespace sloshdock::tasks {

enum class PlanarLabMode {
  kTrain,  // 60 s episodes from a random start
  kTest,   // 100 s episodes from a random start, with random pushes
};

const char* ToString(PlanarLabMode mode);

// Random start (the distributions: docs/tasks.md, "Planar lab tasks").
struct PlanarStartSpec {
  double max_distance = 1.0;    // largest distance of the start from the target [m]
  double max_angle_deg = 45.0;  // largest heading error at the start [deg]
  double max_speed = 0.02;      // largest start speed [m/s]
  double max_rate_deg = 1.0;    // largest start turn rate [deg/s]
};

// Test-mode pushes (the schedule: docs/tasks.md, "Planar lab tasks").
struct PlanarPushSpec {
  int count = 4;                // pushes per test episode
  double first_time = 20.0;     // earliest time of the first push [s]
  double period = 18.0;         // push i is drawn in [first_time + i period, ... + jitter] [s]
  double jitter = 6.0;          // width of each push window [s], < period
  double max_speed = 0.3;       // largest velocity jump [m/s]
  double max_rate_deg = 20.0;   // largest turn-rate jump [deg/s]
};

struct PlanarLabTaskSpec {
  PlanarLabMode mode = PlanarLabMode::kTrain;
  double train_duration = 60.0;   // training episode length [s]
  double test_duration = 100.0;   // test episode length [s]
  PlanarStartSpec start;
  PlanarPushSpec pushes;
  PlanarRewardSpec reward;
  // The platform (sections platform, thrusters, lab_effects) and task.actuation.
  dynamics::PlanarPlatformSpec platform;
  // The planner of planar_lab_mpc (section mpc; not read for planar_lab).
  mpc::PlanarMpcSpec mpc;
};

// The defaults of planar_lab (with_mpc false: the struct's) or planar_lab_mpc (a failure
// penalty of 10 000, planar_lab_reward.h).
PlanarLabTaskSpec DefaultPlanarLabTaskSpec(bool with_mpc);

// Reads the sections task (mode, actuation, train_duration, test_duration, start, pushes),
// reward, platform, thrusters, lab_effects and, when `with_mpc`, mpc; keys absent keep the
// defaults. Validates the whole spec (InputError naming the field). The caller calls
// RequireAllKeysUsed().
void ReadPlanarLabTaskSpec(const ConfigNode& root, bool with_mpc, PlanarLabTaskSpec* spec);
// Throws InputError naming the field ("task.pushes.jitter") with its value and allowed range.
void ValidatePlanarLabTaskSpec(const PlanarLabTaskSpec& spec, bool with_mpc);
// The resolved spec as a task YAML file (the keys ReadPlanarLabTaskSpec reads; the mpc section
// only with_mpc).
std::string PlanarLabTaskSpecToYaml(const PlanarLabTaskSpec& spec, bool with_mpc);

class PlanarLabTask : public Task {
 public:
  // Validates the spec (InputError naming the field) and builds the platform and planner.
  PlanarLabTask(const PlanarLabTaskSpec& spec, bool with_mpc);

  std::string name() const override { return with_mpc_ ? "planar_lab_mpc" : "planar_lab"; }
  const BoxSpace& observation_space() const override { return observation_space_; }
  const BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return max_steps_; }

  void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) override;
  StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                   Eigen::Ref<Eigen::VectorXd> observation,
                   Eigen::Ref<Eigen::VectorXd> info) override;
  std::string SaveState() const override;
  void LoadState(const std::string& state) override;
  std::unique_ptr<Task> Clone() const override;
  std::string ConfigYaml() const override { return PlanarLabTaskSpecToYaml(spec_, with_mpc_); }
  // planar_lab_mpc: the MPC feed-forward wrench, observation [17, 20); -1 for planar_lab.
  int guide_action_offset() const override { return with_mpc_ ? 17 : -1; }

  // Sets the true state (tests; keeps time, slope and pushes), measures it again and, for
  // planar_lab_mpc, re-plans from the measurement; writes the observation.
  void SetState(const dynamics::PlanarVector& x, Eigen::Ref<Eigen::VectorXd> observation);
  // planar_lab_mpc: the normalised body wrench of the MPC-only controller for the coming step
  // (the observation's feed-forward, clipped to [-1, 1]). Asserts with_mpc.
  void MpcAction(Eigen::Ref<Eigen::VectorXd> action) const;

  bool with_mpc() const { return with_mpc_; }
  const PlanarLabTaskSpec& spec() const { return spec_; }
  const dynamics::PlanarPlatformModel& platform() const { return model_; }
  const dynamics::PlanarPlatformState& platform_state() const { return state_; }
  const dynamics::PlanarMeasurement& measurement() const { return measurement_; }
  const mpc::PlanarMpcPlanner* planner() const { return planner_ ? &*planner_ : nullptr; }
  double episode_duration() const { return duration_; }
  int elapsed_steps() const { return steps_; }
  // Push schedule of the current episode: control steps after which push i hits, and the jumps
  // [vx, vy, omega] [m/s, m/s, rad/s].
  const std::vector<int>& push_steps() const { return push_steps_; }
  const std::vector<Eigen::Vector3d>& push_jumps() const { return push_jumps_; }
  // Index of the first info value of each name, by name (-1 when absent).
  int InfoIndex(const std::string& name) const;

 private:
  dynamics::PlanarVector MeasuredState() const;
  void PlanIfDue();
  void WriteObservation(Eigen::Ref<Eigen::VectorXd> observation) const;

  PlanarLabTaskSpec spec_;
  bool with_mpc_ = false;
  dynamics::PlanarPlatformModel model_;
  std::optional<mpc::PlanarMpcPlanner> planner_;
  double duration_ = 0.0;  // episode length of the mode [s]
  int max_steps_ = 0;
  BoxSpace observation_space_;
  BoxSpace action_space_;
  std::vector<std::string> info_names_;

  // Time-varying state (all of it is in SaveState()).
  Rng rng_{0};
  dynamics::PlanarPlatformState state_;
  dynamics::PlanarMeasurement measurement_;
  int steps_ = 0;
  Eigen::Vector3d previous_action_ = Eigen::Vector3d::Zero();
  dynamics::PlanarVector tracking_error_ = dynamics::PlanarVector::Zero();
  std::vector<int> push_steps_;                 // sized pushes.count in test mode
  std::vector<Eigen::Vector3d> push_jumps_;
  int next_push_ = 0;
  bool awaiting_stable_ = false;  // a push happened and the state has not been stable since
  bool push_missed_ = false;      // some push was not recovered from before the next one
};

}  // namespace sloshdock::tasks
