// One control step of the tanker: thrusters -> slosh and hub coupling -> integrate -> derived
// outputs (docs/design.md rule 2).
#pragma once

#include <cstdint>

#include "sloshdock/dynamics/slosh/slosh_load_provider.h"
#include "sloshdock/dynamics/tanker/tanker_dynamics.h"
#include "sloshdock/dynamics/thrusters/pwm_allocation.h"
#include "sloshdock/dynamics/thrusters/thruster_valves.h"

namespace sloshdock::dynamics {

struct TankerStepOutput {
  PwmCommand<6, 12> pwm;        // on-times fired, commanded and realised wrench, impulse [N s]
  // The on-times the allocation commanded [s], before the truth's thruster faults and valves:
  // what the vehicle knows it asked for (pwm.on_time is what the truth fired).
  Eigen::Matrix<double, 12, 1> allocated_on_time = Eigen::Matrix<double, 12, 1>::Zero();
  SloshLoads slosh_mean;        // slosh force/torque averaged over the step [N, N m, body]
  SloshLoads slosh_end;         // slosh force/torque at the end of the step [N, N m, body]
  int substeps = 0;             // RK4 substeps taken
  bool state_finite = true;     // false if the state became NaN/inf (then left unchanged)
};

// What fault isolation has changed about a control step's thrusters: the truth's latch valves
// (thruster_valves.h; null = all open) and the thrusters the allocation leaves out (bit i:
// thruster i, AllocateTankerPwm; 0 = the nominal allocation). The default changes nothing.
struct ThrusterReconfiguration {
  const ThrusterValves* valves = nullptr;
  std::uint16_t excluded = 0;
};

// Advances `state` by one control step (model.spec.integrator.control_step) under the
// commanded body wrench [N; N m, about the dry CoM]. With thruster actuation the command is
// realised by PWM (saturated and flagged if outside the thrusters' wrench set); with ideal
// actuation it is applied exactly and constantly. A NaN command is a caller bug (asserted).
// If the integration produces a non-finite state, the state is left at its start value and
// out->state_finite is false. Allocation-free.
void StepTanker(const TankerModel& model, const TankerWrench& commanded_body, TankerState* state,
                TankerStepOutput* out);
// The same with the thrusters reconfigured (the default reconfiguration is bit-identical to the
// step above): the allocation spares the excluded thrusters, a shut valve's thruster fires
// nothing.
void StepTanker(const TankerModel& model, const ThrusterReconfiguration& reconfiguration,
                const TankerWrench& commanded_body, TankerState* state, TankerStepOutput* out);

// The tanker's control step with the slosh loads of an outside provider
// (slosh/slosh_load_provider.h): the same thrusters and PWM as StepTanker, the hub
// (OutsideSloshHubModel) integrated by RK4 substeps under the thrust plus the loads the provider
// returned for each substep, and the provider called after every substep. The state's pendulum
// fields are not used (they hold the locked direction). out->slosh_mean is the substeps' loads
// averaged over the step, out->slosh_end the loads held after it.
class OutsideSloshStepper {
 public:
  // `provider` must outlive this; `model` is the whole vehicle (its truth, with its faults).
  OutsideSloshStepper(const TankerModel& model, SloshLoadProvider* provider);
  // The episode's start: asks the provider for the first substep's loads.
  void Start(const TankerState& start);
  void Step(const TankerWrench& commanded_body, TankerState* state, TankerStepOutput* out);
  // The same with the thrusters reconfigured.
  void Step(const ThrusterReconfiguration& reconfiguration, const TankerWrench& commanded_body,
            TankerState* state, TankerStepOutput* out);
  const TankerModel& hub_model() const { return hub_; }

 private:
  TankerModel hub_;
  SloshLoadProvider* provider_;
  SloshLoads held_;   // the loads over the coming substep
  long substep_ = 0;  // index of the coming substep
  bool started_ = false;
};

// Maps a normalised action in [-1, 1]^6 to the wrench it commands (action .* wrench limits).
TankerWrench TankerWrenchFromAction(const TankerModel& model, const TankerWrench& action);

}  // namespace sloshdock::dynamics
