#include "sloshdock/tasks/docking_reward.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::tasks {

const char* ToString(DockingBonusForm form) {
  return form == DockingBonusForm::kPerStep ? "per_step" : "potential";
}

namespace {

// The fields of the `reward` section, in the order of the task configs.
template <class Fields>
void VisitRewardFields(Fields& f, DockingRewardWeights& w) {
  f.Section("reward", [&] {
    f.List("action", w.action.data(), 6, Allowed::NonNegative());
    f.Number("attitude_bonus", &w.attitude_bonus, Allowed::NonNegative());
    f.Number("position_bonus", &w.position_bonus, Allowed::NonNegative());
    f.Number("attitude_steepness", &w.attitude_steepness, Allowed::Positive());
    f.Number("position_steepness", &w.position_steepness, Allowed::Positive());
    f.Number("slosh_force", &w.slosh_force, Allowed::NonNegative());
    f.Number("slosh_torque", &w.slosh_torque, Allowed::NonNegative());
    f.Number("tracking_position_rate", &w.tracking_position_rate, Allowed::NonNegative());
    f.Number("tracking_velocity_rate", &w.tracking_velocity_rate, Allowed::NonNegative());
    f.Number("tracking_quaternion_rate", &w.tracking_quaternion_rate, Allowed::NonNegative());
    f.Number("tracking_angular_acceleration", &w.tracking_angular_acceleration, Allowed::NonNegative());
    f.Number("tracking_scale_position_rate", &w.tracking_scale_position_rate, Allowed::Positive());
    f.Number("tracking_scale_velocity_rate", &w.tracking_scale_velocity_rate, Allowed::Positive());
    f.Number("tracking_scale_quaternion_rate", &w.tracking_scale_quaternion_rate, Allowed::Positive());
    f.Number("tracking_scale_angular_acceleration", &w.tracking_scale_angular_acceleration, Allowed::Positive());
    f.Number("docking_bonus", &w.docking_bonus, Allowed::NonNegative());
    f.Number("failure_penalty", &w.failure_penalty, Allowed::NonNegative());
    f.Number("penalty_saturation", &w.penalty_saturation, Allowed::NonNegative());
    f.Number("impulse", &w.impulse, Allowed::NonNegative());
    f.Choice("bonus_form", &w.bonus_form,
             {{"per_step", DockingBonusForm::kPerStep}, {"potential", DockingBonusForm::kPotential}});
    f.Number("shaping_discount", &w.shaping_discount, Allowed::InLeftOpen(0.0, 1.0));
    f.Number("docking_time_bonus", &w.docking_time_bonus, Allowed::NonNegative());
    f.Number("time_penalty", &w.time_penalty, Allowed::NonNegative());
    f.Number("approach_potential", &w.approach_potential, Allowed::NonNegative());
    f.Number("precision_bonus", &w.precision_bonus, Allowed::NonNegative());
  });
}

constexpr auto kRewardFields = [](auto& f, DockingRewardWeights& w) { VisitRewardFields(f, w); };

}  // namespace

void PinPreShapingRewardDefaults(DockingRewardWeights* w) {
  w->bonus_form = DockingBonusForm::kPerStep;
  w->docking_time_bonus = 0.0;
  w->time_penalty = 0.0;
  w->approach_potential = 0.0;
  w->precision_bonus = 0.0;
}

void ValidateDockingRewardWeights(const DockingRewardWeights& weights) {
  ValidateSpecFields(weights, kRewardFields);
}

void ReadDockingRewardWeights(const ConfigNode& root, DockingRewardWeights* w) {
  ReadSpecFields(root, w, kRewardFields);
  ValidateDockingRewardWeights(*w);
}

std::string DockingRewardWeightsToYaml(const DockingRewardWeights& weights) {
  return SpecFieldsToYaml(weights, kRewardFields, NumberStyle::kShortest);
}

KinematicSample AgentKinematics(const dynamics::TankerState& state, const Eigen::Quaterniond& q_ref,
                                double mean_motion) {
  KinematicSample s;
  s.position = state.r_rsw;
  s.velocity = state.v_rsw;
  s.quaternion_vector = mpc::QuaternionErrorVector(q_ref, state.q_rsw_body);
  s.relative_rate = dynamics::BodyRateRelativeToRsw(math::RotationMatrix(state.q_rsw_body.normalized()),
                                                    state.w_body, mean_motion);
  return s;
}

KinematicSample ReferenceKinematics(const mpc::Vector6& s_hat, const mpc::AttitudeReferenceSample& attitude) {
  KinematicSample s;
  s.position = s_hat.head<3>();
  s.velocity = s_hat.tail<3>();
  s.quaternion_vector = attitude.quaternion_vector;
  s.relative_rate = attitude.theta_dot;
  return s;
}

RateGroups MeanRates(const KinematicSample& start, const KinematicSample& end, double dt) {
  SLOSHDOCK_ASSERT(dt > 0.0, "MeanRates needs a positive step");
  const double inv = 1.0 / dt;
  RateGroups r;
  r.position_rate = (end.position - start.position) * inv;
  r.velocity_rate = (end.velocity - start.velocity) * inv;
  r.quaternion_vector_rate = (end.quaternion_vector - start.quaternion_vector) * inv;
  r.angular_acceleration = (end.relative_rate - start.relative_rate) * inv;
  return r;
}

double ContactPrecisionScore(const dynamics::ContactEnvelope& b, const dynamics::DockingErrors& e) {
  const double ratios[] = {e.lateral_misalignment / b.lateral_misalignment, e.closing_speed / b.closing_speed,
                           e.lateral_speed / b.lateral_speed, e.attitude / (b.attitude_deg * M_PI / 180.0),
                           e.rate / (b.rate_deg * M_PI / 180.0)};
  double sum = 0.0;
  for (double r : ratios) sum += std::clamp(r, 0.0, 1.0);
  return 1.0 - sum / 5.0;
}

double SigmoidSteepness(double k0, double time_in_episode, double episode_duration) {
  SLOSHDOCK_ASSERT(episode_duration > 0.0, "the episode duration must be positive");
  return k0 * (1.0 + time_in_episode / episode_duration);
}

double SigmoidBonus(double bonus, double steepness, double error) {
  // 1 / (1 + e^z) = e^-z / (1 + e^-z) for z > 0: no overflow of e^z for large errors.
  const double z = steepness * error;
  if (z > 0.0) {
    const double e = portable::Exp(-z);
    return bonus * e / (1.0 + e);
  }
  return bonus / (1.0 + portable::Exp(z));
}

Eigen::Vector2d BonusPotential(const DockingRewardWeights& w, double attitude_error, double position_error,
                               double time_in_episode, double episode_duration) {
  return Eigen::Vector2d(
      SigmoidBonus(w.attitude_bonus, SigmoidSteepness(w.attitude_steepness, time_in_episode, episode_duration),
                   attitude_error),
      SigmoidBonus(w.position_bonus, SigmoidSteepness(w.position_steepness, time_in_episode, episode_duration),
                   position_error));
}

DockingRewardTerms ComputeDockingReward(const DockingRewardWeights& w, const DockingRewardInputs& in) {
  DockingRewardTerms t;
  // Eq. 15: control effort, the two growing-steepness sigmoid bonuses, slosh penalties.
  t.control = -in.action.cwiseAbs2().dot(w.action);
  t.impulse = -w.impulse * in.impulse;
  const Eigen::Vector2d bonus =
      BonusPotential(w, in.attitude_error, in.position_error, in.time_in_episode, in.episode_duration);
  if (w.bonus_form == DockingBonusForm::kPerStep) {
    t.attitude = bonus(0);
    t.position = bonus(1);
  } else {
    // Shaping: gamma Phi(s') - Phi(s), per bonus.
    const Eigen::Vector2d before = BonusPotential(w, in.previous_attitude_error, in.previous_position_error,
                                                  in.previous_time_in_episode, in.episode_duration);
    t.attitude = w.shaping_discount * bonus(0) - before(0);
    t.position = w.shaping_discount * bonus(1) - before(1);
  }
  if (w.approach_potential > 0.0) {
    const double phi = -w.approach_potential * (in.position_error + 2.0 * in.lateral_offset);
    const double phi_before =
        -w.approach_potential * (in.previous_position_error + 2.0 * in.previous_lateral_offset);
    // Undiscounted (gamma 1): Phi_d <= 0, so a discount would pay (1 - gamma) |Phi_d| per step
    // for staying far out.
    t.approach = phi - phi_before;
  }
  t.time = -w.time_penalty;
  t.slosh_force = -w.slosh_force * in.slosh_force.squaredNorm();
  t.slosh_torque = -w.slosh_torque * in.slosh_torque.squaredNorm();
  // Eq. 16: the weighted error between the reference's and the agent's step-mean rates, each
  // group divided by its scale.
  if (in.tracking) {
    const auto scaled = [](const Eigen::Vector3d& reference, const Eigen::Vector3d& agent, double scale) {
      double sum = 0.0;
      for (int i = 0; i < 3; ++i) sum += TrackingPenalty((reference[i] - agent[i]) / scale);
      return sum;
    };
    t.tracking_position_rate = -w.tracking_position_rate *
        scaled(in.reference.position_rate, in.agent.position_rate, w.tracking_scale_position_rate);
    t.tracking_velocity_rate = -w.tracking_velocity_rate *
        scaled(in.reference.velocity_rate, in.agent.velocity_rate, w.tracking_scale_velocity_rate);
    t.tracking_quaternion_rate = -w.tracking_quaternion_rate *
        scaled(in.reference.quaternion_vector_rate, in.agent.quaternion_vector_rate,
               w.tracking_scale_quaternion_rate);
    t.tracking_angular_acceleration = -w.tracking_angular_acceleration *
        scaled(in.reference.angular_acceleration, in.agent.angular_acceleration,
               w.tracking_scale_angular_acceleration);
  }
  if (w.penalty_saturation > 0.0) {
    const double penalties = t.control + t.impulse + t.slosh_force + t.slosh_torque + t.tracking_position_rate +
                             t.tracking_velocity_rate + t.tracking_quaternion_rate +
                             t.tracking_angular_acceleration;
    const double s = w.penalty_saturation;
    t.saturation = -s * portable::Tanh(-penalties / s) - penalties;
  }
  if (in.end == DockingStepEnd::kDocked) {
    t.terminal = w.docking_bonus +
                 w.docking_time_bonus * std::max(0.0, 1.0 - in.time_in_episode / in.episode_duration) +
                 w.precision_bonus * in.precision_score;
  }
  if (in.end == DockingStepEnd::kFailed) t.terminal = -w.failure_penalty;
  t.total = t.control + t.impulse + t.attitude + t.position + t.slosh_force + t.slosh_torque +
            t.tracking_position_rate + t.tracking_velocity_rate + t.tracking_quaternion_rate +
            t.tracking_angular_acceleration + t.approach + t.time + t.terminal + t.saturation;
  return t;
}

const std::vector<std::string>& DockingRewardTermNames() {
  static const std::vector<std::string> names = {
      "reward_control",
      "reward_impulse",
      "reward_attitude",
      "reward_position",
      "reward_slosh_force",
      "reward_slosh_torque",
      "reward_tracking_position_rate",
      "reward_tracking_velocity_rate",
      "reward_tracking_quaternion_rate",
      "reward_tracking_angular_acceleration",
      "reward_approach",
      "reward_time",
      "reward_terminal",
      "reward_saturation",
  };
  return names;
}

void WriteDockingRewardTerms(const DockingRewardTerms& t, double* out) {
  out[0] = t.control;
  out[1] = t.impulse;
  out[2] = t.attitude;
  out[3] = t.position;
  out[4] = t.slosh_force;
  out[5] = t.slosh_torque;
  out[6] = t.tracking_position_rate;
  out[7] = t.tracking_velocity_rate;
  out[8] = t.tracking_quaternion_rate;
  out[9] = t.tracking_angular_acceleration;
  out[10] = t.approach;
  out[11] = t.time;
  out[12] = t.terminal;
  out[13] = t.saturation;
}

}  // namespace sloshdock::tasks
