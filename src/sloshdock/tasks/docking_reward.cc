#include "sloshdock/tasks/docking_reward.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::tasks {

const char* ToString(DockingBonusForm form) {
  return form == DockingBonusForm::kPerStep ? "per_step" : "potential";
}

void PinPreShapingRewardDefaults(DockingRewardWeights* w) {
  w->bonus_form = DockingBonusForm::kPerStep;
  w->docking_time_bonus = 0.0;
  w->time_penalty = 0.0;
  w->approach_potential = 0.0;
  w->precision_bonus = 0.0;
}

void ValidateDockingRewardWeights(const DockingRewardWeights& w) {
  for (int i = 0; i < 6; ++i) {
    RequireNonNegative("reward.action[" + std::to_string(i) + "]", w.action(i));
  }
  RequireNonNegative("reward.attitude_bonus", w.attitude_bonus);
  RequireNonNegative("reward.position_bonus", w.position_bonus);
  RequirePositive("reward.attitude_steepness", w.attitude_steepness);
  RequirePositive("reward.position_steepness", w.position_steepness);
  RequireNonNegative("reward.slosh_force", w.slosh_force);
  RequireNonNegative("reward.slosh_torque", w.slosh_torque);
  RequireNonNegative("reward.tracking_position_rate", w.tracking_position_rate);
  RequireNonNegative("reward.tracking_velocity_rate", w.tracking_velocity_rate);
  RequireNonNegative("reward.tracking_quaternion_rate", w.tracking_quaternion_rate);
  RequireNonNegative("reward.tracking_angular_acceleration", w.tracking_angular_acceleration);
  RequirePositive("reward.tracking_scale_position_rate", w.tracking_scale_position_rate);
  RequirePositive("reward.tracking_scale_velocity_rate", w.tracking_scale_velocity_rate);
  RequirePositive("reward.tracking_scale_quaternion_rate", w.tracking_scale_quaternion_rate);
  RequirePositive("reward.tracking_scale_angular_acceleration", w.tracking_scale_angular_acceleration);
  RequireNonNegative("reward.docking_bonus", w.docking_bonus);
  RequireNonNegative("reward.failure_penalty", w.failure_penalty);
  RequireNonNegative("reward.penalty_saturation", w.penalty_saturation);
  RequireNonNegative("reward.impulse", w.impulse);
  if (!(w.shaping_discount > 0.0 && w.shaping_discount <= 1.0)) {
    ThrowOutOfRange("reward.shaping_discount", w.shaping_discount, "(0, 1]");
  }
  RequireNonNegative("reward.docking_time_bonus", w.docking_time_bonus);
  RequireNonNegative("reward.time_penalty", w.time_penalty);
  RequireNonNegative("reward.approach_potential", w.approach_potential);
  RequireNonNegative("reward.precision_bonus", w.precision_bonus);
}

void ReadDockingRewardWeights(const ConfigNode& root, DockingRewardWeights* w) {
  if (root.Has("reward")) {
    const ConfigNode n = root.Child("reward");
    Eigen::VectorXd action = w->action;
    n.ReadVector("action", 6, &action);
    w->action = action;
    n.Read("attitude_bonus", &w->attitude_bonus);
    n.Read("position_bonus", &w->position_bonus);
    n.Read("attitude_steepness", &w->attitude_steepness);
    n.Read("position_steepness", &w->position_steepness);
    n.Read("slosh_force", &w->slosh_force);
    n.Read("slosh_torque", &w->slosh_torque);
    n.Read("tracking_position_rate", &w->tracking_position_rate);
    n.Read("tracking_velocity_rate", &w->tracking_velocity_rate);
    n.Read("tracking_quaternion_rate", &w->tracking_quaternion_rate);
    n.Read("tracking_angular_acceleration", &w->tracking_angular_acceleration);
    n.Read("tracking_scale_position_rate", &w->tracking_scale_position_rate);
    n.Read("tracking_scale_velocity_rate", &w->tracking_scale_velocity_rate);
    n.Read("tracking_scale_quaternion_rate", &w->tracking_scale_quaternion_rate);
    n.Read("tracking_scale_angular_acceleration", &w->tracking_scale_angular_acceleration);
    n.Read("docking_bonus", &w->docking_bonus);
    n.Read("failure_penalty", &w->failure_penalty);
    n.Read("penalty_saturation", &w->penalty_saturation);
    n.Read("impulse", &w->impulse);
    std::string form = ToString(w->bonus_form);
    n.ReadChoice("bonus_form", {"per_step", "potential"}, &form);
    w->bonus_form = form == "per_step" ? DockingBonusForm::kPerStep : DockingBonusForm::kPotential;
    n.Read("shaping_discount", &w->shaping_discount);
    n.Read("docking_time_bonus", &w->docking_time_bonus);
    n.Read("time_penalty", &w->time_penalty);
    n.Read("approach_potential", &w->approach_potential);
    n.Read("precision_bonus", &w->precision_bonus);
  }
  ValidateDockingRewardWeights(*w);
}

std::string DockingRewardWeightsToYaml(const DockingRewardWeights& w) {
  std::ostringstream out;
  out << "reward:\n  action: [";
  for (int i = 0; i < 6; ++i) out << (i ? ", " : "") << FormatNumber(w.action(i));
  out << "]\n"
      << "  attitude_bonus: " << FormatNumber(w.attitude_bonus) << "\n"
      << "  position_bonus: " << FormatNumber(w.position_bonus) << "\n"
      << "  attitude_steepness: " << FormatNumber(w.attitude_steepness) << "\n"
      << "  position_steepness: " << FormatNumber(w.position_steepness) << "\n"
      << "  slosh_force: " << FormatNumber(w.slosh_force) << "\n"
      << "  slosh_torque: " << FormatNumber(w.slosh_torque) << "\n"
      << "  tracking_position_rate: " << FormatNumber(w.tracking_position_rate) << "\n"
      << "  tracking_velocity_rate: " << FormatNumber(w.tracking_velocity_rate) << "\n"
      << "  tracking_quaternion_rate: " << FormatNumber(w.tracking_quaternion_rate) << "\n"
      << "  tracking_angular_acceleration: " << FormatNumber(w.tracking_angular_acceleration) << "\n"
      << "  tracking_scale_position_rate: " << FormatNumber(w.tracking_scale_position_rate) << "\n"
      << "  tracking_scale_velocity_rate: " << FormatNumber(w.tracking_scale_velocity_rate) << "\n"
      << "  tracking_scale_quaternion_rate: " << FormatNumber(w.tracking_scale_quaternion_rate) << "\n"
      << "  tracking_scale_angular_acceleration: "
      << FormatNumber(w.tracking_scale_angular_acceleration) << "\n"
      << "  docking_bonus: " << FormatNumber(w.docking_bonus) << "\n"
      << "  failure_penalty: " << FormatNumber(w.failure_penalty) << "\n"
      << "  penalty_saturation: " << FormatNumber(w.penalty_saturation) << "\n"
      << "  impulse: " << FormatNumber(w.impulse) << "\n"
      << "  bonus_form: " << ToString(w.bonus_form) << "\n"
      << "  shaping_discount: " << FormatNumber(w.shaping_discount) << "\n"
      << "  docking_time_bonus: " << FormatNumber(w.docking_time_bonus) << "\n"
      << "  time_penalty: " << FormatNumber(w.time_penalty) << "\n"
      << "  approach_potential: " << FormatNumber(w.approach_potential) << "\n"
      << "  precision_bonus: " << FormatNumber(w.precision_bonus) << "\n";
  return out.str();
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
