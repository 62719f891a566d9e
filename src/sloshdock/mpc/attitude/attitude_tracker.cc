#include "sloshdock/mpc/attitude/attitude_tracker.h"

#include <Eigen/LU>
#include <cmath>

#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::mpc {

Eigen::Vector2d DoubleIntegratorLqrGain(double dt, double q_angle, double q_rate) {
  Eigen::Matrix2d a;
  a << 1.0, dt, 0.0, 1.0;
  const Eigen::Vector2d b(0.5 * dt * dt, dt);
  const Eigen::Matrix2d q = Eigen::Vector2d(q_angle, q_rate).asDiagonal();
  Eigen::Matrix2d p = q;
  Eigen::RowVector2d k = Eigen::RowVector2d::Zero();
  for (int iteration = 0; iteration < 100000; ++iteration) {
    const double denominator = 1.0 + b.dot(p * b);
    k = (b.transpose() * p * a) / denominator;
    const Eigen::Matrix2d next = q + a.transpose() * p * (a - b * k);
    const double change = (next - p).cwiseAbs().maxCoeff();
    p = 0.5 * (next + next.transpose());
    if (change <= 1e-14 * p.cwiseAbs().maxCoeff()) break;
  }
  return k.transpose();
}

AttitudeTracker::AttitudeTracker(const AttitudeTrackerSpec& spec, const dynamics::TankerModel& model)
    : spec_(spec), mean_motion_(model.orbit.mean_motion) {
  ValidateAttitudeTrackerSpec(spec);
  // Rigid-liquid hub: all liquid at the tank centre.
  const Eigen::Vector3d& b = model.tank_offset;
  const double liquid = model.slosh.liquid_mass;
  inertia_ = model.dry_inertia + liquid * (b.squaredNorm() * Eigen::Matrix3d::Identity() - b * b.transpose());
  first_moment_ = liquid * b;
  Eigen::Matrix<double, 6, 6> mass_matrix;
  mass_matrix << model.total_mass * Eigen::Matrix3d::Identity(), -math::Skew(first_moment_),
      math::Skew(first_moment_), inertia_;
  const Eigen::Matrix<double, 6, 6> inverse = mass_matrix.inverse();
  alpha_from_force_ = inverse.block<3, 3>(3, 0);
  torque_from_alpha_ = inverse.block<3, 3>(3, 3).inverse();
  torque_limit_ = spec.max_torque_fraction * model.thrusters.wrench_limit.tail<3>();

  // Continuous double-integrator LQR weights that place the poles at the requested natural
  // frequency and damping (q_angle = w^4, q_rate = (4 zeta^2 - 2) w^2 with r = 1), then the
  // exact discrete gain at the control step.
  const double w = spec.bandwidth;
  const double q_rate = std::max(0.0, (4.0 * spec.damping * spec.damping - 2.0) * w * w);
  const Eigen::Vector2d gain =
      DoubleIntegratorLqrGain(model.spec.integrator.control_step, portable::Pow(w, 4), q_rate);
  angle_gain_ = gain(0);
  rate_gain_ = gain(1);
}

Eigen::Vector3d AttitudeTracker::Torque(const dynamics::TankerState& s, const Eigen::Quaterniond& q_ref,
                                        const Eigen::Vector3d& force_body) const {
  // Errors about the reference attitude.
  Eigen::Quaterniond error = q_ref.conjugate() * s.q_rsw_body;
  if (error.w() < 0.0) error.coeffs() = -error.coeffs();
  const Eigen::Vector3d angle_error = 2.0 * error.vec();
  const Eigen::Vector3d rate_error = dynamics::BodyRateRelativeToRsw(
      s.q_rsw_body.toRotationMatrix(), s.w_body, mean_motion_);
  const Eigen::Vector3d alpha = -angle_gain_ * angle_error - rate_gain_ * rate_error;

  // Torque that yields alpha on the rigid hub under the commanded force, with the
  // centripetal and gyroscopic terms of the hub's equations compensated.
  const Eigen::Vector3d& w = s.w_body;
  const Eigen::Vector3d force_term = force_body - w.cross(w.cross(first_moment_));
  Eigen::Vector3d torque = torque_from_alpha_ * (alpha - alpha_from_force_ * force_term) +
                           w.cross(inertia_ * w);
  return torque.cwiseMax(-torque_limit_).cwiseMin(torque_limit_);
}

}  // namespace sloshdock::mpc
