// Gymnasium's Pendulum-v1, ported exactly, as the known task on which the RL algorithms are
// validated against the reference libraries (docs/rl.md, "Reference figures of other libraries").
//
// State: angle th [rad] (0 = upright) and rate thdot [rad/s]. Observation [cos th, sin th,
// thdot]. Action: torque u [N m] in [-2, 2]. Per step (dt = 0.05 s, g = 10, m = 1, l = 1):
//   reward  = -(normalize(th)^2 + 0.1 thdot^2 + 0.001 u^2)   (on the state before the step)
//   thdot' = clip(thdot + (3 g / (2 l) sin th + 3 / (m l^2) u) dt, -8, 8)
//   th'    = th + thdot' dt
// Reset draws th ~ U[-pi, pi), thdot ~ U[-1, 1). Never terminates; truncated after 200 steps.
#pragma once

#include "sloshdock/common/rng.h"
#include "sloshdock/tasks/task.h"

namespace sloshdock::tasks {

// Pendulum-v1's constants; the defaults are Gymnasium's.
struct PendulumSpec {
  double gravity = 10.0;         // g [m/s^2]
  double mass = 1.0;             // m [kg]
  double length = 1.0;           // l [m]
  double dt = 0.05;              // time step [s]
  double max_speed = 8.0;        // |thdot| limit [rad/s]
  double max_torque = 2.0;       // |u| limit [N m]
  int max_episode_steps = 200;   // time limit [steps]
};

// Wraps an angle into [-pi, pi), as Gymnasium's angle_normalize.
double NormalizeAngle(double angle);

class PendulumTask : public Task {
 public:
  // Throws InputError naming the field when a constant is out of range.
  explicit PendulumTask(const PendulumSpec& spec = PendulumSpec());

  std::string name() const override { return "pendulum"; }
  const BoxSpace& observation_space() const override { return observation_space_; }
  const BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return spec_.max_episode_steps; }

  void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) override;
  StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                   Eigen::Ref<Eigen::VectorXd> observation,
                   Eigen::Ref<Eigen::VectorXd> info) override;
  std::string SaveState() const override;
  void LoadState(const std::string& state) override;
  std::unique_ptr<Task> Clone() const override;

  // Sets the physical state directly (tests, evaluation from a chosen start).
  void SetState(double angle, double rate);
  double angle() const { return angle_; }
  double rate() const { return rate_; }
  int elapsed_steps() const { return elapsed_steps_; }

 private:
  void WriteObservation(Eigen::Ref<Eigen::VectorXd> observation) const;

  PendulumSpec spec_;
  BoxSpace observation_space_;
  BoxSpace action_space_;
  std::vector<std::string> info_names_;
  Rng rng_{0};
  double angle_ = 0.0;  // th [rad], 0 = upright
  double rate_ = 0.0;   // thdot [rad/s]
  int elapsed_steps_ = 0;
};

}  // namespace sloshdock::tasks
