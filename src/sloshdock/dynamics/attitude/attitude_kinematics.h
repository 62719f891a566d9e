// Attitude kinematics relative to the rotating RSW frame (docs/physics.md section 1). The
// quaternion convention itself lives in math/rotation.h.
//
// w_body is the inertial angular velocity of the body in body axes. The RSW frame turns at the
// mean motion n about its z axis, so the attitude q_rsw_body evolves with the relative rate
// w_rel = w_body - C_R^B [0, 0, n].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {

// Body rate relative to RSW [rad/s, body]; body_to_rsw = C_B^R, n [rad/s].
inline Eigen::Vector3d BodyRateRelativeToRsw(const Eigen::Matrix3d& body_to_rsw,
                                             const Eigen::Vector3d& w_body, double n) {
  return w_body - body_to_rsw.transpose() * Eigen::Vector3d(0.0, 0.0, n);
}

// Inertial body rate [rad/s, body] that holds the attitude q_rsw_body fixed in RSW.
inline Eigen::Vector3d RswHoldingRate(const math::Quat& q_rsw_body, double n) {
  return q_rsw_body.conjugate() * Eigen::Vector3d(0.0, 0.0, n);
}

// d/dt of the scalar-last quaternion q_rsw_body for inertial body rate w_body and mean motion n.
inline Eigen::Vector4d AttitudeDerivative(const Eigen::Vector4d& q_rsw_body,
                                          const Eigen::Matrix3d& body_to_rsw,
                                          const Eigen::Vector3d& w_body, double n) {
  return math::QuatDerivative(q_rsw_body, BodyRateRelativeToRsw(body_to_rsw, w_body, n));
}

}  // namespace sloshdock::dynamics
