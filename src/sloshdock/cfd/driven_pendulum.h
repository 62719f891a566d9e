// The equivalent pendulum of docs/physics.md section 4 driven by a prescribed tank motion (one way,
// like the CFD replay): the liquid loads on the tank that the model predicts on a recorded
// trajectory, for a given slosh mass, pendulum length and damping ratio.
//
// Rod equations (the coupled model's pendulum row, tanker_dynamics.cc, with the hub's motion
// given): a1 = a_c + L1 (beta x u + Omega x (Omega x u)) and m1 L1 u x a1 = tau_d give
// beta = tau_d / (m1 L1^2) - u x a_c / L1, with u' = (Omega - w) x u, Omega' = beta - w x Omega
// in body components and tau_d = -c (Omega - w) (perpendicular to u).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sloshdock/cfd/tank_motion.h"

namespace sloshdock::cfd {

struct PendulumParameters {
  double liquid_mass = 0.0;      // m_L [kg]
  double slosh_mass = 0.0;       // m1 [kg]
  double length = 0.0;           // L1 [m]
  double hinge_damping = 0.0;    // c at the reference acceleration [N m s/rad]
  // The damping law c(a) = c (max(a, floor) / a_ref)^exponent, a = |the tank centre's specific
  // acceleration| (slosh_damping.h); exponent 0 = a constant c.
  double damping_exponent = 0.0;
  double reference_acceleration = 1.0;        // a_ref [m/s^2]
  double damping_floor_acceleration = 1e-3;   // [m/s^2]
  // Quadratic hinge damping: the torque adds -c2 |w_rel| w_rel [N m s^2/rad^2] (0 = linear only).
  double quadratic_damping = 0.0;
  Eigen::Vector3d tank_offset = Eigen::Vector3d::Zero();  // b, tank centre from the dry CoM [m, body]
};

// The pendulum of a tanker model (its built slosh parameters).
PendulumParameters PendulumParametersOf(const dynamics::TankerModel& model);

// c = 2 zeta m1 L1^2 sqrt(a_ref / L1), the simulator's conversion (slosh_params.cc).
double HingeDampingFromRatio(double damping_ratio, double slosh_mass, double length,
                             double reference_acceleration);

// Liquid loads on the tank at one instant, body axes.
struct LiquidLoads {
  double time = 0.0;                                       // episode time [s]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();         // whole liquid on the tank [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();        // about the dry CoM [N m]
  Eigen::Vector3d slosh_force = Eigen::Vector3d::Zero();   // force + m_L a_c: beyond a rigid liquid [N]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();         // tank centre's specific accel [m/s^2]
};

// Loads at `times` (increasing, inside the motion), the pendulum starting at `direction_body`
// (unit) with relative rate `relative_rate_body` [rad/s] at the motion's start; RK4 with steps
// of at most `max_step` [s].
std::vector<LiquidLoads> ReplayPendulum(const TankMotion& motion, const PendulumParameters& params,
                                        const Eigen::Vector3d& direction_body,
                                        const Eigen::Vector3d& relative_rate_body,
                                        const std::vector<double>& times, double max_step = 0.05);

}  // namespace sloshdock::cfd
