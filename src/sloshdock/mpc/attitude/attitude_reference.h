// Attitude reference trajectory for the RL-MPC reward (paper eq. 16, docs/physics.md sections 7, 8).
//
// The MPC docking planner plans only translation; the MPC-only controller tracks the docking
// attitude (fixed in RSW) with the LQR of attitude_tracker.h. The reference attitude
// trajectory is the closed loop that tracker is designed for: at each plan time t0 it starts
// from the measured attitude error and relative rate and follows, per body axis, the
// second-order error dynamics
//
//   theta'' + 2 zeta wn theta' + wn^2 theta = 0,
//
// with wn = AttitudeTrackerSpec::bandwidth [rad/s] and zeta = AttitudeTrackerSpec::damping [-],
// solved in closed form for every damping the spec allows (under-damped zeta < 1, critically
// damped zeta = 1 and over-damped zeta > 1, in one formula that is continuous across zeta = 1).
//
// Conventions:
// - Error quaternion q_e = q_ref^-1 (x) q: the body attitude q relative to the reference
//   attitude q_ref (both body -> RSW, math/rotation.h), sign chosen so that q4 >= 0 (the
//   shortest rotation, angle in [0, pi]).
// - theta = rotation vector of q_e [rad, body axes]: angle times unit axis.
// - The relative rate w_rel = w_body - C_R^B [0, 0, n] (dynamics::BodyRateRelativeToRsw)
//   [rad/s, body] is taken as theta' at the plan time. (The exact rotation-vector rate differs
//   from w_rel by terms of order |theta| |w_rel|; the reference is a model of the closed loop,
//   not a kinematic identity.)
// - The reference quaternion vector is vec(q_hat_e) = sin(|theta| / 2) theta / |theta|, the
//   vector part of the error quaternion whose rotation vector is theta.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sloshdock/common/state_archive.h"
#include "sloshdock/mpc/attitude/attitude_tracker_spec.h"

namespace sloshdock::mpc {

// The reference at one time; every vector in body axes.
struct AttitudeReferenceSample {
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();       // rotation vector of the error [rad]
  Eigen::Vector3d theta_dot = Eigen::Vector3d::Zero();   // its rate [rad/s]
  Eigen::Vector3d theta_ddot = Eigen::Vector3d::Zero();  // its acceleration [rad/s^2]
  // vec(q_hat_e) = sin(|theta| / 2) theta / |theta| [-].
  Eigen::Vector3d quaternion_vector = Eigen::Vector3d::Zero();
  // Exact time derivative of quaternion_vector [1/s].
  Eigen::Vector3d quaternion_vector_rate = Eigen::Vector3d::Zero();
};

class AttitudeReference {
 public:
  // Throws InputError (ValidateAttitudeTrackerSpec) when the spec is out of range.
  explicit AttitudeReference(const AttitudeTrackerSpec& spec);

  // Starts a new reference at time t0 [s] from the error theta0 [rad, body] (e.g.
  // AttitudeErrorVector(DockingAttitude(), q)) and its rate theta_dot0 = w_rel [rad/s, body].
  // Returns false, and leaves no valid plan, when an input is not finite.
  bool Plan(double t0, const Eigen::Vector3d& theta0, const Eigen::Vector3d& theta_dot0);

  // The reference at time t [s]: analytic, allocation-free. Times before t0 run the same
  // closed form backwards. Without a valid plan every field is zero (the error at rest),
  // as MpcPlanner::Reference does without a plan.
  AttitudeReferenceSample Evaluate(double t) const;
  void Evaluate(double t, AttitudeReferenceSample* sample) const;

  bool valid() const { return valid_; }
  double plan_time() const { return t0_; }
  const AttitudeTrackerSpec& spec() const { return spec_; }

  // Appends / reads back the plan (bit-identical). Load throws InputError (through the
  // reader) when the archive is corrupt or was saved with a different bandwidth or damping.
  void Save(StateWriter* writer) const;
  void Load(StateReader* reader);

 private:
  AttitudeTrackerSpec spec_;
  double decay_ = 0.0;      // zeta wn [1/s]
  double wn2_ = 0.0;        // wn^2 [1/s^2]
  // kappa = wn^2 (1 - zeta^2) [1/s^2]; its square root (of |kappa|) is the damped frequency
  // (zeta < 1) or the spread of the two real poles (zeta > 1).
  double kappa_ = 0.0;
  double root_ = 0.0;       // sqrt(|kappa|) [rad/s]
  bool valid_ = false;
  double t0_ = 0.0;                                    // [s]
  Eigen::Vector3d theta0_ = Eigen::Vector3d::Zero();   // [rad, body]
  Eigen::Vector3d rate0_ = Eigen::Vector3d::Zero();    // [rad/s, body]
};

// Rotation vector theta [rad, body] of q_e = q_ref^-1 (x) q, with q4 >= 0 (|theta| <= pi).
// Inputs need not be normalised.
Eigen::Vector3d AttitudeErrorVector(const Eigen::Quaterniond& q_ref, const Eigen::Quaterniond& q);
// Vector part vec(q_e) [-] of q_e = q_ref^-1 (x) q, sign chosen so that q4 >= 0; equals
// sin(|theta| / 2) theta / |theta| for theta = AttitudeErrorVector(q_ref, q).
Eigen::Vector3d QuaternionErrorVector(const Eigen::Quaterniond& q_ref, const Eigen::Quaterniond& q);

// vec of the quaternion with rotation vector theta [rad]: sin(|theta| / 2) theta / |theta|,
// and its time derivative for the rate theta_dot (a small-angle series near theta = 0).
void QuaternionVectorFromRotationVector(const Eigen::Vector3d& theta, const Eigen::Vector3d& theta_dot,
                                        Eigen::Vector3d* vector, Eigen::Vector3d* vector_rate);

}  // namespace sloshdock::mpc
