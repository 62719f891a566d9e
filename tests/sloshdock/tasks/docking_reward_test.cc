// The docking rewards (paper eqs. 15 and 16, docs/physics.md section 8): every term against a hand
// computation on a fixed state, the growing sigmoid steepness, the tracking terms and the
// step-mean rates they compare, the weights' validation and their YAML round trip.
#include "sloshdock/tasks/docking_reward.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/math/rotation.h"
#include "sloshdock/mpc/attitude/attitude_reference.h"

namespace sloshdock::tasks {
namespace {

// A fixed mid-episode state with every term non-zero.
DockingRewardInputs FixedInputs() {
  DockingRewardInputs in;
  in.action << 0.5, -0.2, 0.0, 1.0, -1.0, 0.3;
  in.attitude_error = 0.2;      // [rad]
  in.position_error = 40.0;     // [m]
  in.time_in_episode = 1000.0;  // [s]
  in.episode_duration = 5000.0; // [s]
  in.slosh_force = Eigen::Vector3d(0.3, -0.4, 0.0);   // [N]
  in.slosh_torque = Eigen::Vector3d(0.1, 0.2, -0.2);  // [N m]
  in.tracking = true;
  in.reference.position_rate = Eigen::Vector3d(0.05, 0.02, -0.01);
  in.agent.position_rate = in.reference.position_rate - Eigen::Vector3d(0.01, 0.0, -0.02);
  in.reference.velocity_rate = Eigen::Vector3d(1e-3, 0.0, 0.0);
  in.agent.velocity_rate = in.reference.velocity_rate - Eigen::Vector3d(1e-3, 2e-3, 0.0);
  in.reference.quaternion_vector_rate = Eigen::Vector3d(-0.001, 0.002, 0.0);
  in.agent.quaternion_vector_rate = in.reference.quaternion_vector_rate - Eigen::Vector3d(0.003, 0.0, 0.004);
  in.reference.angular_acceleration = Eigen::Vector3d(0.0, 1e-4, 0.0);
  in.agent.angular_acceleration = in.reference.angular_acceleration - Eigen::Vector3d(2e-4, 0.0, 0.0);
  return in;
}

TEST(DockingReward, EveryTermEqualsTheHandComputation) {
  const DockingRewardWeights weights;  // Table IV, k0 = 5 / rad and 0.03 / m
  const DockingRewardTerms t = ComputeDockingReward(weights, FixedInputs());
  // -10 (0.25 + 0.04 + 0 + 1 + 1 + 0.09)
  EXPECT_NEAR(t.control, -23.8, 1e-12);
  // k = 5 (1 + 1000 / 5000) = 6, 100 / (1 + exp(6 * 0.2)) = 100 / (1 + 3.3201169227365472)
  EXPECT_NEAR(t.attitude, 23.14752165009823, 1e-12);
  // k = 0.03 * 1.2 = 0.036, 10 / (1 + exp(0.036 * 40)) = 10 / (1 + 4.2206958170950950)
  EXPECT_NEAR(t.position, 1.915453485614675, 1e-12);
  // -5 (0.09 + 0.16), -10 (0.01 + 0.04 + 0.04)
  EXPECT_NEAR(t.slosh_force, -1.25, 1e-12);
  EXPECT_NEAR(t.slosh_torque, -0.9, 1e-12);
  // Each group's error over its scale (0.05 m/s, 0.04 m/s^2, 0.005 1/s, 0.05 rad/s^2), squared:
  // -1 (0.2^2 + 0.4^2), -10 (0.025^2 + 0.05^2), -5 (0.6^2 + 0.8^2), -50 (0.004^2)
  EXPECT_NEAR(t.tracking_position_rate, -0.2, 1e-12);
  EXPECT_NEAR(t.tracking_velocity_rate, -0.03125, 1e-13);
  EXPECT_NEAR(t.tracking_quaternion_rate, -5.0, 1e-12);
  EXPECT_NEAR(t.tracking_angular_acceleration, -8e-4, 1e-15);
  EXPECT_EQ(t.terminal, 0.0);
  const double total = -23.8 + 23.14752165009823 + 1.915453485614675 - 1.25 - 0.9 - 0.2 - 0.03125 -
                       5.0 - 8e-4;
  EXPECT_NEAR(t.total, total, 1e-12);

  // Scales of 1: the literal SI reading of eq. 16,
  // -1 (1e-4 + 4e-4), -10 (1e-6 + 4e-6), -5 (9e-6 + 16e-6), -50 (4e-8).
  DockingRewardWeights literal = weights;
  literal.tracking_scale_position_rate = literal.tracking_scale_velocity_rate = 1.0;
  literal.tracking_scale_quaternion_rate = literal.tracking_scale_angular_acceleration = 1.0;
  const DockingRewardTerms si = ComputeDockingReward(literal, FixedInputs());
  EXPECT_NEAR(si.tracking_position_rate, -5e-4, 1e-15);
  EXPECT_NEAR(si.tracking_velocity_rate, -5e-5, 1e-16);
  EXPECT_NEAR(si.tracking_quaternion_rate, -1.25e-4, 1e-16);
  EXPECT_NEAR(si.tracking_angular_acceleration, -2e-6, 1e-18);

  // Standalone RL (eq. 15): the same state without tracking drops exactly the four terms.
  DockingRewardInputs standalone = FixedInputs();
  standalone.tracking = false;
  const DockingRewardTerms s = ComputeDockingReward(weights, standalone);
  EXPECT_EQ(s.tracking_position_rate, 0.0);
  EXPECT_EQ(s.tracking_velocity_rate, 0.0);
  EXPECT_EQ(s.tracking_quaternion_rate, 0.0);
  EXPECT_EQ(s.tracking_angular_acceleration, 0.0);
  EXPECT_NEAR(s.total, -23.8 + 23.14752165009823 + 1.915453485614675 - 1.25 - 0.9, 1e-12);

  // Non-uniform P: each action component has its own weight.
  DockingRewardWeights uneven = weights;
  uneven.action << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  // -(0.25 + 2 * 0.04 + 0 + 4 + 5 + 6 * 0.09)
  EXPECT_NEAR(ComputeDockingReward(uneven, FixedInputs()).control, -9.87, 1e-12);
}

TEST(DockingReward, SteepnessGrowsThroughTheEpisode) {
  EXPECT_DOUBLE_EQ(SigmoidSteepness(5.0, 0.0, 5000.0), 5.0);
  EXPECT_DOUBLE_EQ(SigmoidSteepness(5.0, 2500.0, 5000.0), 7.5);
  EXPECT_DOUBLE_EQ(SigmoidSteepness(5.0, 5000.0, 5000.0), 10.0);
  // The same error earns less later (the sigmoid sharpens); a zero error always earns Psi / 2.
  const DockingRewardWeights weights;
  DockingRewardInputs in;
  in.episode_duration = 5000.0;
  in.attitude_error = 0.2;
  in.position_error = 40.0;
  double previous_attitude = 1e300, previous_position = 1e300;
  for (double t : {0.0, 1000.0, 2500.0, 4999.0}) {
    in.time_in_episode = t;
    const DockingRewardTerms terms = ComputeDockingReward(weights, in);
    EXPECT_LT(terms.attitude, previous_attitude);
    EXPECT_LT(terms.position, previous_position);
    previous_attitude = terms.attitude;
    previous_position = terms.position;
  }
  // At t = 0: 100 / (1 + e^1) and at t = T: 100 / (1 + e^2).
  in.time_in_episode = 0.0;
  EXPECT_NEAR(ComputeDockingReward(weights, in).attitude, 26.894142136999513, 1e-12);
  in.time_in_episode = 5000.0;
  EXPECT_NEAR(ComputeDockingReward(weights, in).attitude, 11.920292202211755, 1e-12);
  in.attitude_error = 0.0;
  in.position_error = 0.0;
  const DockingRewardTerms at_goal = ComputeDockingReward(weights, in);
  EXPECT_DOUBLE_EQ(at_goal.attitude, 50.0);
  EXPECT_DOUBLE_EQ(at_goal.position, 5.0);
  // Far errors give a bonus that vanishes without overflow.
  EXPECT_EQ(SigmoidBonus(10.0, 0.06, 1e6), 0.0);
  EXPECT_GT(SigmoidBonus(10.0, 0.03, 117.0), 0.25);  // the farthest start still sees the bonus
}

TEST(DockingReward, TrackingTermsVanishWhenTheAgentFollowsTheReference) {
  DockingRewardInputs in = FixedInputs();
  in.agent = in.reference;
  const DockingRewardTerms t = ComputeDockingReward(DockingRewardWeights(), in);
  EXPECT_EQ(t.tracking_position_rate, 0.0);
  EXPECT_EQ(t.tracking_velocity_rate, 0.0);
  EXPECT_EQ(t.tracking_quaternion_rate, 0.0);
  EXPECT_EQ(t.tracking_angular_acceleration, 0.0);
  // And each group is penalised on its own: a deviation in one group moves only its term.
  in.agent.angular_acceleration.x() += 1e-3;
  const DockingRewardTerms one = ComputeDockingReward(DockingRewardWeights(), in);
  EXPECT_EQ(one.tracking_position_rate, 0.0);
  EXPECT_EQ(one.tracking_quaternion_rate, 0.0);
  // -50 (1e-3 / 0.05)^2
  EXPECT_NEAR(one.tracking_angular_acceleration, -50.0 * 4e-4, 1e-15);
}

TEST(DockingReward, TrackingPenaltyIsQuadraticThenLinear) {
  EXPECT_EQ(TrackingPenalty(0.0), 0.0);
  EXPECT_DOUBLE_EQ(TrackingPenalty(0.5), 0.25);
  EXPECT_DOUBLE_EQ(TrackingPenalty(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(TrackingPenalty(3.0), 5.0);
  EXPECT_DOUBLE_EQ(TrackingPenalty(-30.0), 59.0);
  // Continuous slope at the joint: (f(1 + h) - f(1 - h)) / 2h = 2.
  const double h = 1e-6;
  EXPECT_NEAR((TrackingPenalty(1.0 + h) - TrackingPenalty(1.0 - h)) / (2.0 * h), 2.0, 1e-6);
  // In the reward: a quaternion-vector rate error of 0.05 / s is 10 scale units: 5 (2 * 10 - 1).
  DockingRewardInputs in = FixedInputs();
  in.agent = in.reference;
  in.agent.quaternion_vector_rate.y() += 0.05;
  EXPECT_NEAR(ComputeDockingReward(DockingRewardWeights(), in).tracking_quaternion_rate, -95.0, 1e-9);
}

TEST(DockingReward, ImpulseIsChargedPerNewtonSecond) {
  DockingRewardInputs in = FixedInputs();
  in.impulse = 3.5;  // [N s]
  EXPECT_EQ(ComputeDockingReward(DockingRewardWeights(), in).impulse, 0.0);  // off by default
  DockingRewardWeights w;
  w.impulse = 2.0;
  const DockingRewardTerms t = ComputeDockingReward(w, in);
  EXPECT_DOUBLE_EQ(t.impulse, -7.0);
  EXPECT_NEAR(t.total, ComputeDockingReward(DockingRewardWeights(), in).total - 7.0, 1e-12);
}

TEST(DockingReward, PenaltySaturationBoundsTheStepPenalties) {
  DockingRewardWeights w;
  w.penalty_saturation = 50.0;
  const DockingRewardInputs in = FixedInputs();
  const DockingRewardTerms raw = ComputeDockingReward(DockingRewardWeights(), in);
  const DockingRewardTerms t = ComputeDockingReward(w, in);
  EXPECT_EQ(raw.saturation, 0.0);
  // Penalties P = -23.8 - 1.25 - 0.9 - 0.2 - 0.03125 - 5 - 8e-4 = -31.18205; -50 tanh(P / -50).
  const double p = -23.8 - 1.25 - 0.9 - 0.2 - 0.03125 - 5.0 - 8e-4;
  const double saturated = -50.0 * std::tanh(-p / 50.0);
  EXPECT_NEAR(t.saturation, saturated - p, 1e-12);
  EXPECT_GT(t.saturation, 0.0);
  EXPECT_NEAR(t.total, raw.total + saturated - p, 1e-12);
  // The raw terms are reported as they are; the bonuses and the end terms are not saturated.
  EXPECT_EQ(t.control, raw.control);
  EXPECT_EQ(t.attitude, raw.attitude);
  // A thrashing step: a huge penalty is held above -50.
  DockingRewardInputs wild = in;
  wild.slosh_force = Eigen::Vector3d(30.0, 0.0, 0.0);  // -4 500
  const DockingRewardTerms bounded = ComputeDockingReward(w, wild);
  const double penalties = bounded.control + bounded.slosh_force + bounded.slosh_torque +
                           bounded.tracking_position_rate + bounded.tracking_velocity_rate +
                           bounded.tracking_quaternion_rate + bounded.tracking_angular_acceleration;
  EXPECT_LT(penalties, -4500.0);
  EXPECT_GE(penalties + bounded.saturation, -50.0);
  // Small penalties pass nearly unchanged: -1 -> -0.99987.
  EXPECT_NEAR(-50.0 * std::tanh(1.0 / 50.0), -1.0, 2e-4);
}

TEST(DockingReward, EpisodeEndsAddTheBonusOrThePenalty) {
  const DockingRewardWeights weights;
  DockingRewardInputs in = FixedInputs();
  const DockingRewardTerms running = ComputeDockingReward(weights, in);
  in.end = DockingStepEnd::kDocked;
  const DockingRewardTerms docked = ComputeDockingReward(weights, in);
  EXPECT_EQ(docked.terminal, 10000.0);
  EXPECT_NEAR(docked.total, running.total + 10000.0, 1e-9);
  in.end = DockingStepEnd::kFailed;
  const DockingRewardTerms failed = ComputeDockingReward(weights, in);
  EXPECT_EQ(failed.terminal, -10000.0);
  EXPECT_NEAR(failed.total, running.total - 10000.0, 1e-9);
  // Zero end terms give the paper's eqs. 15-16 exactly.
  DockingRewardWeights paper = weights;
  paper.docking_bonus = paper.failure_penalty = 0.0;
  EXPECT_EQ(ComputeDockingReward(paper, in).total, running.total);
  // Both outweigh the discounted stream of the largest per-step bonus, Psi1/2 + Psi2/2, at
  // gamma 0.99: docking beats loitering and every failure is worse than both.
  const double stream = (weights.attitude_bonus + weights.position_bonus) / 2.0 / (1.0 - 0.99);
  EXPECT_GT(weights.docking_bonus, stream);
  EXPECT_GT(weights.failure_penalty, stream);
}

TEST(DockingReward, MeanRatesAreStepDifferences) {
  KinematicSample a, b;
  a.position = Eigen::Vector3d(10.0, -50.0, 2.0);
  b.position = Eigen::Vector3d(10.2, -49.0, 2.0);
  a.velocity = Eigen::Vector3d(0.02, 0.1, 0.0);
  b.velocity = Eigen::Vector3d(0.02, 0.1, -0.01);
  a.quaternion_vector = Eigen::Vector3d(0.1, 0.0, 0.0);
  b.quaternion_vector = Eigen::Vector3d(0.09, 0.01, 0.0);
  a.relative_rate = Eigen::Vector3d(0.0, 0.0, 0.002);
  b.relative_rate = Eigen::Vector3d(0.001, 0.0, 0.0);
  const RateGroups r = MeanRates(a, b, 10.0);
  EXPECT_LT((r.position_rate - Eigen::Vector3d(0.02, 0.1, 0.0)).norm(), 1e-15);
  EXPECT_LT((r.velocity_rate - Eigen::Vector3d(0.0, 0.0, -1e-3)).norm(), 1e-17);
  EXPECT_LT((r.quaternion_vector_rate - Eigen::Vector3d(-1e-3, 1e-3, 0.0)).norm(), 1e-17);
  EXPECT_LT((r.angular_acceleration - Eigen::Vector3d(1e-4, 0.0, -2e-4)).norm(), 1e-18);
}

TEST(DockingReward, ReferenceStepMeansAreMeansOfTheExactDerivatives) {
  // The attitude reference's step mean (two samples) equals the time average of its analytic
  // derivative over the step (Simpson quadrature on a fine grid): the mapping of eq. 16.
  mpc::AttitudeReference attitude{mpc::AttitudeTrackerSpec()};
  attitude.Plan(0.0, Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(0.004, 0.0, -0.003));
  mpc::Vector6 s_hat = mpc::Vector6::Zero();
  const double t0 = 4.0, dt = 1.0;
  const RateGroups mean = MeanRates(ReferenceKinematics(s_hat, attitude.Evaluate(t0)),
                                    ReferenceKinematics(s_hat, attitude.Evaluate(t0 + dt)), dt);
  const int n = 200;
  Eigen::Vector3d qvec_rate = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const mpc::AttitudeReferenceSample s = attitude.Evaluate(t0 + dt * i / n);
    qvec_rate += w * s.quaternion_vector_rate;
    accel += w * s.theta_ddot;
  }
  qvec_rate /= 3.0 * n;
  accel /= 3.0 * n;
  EXPECT_LT((mean.quaternion_vector_rate - qvec_rate).norm(), 1e-12);
  EXPECT_LT((mean.angular_acceleration - accel).norm(), 1e-12);
}

TEST(DockingReward, KinematicSamplesFollowTheFrameConventions) {
  const double n = 1.0831e-3;
  const Eigen::Quaterniond q_ref = dynamics::DockingAttitude();
  const Eigen::Vector3d axis = Eigen::Vector3d(0.0, 0.6, 0.8);
  dynamics::TankerState state;
  state.r_rsw = Eigen::Vector3d(5.0, -40.0, 1.0);
  state.v_rsw = Eigen::Vector3d(0.0, 0.03, 0.0);
  state.q_rsw_body = q_ref * math::QuatFromAxisAngle(axis, 0.1);
  // Holding the attitude in RSW plus a small relative spin about body x.
  state.w_body = dynamics::RswHoldingRate(state.q_rsw_body, n) + Eigen::Vector3d(1e-3, 0.0, 0.0);
  const KinematicSample s = AgentKinematics(state, q_ref, n);
  EXPECT_EQ(s.position, state.r_rsw);
  EXPECT_EQ(s.velocity, state.v_rsw);
  EXPECT_LT((s.quaternion_vector - std::sin(0.05) * axis).norm(), 1e-15);
  EXPECT_LT((s.relative_rate - Eigen::Vector3d(1e-3, 0.0, 0.0)).norm(), 1e-15);
  // The reference side: position and velocity from s_hat, w_rel from theta_hat'.
  mpc::Vector6 s_hat;
  s_hat << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;
  mpc::AttitudeReferenceSample a;
  a.quaternion_vector = Eigen::Vector3d(0.01, 0.02, 0.03);
  a.theta_dot = Eigen::Vector3d(-1e-3, 0.0, 2e-3);
  const KinematicSample r = ReferenceKinematics(s_hat, a);
  EXPECT_EQ(r.position, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(r.velocity, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(r.quaternion_vector, a.quaternion_vector);
  EXPECT_EQ(r.relative_rate, a.theta_dot);
}

TEST(DockingReward, TermNamesMatchTheWrittenOrder) {
  const std::vector<std::string>& names = DockingRewardTermNames();
  ASSERT_EQ(static_cast<int>(names.size()), kDockingRewardTermCount);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const std::string& name : names) EXPECT_EQ(name.rfind("reward_", 0), 0u) << name;
  const DockingRewardTerms t = ComputeDockingReward(DockingRewardWeights(), FixedInputs());
  double out[kDockingRewardTermCount];
  WriteDockingRewardTerms(t, out);
  const double expected[] = {t.control, t.impulse, t.attitude, t.position, t.slosh_force, t.slosh_torque,
                             t.tracking_position_rate, t.tracking_velocity_rate,
                             t.tracking_quaternion_rate, t.tracking_angular_acceleration,
                             t.approach, t.time, t.terminal, t.saturation};
  const char* expected_names[] = {"reward_control", "reward_impulse", "reward_attitude", "reward_position",
                                  "reward_slosh_force", "reward_slosh_torque",
                                  "reward_tracking_position_rate", "reward_tracking_velocity_rate",
                                  "reward_tracking_quaternion_rate",
                                  "reward_tracking_angular_acceleration", "reward_approach", "reward_time",
                                  "reward_terminal", "reward_saturation"};
  double sum = 0.0;
  for (int i = 0; i < kDockingRewardTermCount; ++i) {
    EXPECT_EQ(out[i], expected[i]) << i;
    EXPECT_EQ(names[i], expected_names[i]);
    sum += out[i];
  }
  EXPECT_NEAR(sum, t.total, 1e-12);
}

// The InputError message of ValidateDockingRewardWeights for `weights`, or "" if valid.
std::string ValidationMessage(const DockingRewardWeights& weights) {
  try {
    ValidateDockingRewardWeights(weights);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DockingReward, ValidationNamesTheFieldAndTheRange) {
  EXPECT_EQ(ValidationMessage(DockingRewardWeights()), "");
  DockingRewardWeights w;
  w.action(3) = -1.0;
  EXPECT_EQ(ValidationMessage(w), "field 'reward.action[3]' = -1 is out of range: allowed >= 0");
  w = DockingRewardWeights();
  w.attitude_steepness = 0.0;
  EXPECT_EQ(ValidationMessage(w), "field 'reward.attitude_steepness' = 0 is out of range: allowed > 0");
  w = DockingRewardWeights();
  w.position_steepness = -0.1;
  EXPECT_NE(ValidationMessage(w).find("reward.position_steepness"), std::string::npos);
  w = DockingRewardWeights();
  w.slosh_torque = std::nan("");
  EXPECT_EQ(ValidationMessage(w), "field 'reward.slosh_torque' = nan is out of range: allowed >= 0");
  w = DockingRewardWeights();
  w.tracking_angular_acceleration = -50.0;
  EXPECT_NE(ValidationMessage(w).find("reward.tracking_angular_acceleration"), std::string::npos);
  w = DockingRewardWeights();
  w.attitude_bonus = -100.0;
  EXPECT_NE(ValidationMessage(w).find("reward.attitude_bonus"), std::string::npos);
  w = DockingRewardWeights();
  w.tracking_scale_quaternion_rate = 0.0;
  EXPECT_EQ(ValidationMessage(w),
            "field 'reward.tracking_scale_quaternion_rate' = 0 is out of range: allowed > 0");
  w = DockingRewardWeights();
  w.failure_penalty = -1.0;
  EXPECT_EQ(ValidationMessage(w), "field 'reward.failure_penalty' = -1 is out of range: allowed >= 0");
  w = DockingRewardWeights();
  w.shaping_discount = 1.5;
  EXPECT_EQ(ValidationMessage(w), "field 'reward.shaping_discount' = 1.5 is out of range: allowed (0, 1]");
  w = DockingRewardWeights();
  w.time_penalty = -1.0;
  EXPECT_NE(ValidationMessage(w).find("reward.time_penalty"), std::string::npos);
  w = DockingRewardWeights();
  w.docking_time_bonus = std::nan("");
  EXPECT_NE(ValidationMessage(w).find("reward.docking_time_bonus"), std::string::npos);
}

TEST(DockingReward, UnknownBonusFormIsRejectedWithTheChoices) {
  const ConfigNode root = ConfigNode::Parse("reward:\n  bonus_form: hover\n", "test");
  DockingRewardWeights w;
  try {
    ReadDockingRewardWeights(root, &w);
    FAIL() << "accepted bonus_form hover";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reward.bonus_form"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("potential"), std::string::npos) << e.what();
  }
}

// The shaped bonuses, the time cost and the time bonus against numbers worked by hand.
TEST(DockingReward, ShapedBonusesTimeCostAndTimeBonusEqualTheHandComputation) {
  DockingRewardWeights w;
  w.bonus_form = DockingBonusForm::kPotential;
  w.shaping_discount = 0.99;
  w.time_penalty = 1.0;
  w.docking_time_bonus = 5000.0;
  DockingRewardInputs in = FixedInputs();
  in.previous_attitude_error = 0.25;
  in.previous_position_error = 40.1;
  in.previous_time_in_episode = 999.0;
  const DockingRewardTerms t = ComputeDockingReward(w, in);
  // Phi(s') = 23.14752165009823 and 1.915453485614675 (the per-step values of the test above);
  // Phi(s): k = 5 (1 + 999 / 5000) = 5.999, 100 / (1 + exp(5.999 * 0.25)) = 18.24628133797339;
  // k = 0.03 * 1.1998 = 0.035994, 10 / (1 + exp(0.035994 * 40.1)) = 1.9102566522514284.
  EXPECT_NEAR(t.attitude, 0.99 * 23.14752165009823 - 18.24628133797339, 1e-12);  // 4.66977
  EXPECT_NEAR(t.position, 0.99 * 1.915453485614675 - 1.9102566522514284, 1e-12);  // -0.01396
  EXPECT_EQ(t.time, -1.0);
  EXPECT_EQ(t.terminal, 0.0);
  // The other terms are those of the per-step form.
  const DockingRewardTerms literal = ComputeDockingReward(DockingRewardWeights(), in);
  EXPECT_EQ(t.control, literal.control);
  EXPECT_EQ(t.tracking_quaternion_rate, literal.tracking_quaternion_rate);
  EXPECT_EQ(literal.time, 0.0);
  // Docked at t = 1000 of 5000 s: 10 000 + 5000 (1 - 0.2) = 14 000; at the time limit only 10 000.
  in.end = DockingStepEnd::kDocked;
  EXPECT_NEAR(ComputeDockingReward(w, in).terminal, 14000.0, 1e-9);
  // Inside the precision envelope as well: + precision_bonus x score.
  w.precision_bonus = 2500.0;
  in.precision_score = 0.4;
  EXPECT_NEAR(ComputeDockingReward(w, in).terminal, 15000.0, 1e-9);
  in.precision_score = 0.0;
  in.time_in_episode = in.episode_duration;
  EXPECT_NEAR(ComputeDockingReward(w, in).terminal, 10000.0, 1e-9);
  in.end = DockingStepEnd::kFailed;
  EXPECT_EQ(ComputeDockingReward(w, in).terminal, -10000.0);
}

TEST(DockingReward, ApproachShapingEqualsTheHandComputation) {
  DockingRewardWeights w;
  w.approach_potential = 10.0;
  DockingRewardInputs in = FixedInputs();
  in.lateral_offset = 0.5;
  in.previous_position_error = 40.1;
  in.previous_lateral_offset = 0.6;
  // Phi_d(s') = -10 (40 + 2 x 0.5) = -410, Phi_d(s) = -10 (40.1 + 1.2) = -413, undiscounted:
  // -410 + 413 = 3.
  EXPECT_NEAR(ComputeDockingReward(w, in).approach, 3.0, 1e-12);
  EXPECT_EQ(ComputeDockingReward(DockingRewardWeights(), in).approach, 0.0);
}

TEST(DockingReward, ContactPrecisionScoreIsOneMinusTheMeanErrorRatio) {
  const dynamics::ContactEnvelope b = dynamics::PrecisionEnvelope();  // 0.05 m, 0.02, 0.01 m/s, 0.5 deg, 0.05 deg/s
  dynamics::DockingErrors e;
  EXPECT_DOUBLE_EQ(ContactPrecisionScore(b, e), 1.0);
  e.lateral_misalignment = 0.02;         // 0.4
  e.closing_speed = 0.014;               // 0.7
  e.lateral_speed = 0.002;               // 0.2
  e.attitude = 0.25 * M_PI / 180.0;      // 0.5
  e.rate = 0.2 * M_PI / 180.0;           // 4 -> 1 (capped)
  EXPECT_NEAR(ContactPrecisionScore(b, e), 1.0 - (0.4 + 0.7 + 0.2 + 0.5 + 1.0) / 5.0, 1e-12);  // 0.44
}

// Over an undiscounted episode the shaping telescopes to Phi(end) - Phi(start), whatever the
// path; a state held still earns exactly -(1 - gamma) Phi per step.
TEST(DockingReward, ShapingSumsToThePotentialDifferenceAndPaysNothingForStandingStill) {
  DockingRewardWeights w;
  w.bonus_form = DockingBonusForm::kPotential;
  w.shaping_discount = 1.0;
  const double duration = 5000.0;
  double attitude = 0.5, position = 90.0, time = 0.0, shaping = 0.0;
  const Eigen::Vector2d start = BonusPotential(w, attitude, position, time, duration);
  for (int k = 0; k < 700; ++k) {
    DockingRewardInputs in;
    in.episode_duration = duration;
    in.previous_attitude_error = attitude;
    in.previous_position_error = position;
    in.previous_time_in_episode = time;
    // An irregular path: errors that fall, rise and fall again.
    attitude = std::abs(0.5 * std::cos(0.01 * k) + 0.05 * std::sin(0.3 * k));
    position = std::max(0.0, 90.0 - 0.13 * k + 3.0 * std::sin(0.05 * k));
    time += 1.0;
    in.attitude_error = attitude;
    in.position_error = position;
    in.time_in_episode = time;
    const DockingRewardTerms t = ComputeDockingReward(w, in);
    shaping += t.attitude + t.position;
  }
  const Eigen::Vector2d end = BonusPotential(w, attitude, position, time, duration);
  EXPECT_NEAR(shaping, end.sum() - start.sum(), 1e-9);

  // Standing still at the port (errors 0, where the steepness does not matter): the per-step
  // form pays Psi1 / 2 + Psi2 / 2 = 55 every step, the shaping -(1 - 0.99) 55 = -0.55.
  DockingRewardInputs still;
  still.time_in_episode = 101.0;
  still.previous_time_in_episode = 100.0;
  still.episode_duration = duration;
  EXPECT_NEAR(ComputeDockingReward(DockingRewardWeights(), still).total, 55.0, 1e-12);
  w.shaping_discount = 0.99;
  const DockingRewardTerms t = ComputeDockingReward(w, still);
  EXPECT_NEAR(t.attitude + t.position, -0.55, 1e-12);
}

TEST(DockingReward, YamlRoundTripsEveryField) {
  DockingRewardWeights w;
  w.action << 1.0 / 3.0, 2.5, 0.0, 1e-7, 10.0, 7.25;
  w.attitude_bonus = 90.1;
  w.position_bonus = 0.1 + 0.2;
  w.attitude_steepness = 4.75;
  w.position_steepness = 0.0375;
  w.slosh_force = 2.0 / 7.0;
  w.slosh_torque = 11.0;
  w.tracking_position_rate = 1.5;
  w.tracking_velocity_rate = 9.0;
  w.tracking_quaternion_rate = 6.0;
  w.tracking_angular_acceleration = 49.5;
  w.tracking_scale_position_rate = 0.1 / 3.0;
  w.tracking_scale_velocity_rate = 1e-3;
  w.tracking_scale_quaternion_rate = 2.0;
  w.tracking_scale_angular_acceleration = 0.07;
  w.docking_bonus = 1234.5;
  w.failure_penalty = 0.0;
  w.penalty_saturation = 12.5;
  w.impulse = 0.75;
  w.bonus_form = DockingBonusForm::kPotential;
  w.shaping_discount = 0.995;
  w.docking_time_bonus = 1.0 / 7.0;
  w.time_penalty = 0.3;
  w.approach_potential = 2.5;
  w.precision_bonus = 333.25;
  const std::string yaml = DockingRewardWeightsToYaml(w);
  const ConfigNode root = ConfigNode::Parse(yaml, "test");
  DockingRewardWeights back;
  ReadDockingRewardWeights(root, &back);
  root.RequireAllKeysUsed();
  EXPECT_EQ(back.action, w.action);
  EXPECT_EQ(back.attitude_bonus, w.attitude_bonus);
  EXPECT_EQ(back.position_bonus, w.position_bonus);
  EXPECT_EQ(back.attitude_steepness, w.attitude_steepness);
  EXPECT_EQ(back.position_steepness, w.position_steepness);
  EXPECT_EQ(back.slosh_force, w.slosh_force);
  EXPECT_EQ(back.slosh_torque, w.slosh_torque);
  EXPECT_EQ(back.tracking_position_rate, w.tracking_position_rate);
  EXPECT_EQ(back.tracking_velocity_rate, w.tracking_velocity_rate);
  EXPECT_EQ(back.tracking_quaternion_rate, w.tracking_quaternion_rate);
  EXPECT_EQ(back.tracking_angular_acceleration, w.tracking_angular_acceleration);
  EXPECT_EQ(back.tracking_scale_position_rate, w.tracking_scale_position_rate);
  EXPECT_EQ(back.tracking_scale_velocity_rate, w.tracking_scale_velocity_rate);
  EXPECT_EQ(back.tracking_scale_quaternion_rate, w.tracking_scale_quaternion_rate);
  EXPECT_EQ(back.tracking_scale_angular_acceleration, w.tracking_scale_angular_acceleration);
  EXPECT_EQ(back.docking_bonus, w.docking_bonus);
  EXPECT_EQ(back.failure_penalty, w.failure_penalty);
  EXPECT_EQ(back.penalty_saturation, w.penalty_saturation);
  EXPECT_EQ(back.bonus_form, w.bonus_form);
  EXPECT_EQ(back.shaping_discount, w.shaping_discount);
  EXPECT_EQ(back.docking_time_bonus, w.docking_time_bonus);
  EXPECT_EQ(back.time_penalty, w.time_penalty);
  EXPECT_EQ(back.approach_potential, w.approach_potential);
  EXPECT_EQ(back.precision_bonus, w.precision_bonus);
  EXPECT_EQ(back.impulse, w.impulse);
  EXPECT_EQ(DockingRewardWeightsToYaml(back), yaml);
}

TEST(DockingReward, ConfigReadingKeepsDefaultsAndRejectsBadValues) {
  // Absent section: Table IV defaults.
  DockingRewardWeights w;
  ReadDockingRewardWeights(ConfigNode::Parse("other: 1\n", "test"), &w);
  EXPECT_EQ(w.action, (Eigen::Matrix<double, 6, 1>::Constant(10.0)));
  EXPECT_EQ(w.slosh_force, 5.0);
  // Partial section: only the given keys change.
  ReadDockingRewardWeights(ConfigNode::Parse("reward:\n  slosh_force: 2\n", "test"), &w);
  EXPECT_EQ(w.slosh_force, 2.0);
  EXPECT_EQ(w.slosh_torque, 10.0);
  // A wrong-length action and an out-of-range value name their field.
  try {
    ReadDockingRewardWeights(ConfigNode::Parse("reward:\n  action: [1, 2, 3]\n", "test"), &w);
    ADD_FAILURE() << "no error for a 3-entry action";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reward.action"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadDockingRewardWeights(ConfigNode::Parse("reward:\n  position_steepness: 0\n", "test"), &w),
               InputError);
}

}  // namespace
}  // namespace sloshdock::tasks
