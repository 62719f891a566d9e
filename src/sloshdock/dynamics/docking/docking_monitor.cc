#include "sloshdock/dynamics/docking/docking_monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"

namespace sloshdock::dynamics {

const char* ToString(DockingOutcome outcome) {
  switch (outcome) {
    case DockingOutcome::kRunning: return "running";
    case DockingOutcome::kDocked: return "docked";
    case DockingOutcome::kContactOutOfTolerance: return "contact_out_of_tolerance";
    case DockingOutcome::kSpeedViolation: return "speed_violation";
    case DockingOutcome::kLeftZone: return "left_zone";
    case DockingOutcome::kKeepOut: return "keep_out";
    case DockingOutcome::kTimeLimit: return "time_limit";
    case DockingOutcome::kNonFinite: return "non_finite";
  }
  return "unknown";
}

const char* ToString(OutcomeClass outcome_class) {
  switch (outcome_class) {
    case OutcomeClass::kDocked: return "docked";
    case OutcomeClass::kSafeAbort: return "safe_abort";
    case OutcomeClass::kUnsafe: return "unsafe";
  }
  return "unknown";
}

OutcomeClass ClassifyOutcome(const DockingEpisodeMetrics& m) {
  if (m.outcome == DockingOutcome::kDocked) return OutcomeClass::kDocked;
  // The collision-avoidance manoeuvre is not flown yet: the time limit is the one way to abort.
  if (m.outcome == DockingOutcome::kTimeLimit && !m.violated && m.ended_passively_safe) {
    return OutcomeClass::kSafeAbort;
  }
  return OutcomeClass::kUnsafe;
}

namespace {
// Of `outside` steps outside the keep-out sphere, the share of the `safe` ones; NaN without any.
double PassiveSafeShare(int safe, int outside) {
  return outside > 0 ? static_cast<double>(safe) / outside : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

DockingMonitor::DockingMonitor(const DockingScenarioSpec& scenario, double mean_motion,
                               double control_step, double time_limit)
    : scenario_(scenario),
      mean_motion_(mean_motion),
      passive_safety_(BuildPassiveSafetyCheck(mean_motion, scenario.keep_out_radius,
                                              OrbitPeriod(mean_motion))),
      time_limit_(time_limit) {
  RequirePositive("control_step", control_step);
  RequirePositive("time_limit", time_limit);
  const int window = std::max(1, static_cast<int>(std::lround(100.0 / control_step)));
  force_squares_.assign(window, 0.0);
  torque_squares_.assign(window, 0.0);
}

void DockingMonitor::Reset(const TankerState& initial) {
  metrics_ = DockingEpisodeMetrics();
  start_time_ = initial.time;
  last_errors_ = ComputeDockingErrors(scenario_, initial, mean_motion_);
  last_violation_ = DockingViolation();
  metrics_.final_errors = last_errors_;
  std::fill(force_squares_.begin(), force_squares_.end(), 0.0);
  std::fill(torque_squares_.begin(), torque_squares_.end(), 0.0);
  window_count_ = 0;
  window_next_ = 0;
  steps_outside_keep_out_ = 0;
  passively_safe_steps_ = 0;
}

DockingOutcome DockingMonitor::MarkNonFinite() {
  SLOSHDOCK_ASSERT(metrics_.outcome == DockingOutcome::kRunning, "episode already ended");
  metrics_.outcome = DockingOutcome::kNonFinite;
  FinishRms();
  return metrics_.outcome;
}

DockingOutcome DockingMonitor::Update(const TankerState& state, const TankerStepOutput& out) {
  SLOSHDOCK_ASSERT(metrics_.outcome == DockingOutcome::kRunning, "episode already ended");
  if (!out.state_finite) return MarkNonFinite();
  ++metrics_.steps;
  metrics_.elapsed_time = state.time - start_time_;
  metrics_.control_effort += out.pwm.impulse;

  // Slosh loads over the last 100 s.
  force_squares_[window_next_] = out.slosh_mean.force_body.squaredNorm();
  torque_squares_[window_next_] = out.slosh_mean.torque_body.squaredNorm();
  window_next_ = (window_next_ + 1) % static_cast<int>(force_squares_.size());
  window_count_ = std::min(window_count_ + 1, static_cast<int>(force_squares_.size()));

  // Constraints on the new state.
  const DockingViolation v = ComputeDockingViolation(scenario_, state);
  last_violation_ = v;
  DockingViolation& peak = metrics_.peak_violation;
  peak.zone = std::max(peak.zone, v.zone);
  peak.keep_out = std::max(peak.keep_out, v.keep_out);
  peak.speed = std::max(peak.speed, v.speed);
  metrics_.violated = metrics_.violated || v.Max() > 0.0;

  // Passive safety of the new state, counted outside the keep-out sphere.
  const bool outside_keep_out = state.r_rsw.norm() > scenario_.keep_out_radius;
  const bool passively_safe =
      outside_keep_out && DriftStaysClear(passive_safety_, state.r_rsw, state.v_rsw);
  if (outside_keep_out) {
    ++steps_outside_keep_out_;
    if (passively_safe) ++passively_safe_steps_;
    metrics_.passive_safe_share = PassiveSafeShare(passively_safe_steps_, steps_outside_keep_out_);
  }

  // Errors, then the ends in order: contact, zone, keep-out, time limit.
  const DockingErrors previous = last_errors_;
  last_errors_ = ComputeDockingErrors(scenario_, state, mean_motion_);
  metrics_.final_errors = last_errors_;
  DockingOutcome outcome = DockingOutcome::kRunning;
  if (PortPlaneReached(last_errors_) && !PortPlaneReached(previous) &&
      OnTargetFace(scenario_, last_errors_)) {
    metrics_.contact = true;
    // The lateral offset at the crossing, interpolated linearly inside the step.
    const double gap_drop = previous.port_s_gap - last_errors_.port_s_gap;
    const double f = gap_drop > 0.0 ? std::clamp(previous.port_s_gap / gap_drop, 0.0, 1.0) : 1.0;
    last_errors_.lateral_misalignment =
        previous.lateral_misalignment +
        f * (last_errors_.lateral_misalignment - previous.lateral_misalignment);
    metrics_.final_errors = last_errors_;
    metrics_.contact_lateral_misalignment = last_errors_.lateral_misalignment;
    if (!ContactWithinEnvelope(scenario_.capture, last_errors_)) {
      outcome = DockingOutcome::kContactOutOfTolerance;
    } else if (v.zone > 0.0 || v.keep_out > 0.0) {
      outcome = v.zone > 0.0 ? DockingOutcome::kLeftZone : DockingOutcome::kKeepOut;
    } else if (metrics_.violated) {
      outcome = DockingOutcome::kSpeedViolation;
    } else {
      outcome = DockingOutcome::kDocked;
      metrics_.docked_precisely = ContactWithinEnvelope(scenario_.precision, last_errors_);
    }
  } else if (v.zone > 0.0) {
    outcome = DockingOutcome::kLeftZone;
  } else if (v.keep_out > 0.0) {
    outcome = DockingOutcome::kKeepOut;
  } else if (metrics_.elapsed_time >= time_limit_ - 1e-9) {
    outcome = DockingOutcome::kTimeLimit;
  }
  metrics_.outcome = outcome;
  if (outcome != DockingOutcome::kRunning) {
    metrics_.ended_passively_safe = passively_safe;
    FinishRms();
  }
  return outcome;
}

void DockingMonitor::FinishRms() {
  double force_sum = 0.0, torque_sum = 0.0;
  for (int i = 0; i < window_count_; ++i) {
    force_sum += force_squares_[i];
    torque_sum += torque_squares_[i];
  }
  if (window_count_ > 0) {
    metrics_.slosh_force_rms = std::sqrt(force_sum / window_count_);
    metrics_.slosh_torque_rms = std::sqrt(torque_sum / window_count_);
  }
}

namespace {
void SaveErrors(const DockingErrors& e, StateWriter* out) {
  for (double v : {e.position, e.speed, e.attitude, e.rate, e.port_s_gap, e.lateral_misalignment,
                   e.closing_speed, e.lateral_speed}) {
    out->Value(v);
  }
}
void LoadErrors(StateReader* in, DockingErrors* e) {
  for (double* v : {&e->position, &e->speed, &e->attitude, &e->rate, &e->port_s_gap,
                    &e->lateral_misalignment, &e->closing_speed, &e->lateral_speed}) {
    *v = in->Value<double>("docking errors");
  }
}
void SaveViolation(const DockingViolation& v, StateWriter* out) {
  out->Value(v.zone);
  out->Value(v.keep_out);
  out->Value(v.speed);
}
void LoadViolation(StateReader* in, DockingViolation* v) {
  v->zone = in->Value<double>("violation");
  v->keep_out = in->Value<double>("violation");
  v->speed = in->Value<double>("violation");
}
}  // namespace

void DockingMonitor::Save(StateWriter* out) const {
  out->Value(start_time_);
  out->Value(metrics_.outcome);
  out->Value(metrics_.contact);
  out->Value(metrics_.violated);
  SaveErrors(metrics_.final_errors, out);
  out->Value(metrics_.contact_lateral_misalignment);
  out->Value(metrics_.elapsed_time);
  out->Value(metrics_.steps);
  out->Value(metrics_.control_effort);
  out->Value(metrics_.slosh_force_rms);
  out->Value(metrics_.slosh_torque_rms);
  SaveViolation(metrics_.peak_violation, out);
  SaveErrors(last_errors_, out);
  SaveViolation(last_violation_, out);
  out->Value(static_cast<std::int64_t>(force_squares_.size()));
  for (std::size_t i = 0; i < force_squares_.size(); ++i) {
    out->Value(force_squares_[i]);
    out->Value(torque_squares_[i]);
  }
  out->Value(window_count_);
  out->Value(window_next_);
  out->Value(steps_outside_keep_out_);
  out->Value(passively_safe_steps_);
  out->Value(metrics_.ended_passively_safe);
}

void DockingMonitor::Load(StateReader* in) {
  start_time_ = in->Value<double>("start time");
  metrics_.outcome = in->Value<DockingOutcome>("outcome");
  if (static_cast<int>(metrics_.outcome) < 0 ||
      static_cast<int>(metrics_.outcome) > static_cast<int>(DockingOutcome::kNonFinite)) {
    in->Fail("bad outcome");
  }
  metrics_.contact = in->Value<bool>("contact");
  metrics_.violated = in->Value<bool>("violated");
  LoadErrors(in, &metrics_.final_errors);
  metrics_.contact_lateral_misalignment = in->Value<double>("misalignment");
  metrics_.elapsed_time = in->Value<double>("elapsed time");
  metrics_.steps = in->Value<int>("steps");
  metrics_.control_effort = in->Value<double>("effort");
  metrics_.slosh_force_rms = in->Value<double>("rms");
  metrics_.slosh_torque_rms = in->Value<double>("rms");
  LoadViolation(in, &metrics_.peak_violation);
  LoadErrors(in, &last_errors_);
  LoadViolation(in, &last_violation_);
  if (in->Value<std::int64_t>("window size") != static_cast<std::int64_t>(force_squares_.size())) {
    in->Fail("slosh window size differs (another control step)");
  }
  for (std::size_t i = 0; i < force_squares_.size(); ++i) {
    force_squares_[i] = in->Value<double>("slosh window");
    torque_squares_[i] = in->Value<double>("slosh window");
  }
  window_count_ = in->Value<int>("window count");
  window_next_ = in->Value<int>("window index");
  if (window_count_ < 0 || window_count_ > static_cast<int>(force_squares_.size()) ||
      window_next_ < 0 || window_next_ >= static_cast<int>(force_squares_.size())) {
    in->Fail("bad slosh window index");
  }
  steps_outside_keep_out_ = in->Value<int>("steps outside the keep-out sphere");
  passively_safe_steps_ = in->Value<int>("passively safe steps");
  if (steps_outside_keep_out_ < 0 || passively_safe_steps_ < 0 ||
      passively_safe_steps_ > steps_outside_keep_out_ || steps_outside_keep_out_ > metrics_.steps) {
    in->Fail("bad passive safety counts");
  }
  metrics_.passive_safe_share = PassiveSafeShare(passively_safe_steps_, steps_outside_keep_out_);
  metrics_.ended_passively_safe = in->Value<bool>("ended passively safe");
}

}  // namespace sloshdock::dynamics
