// Settings of the MPC docking planner and of the MPC-only controller's attitude tracker
// (docs/physics.md section 7). Plain structs with in-class defaults mirrored by configs/mpc.yaml.
#pragma once

#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/mpc/attitude/attitude_tracker_spec.h"

namespace sloshdock::mpc {

enum class HorizonMode {
  kReceding,   // fixed horizon that moves with time
  kShrinking,  // stages after docking_time carry the terminal weight (the horizon "shrinks")
  kArrival,    // the stage nearest the arrival time carries the terminal weight, later stages
               // none (the transfer phase; the arrival is the builder's, see docking_qp.h)
};

enum class QpBackend {
  kRiccatiIpm,  // our structured interior-point solver (default)
  kIpopt,       // Ipopt on the same QP (oracle, baseline)
};

// The planner's cost on the planned force u (RSW, per axis).
enum class InputCost {
  kQuadratic,  // ||u||^2_R (paper eq. 5): spreads thrust over the whole approach
  kL1,         // fuel: l1_force_weight * stage_dt * sum |u_i| (+ a small quadratic term),
               // which gives bang-coast-bang burns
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
  double force_weight = 0.1;           // R [1/N^2] (input_cost quadratic)
  // quadratic: ||u||^2_R all the way (paper eq. 5). l1: the fuel-optimal guidance, a
  // 1-norm transfer followed by the final approach (below).
  InputCost input_cost = InputCost::kL1;
  // input_cost l1: the weight of the planned impulse sum_k sum_i |u_k,i| stage_dt [1/(N s)],
  // and the quadratic term kept for conditioning, ||u||^2 times this [1/N^2].
  double l1_force_weight = 1.0;
  double l1_force_quadratic_weight = 1e-4;
  // input_cost l1, the far range: while the chaser is more than transfer_distance + 1 m from
  // the docked position, the planner flies a fuel-optimal transfer to the approach gate, the
  // V-bar point transfer_distance behind the docked position, reached closing at
  // min(gate_speed, transfer_speed)
  // at the arrival time (first plan + distance to the gate / transfer_speed, in whole
  // transfer stages): transfer_horizon stages of transfer_stage_dt, re-planned every
  // transfer_replan_period, the 1-norm input cost, per-axis speeds up to transfer_max_speed,
  // and the gate as the arrival stage's target (weights gate_position_weight and
  // gate_velocity_weight). Then (and for starts nearer than that) the planner above flies
  // the final approach to contact with approach_input_cost and per-axis speeds up to
  // min(max_speed, that gate speed). transfer_distance 0: no transfer (the 1-norm all the way).
  InputCost approach_input_cost = InputCost::kQuadratic;
  double transfer_distance = 15.0;       // [m]
  double transfer_speed = 0.1;           // mean speed of the transfer [m/s]: time against fuel
  double transfer_stage_dt = 20.0;       // [s]
  int transfer_horizon = 60;             // stages
  double transfer_replan_period = 20.0;  // [s], a whole multiple or fraction of transfer_stage_dt
  double transfer_max_speed = 0.2;       // the transfer's per-axis speed bound [m/s]
  // Between its re-plans the transfer re-plans as soon as the state is this far from the plan
  // on any axis [m, m/s].
  double transfer_tube_position = 1.0;
  double transfer_tube_speed = 0.01;
  double gate_speed = 0.08;              // closing speed along +S at the gate [m/s]
  double gate_position_weight = 1e3;     // [1/m^2]
  double gate_velocity_weight = 1e6;     // [s^2/m^2]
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
  // How the plan's speed-limit box fits inside the speed ball: 0 gives every axis the same
  // share 1/sqrt(3); a in (0, 1) gives S (the approach axis) the share a and R, W
  // sqrt((1 - a^2) / 2) each, so that a V-bar approach may use most of the limit [-].
  double speed_box_axial_share = 0.8;
  // The planner flies to contact (docs/physics.md 5): its target state s_f is the docked position
  // moved contact_overshoot beyond the port plane along +S, with velocity contact_speed along
  // +S, so the port crosses the plane still closing slowly instead of stopping short of it.
  double contact_speed = 0.01;         // target closing speed [m/s]
  double contact_overshoot = 0.05;     // target position beyond the port plane [m]
  int initial_rounds = 3;              // convexification rounds (re-linearise, re-solve) on the first plan
  QpBackend backend = QpBackend::kRiccatiIpm;
  double solver_tolerance = 1e-9;      // QP tolerance
  int max_iterations = 100;            // QP iteration limit
};

// Reads the `mpc` section of `root` (when present) and validates (InputError).
void ReadMpcSpec(const ConfigNode& root, MpcSpec* spec);
void ValidateMpcSpec(const MpcSpec& spec);
// The settings a config written before the fuel-optimal guidance existed meant by leaving
// its keys out: the quadratic input cost and the isotropic speed box. A trained policy's task
// config pins its planner, so these are set before such a file is read.
void PinPreFuelGuidanceDefaults(MpcSpec* spec);
std::string MpcSpecToYaml(const MpcSpec& spec, const AttitudeTrackerSpec& attitude);

const char* ToString(HorizonMode mode);
const char* ToString(QpBackend backend);
const char* ToString(InputCost cost);

}  // namespace sloshdock::mpc
