// Attitude tracking of the MPC-only controller: an LQR on the attitude error dynamics
// linearised about the reference attitude (which is fixed in the rotating RSW frame), with the
// liquid treated as rigid mass.
//
// Error: delta_theta = 2 vec(q_ref^-1 (x) q) (small-angle rotation vector, body axes) and
// delta_omega = w - C_R^B [0, 0, n] (rate relative to RSW). Per body axis the linearised
// dynamics are a double integrator in the angular acceleration alpha; the discrete LQR gain
// (weights from the requested bandwidth and damping) gives alpha_cmd, and the torque that
// produces it on the rigid hub, given the commanded force, follows from the hub mass matrix
// (the dry CoM is not the vehicle's CoM, so a force also turns the hub), plus gyroscopic
// compensation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"
#include "sloshdock/mpc/attitude/attitude_tracker_spec.h"

namespace sloshdock::mpc {

class AttitudeTracker {
 public:
  // control_step [s] of the controller; the model supplies inertia, first moment and limits.
  AttitudeTracker(const AttitudeTrackerSpec& spec, const dynamics::TankerModel& model);

  // Body torque [N m] to track q_ref (fixed in RSW) while `force_body` [N] is applied.
  Eigen::Vector3d Torque(const dynamics::TankerState& state, const Eigen::Quaterniond& q_ref,
                         const Eigen::Vector3d& force_body) const;

  // LQR gains on [delta_theta, delta_omega] per axis [1/s^2, 1/s].
  double angle_gain() const { return angle_gain_; }
  double rate_gain() const { return rate_gain_; }

 private:
  AttitudeTrackerSpec spec_;
  double mean_motion_ = 0.0;
  Eigen::Matrix3d inertia_ = Eigen::Matrix3d::Zero();  // rigid-liquid hub inertia [kg m^2]
  Eigen::Vector3d first_moment_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d alpha_from_force_ = Eigen::Matrix3d::Zero();   // P21 of the inverse mass matrix
  Eigen::Matrix3d torque_from_alpha_ = Eigen::Matrix3d::Zero();  // P22^-1
  Eigen::Vector3d torque_limit_ = Eigen::Vector3d::Zero();
  double angle_gain_ = 0.0;
  double rate_gain_ = 0.0;
};

// Discrete LQR gain [k_angle, k_rate] of the double integrator x = [theta, omega], input
// alpha, step dt, weights diag(q_angle, q_rate) and r = 1 (Riccati iteration to convergence).
Eigen::Vector2d DoubleIntegratorLqrGain(double dt, double q_angle, double q_rate);

}  // namespace sloshdock::mpc
