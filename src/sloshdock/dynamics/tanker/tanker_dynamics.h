// Equations of motion of the coupled tanker: hub (6 DOF) + spherical slosh pendulum (2 DOF),
// one multibody system (docs/physics.md section 4), in the target's RSW frame.
//
// Formulation (derivation in docs of tanker_dynamics.cc): the unknown accelerations are the
// dry CoM's non-gravitational inertial acceleration a (body components), the hub's angular
// acceleration alpha (body) and the rod's inertial angular acceleration beta (body). The
// mass matrix [[A, C^T], [C, m1 L1^2 I]] is symmetric positive definite; A (hub) is constant,
// so each evaluation solves a 3x3 Schur complement. Gravity acts uniformly on the vehicle (the
// chaser is metres across, the orbit 7000 km): the hub's dry CoM follows the orbit model plus
// C_B^R a, and no gravity-gradient torque is modelled.
#pragma once

#include <Eigen/Core>

#include "sloshdock/dynamics/slosh/slosh_loads.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"

namespace sloshdock::dynamics {

using TankerWrench = Eigen::Matrix<double, 6, 1>;  // [force N; torque N m], body, about dry CoM


// dx/dt at x under the body wrench `applied` (constant thrust of the current window). Writes
// the slosh loads at x when `loads` is not null. Allocation-free.
void TankerDerivative(const TankerModel& model, const TankerVector& x, const TankerWrench& applied,
                      TankerVector* dx, SloshLoads* loads);
// The same with the hinge coefficient c [N m s/rad] given (the damping law's value for the
// step, tanker_step.cc); the overload above uses model.slosh.hinge_damping.
void TankerDerivative(const TankerModel& model, const TankerVector& x, const TankerWrench& applied,
                      double hinge_damping, TankerVector* dx, SloshLoads* loads);

// Restores the constraints after an integrator substep: unit quaternion, unit pendulum
// direction, rod rate perpendicular to the rod (and locked for a rigid or frozen liquid).
void ProjectTankerConstraints(const TankerModel& model, TankerVector* x);

// Whole-system momentum and energy in a non-rotating frame at the RSW origin (velocities
// include n x r; with orbit model `inertial` this is an inertial frame and, without thrust
// and damping, all of it is conserved).
struct TankerInvariants {
  Eigen::Vector3d linear_momentum = Eigen::Vector3d::Zero();  // [kg m/s, RSW axes]
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero(); // about the system CoM [kg m^2/s]
  double kinetic_energy = 0.0;                                // [J]
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();   // system CoM [m, RSW]
};

TankerInvariants ComputeTankerInvariants(const TankerModel& model, const TankerState& state);

// Slosh-mass position relative to the tank centre [m, body] and the pendulum's angular rate
// relative to the tank [rad/s, body].
Eigen::Vector3d PendulumRelativeRate(const TankerState& state);

}  // namespace sloshdock::dynamics
