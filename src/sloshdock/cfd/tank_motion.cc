#include "sloshdock/cfd/tank_motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/orbit/orbit.h"

namespace sloshdock::cfd {

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d RotationExp(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

Eigen::Vector3d XyzAngles(const Eigen::Matrix3d& r, const Eigen::Vector3d& previous) {
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b, R(2,2) = cos a cos b,
  // R(0,1) = -cos b sin c, R(0,0) = cos b cos c.
  Eigen::Vector3d angles(std::atan2(-r(1, 2), r(2, 2)), std::asin(std::clamp(r(0, 2), -1.0, 1.0)),
                         std::atan2(-r(0, 1), r(0, 0)));
  // Continuous angles: the 2 pi branch nearest to the previous row's (a and c only).
  for (int i : {0, 2}) {
    angles(i) += 2.0 * M_PI * std::round((previous(i) - angles(i)) / (2.0 * M_PI));
  }
  return angles;
}

TankMotion::TankMotion(const ReplayHistory& history, const dynamics::TankerModel& model, int first,
                       int last) {
  SLOSHDOCK_ASSERT(first >= 0 && last < static_cast<int>(history.rows.size()) && last > first,
                   "row range");
  tank_offset_ = model.tank_offset;
  const double n = model.orbit.mean_motion;

  // Gravity's part of the relative motion, as an inertial-frame acceleration [m/s^2].
  auto relative_gravity_inertial = [&](const ReplayRow& row, const Eigen::Matrix3d& rsw_to_inertial) {
    const Eigen::Vector3d& r = row.r_rsw;
    const Eigen::Vector3d& v = row.v_rsw;
    const Eigen::Vector3d frame_terms(n * n * r.x() + 2.0 * n * v.y(), n * n * r.y() - 2.0 * n * v.x(), 0.0);
    return Eigen::Vector3d(rsw_to_inertial *
                           (dynamics::RelativeGravityAcceleration(model.orbit, r, v) - frame_terms));
  };

  // Knots: the rows in the non-rotating frame, with gravity's drift removed by integrating
  // it twice (trapezoids; it changes by ~1e-4 m/s^2 over the approach).
  Eigen::Vector3d gravity_previous = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_drift = Eigen::Vector3d::Zero(), position_drift = Eigen::Vector3d::Zero();
  for (int k = first; k <= last; ++k) {
    const ReplayRow& row = history.rows[k];
    const double angle = n * row.time;
    const Eigen::Matrix3d rsw_to_inertial =
        Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d gravity = relative_gravity_inertial(row, rsw_to_inertial);
    if (k > first) {
      const double h = row.time - history.rows[k - 1].time;
      const Eigen::Vector3d velocity_drift_next = velocity_drift + 0.5 * h * (gravity_previous + gravity);
      position_drift += 0.5 * h * (velocity_drift + velocity_drift_next);
      velocity_drift = velocity_drift_next;
    }
    gravity_previous = gravity;

    Knot knot;
    knot.time = row.time;
    knot.body_to_inertial = rsw_to_inertial * row.q_rsw_body.toRotationMatrix();
    knot.w_body = row.w_body;
    const Eigen::Vector3d r_inertial = rsw_to_inertial * row.r_rsw - position_drift;
    const Eigen::Vector3d v_inertial =
        rsw_to_inertial * (row.v_rsw + Eigen::Vector3d(0.0, 0.0, n).cross(row.r_rsw)) - velocity_drift;
    knot.position = r_inertial + knot.body_to_inertial * tank_offset_;
    knot.velocity = v_inertial + knot.body_to_inertial * row.w_body.cross(tank_offset_);
    knots_.push_back(knot);
  }
  for (std::size_t k = 0; k + 1 < knots_.size(); ++k) {
    knots_[k].rotation_to_next =
        RotationLog(knots_[k].body_to_inertial.transpose() * knots_[k + 1].body_to_inertial);
  }
  inertial_to_cfd_ = knots_.front().body_to_inertial.transpose();
  origin_ = knots_.front().position;
  origin_velocity_ = knots_.front().velocity;
}

TankKinematics TankMotion::At(double time) const {
  SLOSHDOCK_ASSERT(time >= start_time() - 1e-9 && time <= end_time() + 1e-9, "time outside the replay");
  // The step holding t, and the Hermite basis at s in [0, 1].
  const auto upper = std::upper_bound(knots_.begin(), knots_.end(), time,
                                      [](double t, const Knot& k) { return t < k.time; });
  std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(upper - knots_.begin() - 1, 0));
  k = std::min(k, knots_.size() - 2);
  const Knot& a = knots_[k];
  const Knot& b = knots_[k + 1];
  const double h = b.time - a.time;
  const double s = std::clamp((time - a.time) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;

  TankKinematics out;
  const Eigen::Vector3d position =
      h00 * a.position + h10 * h * a.velocity + h01 * b.position + h11 * h * b.velocity;
  const Eigen::Vector3d acceleration =
      (e00 * a.position + e10 * h * a.velocity + e01 * b.position + e11 * h * b.velocity) / (h * h);
  // Rotation vector from the step's start attitude, phi(0) = 0, phi(1) = Log(C_a^T C_b), with the
  // rows' rates as end slopes (body frame; the angle per step is small, so w = dphi/dt).
  const Eigen::Vector3d phi = h10 * h * a.w_body + h01 * a.rotation_to_next + h11 * h * b.w_body;
  const Eigen::Matrix3d body_to_inertial = a.body_to_inertial * RotationExp(phi);
  out.w_body = (d10 * h * a.w_body + d01 * a.rotation_to_next + d11 * h * b.w_body) / h;
  out.alpha_body = (e10 * h * a.w_body + e01 * a.rotation_to_next + e11 * h * b.w_body) / (h * h);
  out.accel_body = body_to_inertial.transpose() * acceleration;
  out.body_to_cfd = inertial_to_cfd_ * body_to_inertial;
  out.position_cfd = inertial_to_cfd_ * (position - origin_ - (time - start_time()) * origin_velocity_);
  const Eigen::Vector3d velocity = (d00 * a.position + d10 * h * a.velocity + d01 * b.position + d11 * h * b.velocity) / h;
  out.velocity_cfd = inertial_to_cfd_ * (velocity - origin_velocity_);
  out.dry_com_cfd = out.position_cfd - out.body_to_cfd * tank_offset_;
  return out;
}

}  // namespace sloshdock::cfd
