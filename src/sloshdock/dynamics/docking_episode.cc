#include "sloshdock/dynamics/docking_episode.h"

#include <chrono>
#include <cmath>
#include <deque>

namespace sloshdock::dynamics {

DockingEpisodeResult RunDockingEpisode(const TankerModel& model, const DockingScenarioSpec& scenario,
                                       DockingController* controller, const TankerState& initial,
                                       std::uint64_t seed, DockingEpisodeObserver* observer) {
  const auto wall_start = std::chrono::steady_clock::now();
  DockingEpisodeResult result;
  result.seed = seed;
  TankerState state = initial;
  controller->Reset(state);
  const double dt = model.spec.integrator.control_step;
  const int window = std::max(1, static_cast<int>(std::lround(100.0 / dt)));
  std::deque<double> force_squares, torque_squares;
  TankerStepOutput out;
  const int max_steps = static_cast<int>(std::ceil(scenario.time_limit / dt - 1e-9));
  for (int k = 0; k < max_steps; ++k) {
    const TankerWrench command = controller->Act(state);
    if (!command.allFinite()) {
      result.non_finite = true;
      break;
    }
    StepTanker(model, command, &state, &out);
    if (!out.state_finite) {
      result.non_finite = true;
      break;
    }
    ++result.steps;
    result.control_effort += out.pwm.impulse;

    // Slosh loads over the last 100 s.
    force_squares.push_back(out.slosh_mean.force_body.squaredNorm());
    torque_squares.push_back(out.slosh_mean.torque_body.squaredNorm());
    if (static_cast<int>(force_squares.size()) > window) {
      force_squares.pop_front();
      torque_squares.pop_front();
    }

    // Constraints and the success test on the new state.
    const DockingViolation violation = ComputeDockingViolation(scenario, state);
    result.peak_violation.zone = std::max(result.peak_violation.zone, violation.zone);
    result.peak_violation.keep_out = std::max(result.peak_violation.keep_out, violation.keep_out);
    result.peak_violation.speed = std::max(result.peak_violation.speed, violation.speed);
    result.violated = result.violated || violation.Max() > 0.0;
    result.final_errors = ComputeDockingErrors(scenario, state, model.orbit.mean_motion);
    if (observer != nullptr) observer->OnStep(state, out, result.final_errors, violation);
    if (IsDocked(scenario, result.final_errors)) {
      result.docked = true;
      break;
    }
  }
  result.time_to_dock = state.time - initial.time;
  double force_sum = 0.0, torque_sum = 0.0;
  for (double v : force_squares) force_sum += v;
  for (double v : torque_squares) torque_sum += v;
  if (!force_squares.empty()) {
    result.slosh_force_rms = std::sqrt(force_sum / force_squares.size());
    result.slosh_torque_rms = std::sqrt(torque_sum / torque_squares.size());
  }
  result.success = result.docked && !result.violated && !result.non_finite;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace sloshdock::dynamics
