// Rewards of the 6-DOF docking tasks. Why each term: docs/tasks.md, "Docking rewards: why each
// term"; the model: docs/physics.md 8.
//
// Standalone RL (paper eq. 15):
//   r = -||u||^2_P + Psi1 / (1 + exp(k_a(t) delta)) + Psi2 / (1 + exp(k_p(t) sigma))
//       - ||f_s||^2_Phi - ||tau_s||^2_eta
// with u the normalised action in [-1, 1]^6, delta the rotation error [rad] (angle of q_e),
// sigma the position error [m] (chaser port to target port), f_s [N] and tau_s [N m] the
// slosh force and torque (means over the control step, body axes), and the steepness growing
// through the episode: k(t) = k0 (1 + t / T_episode), with its own k0 for delta and sigma.
//
// RL-MPC (paper eq. 16) adds -||(s_hat' - s') / scale||^2_M over four groups of three, each
// weighted by one entry of M = diag(1 x3, 10 x3, 5 x3, 50 x3) (Table IV; the paper gives no
// units for M) and divided by the group's scale (below):
//   group                     agent s'                          reference s_hat'
//   position rate [m/s]       d r_rsw / dt (dry CoM, RSW)       MPC plan: d r_hat / dt
//   velocity rate [m/s^2]     d v_rsw / dt (RSW)                MPC plan: d v_hat / dt
//   quaternion-vector rate    d vec(q_e) / dt, q_e = q_ref^-1 (x) q, q4 >= 0 (body)
//                    [1/s]                                      d vec(q_hat_e) / dt (AttitudeReference)
//   angular acceleration      d w_rel / dt, w_rel = w_body - C_R^B [0, 0, n] (body)
//                [rad/s^2]                                      theta_hat'' (AttitudeReference)
// Every derivative, the agent's and the reference's alike, is the mean over the control step,
// (x(t + dt) - x(t)) / dt, from two samples (MeanRates); the reference's sample of w_rel is
// theta_hat'.
//
// Additions [beyond the paper], each switchable back to the literal eqs. 15-16 (scales 1,
// bonus_form per_step, the other weights 0):
//   tracking_scale_*    each tracking group's error is divided by its scale [m/s, m/s^2, 1/s,
//                       rad/s^2], then penalised quadratically up to one scale unit and
//                       linearly beyond (TrackingPenalty, tracking_penalty.h);
//   docking_bonus       added on a successful contact, and failure_penalty subtracted once, at
//                       the step that decided a failure (the time limit is a free truncation);
//   penalty_saturation  S > 0: the step's penalties P <= 0 (control, impulse, slosh, tracking)
//                       enter as -S tanh(-P / S); the removed part is the term saturation (>= 0);
//   bonus_form          per_step: eq. 15's two bonuses every step; potential: paid as shaping
//                       gamma Phi(s') - Phi(s), Phi(s) the eq. 15 bonus of the state (k(t) at
//                       its time), gamma = shaping_discount; the end state keeps its potential;
//   docking_time_bonus  B (1 - t / T_episode) added on a successful contact;
//   time_penalty        a cost per control step;
//   precision_bonus     B_p ContactPrecisionScore, added on a contact inside the precision
//                       envelope as well (docs/physics.md 5);
//   approach_potential  w: undiscounted shaping Phi_d(s') - Phi_d(s), Phi_d = -w (sigma + 2 l),
//                       l the port's lateral offset from the approach axis [m];
//   impulse             a penalty per N s of thruster impulse spent in the step.
//
// Everything here is allocation-free except the YAML/config functions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"
#include "sloshdock/mpc/attitude/attitude_reference.h"
#include "sloshdock/mpc/docking/cw_discretization.h"
#include "sloshdock/tasks/tracking_penalty.h"

namespace sloshdock::tasks {

// How eq. 15's two sigmoid bonuses are paid (bonus_form, see above).
enum class DockingBonusForm {
  kPerStep,    // "per_step": the bonus of the state, every step (the paper's literal form)
  kPotential,  // "potential": shaping gamma Phi(s') - Phi(s)
};
const char* ToString(DockingBonusForm form);

// Weights of eqs. 15 and 16; the defaults are Table IV's. Mirrored by the `reward` section of
// the docking task configs.
struct DockingRewardWeights {
  // P, diagonal, on the normalised action [-] (forces R, S, W then torques x, y, z).
  Eigen::Matrix<double, 6, 1> action = Eigen::Matrix<double, 6, 1>::Constant(10.0);
  double attitude_bonus = 100.0;  // Psi1, sigmoid of the rotation error [-]
  double position_bonus = 10.0;   // Psi2, sigmoid of the position error [-]
  // k0 of the attitude sigmoid [1/rad] (the paper gives none): 5 leaves a slope at every start
  // attitude, up to 30 deg.
  double attitude_steepness = 5.0;
  // k0 of the position sigmoid [1/m] (the paper gives none): 0.03 leaves a slope at every start,
  // port distances of about 18-117 m.
  double position_steepness = 0.03;
  double slosh_force = 5.0;       // Phi [1/N^2]
  double slosh_torque = 10.0;     // eta [1/(N m)^2]
  // M, eq. 16, one weight per group of three (see the table above).
  double tracking_position_rate = 1.0;          // [s^2/m^2]
  double tracking_velocity_rate = 10.0;         // [s^4/m^2]
  double tracking_quaternion_rate = 5.0;        // [s^2]
  double tracking_angular_acceleration = 50.0;  // [s^4/rad^2]
  // The scale dividing each group's error (see above) [m/s, m/s^2, 1/s, rad/s^2].
  double tracking_scale_position_rate = 0.05;
  double tracking_scale_velocity_rate = 0.04;
  double tracking_scale_quaternion_rate = 0.005;
  double tracking_scale_angular_acceleration = 0.05;
  // Terminal terms (see above) [-].
  double docking_bonus = 10000.0;    // added on a successful contact
  double failure_penalty = 10000.0;  // subtracted on a failed end (not the time limit)
  double penalty_saturation = 0.0;   // S of the penalty saturation (see above); 0 = off [-]
  // Fuel: a penalty per newton-second of thruster impulse spent in the step (the control-effort
  // metric of Table V), which -||u||^2_P barely sees [1/(N s)]; 0 = off (the default).
  double impulse = 0.0;
  // Shaping, time and precision terms (see above); the struct's defaults are the paper's
  // literal eq. 15.
  DockingBonusForm bonus_form = DockingBonusForm::kPerStep;
  double shaping_discount = 0.99;  // gamma of the shaping, in (0, 1] [-]
  double docking_time_bonus = 0.0; // B of B (1 - t / T_episode) on a successful contact [-]
  double time_penalty = 0.0;       // cost per control step [-]
  double approach_potential = 0.0; // w of the approach shaping [1/m]; 0 = off
  double precision_bonus = 0.0;    // added on a contact inside the precision envelope [-]
};

// A policy's task config written before the shaped reward existed meant the literal per-step
// bonuses and no time terms by its missing keys: sets bonus_form per_step, docking_time_bonus 0,
// time_penalty 0, approach_potential 0, precision_bonus 0.
void PinPreShapingRewardDefaults(DockingRewardWeights* weights);

// Throws InputError naming "reward.<field>" (and "reward.action[i]") and the allowed range:
// every weight finite and >= 0, the steepnesses and tracking scales > 0.
void ValidateDockingRewardWeights(const DockingRewardWeights& weights);
// Reads the `reward` section of `root` when present (action as a list of 6 numbers) and
// validates (InputError).
void ReadDockingRewardWeights(const ConfigNode& root, DockingRewardWeights* weights);
// The `reward` section as YAML, every field, round-trip precision.
std::string DockingRewardWeightsToYaml(const DockingRewardWeights& weights);

// The quantities whose step means the four tracking groups compare.
struct KinematicSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           // dry CoM [m, RSW]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           // [m/s, RSW]
  Eigen::Vector3d quaternion_vector = Eigen::Vector3d::Zero();  // vec(q_e), q4 >= 0 [-, body]
  Eigen::Vector3d relative_rate = Eigen::Vector3d::Zero();      // w_rel [rad/s, body]
};

// The agent's sample: q_e relative to q_ref (the docking attitude), w_rel with mean motion n
// [rad/s].
KinematicSample AgentKinematics(const dynamics::TankerState& state, const Eigen::Quaterniond& q_ref,
                                double mean_motion);
// The reference's sample: s_hat = [r_hat, v_hat] of MpcPlanner::Reference and the attitude
// reference at the same time (relative_rate = theta_hat').
KinematicSample ReferenceKinematics(const mpc::Vector6& s_hat, const mpc::AttitudeReferenceSample& attitude);

// Step means of the four groups [m/s, m/s^2, 1/s, rad/s^2].
struct RateGroups {
  Eigen::Vector3d position_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d quaternion_vector_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();
};
// (end - start) / dt per group; dt > 0 [s].
RateGroups MeanRates(const KinematicSample& start, const KinematicSample& end, double dt);

// How the step ended the episode, for the terminal terms.
enum class DockingStepEnd {
  kRunning,  // no end, or the time limit (a truncation)
  kDocked,   // successful contact
  kFailed,   // every other end
};

struct DockingRewardInputs {
  Eigen::Matrix<double, 6, 1> action = Eigen::Matrix<double, 6, 1>::Zero();  // u in [-1, 1]^6
  double impulse = 0.0;          // thruster impulse of the step [N s]
  double position_error = 0.0;   // sigma [m]
  double attitude_error = 0.0;   // delta [rad], >= 0
  double time_in_episode = 0.0;  // t [s]
  // The step's start state (bonus_form potential only): its errors and time.
  double previous_position_error = 0.0;   // [m]
  double previous_attitude_error = 0.0;   // [rad]
  double previous_time_in_episode = 0.0;  // [s]
  // The port's lateral offset from the approach axis, now and at the step's start (approach
  // shaping only) [m].
  double lateral_offset = 0.0;
  double previous_lateral_offset = 0.0;
  double episode_duration = 1.0; // T_episode [s], > 0
  Eigen::Vector3d slosh_force = Eigen::Vector3d::Zero();   // step mean [N, body]
  Eigen::Vector3d slosh_torque = Eigen::Vector3d::Zero();  // step mean [N m, body]
  bool tracking = false;         // RL-MPC: add eq. 16's tracking terms
  RateGroups agent;              // the agent's step-mean rates (tracking only)
  RateGroups reference;          // the reference's step-mean rates (tracking only)
  DockingStepEnd end = DockingStepEnd::kRunning;
  double precision_score = 0.0;  // kDocked inside the precision envelope: ContactPrecisionScore; else 0
};

// Each term as it enters the reward (penalties negative, bonuses positive); total is their
// sum, the step's reward. The tracking terms are 0 when tracking is off.
struct DockingRewardTerms {
  double control = 0.0;
  double impulse = 0.0;
  double attitude = 0.0;
  double position = 0.0;
  double slosh_force = 0.0;
  double slosh_torque = 0.0;
  double tracking_position_rate = 0.0;
  double tracking_velocity_rate = 0.0;
  double tracking_quaternion_rate = 0.0;
  double tracking_angular_acceleration = 0.0;
  double approach = 0.0;  // approach shaping Phi_d(s') - Phi_d(s)
  double time = 0.0;      // -time_penalty
  double terminal = 0.0;  // +docking_bonus (+ the time and precision bonuses), -failure_penalty or 0
  double saturation = 0.0;  // the penalties' part removed by the saturation (>= 0)
  double total = 0.0;
};

// 1 - mean over lateral misalignment, closing speed, lateral speed, attitude and rate of
// min(1, error / bound), the bounds those of `precision` (see precision_bonus above).
double ContactPrecisionScore(const dynamics::ContactEnvelope& precision, const dynamics::DockingErrors& contact);

// k(t) = k0 (1 + t / T) [1/unit of the error].
double SigmoidSteepness(double k0, double time_in_episode, double episode_duration);
// Psi / (1 + exp(k e)), evaluated without overflow for any k e.
double SigmoidBonus(double bonus, double steepness, double error);
// The potential of a state: eq. 15's two bonuses at its errors and time, [attitude, position].
Eigen::Vector2d BonusPotential(const DockingRewardWeights& weights, double attitude_error,
                               double position_error, double time_in_episode, double episode_duration);

// Eq. 15 (and eq. 16 when inputs.tracking), plus the terminal term. NaN inputs give a NaN total (the task checks its
// state for NaN before it asks for a reward).
DockingRewardTerms ComputeDockingReward(const DockingRewardWeights& weights,
                                        const DockingRewardInputs& inputs);

// Number of values WriteDockingRewardTerms writes: the fourteen terms, not the total (which is
// the step's reward itself).
constexpr int kDockingRewardTermCount = 14;
// "reward_control", "reward_impulse", "reward_attitude", "reward_position", "reward_slosh_force",
// "reward_slosh_torque", "reward_tracking_position_rate", "reward_tracking_velocity_rate",
// "reward_tracking_quaternion_rate", "reward_tracking_angular_acceleration", "reward_approach", "reward_time",
// "reward_terminal", "reward_saturation" (the task's info names, in the struct's order).
const std::vector<std::string>& DockingRewardTermNames();
// Writes the fourteen terms in DockingRewardTermNames() order to out[0..13].
void WriteDockingRewardTerms(const DockingRewardTerms& terms, double* out);

}  // namespace sloshdock::tasks
