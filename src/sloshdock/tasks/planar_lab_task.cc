#include "sloshdock/tasks/planar_lab_task.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/common/state_archive.h"
#include "sloshdock/dynamics/planar/planar_platform_config.h"
#include "sloshdock/dynamics/planar/planar_platform_yaml.h"

namespace sloshdock::tasks {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxDuration = 1e5;  // [s]
constexpr int kMaxPushes = 64;
constexpr int kObservationDim = 11;
constexpr int kMpcObservationDim = 20;

// Number of control steps in `duration` [s].
int StepsOf(double duration, double control_step) {
  return static_cast<int>(std::lround(duration / control_step));
}

// The fields of the `task` section, in the order of configs/tasks/planar_lab.yaml. Durations and
// the start region are bounded by the platform (validated first); the push windows must all end
// before the test episode does (checked after the walk).
template <class Fields>
void VisitPlanarLabTaskFields(Fields& f, PlanarLabTaskSpec& s) {
  const double dt = s.platform.control_step;
  f.Section("task", [&] {
    f.Choice("mode", &s.mode, {{"train", PlanarLabMode::kTrain}, {"test", PlanarLabMode::kTest}});
    f.Choice("actuation", &s.platform.actuation,
             {{"thrusters", dynamics::PlanarActuation::kThrusters},
              {"ideal", dynamics::PlanarActuation::kIdeal}});
    f.Number("train_duration", &s.train_duration, Allowed::In(dt, kMaxDuration));
    f.Number("test_duration", &s.test_duration, Allowed::In(dt, kMaxDuration));
    // The start region lies on the floor.
    const double half_floor = 0.5 * std::min(s.platform.floor_length_x, s.platform.floor_length_y);
    PlanarStartSpec& start = s.start;
    f.Section("start", [&] {
      f.Number("max_distance", &start.max_distance, Allowed::In(0.0, 0.9 * half_floor));
      f.Number("max_angle_deg", &start.max_angle_deg, Allowed::In(0.0, 180.0));
      f.Number("max_speed", &start.max_speed, Allowed::In(0.0, 10.0));
      f.Number("max_rate_deg", &start.max_rate_deg, Allowed::In(0.0, 3600.0));
    });
    // Separated windows: jitter < period.
    PlanarPushSpec& p = s.pushes;
    f.Section("pushes", [&] {
      f.Number("count", &p.count, Allowed::In(0, kMaxPushes));
      f.Number("first_time", &p.first_time, Allowed::In(dt, kMaxDuration));
      f.Number("period", &p.period, Allowed::In(dt, kMaxDuration));
      f.Number("jitter", &p.jitter, Allowed::InRightOpen(0.0, p.period, "task.pushes.period"));
      f.Number("max_speed", &p.max_speed, Allowed::In(0.0, 10.0));
      f.Number("max_rate_deg", &p.max_rate_deg, Allowed::In(0.0, 3600.0));
    });
  });
}

}  // namespace

const char* ToString(PlanarLabMode mode) { return mode == PlanarLabMode::kTrain ? "train" : "test"; }

PlanarLabTaskSpec DefaultPlanarLabTaskSpec(bool with_mpc) {
  PlanarLabTaskSpec spec;
  if (with_mpc) spec.reward.failure_penalty = 10000.0;
  return spec;
}

void ReadPlanarLabTaskSpec(const ConfigNode& root, bool with_mpc, PlanarLabTaskSpec* spec) {
  SLOSHDOCK_ASSERT(spec != nullptr, "ReadPlanarLabTaskSpec needs a spec");
  ReadSpecFields(root, spec, [](auto& f, PlanarLabTaskSpec& s) { VisitPlanarLabTaskFields(f, s); });
  ReadPlanarRewardSpec(root, &spec->reward);
  dynamics::ReadPlanarPlatformSpec(root, &spec->platform);
  if (with_mpc) mpc::ReadPlanarMpcSpec(root, &spec->mpc);
  ValidatePlanarLabTaskSpec(*spec, with_mpc);
}

void ValidatePlanarLabTaskSpec(const PlanarLabTaskSpec& s, bool with_mpc) {
  dynamics::ValidatePlanarPlatformSpec(s.platform);
  ValidatePlanarRewardSpec(s.reward);
  ValidateSpecFields(s, [](auto& f, PlanarLabTaskSpec& s) { VisitPlanarLabTaskFields(f, s); });
  const PlanarPushSpec& p = s.pushes;
  if (p.count > 0) {
    const double last = p.first_time + (p.count - 1) * p.period + p.jitter;
    if (!(last < s.test_duration)) {
      ThrowOutOfRange("task.test_duration", s.test_duration,
                      "> task.pushes.first_time + (count - 1) period + jitter = " +
                          FormatNumber(last));
    }
  }
  if (with_mpc) {
    mpc::ValidatePlanarMpcSpec(s.mpc);
    const double dt = s.platform.control_step;
    if (std::fabs(s.mpc.stage_dt - dt) > 1e-12) {
      ThrowOutOfRange("mpc.stage_dt", s.mpc.stage_dt,
                      "equal to platform.control_step = " + FormatNumber(dt));
    }
  }
}

PlanarLabTask::PlanarLabTask(const PlanarLabTaskSpec& spec, bool with_mpc)
    : spec_(spec), with_mpc_(with_mpc), model_((ValidatePlanarLabTaskSpec(spec, with_mpc),
                                                spec.platform)) {
  if (with_mpc_) planner_.emplace(spec_.mpc, model_);
  duration_ = spec_.mode == PlanarLabMode::kTrain ? spec_.train_duration : spec_.test_duration;
  max_steps_ = StepsOf(duration_, model_.control_step());

  // Spaces: unbounded observations except sin/cos and the previous action.
  const int dim = with_mpc_ ? kMpcObservationDim : kObservationDim;
  observation_space_.low = Eigen::VectorXd::Constant(dim, -kInf);
  observation_space_.high = Eigen::VectorXd::Constant(dim, kInf);
  observation_space_.low.segment<2>(3).setConstant(-1.0);
  observation_space_.high.segment<2>(3).setConstant(1.0);
  observation_space_.low.segment<3>(8).setConstant(-1.0);
  observation_space_.high.segment<3>(8).setConstant(1.0);
  if (with_mpc_) {
    observation_space_.low.segment<3>(17).setConstant(-1.0);
    observation_space_.high.segment<3>(17).setConstant(1.0);
  }
  action_space_.low = Eigen::VectorXd::Constant(3, -1.0);
  action_space_.high = Eigen::VectorXd::Constant(3, 1.0);

  info_names_ = {"reward_control", "reward_rotation", "reward_position"};
  if (with_mpc_) info_names_.push_back("reward_tracking");
  info_names_.push_back("reward_failure");
  for (const char* name : {"success", "stable", "push", "impulse", "position_error",
                           "rotation_error_deg", "speed", "rate_deg", "time", "saturated"}) {
    info_names_.push_back(name);
  }

  // Buffers of their final size, and a valid state before the first Reset.
  const int pushes = spec_.mode == PlanarLabMode::kTest ? spec_.pushes.count : 0;
  push_steps_.assign(pushes, 0);
  push_jumps_.assign(pushes, Eigen::Vector3d::Zero());
  dynamics::ResetPlanarPlatformState(model_, dynamics::PlanarVector::Zero(), &rng_, &state_);
  MeasurePlanarPlatform(model_, state_, &rng_, &measurement_);
}

int PlanarLabTask::InfoIndex(const std::string& name) const {
  const auto it = std::find(info_names_.begin(), info_names_.end(), name);
  return it == info_names_.end() ? -1 : static_cast<int>(it - info_names_.begin());
}

dynamics::PlanarVector PlanarLabTask::MeasuredState() const {
  dynamics::PlanarVector x;
  x << measurement_.pose, measurement_.velocity;
  return x;
}

void PlanarLabTask::PlanIfDue() {
  if (planner_ && planner_->ReplanDue(state_.time)) planner_->Plan(state_.time, MeasuredState());
}

void PlanarLabTask::Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) {
  SLOSHDOCK_ASSERT(observation.size() == observation_space_.dim(), "planar_lab observation size");
  if (seed.has_value()) rng_ = Rng(*seed);

  // Start: position, heading, velocity, rate (in this order, header comment).
  const PlanarStartSpec& start = spec_.start;
  dynamics::PlanarVector x0;
  const double direction = rng_.Uniform(0.0, 2.0 * M_PI);
  const double distance = rng_.Uniform(0.0, start.max_distance);
  x0(0) = distance * portable::Cos(direction);
  x0(1) = distance * portable::Sin(direction);
  x0(2) = rng_.Uniform(-start.max_angle_deg, start.max_angle_deg) * kDeg;
  const double speed = rng_.Uniform(0.0, start.max_speed);
  const double heading_of_velocity = rng_.Uniform(0.0, 2.0 * M_PI);
  x0(3) = speed * portable::Cos(heading_of_velocity);
  x0(4) = speed * portable::Sin(heading_of_velocity);
  x0(5) = rng_.Uniform(-start.max_rate_deg, start.max_rate_deg) * kDeg;
  dynamics::ResetPlanarPlatformState(model_, x0, &rng_, &state_);

  // Test mode: the push schedule (a control step per window, then the jump).
  const double dt = model_.control_step();
  for (std::size_t i = 0; i < push_steps_.size(); ++i) {
    const double lo = spec_.pushes.first_time + i * spec_.pushes.period;
    const int first = static_cast<int>(std::ceil(lo / dt - 1e-9));
    const int last = static_cast<int>(std::floor((lo + spec_.pushes.jitter) / dt + 1e-9));
    const int choices = std::max(1, last - first + 1);
    push_steps_[i] = first + std::min(choices - 1, static_cast<int>(rng_.Uniform() * choices));
    const double jump_speed = rng_.Uniform(0.0, spec_.pushes.max_speed);
    const double jump_direction = rng_.Uniform(0.0, 2.0 * M_PI);
    const double jump_rate = rng_.Uniform(-spec_.pushes.max_rate_deg, spec_.pushes.max_rate_deg);
    push_jumps_[i] = Eigen::Vector3d(jump_speed * portable::Cos(jump_direction),
                                     jump_speed * portable::Sin(jump_direction), jump_rate * kDeg);
  }

  steps_ = 0;
  previous_action_.setZero();
  tracking_error_.setZero();
  next_push_ = 0;
  awaiting_stable_ = false;
  push_missed_ = false;
  MeasurePlanarPlatform(model_, state_, &rng_, &measurement_);
  if (planner_) {
    planner_->Reset();
    PlanIfDue();
  }
  WriteObservation(observation);
}

StepOutcome PlanarLabTask::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                                Eigen::Ref<Eigen::VectorXd> observation,
                                Eigen::Ref<Eigen::VectorXd> info) {
  SLOSHDOCK_ASSERT(action.size() == 3, "planar_lab action must have 3 entries");
  SLOSHDOCK_ASSERT(observation.size() == observation_space_.dim(), "planar_lab observation size");
  SLOSHDOCK_ASSERT(info.size() == static_cast<Eigen::Index>(info_names_.size()),
                   "planar_lab info size");
  for (int i = 0; i < 3; ++i) {
    if (std::isnan(action[i])) {
      throw InputError("action[" + std::to_string(i) + "] of task '" + name() + "' is NaN");
    }
  }

  // Action -> body wrench.
  const Eigen::Vector3d a = action.cwiseMax(-1.0).cwiseMin(1.0);
  const Eigen::Vector3d wrench_body = a.cwiseProduct(model_.layout().wrench_limit);
  const double dt = model_.control_step();
  const double t = state_.time;

  // The reference's mean derivative over the step, from the plan valid during it.
  dynamics::PlanarVector reference_rate = dynamics::PlanarVector::Zero();
  if (planner_) {
    dynamics::PlanarVector x_hat_0, x_hat_1, unused;
    planner_->Reference(t, &x_hat_0, &unused);
    planner_->Reference(t + dt, &x_hat_1, &unused);
    reference_rate = (x_hat_1 - x_hat_0) / dt;
  }

  // Physics.
  const dynamics::PlanarVector x_before = state_.x;
  dynamics::PlanarStepOutput out;
  dynamics::StepPlanarPlatform(model_, wrench_body, &state_, &out);
  ++steps_;
  const dynamics::PlanarVector agent_rate = (state_.x - x_before) / dt;

  // Reward on the true state at the end of the step (before any push).
  const double position_error = std::hypot(state_.x(0), state_.x(1));
  const double rotation_error = std::fabs(dynamics::WrapAngle(state_.x(2)));
  PlanarRewardTerms terms = PlanarReward(spec_.reward, a, rotation_error, position_error,
                                         state_.time, duration_);
  if (planner_) {
    terms.tracking = PlanarTrackingTerm(spec_.reward, reference_rate, agent_rate);
    terms.total += terms.tracking;
  }

  // A push at this control instant; then the stability bookkeeping of test mode.
  bool pushed = false;
  if (next_push_ < static_cast<int>(push_steps_.size()) && steps_ == push_steps_[next_push_]) {
    if (awaiting_stable_) push_missed_ = true;
    state_.x.tail<3>() += push_jumps_[next_push_];
    awaiting_stable_ = true;
    ++next_push_;
    pushed = true;
  }
  const bool finite = state_.x.allFinite();
  const bool stable = finite && dynamics::IsPlanarStable(model_, state_.x);
  if (stable) awaiting_stable_ = false;

  // Episode end.
  StepOutcome outcome;
  outcome.terminated = !finite || !dynamics::IsOnFloor(model_, state_.x);
  outcome.truncated = !outcome.terminated && steps_ >= max_steps_;
  bool success = false;
  if (outcome.truncated) {
    success = spec_.mode == PlanarLabMode::kTrain
                  ? stable
                  : !push_missed_ && !awaiting_stable_ &&
                        next_push_ == static_cast<int>(push_steps_.size());
  }
  if (outcome.terminated) {
    if (!finite) terms = PlanarRewardTerms();
    terms.failure = -spec_.reward.failure_penalty;
    terms.total += terms.failure;
  }
  outcome.reward = terms.total;

  // Measure, plan, observe. The tracking error is taken against the plan valid during the step.
  previous_action_ = a;
  if (finite) {
    MeasurePlanarPlatform(model_, state_, &rng_, &measurement_);
    if (planner_) {
      dynamics::PlanarVector x_hat, unused;
      planner_->Reference(state_.time, &x_hat, &unused);
      tracking_error_ = MeasuredState() - x_hat;
      tracking_error_(2) = dynamics::WrapAngle(tracking_error_(2));
      PlanIfDue();
    }
  }
  WriteObservation(observation);

  // Info, in the order of info_names_.
  int k = 0;
  info[k++] = terms.control;
  info[k++] = terms.rotation;
  info[k++] = terms.position;
  if (planner_) info[k++] = terms.tracking;
  info[k++] = terms.failure;
  info[k++] = success ? 1.0 : 0.0;
  info[k++] = stable ? 1.0 : 0.0;
  info[k++] = pushed ? 1.0 : 0.0;
  info[k++] = out.impulse;
  info[k++] = std::hypot(state_.x(0), state_.x(1));
  info[k++] = std::fabs(dynamics::WrapAngle(state_.x(2))) / kDeg;
  info[k++] = std::hypot(state_.x(3), state_.x(4));
  info[k++] = std::fabs(state_.x(5)) / kDeg;
  info[k++] = state_.time;
  info[k++] = out.saturated ? 1.0 : 0.0;
  return outcome;
}

void PlanarLabTask::SetState(const dynamics::PlanarVector& x, Eigen::Ref<Eigen::VectorXd> observation) {
  for (int i = 0; i < 6; ++i) RequireFinite("planar_lab state[" + std::to_string(i) + "]", x(i));
  state_.x = x;
  state_.frame_fit_velocity = x.tail<3>();
  MeasurePlanarPlatform(model_, state_, &rng_, &measurement_);
  tracking_error_.setZero();
  if (planner_) planner_->Plan(state_.time, MeasuredState());
  WriteObservation(observation);
}

void PlanarLabTask::MpcAction(Eigen::Ref<Eigen::VectorXd> action) const {
  SLOSHDOCK_ASSERT(planner_.has_value(), "MpcAction needs planar_lab_mpc");
  SLOSHDOCK_ASSERT(action.size() == 3, "planar_lab action must have 3 entries");
  const Eigen::Vector3d wrench = planner_->WrenchBody(state_.time, measurement_.pose(2));
  action = wrench.cwiseQuotient(model_.layout().wrench_limit).cwiseMax(-1.0).cwiseMin(1.0);
}

void PlanarLabTask::WriteObservation(Eigen::Ref<Eigen::VectorXd> o) const {
  o.segment<3>(0) = measurement_.pose;
  o(3) = portable::Sin(measurement_.pose(2));
  o(4) = portable::Cos(measurement_.pose(2));
  o.segment<3>(5) = measurement_.velocity;
  o.segment<3>(8) = previous_action_;
  if (planner_) {
    o.segment<6>(11) = tracking_error_;
    MpcAction(o.segment<3>(17));
  }
}

std::string PlanarLabTask::SaveState() const {
  StateWriter w(name());
  w.String(rng_.SaveState());
  w.Matrix(state_.x);
  w.Value(state_.time);
  w.Matrix(state_.previous_on_time);
  w.Matrix(state_.previous_wrench_body);
  w.Matrix(state_.slope_acceleration_lab);
  w.Matrix(state_.frame_fit_velocity);
  w.Matrix(measurement_.pose);
  w.Matrix(measurement_.velocity);
  w.Value(steps_);
  w.Matrix(previous_action_);
  w.Matrix(tracking_error_);
  w.Value<std::int64_t>(static_cast<std::int64_t>(push_steps_.size()));
  for (std::size_t i = 0; i < push_steps_.size(); ++i) {
    w.Value(push_steps_[i]);
    w.Matrix(push_jumps_[i]);
  }
  w.Value(next_push_);
  w.Value(awaiting_stable_);
  w.Value(push_missed_);
  if (planner_) planner_->Save(&w);
  return w.bytes();
}

void PlanarLabTask::LoadState(const std::string& bytes) {
  // Everything into locals first, so that a bad string leaves the task unchanged.
  StateReader r(bytes, name());
  Rng rng(0);
  try {
    rng.LoadState(r.String("random generator"));
  } catch (const InputError&) {
    r.Fail("bad random generator state");
  }
  dynamics::PlanarPlatformState state = state_;
  r.Matrix("platform state", &state.x);
  state.time = r.Value<double>("time");
  r.Matrix("previous on-times", &state.previous_on_time);
  r.Matrix("previous wrench", &state.previous_wrench_body);
  r.Matrix("slope", &state.slope_acceleration_lab);
  r.Matrix("frame fit velocity", &state.frame_fit_velocity);
  dynamics::PlanarMeasurement measurement;
  r.Matrix("measured pose", &measurement.pose);
  r.Matrix("measured velocity", &measurement.velocity);
  const int steps = r.Value<int>("step count");
  if (steps < 0 || steps > max_steps_) r.Fail("step count out of range");
  Eigen::Vector3d previous_action;
  r.Matrix("previous action", &previous_action);
  dynamics::PlanarVector tracking_error;
  r.Matrix("tracking error", &tracking_error);
  const auto pushes = r.Value<std::int64_t>("push count");
  if (pushes != static_cast<std::int64_t>(push_steps_.size())) r.Fail("wrong push count");
  std::vector<int> push_steps = push_steps_;
  std::vector<Eigen::Vector3d> push_jumps = push_jumps_;
  for (std::size_t i = 0; i < push_steps.size(); ++i) {
    push_steps[i] = r.Value<int>("push step");
    r.Matrix("push jump", &push_jumps[i]);
  }
  const int next_push = r.Value<int>("next push");
  if (next_push < 0 || next_push > static_cast<int>(push_steps.size())) r.Fail("bad next push");
  const bool awaiting = r.Value<bool>("awaiting stable");
  const bool missed = r.Value<bool>("push missed");
  std::optional<mpc::PlanarMpcPlanner> planner = planner_;
  if (planner) planner->Load(&r);
  r.Finish();
  if (!state.x.allFinite() || !std::isfinite(state.time)) r.Fail("non-finite platform state");

  // Commit.
  rng_ = rng;
  state_ = state;
  measurement_ = measurement;
  steps_ = steps;
  previous_action_ = previous_action;
  tracking_error_ = tracking_error;
  push_steps_ = push_steps;
  push_jumps_ = push_jumps;
  next_push_ = next_push;
  awaiting_stable_ = awaiting;
  push_missed_ = missed;
  planner_ = planner;
}

std::unique_ptr<Task> PlanarLabTask::Clone() const { return std::make_unique<PlanarLabTask>(*this); }

std::string PlanarLabTaskSpecToYaml(const tasks::PlanarLabTaskSpec& spec, bool with_mpc) {
  PlanarLabTaskSpec s = spec;
  SpecYamlWriter writer;
  VisitPlanarLabTaskFields(writer, s);
  std::string yaml = writer.text() + PlanarRewardSpecToYaml(s.reward) +
                     dynamics::PlanarPlatformSpecToYaml(s.platform);
  if (with_mpc) yaml += mpc::PlanarMpcSpecToYaml(s.mpc);
  return yaml;
}

}  // namespace sloshdock::tasks
