// The settings of the 6-DOF docking tasks (docking_task.h): what each of docking, docking_mpc
// and docking_residual flies and learns, their defaults, and the task file's reading,
// validation and YAML writing.
#pragma once

#include <array>
#include <string>
#include <utility>

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/fdir/thruster_fdir_spec.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/mpc/attitude/attitude_tracker.h"
#include "sloshdock/mpc/docking/mpc_spec.h"
#include "sloshdock/tasks/docking_reward.h"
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
  // The vehicle's thruster fault detection and isolation (fdir/thruster_fdir_spec.h; section
  // `fdir`, on by default).
  fdir::ThrusterFdirSpec fdir;
};

// The slosh randomisation's ranges by key, in draw order (m1, L1, damping), of a spec or a const
// spec.
template <typename Spec>
auto SloshScaleRanges(Spec& s) {
  using Range = decltype(&s.slosh_mass_scale);
  return std::array<std::pair<const char*, Range>, 3>{{{"slosh_mass_scale", &s.slosh_mass_scale},
                                                       {"slosh_length_scale", &s.slosh_length_scale},
                                                       {"slosh_damping_scale", &s.slosh_damping_scale}}};
}

// True when spec randomises the slosh model in its episodes (train mode and a range not [1, 1]).
bool RandomizesSlosh(const DockingTaskSpec& spec);


// The nominal vehicle of an episode at `fill` with the slosh multipliers `slosh_scales` (m1, L1,
// damping).
dynamics::TankerSpec DockingVehicle(const DockingTaskSpec& spec, double fill,
                                    const Eigen::Vector3d& slosh_scales = Eigen::Vector3d::Ones());
// The scenario the task's episodes fly: the spec's, with the mode's time limit.
dynamics::DockingScenarioSpec DockingTaskScenario(const DockingTaskSpec& spec);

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

}  // namespace sloshdock::tasks
