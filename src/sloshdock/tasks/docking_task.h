// The 6-DOF docking tasks of the paper (sections IV.C and V), behind the Task interface:
//
//   docking           standalone RL: the agent commands a velocity that a fixed inner loop
//                     tracks (task.action_mode velocity, the default; velocity_command_loop.h)
//                     or the normalised body wrench through the thruster PWM (wrench, the
//                     paper's action); reward eq. 15 (Table IV weights).
//   docking_mpc       RL-MPC: the same vehicle, with the MPC planner re-planned from the
//                     current state every mpc.replan_period providing the reference s_hat(t),
//                     s_hat'(t) (and an attitude reference, mpc/attitude_reference.h); reward
//                     eq. 16; the observation adds the tracking error and the reference's
//                     feed-forward.
//   docking_residual  beyond the paper: the MPC-only controller's wrench plus the agent's
//                     bounded correction (residual_fraction of each axis limit, tapered to
//                     zero at the port, see ResidualBound); reward eq. 16.
//
// Each control step (1 s): action -> wrench -> StepTanker (coupled slosh, PWM) -> the
// DockingMonitor's judgement (contact, zone, keep-out, time limit; docs/physics.md 5) -> reward ->
// observation. An episode starts from the random state of docs/physics.md 5 drawn from the task's
// generator (Rng(seed) then SampleDockingInitialState, exactly as `sloshdock dock` draws it, so
// every controller flies the same episode for a seed), then the fill: task.fill when it is
// set, else uniform in [fill_min, fill_max].
//
// Observation (all in SI units; the RL layer normalises it by running mean and std):
//   [0, 3)   dry-CoM position error to the docked position [m, RSW]
//   [3, 6)   velocity relative to RSW [m/s, RSW] (the docking state is at rest up to the
//            small closing speed)
//   [6, 9)   attitude error: rotation vector of q_e = q_dock^-1 (x) q [rad, body]
//   [9, 12)  body rate relative to RSW [rad/s, body]
//   12       fill fraction [-]
//   [13, 19) previous action [-] (action_mode velocity: the 3 actions, then 3 zeros)
//   [19, 25) slosh force and torque of the last step [N, N m, body] (observe_slosh_loads; what
//            a tanker can estimate from its accelerometers and its commanded thrust)
//   then     the pendulum's direction and relative rate [-, rad/s, body] (observe_pendulum,
//            off by default: a real tanker cannot measure them)
//   then, for docking_mpc and docking_residual:
//            tracking error to the reference: r - r_hat, v - v_hat [m, m/s, RSW] (6), and
//            theta - theta_hat [rad, body] (3); feed-forward: the reference's acceleration
//            [m/s^2, body] (3), its attitude theta_hat [rad, body] (3), and the MPC-only
//            controller's wrench for this step, normalised [-] (6); for docking_mpc as the
//            action that commands it (ShapedActionForWrench, the same for wrench_exponent 1).
//
// Info: "success", "outcome" (the DockingOutcome as a number, ToString for its name), the
// fourteen reward terms of docking_reward.h, the contact metrics, the step impulse, the running
// control effort, the slosh force magnitude, the largest constraint violation, the fill, and
// the planner's iterations in this step (0 for docking).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/docking/docking_monitor.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/mpc/attitude_reference.h"
#include "sloshdock/mpc/mpc_docking_controller.h"
#include "sloshdock/tasks/docking_reward.h"
#include "sloshdock/tasks/task.h"
#include "sloshdock/tasks/velocity_command_loop.h"

namespace sloshdock::tasks {

enum class DockingTaskKind {
  kStandalone,  // "docking"
  kMpcGuided,   // "docking_mpc"
  kResidual,    // "docking_residual"
};
const char* TaskName(DockingTaskKind kind);

// What the standalone agent's action commands (task.action_mode).
enum class DockingActionMode {
  kWrench,    // "wrench": the normalised body wrench (6), the paper's action
  kVelocity,  // "velocity": a velocity (3) that a fixed inner loop tracks (velocity_command_loop.h)
};
const char* ToString(DockingActionMode mode);

// Episode length: training 5000 s, tests 10000 s (docs/physics.md 5).
enum class TaskMode { kTrain, kTest };
const char* ToString(TaskMode mode);

struct DockingTaskSpec {
  DockingTaskKind kind = DockingTaskKind::kStandalone;
  TaskMode mode = TaskMode::kTrain;
  dynamics::TankerSpec tanker;            // vehicle; tank.fill is replaced by the episode's fill
  dynamics::DockingScenarioSpec scenario; // its time_limit is replaced by the mode's
  mpc::MpcSpec mpc;                       // planner (docking_mpc, docking_residual)
  mpc::AttitudeTrackerSpec attitude;      // MPC-only attitude loop and the attitude reference
  DockingRewardWeights reward;
  double fill = 0.0;                      // fixed fill in (0, 1); 0 = drawn per episode [-]
  double fill_min = 0.1;                  // per-episode fill range [-]
  double fill_max = 0.9;
  double train_time_limit = 5000.0;       // [s]
  double test_time_limit = 10000.0;       // [s]
  bool observe_slosh_loads = true;        // last step's slosh force and torque in the observation
  bool observe_pendulum = false;          // the pendulum's true state in the observation
  double residual_fraction = 0.25;        // docking_residual: correction bound per axis [-]
  double residual_taper_distance = 10.0;  // docking_residual: the bound tapers inside this [m]
  double residual_off_distance = 3.0;     // docking_residual: and is zero inside this [m]
  double residual_deadband = 0.5;         // docking_residual: |a| below this corrects nothing [-]
  // docking only: the hierarchical action (velocity) or the paper's wrench.
  DockingActionMode action_mode = DockingActionMode::kWrench;
  // The wrench action's map, docking and docking_mpc (see WrenchFromShapedAction): the applied
  // normalised wrench is sign(a) |a|^wrench_exponent; 1 = the paper's linear map.
  double wrench_exponent = 1.0;
  VelocityCommandSpec velocity;           // task.velocity_speed_limit, _exponent, _gain
  // Start-distance curriculum, train mode only (docking_curriculum.h): the starts reach the full
  // region after this fraction of the training steps; 0 = off; above 1 (up to 100) the
  // curriculum is still under way when training ends (a short run on a longer run's schedule).
  double curriculum_fraction = 0.0;
  double curriculum_start_scale = 0.05;   // the scale of the first starts, in (0, 1]
  // Domain randomisation of the slosh model, train mode only: each episode multiplies
  // the table's m1/mL, L1/R and damping ratio by factors drawn log-uniformly from these ranges
  // [low, high]; [1, 1] = off (default). Test mode flies the table's values.
  Eigen::Vector2d slosh_mass_scale = Eigen::Vector2d::Ones();
  Eigen::Vector2d slosh_length_scale = Eigen::Vector2d::Ones();
  Eigen::Vector2d slosh_damping_scale = Eigen::Vector2d::Ones();
  // Faults of the truth (tanker_faults.h; section `faults`, off by default): the agent, the
  // MPC-only wrench it observes and the residual's base see the navigation errors and keep the
  // nominal vehicle; the physics, the judge and the reward are the truth's.
  dynamics::FaultsSpec faults;
};

// True when spec randomises the slosh model in its episodes (train mode and a range not [1, 1]).
bool RandomizesSlosh(const DockingTaskSpec& spec);

// The residual correction's bound, a share of each axis limit: residual_fraction beyond
// residual_taper_distance from the port, falling linearly to zero at residual_off_distance and
// zero inside it (a taper distance of 0 = no taper), so that the final approach is the MPC's
// alone. Why: the precision envelope is finer than any exploring correction, and the MPC has
// no integral action, so a correction still acting near the port leaves an offset at contact;
// inside residual_off_distance the MPC has about 100 s to remove what the agent left (the
// measurements: docs/tasks.md, "Docking tasks").
double ResidualBound(const DockingTaskSpec& spec, double port_distance);

// The residual action through its deadband d, per entry: sign(a) max(0, |a| - d) / (1 - d), so
// that "no correction" is a whole region of the action space and not the single point a = 0.
// Why: the thrusters are on/off; a correction of 1 % of an axis limit where the MPC commands
// nothing fires that axis at a 1 % duty for the whole flight.
Eigen::Matrix<double, 6, 1> ResidualDeadband(const DockingTaskSpec& spec, const Eigen::Matrix<double, 6, 1>& action);

// The wrench action "finer near zero" (task.wrench_exponent p): the normalised wrench
// sign(a) |a|^p of an action a (clipped to [-1, 1]) per entry, and its inverse, the action
// sign(w) |w|^(1/p) that commands a normalised wrench w (clipped). p = 1 is the identity (the
// paper's map). Why: near the port the MPC-only wrench is a few thousandths of each axis limit,
// the size of the minimum impulse bit, and an action error e near a wrench w costs only
// p |w|^(1 - 1/p) e of wrench (docs/tasks.md, "MPC guidance and the wrench map").
Eigen::Matrix<double, 6, 1> WrenchFromShapedAction(double exponent, const Eigen::Matrix<double, 6, 1>& action);
Eigen::Matrix<double, 6, 1> ShapedActionForWrench(double exponent, const Eigen::Matrix<double, 6, 1>& wrench);

// The defaults of a docking task of `kind`: the struct's, with the CFD-calibrated slosh table
// (randomised per episode in train mode), the shaped reward of docking_reward.h (potential-based
// bonuses, time and precision bonuses, a cost per step and per N s) and its penalty saturation
// at 50 for docking and docking_mpc (off for docking_residual); for docking also the velocity
// action, the start curriculum, a shaping discount of 0.999 and the approach potential; for
// docking_mpc the wrench exponent 3; for docking_residual a 5 % bound and 10 per N s of fuel.
DockingTaskSpec DefaultDockingTaskSpec(DockingTaskKind kind);

// A policy trained before the shaped reward and the velocity action existed flew the wrench
// action on the literal reward by the missing keys of its task config:
// PinPreShapingRewardDefaults and action_mode wrench; one written before the residual deadband
// meant no deadband, and one written before task.wrench_exponent the linear wrench map (1).
void PinPreShapingTaskDefaults(DockingTaskSpec* spec);

// Reads the sections of a docking task file (task, orbit, tanker, tank, thrusters, simulation,
// scenario, mpc, attitude, reward) into `spec` and validates it; InputError names the field.
// Does not check for unknown keys (the caller does, with RequireAllKeysUsed). A relative
// tank.slosh_table is resolved against `config_folder`, the task file's folder ("" = the
// current directory).
void ReadDockingTaskSpec(const ConfigNode& root, DockingTaskSpec* spec,
                         const std::string& config_folder = "");
void ValidateDockingTaskSpec(const DockingTaskSpec& spec);
// The whole resolved spec as YAML (itself a valid task file).
std::string DockingTaskSpecToYaml(const DockingTaskSpec& spec);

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
  // The nominal vehicle (what the agent and the MPC know) and the truth (faults applied; the
  // nominal one without truth faults).
  const dynamics::TankerModel& model() const { return *model_; }
  const dynamics::TankerModel& truth_model() const { return truth_model_ ? *truth_model_ : *model_; }
  const dynamics::TankerState& state() const { return state_; }
  double fill() const { return fill_; }
  // The episode's judgement so far (the final metrics once Step reported an end).
  const dynamics::DockingEpisodeMetrics& metrics() const { return monitor_.metrics(); }
  const dynamics::TankerStepOutput& last_step_output() const { return step_output_; }
  const dynamics::DockingMonitor& monitor() const { return monitor_; }
  // The planner (docking_mpc, docking_residual; null for docking).
  const mpc::MpcDockingController* controller() const { return controller_.get(); }
  // Index of an info value by name (asserts that it exists).
  int InfoIndex(const std::string& info_name) const;

 private:
  // (Re)builds the model for `fill` and the slosh scales (m1, L1, damping multipliers; kept when
  // both are the current ones) and, for the MPC kinds, starts the controller afresh on it.
  void BuildForFill(double fill, const Eigen::Vector3d& slosh_scales = Eigen::Vector3d::Ones());
  // MPC kinds: re-plans when due (translation and attitude reference) and caches the MPC-only
  // wrench for the coming step.
  void PrepareReference();
  void WriteObservation(Eigen::Ref<Eigen::VectorXd> observation) const;

  DockingTaskSpec spec_;
  dynamics::DockingScenarioSpec scenario_;  // with the mode's time limit
  double time_limit_ = 0.0;
  int max_episode_steps_ = 0;
  BoxSpace observation_space_;
  BoxSpace action_space_;
  std::vector<std::string> info_names_;
  int observation_dim_ = 0;

  // Episode state.
  Rng rng_{0};
  double fill_ = 0.0;
  Eigen::Vector3d slosh_scales_ = Eigen::Vector3d::Ones();  // m1, L1, zeta multipliers of the episode
  double training_progress_ = 1.0;  // the curriculum's p (SetTrainingProgress)
  std::unique_ptr<dynamics::TankerModel> model_;  // stable address: the controller refers to it
  std::unique_ptr<dynamics::TankerModel> truth_model_;  // null: no truth faults
  dynamics::NavigationErrors navigation_;  // the episode's (inactive without navigation errors)
  dynamics::TankerState measured_;         // state_ as observed (= state_ without them)
  std::unique_ptr<mpc::MpcDockingController> controller_;
  std::unique_ptr<VelocityCommandLoop> velocity_loop_;  // action_mode velocity
  mpc::AttitudeReference attitude_reference_;
  dynamics::DockingMonitor monitor_;
  dynamics::TankerState state_;
  dynamics::TankerStepOutput step_output_;
  Eigen::Matrix<double, 6, 1> previous_action_ = Eigen::Matrix<double, 6, 1>::Zero();
  dynamics::TankerWrench mpc_wrench_ = dynamics::TankerWrench::Zero();  // for the coming step
  int planner_iterations_ = 0;  // QP iterations of the last PrepareReference
  int elapsed_steps_ = 0;
  bool episode_running_ = false;
};

}  // namespace sloshdock::tasks
