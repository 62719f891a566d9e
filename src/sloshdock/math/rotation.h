// The one attitude convention of sloshdock (docs/physics.md section 1). Tests in
// tests/sloshdock/math/rotation_test.cc pin it.
//
// - Quaternions are stored scalar last, q = [q_vec, q4], as in the paper. Internally they are
//   Eigen::Quaterniond, whose coeffs() are also [x, y, z, w].
// - q_rsw_body rotates body-frame components into RSW components: v_rsw = C(q) v_body with
//   C = RotationMatrix(q) = C_B^R (Hamilton product, active rotation).
// - Kinematics: q' = 1/2 q (x) [w_rel_body; 0], where w_rel_body is the angular velocity of
//   the body relative to the frame q refers to, in body components.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::math {

using Quat = Eigen::Quaterniond;

// Cross-product matrix: Skew(a) * b == a.cross(b).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// From a scalar-last 4-vector [qx, qy, qz, q4] (not normalised here).
inline Quat QuatFromScalarLast(const Eigen::Vector4d& v) { return Quat(v(3), v(0), v(1), v(2)); }
inline Eigen::Vector4d ScalarLast(const Quat& q) { return q.coeffs(); }

// Rotation of `angle` [rad] about unit `axis`: [sin(angle/2) axis, cos(angle/2)]. Written out
// rather than through Eigen::AngleAxisd, whose std::sin and std::cos differ between processors
// (common/portable_math.h).
inline Quat QuatFromAxisAngle(const Eigen::Vector3d& axis, double angle) {
  double s = 0.0;
  double c = 0.0;
  portable::SinCos(0.5 * angle, &s, &c);
  const Eigen::Vector3d v = s * axis.normalized();
  return Quat(c, v.x(), v.y(), v.z());
}

// C_B^R: maps body components to the components of the frame the quaternion refers to.
inline Eigen::Matrix3d RotationMatrix(const Quat& q) { return q.toRotationMatrix(); }

// Time derivative of q for body-relative angular velocity w_rel_body [rad/s, body].
inline Eigen::Vector4d QuatDerivative(const Eigen::Vector4d& q, const Eigen::Vector3d& w) {
  // 1/2 q (x) [w; 0] with q = [v, s]: d/dt v = 1/2 (s w + v x w), d/dt s = -1/2 v . w.
  const Eigen::Vector3d v = q.head<3>();
  Eigen::Vector4d dq;
  dq.head<3>() = 0.5 * (q(3) * w + v.cross(w));
  dq(3) = -0.5 * v.dot(w);
  return dq;
}

// Exact propagation over `dt` [s] at constant body-relative rate w [rad/s, body]:
// q(t + dt) = q (x) exp(w dt / 2).
inline Quat PropagateConstantRate(const Quat& q, const Eigen::Vector3d& w, double dt) {
  const double angle = w.norm() * dt;
  if (angle == 0.0) return q;
  return q * QuatFromAxisAngle(w, angle);
}

// Rotation angle [rad, in [0, pi]] between two attitudes.
inline double AttitudeErrorAngle(const Quat& a, const Quat& b) {
  // atan2 form: accurate for small angles, unlike acos of the dot product.
  const Quat error = a.normalized().conjugate() * b.normalized();
  return 2.0 * portable::Atan2(error.vec().norm(), std::fabs(error.w()));
}

}  // namespace sloshdock::math
