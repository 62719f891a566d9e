// One closed-loop docking episode on the coupled tanker, for any controller, with the metrics
// of PHYSICS.md section 5 (paper Table V and more). Every method is judged by the same test.
#pragma once

#include <cstdint>

#include "sloshdock/dynamics/docking_scenario.h"
#include "sloshdock/dynamics/tanker_step.h"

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
  bool docked = false;              // the success thresholds were met within the time limit
  bool violated = false;            // a constraint was violated at some step
  bool success = false;             // docked and never violated
  bool non_finite = false;          // the simulation produced NaN/inf
  double time_to_dock = 0.0;        // [s] (the time limit if not docked)
  int steps = 0;
  DockingErrors final_errors;       // at the end of the episode
  double control_effort = 0.0;      // total thruster impulse [N s]
  double slosh_force_rms = 0.0;     // |f_s| RMS over the last 100 s [N]
  double slosh_torque_rms = 0.0;    // |tau_s| RMS over the last 100 s [N m]
  DockingViolation peak_violation;  // largest violation of each constraint [m, m/s]
  double wall_time_s = 0.0;
};

// Runs until docked or scenario.time_limit. `observer` may be null.
DockingEpisodeResult RunDockingEpisode(const TankerModel& model, const DockingScenarioSpec& scenario,
                                       DockingController* controller, const TankerState& initial,
                                       std::uint64_t seed, DockingEpisodeObserver* observer);

}  // namespace sloshdock::dynamics
