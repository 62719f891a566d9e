// The docking judge of docs/physics.md section 5, the same for every controller: it watches an
// episode step by step, decides when and how it ends (contact with the port plane, leaving the
// zone, entering the keep-out sphere outside the corridor, the time limit, a non-finite state)
// and accumulates the episode metrics (paper Table V and more), passive safety included
// (docs/physics.md 5b), and classifies the episode as docked, safe abort or unsafe.
//
// The docking episode (tasks/docking_episode.h) judges every controller with it, so every
// method is judged by one piece of code. Allocation-free after construction.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sloshdock/common/state_archive.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/docking/passive_safety.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"

namespace sloshdock::dynamics {

// How a docking episode ended.
enum class DockingOutcome {
  kRunning,                 // not ended yet
  kDocked,                  // contact inside the capture envelope, no constraint ever violated
  kContactOutOfTolerance,   // contact outside the capture envelope (a collision)
  kSpeedViolation,          // contact inside the capture envelope, but the speed limit was broken on the way
  kLeftZone,                // the dry CoM left the admissible zone
  kKeepOut,                 // the dry CoM entered the keep-out sphere outside the corridor
  kTimeLimit,               // no contact within the time limit
  kNonFinite,               // the command or the simulated state was NaN/inf
};
// "running", "docked", "contact_out_of_tolerance", "speed_violation", "left_zone", "keep_out",
// "time_limit", "non_finite".
const char* ToString(DockingOutcome outcome);
// True for outcomes that end an episode as the task's own end (everything but running and the
// time limit, which is a truncation).
inline bool IsTerminal(DockingOutcome o) {
  return o != DockingOutcome::kRunning && o != DockingOutcome::kTimeLimit;
}

// Metrics of one episode. Contact values are those at the contact instant (the end of the step
// in which the port reached the plane; the lateral misalignment is interpolated to the crossing).
struct DockingEpisodeMetrics {
  DockingOutcome outcome = DockingOutcome::kRunning;
  bool contact = false;             // the port reached the plane
  bool violated = false;            // a constraint was violated at some step
  // Docked (success) with the contact inside the precision envelope as well.
  bool docked_precisely = false;
  DockingErrors final_errors;       // at the last step (at contact when there was one)
  double contact_lateral_misalignment = 0.0;  // [m] (0 without contact)
  double elapsed_time = 0.0;        // [s] since the start (time to dock when docked)
  int steps = 0;
  double control_effort = 0.0;      // total thruster impulse [N s]
  double slosh_force_rms = 0.0;     // |f_s| RMS over the last 100 s [N]
  double slosh_torque_rms = 0.0;    // |tau_s| RMS over the last 100 s [N m]
  DockingViolation peak_violation;  // largest violation of each constraint [m, m/s]
  // Of the control steps that ended outside the keep-out sphere (|r| > keep_out_radius), the
  // share whose one-orbit free drift stays clear of it (passive_safety.h) [-]; NaN when none did.
  double passive_safe_share = std::numeric_limits<double>::quiet_NaN();
  // The last state, outside the sphere, drifts clear of it for one orbit (false for an episode
  // that ended non-finite or inside the sphere).
  bool ended_passively_safe = false;
};

// The outcome classes of docs/robustness.md, "Outcome classes and passive safety".
enum class OutcomeClass {
  kDocked,     // success: DockingOutcome::kDocked
  kSafeAbort,  // not docked, no constraint violated, the end passively safe (today: the time limit)
  kUnsafe,     // everything else, the time limit at a state that is not passively safe included
};
// "docked", "safe_abort", "unsafe".
const char* ToString(OutcomeClass outcome_class);
// The class of an ended episode (kUnsafe for one still running).
OutcomeClass ClassifyOutcome(const DockingEpisodeMetrics& metrics);

class DockingMonitor {
 public:
  // control_step [s] sizes the 100 s slosh window; time_limit [s] ends an episode; passive
  // safety is judged over one orbit of mean_motion [rad/s] (a straight drift for 0).
  DockingMonitor(const DockingScenarioSpec& scenario, double mean_motion, double control_step,
                 double time_limit);

  // Starts an episode at `initial` (its errors are the first "previous" state).
  void Reset(const TankerState& initial);
  // Judges the step that led to `state` with outputs `out`; returns the outcome (kRunning while
  // the episode goes on). Calling it after the end is a bug (asserted).
  DockingOutcome Update(const TankerState& state, const TankerStepOutput& out);
  // Ends the episode as non-finite (a NaN command or state); returns kNonFinite.
  DockingOutcome MarkNonFinite();

  const DockingEpisodeMetrics& metrics() const { return metrics_; }
  // The violation and errors of the last Update (for observers and rewards).
  const DockingViolation& last_violation() const { return last_violation_; }
  const DockingErrors& last_errors() const { return last_errors_; }
  const DockingScenarioSpec& scenario() const { return scenario_; }

  // The whole time-varying state, for bit-identical resume.
  void Save(StateWriter* out) const;
  void Load(StateReader* in);

 private:
  void FinishRms();

  DockingScenarioSpec scenario_;
  double mean_motion_ = 0.0;
  PassiveSafetyCheck passive_safety_;
  double time_limit_ = 0.0;
  double start_time_ = 0.0;
  DockingEpisodeMetrics metrics_;
  DockingErrors last_errors_;
  DockingViolation last_violation_;
  // Ring buffers of |f_s|^2 and |tau_s|^2 over the last 100 s.
  std::vector<double> force_squares_;
  std::vector<double> torque_squares_;
  int window_count_ = 0;
  int window_next_ = 0;
  // Control steps ended outside the keep-out sphere, and those of them passively safe.
  int steps_outside_keep_out_ = 0;
  int passively_safe_steps_ = 0;
};

}  // namespace sloshdock::dynamics
