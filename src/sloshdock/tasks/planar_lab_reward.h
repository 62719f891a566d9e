// Rewards of the planar lab tasks (docs/physics.md 8; paper eqs. 15 and 16 without the slosh terms,
// Table II weights):
//
//   planar_lab      r = -||u||^2_P + Psi1 / (1 + exp(k_rot(t) delta)) + Psi2 / (1 + exp(k_pos(t) sigma))
//   planar_lab_mpc  r = (the same) - ||x_hat' - x'||^2_M
//
// u: the normalised action in [-1, 1]^3 (after clipping); P = diag(10, 10, 10). delta: rotation
// error |wrap(theta)| [rad]; sigma: position error sqrt(x^2 + y^2) [m]; both of the true state at
// the end of the step. Psi1 = 100 (rotation), Psi2 = 10 (position). k(t) = k0 (1 + t / T_episode),
// t the time at the end of the step [s], T_episode the episode length [s]. The paper gives no k0;
// the defaults (k0_rotation = 4 /rad, k0_position = 3 /m) keep a slope on each sigmoid anywhere in
// the start region (why: docs/tasks.md, "Planar lab tasks").
//
// Tracking term (eq. 16), the mapping of M = diag(1, 10, 5) onto the planar state (the docs/physics.md 8
// assumption): the derivative of x = [x, y, theta, vx, vy, omega] has three groups,
//   position rate   (xdot, ydot)          [m/s]      weight M1 = 1
//   velocity rate   (xddot, yddot)        [m/s^2]    weight M2 = 10
//   attitude rates  (thetadot, thetaddot) [rad/s, rad/s^2]  weight M3 = 5
// and ||e||^2_M = M1 |e_pos|^2 + M2 |e_vel|^2 + M3 |e_att|^2, where each component is first
// divided by its scale (tracking_scales [assumption, the paper gives no units]: 0.02 m/s,
// 0.05 m/s^2, 0.02 rad/s, 0.5 rad/s^2, about a fifth of the platform's authority in one 0.1 s
// step) and enters through TrackingPenalty (tracking_penalty.h: squared up to one scale unit,
// linear beyond); in SI units the force channel would be nearly free (docs/tasks.md). Scales of 1
// and errors below 1 give the literal eq. 16. Both derivatives are the mean over
// the control step dt: the agent's (x(t + dt) - x(t)) / dt on the true state, the reference's
// (x_hat(t + dt) - x_hat(t)) / dt on the MPC plan valid during the step. The mean derivative is
// what one control step can change and is not affected by the thrust's pulse shape inside it.
#pragma once

#include <Eigen/Core>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/planar/planar_platform.h"

namespace sloshdock::tasks {

struct PlanarRewardSpec {
  Eigen::Vector3d control_weights{10.0, 10.0, 10.0};  // diagonal of P on the normalised action [-]
  double psi_rotation = 100.0;     // Psi1, weight of the rotation sigmoid [-]
  double psi_position = 10.0;      // Psi2, weight of the position sigmoid [-]
  double k0_rotation = 4.0;        // k0 of the rotation sigmoid [1/rad]
  double k0_position = 3.0;        // k0 of the position sigmoid [1/m]
  // Diagonal of M on the groups (position rate, velocity rate, attitude rates) [SI-1 squared].
  Eigen::Vector3d tracking_weights{1.0, 10.0, 5.0};
  // Scales dividing the tracking error components: position rate [m/s], velocity rate
  // [m/s^2], heading rate [rad/s], turn acceleration [rad/s^2] (see above).
  Eigen::Vector4d tracking_scales{0.02, 0.05, 0.02, 0.5};
  // Charged on the step that ends an episode as a failure (off the floor, non-finite state)
  // [assumption, paper silent]; 0 here, 10 000 in planar_lab_mpc's defaults
  // (DefaultPlanarLabTaskSpec), whose poor policies earn a negative stream that leaving the
  // floor early would stop (why: docs/tasks.md, "Planar lab tasks").
  double failure_penalty = 0.0;
};

// Throws InputError naming the field ("reward.k0_position") with its value and range.
void ValidatePlanarRewardSpec(const PlanarRewardSpec& spec);
// Reads the `reward` section of `root` when present (keys = the field names; the weight
// vectors as 3-element lists) and validates.
void ReadPlanarRewardSpec(const ConfigNode& root, PlanarRewardSpec* spec);
// The `reward` section, every field, as YAML (the keys ReadPlanarRewardSpec reads).
std::string PlanarRewardSpecToYaml(const PlanarRewardSpec& spec);

// The reward terms of one step; total = control + rotation + position + tracking + failure.
struct PlanarRewardTerms {
  double control = 0.0;    // -||u||^2_P
  double rotation = 0.0;   // Psi1 / (1 + exp(k_rot delta))
  double position = 0.0;   // Psi2 / (1 + exp(k_pos sigma))
  double tracking = 0.0;   // -||x_hat' - x'||^2_M (0 for planar_lab)
  double failure = 0.0;    // -failure_penalty on a failed end, else 0
  double total = 0.0;
};

// k(t) = k0 (1 + t / episode_duration).
double PlanarSharpness(double k0, double t, double episode_duration);

// Eq. 15 terms. action: clipped, normalised [-]; rotation_error [rad] >= 0; position_error
// [m] >= 0; t: time at the end of the step [s]; episode_duration [s].
PlanarRewardTerms PlanarReward(const PlanarRewardSpec& spec, const Eigen::Vector3d& action,
                               double rotation_error, double position_error, double t,
                               double episode_duration);

// The tracking term -||(reference_rate - agent_rate) / scales||^2_M (with TrackingPenalty for
// the squares) for mean derivatives of the state
// [m/s, m/s, rad/s, m/s^2, m/s^2, rad/s^2] (the grouping of the header comment).
double PlanarTrackingTerm(const PlanarRewardSpec& spec, const dynamics::PlanarVector& reference_rate,
                          const dynamics::PlanarVector& agent_rate);

}  // namespace sloshdock::tasks
