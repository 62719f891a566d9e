#include "sloshdock/dynamics/tanker/tanker_step.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/rk4.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"

namespace sloshdock::dynamics {

namespace {

using Windows = ThrustWindows<6, 12>;

// The truth's thrusters (tanker_faults.h) on the nominal allocation of the step starting at
// `time`: a stuck thruster fires at least for its window's overlap with the step, a failed one
// stops at its failure time; the realised wrench and the impulse are the truth's. Every
// thruster still switches on at the step's start (a stuck window inside a step is represented by
// its length, not its phase).
void ApplyThrusterFaults(const ThrusterFaultModel& faults, double time, double dt, PwmCommand<6, 12>* pwm) {
  for (const ThrusterStuckOn& stuck : faults.stuck_on) {
    const double overlap = std::min(time + dt, stuck.end) - std::max(time, stuck.start);
    if (overlap > 0.0) pwm->on_time(stuck.thruster) = std::max(pwm->on_time(stuck.thruster), overlap);
  }
  pwm->impulse = 0.0;
  for (int i = 0; i < 12; ++i) {
    pwm->on_time(i) = std::clamp(std::min(pwm->on_time(i), faults.failed_from[i] - time), 0.0, dt);
    pwm->impulse += faults.thrust[i] * pwm->on_time(i);
  }
  pwm->realised = faults.truth.influence * pwm->on_time / dt;
}

// The valves' cut of the step's on-times (thruster_valves.h), with the realised wrench and the
// impulse of what is left, through `layout` and each thruster's `thrust` [N].
void ApplyValves(const ThrusterValves& valves, const TankerThrusterLayout& layout,
                 const std::array<double, 12>* thrust, double time, double dt, PwmCommand<6, 12>* pwm) {
  valves.Apply(time, dt, &pwm->on_time);
  pwm->impulse = 0.0;
  for (int i = 0; i < 12; ++i) {
    pwm->impulse += (thrust != nullptr ? (*thrust)[i] : layout.spec.max_thrust) * pwm->on_time(i);
  }
  pwm->realised = layout.influence * pwm->on_time / dt;
}

// Phase 1: thrusters. Turns the command into on-times (the allocation's in `allocated`, the
// fired ones in pwm) and piecewise-constant thrust windows.
void ActuateThrusters(const TankerModel& model, const ThrusterReconfiguration& reconfiguration,
                      const TankerWrench& commanded, double time, Windows* windows, PwmCommand<6, 12>* pwm,
                      TankerThrusterLayout::OnTimes* allocated) {
  const double dt = model.spec.integrator.control_step;
  if (model.spec.actuation == ActuationKind::kIdeal) {
    *pwm = PwmCommand<6, 12>();
    allocated->setZero();
    pwm->commanded = commanded;
    pwm->realised = commanded;
    windows->window_count = 1;
    windows->start[0] = 0.0;
    windows->start[1] = dt;
    windows->wrench[0] = commanded;
    return;
  }
  AllocateTankerPwm(model.thrusters, reconfiguration.excluded, commanded, dt, pwm);
  *allocated = pwm->on_time;
  const TankerThrusterLayout::OnTimes no_previous = TankerThrusterLayout::OnTimes::Zero();
  const ThrusterValves* valves = reconfiguration.valves;
  const bool cut = valves != nullptr && valves->any_closed();
  if (model.thruster_faults.active) {
    ApplyThrusterFaults(model.thruster_faults, time, dt, pwm);
    if (cut) ApplyValves(*valves, model.thruster_faults.truth, &model.thruster_faults.thrust, time, dt, pwm);
    BuildThrustWindows(model.thruster_faults.truth, pwm->on_time, no_previous, dt, 0.0, windows);
    return;
  }
  if (cut) ApplyValves(*valves, model.thrusters, nullptr, time, dt, pwm);
  BuildThrustWindows(model.thrusters, pwm->on_time, no_previous, dt, 0.0, windows);
}

// Phases 2-3: slosh/hub coupling inside the derivative, RK4 substeps within each window. The
// slosh loads are sampled at the start of every substep for the step average.
// The hinge coefficient of the step (the damping law of slosh_params.h): at the step's mean
// thrust acceleration, the apparent gravity that the liquid's first mode feels (its period is
// many control steps; the thrust pulses within one are not resolved by it).
double StepHingeDamping(const TankerModel& model, const Windows& windows) {
  const SloshParams& s = model.slosh;
  if (s.damping_exponent == 0.0) return s.hinge_damping;
  const double dt = model.spec.integrator.control_step;
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();
  for (int k = 0; k < windows.window_count; ++k) {
    mean_force += (windows.start[k + 1] - windows.start[k]) / dt * windows.wrench[k].head<3>();
  }
  return HingeDampingAtAcceleration(s.hinge_damping, s.damping_exponent, s.reference_acceleration,
                                    s.damping_floor_acceleration, mean_force.norm() / model.total_mass);
}

int IntegrateWindows(const TankerModel& model, const Windows& windows, double hinge_damping, TankerVector* x,
                     SloshLoads* mean_loads) {
  const double dt = model.spec.integrator.control_step;
  const double max_substep = model.spec.integrator.max_substep;
  int substeps = 0;
  mean_loads->force_body.setZero();
  mean_loads->torque_body.setZero();
  for (int k = 0; k < windows.window_count; ++k) {
    const double duration = windows.start[k + 1] - windows.start[k];
    if (!(duration > 0.0)) continue;
    const TankerWrench& wrench = windows.wrench[k];
    const int count = std::max(1, static_cast<int>(std::ceil(duration / max_substep - 1e-9)));
    const double h = duration / count;
    for (int i = 0; i < count; ++i) {
      int stage = 0;
      SloshLoads loads;
      Rk4Step(x, h, [&](const TankerVector& state, TankerVector* dx) {
        TankerDerivative(model, state, wrench, hinge_damping, dx, stage == 0 ? &loads : nullptr);
        ++stage;
      });
      ProjectTankerConstraints(model, x);
      mean_loads->force_body += (h / dt) * loads.force_body;
      mean_loads->torque_body += (h / dt) * loads.torque_body;
    }
    substeps += count;
  }
  return substeps;
}

// The hub's non-gravitational acceleration and angular acceleration (body) at x under `applied`
// (a hub without a free pendulum), from the same derivative the integrator uses.
void HubAccelerations(const TankerModel& hub, const TankerVector& x, const TankerWrench& applied,
                      Eigen::Vector3d* acceleration, Eigen::Vector3d* angular_acceleration) {
  TankerVector dx;
  TankerDerivative(hub, x, applied, hub.slosh.hinge_damping, &dx, nullptr);
  const Eigen::Vector4d q = x.segment<4>(6);
  const Eigen::Matrix3d body_to_rsw = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).toRotationMatrix();
  const Eigen::Vector3d v = x.segment<3>(3);
  *acceleration = body_to_rsw.transpose() * (dx.segment<3>(3) - RelativeGravityAcceleration(hub.orbit, x.segment<3>(0), v));
  *angular_acceleration = dx.segment<3>(10);
}

TankerWrench LoadsWrench(const SloshLoads& loads) {
  TankerWrench w;
  w << loads.force_body, loads.torque_body;
  return w;
}

}  // namespace

OutsideSloshStepper::OutsideSloshStepper(const TankerModel& model, SloshLoadProvider* provider)
    : hub_(OutsideSloshHubModel(model, provider->rigid_liquid_mass())), provider_(provider) {}

void OutsideSloshStepper::Start(const TankerState& start) {
  const TankerVector x = PackTankerState(start);
  HubMotion motion;
  motion.substep = -1;
  motion.start_time = motion.end_time = start.time;
  motion.rate_start = motion.rate_end = start.w_body;
  HubAccelerations(hub_, x, TankerWrench::Zero(), &motion.acceleration_start, &motion.angular_acceleration_start);
  motion.acceleration_end = motion.acceleration_start;
  motion.angular_acceleration_end = motion.angular_acceleration_start;
  held_ = provider_->Start(start.pendulum_direction_body, start.pendulum_rate_body, motion);
  substep_ = 0;
  started_ = true;
}

void OutsideSloshStepper::Step(const TankerWrench& commanded_body, TankerState* state, TankerStepOutput* out) {
  Step(ThrusterReconfiguration(), commanded_body, state, out);
}

void OutsideSloshStepper::Step(const ThrusterReconfiguration& reconfiguration, const TankerWrench& commanded_body,
                               TankerState* state, TankerStepOutput* out) {
  SLOSHDOCK_ASSERT(started_, "OutsideSloshStepper::Step before Start");
  SLOSHDOCK_ASSERT(commanded_body.allFinite(), "OutsideSloshStepper: commanded wrench is not finite");
  Windows windows;
  ActuateThrusters(hub_, reconfiguration, commanded_body, state->time, &windows, &out->pwm, &out->allocated_on_time);
  const double dt = hub_.spec.integrator.control_step;
  const double max_substep = hub_.spec.integrator.max_substep;
  TankerVector x = PackTankerState(*state);
  const TankerVector start = x;
  double time = state->time;
  out->substeps = 0;
  out->slosh_mean = SloshLoads();
  for (int k = 0; k < windows.window_count; ++k) {
    const double duration = windows.start[k + 1] - windows.start[k];
    if (!(duration > 0.0)) continue;
    const int count = std::max(1, static_cast<int>(std::ceil(duration / max_substep - 1e-9)));
    const double h = duration / count;
    for (int i = 0; i < count; ++i) {
      // The hub flies the substep under the thrust and the loads held over it.
      const TankerWrench applied = windows.wrench[k] + LoadsWrench(held_);
      HubMotion motion;
      motion.substep = substep_;
      motion.start_time = time;
      motion.end_time = time + h;
      motion.rate_start = x.segment<3>(10);
      HubAccelerations(hub_, x, applied, &motion.acceleration_start, &motion.angular_acceleration_start);
      Rk4Step(&x, h, [&](const TankerVector& y, TankerVector* dy) {
        TankerDerivative(hub_, y, applied, hub_.slosh.hinge_damping, dy, nullptr);
      });
      ProjectTankerConstraints(hub_, &x);
      motion.rate_end = x.segment<3>(10);
      HubAccelerations(hub_, x, applied, &motion.acceleration_end, &motion.angular_acceleration_end);
      out->slosh_mean.force_body += (h / dt) * held_.force_body;
      out->slosh_mean.torque_body += (h / dt) * held_.torque_body;
      held_ = provider_->Advance(motion);
      ++substep_;
      time += h;
    }
    out->substeps += count;
  }
  out->slosh_end = held_;
  out->state_finite = x.allFinite();
  if (!out->state_finite) x = start;
  UnpackTankerState(x, state);
  if (out->state_finite) state->time += dt;
}

TankerWrench TankerWrenchFromAction(const TankerModel& model, const TankerWrench& action) {
  return WrenchFromAction(model.thrusters, action);
}

void StepTanker(const TankerModel& model, const TankerWrench& commanded_body, TankerState* state,
                TankerStepOutput* out) {
  StepTanker(model, ThrusterReconfiguration(), commanded_body, state, out);
}

void StepTanker(const TankerModel& model, const ThrusterReconfiguration& reconfiguration,
                const TankerWrench& commanded_body, TankerState* state, TankerStepOutput* out) {
  SLOSHDOCK_ASSERT(commanded_body.allFinite(), "StepTanker: commanded wrench is not finite");
  Windows windows;
  ActuateThrusters(model, reconfiguration, commanded_body, state->time, &windows, &out->pwm, &out->allocated_on_time);

  TankerVector x = PackTankerState(*state);
  const TankerVector start = x;
  const double hinge_damping = StepHingeDamping(model, windows);
  out->substeps = IntegrateWindows(model, windows, hinge_damping, &x, &out->slosh_mean);

  // Phase 4: derived outputs, or a reported failure that leaves the state untouched.
  out->state_finite = x.allFinite();
  if (!out->state_finite) x = start;
  TankerVector dx;
  const TankerWrench& last_wrench = windows.wrench[windows.window_count - 1];
  TankerDerivative(model, x, last_wrench, hinge_damping, &dx, &out->slosh_end);
  UnpackTankerState(x, state);
  if (out->state_finite) state->time += model.spec.integrator.control_step;
}

}  // namespace sloshdock::dynamics
