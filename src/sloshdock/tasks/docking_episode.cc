#include "sloshdock/tasks/docking_episode.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/mpc/docking/fuel_floor.h"

namespace sloshdock::tasks {

namespace {

// The detection's settings for `model`: off without thrusters (ideal actuation).
fdir::ThrusterFdirSpec FdirFor(const dynamics::TankerModel& model, fdir::ThrusterFdirSpec spec) {
  if (model.spec.actuation != dynamics::ActuationKind::kThrusters) spec.enabled = false;
  return spec;
}


bool HasFailedOrStuckThruster(const dynamics::FaultsSpec& faults) {
  return !faults.thrusters.failed_off.empty() || !faults.thrusters.stuck_on.empty();
}

// The truth's first failed-off (else stuck-on) thruster and its onset in the episode's compiled
// fault times; not yet shown unless stuck on (none without such a fault).
TruthThrusterFault TruthFaultAtOnset(const dynamics::FaultsSpec& faults, const dynamics::TankerModel& truth) {
  TruthThrusterFault fault;
  if (!HasFailedOrStuckThruster(faults)) return fault;
  const dynamics::ThrusterFaultModel& compiled = truth.thruster_faults;
  fault.stuck_on = faults.thrusters.failed_off.empty();
  if (fault.stuck_on) {
    fault.thruster = compiled.stuck_on.front().thruster;
    fault.onset_s = fault.first_firing_s = compiled.stuck_on.front().start;
  } else {
    fault.thruster = faults.thrusters.failed_off.front().thruster;
    fault.onset_s = compiled.failed_from[fault.thruster];
  }
  return fault;
}

}  // namespace

DockingEpisode::DockingEpisode(const dynamics::TankerSpec& vehicle,
                               const dynamics::DockingScenarioSpec& scenario,
                               const dynamics::FaultsSpec& faults, const fdir::ThrusterFdirSpec& fdir)
    : model_(std::make_unique<dynamics::TankerModel>(dynamics::BuildTankerModel(vehicle))),
      faults_(faults),
      monitor_(scenario, model_->orbit.mean_motion, model_->spec.integrator.control_step,
               scenario.time_limit),
      detector_(FdirFor(*model_, fdir), *model_) {
  dynamics::ValidateFaultsSpec(faults_);
  if (dynamics::AnyTruthFault(faults_)) {
    truth_model_ = std::make_unique<dynamics::TankerModel>(dynamics::BuildTruthTankerModel(vehicle, faults_));
  }
}

void DockingEpisode::SetSloshLoadProvider(dynamics::SloshLoadProvider* provider) {
  slosh_provider_ = provider;
  outside_slosh_ = provider != nullptr ? std::make_unique<dynamics::OutsideSloshStepper>(truth_model(), provider)
                                       : nullptr;
}

void DockingEpisode::Reset(const dynamics::TankerState& start, std::uint64_t episode_seed) {
  if (dynamics::AnyNavigationError(faults_.navigation)) {
    navigation_ = dynamics::NavigationErrors(faults_.navigation, episode_seed);
  }
  if (dynamics::AnyDrawnThrusterFault(faults_.thrusters)) {
    dynamics::DrawThrusterFaultTimes(faults_.thrusters, episode_seed, &truth_model_->thruster_faults);
    // The outside provider's stepper keeps its own copy of the truth.
    if (outside_slosh_) SetSloshLoadProvider(slosh_provider_);
  }
  detector_.Reset();
  valves_ = dynamics::ThrusterValves();
  excluded_ = 0;
  truth_fault_ = TruthFaultAtOnset(faults_, truth_model());
  start_ = start;
  state_ = start;
  measured_ = navigation_.Measure(state_);
  step_output_ = dynamics::TankerStepOutput();
  monitor_.Reset(state_);
  outcome_ = dynamics::DockingOutcome::kRunning;
  if (outside_slosh_) outside_slosh_->Start(state_);
}

dynamics::DockingOutcome DockingEpisode::Step(const dynamics::TankerWrench& command) {
  SLOSHDOCK_ASSERT(running(), "docking episode stepped before Reset() or after its end");
  if (!command.allFinite()) {
    outcome_ = monitor_.MarkNonFinite();
    return outcome_;
  }
  const dynamics::TankerState measured_before = measured_;
  const double step_start = state_.time;
  const dynamics::ThrusterReconfiguration reconfiguration{&valves_, excluded_};
  if (outside_slosh_) {
    outside_slosh_->Step(reconfiguration, command, &state_, &step_output_);
  } else {
    dynamics::StepTanker(truth_model(), reconfiguration, command, &state_, &step_output_);
  }
  measured_ = navigation_.Measure(state_);
  if (truth_fault_.thruster >= 0 && std::isnan(truth_fault_.first_firing_s)) {
    const double on_time = step_output_.allocated_on_time(truth_fault_.thruster);
    if (on_time >= TruthThrusterFault::kVisibleFiring && step_start + on_time > truth_fault_.onset_s) {
      truth_fault_.first_firing_s = std::max(step_start, truth_fault_.onset_s);
    }
  }
  if (detector_.enabled() && !detector_.report().isolated && step_output_.state_finite) {
    detector_.Update(measured_before, measured_, step_output_.allocated_on_time);
    const fdir::ThrusterFaultReport& report = detector_.report();
    if (report.isolated) {
      // The isolated thruster's valve is commanded shut (a stuck-on one thus stops firing after
      // the valve delay) and the allocation flies without it from the next step.
      valves_.Close(report.thruster, state_.time);
      excluded_ = static_cast<std::uint16_t>(excluded_ | 1U << report.thruster);
    }
  }
  outcome_ = monitor_.Update(state_, step_output_);
  return outcome_;
}

double DockingEpisode::FuelFloor(double contact_speed) const {
  const dynamics::DockingEpisodeMetrics& m = metrics();
  if (m.outcome != dynamics::DockingOutcome::kDocked || !(m.elapsed_time > 0.0)) return std::nan("");
  const dynamics::TankerModel& truth = truth_model();
  mpc::Vector6 start;
  start << start_.r_rsw, start_.v_rsw;
  const mpc::FuelFloorResult floor = mpc::ComputeFuelFloor(mpc::DockingFuelFloorProblem(
      scenario(), start, truth.total_mass, truth.orbit.mean_motion, m.elapsed_time, contact_speed));
  return floor.status == mpc::QpStatus::kSolved ? floor.impulse : std::nan("");
}

void DockingEpisode::SaveMotion(StateWriter* out) const {
  out->Value(state_.time);
  out->Matrix(state_.r_rsw);
  out->Matrix(state_.v_rsw);
  out->Quaternion(state_.q_rsw_body);
  out->Matrix(state_.w_body);
  out->Matrix(state_.pendulum_direction_body);
  out->Matrix(state_.pendulum_rate_body);
  out->Matrix(step_output_.slosh_mean.force_body);
  out->Matrix(step_output_.slosh_mean.torque_body);
  out->Value(step_output_.pwm.impulse);
}

void DockingEpisode::LoadMotion(StateReader* in) {
  dynamics::TankerState& s = state_;
  s.time = in->Value<double>("time");
  in->Matrix("position", &s.r_rsw);
  in->Matrix("velocity", &s.v_rsw);
  s.q_rsw_body = in->Quaternion("attitude");
  in->Matrix("body rate", &s.w_body);
  in->Matrix("pendulum direction", &s.pendulum_direction_body);
  in->Matrix("pendulum rate", &s.pendulum_rate_body);
  in->Matrix("slosh force", &step_output_.slosh_mean.force_body);
  in->Matrix("slosh torque", &step_output_.slosh_mean.torque_body);
  step_output_.pwm.impulse = in->Value<double>("impulse");
  measured_ = state_;
}

void DockingEpisode::LoadJudge(StateReader* in) {
  monitor_.Load(in);
  outcome_ = monitor_.metrics().outcome;
}

void DockingEpisode::SaveNavigation(StateWriter* out) const {
  if (!dynamics::AnyNavigationError(faults_.navigation)) return;
  out->String(navigation_.SaveState());
  out->Matrix(measured_.r_rsw);
  out->Matrix(measured_.v_rsw);
  out->Quaternion(measured_.q_rsw_body);
  out->Matrix(measured_.w_body);
}

void DockingEpisode::LoadNavigation(StateReader* in) {
  measured_ = state_;
  if (!dynamics::AnyNavigationError(faults_.navigation)) return;
  try {
    navigation_.LoadState(in->String("navigation errors"));
  } catch (const InputError&) {
    in->Fail("bad navigation errors state");
  }
  in->Matrix("measured position", &measured_.r_rsw);
  in->Matrix("measured velocity", &measured_.v_rsw);
  measured_.q_rsw_body = in->Quaternion("measured attitude");
  in->Matrix("measured body rate", &measured_.w_body);
}

void DockingEpisode::SaveFdir(StateWriter* out) const {
  if (HasFailedOrStuckThruster(faults_)) {
    // The episode's drawn failure and stuck-on times, and when the fault first showed.
    const dynamics::ThrusterFaultModel& compiled = truth_model_->thruster_faults;
    for (double from : compiled.failed_from) out->Value(from);
    out->Value(static_cast<std::int64_t>(compiled.stuck_on.size()));
    for (const dynamics::ThrusterStuckOn& stuck : compiled.stuck_on) {
      out->Value(stuck.start);
      out->Value(stuck.end);
    }
    out->Value(truth_fault_.first_firing_s);
  }
  if (!detector_.enabled()) return;
  out->String(detector_.SaveState());
  out->String(valves_.SaveState());
  out->Value(static_cast<int>(excluded_));
}

void DockingEpisode::LoadFdir(StateReader* in) {
  if (HasFailedOrStuckThruster(faults_)) {
    dynamics::ThrusterFaultModel& compiled = truth_model_->thruster_faults;
    for (double& from : compiled.failed_from) from = in->Value<double>("failure times");
    const auto windows = in->Value<std::int64_t>("stuck-on windows");
    if (windows != static_cast<std::int64_t>(faults_.thrusters.stuck_on.size())) in->Fail("stuck-on windows of another fault");
    for (dynamics::ThrusterStuckOn& stuck : compiled.stuck_on) {
      stuck.start = in->Value<double>("stuck-on start");
      stuck.end = in->Value<double>("stuck-on end");
    }
    truth_fault_ = TruthFaultAtOnset(faults_, truth_model());
    truth_fault_.first_firing_s = in->Value<double>("fault's first firing");
  }
  if (!detector_.enabled()) return;
  try {
    detector_.LoadState(in->String("fault detection"));
    valves_.LoadState(in->String("valves"));
  } catch (const InputError&) {
    in->Fail("bad fault detection or valves state");
  }
  const int excluded = in->Value<int>("excluded thrusters");
  if (excluded < 0 || excluded >= (1 << 12)) in->Fail("excluded thrusters out of range");
  excluded_ = static_cast<std::uint16_t>(excluded);
}

void FlyDockingEpisode(DockingEpisode* episode, DockingEpisodeController* controller,
                       DockingEpisodeObserver* observer) {
  controller->Begin(*episode);
  while (episode->running()) {
    const dynamics::TankerWrench command = controller->Command(*episode);
    episode->Step(command);
    controller->AfterStep(*episode);
    if (observer != nullptr && command.allFinite() && episode->last_step_output().state_finite) {
      observer->OnStep(*episode);
    }
  }
}

}  // namespace sloshdock::tasks
