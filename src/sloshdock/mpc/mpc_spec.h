// Settings of the MPC docking planner and of the MPC-only controller's attitude tracker
// (PHYSICS.md section 7). Plain structs with in-class defaults mirrored by configs/mpc.yaml.
#pragma once

#include <string>

#include "sloshdock/common/config_node.h"

namespace sloshdock::mpc {

enum class HorizonMode {
  kReceding,   // fixed horizon that moves with time
  kShrinking,  // stages after docking_time carry the terminal weight (the horizon "shrinks")
};

enum class QpBackend {
  kRiccatiIpm,  // our structured interior-point solver (default)
  kIpopt,       // Ipopt on the same QP (oracle, baseline)
};

struct MpcSpec {
  int horizon = 50;                    // N stages
  double stage_dt = 2.0;               // stage length [s]
  double replan_period = 2.0;          // time between re-plans [s], a multiple of stage_dt
  HorizonMode mode = HorizonMode::kReceding;
  double docking_time = 1500.0;        // shrinking mode: time by which s_f should be reached [s]
  double max_force = 10.0;             // input box per RSW axis [N] (half the thrusters' 20 N)
  double position_weight = 1.0;        // Omega, position part [1/m^2]
  double velocity_weight = 0.1;        // Omega, velocity part [s^2/m^2]
  double force_weight = 0.1;           // R [1/N^2]
  double terminal_weight_factor = 10.0;  // terminal cost = factor * Omega
  double max_speed = 0.1;              // per-axis relative speed bound everywhere [m/s]
  double slack_l1 = 1e5;               // exact-penalty weight of soft state rows [per m or m/s]
  double slack_l2 = 100.0;             // quadratic slack weight
  double activation_margin = 5.0;      // speed-limit rows act within keep_out_radius + margin [m]
  // Constraint tightening against disturbances (slosh, PWM rounding): the plan keeps this
  // much farther from the keep-out sphere and inside the zone box [m].
  double constraint_margin = 0.5;
  // The plan's speed limit near the target is this fraction below the scenario's (the box
  // inscribed in the speed ball touches it at its corners) [-].
  double speed_margin = 0.1;
  // The planner flies to contact (PHYSICS.md 5): its target state s_f is the docked position
  // moved contact_overshoot beyond the port plane along +S, with velocity contact_speed along
  // +S, so the port crosses the plane still closing slowly instead of stopping short of it.
  double contact_speed = 0.01;         // target closing speed [m/s]
  double contact_overshoot = 0.05;     // target position beyond the port plane [m]
  int initial_rounds = 3;              // convexification rounds (re-linearise, re-solve) on the first plan
  QpBackend backend = QpBackend::kRiccatiIpm;
  double solver_tolerance = 1e-9;      // QP tolerance
  int max_iterations = 100;            // QP iteration limit
};

struct AttitudeTrackerSpec {
  double bandwidth = 0.3;              // closed-loop natural frequency of the attitude loop [rad/s]
  double damping = 0.9;                // closed-loop damping ratio [-]
  double max_torque_fraction = 0.5;    // torque per axis limited to this share of the thrusters' limit
};

// Read the `mpc` and `attitude` sections of `root` (when present) and validate (InputError).
void ReadMpcSpec(const ConfigNode& root, MpcSpec* spec);
void ReadAttitudeTrackerSpec(const ConfigNode& root, AttitudeTrackerSpec* spec);
void ValidateMpcSpec(const MpcSpec& spec);
// The horizon checks every planner shares (InputError naming the field): mpc.horizon in
// [2, 1000], mpc.stage_dt in [min_stage_dt, max_stage_dt] [s], and mpc.replan_period [s] a whole
// multiple of the stage length within the horizon.
void ValidateHorizonTiming(int horizon, double stage_dt, double replan_period,
                           double min_stage_dt, double max_stage_dt);
void ValidateAttitudeTrackerSpec(const AttitudeTrackerSpec& spec);
std::string MpcSpecToYaml(const MpcSpec& spec, const AttitudeTrackerSpec& attitude);

const char* ToString(HorizonMode mode);
const char* ToString(QpBackend backend);

}  // namespace sloshdock::mpc
