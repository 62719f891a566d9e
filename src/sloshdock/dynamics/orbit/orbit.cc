#include "sloshdock/dynamics/orbit/orbit.h"

#include <Eigen/Geometry>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/orbit/orbit_spec_fields.h"

namespace sloshdock::dynamics {

OrbitModelKind ParseOrbitModelKind(const std::string& field, const std::string& text) {
  if (text == "cw") return OrbitModelKind::kClohessyWiltshire;
  if (text == "two_body") return OrbitModelKind::kTwoBody;
  if (text == "inertial") return OrbitModelKind::kInertial;
  throw InputError("field '" + field + "' = '" + text +
                   "' is not allowed: allowed cw, two_body, inertial");
}

const char* ToString(OrbitModelKind kind) {
  switch (kind) {
    case OrbitModelKind::kClohessyWiltshire: return "cw";
    case OrbitModelKind::kTwoBody: return "two_body";
    case OrbitModelKind::kInertial: return "inertial";
  }
  return "?";
}

OrbitModel BuildOrbitModel(const OrbitSpec& spec, const std::string& prefix) {
  ValidateSpecFields(spec, [](auto& f, OrbitSpec& s) { VisitOrbitFields(f, s); }, prefix);
  OrbitModel orbit;
  orbit.kind = spec.model;
  orbit.mu = spec.mu;
  orbit.semi_major_axis = spec.earth_radius + spec.altitude;
  orbit.mean_motion = spec.model == OrbitModelKind::kInertial
                          ? 0.0
                          : std::sqrt(spec.mu / portable::Pow(orbit.semi_major_axis, 3));
  return orbit;
}

Eigen::Vector3d RelativeGravityAcceleration(const OrbitModel& orbit, const Eigen::Vector3d& r,
                                            const Eigen::Vector3d& v) {
  const double n = orbit.mean_motion;
  switch (orbit.kind) {
    case OrbitModelKind::kInertial:
      return Eigen::Vector3d::Zero();
    case OrbitModelKind::kClohessyWiltshire:
      // Paper eq. 1 without the thrust term.
      return Eigen::Vector3d(3.0 * n * n * r.x() + 2.0 * n * v.y(), -2.0 * n * v.x(),
                             -n * n * r.z());
    case OrbitModelKind::kTwoBody: {
      // Full gravity at the chaser minus gravity at the target, plus the frame's Coriolis and
      // centrifugal terms; the target's own centripetal term cancels its gravity exactly.
      const Eigen::Vector3d target(orbit.semi_major_axis, 0.0, 0.0);
      const Eigen::Vector3d chaser = target + r;
      const double chaser_distance = chaser.norm();
      const Eigen::Vector3d gravity_difference =
          -orbit.mu * chaser / (chaser_distance * chaser_distance * chaser_distance) +
          orbit.mu * target / (orbit.semi_major_axis * orbit.semi_major_axis *
                               orbit.semi_major_axis);
      const Eigen::Vector3d frame_rate(0.0, 0.0, n);
      return gravity_difference - 2.0 * frame_rate.cross(v) -
             frame_rate.cross(frame_rate.cross(r));
    }
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Matrix<double, 6, 6> CwStateTransition(double n, double t) {
  Eigen::Matrix<double, 6, 6> phi = Eigen::Matrix<double, 6, 6>::Zero();
  if (n == 0.0) {
    // Free particle in an inertial frame.
    phi.setIdentity();
    phi.block<3, 3>(0, 3) = t * Eigen::Matrix3d::Identity();
    return phi;
  }
  const double s = portable::Sin(n * t);
  const double c = portable::Cos(n * t);
  // In-plane (x, y) block, standard CW solution.
  phi(0, 0) = 4.0 - 3.0 * c;
  phi(0, 3) = s / n;
  phi(0, 4) = 2.0 * (1.0 - c) / n;
  phi(1, 0) = 6.0 * (s - n * t);
  phi(1, 1) = 1.0;
  phi(1, 3) = -2.0 * (1.0 - c) / n;
  phi(1, 4) = (4.0 * s - 3.0 * n * t) / n;
  phi(3, 0) = 3.0 * n * s;
  phi(3, 3) = c;
  phi(3, 4) = 2.0 * s;
  phi(4, 0) = -6.0 * n * (1.0 - c);
  phi(4, 3) = -2.0 * s;
  phi(4, 4) = 4.0 * c - 3.0;
  // Out-of-plane (z) harmonic oscillator.
  phi(2, 2) = c;
  phi(2, 5) = s / n;
  phi(5, 2) = -n * s;
  phi(5, 5) = c;
  return phi;
}

}  // namespace sloshdock::dynamics
