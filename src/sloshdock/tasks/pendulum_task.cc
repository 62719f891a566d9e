#include "sloshdock/tasks/pendulum_task.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"

namespace sloshdock::tasks {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr char kStateTag[] = "pendulum-v1-state";

// The raw bits of a double as 16 hex digits, so that a saved state reads back exactly.
std::string DoubleToHex(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  char buffer[17];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), bits, 16);
  return std::string(buffer, result.ptr);
}

[[noreturn]] void ThrowCorruptState(const std::string& what) {
  throw InputError("pendulum state is corrupt (" + what +
                   "; expected the text written by PendulumTask::SaveState)");
}

// Splits the next space-terminated token off `rest`; throws when there is none.
std::string NextToken(std::string* rest, const std::string& what) {
  const std::size_t space = rest->find(' ');
  if (space == std::string::npos || space == 0) ThrowCorruptState("missing " + what);
  std::string token = rest->substr(0, space);
  rest->erase(0, space + 1);
  return token;
}

// Parses a whole token as an unsigned integer in `base`; throws on any other text.
std::uint64_t ParseUnsigned(const std::string& token, int base, const std::string& what) {
  std::uint64_t value = 0;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value, base);
  if (result.ec != std::errc() || result.ptr != end) ThrowCorruptState("bad " + what);
  return value;
}

double HexToDouble(const std::string& token, const std::string& what) {
  const std::uint64_t bits = ParseUnsigned(token, 16, what);
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof(value));
  if (!std::isfinite(value)) ThrowCorruptState(what + " is not finite");
  return value;
}

}  // namespace

double NormalizeAngle(double angle) {
  // Python's float %: fmod, then shift a remainder whose sign differs from the divisor's.
  const double period = 2.0 * kPi;
  double remainder = std::fmod(angle + kPi, period);
  if (remainder < 0.0) remainder += period;
  return remainder - kPi;
}

PendulumTask::PendulumTask(const PendulumSpec& spec) : spec_(spec) {
  // Validate every constant, naming the field as a config would.
  RequireNonNegative("pendulum.gravity", spec_.gravity);
  RequirePositive("pendulum.mass", spec_.mass);
  RequirePositive("pendulum.length", spec_.length);
  RequirePositive("pendulum.dt", spec_.dt);
  RequirePositive("pendulum.max_speed", spec_.max_speed);
  RequirePositive("pendulum.max_torque", spec_.max_torque);
  if (spec_.max_episode_steps < 1) {
    ThrowOutOfRange("pendulum.max_episode_steps", spec_.max_episode_steps, ">= 1");
  }

  // Spaces as in Gymnasium: the observation is bounded by the unit circle and the rate limit.
  observation_space_.low = Eigen::Vector3d(-1.0, -1.0, -spec_.max_speed);
  observation_space_.high = Eigen::Vector3d(1.0, 1.0, spec_.max_speed);
  action_space_.low = Eigen::VectorXd::Constant(1, -spec_.max_torque);
  action_space_.high = Eigen::VectorXd::Constant(1, spec_.max_torque);
  info_names_ = {"angle", "rate", "torque"};
}

void PendulumTask::Reset(std::optional<std::uint64_t> seed,
                         Eigen::Ref<Eigen::VectorXd> observation) {
  SLOSHDOCK_ASSERT(observation.size() == 3, "pendulum observation must have 3 entries");
  if (seed.has_value()) rng_ = Rng(*seed);

  // Gymnasium draws the angle first, then the rate, from U[-high, high) with high = [pi, 1].
  angle_ = rng_.Uniform(-kPi, kPi);
  rate_ = rng_.Uniform(-1.0, 1.0);
  elapsed_steps_ = 0;
  WriteObservation(observation);
}

StepOutcome PendulumTask::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                               Eigen::Ref<Eigen::VectorXd> observation,
                               Eigen::Ref<Eigen::VectorXd> info) {
  SLOSHDOCK_ASSERT(action.size() == 1, "pendulum action must have 1 entry");
  SLOSHDOCK_ASSERT(observation.size() == 3, "pendulum observation must have 3 entries");
  SLOSHDOCK_ASSERT(info.size() == 3, "pendulum info must have 3 entries");
  if (std::isnan(action[0])) throw InputError("action[0] of task 'pendulum' is NaN");

  // Clip the torque and take the cost on the state before the step.
  const double g = spec_.gravity;
  const double m = spec_.mass;
  const double l = spec_.length;
  const double dt = spec_.dt;
  const double u = std::clamp(action[0], -spec_.max_torque, spec_.max_torque);
  const double wrapped = NormalizeAngle(angle_);
  const double cost = wrapped * wrapped + 0.1 * (rate_ * rate_) + 0.001 * (u * u);

  // Semi-implicit Euler: the new rate (clipped) moves the angle; the angle is not wrapped.
  double new_rate = rate_ + (3.0 * g / (2.0 * l) * portable::Sin(angle_) + 3.0 / (m * (l * l)) * u) * dt;
  new_rate = std::clamp(new_rate, -spec_.max_speed, spec_.max_speed);
  angle_ = angle_ + new_rate * dt;
  rate_ = new_rate;
  ++elapsed_steps_;

  // Outputs: observation, info values, and the time limit.
  WriteObservation(observation);
  info[0] = NormalizeAngle(angle_);
  info[1] = rate_;
  info[2] = u;
  StepOutcome outcome;
  outcome.reward = -cost;
  outcome.terminated = false;
  outcome.truncated = elapsed_steps_ >= spec_.max_episode_steps;
  return outcome;
}

std::string PendulumTask::SaveState() const {
  // "tag angle_bits rate_bits steps rng-state": the generator's own text goes last, since it
  // contains spaces.
  return std::string(kStateTag) + ' ' + DoubleToHex(angle_) + ' ' + DoubleToHex(rate_) + ' ' +
         std::to_string(elapsed_steps_) + ' ' + rng_.SaveState();
}

void PendulumTask::LoadState(const std::string& state) {
  // Parse everything into locals first, so that a bad string leaves the task unchanged.
  std::string rest = state;
  if (NextToken(&rest, "tag") != kStateTag) ThrowCorruptState("wrong tag");
  const double angle = HexToDouble(NextToken(&rest, "angle"), "angle");
  const double rate = HexToDouble(NextToken(&rest, "rate"), "rate");
  const std::uint64_t steps = ParseUnsigned(NextToken(&rest, "step count"), 10, "step count");
  if (steps > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    ThrowCorruptState("step count out of range");
  }
  Rng rng(0);
  try {
    rng.LoadState(rest);
  } catch (const InputError&) {
    ThrowCorruptState("bad random generator state");
  }

  // Commit.
  angle_ = angle;
  rate_ = rate;
  elapsed_steps_ = static_cast<int>(steps);
  rng_ = rng;
}

std::unique_ptr<Task> PendulumTask::Clone() const { return std::make_unique<PendulumTask>(*this); }

void PendulumTask::SetState(double angle, double rate) {
  RequireFinite("pendulum angle", angle);
  RequireFinite("pendulum rate", rate);
  angle_ = angle;
  rate_ = rate;
}

void PendulumTask::WriteObservation(Eigen::Ref<Eigen::VectorXd> observation) const {
  observation[0] = portable::Cos(angle_);
  observation[1] = portable::Sin(angle_);
  observation[2] = rate_;
}

}  // namespace sloshdock::tasks
