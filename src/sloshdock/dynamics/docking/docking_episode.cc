#include "sloshdock/dynamics/docking/docking_episode.h"

#include <chrono>

namespace sloshdock::dynamics {

DockingEpisodeResult RunDockingEpisode(const TankerModel& model, const DockingScenarioSpec& scenario,
                                       DockingController* controller, const TankerState& initial,
                                       std::uint64_t seed, DockingEpisodeObserver* observer) {
  const auto wall_start = std::chrono::steady_clock::now();
  DockingEpisodeResult result;
  result.seed = seed;
  TankerState state = initial;
  controller->Reset(state);
  DockingMonitor monitor(scenario, model.orbit.mean_motion, model.spec.integrator.control_step,
                         scenario.time_limit);
  monitor.Reset(state);
  TankerStepOutput out;
  DockingOutcome outcome = DockingOutcome::kRunning;
  while (outcome == DockingOutcome::kRunning) {
    const TankerWrench command = controller->Act(state);
    if (!command.allFinite()) {
      outcome = monitor.MarkNonFinite();
      break;
    }
    StepTanker(model, command, &state, &out);
    outcome = monitor.Update(state, out);
    if (observer != nullptr && out.state_finite) {
      observer->OnStep(state, out, monitor.last_errors(), monitor.last_violation());
    }
  }
  result.metrics = monitor.metrics();
  result.success = outcome == DockingOutcome::kDocked;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace sloshdock::dynamics
