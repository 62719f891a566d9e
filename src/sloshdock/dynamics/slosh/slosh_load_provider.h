// The seam through which the hub's slosh loads can come from outside the simulator's own
// pendulum: a provider (a CFD co-simulation, or any other liquid model) is handed the hub's
// motion over each physics substep and returns the loads the liquid puts on the tank over the
// next one.
//
//   frames   every vector is in body axes; the force is the one the liquid's moving part puts
//            on the tank, the torque is about the dry CoM (the hub's reference point), both as
//            SloshLoads (slosh_loads.h) and both including any hinge or wall friction.
//   mass     the provider declares which part of the liquid the hub carries as rigid mass at
//            the tank centre (rigid_liquid_mass); the rest is the provider's, whose inertia
//            reaches the hub only through the returned loads.
//   calls    the built-in pendulum is not a provider: it stays inside the RK4 step, coupled
//            implicitly, bit-identical (StepTanker). An outside provider (OutsideSloshStepper,
//            tanker_step.h) is called once per physics substep, after the hub has flown it under
//            the loads it returned before, with the hub's motion over that substep; what it
//            returns is held constant over the next substep (an explicit, staggered coupling:
//            first order in the substep). Start is called once, at the episode's start, for
//            the first substep's loads.
//   re-calls a coupling that sub-iterates may call Advance again for the same substep (the same
//            index, another motion): the provider then starts that substep over from its state
//            at the substep's start.
#pragma once

#include <Eigen/Core>

#include "sloshdock/dynamics/slosh/slosh_loads.h"

namespace sloshdock::dynamics {

// The hub's motion over one physics substep [start_time, end_time], at its two ends (the
// provider interpolates in between as it sees fit).
struct HubMotion {
  long substep = 0;                 // index within the episode, from 0
  double start_time = 0.0, end_time = 0.0;  // [s]
  // The dry CoM's non-gravitational inertial acceleration a [m/s^2], the angular velocity w
  // [rad/s] and the angular acceleration alpha [rad/s^2], body axes.
  Eigen::Vector3d acceleration_start = Eigen::Vector3d::Zero(), acceleration_end = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_start = Eigen::Vector3d::Zero(), rate_end = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_acceleration_start = Eigen::Vector3d::Zero(),
                  angular_acceleration_end = Eigen::Vector3d::Zero();
};

class SloshLoadProvider {
 public:
  virtual ~SloshLoadProvider() = default;
  // The liquid mass [kg] the hub carries rigidly at the tank centre (0 for a CFD liquid that is
  // all the provider's; m_L - m1 for an equivalent pendulum).
  virtual double rigid_liquid_mass() const = 0;
  // The loads over the first substep, from the liquid's start (the simulator's pendulum state:
  // its unit direction and inertial rate, body axes, which a CFD provider turns into an initial
  // free surface) and the hub's motion at the start with no slosh load (a zero-length
  // `start_motion` at the start time).
  virtual SloshLoads Start(const Eigen::Vector3d& pendulum_direction, const Eigen::Vector3d& pendulum_rate,
                           const HubMotion& start_motion) = 0;
  // The loads over substep motion.substep + 1, after the hub flew substep motion.substep
  // (see "calls" and "re-calls" above).
  virtual SloshLoads Advance(const HubMotion& motion) = 0;
};

}  // namespace sloshdock::dynamics
