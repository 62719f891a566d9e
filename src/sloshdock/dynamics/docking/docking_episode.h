// One closed-loop docking episode on the coupled tanker, for any controller, with the metrics
// of docs/physics.md section 5 (paper Table V and more). Every method is judged by the same test.
#pragma once

#include <cstdint>

#include "sloshdock/dynamics/docking/docking_monitor.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"

namespace sloshdock::dynamics {

// A feedback controller: the commanded body wrench [N; N m about the dry CoM] for the state at
// the start of each control step. Reset() is called once before the first step.
class DockingController {
 public:
  virtual ~DockingController() = default;
  virtual void Reset(const TankerState& initial) = 0;
  virtual TankerWrench Act(const TankerState& state) = 0;
};

// Receives every step (for histories and logs).
class DockingEpisodeObserver {
 public:
  virtual ~DockingEpisodeObserver() = default;
  virtual void OnStep(const TankerState& state, const TankerStepOutput& out,
                      const DockingErrors& errors, const DockingViolation& violation) = 0;
};

struct DockingEpisodeResult {
  std::uint64_t seed = 0;           // episode seed (replays the episode)
  DockingEpisodeMetrics metrics;    // outcome and metrics (DockingMonitor)
  bool success = false;             // outcome docked
  double wall_time_s = 0.0;
};

// Runs until the DockingMonitor ends the episode (contact, zone, keep-out, scenario.time_limit,
// non-finite). `observer` may be null.
DockingEpisodeResult RunDockingEpisode(const TankerModel& model, const DockingScenarioSpec& scenario,
                                       DockingController* controller, const TankerState& initial,
                                       std::uint64_t seed, DockingEpisodeObserver* observer);

}  // namespace sloshdock::dynamics
