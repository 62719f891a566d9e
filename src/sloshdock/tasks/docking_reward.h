// Rewards of the 6-DOF docking task (docs/physics.md section 8).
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
// weighted by one entry of M = diag(1 x3, 10 x3, 5 x3, 50 x3) (Table IV) and divided by the
// group's characteristic scale (below; the paper gives no units for M):
//   group                     agent s'                          reference s_hat'
//   position rate [m/s]       d r_rsw / dt (dry CoM, RSW)       MPC plan: d r_hat / dt
//   velocity rate [m/s^2]     d v_rsw / dt (RSW)                MPC plan: d v_hat / dt
//   quaternion-vector rate    d vec(q_e) / dt, q_e = q_ref^-1 (x) q, q4 >= 0 (body)
//                    [1/s]                                      d vec(q_hat_e) / dt (AttitudeReference)
//   angular acceleration      d w_rel / dt, w_rel = w_body - C_R^B [0, 0, n] (body)
//                [rad/s^2]                                      theta_hat'' (AttitudeReference)
// Every derivative, the agent's and the reference's alike, is the MEAN OVER THE CONTROL STEP,
// (x(t + dt) - x(t)) / dt, from two samples (MeanRates): the agent's state is only known at
// the step ends, and the mean of an exact derivative over the step is exactly this
// difference, so agent and reference are compared on the same footing. For the angular
// acceleration the reference's sample of w_rel is theta_hat' (the rotation-vector rate the
// AttitudeReference takes as w_rel at its plan time).
//
// Tracking scales [assumption]: in SI units the rates of a 250-700 kg tanker are tiny (an
// acceleration error of 0.01 m/s^2 costs 10 * 1e-4 = 1e-3 per step against an attitude bonus
// of 50), so the literal eq. 16 leaves tracking without any pull: measured on MPC-only
// episodes it was below 1e-3 of the return. Each group's error is therefore divided by a
// scale of the vehicle's authority before M weighs it: 0.05 m/s (the approach speed limit of
// docs/physics.md 5), 0.04 m/s^2 (20 N over a 500 kg tanker), 0.005 1/s (half of 0.5 deg/s, a
// quaternion-vector rate) and 0.05 rad/s^2 (10 N m over 150 kg m^2, rounded down). A scale of
// 1 restores the literal SI reading. Beyond one scale unit the penalty grows linearly instead
// of quadratically (TrackingPenalty, tracking_penalty.h): a tumbling start (rates of tens of deg/s
// while the reference holds still) otherwise cost up to -3e4 per step, against +55 for flying
// well, and a 20 000-step SAC probe on docking_mpc never got its critic below a loss of 1e6.
//
// Episode ends [assumption, paper silent]: eq. 15 pays up to Psi1/2 + Psi2/2 = 55 per step for
// holding attitude and approaching, so an agent that never docks earns more than one that
// docks (ending the stream): measured on MPC-only episodes, docking after ~600 s returned about
// +26 000 where loitering for the 5000 s episode would return ~250 000. A terminal
// docking_bonus on a successful contact and a failure_penalty on every failed end
// (out-of-tolerance contact, zone exit, keep-out entry, non-finite state) make docking the
// best end: both exceed the discounted stream, 55 / (1 - gamma) = 5 500 at gamma 0.99. The task
// charges the penalty once, at the step that decided the failure: a breach of the speed limit
// inside the keep-out radius is charged when it happens (the episode flies on, but can only
// end as a failure), not hundreds of steps later at contact. The time limit is a truncation
// and costs nothing. Setting both to 0 restores the paper's eq. 15/16.
//
// Penalty saturation [assumption, paper silent]: with penalty_saturation S > 0 the step's
// penalties (control, impulse, slosh, tracking; P <= 0) enter as -S tanh(-P / S): unchanged while small
// (an agent near the MPC pays 2-5 per step), bounded by S far away. Why: a tumbling, thrashing
// start pays about -1 000 to -2 500 per step (measured with uniformly random actions on
// docking_mpc), far more than the failure penalty spread over the discount horizon, so leaving
// the zone at once was the best thing a poor policy could do, and a 20 000-step SAC-MPC probe
// learned exactly that (validation episodes of 160-350 steps ending in left_zone). With S = 50
// the worst stream is 50 / (1 - 0.99) = 5 000 < failure_penalty. The defaults set S = 50 for
// docking and docking_mpc and leave it off for docking_residual, whose bounded correction keeps
// its penalties small (DefaultDockingTaskSpec). The removed part is its own term, saturation
// (>= 0), so that the terms still add up to the reward.
//
// Loitering income and its remedy (issue 20) [beyond the paper]: even with the terminal terms,
// eq. 15's per-step bonuses pay up to Psi1/2 + Psi2/2 = 55 for every step spent near the port,
// and the time limit is free, so an agent whose contacts are not sure to be inside the envelope
// earns most by hovering: every learned controller of issue 9 hovered 2 cm to 20 m short of the
// port. bonus_form "potential" pays the two bonuses as potential-based shaping (Ng, Harada and
// Russell 1999): gamma Phi(s') - Phi(s), with Phi(s) = the eq. 15 bonus of the state (same
// weights and steepness, k(t) at the state's time) and gamma = shaping_discount (the learner's
// discount). Over an undiscounted episode the shaping sums to Phi(end) - Phi(start), so it adds
// nothing a policy can farm: holding still earns -(1 - gamma) Phi per step. The end state keeps
// its potential (no absorbing-state zero): the last step's shaping differs from that convention
// by at most gamma Phi(end) <= 55, against the 10 000 of the terminal terms. Beside it:
//   docking_time_bonus  B (1 - t / T_episode) added on a successful contact: docking sooner pays
//                       more, as in the AFRL safe-autonomy CWH docking task;
//   time_penalty        a cost per control step, so that never docking costs what the agent
//                       can see within its discount horizon;
//   precision_bonus     B_p score added when the contact is inside the precision envelope as
//                       well ("docked precisely", docs/physics.md 5), with score = 1 - the mean over
//                       the five contact errors of min(1, error / its precision bound)
//                       (ContactPrecisionScore): 1 at a perfect contact, falling linearly toward
//                       the envelope's edge. Success is judged by the wider capture envelope, so
//                       without it nothing pays for docking precisely.
// bonus_form "per_step" is the paper's literal eq. 15 (the ablation).
//
// Approach shaping [beyond the paper] for the standalone task, which has no MPC to follow:
// eq. 15's position bonus changes by less than 5 over a 100 m approach (Psi2 = 10), less than
// the thrust of starting and stopping the approach costs, so an unguided agent learns to hold
// still. approach_potential w adds the potential Phi_d(s) = -w (sigma + 2 l), with sigma the port
// distance and l the port's lateral offset from the approach axis (the corridor's axis), paid as
// undiscounted shaping Phi_d(s') - Phi_d(s) (w per metre of approach; with gamma < 1 a negative
// potential would pay (1 - gamma) |Phi_d| per step for staying far out): it is potential-based, so the optimal
// policy is that of the rest of the reward (Ng et al. 1999); it only tells an exploring agent
// which way is closer, and lining up with the axis counts double (the keep-out sphere must be
// entered inside the corridor).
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
#include "sloshdock/mpc/attitude_reference.h"
#include "sloshdock/mpc/cw_discretization.h"
#include "sloshdock/tasks/tracking_penalty.h"

namespace sloshdock::tasks {

// How eq. 15's two sigmoid bonuses are paid (see above).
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
  // k0 of the attitude sigmoid [1/rad]; the paper gives none. The bonus peaks at Psi1 / 2 at
  // delta = 0 and halves at k delta = ln 3. With 5 / rad that is at 0.22 rad (12.6 deg) at the
  // episode start and 6.3 deg at its end. At the largest start error (30 deg, k delta = 2.6)
  // the bonus is still 6.8 % of Psi1 with a slope of 32 per rad, so every start attitude sees
  // a gradient, and the term keeps sharpening toward the 0.5 deg tolerance as k(t) grows.
  double attitude_steepness = 5.0;
  // k0 of the position sigmoid [1/m]. Starts are 20-100 m behind the target: port distances
  // of about 18-117 m. With 0.03 / m (scale 1/k0 = 33 m) they span k sigma in [0.55, 3.5]: the
  // bonus goes from 37 % of Psi2 at 18 m to 3 % at 117 m, and its slope stays above a fifth
  // (at 100 m) and a ninth (at 117 m) of its value at the port; a k0 of 0.1 / m would leave
  // every start beyond 50 m on a plateau (exp(-5)). k(t) doubles it by the episode's end.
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
  // Fuel [assumption, beyond the paper]: a penalty per newton-second of thruster impulse spent in
  // the step (the control-effort metric of Table V) [1/(N s)]; 0 = off (the default). Why:
  // eq. 15's -||u||^2_P is quadratic in the normalised wrench, so the small wrenches of a
  // docking approach cost almost nothing, and torques made by crossed thrusters cost impulse
  // without showing in it: the first residual SAC-MPC (models/docking/residual_sac_mpc)
  // docked every test episode but spent 1.5-4 times the MPC's impulse.
  double impulse = 0.0;
  // Loitering remedies (see above); the struct's defaults are the paper's literal eq. 15.
  DockingBonusForm bonus_form = DockingBonusForm::kPerStep;
  double shaping_discount = 0.99;  // gamma of the shaping, in (0, 1] [-]
  double docking_time_bonus = 0.0; // B of B (1 - t / T_episode) on a successful contact [-]
  double time_penalty = 0.0;       // cost per control step [-]
  double approach_potential = 0.0; // w of the approach shaping [1/m]; 0 = off
  double precision_bonus = 0.0;    // added on a contact inside the precision envelope [-]
};

// A policy trained before issue 20 meant the literal per-step bonuses and no time terms by the
// missing keys of its task config: sets bonus_form per_step, docking_time_bonus 0, time_penalty 0,
// approach_potential 0, precision_bonus 0.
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
