// The docking episode: one steppable closed loop, the same whatever flies it (the MPC-only
// controller, a policy, RL-MPC, the residual) and whoever calls it (`dock`, `eval`, `run`,
// training, Python). It holds the truth (the vehicle with its faults and latch valves), the
// navigation errors through which every controller sees it, the thrusters' allocation and PWM
// (inside the truth's step), the thruster fault detection and isolation (fdir/), the judge of
// docs/physics.md 5 and, at its end, the episode's fuel floor (docs/physics.md 5a). A new part
// of the closed loop is wired here once.
//
// Each control step: command (from the measured state) -> the truth's step (coupled slosh, PWM
// over the healthy thrusters, valves) -> the measurement of the new state (this step's
// navigation noise) -> fault detection on the measured step and the commanded on-times (an
// isolated thruster: its valve commanded shut, the allocation reconfigured without it) -> the
// judgement.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>

#include "sloshdock/common/state_archive.h"
#include "sloshdock/dynamics/docking/docking_monitor.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/dynamics/thrusters/thruster_valves.h"
#include "sloshdock/fdir/thruster_fault_detector.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"

namespace sloshdock::tasks {

// The truth's first thruster fault as evaluation sees it (the detector never does): which
// thruster, when it failed or stuck, and when it first showed. A failed-off thruster shows at the
// first step from its failure on in which the allocation commanded it for at least
// kVisibleFiring; until then it is latent (first_firing_s NaN). A stuck-on one shows at its onset.
struct TruthThrusterFault {
  static constexpr double kVisibleFiring = 0.1;  // [s] of commanded on-time (1 N s at 10 N)
  int thruster = -1;  // -1: no failed-off or stuck-on thruster
  bool stuck_on = false;
  double onset_s = std::numeric_limits<double>::quiet_NaN();
  double first_firing_s = std::numeric_limits<double>::quiet_NaN();
};

// The outcome of one flown episode, as evaluation records it.
struct DockingEpisodeResult {
  std::uint64_t seed = 0;                   // episode seed (replays the episode)
  dynamics::DockingEpisodeMetrics metrics;  // outcome and metrics (the judge's)
  bool success = false;                     // outcome docked
  double wall_time_s = 0.0;
};

class DockingEpisode {
 public:
  // `vehicle` is the nominal vehicle of the episode (its fill and slosh scales set), what every
  // controller knows; the truth is `vehicle` with `faults` applied. `scenario.time_limit` ends
  // the episode. `fdir` sets the thruster fault detection (off by its `enabled`, and with ideal
  // actuation, which has no thrusters). Throws InputError for a vehicle, faults or fdir settings
  // that do not validate.
  DockingEpisode(const dynamics::TankerSpec& vehicle, const dynamics::DockingScenarioSpec& scenario,
                 const dynamics::FaultsSpec& faults, const fdir::ThrusterFdirSpec& fdir);

  // The truth's slosh loads from an outside provider (dynamics/slosh/slosh_load_provider.h: a
  // CFD co-simulation) instead of the built-in pendulum, for every episode Reset afterwards;
  // null restores the built-in pendulum. `provider` must outlive the episode.
  void SetSloshLoadProvider(dynamics::SloshLoadProvider* provider);

  // Starts at the true state `start`, every valve open and nothing detected. The episode's own
  // draws come from `episode_seed`, each from a generator of its own: the navigation errors
  // (when the faults have any; the start is measured through them, their first draw) and the
  // failure times the faults give as ranges.
  void Reset(const dynamics::TankerState& start, std::uint64_t episode_seed);
  // One control step under the commanded body wrench [N; N m about the dry CoM]. A command that
  // is not finite ends the episode as non-finite without a step. Returns the judgement.
  dynamics::DockingOutcome Step(const dynamics::TankerWrench& command);

  bool running() const { return outcome_ == dynamics::DockingOutcome::kRunning; }
  dynamics::DockingOutcome outcome() const { return outcome_; }
  // The nominal vehicle (stable address for the episode's life) and the truth (the nominal one
  // without truth faults).
  const dynamics::TankerModel& model() const { return *model_; }
  const dynamics::TankerModel& truth_model() const { return truth_model_ ? *truth_model_ : *model_; }
  const dynamics::DockingScenarioSpec& scenario() const { return monitor_.scenario(); }
  const dynamics::FaultsSpec& faults() const { return faults_; }
  const dynamics::TankerState& start() const { return start_; }
  const dynamics::TankerState& state() const { return state_; }        // the truth
  const dynamics::TankerState& measured() const { return measured_; }  // what controllers see
  // True when the faults have navigation errors (the measured state is not the truth).
  bool navigated() const { return dynamics::AnyNavigationError(faults_.navigation); }
  const dynamics::TankerStepOutput& last_step_output() const { return step_output_; }
  const dynamics::DockingMonitor& monitor() const { return monitor_; }
  const dynamics::DockingEpisodeMetrics& metrics() const { return monitor_.metrics(); }
  // Thruster fault detection: on for this episode; what it has concluded; the thrusters the
  // allocation leaves out (bit i: thruster i); the truth's valves.
  bool fdir_enabled() const { return detector_.enabled(); }
  const fdir::ThrusterFaultDetector& fault_detector() const { return detector_; }
  const fdir::ThrusterFaultReport& fault_report() const { return detector_.report(); }
  std::uint16_t excluded_thrusters() const { return excluded_; }
  const TruthThrusterFault& truth_fault() const { return truth_fault_; }
  const dynamics::ThrusterValves& valves() const { return valves_; }
  // The part of the last command the healthy thrusters could not give (the allocation's closest
  // reachable wrench, pwm_allocation.h) [N; N m, body]: zero inside the wrench set.
  const dynamics::TankerWrench& unachieved_wrench() const { return step_output_.pwm.unachieved; }

  // The least translational impulse from the start to the docked state in the episode's
  // flight time (docs/physics.md 5a, mpc/docking/fuel_floor.h) [N s], for the truth's mass and a
  // contact at `contact_speed`; NaN unless the episode docked or when the floor problem has
  // no solution.
  double FuelFloor(double contact_speed) const;

  // The time-varying state in three parts, for a bit-identical resume (Task::SaveState writes
  // them among its own): the truth's motion and last slosh loads and impulse; the judge; the
  // navigation errors' generator and the measured state (written only when navigated()).
  void SaveMotion(StateWriter* out) const;
  void LoadMotion(StateReader* in);
  void SaveJudge(StateWriter* out) const { monitor_.Save(out); }
  void LoadJudge(StateReader* in);
  void SaveNavigation(StateWriter* out) const;
  void LoadNavigation(StateReader* in);
  // The fault detection's statistics and report, the valves and the allocation's excluded
  // thrusters (when the detection is on), and the truth fault's first firing (when the truth
  // has a failed-off or stuck-on thruster).
  void SaveFdir(StateWriter* out) const;
  void LoadFdir(StateReader* in);

 private:
  std::unique_ptr<dynamics::TankerModel> model_;
  std::unique_ptr<dynamics::TankerModel> truth_model_;  // null: no truth faults
  dynamics::FaultsSpec faults_;
  dynamics::NavigationErrors navigation_;  // inactive without navigation errors
  dynamics::DockingMonitor monitor_;
  dynamics::TankerState start_;
  dynamics::TankerState state_;
  dynamics::TankerState measured_;
  dynamics::TankerStepOutput step_output_;
  dynamics::DockingOutcome outcome_ = dynamics::DockingOutcome::kRunning;
  dynamics::SloshLoadProvider* slosh_provider_ = nullptr;
  std::unique_ptr<dynamics::OutsideSloshStepper> outside_slosh_;  // null: the built-in pendulum
  fdir::ThrusterFaultDetector detector_;
  dynamics::ThrusterValves valves_;
  std::uint16_t excluded_ = 0;
  TruthThrusterFault truth_fault_;
};

// What flies a docking episode: the command of each control step from what the vehicle
// observes. Begin is called once after the episode's Reset, Command once per step while the
// episode runs, and AfterStep after each step (the last one included), before any observer.
class DockingEpisodeController {
 public:
  virtual ~DockingEpisodeController() = default;
  virtual void Begin(const DockingEpisode& episode) = 0;
  virtual dynamics::TankerWrench Command(const DockingEpisode& episode) = 0;
  virtual void AfterStep(const DockingEpisode& /*episode*/) {}
  // The MPC guidance that flies or guides the vehicle (its reference goes into histories, its
  // statistics into records); null without one.
  virtual const mpc::MpcDockingController* guidance() const { return nullptr; }
};

// A state-feedback controller (dynamics::DockingController) given the measured state.
class MeasuredStateController : public DockingEpisodeController {
 public:
  // `inner` must outlive this; `guidance` is what guidance() reports (the MPC-only controller
  // itself, or null).
  explicit MeasuredStateController(dynamics::DockingController* inner,
                                   const mpc::MpcDockingController* guidance = nullptr)
      : inner_(inner), guidance_(guidance) {}
  void Begin(const DockingEpisode& episode) override { inner_->Reset(episode.measured()); }
  dynamics::TankerWrench Command(const DockingEpisode& episode) override {
    return inner_->Act(episode.measured());
  }
  const mpc::MpcDockingController* guidance() const override { return guidance_; }

 private:
  dynamics::DockingController* inner_;
  const mpc::MpcDockingController* guidance_;
};

// Receives every step that was taken and left a finite state (for histories and logs).
class DockingEpisodeObserver {
 public:
  virtual ~DockingEpisodeObserver() = default;
  virtual void OnStep(const DockingEpisode& episode) = 0;
};

// Flies `episode` (already Reset) with `controller` until the judge ends it; `observer` may be
// null.
void FlyDockingEpisode(DockingEpisode* episode, DockingEpisodeController* controller,
                       DockingEpisodeObserver* observer);

}  // namespace sloshdock::tasks
